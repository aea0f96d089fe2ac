# Communication on the partially observable task: only agent_0 sees the goal.
# Independent Q-learners without and with a channel of 8 messages (each agent
# sends one with every move; the other sees it at the next step), 5 seeds
# each. More episodes than the workshop task: agent_0 has 32 actions (4 moves
# x 8 messages) and the blind agent's table grows with the messages it hears.
env: CoopGoal-v0
compare: communication
messages: 8
episodes: 60000
alpha: 0.1
gamma: 0.95
epsilon: {kind: linear, unit: progress, start: 1.0, end: 0.05, duration: 0.8}
tie_break: random
seeds: 5
eval_episodes: 1000
