# lagr_report: tables, figures and audio for people, from TrialLogs and experiment results
# (DESIGN.md report/): spectrograms and listening WAVs of proprioceptive signals, confusion
# matrices, signal tables, lidar-to-image projections, the experiments' output folders. Reads
# TrialLogs through lagr_perception only.
if(NOT TARGET PkgConfig::SNDFILE)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET GLOBAL sndfile)
endif()
add_library(lagr_report proprio_figures.cc spectrogram_render.cc signal_table.cc
            confusion_figure.cc extero_figures.cc experiment_report.cc)
lagr_target_defaults(lagr_report)
target_link_libraries(lagr_report
  PUBLIC lagr_core lagr_perception opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::SNDFILE)
