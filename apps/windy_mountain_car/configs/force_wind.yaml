# The better exercise: wind as a force in units of the engine's push, in gusts
# that last about 10 steps (gust_persistence 0.9), on MountainCar-v0's physics,
# with the sparse reward (-1 per step) and its random start. The car feels the
# wind (observe_wind): without it the gusts make the state non-Markov and the
# learned policy stays a few points below the heuristic's success rate (87-93%
# vs 95-97% at strengths 0.75-1.5, measured). The agent is tile-coded
# Sarsa(lambda) over (position, velocity, wind), the wind tiled over +-3 of its
# standard deviations, with a smaller step size for the noisier returns.
# Rewarded for speed, the agent is faster on average than the heuristic but
# misses the 200-step limit a little more often in strong gusts; learning
# time-outs as failures (timeout_penalty: 400) closed that gap at strength 1
# on one seed but widened it elsewhere (measured over seeds 0-2), so it is off.
# 10,000 episodes with checks of 500 episodes (less luck in picking the best
# policy than 5,000 with checks of 100) narrowed the gap at strong gusts.
# --sweep trains at each strength of sweep_strengths.
env: WindyMountainCar-v0
env_kwargs:
  wind: force
  gust_persistence: 0.9
  reward: sparse
  random_start: true
  wind_strength: 1.0
  observe_wind: true
tiles: 8
tilings: 8
alpha: 0.1
lambda: 0.95
gamma: 1.0
timeout_penalty: 0
epsilon: 0.0
epsilon_end: 0.0
episodes: 10000
check_every: 100
check_episodes: 500
eval_episodes: 1000
sweep_strengths: [0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
