# MountainCar-v0 (Gymnasium's: -1 per step, 200 steps, solved at -110) with
# the textbook solution: linear Sarsa(lambda) over 8 tilings of 8 x 8 tiles,
# alpha 0.5 / 8, lambda 0.9, no discount, no exploration beyond the optimism
# of zero initial values (Sutton & Barto, 2nd ed., chapters 10 and 12).
env: MountainCar-v0
tiles: 8
tilings: 8
alpha: 0.5
lambda: 0.9
gamma: 1.0
epsilon: 0.0
epsilon_end: 0.0
episodes: 1000
check:  # greedy checks every 50 episodes; the one that reaches the goal most often is kept
  episodes: 100
  every: 50
  rank: goal
  stop_when_solved: false
eval_episodes: 1000
