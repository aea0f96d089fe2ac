#!/usr/bin/env bash
# Each app's fixed cost: the wall time of its start-up alone (--help) and of a
# run with almost no training (a few episodes or steps, one evaluation
# episode, no greedy checks) that still writes its whole run folder (config,
# logs, TensorBoard, plots, policy, summary). Median of RUNS (5) runs, pinned
# to RL_CORE (0).
#   tests/bench/app_fixed_cost.sh [build-dir] [runs]
set -euo pipefail
build=${1:-build}
runs=${2:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$build" "$runs" "$out" "${RL_CORE:-0}" <<'PY'
import shutil, statistics, subprocess, sys, time
build, runs, out, core = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
minimal = {
    "frozen_lake": "--set episodes=10",
    "cartpole_dqn": "--set total_steps=1000 --set eval_episodes=1 --set check.episodes=0",
    "lunar_lander": "--config ppo_cartpole --set total_steps=2048 --set eval_episodes=1 "
                    "--set check.episodes=0",
    "continuous_control": "--set total_steps=300 --set learning_starts=100 --set eval_episodes=1 "
                          "--set check.episodes=0",
    "windy_mountain_car": "--set episodes=10 --set eval_episodes=10",
}
def median_seconds(args):
    times = []
    for _ in range(runs):
        shutil.rmtree(f"{out}/run", ignore_errors=True)
        start = time.perf_counter()
        subprocess.run(["taskset", "-c", core] + args, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return statistics.median(times)
print(f"{'app':<20} {'start-up s':>10} {'minimal run s':>14}")
for app, settings in minimal.items():
    binary = f"{build}/apps/{app}/{app}"
    start_up = median_seconds([binary, "--help"])
    run = median_seconds([binary] + settings.split() + ["--out", f"{out}/run"])
    print(f"{app:<20} {start_up:>10.3f} {run:>14.3f}")
PY
