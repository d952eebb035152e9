add_library(lagr_sensors odometry.cc trial_log_writer.cc simulate.cc proprio_synth.cc extero.cc)
lagr_target_defaults(lagr_sensors)
target_link_libraries(lagr_sensors PUBLIC lagr_sim opencv_imgcodecs PkgConfig::SNDFILE Threads::Threads)
# Cameras: headless OpenGL through OSMesa (llvmpipe), used only by camera.cc and gl_context.cc.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
target_sources(lagr_sensors PRIVATE camera.cc gl_context.cc)
target_link_libraries(lagr_sensors PRIVATE PkgConfig::OSMESA)
# Lidar: ray casting through Embree 3, used only by embree_caster.cc.
find_package(embree 3 REQUIRED)
target_sources(lagr_sensors PRIVATE ray_caster.cc embree_caster.cc brute_caster.cc lidar.cc lidar_ply.cc)
target_link_libraries(lagr_sensors PRIVATE embree)
