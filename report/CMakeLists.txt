# lagr_report: tables, figures and audio for people, from TrialLogs and experiment results
# (DESIGN.md report/): spectrograms and listening WAVs of proprioceptive signals, confusion
# matrices, signal tables, lidar-to-image projections, the experiments' output folders. Reads
# TrialLogs (and writes audio) through lagr_triallog only.
add_library(lagr_report proprio_figures.cc spectrogram_render.cc signal_table.cc
            confusion_figure.cc extero_figures.cc experiment_report.cc
            registration_figures.cc vision_report.cc html_report.cc)
# The semantic terrain map as map_server YAML + class-index PNG + colour PNG.
target_sources(lagr_report PRIVATE terrain_map_io.cc)
lagr_target_defaults(lagr_report)
target_link_libraries(lagr_report
  PUBLIC lagr_core lagr_triallog lagr_perception opencv_core opencv_imgproc opencv_imgcodecs)
