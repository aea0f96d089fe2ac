add_subdirectory(common)
add_subdirectory(rl_env)
add_subdirectory(frozen_lake)
add_subdirectory(cartpole_dqn)
add_subdirectory(lunar_lander)
add_subdirectory(continuous_control)
add_subdirectory(windy_mountain_car)
add_subdirectory(stock_trading)
add_subdirectory(multi_agent)
add_subdirectory(workshop)

# Every training app's run by name, for programs that run trials in-process.
add_library(rl_app_runs STATIC common/app_runs.cpp)
target_link_libraries(rl_app_runs PUBLIC rl_app_cartpole_dqn rl_app_continuous_control rl_app_frozen_lake rl_app_lunar_lander
                      rl_app_windy_mountain_car rl_app_stock_trading rl_app_multi_agent)
rl_target_warnings(rl_app_runs)
rl_target_torch_pch(rl_app_runs)

add_subdirectory(hyperparameter_study)
