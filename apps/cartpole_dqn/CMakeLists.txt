# The run as a library (the hyperparameter study links it too), and the executable.
add_library(rl_app_cartpole_dqn STATIC run.cpp)
target_link_libraries(rl_app_cartpole_dqn PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_cartpole_dqn)
rl_target_torch_pch(rl_app_cartpole_dqn)
rl_ship_configs(rl_app_cartpole_dqn cartpole_dqn configs/tuned.yaml configs/workshop.yaml
                configs/rainbow.yaml configs/rainbow_acrobot.yaml configs/rainbow_lunar_lander.yaml)

add_executable(cartpole_dqn main.cpp)
target_link_libraries(cartpole_dqn PRIVATE rl_app_cartpole_dqn)
rl_target_warnings(cartpole_dqn)
