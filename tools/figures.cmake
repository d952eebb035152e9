# lagr_figures: figures and audio of proprioceptive signals for people (lagrsim spectrogram,
# lagrsim listen). Reads and writes audio through lagr_triallog (its one libsndfile wrapper). Included from
# tools/CMakeLists.txt (and from tests/tools/CMakeLists.txt; the second include is a no-op).
if(TARGET lagr_figures)
  return()
endif()
add_library(lagr_figures ${PROJECT_SOURCE_DIR}/tools/proprio_figures.cc ${PROJECT_SOURCE_DIR}/tools/signal_table.cc
            ${PROJECT_SOURCE_DIR}/tools/confusion_figure.cc ${PROJECT_SOURCE_DIR}/tools/extero_figures.cc)
lagr_target_defaults(lagr_figures)
target_link_libraries(lagr_figures
  PUBLIC lagr_perception lagr_triallog opencv_core opencv_imgproc opencv_imgcodecs)
