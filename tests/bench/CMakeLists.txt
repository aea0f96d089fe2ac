find_package(benchmark REQUIRED)
add_executable(rl_bench dqn_bench.cpp env_bench.cpp ppo_bench.cpp render_bench.cpp actor_critic_bench.cpp
                        study_bench.cpp tabular_bench.cpp)
target_link_libraries(rl_bench PRIVATE rl::agents rl::envs benchmark::benchmark_main)
rl_target_warnings(rl_bench)
rl_target_torch_pch(rl_bench)

# Ablations: variants of an app config on the same seeds, compared with intervals.
add_executable(rl_ablation ablation.cpp)
target_link_libraries(rl_ablation PRIVATE rl_app_hyperparameter_study)
rl_target_warnings(rl_ablation)
