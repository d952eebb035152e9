# Importers of real robot datasets (importers/): the BorealTC importer on generated copies, the
# bad-CSV corpus (bad_csv/) and the round trip through triallog's reader and perception's
# dataset code.
add_executable(importers_test borealtc_test.cc borealtc_excerpt_test.cc)
lagr_target_defaults(importers_test)
target_link_libraries(importers_test PRIVATE lagr_importers lagr_perception GTest::gtest_main)
target_compile_definitions(importers_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(importers_test LABELS importers TIMEOUT 300)

# The command line on the excerpt: import, a bad copy, a grouped-by-run experiment.
if(TARGET lagrsim)
  add_test(NAME importers_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/import_cli_test.sh $<TARGET_FILE:lagrsim>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(importers_cli PROPERTIES LABELS "importers;cli" TIMEOUT 300)
endif()
