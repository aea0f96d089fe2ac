# Rainbow (Hessel et al. 2018) for CartPole-v1: the tuned DQN's cadence with
# every Rainbow component on: a C51 head (51 atoms over 0..100, CartPole's
# discounted returns at gamma 0.99), noisy layers in place of epsilon, a
# dueling head, prioritized replay, 3-step returns and Double DQN targets. RL
# Zoo ships no Rainbow; the settings start from tuned.yaml. The noise starts
# at sigma0 0.25, not the paper's 0.5: with 0.5 one of seeds 0-4 never passed
# a check in 50k steps (seed 3), with 0.25 all of seeds 0-9 do. Turn any one
# component off with --set (distributional=none, noisy=false, dueling=false,
# prioritized=false, n_step=1, double_dqn=false) to ablate it.
env: CartPole-v1
num_envs: 4
hidden: [128, 128]
learning_rate:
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
epsilon: 0
noisy: true
noisy_sigma: 0.25
distributional: c51
atoms: 51
v_min: 0
v_max: 100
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
  solved_return: 475
  min_gap: 1000
