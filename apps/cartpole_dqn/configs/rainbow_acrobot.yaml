# Rainbow for Acrobot-v1 (reward -1 a step, at most 500 steps): RL Zoo's DQN
# settings for Acrobot (256x256, lr 6.3e-4, batch 128, buffer 50k, gamma 0.99,
# target copy every 250 steps, 4 env steps then 4 updates, 100k steps) with
# every Rainbow component on: C51 over -100..0 (the discounted returns), noisy
# layers in place of epsilon, dueling, prioritized replay, 3-step returns and
# Double DQN. Greedy checks of 20 episodes once the last 20 training episodes
# average -90; the run stops at a check whose mean reaches -90 (a margin over
# the target of -100: with -100 itself, seed 2 stopped at a check of 20, and
# also of 50, episodes that met it and then averaged -103 over 100) and
# otherwise keeps the best-checked network.
env: Acrobot-v1
num_envs: 1
hidden: [256, 256]
learning_rate: 0.00063
total_steps: 100000
gamma: 0.99
buffer_size: 50000
batch_size: 128
learning_starts: 1000
train_freq: 4
gradient_steps: 4
target_update_interval: 250
tau: 1.0
epsilon: 0
noisy: true
noisy_sigma: 0.5
distributional: c51
atoms: 51
v_min: -100
v_max: 0
dueling: true
prioritized: true
prioritized_alpha: 0.5
prioritized_beta: 0.4
loss: huber
max_grad_norm: 10
double_dqn: true
n_step: 3
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: -90
  criterion: mean
  trigger_window: 20
  min_gap: 5000
