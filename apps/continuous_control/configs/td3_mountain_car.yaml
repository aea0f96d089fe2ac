# TD3 for MountainCarContinuous-v0: Stable-Baselines3's TD3 defaults (lr 1e-3,
# batch 256, tau 0.005, an update per env step from step 100, actor and
# targets every 2nd update, target noise 0.2 clipped at 0.5) with two 64-unit
# layers (RL Zoo: 400 and 300) and parameter-space exploration noise in place
# of the zoo's Ornstein-Uhlenbeck action noise. The reward is -0.1 a^2 a step
# and 100 at the flag: noise added to the actions, independent or as the
# zoo's random walk (sigma 0.5), jiggles the car in place, and a policy that
# has never reached the flag learns to stand still (seed 0 with the zoo's
# noise: no episode reached the flag in 100,000 steps). Perturbed weights make
# the exploration depend on the state and hold for a whole episode, which can
# rock the car up the hill: the perturbation is adapted so that its actions
# differ from the actor's by 0.5 (root mean square, in [-1, 1] units; with
# 0.2, seeds 1 and 3 never reached the flag in 100,000 steps). A
# greedy check of 20 episodes every 5,000 steps stops the run once their mean
# reaches 90 (the task's "solved").
env: MountainCarContinuous-v0
algo: td3
num_envs: 1
hidden: [64, 64]
learning_rate: 0.001
total_steps: 100000
gamma: 0.99
buffer_size: 300000
batch_size: 256
learning_starts: 100
train_freq: 1
gradient_steps: 1
tau: 0.005
policy_delay: 2
target_policy_noise: 0.2
target_noise_clip: 0.5
action_noise: 0.5
action_noise_type: parameter
parameter_noise_interval: 50
twin_critics: true
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 90
  criterion: mean
  every: 5000
