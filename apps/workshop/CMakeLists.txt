# The report's two forms (Markdown and a page), and the executable that runs
# every exercise into it.
add_library(rl_app_workshop STATIC report.cpp)
target_link_libraries(rl_app_workshop PUBLIC fmt::fmt)
target_include_directories(rl_app_workshop PUBLIC ${PROJECT_SOURCE_DIR})
rl_target_warnings(rl_app_workshop)

add_executable(workshop main.cpp app_process.cpp exercises.cpp)
target_link_libraries(workshop PRIVATE rl_app_workshop rl_app_common)
rl_target_warnings(workshop)
rl_ship_configs(workshop workshop)
# The exercises it runs.
add_dependencies(workshop frozen_lake cartpole_dqn lunar_lander windy_mountain_car
                 hyperparameter_study stock_trading multi_agent continuous_control)
