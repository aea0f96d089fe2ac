# Rainbow for LunarLander-v3 (discrete actions): RL Zoo's DQN settings for
# LunarLander (256x256, lr 6.3e-4, batch 128, buffer 50k, gamma 0.99, target
# copy every 250 steps, 4 env steps then 4 updates; the zoo's 100k steps are
# 300k here) with every Rainbow component on: C51 over -300..300 (a crash costs
# 100, a landing earns 100-140 plus the shaping), noisy layers in place of
# epsilon, dueling, prioritized replay, 3-step returns and Double DQN. Greedy
# checks of 20 episodes once the last 20 training episodes average 230; the
# run stops at a check whose mean reaches 230 (a margin over the target of
# 200: with 200 itself, seed 1 stopped at 71k steps on a check that met it and
# then averaged 184 over 100 episodes) and otherwise keeps the best-checked
# network.
env: LunarLander-v3
num_envs: 1
hidden: [256, 256]
learning_rate: 0.00063
total_steps: 300000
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
v_min: -300
v_max: 300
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
  solved_return: 230
  criterion: mean
  trigger_window: 20
  min_gap: 5000
