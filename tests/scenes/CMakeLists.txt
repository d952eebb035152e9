# Procedural locales (scenes/): layout, geometry, meshes, appearance.
add_executable(scenes_test scene_test.cc mesh_test.cc appearance_test.cc)
lagr_target_defaults(scenes_test)
target_link_libraries(scenes_test PRIVATE lagr_scenes GTest::gtest_main)
target_compile_definitions(scenes_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(scenes_test LABELS scenes TIMEOUT 300)
