# The communication task for a deep learner: MAPPO (one actor shared by both
# agents, a centralised critic) on CoopGoal-v0 where only agent_0 sees the
# goal, 2M env steps over 8 envs, 5 seeds. Without a channel by default;
# `--set channel=true` gives each agent a message of 8 with every move (the
# other hears it at the next step), to compare the two. Episodes and checks as
# the foraging config has them: 100 sampled episodes every 50k steps and for
# the shipped policy. Both agents are paid 1 when they stand on the goal
# together, so a team return of 2 is success.
env: CoopGoal-v0
env_kwargs: {partial: "true"}
compare: algorithms
algos: mappo
num_envs: 8
messages: 8
mappo: {total_steps: 2000000, evaluation: sampled}
reference_return: 1.9
reference: "95 % of episodes together on the goal"
seeds: 5
log_every: 10000
eval_episodes: 100
check: {episodes: 100, every: 50000, solved_return: 1.9, criterion: mean, stop_when_solved: false}
