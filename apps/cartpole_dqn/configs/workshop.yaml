# The workshop's own DQN settings: hidden 128 (two layers), lr 1e-3, gamma 0.99,
# epsilon 1.0 decaying x0.995 per step to 0.01, buffer 10,000, batch 64, MSE loss,
# target copied every 10 steps, one env, one update per step, no gradient clipping,
# no Double DQN. The workshop trains up to 500 episodes and stops at a 50-episode
# average of 195; this config trains 50,000 steps instead. One difference stays:
# here a time limit is not treated as a terminal state (the workshop stores
# done = terminated or truncated and stops bootstrapping there).
env: CartPole-v1
num_envs: 1
hidden: [128, 128]
learning_rate: 0.001
total_steps: 50000
gamma: 0.99
buffer_size: 10000
batch_size: 64
learning_starts: 64
train_freq: 1
gradient_steps: 1
target_update_interval: 10
tau: 1.0
epsilon:
  kind: exponential
  unit: step
  start: 1.0
  end: 0.01
  decay: 0.995
loss: mse
max_grad_norm: 0
double_dqn: false
n_step: 1
eval_episodes: 100
threads: 1
