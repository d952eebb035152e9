include(GoogleTest)
# Each test folder adds its sources to one test binary per library.
foreach(dir core scenarios scenes sim sensors triallog pipeline perception tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fuzz)
