# Tabular Q-learning on slippery FrozenLake 4x4: which step size, discount and
# training length give the highest greedy success rate? Greedy checks of 500
# episodes every 5,000 training episodes feed the median pruner.
name: frozen-lake-slippery
app: frozen_lake
config: slippery_4x4
sets: [check.episodes=500, check.every=5000, check.stop_when_solved=false]
objective: success_rate
direction: maximize
seeds_per_trial: 2
trials: 40
sampler: tpe
pruner: median
params:
  alpha.start: {type: float, low: 0.01, high: 0.5, log: true}
  gamma: {type: float, low: 0.9, high: 0.9999}
  episodes: {type: int, low: 5000, high: 50000, step: 5000}
  tie_break: {type: categorical, choices: [first, random]}
