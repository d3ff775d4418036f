#!/usr/bin/env bash
# Screens of Panda agent 2 (pure RL with curriculum, reach) under the thesis-code profile: the
# whole profile (configs/thesis-code/panda_reach_agent2.toml), then one setting back to the
# default at a time (configs/thesis-code/screens/*.toml), STEPS environment steps each, one
# seed. Runs go to RUNS_DIR/<config stem>; a run already there is resumed, a finished one kept.
# Prints, per screen, the curriculum's checks (steps, region, MAE cm, MJV rad/s, moved on).
#
# Usage: tools/thesis_screens.sh [BINARY] [STEPS] [RUNS_DIR]
#   defaults: target/release/reachrl, 6000000, runs/screens-thesis-code
set -euo pipefail
bin=${1:-target/release/reachrl}
steps=${2:-6000000}
runs=${3:-runs/screens-thesis-code}
configs=(configs/thesis-code/panda_reach_agent2.toml configs/thesis-code/screens/*.toml)

for cfg in "${configs[@]}"; do
    name=$(basename "$cfg" .toml)
    [ "$name" = panda_reach_agent2 ] && name=profile
    dir="$runs/$name"
    if [ -e "$dir/eval.json" ]; then
        echo "$name: finished"
    elif [ -e "$dir/checkpoints/latest" ]; then
        echo "$name: resuming"
        "$bin" train --resume "$dir" --quiet
    else
        echo "$name: training $steps steps"
        "$bin" train --config "$cfg" --steps "$steps" --runs-dir "$runs" --name "$name" --quiet
    fi
done

python3 - "$runs" <<'EOF'
import glob, json, os, sys
runs = sys.argv[1]
print("| screen | checks: steps (M) → region, MAE cm, MJV rad/s | final MAE cm | SR@5cm |")
print("|---|---|---|---|")
for d in sorted(glob.glob(os.path.join(runs, "*"))):
    latest = sorted(glob.glob(os.path.join(d, "checkpoints", "it-*", "trainer.json")))
    if not latest:
        continue
    history = json.load(open(latest[-1]))["state"]["curriculum"]["history"]
    checks = "; ".join(
        f"{s / 1e6:g} → r{r}, {mae:.1f}, {mjv:.2f}{' ✓' if moved else ''}" for s, r, mae, mjv, moved in history
    )
    final = "", ""
    if os.path.exists(os.path.join(d, "eval.json")):
        m = json.load(open(os.path.join(d, "eval.json")))["policy"]
        final = f"{m['mae_cm']:.1f}", f"{m['sr_5cm']:.3f}"
    print(f"| {os.path.basename(d)} | {checks} | {final[0]} | {final[1]} |")
EOF
