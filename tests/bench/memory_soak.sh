#!/usr/bin/env bash
# Resident memory over a long run: PPO on CartPole for 10 million env steps
# and DQN for 2 million (its replay buffer full after the first 50,000), one
# thread, pinned to RL_CORE (0). Samples the process's VmRSS twice a second
# into DIR/NAME.csv (seconds, rss_mb), and prints each run's memory after
# warm-up (the first quarter of its time), at its end, its peak, and the
# least-squares slope of memory against time after warm-up, in MB per minute
# and, at the run's mean pace, per million env steps: flat memory is a slope
# near 0. (The apps write progress.csv only at checkpoints and at the end, so
# time, not logged steps, is the axis.)
#   tests/bench/memory_soak.sh [build-dir] [out-dir] [ppo_steps] [dqn_steps]
set -euo pipefail
build=${1:-build}
out=${2:-$(mktemp -d)}
ppo_steps=${3:-10000000}
dqn_steps=${4:-2000000}
mkdir -p "$out"
python3 - "$build" "$out" "${RL_CORE:-0}" "$ppo_steps" "$dqn_steps" <<'PY'
import csv, os, shutil, subprocess, sys, time
build, out, core, ppo_steps, dqn_steps = sys.argv[1:6]
runs = {
    "ppo_cartpole": (int(ppo_steps), [f"{build}/apps/lunar_lander/lunar_lander", "--config",
                                      "ppo_cartpole", "--set", f"total_steps={ppo_steps}"]),
    "dqn_cartpole": (int(dqn_steps), [f"{build}/apps/cartpole_dqn/cartpole_dqn", "--set",
                                      f"total_steps={dqn_steps}", "--set", "buffer_size=50000"]),
}
common = ["--set", "check.episodes=0", "--set", "eval_episodes=1", "--set", "threads=1", "--seed", "0"]

def rss_mb(pid):
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")

def slope(points):  # least squares: MB per second
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx > 0 else float("nan")

for name, (steps, args) in runs.items():
    run_dir = f"{out}/{name}-run"
    shutil.rmtree(run_dir, ignore_errors=True)
    start = time.perf_counter()
    process = subprocess.Popen(["taskset", "-c", core] + args + common + ["--out", run_dir],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    samples = []
    while process.poll() is None:
        try:
            samples.append((time.perf_counter() - start, rss_mb(process.pid)))
        except OSError:
            break
        time.sleep(0.5)
    if process.returncode != 0:
        sys.exit(f"{name}: exited with {process.returncode}")
    with open(f"{out}/{name}.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["seconds", "rss_mb"])
        writer.writerows(samples)
    seconds = time.perf_counter() - start
    after = [(t, m) for t, m in samples if t >= seconds / 4]
    per_second = slope(after)
    print(f"{name}: {steps} env steps in {seconds:.0f} s; RSS after warm-up {after[0][1]:.1f} MB, "
          f"at the end {after[-1][1]:.1f} MB, peak {max(m for _, m in samples):.1f} MB; slope after "
          f"warm-up {per_second * 60:+.3f} MB per minute, {per_second * seconds / steps * 1e6:+.3f} "
          f"MB per million steps ({len(after)} samples; {out}/{name}.csv)")
PY
