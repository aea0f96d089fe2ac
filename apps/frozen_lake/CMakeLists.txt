# The run as a library (the hyperparameter study links it too), and the executable.
add_library(rl_app_frozen_lake STATIC run.cpp diagnose.cpp report.cpp run_config.cpp)
target_link_libraries(rl_app_frozen_lake PUBLIC rl::agents rl::envs rl_app_common)
rl_target_warnings(rl_app_frozen_lake)
rl_ship_configs(rl_app_frozen_lake frozen_lake
  configs/workshop.yaml
  configs/deterministic.yaml
  configs/slippery_4x4.yaml
  configs/slippery_8x8.yaml
)

add_executable(frozen_lake main.cpp)
target_link_libraries(frozen_lake PRIVATE rl_app_frozen_lake)
rl_target_warnings(frozen_lake)
