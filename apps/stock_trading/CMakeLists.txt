# The run as a library (the workshop and tests link it too), and the executable.
add_library(rl_app_stock_trading STATIC
  position_policy.cpp run.cpp run_config.cpp trading_report.cpp walk_forward.cpp
  workshop_env.cpp)
target_link_libraries(rl_app_stock_trading PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_stock_trading)
rl_target_torch_pch(rl_app_stock_trading)
rl_ship_configs(rl_app_stock_trading stock_trading
  configs/walk_forward.yaml configs/workshop_env.yaml)

add_executable(stock_trading main.cpp)
target_link_libraries(stock_trading PRIVATE rl_app_stock_trading)
rl_target_warnings(stock_trading)
