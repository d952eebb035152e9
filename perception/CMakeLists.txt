# The hardware-agnostic perception core. It reads TrialLogs through triallog/ only and must not
# link MuJoCo, Embree, OSMesa, nor sim/, scenes/, scenarios/, sensors/, pipeline/ (DESIGN.md
# boundary 1; it links only lagr_core, lagr_triallog and third-party libraries):
# checked at configure time below and by tests/perception/check_boundary.sh.
# The classifier (perception/classifier.h): one file per job.
set(_lagr_classifier_sources balancing.cc whitening.cc classifier_nodes.cc svm_solver.cc
    dag_training.cc dag.cc model_io.cc)
add_library(lagr_perception features.cc metrics.cc mode_filter.cc ${_lagr_classifier_sources})
lagr_target_defaults(lagr_perception)
target_link_libraries(lagr_perception PUBLIC lagr_triallog lagr_core yaml-cpp)
# Window features: cv::dft (OpenCV core only).
target_link_libraries(lagr_perception PUBLIC opencv_core)
target_include_directories(lagr_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Classifier nodes: libsvm (Debian libsvm-dev, <libsvm/svm.h>); threads for parallel training.
target_link_libraries(lagr_perception PUBLIC svm Threads::Threads)
# Lets the kernel-matrix loops (branch-free exp, perception/classifier_internal.h) vectorise;
# changes no value. On every classifier file, so the shared inline kernel is compiled alike.
set_source_files_properties(${_lagr_classifier_sources} PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

# Clock synchronisation from the mallet bangs; labelled windows and their feature cache.
target_sources(lagr_perception PRIVATE clock_sync.cc onset_detection.cc clock_fit.cc dataset.cc
               proprio_experiment.cc)
# Cross-validated proprio experiments over pooled logs (proprio.protocol).
target_sources(lagr_perception PRIVATE cross_validation.cc)
# The experiment-suite language (SPEC.md §7, §9), read through core/config_io.h.
target_sources(lagr_perception PRIVATE experiment_suite.cc)
# Image-patch features (thesis §6.1).
target_sources(lagr_perception PRIVATE patch_features.cc)
# Registration of windows, lidar points and images (thesis §4.1-§4.2); the vision experiments.
target_sources(lagr_perception PRIVATE registration.cc vision_experiment.cc)
# The semantic terrain map (issue 11 item 5).
target_sources(lagr_perception PRIVATE terrain_map.cc)
# Patch features (thesis §6.1): the Gabor bank (OpenCV imgproc) and the VAE. Only vae_net.cc sees
# libtorch, in the plugin lagr_vae_torch that the host side (vae_plugin.cc, library
# lagr_perception_vae, no torch) loads with dlopen on first use (perception/vae_plugin.h), so
# nothing else links or maps libtorch (tests/perception/no_torch.sh checks).
target_sources(lagr_perception PRIVATE gabor.cc vae.cc)
target_link_libraries(lagr_perception PUBLIC opencv_imgproc)
add_library(lagr_vae_torch MODULE vae_net.cc)
lagr_target_defaults(lagr_vae_torch)
# Only the C entry point is exported: the static copies of lagr_core (ParallelFor, Rng: no state)
# and everything else stay private to the plugin.
set_target_properties(lagr_vae_torch PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                VISIBILITY_INLINES_HIDDEN ON)
target_link_options(lagr_vae_torch PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
target_link_libraries(lagr_vae_torch PRIVATE lagr_core torch ${CMAKE_DL_LIBS})
add_library(lagr_perception_vae STATIC vae_plugin.cc)
lagr_target_defaults(lagr_perception_vae)
target_link_libraries(lagr_perception_vae PUBLIC lagr_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(lagr_perception_vae
                           PRIVATE LAGR_VAE_PLUGIN_BUILD_PATH="$<TARGET_FILE:lagr_vae_torch>")
# Whatever links the host side gets the plugin built too.
add_dependencies(lagr_perception_vae lagr_vae_torch)
target_link_libraries(lagr_perception PUBLIC lagr_perception_vae)

get_target_property(_lagr_perception_libs lagr_perception LINK_LIBRARIES)
foreach(_lib IN LISTS _lagr_perception_libs)
  if(_lib MATCHES "mujoco|embree|OSMesa|osmesa|sndfile")
    message(FATAL_ERROR "perception/ must not link ${_lib} (DESIGN.md boundary 1)")
  endif()
  # Of ours, only the core and the TrialLog format (DESIGN.md folders).
  if(_lib MATCHES "^lagr_" AND NOT _lib MATCHES "^lagr_(core|triallog|perception_vae)$")
    message(FATAL_ERROR "perception/ must link only lagr_core and lagr_triallog of ours, not ${_lib}")
  endif()
endforeach()
