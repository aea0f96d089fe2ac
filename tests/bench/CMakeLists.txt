find_package(benchmark REQUIRED)
add_executable(rl_bench env_bench.cpp tabular_bench.cpp)
target_link_libraries(rl_bench PRIVATE rl::agents rl::envs benchmark::benchmark_main)
rl_target_warnings(rl_bench)
