# The trial's products that the sensor models read (sim/timeline.h) and the interface of the
# robot's own pose estimate (sim/onboard_estimator.h): headers only, no MuJoCo.
add_library(lagr_timeline INTERFACE)
target_include_directories(lagr_timeline INTERFACE ${PROJECT_SOURCE_DIR})
# The trial in MuJoCo.
add_library(lagr_sim mujoco_env.cc lagr_model.cc vegetation.cc trial_controller.cc trial.cc labels.cc trial_summary.cc)
lagr_target_defaults(lagr_sim)
target_link_libraries(lagr_sim PUBLIC lagr_timeline lagr_scenes mujoco::mujoco)
