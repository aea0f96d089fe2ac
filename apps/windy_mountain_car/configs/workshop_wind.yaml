# The workshop's WindyMountainCar at the wind of its own test (0.05, added to
# the velocity), its progress reward, 200 steps; tile-coded Sarsa(lambda).
env: WindyMountainCar-v0
env_kwargs:
  wind_strength: 0.05
tiles: 8
tilings: 8
alpha: 0.5
lambda: 0.9
gamma: 1.0
epsilon: 0.1
epsilon_end: 0.0
epsilon_decay_episodes: 500
episodes: 1000
check:  # greedy checks every 50 episodes; the one that reaches the goal most often is kept
  episodes: 100
  every: 50
  rank: goal
  stop_when_solved: false
eval_episodes: 1000
