add_library(lagr_sensors odometry.cc trial_log_writer.cc simulate.cc dsp.cc proprio_synth.cc)
lagr_target_defaults(lagr_sensors)
target_link_libraries(lagr_sensors PUBLIC lagr_sim opencv_imgcodecs PkgConfig::SNDFILE Threads::Threads)
