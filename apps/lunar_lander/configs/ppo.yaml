# PPO for LunarLander-v3 (the default), after the RL Zoo's tuned settings for
# this task: 16 envs x 1024 steps per rollout, 4 epochs of minibatches of 64,
# gamma 0.999, GAE lambda 0.98, entropy bonus 0.01, 64x64 tanh networks.
# Greedy checks of 50 episodes start once the training mean reaches 130 (the
# sampled policy scores well below the deterministic one) and stop the run at
# a mean of 230; they keep the best policy if none passes within 1.5M steps.
# Checks of 20 episodes stopped one seed at 232 that then scored 195 over 100.
env: LunarLander-v3
algo: ppo
num_envs: 16
hidden: [64, 64]
activation: tanh
n_steps: 1024
total_steps: 1500000
gamma: 0.999
gae_lambda: 0.98
learning_rate: 0.0003
n_epochs: 4
batch_size: 64
clip_range: 0.2
ent_coef: 0.01
vf_coef: 0.5
max_grad_norm: 0.5
eval_episodes: 100
threads: 1
check:
  episodes: 50
  solved_return: 230
  criterion: mean
  trigger_window: 50
  trigger_margin: 100
  min_gap: 50000
