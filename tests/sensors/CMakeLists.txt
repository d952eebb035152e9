add_executable(sensors_test proprio_test.cc odometry_test.cc)
lagr_target_defaults(sensors_test)
target_link_libraries(sensors_test PRIVATE lagr_sensors lagr_pipeline GTest::gtest_main)
target_compile_definitions(sensors_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(sensors_test LABELS sensors proprio TIMEOUT 600)

# The wobbler lidar and its ray casters (Embree, brute force, MuJoCo's mj_ray).
add_executable(lidar_test ray_caster_test.cc lidar_test.cc)
lagr_target_defaults(lidar_test)
target_link_libraries(lidar_test PRIVATE lagr_sensors lagr_sim lagr_triallog GTest::gtest_main)
target_compile_definitions(lidar_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(lidar_test LABELS sensors lidar TIMEOUT 600)

# The camera pair (OSMesa) and its calibration in the TrialLog (triallog/calibration.h). Under ASan,
# leaks inside Mesa (llvmpipe's LLVM JIT state) are suppressed: tests/sensors/mesa_lsan.supp.
add_executable(camera_test camera_test.cc)
lagr_target_defaults(camera_test)
target_link_libraries(camera_test PRIVATE lagr_sensors lagr_triallog GTest::gtest_main)
target_compile_definitions(camera_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LAGR_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/camera_out")
lagr_gtest(camera_test LABELS sensors camera TIMEOUT 1800 ENVIRONMENT "${LAGR_MESA_LSAN}")

add_test(NAME sensors_do_not_link_the_simulator
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_sensor_deps.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sensors_do_not_link_the_simulator PROPERTIES TIMEOUT 30 LABELS "sensors;boundary")
