# The run as a library (the hyperparameter study links it too), and the executable.
add_library(rl_app_windy_mountain_car STATIC run.cpp run_config.cpp policy_score.cpp ppo_learner.cpp)
target_link_libraries(rl_app_windy_mountain_car PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_windy_mountain_car)
rl_ship_configs(rl_app_windy_mountain_car windy_mountain_car
  configs/workshop_wind.yaml
  configs/mountain_car.yaml
  configs/force_wind.yaml
)

add_executable(windy_mountain_car main.cpp)
target_link_libraries(windy_mountain_car PRIVATE rl_app_windy_mountain_car)
rl_target_warnings(windy_mountain_car)
