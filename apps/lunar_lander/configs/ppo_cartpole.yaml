# PPO for CartPole-v1, after the RL Zoo's settings for this task: 8 envs x 32
# steps per rollout, 20 epochs over it as one minibatch of 256, learning rate
# annealed to 0, gamma 0.98, GAE lambda 0.8, no entropy bonus. The learning rate
# starts at 1.5e-3 (the zoo's: 1e-3): a greedy check first passes after 4k-22k
# steps on seeds 0-19 (1e-3: 13k-31k on seeds 0-9), and whole runs without
# checks still end at 500 on seeds 0-9 (measured). Greedy checks
# as for DQN: training stops once 20 deterministic episodes all reach 475. A
# training episode of 200 (475 - trigger_margin) is enough to try one: the
# greedy policy solves CartPole while sampled actions still drop the pole.
env: CartPole-v1
algo: ppo
num_envs: 8
hidden: [64, 64]
activation: tanh
n_steps: 32
total_steps: 100000
gamma: 0.98
gae_lambda: 0.8
learning_rate:  # linear over the run
  kind: linear
  unit: progress
  start: 0.0015
  end: 0.0
n_epochs: 20
batch_size: 256
clip_range: 0.2
ent_coef: 0.0
vf_coef: 0.5
max_grad_norm: 0.5
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 475
  criterion: every
  trigger_window: 1
  trigger_margin: 275
  min_gap: 2048
