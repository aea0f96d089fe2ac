add_library(rl_envs
  classic_control/cart_pole.cpp
  classic_control/cart_pole_render.cpp
  classic_control/flipped_picture.cpp
  classic_control/mountain_car_picture.cpp
  classic_control/windy_mountain_car_render.cpp
  classic_control/pendulum_render.cpp
  classic_control/acrobot_render.cpp
  toy_text/frozen_lake_render.cpp
  classic_control/cart_pole_registration.cpp
  toy_text/frozen_lake.cpp
  toy_text/frozen_lake_registration.cpp
  box2d/lunar_lander.cpp
  box2d/lunar_lander_render.cpp
  box2d/lunar_lander_registration.cpp
  classic_control/mountain_car.cpp
  classic_control/mountain_car_registration.cpp
  classic_control/acrobot.cpp
  classic_control/acrobot_registration.cpp
  classic_control/pendulum.cpp
  classic_control/pendulum_registration.cpp
  registry.cpp
  classic_control/windy_mountain_car.cpp
  finance/market_data.cpp
  finance/workshop_stock_trading.cpp
  finance/finance_registration.cpp
  finance/stock_trading.cpp
  finance/trading_chart.cpp
  finance/performance.cpp
  finance/backtest.cpp
  multi_agent/coop_goal.cpp
  multi_agent/grid_picture.cpp
  multi_agent/level_based_foraging.cpp
  multi_agent/message_channel.cpp
  multi_agent/multi_agent_registration.cpp
)
add_library(rl::envs ALIAS rl_envs)
set_target_properties(rl_envs PROPERTIES EXPORT_NAME envs)
# Envs are plain C++: they see only the torch-free core.
target_link_libraries(rl_envs PUBLIC rl::core PRIVATE box2d::box2d)
rl_target_warnings(rl_envs)
# StockTrading-v0's default data: the S&P 500 monthly file shipped in data/.
target_compile_definitions(rl_envs PRIVATE RL_MARKET_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
