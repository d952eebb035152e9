# Fuzzing of the scenario loader.
#
# scenario_loader_replay (always built, any compiler) feeds the fuzz target every scenario file
# (*.yaml) of tests/data/bad/ and scenarios/locales/ plus 2000 deterministic mutations of each;
# it runs as the ctest test fuzz_replay_scenario_loader.
#
# With clang and -DLAGR_FUZZ=ON, scenario_loader_fuzz is the libFuzzer binary (ASan + UBSan),
# linked with its own instrumented copy of the scenario library:
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DLAGR_FUZZ=ON
#   ninja -C build/fuzz scenario_loader_fuzz
#   build/fuzz/tests/fuzz/scenario_loader_fuzz -max_total_time=60 \
#     -dict=tests/fuzz/scenario_loader.dict CORPUS_DIR tests/data/bad scenarios/locales
option(LAGR_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_executable(scenario_loader_replay scenario_loader_replay.cc scenario_loader_fuzz.cc)
lagr_target_defaults(scenario_loader_replay)
target_link_libraries(scenario_loader_replay PRIVATE lagr_scenarios Threads::Threads)
add_test(NAME fuzz_replay_scenario_loader
  COMMAND scenario_loader_replay --mutations 2000 --ext .yaml
          ${PROJECT_SOURCE_DIR}/tests/data/bad ${PROJECT_SOURCE_DIR}/scenarios/locales)
set_tests_properties(fuzz_replay_scenario_loader PROPERTIES TIMEOUT 300 LABELS fuzz)

if(LAGR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LAGR_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(lagr_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  file(GLOB lagr_scenarios_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.cc)
  # The strict reader (core/) and the terrain classes (triallog/) it reads are instrumented too.
  list(APPEND lagr_scenarios_sources ${PROJECT_SOURCE_DIR}/core/config_io.cc
       ${PROJECT_SOURCE_DIR}/core/format.cc ${PROJECT_SOURCE_DIR}/triallog/terrain_class.cc)
  add_library(lagr_scenarios_fuzz STATIC ${lagr_scenarios_sources})
  lagr_target_defaults(lagr_scenarios_fuzz)
  target_compile_options(lagr_scenarios_fuzz PRIVATE ${lagr_fuzz_flags})
  target_link_libraries(lagr_scenarios_fuzz PUBLIC yaml-cpp)

  add_executable(scenario_loader_fuzz scenario_loader_fuzz.cc)
  lagr_target_defaults(scenario_loader_fuzz)
  target_compile_options(scenario_loader_fuzz PRIVATE ${lagr_fuzz_flags})
  target_link_options(scenario_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(scenario_loader_fuzz PRIVATE lagr_scenarios_fuzz)
endif()
