# PPO on LunarLander-v3 on a short budget (300,000 env steps, a fifth of the
# shipped ppo config's): which settings give the best greedy return by then?
# Greedy checks of 20 episodes every 50,000 steps feed the median pruner; none
# stops a run early, so every trial spends the same budget.
name: lunar-lander-ppo-300k
app: lunar_lander
config: ppo
sets: [total_steps=300000, check.episodes=20, check.every=50000, check.stop_when_solved=false,
       eval_episodes=50]
objective: eval_mean_return
direction: maximize
seeds_per_trial: 2
trials: 30
sampler: tpe
pruner: median
fresh_seeds: 10
params:
  learning_rate: {type: float, low: 0.0001, high: 0.003, log: true}
  n_steps: {type: categorical, choices: [256, 512, 1024]}
  n_epochs: {type: int, low: 2, high: 10}
  gamma: {type: float, low: 0.98, high: 0.9995}
  gae_lambda: {type: float, low: 0.9, high: 0.99}
  ent_coef: {type: float, low: 0.00001, high: 0.02, log: true}
  clip_range: {type: categorical, choices: [0.1, 0.2, 0.3]}
