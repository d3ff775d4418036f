"""Environment steps per second of reachrl.VectorEnv, to set beside `reachrl bench`'s rate for
the same shape:

    python python/examples/step_rate.py --envs 1000 --threads 2
    reachrl bench --robot panda --envs 1000 --threads 2 --tasks reach
"""

import argparse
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
    a = ap.parse_args()
    env = reachrl.VectorEnv(a.envs, robot=a.robot, task=a.task, agent=3, threads=a.threads)
    env.reset(seed=0)
    actions = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(20):
        env.step(actions)
    rates = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        for _ in range(a.steps):
            env.step(actions)
        rates.append(a.envs * a.steps / (time.perf_counter() - t0))
    print(f"{a.robot} {a.task}, {a.envs} envs, {a.threads} threads ({env.device}): "
          f"{max(rates) / 1e6:.3f} M env-steps/s (best of {a.repeat}; {', '.join(f'{r / 1e6:.3f}' for r in rates)})")


if __name__ == "__main__":
    main()
