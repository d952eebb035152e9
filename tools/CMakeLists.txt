add_executable(lagrsim lagrsim_main.cc)
lagr_target_defaults(lagrsim)
target_link_libraries(lagrsim PRIVATE lagr_scenarios lagr_scenes lagr_sensors opencv_imgcodecs Threads::Threads)
