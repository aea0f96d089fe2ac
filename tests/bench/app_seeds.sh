#!/usr/bin/env bash
# Runs an app with a shipped config on several seeds, one at a time, pinned to
# one core, and prints the evaluation (100 episodes), the training wall time and
# env steps/s of each run. Extra settings go in RL_SETS ("--set k=v ..."), the
# core in RL_CORE (0).
#   tests/bench/app_seeds.sh [build-dir] [app] [config] [seeds...]
#   e.g. tests/bench/app_seeds.sh build cartpole_dqn tuned 0 1 2 3 4
#        tests/bench/app_seeds.sh build lunar_lander ppo 0 1 2
set -euo pipefail
build=${1:-build}
app=${2:-cartpole_dqn}
config=${3:-tuned}
shift 3 || true
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(0 1 2 3 4)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-13s %-5s %-10s %-9s %-9s %-9s %-8s\n' config seed eval_mean eval_std train_s env_steps steps/s
for seed in "${seeds[@]}"; do
  # shellcheck disable=SC2086
  taskset -c "${RL_CORE:-0}" "$build/apps/$app/$app" --config "$config" --seed "$seed" ${RL_SETS:-} \
    --out "$out/run" >/dev/null 2>&1
  python3 - "$out/run/summary.json" "$config" "$seed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<13} {sys.argv[3]:<5} {s['eval_mean_return']:<10.1f} {s['eval_std_return']:<9.1f} "
      f"{s['train_seconds']:<9.2f} {s['env_steps']:<9} {s['steps_per_s']:<8.0f}")
PY
  rm -rf "$out/run"
done
