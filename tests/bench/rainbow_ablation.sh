#!/usr/bin/env bash
# Rainbow's ablation on CartPole-v1: cartpole_dqn's `rainbow` config with each
# component off in turn, and with the four that DQN's tuned config lacks all
# off (which is that config), on seeds 0-4, compared on the env steps to the
# first passing greedy check (20 episodes, all at 475).
#   [RL_CORE=0] [RL_WORKERS=1] tests/bench/rainbow_ablation.sh [build-dir] [out-dir] [seeds]
set -euo pipefail
build=${1:-build}
out=${2:-runs/rainbow_ablation}
seeds=${3:-5}
epsilon="epsilon.kind=linear epsilon.unit=step epsilon.start=1 epsilon.end=0.02 epsilon.duration=10000"
taskset -c "${RL_CORE:-0}" "$build/tests/bench/rl_ablation" --app cartpole_dqn --config rainbow \
  --seeds "$seeds" --workers "${RL_WORKERS:-1}" --objective checks.steps_to_solve --direction minimize --out "$out" \
  --variant "Rainbow:" \
  --variant "no C51:distributional=none" \
  --variant "no noisy layers:noisy=false $epsilon" \
  --variant "no dueling:dueling=false" \
  --variant "no prioritized replay:prioritized=false" \
  --variant "no n-step (1-step):n_step=1" \
  --variant "no Double DQN:double_dqn=false" \
  --variant "tuned DQN (no C51, noisy, dueling, prioritized):distributional=none noisy=false dueling=false prioritized=false $epsilon"
