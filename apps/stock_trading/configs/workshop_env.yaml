# DQN on the workshop's StockTradingEnv (exercise 6): its fixed path of 1,000
# prices (numpy seed 42), its rewards (the change of portfolio value, plus 1 for
# Hold while the 5-step trend is above 1 %). One episode is 999 steps; 100
# episodes of training, a greedy check on the path every 10 episodes.
env: WorkshopStockTrading-v0
dqn_envs: 1
dqn:
  total_steps: 100000
  gamma: 0.99
  hidden: [64, 64]
  learning_rate: 0.0005
  buffer_size: 50000
  learning_starts: 2000
  train_freq: 4
  batch_size: 64
  target_update_interval: 2000
  epsilon: {kind: linear, unit: step, start: 1.0, end: 0.05, duration: 50000}
check:
  episodes: 1
  every: 9990
  solved_return: 1.0e9
  stop_when_solved: false
eval_episodes: 1
fresh_paths: 100
threads: 1
