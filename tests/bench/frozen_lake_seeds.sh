#!/usr/bin/env bash
# Runs frozen_lake with each shipped tuned config on several seeds, pinned to one
# core, and prints one line per run: greedy success (10,000 episodes), the
# value-iteration reference, and the training wall time.
#   tests/bench/frozen_lake_seeds.sh [build-dir] [seeds...]
set -euo pipefail
build=${1:-build}
shift || true
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(0 1 2 3 4)
app="$build/apps/frozen_lake/frozen_lake"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-14s %-5s %-9s %-9s %-9s %-8s\n' config seed success exact optimum train_s
for config in deterministic slippery_4x4 slippery_8x8; do
  for seed in "${seeds[@]}"; do
    taskset -c 0 "$app" --config "$config" --seed "$seed" --out "$out/run" >/dev/null 2>&1
    python3 - "$out/run/summary.json" "$config" "$seed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<14} {sys.argv[3]:<5} {s['success_rate']:<9.4f} {s['greedy_success_exact']:<9.4f} "
      f"{s['optimal_success_rate']:<9.4f} {s['train_seconds']:<8.3f}")
PY
  done
done
