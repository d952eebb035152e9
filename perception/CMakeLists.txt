# The hardware-agnostic perception core. It must not link MuJoCo, Embree, OSMesa, nor sim/,
# scenes/, sensors/ (DESIGN.md boundary 1): checked at configure time below and by a test.
# The classifier (perception/classifier.h): one file per job.
set(_lagr_classifier_sources balancing.cc whitening.cc classifier_nodes.cc svm_solver.cc
    dag_training.cc dag.cc model_io.cc)
add_library(lagr_perception trial_log.cc features.cc metrics.cc mode_filter.cc
            ${_lagr_classifier_sources})
lagr_target_defaults(lagr_perception)
target_link_libraries(lagr_perception PUBLIC lagr_scenarios yaml-cpp)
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

# Proprioceptive signals (proprio/*.wav): libsndfile.
if(NOT TARGET PkgConfig::SNDFILE)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET GLOBAL sndfile)
endif()
target_sources(lagr_perception PRIVATE proprio_io.cc)
target_link_libraries(lagr_perception PUBLIC PkgConfig::SNDFILE)
# Lidar clouds (lidar/stop_NNN.ply, truth/lidar/): our own PLY reader, no dependency.
target_sources(lagr_perception PRIVATE lidar_io.cc)
# Camera calibration (trial.yaml `calibration:`) and cv::projectPoints: OpenCV calib3d.
target_sources(lagr_perception PRIVATE calibration.cc)
target_link_libraries(lagr_perception PUBLIC opencv_calib3d)

get_target_property(_lagr_perception_libs lagr_perception LINK_LIBRARIES)
foreach(_lib IN LISTS _lagr_perception_libs)
  if(_lib MATCHES "mujoco|embree|OSMesa|osmesa|lagr_sim|lagr_scenes|lagr_sensors")
    message(FATAL_ERROR "perception/ must not link ${_lib} (DESIGN.md boundary 1)")
  endif()
endforeach()
