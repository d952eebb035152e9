include(GoogleTest)

# lagr_gtest(TARGET [PREFIX p] LABELS l... [TIMEOUT s] [ENVIRONMENT VAR=value...]
#            [SET pattern LABELS l... [TIMEOUT s]]...)
# Discovers the GoogleTest cases of TARGET and gives every case the labels, timeout and
# environment. gtest_discover_tests' own PROPERTIES cannot carry a list value (CMake 3.25 splits
# "a;b" into separate arguments, so only the first label survives and the rest of the pairs
# shift), so the properties are set by a script ctest includes after the discovered tests, on the
# TEST_LIST they fill in. Each SET gives the cases whose name matches the regex `pattern` other
# labels and timeout (instead of the target's).
function(lagr_gtest target)
  cmake_parse_arguments(PARSE_ARGV 1 A "" "PREFIX;TIMEOUT" "LABELS;ENVIRONMENT")
  if(NOT A_LABELS)
    message(FATAL_ERROR "lagr_gtest(${target}): every test target needs LABELS")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  gtest_discover_tests(${target} TEST_PREFIX "${A_PREFIX}" DISCOVERY_TIMEOUT 60
                       TEST_LIST ${target}_TESTS)
  # Separate the SET groups from the rest.
  set(sets "")
  set(i 0)
  list(LENGTH A_UNPARSED_ARGUMENTS n)
  set(script "if(NOT DEFINED ${target}_TESTS)\n  return()\nendif()\n")
  string(APPEND script "set(lagr_rest \${${target}_TESTS})\n")
  while(i LESS n)
    list(GET A_UNPARSED_ARGUMENTS ${i} word)
    if(NOT word STREQUAL "SET")
      message(FATAL_ERROR "lagr_gtest(${target}): unexpected '${word}'")
    endif()
    math(EXPR i "${i} + 1")
    list(GET A_UNPARSED_ARGUMENTS ${i} pattern)
    math(EXPR i "${i} + 1")
    set(set_labels "")
    set(set_timeout ${A_TIMEOUT})
    set(mode "")
    while(i LESS n)
      list(GET A_UNPARSED_ARGUMENTS ${i} word)
      if(word STREQUAL "SET")
        break()
      elseif(word STREQUAL "LABELS" OR word STREQUAL "TIMEOUT")
        set(mode ${word})
      elseif(mode STREQUAL "LABELS")
        list(APPEND set_labels ${word})
      elseif(mode STREQUAL "TIMEOUT")
        set(set_timeout ${word})
      else()
        message(FATAL_ERROR "lagr_gtest(${target}): unexpected '${word}' in SET ${pattern}")
      endif()
      math(EXPR i "${i} + 1")
    endwhile()
    string(APPEND script
      "set(lagr_match \${lagr_rest})\n"
      "list(FILTER lagr_match INCLUDE REGEX [==[${pattern}]==])\n"
      "list(FILTER lagr_rest EXCLUDE REGEX [==[${pattern}]==])\n"
      "if(lagr_match)\n"
      "  set_tests_properties(\${lagr_match} PROPERTIES LABELS [==[${set_labels}]==]\n"
      "    TIMEOUT ${set_timeout} ENVIRONMENT [==[${A_ENVIRONMENT}]==])\n"
      "endif()\n")
  endwhile()
  string(APPEND script
    "if(lagr_rest)\n"
    "  set_tests_properties(\${lagr_rest} PROPERTIES LABELS [==[${A_LABELS}]==]\n"
    "    TIMEOUT ${A_TIMEOUT} ENVIRONMENT [==[${A_ENVIRONMENT}]==])\n"
    "endif()\n")
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${target}_properties.cmake")
  file(WRITE "${file}" "${script}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()

# Labels (ctest -L takes a regular expression, so no label contains another):
#   core config scenes sim sensors proprio lidar camera perception figures tools cli docs fuzz
#   boundary (dependency rules)  triallog e2e (a TrialLog written and read back)
#   scenario (simulates whole thesis locales)  slow (minutes; tools/run_tests.sh skips it
#   under ASan).

# The environment of every test that renders with OSMesa (the cameras): Mesa's process-lifetime
# allocations (llvmpipe's LLVM JIT state) are not leaks of ours, so a hand-run
# `ctest --preset asan` suppresses them as tools/run_tests.sh does.
set(LAGR_MESA_LSAN "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sensors/mesa_lsan.supp")

# Each test folder adds its sources to one test binary per library.
foreach(dir core scenarios scenes sim sensors perception tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fuzz)
