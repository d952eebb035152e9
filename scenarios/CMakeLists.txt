add_library(lagr_scenarios
  scenario.cc suite.cc)
lagr_target_defaults(lagr_scenarios)
target_link_libraries(lagr_scenarios PUBLIC lagr_core lagr_triallog yaml-cpp)
target_compile_definitions(lagr_scenarios PRIVATE LAGR_SCENARIOS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
