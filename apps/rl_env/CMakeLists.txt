add_executable(rl_env main.cpp)
find_package(CLI11 REQUIRED)
target_link_libraries(rl_env PRIVATE rl::envs CLI11::CLI11)
rl_target_warnings(rl_env)
