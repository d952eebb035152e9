# The hardware-agnostic perception core. It reads TrialLogs through triallog/ only and must not
# link MuJoCo, Embree, OSMesa, nor sim/, scenes/, sensors/, pipeline/ (DESIGN.md boundary 1):
# checked at configure time below and by tests/perception/check_boundary.sh.
# The classifier (perception/classifier.h): one file per job.
set(_lagr_classifier_sources balancing.cc whitening.cc classifier_nodes.cc svm_solver.cc
    dag_training.cc dag.cc model_io.cc)
add_library(lagr_perception features.cc metrics.cc mode_filter.cc ${_lagr_classifier_sources})
lagr_target_defaults(lagr_perception)
target_link_libraries(lagr_perception PUBLIC lagr_triallog lagr_core lagr_scenarios yaml-cpp)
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

get_target_property(_lagr_perception_libs lagr_perception LINK_LIBRARIES)
foreach(_lib IN LISTS _lagr_perception_libs)
  if(_lib MATCHES "mujoco|embree|OSMesa|osmesa|sndfile|lagr_sim|lagr_scenes|lagr_sensors|lagr_pipeline")
    message(FATAL_ERROR "perception/ must not link ${_lib} (DESIGN.md boundary 1)")
  endif()
endforeach()
