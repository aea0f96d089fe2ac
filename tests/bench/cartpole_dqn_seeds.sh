#!/usr/bin/env bash
# Runs cartpole_dqn with a shipped config on several seeds, one at a time, pinned
# to one core, and prints the greedy evaluation (100 episodes), the training wall
# time and env steps/s of each run.
#   tests/bench/cartpole_dqn_seeds.sh [build-dir] [config] [seeds...]
set -euo pipefail
build=${1:-build}
config=${2:-tuned}
shift 2 || true
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(0 1 2 3 4)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-9s %-5s %-10s %-9s %-9s %-8s\n' config seed eval_mean eval_std train_s steps/s
for seed in "${seeds[@]}"; do
  taskset -c 0 "$build/apps/cartpole_dqn/cartpole_dqn" --config "$config" --seed "$seed" \
    --out "$out/run" >/dev/null 2>&1
  python3 - "$out/run/summary.json" "$config" "$seed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<9} {sys.argv[3]:<5} {s['eval_mean_return']:<10.1f} {s['eval_std_return']:<9.1f} "
      f"{s['train_seconds']:<9.2f} {s['steps_per_s']:<8.0f}")
PY
done
