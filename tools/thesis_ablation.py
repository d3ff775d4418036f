#!/usr/bin/env python3
"""Ablation of Agent 5 under the thesis-code profile: from `reachrl eval --profile thesis-code`,
one setting back to the default at a time, on the four arms, reach and pose, self-collisions on
(and the profile row with them off). Prints markdown tables, one per task: a row per setting,
a column per arm, each cell the table's success rates, collision rate and MJV.

Usage: python3 tools/thesis_ablation.py [--bin target/release/reachrl] [--out ablation.json]
Run from the repository root.
"""

import argparse
import json
import os
import re
import subprocess
import tempfile

ARMS = ["panda", "jaco7", "jaco6", "ur5"]
THESIS_TABLE = {("reach", False): "7.1", ("pose", False): "7.2", ("reach", True): "7.3", ("pose", True): "7.4"}

# (label, extra flags, tasks it applies to). "robot" swaps the variant for one without the
# author's excluded pairs.
SETTINGS = [
    ("none (the whole profile)", [], ("reach", "pose")),
    ("excluded link pairs", ["robot"], ("reach", "pose")),
    ("point set and test episodes", ["--point-set", "none"], ("reach", "pose")),
    ("action bound ±1 rad/s", ["--action-bound", "0"], ("reach", "pose")),
    ("far-error scaling", ["--far-error-distance", "0"], ("reach",)),
    ("damping 0.001 → 0.05", ["--damping", "0.05"], ("reach", "pose")),
    ("servo → kinematic", ["--actuator", "kinematic"], ("reach", "pose")),
    ("RPY → rotation-vector error", ["--orientation-error", "rotation-vector"], ("pose",)),
    ("stopped at contact", ["--stopped-at-contact", "false"], ("reach", "pose")),
]


def variant_without_pairs(arm, root):
    """A copy of robots/thesis-code/<arm> without its `allow` list, or None if it has none."""
    src = os.path.join("robots/thesis-code", arm)
    text = open(os.path.join(src, "robot.toml")).read()
    if "\nallow" not in text:
        return None
    dst = os.path.join(root, arm)
    os.makedirs(dst, exist_ok=True)
    text = re.sub(r"\nallow = \[\[.*?\]\]\n|\nallow = \[\n.*?\n\]\n", "\n", text, flags=re.S)
    text = re.sub(r'(model|urdf) = "([^"]+)"', lambda m: f'{m.group(1)} = "{os.path.abspath(os.path.join(src, m.group(2)))}"', text)
    open(os.path.join(dst, "robot.toml"), "w").write(text)
    return dst


def evaluate(binary, arm, task, collisions, flags, tmp):
    out = os.path.join(tmp, "eval.json")
    robot = arm
    if flags[:1] == ["robot"]:
        robot, flags = variant_without_pairs(arm, tmp), flags[1:]
        if robot is None:
            return None
    cmd = [binary, "eval", "--robot", robot, "--task", task, "--profile", "thesis-code", "--json", out] + flags
    if collisions:
        cmd.append("--collisions")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.load(open(out))[0]["metrics"]


def cell(m, task, collisions):
    if m is None:
        return "–"
    sr = [m["sr_10cm30"], m["sr_5cm10"]] if task == "pose" else [m["sr_1cm"], m["sr_5cm"]]
    parts = [f"{v:.3f}".lstrip("0") for v in sr]
    if collisions:
        parts.append(f"{m['collision_rate']:.3f}".lstrip("0"))
    parts.append(f"{m['mjv']:.3f}")
    return " / ".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="target/release/reachrl")
    ap.add_argument("--out", help="also write every measurement as JSON")
    args = ap.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for task in ("reach", "pose"):
            sr = "SR 10cm30 / SR 5cm10" if task == "pose" else "SR@1cm / SR@5cm"
            print(f"\n### {task}, self-collisions on (Table {THESIS_TABLE[(task, True)]}): {sr} / collision rate / MJV\n")
            print("| setting back to default | " + " | ".join(ARMS) + " |")
            print("|---" * (len(ARMS) + 1) + "|")
            for label, flags, tasks in SETTINGS:
                if task not in tasks:
                    continue
                row = []
                for arm in ARMS:
                    m = evaluate(args.bin, arm, task, True, list(flags), tmp)
                    results[f"{task}/collisions/{label}/{arm}"] = m
                    row.append(cell(m, task, True))
                print(f"| {label} | " + " | ".join(row) + " |", flush=True)
            row = []
            for arm in ARMS:
                m = evaluate(args.bin, arm, task, False, [], tmp)
                results[f"{task}/no collisions/profile/{arm}"] = m
                row.append(cell(m, task, False))
            print(f"| the profile, collisions off (Table {THESIS_TABLE[(task, False)]}; no collision rate) | " + " | ".join(row) + " |")
    if args.out:
        json.dump(results, open(args.out, "w"), indent=1)


if __name__ == "__main__":
    main()
