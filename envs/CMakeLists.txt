add_library(rl_envs
  cart_pole.cpp
  cart_pole_registration.cpp
  frozen_lake.cpp
  frozen_lake_registration.cpp
  lunar_lander.cpp
  lunar_lander_registration.cpp
  mountain_car.cpp
  mountain_car_registration.cpp
  registry.cpp
  windy_mountain_car.cpp
)
add_library(rl::envs ALIAS rl_envs)
set_target_properties(rl_envs PROPERTIES EXPORT_NAME envs)
# Envs are plain C++: they see only the torch-free core.
target_link_libraries(rl_envs PUBLIC rl::core PRIVATE box2d::box2d)
rl_target_warnings(rl_envs)
