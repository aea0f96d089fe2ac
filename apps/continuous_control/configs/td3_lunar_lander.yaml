# TD3 for LunarLander-v3 with continuous actions, after the RL Zoo's settings
# for LunarLanderContinuous (learning rate 1e-3, gamma 0.98, a 200,000-step
# buffer, learning from step 10,000, Gaussian exploration noise of 0.1,
# 300,000 steps; the rest Stable-Baselines3's TD3 defaults: batch 256, tau
# 0.005, actor and targets every 2nd update, target noise 0.2 clipped at 0.5)
# but with two 64-unit layers instead of 400 and 300, and one update per env
# step instead of the zoo's as many updates as the episode had steps at each
# episode's end (the same number of updates, spread out). A greedy check of 20
# episodes every 10,000 steps stops the run once their mean reaches 230, a
# margin over the task's 200, or keeps the best policy.
env: LunarLander-v3
env_kwargs: {continuous: "true"}
algo: td3
num_envs: 1
hidden: [64, 64]
learning_rate: 0.001
total_steps: 300000
gamma: 0.98
buffer_size: 200000
batch_size: 256
learning_starts: 10000
train_freq: 1
gradient_steps: 1
tau: 0.005
policy_delay: 2
target_policy_noise: 0.2
target_noise_clip: 0.5
action_noise: 0.1
action_noise_type: normal
twin_critics: true
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 230
  criterion: mean
  every: 10000
