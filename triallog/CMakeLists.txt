# The TrialLog format alone (docs/triallog.md): schema, the one writer, the one reader, codecs
# (CSV, PLY, WAV through libsndfile, PNG through OpenCV), calibration. No simulator dependency:
# checked at configure time below and by tests/triallog/check_boundary.sh.
add_library(lagr_triallog trial_log.cc proprio_io.cc lidar_io.cc lidar_ply.cc calibration.cc
                          wav.cc writer.cc terrain_class.cc camera_io.cc)
lagr_target_defaults(lagr_triallog)
# The strict YAML reader is core/config_io.h; the terrain classes are part of the format.
target_link_libraries(lagr_triallog PUBLIC lagr_core yaml-cpp opencv_core
                      opencv_calib3d opencv_imgcodecs)
target_include_directories(lagr_triallog SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# libsndfile is wrapped in wav.cc only (DESIGN.md boundary 3).
target_link_libraries(lagr_triallog PRIVATE PkgConfig::SNDFILE)

get_target_property(_lagr_triallog_libs lagr_triallog LINK_LIBRARIES)
foreach(_lib IN LISTS _lagr_triallog_libs)
  if(_lib MATCHES "mujoco|embree|OSMesa|osmesa|lagr_sim|lagr_scenes|lagr_scenarios|lagr_sensors|lagr_pipeline|lagr_perception")
    message(FATAL_ERROR "triallog/ must not link ${_lib} (DESIGN.md: no simulator dependency)")
  endif()
endforeach()
