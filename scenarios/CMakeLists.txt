add_library(lagr_scenarios
  terrain_class.cc config_io.cc scenario.cc suite.cc experiment_spec.cc)
lagr_target_defaults(lagr_scenarios)
target_link_libraries(lagr_scenarios PUBLIC lagr_core yaml-cpp)
target_compile_definitions(lagr_scenarios PRIVATE LAGR_SCENARIOS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
