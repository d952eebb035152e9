# The sensor models only: spec and inputs in, products out, no file I/O (the TrialLog's types
# come from triallog/; pipeline/ writes the products). From sim/ only the header-only
# lagr_timeline: the sensors never see MuJoCo.
add_library(lagr_sensors odometry.cc proprio_synth.cc proprio_excitation.cc proprio_transducer.cc proprio_transfer.cc proprio_reference.cc)
lagr_target_defaults(lagr_sensors)
target_link_libraries(lagr_sensors PUBLIC lagr_timeline lagr_scenes lagr_triallog lagr_core Threads::Threads)
# Cameras: headless OpenGL through OSMesa (llvmpipe), used only by camera*.cc and gl_context.cc.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
target_sources(lagr_sensors PRIVATE camera.cc camera_gl.cc camera_post.cc camera_scene.cc gl_context.cc)
target_link_libraries(lagr_sensors PRIVATE PkgConfig::OSMESA)
# Lidar: ray casting through Embree 3, used only by embree_caster.cc.
find_package(embree 3 REQUIRED)
target_sources(lagr_sensors PRIVATE ray_caster.cc embree_caster.cc brute_caster.cc lidar.cc)
target_link_libraries(lagr_sensors PRIVATE embree)
