# TD3 for Pendulum-v1, after the RL Zoo's settings for this task (20,000 steps,
# learning rate 1e-3, gamma 0.98, Gaussian exploration noise of 0.1), the rest
# Stable-Baselines3's TD3 defaults (batch 256, tau 0.005, an update per env
# step from step 100, actor and targets every 2nd update, target noise 0.2
# clipped at 0.5), with two 64-unit layers instead of 400 and 300, as the SAC
# config has. A greedy check of 20 episodes every 2,000 steps stops the run
# once their mean reaches -160, or keeps the best policy.
env: Pendulum-v1
algo: td3
num_envs: 1
hidden: [64, 64]
learning_rate: 0.001
total_steps: 20000
gamma: 0.98
buffer_size: 300000
batch_size: 256
learning_starts: 100
train_freq: 1
gradient_steps: 1
tau: 0.005
policy_delay: 2
target_policy_noise: 0.2
target_noise_clip: 0.5
action_noise: 0.1
twin_critics: true
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: -160
  criterion: mean
  every: 2000
