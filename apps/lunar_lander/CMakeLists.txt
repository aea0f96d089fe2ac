# The run as a library (the hyperparameter study links it too), and the executable.
add_library(rl_app_lunar_lander STATIC run.cpp)
target_link_libraries(rl_app_lunar_lander PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_lunar_lander)
rl_target_torch_pch(rl_app_lunar_lander)
rl_ship_configs(rl_app_lunar_lander lunar_lander
  configs/ppo.yaml configs/ppo_cartpole.yaml
  configs/a2c.yaml configs/a2c_cartpole.yaml
  configs/reinforce.yaml configs/reinforce_workshop.yaml)

add_executable(lunar_lander main.cpp)
target_link_libraries(lunar_lander PRIVATE rl_app_lunar_lander)
rl_target_warnings(lunar_lander)
