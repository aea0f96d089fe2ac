add_library(rl_agents
  a2c.cpp
  actor_critic.cpp
  fast_actor_critic.cpp
  fast_tanh.cpp
  dqn.cpp
  learner_checkpoint.cpp
  planning.cpp
  policy_export.cpp
  ppo.cpp
  reinforce.cpp
  q_network.cpp
  q_policy_export.cpp
  q_table_file.cpp
  tabular_agent.cpp
  tabular_evaluation.cpp
  tabular_factory.cpp
  td_control.cpp
  tile_coder.cpp
  tile_sarsa.cpp
  torch_runtime.cpp
)
add_library(rl::agents ALIAS rl_agents)
set_target_properties(rl_agents PROPERTIES EXPORT_NAME agents)
target_link_libraries(rl_agents PUBLIC rl::torch)
rl_target_warnings(rl_agents)
rl_target_torch_pch(rl_agents)
