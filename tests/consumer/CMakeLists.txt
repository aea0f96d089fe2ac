# A project of somebody else's: it finds the installed rl package and subclasses
# one of its agents.
cmake_minimum_required(VERSION 3.22)
project(rl_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(rl 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rl::agents rl::envs)
