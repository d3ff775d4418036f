#!/usr/bin/env bash
# The PPO cross-check: the program's own trainer and Stable-Baselines3's PPO on the same
# environments (the Python package's), the same config and the same seeds, each evaluated on the
# 1000 fixed test episodes without switching. Wall time and peak RSS from /usr/bin/time -v.
# A run whose figures are already in OUT is kept, so the script can be started again after an
# interruption: an interrupted SB3 run continues from its last checkpoint (every 10 rollouts,
# its wall time adding up), an interrupted reachrl run (minutes long) starts over.
#
# Usage: tools/ppo_cross_check.sh [BINARY] [PYTHON] [OUT] [SEEDS...]
#   defaults: target/release/reachrl, python3, results/ppo-cross-check, seeds 0 1
# Needs the reachrl wheel and stable-baselines3 installed into PYTHON.
set -euo pipefail
bin=${1:-target/release/reachrl}
py=${2:-python3}
out=${3:-results/ppo-cross-check}
shift $(( $# < 3 ? $# : 3 ))
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(0 1)
config=configs/panda_reach_agent3.toml
runs=runs/ppo-cross-check
mkdir -p "$out" "$runs"

peak_rss_mb() { awk -F: '/Maximum resident set size/ {printf "%.1f", $2 / 1024}' "$1"; }
wall_s() { awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s}' "$1"; }

for seed in "${seeds[@]}"; do
    name=reachrl-s$seed
    if [ ! -e "$out/$name.json" ]; then
        rm -rf "${runs:?}/$name"
        /usr/bin/time -v -o "$runs/$name.time" \
            "$bin" train --config "$config" --seed "$seed" --precision fp32 --runs-dir "$runs" --name "$name" --quiet
        "$py" - "$runs/$name/eval.json" "$runs/$name.time" "$out/$name.json" "$seed" \
            "$(wall_s "$runs/$name.time")" "$(peak_rss_mb "$runs/$name.time")" <<'EOF'
import json, sys
ev, _, dst, seed, wall, rss = sys.argv[1:]
p = json.load(open(ev))["policy"]
json.dump({"trainer": "reachrl", "config": "panda_reach_agent3", "seed": int(seed),
           "env_steps": json.load(open(ev))["env_steps"], "train_wall_s": float(wall),
           "peak_rss_mb": float(rss), "episodes": p["episodes"], "mae_cm": p["mae_cm"],
           "success_1cm": p["sr_1cm"], "success_5cm": p["sr_5cm"]}, open(dst, "w"), indent=2)
EOF
    fi
    name=sb3-s$seed
    if [ ! -e "$out/$name.json" ]; then
        /usr/bin/time -v -o "$runs/$name.time" \
            "$py" python/examples/train_sb3.py --config "$config" --seed "$seed" --out "$runs/$name.json" \
            --checkpoint-dir "$runs/$name" >> "$runs/$name.log" 2>&1
        "$py" - "$runs/$name.json" "$out/$name.json" "$(peak_rss_mb "$runs/$name.time")" <<'EOF'
import json, sys
src, dst, rss = sys.argv[1:]
d = json.load(open(src))
d["peak_rss_mb"] = float(rss)
json.dump(d, open(dst, "w"), indent=2)
EOF
    fi
done

"$py" - "$out" <<'EOF'
import glob, json, os, sys
rows = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.json")))]
print("| trainer | seed | MAE (cm) | SR@1cm | SR@5cm | training wall (min) | peak RSS (MB) |")
print("|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['trainer']} | {r['seed']} | {r['mae_cm']:.2f} | {r['success_1cm']:.3f} | {r['success_5cm']:.3f} "
          f"| {r['train_wall_s'] / 60:.1f} | {r['peak_rss_mb']:.0f} |")
EOF
