# DDPG for Pendulum-v1: the TD3 config with TD3's three changes switched off
# (one critic, the actor updated at every step, no target-policy noise), as
# Stable-Baselines3 defines DDPG; RL Zoo's DDPG Pendulum settings otherwise
# (learning rate 1e-3, Gaussian exploration noise 0.1, gamma 0.98), with two
# 64-unit layers. Greedy checks as for TD3.
env: Pendulum-v1
algo: ddpg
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
policy_delay: 1
target_policy_noise: 0.0
action_noise: 0.1
twin_critics: false
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: -160
  criterion: mean
  every: 2000
