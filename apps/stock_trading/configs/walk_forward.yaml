# The walk-forward on the S&P 500 by month since 1871 (the default). Each test
# decade from the 1950s to the 2020s (the last one to the file's end) gets its
# own agents, trained on every month before the decade that precedes it, in
# random 10-year episodes, and selected on that preceding decade: each run keeps
# its best validation check, and the seed with the best validation growth
# trades the test decade. Costs: 0.1 % of the traded value.
env: StockTrading-v0
algos: dqn,ppo
seeds: 5
test_years: [1950, 1960, 1970, 1980, 1990, 2000, 2010, 2020]
fold_years: 10
validation_years: 10
window: 120
ppo_positions: discrete
dqn_envs: 4
ppo_envs: 8
# DQN: a short horizon (rewards are monthly log returns), 30k steps.
dqn:
  total_steps: 30000
  gamma: 0.9
  hidden: [64, 64]
  learning_rate: 0.0005
  buffer_size: 30000
  learning_starts: 1000
  train_freq: 4
  batch_size: 64
  target_update_interval: 1000
  epsilon: {kind: linear, unit: step, start: 1.0, end: 0.05, duration: 15000}
# PPO: 8 envs x 120 steps per rollout, 60k steps.
ppo:
  total_steps: 60000
  n_steps: 120
  gamma: 0.9
  gae_lambda: 0.95
  hidden: [64, 64]
  ent_coef: 0.01
  normalize_reward: true
check:
  episodes: 1
  every: 2000
  solved_return: 1.0e9
  stop_when_solved: false
eval_episodes: 1
bootstrap_block: 12
bootstrap_resamples: 2000
threads: 1
