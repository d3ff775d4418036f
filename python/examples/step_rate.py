"""Environment steps per second of reachrl.VectorEnv beside `reachrl bench`'s env-step rate for
the same shape, the two measured in alternation so that both see the same host:

    python python/examples/step_rate.py --envs 1000 --threads 2 --rounds 7 --bench target/release/reachrl

Each round times the Python loop (best of `--repeat` bursts of `--steps` steps), then runs
`reachrl bench --robot R --envs N --threads T --tasks TASK` and reads its "env step" row; the
median of the rounds' ratios is the figure. Without `--bench` only the Python rate is printed.
"""

import argparse
import re
import statistics
import subprocess
import time

import numpy as np

import reachrl


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="panda")
    ap.add_argument("--task", default="reach")
    ap.add_argument("--envs", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--bench", help="the reachrl binary whose `bench` to alternate with")
    a = ap.parse_args()
    env = reachrl.VectorEnv(a.envs, robot=a.robot, task=a.task, agent=3, threads=a.threads)
    env.reset(seed=0)
    actions = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(20):
        env.step(actions)
    ratios = []
    for r in range(a.rounds):
        rates = []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            for _ in range(a.steps):
                env.step(actions)
            rates.append(a.envs * a.steps / (time.perf_counter() - t0))
        line = (f"round {r + 1}: {a.robot} {a.task}, {a.envs} envs, {a.threads} threads ({env.device}): "
                f"VectorEnv.step {max(rates) / 1e6:.3f} M env-steps/s (best of {a.repeat})")
        if a.bench:
            bench = bench_rate(a)
            ratios.append(max(rates) / bench)
            line += f", reachrl bench {bench / 1e6:.3f} M env-steps/s, ratio {100 * ratios[-1]:.0f} %"
        print(line, flush=True)
    if ratios:
        print(f"median ratio over {len(ratios)} rounds: {100 * statistics.median(ratios):.0f} % "
              f"(range {100 * min(ratios):.0f}-{100 * max(ratios):.0f} %)")


def bench_rate(a) -> float:
    """`reachrl bench`'s env-step rate (env steps/s) for the same robot, task and shape."""
    out = subprocess.run([a.bench, "bench", "--robot", a.robot, "--envs", str(a.envs), "--threads", str(a.threads),
                          "--tasks", a.task], capture_output=True, text=True, check=True)
    m = re.search(r"\] env step, [a-z]+, [0-9,]+ envs?, [0-9]+ threads?: ([0-9,]+) env-steps/s", out.stdout + out.stderr)
    if not m:
        raise SystemExit(f"no env step row in the output of {a.bench} bench:\n{out.stdout}{out.stderr}")
    return float(m.group(1).replace(",", ""))


if __name__ == "__main__":
    main()
