include(GoogleTest)

# lagr_gtest(TARGET [PREFIX p] LABELS l... [TIMEOUT s] [ENVIRONMENT VAR=value...])
# Discovers the GoogleTest cases of TARGET and gives every case the labels, timeout and
# environment. gtest_discover_tests' own PROPERTIES cannot carry a list value (CMake 3.25 splits
# "a;b" into separate arguments, so only the first label survives and the later pairs shift), so
# the properties are set by a script ctest includes after the discovered tests (TEST_INCLUDE_FILES
# in order), on the TEST_LIST they define.
function(lagr_gtest target)
  cmake_parse_arguments(PARSE_ARGV 1 A "" "PREFIX;TIMEOUT" "LABELS;ENVIRONMENT")
  if(NOT A_LABELS)
    message(FATAL_ERROR "lagr_gtest(${target}): every test target needs LABELS")
  endif()
  if(A_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "lagr_gtest(${target}): unexpected ${A_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${target} TEST_PREFIX "${A_PREFIX}" DISCOVERY_TIMEOUT 60
                       TEST_LIST ${target}_TESTS)
  # Not built yet: the discovered list is undefined and ctest shows TARGET_NOT_BUILT instead.
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${target}_properties.cmake")
  file(WRITE "${file}"
    "if(${target}_TESTS)\n"
    "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS [==[${A_LABELS}]==]\n"
    "    TIMEOUT ${A_TIMEOUT} ENVIRONMENT [==[${A_ENVIRONMENT}]==])\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()

# Labels (ctest -L takes a regular expression, so no label contains another):
#   core config scenes sim sensors proprio lidar camera perception figures tools cli docs fuzz
#   importers (real datasets into TrialLogs)
#   boundary (dependency rules)  triallog e2e (a TrialLog written and read back)
#   sweep (sweep specs, the pool and Slurm)  slurm (starts a one-node Slurm on loopback)
#   scenario (simulates whole thesis locales)  slow (minutes; tools/run_tests.sh skips it
#   under ASan).

# The environment of every test that renders with OSMesa (the cameras): Mesa's process-lifetime
# allocations (llvmpipe's LLVM JIT state) are not leaks of ours, so a hand-run
# `ctest --preset asan` suppresses them as tools/run_tests.sh does.
set(LAGR_MESA_LSAN "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sensors/mesa_lsan.supp")

# Each test folder adds its sources to one test binary per library.
foreach(dir core scenarios scenes sim sensors triallog importers pipeline regress sweep perception report evaluate tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fuzz)

# Every C++ file follows the repository's .clang-format.
add_test(NAME format_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES LABELS "boundary" TIMEOUT 300)
# Outside tests/: files within 700 lines, functions within 150 (issue 9); and the check itself.
add_test(NAME size_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/size_check.sh ${PROJECT_SOURCE_DIR})
add_test(NAME size_check_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/size_check_selftest.sh)
set_tests_properties(size_check size_check_selftest PROPERTIES LABELS "boundary" TIMEOUT 120)
