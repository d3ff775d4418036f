"""A shipped agent driving an arm that is not the program's: the whole controller (DLS base,
residual, switching) from the arm's state alone, integrated here as a kinematic arm.

    python python/examples/deploy_shipped_agent.py results/best/panda-reach
"""

import sys

import numpy as np

import reachrl


def main():
    run = sys.argv[1] if len(sys.argv) > 1 else "results/best/panda-reach"
    policy = reachrl.Policy.load(run)
    robot = reachrl.Robot("panda")
    rng = np.random.default_rng(0)
    q = rng.uniform(robot.lower, robot.upper, (8, robot.dof)).astype(np.float32)
    target, _ = robot.fk(rng.uniform(robot.lower, robot.upper, (8, robot.dof)).astype(np.float32))
    qd = np.zeros_like(q)
    for _ in range(1000):
        cmd = np.clip(policy.act(q, target, qd=qd), -robot.velocity_limits, robot.velocity_limits)
        nxt = np.clip(q + 0.01 * cmd, robot.lower, robot.upper)
        q, qd = nxt, (nxt - q) / 0.01
    print("final distances (cm):", np.round(100 * np.linalg.norm(target - robot.fk(q)[0], axis=1), 2))


if __name__ == "__main__":
    main()
