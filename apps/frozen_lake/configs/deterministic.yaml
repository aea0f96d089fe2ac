# Tuned for deterministic maps: the workshop's settings with two fixes, epsilon
# decayed per episode (so exploration lasts until rewards have been seen) and
# random tie-breaking among equal Q-values (so an untrained state is a random walk,
# not a walk into the left wall).
env: FrozenLake-v1
env_kwargs:
  is_slippery: false
algorithm: q_learning
episodes: 1000
alpha:
  kind: constant
  start: 0.1
gamma: 0.99
epsilon:
  kind: exponential
  unit: episode
  start: 1.0
  end: 0.01
  decay: 0.99
tie_break: random
eval_episodes: 10000
