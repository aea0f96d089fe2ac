add_executable(windy_mountain_car main.cpp policy_score.cpp ppo_learner.cpp)
target_link_libraries(windy_mountain_car PRIVATE rl::agents rl::envs rl_app_common)
rl_target_warnings(windy_mountain_car)
rl_ship_configs(windy_mountain_car windy_mountain_car
  configs/workshop_wind.yaml
  configs/mountain_car.yaml
  configs/force_wind.yaml
)
