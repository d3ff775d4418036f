#!/usr/bin/env bash
# Whole training side by side: the program's (`reachrl bench --ppo`: Panda reach, agent 3,
# 2 iterations of 100 envs × 1000 steps, fp32, 2 threads) and Stable-Baselines3's PPO on a
# PyBullet Panda at the same settings (`tools/sb3_pybullet.py`, 200,000 steps), alternated
# ROUNDS times so both see the same machine. Prints each run's env-steps/s and the ratio of the
# medians; the figures also go to OUT as JSON.
#
# Usage: tools/speed_vs_sb3_pybullet.sh [BINARY] [PYTHON] [ACTUATOR] [ROUNDS] [OUT]
#   defaults: target/release/reachrl, python3, kinematic (or servo), 2, /tmp/speed-vs-sb3
# Needs pybullet, torch, gymnasium and stable-baselines3 installed into PYTHON.
set -euo pipefail
bin=${1:-target/release/reachrl}
py=${2:-python3}
actuator=${3:-kinematic}
rounds=${4:-2}
out=${5:-/tmp/speed-vs-sb3}
here=$(dirname "$0")
mkdir -p "$out"

for r in $(seq 1 "$rounds"); do
    "$bin" bench --ppo --precision fp32 --envs 100 --threads 2 --tasks reach --json "$out/reachrl-$r.json" >/dev/null
    "$py" "$here/sb3_pybullet.py" --actuator "$actuator" --steps 200000 --json "$out/sb3-$actuator-$r.json"
done

"$py" - "$out" "$actuator" "$rounds" <<'EOF'
import json, statistics, sys
out, actuator, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
ours = [json.load(open(f"{out}/reachrl-{r}.json"))["ppo"][0]["training_env_steps_per_s"] for r in range(1, rounds + 1)]
sb3 = [json.load(open(f"{out}/sb3-{actuator}-{r}.json"))["env_steps_per_s"] for r in range(1, rounds + 1)]
print("reachrl whole training, env-steps/s:", ", ".join(f"{x:,.0f}" for x in ours))
print(f"SB3 + PyBullet ({actuator}), env-steps/s:", ", ".join(f"{x:,.0f}" for x in sb3))
print(f"ratio of the medians: {statistics.median(ours) / statistics.median(sb3):.1f}x")
EOF
