# REINFORCE exactly as the workshop's Python: one episode per update, the
# discounted return from each step (gamma 0.99) standardised over the episode,
# loss summed over the steps, Adam at 1e-3, a 128x128 ReLU policy with
# PyTorch's default initialisation, up to 1000 episodes, stopping once the mean
# of the last 50 training returns reaches 200. (The workshop tests that mean
# every 50 episodes; here it is tested after every episode.)
env: LunarLander-v3
algo: reinforce
num_envs: 1
hidden: [128, 128]
activation: relu
orthogonal_init: false
gamma: 0.99
learning_rate: 0.001
reward_to_go: true
baseline: none
normalize: true
reduction: sum
max_episodes: 1000
stop_window: 50
stop_mean_return: 200
eval_episodes: 100
threads: 1
