# The workshop's bonus exercise: two agents and a goal on a 5x5 grid, four
# moves, and independent Q-learning, once with the team reward (both paid only
# when both stand on the goal) and once with individual rewards (each paid for
# its own arrival). 5 seeds each; each policy played 1,000 greedy episodes.
env: CoopGoal-v0
episodes: 20000
alpha: 0.1
gamma: 0.95
epsilon: {kind: linear, unit: progress, start: 1.0, end: 0.05, duration: 0.8}
tie_break: random
share_table: false
seeds: 5
eval_episodes: 1000
