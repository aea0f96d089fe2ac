# A2C for CartPole-v1, after the RL Zoo's settings for this task: 8 envs x 5
# steps per rollout, one RMSprop step (7e-4) per rollout, gamma 0.99, GAE
# lambda 1 (n-step returns), entropy bonus 0. Greedy checks as for PPO.
env: CartPole-v1
algo: a2c
num_envs: 8
hidden: [64, 64]
activation: tanh
n_steps: 5
total_steps: 500000
gamma: 0.99
gae_lambda: 1.0
learning_rate: 0.0007
optimizer: rmsprop
ent_coef: 0.0
vf_coef: 0.5
max_grad_norm: 0.5
normalize_advantage: false
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 475
  criterion: every
  trigger_window: 1
  min_gap: 2000
