# What the apps share; each app adds its own shipped configs.
find_package(CLI11 REQUIRED)
add_library(rl_app_common STATIC app.cpp)
target_link_libraries(rl_app_common PUBLIC rl::core CLI11::CLI11)
rl_target_warnings(rl_app_common)
