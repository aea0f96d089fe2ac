add_executable(workshop main.cpp)
target_link_libraries(workshop PRIVATE rl_app_common)
rl_target_warnings(workshop)
rl_ship_configs(workshop workshop)
# The exercises it runs.
add_dependencies(workshop frozen_lake cartpole_dqn lunar_lander windy_mountain_car)
