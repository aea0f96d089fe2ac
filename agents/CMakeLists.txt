add_library(rl_agents
  policy_gradient/a2c.cpp
  policy_gradient/policy_gradient_agent.cpp
  policy_gradient/rollout_agent.cpp
  policy_gradient/actor_critic.cpp
  policy_gradient/fast_actor_critic.cpp
  policy_gradient/fast_tanh.cpp
  value_based/dqn.cpp
  learner_checkpoint.cpp
  tabular/planning.cpp
  policy_gradient/policy_export.cpp
  policy_gradient/ppo.cpp
  policy_gradient/reinforce.cpp
  value_based/q_network.cpp
  value_based/q_policy_export.cpp
  tabular/q_table_file.cpp
  tabular/tabular_agent.cpp
  tabular/tabular_evaluation.cpp
  tabular/tabular_factory.cpp
  tabular/td_control.cpp
  linear/tile_coder.cpp
  linear/tile_sarsa.cpp
  off_policy_agent.cpp
  torch_generator.cpp
  training/episodic_trainee.cpp
  training/tabular_trainee.cpp
  training/iql_trainee.cpp
  multi_agent/independent_q_learning.cpp
  training/tile_sarsa_trainee.cpp
  training/trainees.cpp
  torch_runtime.cpp
)
add_library(rl::agents ALIAS rl_agents)
set_target_properties(rl_agents PROPERTIES EXPORT_NAME agents)
target_link_libraries(rl_agents PUBLIC rl::torch)
rl_target_warnings(rl_agents)
rl_target_torch_pch(rl_agents)
