# The run as a library (the hyperparameter study links it too), and the executable.
add_library(rl_app_continuous_control STATIC run.cpp)
target_link_libraries(rl_app_continuous_control PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_continuous_control)
rl_target_torch_pch(rl_app_continuous_control)
rl_ship_configs(rl_app_continuous_control continuous_control configs/sac_pendulum.yaml
  configs/td3_pendulum.yaml configs/ddpg_pendulum.yaml configs/td3_mountain_car.yaml
  configs/sac_lunar_lander.yaml configs/td3_lunar_lander.yaml)

add_executable(continuous_control main.cpp)
target_link_libraries(continuous_control PRIVATE rl_app_continuous_control)
rl_target_warnings(continuous_control)
