add_library(lagr_sim mujoco_env.cc lagr_model.cc vegetation.cc trial_controller.cc trial.cc labels.cc trial_summary.cc)
lagr_target_defaults(lagr_sim)
target_link_libraries(lagr_sim PUBLIC lagr_scenes mujoco::mujoco)
