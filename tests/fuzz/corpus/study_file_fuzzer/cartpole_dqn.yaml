# DQN on CartPole-v1: which settings reach a passing greedy check (20 greedy
# episodes, every one at 475 or more) in the fewest env steps? The study starts
# from the shipped tuned config. A greedy check every 2,000 steps replaces the
# tuned config's trigger, so the median pruner compares every trial at the
# same env steps; a run that never passes counts its whole budget (50,000).
name: cartpole-dqn-steps-to-solve
app: cartpole_dqn
config: tuned
sets: [check.every=2000, eval_episodes=20]
objective: checks.steps_to_solve
direction: minimize
seeds_per_trial: 3
trials: 60
sampler: tpe
pruner: median
fresh_seeds: 10
report: [checks.seconds_to_solve, eval_mean_return]
params:
  learning_rate.start: {type: float, low: 0.0003, high: 0.01, log: true}
  gamma: {type: float, low: 0.95, high: 0.999}
  batch_size: {type: categorical, choices: [32, 64, 128, 256]}
  train_freq: {type: categorical, choices: [1, 2, 4]}
  learning_starts: {type: int, low: 200, high: 5000, step: 100}
  target_update_interval: {type: int, low: 100, high: 2000, step: 50}
  epsilon.duration: {type: int, low: 1000, high: 20000, step: 1000}
  epsilon.end: {type: float, low: 0.0, high: 0.1}
  n_step: {type: categorical, choices: [1, 3, 5]}
