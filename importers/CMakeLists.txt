# Importers of real robot datasets into TrialLogs (docs/borealtc.md). They write through the one
# writer (triallog/writer.h) and depend on nothing but lagr_core and lagr_triallog: checked here.
add_library(lagr_importers numeric_csv.cc borealtc.cc)
lagr_target_defaults(lagr_importers)
target_link_libraries(lagr_importers PUBLIC lagr_core lagr_triallog)

get_target_property(_lagr_importers_libs lagr_importers LINK_LIBRARIES)
foreach(_lib IN LISTS _lagr_importers_libs)
  if(NOT _lib MATCHES "^(lagr_core|lagr_triallog)$")
    message(FATAL_ERROR "importers/ must link only lagr_core and lagr_triallog, not ${_lib}")
  endif()
endforeach()
