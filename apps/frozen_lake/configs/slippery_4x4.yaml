# Tuned for slippery FrozenLake-v1 (the default for that env). What makes the greedy
# policy match value iteration's: gamma close to 1, so that reaching the goal late
# still counts; epsilon falling linearly to 0.1 over the first half only, so every
# state-action keeps being tried (Q-learning is off-policy: exploring does not bias
# what it learns); and alpha decaying to 0.001, so the Q-values settle on their
# expectation over the slippery outcomes instead of chasing the last sample.
env: FrozenLake-v1
env_kwargs:
  is_slippery: true
algorithm: q_learning
episodes: 50000
alpha:
  kind: linear
  unit: episode
  start: 0.1
  end: 0.001
  duration: 50000
gamma: 0.999
epsilon:
  kind: linear
  unit: episode
  start: 1.0
  end: 0.1
  duration: 25000
tie_break: random
eval_episodes: 10000
