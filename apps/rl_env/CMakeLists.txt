add_executable(rl_env main.cpp)
target_link_libraries(rl_env PRIVATE rl::envs rl_app_common)
rl_target_warnings(rl_env)
rl_ship_configs(rl_env rl_env)  # none: it only inspects envs
