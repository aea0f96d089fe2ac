# SAC for Pendulum-v1, after the RL Zoo's settings for this task (20,000 steps,
# learning rate 1e-3, the rest Stable-Baselines3's defaults: tau 0.005, one
# update per env step from step 100, the temperature tuned toward an entropy
# of -1) but with two 64-unit layers instead of 256 and batches of 128 instead
# of 256: on seeds 0 and 1 both widths swing the pendulum up within
# 4,000-8,000 steps, and on seeds 0-4 batches of 128 did so as well as 256
# (every seed at -200 or better over 100 episodes; with 256, seed 0 ended at
# -203 once the closed-form gradients had changed its rounding) at about half
# the cost per update. A greedy check of 20 episodes every
# 2,000 steps stops the run once their mean reaches -160, or keeps the best
# policy.
env: Pendulum-v1
algo: sac
num_envs: 1
hidden: [64, 64]
learning_rate: 0.001
total_steps: 20000
gamma: 0.99
buffer_size: 300000
batch_size: 128
learning_starts: 100
train_freq: 1
gradient_steps: 1
tau: 0.005
ent_coef: 1.0
learn_ent_coef: true
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: -160
  criterion: mean
  every: 2000
