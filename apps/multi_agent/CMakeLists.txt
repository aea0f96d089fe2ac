# The run as a library, and the executable.
add_library(rl_app_multi_agent STATIC run.cpp run_config.cpp algorithms.cpp episode.cpp)
target_link_libraries(rl_app_multi_agent PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_multi_agent)
rl_target_torch_pch(rl_app_multi_agent)
rl_ship_configs(rl_app_multi_agent multi_agent configs/workshop.yaml configs/communication.yaml
                configs/foraging.yaml configs/communication_mappo.yaml)

add_executable(multi_agent main.cpp)
target_link_libraries(multi_agent PRIVATE rl_app_multi_agent)
rl_target_warnings(multi_agent)
