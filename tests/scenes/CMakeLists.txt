# Procedural locales (scenes/): layout, geometry, meshes, appearance.
add_executable(scenes_test scene_test.cc mesh_test.cc appearance_test.cc)
lagr_target_defaults(scenes_test)
target_link_libraries(scenes_test PRIVATE lagr_scenes GTest::gtest_main)
target_compile_definitions(scenes_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(scenes_test LABELS scenes TIMEOUT 300)

# Over a whole trial, the class under every wheel contact used by the synthesis equals the scene's
# class map there (fast: a short locale; slow: every thesis locale at 3 seeds).
add_executable(contact_class_test contact_class_test.cc)
lagr_target_defaults(contact_class_test)
target_link_libraries(contact_class_test PRIVATE lagr_sim lagr_sensors GTest::gtest_main)
target_compile_definitions(contact_class_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(contact_class_test LABELS scenes TIMEOUT 600)
add_executable(contact_class_slow_test contact_class_test.cc)
lagr_target_defaults(contact_class_slow_test)
target_link_libraries(contact_class_slow_test PRIVATE lagr_sim lagr_sensors GTest::gtest_main)
target_compile_definitions(contact_class_slow_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                           LAGR_SLOW_CONTACT_TEST)
lagr_gtest(contact_class_slow_test LABELS slow TIMEOUT 3600)
