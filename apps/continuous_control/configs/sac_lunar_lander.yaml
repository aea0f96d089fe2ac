# SAC for LunarLander-v3 with continuous actions, after the RL Zoo's settings
# for LunarLanderContinuous (batch 256, learning rate 7.3e-4 falling linearly
# to 0, tau 0.01, one update per env step from step 10,000, gamma 0.99, the
# temperature tuned toward an entropy of -2, 500,000 steps) but with two
# 64-unit layers instead of 400 and 300: with the closed-form gradients an
# update then costs about a tenth as much. A greedy check of 20 episodes every
# 10,000 steps stops the run once their mean reaches 230, a margin over the
# task's 200 so that the 100-episode evaluation lands above it, or keeps the
# best policy.
env: LunarLander-v3
env_kwargs: {continuous: "true"}
algo: sac
num_envs: 1
hidden: [64, 64]
learning_rate:
  kind: linear
  unit: progress
  start: 0.00073
  end: 0
  duration: 1
total_steps: 500000
gamma: 0.99
buffer_size: 1000000
batch_size: 256
learning_starts: 10000
train_freq: 1
gradient_steps: 1
tau: 0.01
ent_coef: 1.0
learn_ent_coef: true
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 230
  criterion: mean
  every: 10000
