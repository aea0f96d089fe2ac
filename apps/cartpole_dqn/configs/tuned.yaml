# Tuned DQN for CartPole-v1 (the default): Double DQN with 3-step returns, four
# envs, one update of 128 transitions every four env steps, the learning rate
# annealed from 2.5e-3 to 0 so that the final network is the settled one, and a
# hard target copy every 250 env steps. Training stops once 20 training episodes
# in a row (exploration included) reach 475: DQN's later updates can undo a
# solved policy, and the stop keeps it.
env: CartPole-v1
num_envs: 4
hidden: [128, 128]
learning_rate: 0.0025
learning_rate_end: 0.0
total_steps: 50000
gamma: 0.99
buffer_size: 50000
batch_size: 128
learning_starts: 1000
train_freq: 4
gradient_steps: 1
target_update_interval: 250
tau: 1.0
epsilon:
  kind: linear
  unit: step
  start: 1.0
  end: 0.02
  duration: 12500
loss: huber
max_grad_norm: 10
double_dqn: true
n_step: 3
eval_episodes: 100
threads: 1
solved_window: 20
solved_return: 475
