add_executable(lunar_lander main.cpp)
target_link_libraries(lunar_lander PRIVATE rl::agents rl::envs rl_app_common)
rl_target_warnings(lunar_lander)
rl_target_torch_pch(lunar_lander)
rl_ship_configs(lunar_lander
  configs/ppo.yaml configs/ppo_cartpole.yaml
  configs/a2c.yaml configs/a2c_cartpole.yaml
  configs/reinforce.yaml configs/reinforce_workshop.yaml)
