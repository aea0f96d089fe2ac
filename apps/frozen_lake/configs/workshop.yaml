# The workshop's own settings (exercise 1): Q-learning, alpha 0.1, gamma 0.99,
# epsilon 1.0 decaying by x0.995 per *step* to 0.01, 2000 episodes, deterministic
# 4x4, numpy's argmax (first index) among equal Q-values. Epsilon reaches its floor
# after 919 steps, before the first reward, and the greedy action of an all-zero
# row is Left: the agent never reaches the goal. Kept to show exactly that.
env: FrozenLake-v1
env_kwargs:
  is_slippery: false
algorithm: q_learning
episodes: 2000
alpha:
  kind: constant
  start: 0.1
gamma: 0.99
epsilon:
  kind: exponential
  unit: step
  start: 1.0
  end: 0.01
  decay: 0.995
tie_break: first
eval_episodes: 10000
