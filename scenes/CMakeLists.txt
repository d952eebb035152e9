add_library(lagr_scenes scene.cc random_fields.cc top_view.cc mesh.cc)
lagr_target_defaults(lagr_scenes)
target_link_libraries(lagr_scenes PUBLIC lagr_scenarios opencv_core opencv_imgproc)
target_include_directories(lagr_scenes SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Procedural textures and colours of a locale's appearance (the cameras' input).
target_sources(lagr_scenes PRIVATE appearance.cc)
