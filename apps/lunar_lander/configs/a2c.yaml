# A2C for LunarLander-v3, after the RL Zoo's settings for this task: 8 envs x 5
# steps per rollout, one RMSprop step per rollout at 8.3e-4 annealed to 0,
# gamma 0.995, GAE lambda 1 (n-step returns), entropy bonus 1e-5. Greedy checks
# of 20 episodes (mean >= 230) stop the run early, or keep the best policy.
env: LunarLander-v3
algo: a2c
num_envs: 8
hidden: [64, 64]
activation: tanh
n_steps: 5
total_steps: 1000000
gamma: 0.995
gae_lambda: 1.0
learning_rate:  # linear over the run
  kind: linear
  unit: progress
  start: 0.00083
  end: 0.0
optimizer: rmsprop
ent_coef: 0.00001
vf_coef: 0.5
max_grad_norm: 0.5
normalize_advantage: false
eval_episodes: 100
threads: 1
check:
  episodes: 20
  solved_return: 230
  criterion: mean
  trigger_window: 50
  min_gap: 50000
