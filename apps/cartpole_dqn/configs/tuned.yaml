# Tuned DQN for CartPole-v1 (the default): Double DQN with 3-step returns, four
# envs, one update of 128 transitions every two env steps, the learning rate
# annealed from 2.5e-3 to 1e-3, and a hard target copy every 250 env steps.
# Whenever a training episode reaches 475, 20 greedy episodes check the network
# (at most every 1,000 steps); training stops when all 20 reach 475, and
# otherwise ends with the best-checked network: DQN's later updates can undo a
# solved policy, and the checks keep it.
env: CartPole-v1
num_envs: 4
hidden: [128, 128]
learning_rate:  # linear over the run
  kind: linear
  unit: progress
  start: 0.0025
  end: 0.001
total_steps: 50000
gamma: 0.99
buffer_size: 50000
batch_size: 128
learning_starts: 1000
train_freq: 2
gradient_steps: 1
target_update_interval: 250
tau: 1.0
epsilon:
  kind: linear
  unit: step
  start: 1.0
  end: 0.02
  duration: 10000
loss: huber
max_grad_norm: 10
double_dqn: true
n_step: 3
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 475
  min_gap: 1000
