# REINFORCE with the options that make it land: 4 whole episodes per update
# (all under the same policy), a learned value baseline (the critic is fitted
# to the returns in the same step), the weights standardised over the batch,
# the loss averaged over steps, gradient clipping. Stops once the mean of the
# last 100 training returns reaches 200.
env: LunarLander-v3
algo: reinforce
num_envs: 4
reinforce:
  hidden: [128, 128]
  activation: relu
  orthogonal_init: true
  gamma: 0.99
  learning_rate: 0.002
  reward_to_go: true
  baseline: value
  normalize: true
  reduction: mean
  max_grad_norm: 0.5
  max_episodes: 20000
stop_window: 100
stop_mean_return: 200
eval_episodes: 100
threads: 1
