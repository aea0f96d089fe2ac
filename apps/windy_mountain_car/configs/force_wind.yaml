# The better exercise: wind as a force in units of the engine's push, in gusts
# that last about 10 steps (gust_persistence 0.9), on MountainCar-v0's physics,
# with the sparse reward (-1 per step) and its random start. The car feels the
# wind (observe_wind): without it the gusts make the state non-Markov.
#
# The learner is PPO (algo: ppo), after the RL Zoo's MountainCar-v0 settings:
# 16 envs x 16 steps, minibatches of 256, gamma 0.99, GAE lambda 0.98, lr 3e-4
# annealed to 0, normalised observations and rewards, 1M steps (about 13 s);
# but 10 epochs per rollout, not 4: with 4 it matched the heuristic's success
# but took more steps than it in light winds (124-131 vs 117-119 at 0-0.25).
# Tile-coded Sarsa(lambda) (algo: tile_sarsa, the settings below)
# stays within two standard errors of the heuristic up to strength 1.25 but is
# 2-2.6 points below it at 1.5 on seeds 0-2, and four times the training, other
# step sizes, lambdas or finer tiles did not close that (measured).
# --sweep trains at each strength of sweep_strengths.
env: WindyMountainCar-v0
env_kwargs:
  wind: force
  gust_persistence: 0.9
  reward: sparse
  random_start: true
  wind_strength: 1.0
  observe_wind: true
algo: ppo
ppo:
  num_envs: 16
  n_steps: 16
  total_steps: 1000000
  gamma: 0.99
  gae_lambda: 0.98
  learning_rate:  # linear over the run
    kind: linear
    unit: progress
    start: 0.0003
    end: 0.0
  n_epochs: 10
  batch_size: 256
  clip_range: 0.2
  ent_coef: 0.0
  normalize_reward: true
# tile_sarsa's settings: 10,000 episodes. Its greedy checks (500 episodes every
# 100, the one that reaches the goal most often kept) are off here because
# check.every counts the learner's unit, env steps for PPO; with algo=tile_sarsa
# add --set check.episodes=500 --set check.every=100 --set check.rank=goal
# --set check.stop_when_solved=false.
tiles: 8
tilings: 8
alpha: 0.1
lambda: 0.95
gamma: 1.0
timeout_penalty: 0
epsilon: 0.0
epsilon_end: 0.0
episodes: 10000
eval_episodes: 1000
sweep_strengths: [0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
