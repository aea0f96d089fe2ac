learning_rate=3e-4
episodes: 200
train:
  total_steps: 50000
double_q: true
env: LunarLander-v3
algo: a2c
hidden: [128, 64]
weights: [0.5, 1.5e-3, -2]
env_kwargs: {continuous: true, wind_power: 15}
clip: 0.2
