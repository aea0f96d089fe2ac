add_executable(frozen_lake main.cpp diagnose.cpp report.cpp run_config.cpp)
target_link_libraries(frozen_lake PRIVATE rl::agents rl::envs rl_app_common)
rl_target_warnings(frozen_lake)
rl_ship_configs(frozen_lake
  configs/workshop.yaml
  configs/deterministic.yaml
  configs/slippery_4x4.yaml
  configs/slippery_8x8.yaml
)
