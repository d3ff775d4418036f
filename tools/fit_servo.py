#!/usr/bin/env python3
"""Measure PyBullet's position servo as the thesis author's code drives it, and fit the `servo`
actuator model of `reachrl` to it.

The author's step (`myRobot.py` set_action, `pybullet.py` control_joints): read q, send the
POSITION_CONTROL target q + 0.01·a with the author's forces, run 20 substeps of 0.5 ms under
gravity, read q and qd back. The model (`src/env/actuator.rs`), per joint, with v the bounded
command and r the velocity read back after the previous step:

    achieved rate  (q' − q)/dt = displacement·v + displacement_carry·r
    read back      r'          = readback·v     + readback_carry·r

Four numbers per arm, fitted by least squares over every joint and step of action sequences of
four kinds: N(0,1) clipped to ±1 (a fresh policy's exploration), smooth random (a trained
policy's), constant segments, and a DLS-like decaying command. Starts are rows of the author's
W4 point set. Prints the fit, the measurement's statistics against the model's, and the
`ServoModel` literals for `src/config/profile.rs`.

Needs: pybullet, numpy (measurement only; the program never runs PyBullet).
Usage: python3 tools/fit_servo.py [--thesis-code ../shared/thesis-code] [--episodes 24]
"""

import argparse
import os
import re
import tempfile

import numpy as np
import pybullet as p
import pybullet_data

ARMS = {
    # arm: (URDF under the author's robots/ or None for pybullet_data's Panda, forces)
    "panda": (None, [87, 87, 87, 87, 12, 120, 120]),
    "ur5": ("ur5_robot.urdf", [87, 87, 87, 87, 12, 120]),
    "jaco6": ("jaco6DOF.urdf", [87, 87, 87, 87, 12, 120]),
    "jaco7": ("jaco7DOF.urdf", [87, 87, 87, 87, 12, 120, 120]),
}
DT = 0.01
STEPS = 200


def without_visuals(path):
    """The URDF at `path` with its <visual> elements dropped and mesh paths made absolute, so
    it loads without the visual meshes the author's folder does not carry."""
    text = open(path).read()
    text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.S)
    folder = os.path.dirname(os.path.abspath(path))
    text = re.sub(r'filename="(?!/)([^"]*)"', lambda m: f'filename="{os.path.join(folder, m.group(1))}"', text)
    handle, out = tempfile.mkstemp(suffix=".urdf")
    with os.fdopen(handle, "w") as f:
        f.write(text)
    return out


def action_sequences(rng, n):
    """One sequence of each kind, STEPS × n, within ±1."""
    noise = np.clip(rng.normal(0, 1, (STEPS, n)), -1, 1)
    smooth = np.zeros((STEPS, n))
    x = rng.normal(0, 0.5, n)
    for t in range(STEPS):
        x = 0.9 * x + 0.1 * rng.normal(0, 1.5, n)
        smooth[t] = np.clip(x, -1, 1)
    constant = np.repeat(rng.uniform(-1, 1, (STEPS // 50, n)), 50, axis=0)
    decay = np.clip(rng.uniform(-1, 1, n) * np.exp(-np.arange(STEPS) / 60.0)[:, None], -1, 1)
    return {"noise": noise, "smooth": smooth, "constant": constant, "decay": decay}


def measure(arm, thesis_code, episodes, rng):
    """Per kind: arrays of (a, r_prev, rate, r) over every step and joint."""
    urdf, forces = ARMS[arm]
    p.resetSimulation()
    p.setTimeStep(1 / 2000)
    p.setGravity(0, 0, -9.81)
    if urdf is None:
        p.setAdditionalSearchPath(pybullet_data.getDataPath())
        rob = p.loadURDF("franka_panda/panda.urdf", useFixedBase=True)
    else:
        rob = p.loadURDF(without_visuals(os.path.join(thesis_code, "robots", urdf)), useFixedBase=True)
    n = len(forces)
    joints = list(range(n))
    kinds = [p.getJointInfo(rob, j)[2] for j in joints]
    assert all(k == p.JOINT_REVOLUTE for k in kinds), f"{arm}: joints 0..{n - 1} are not all revolute: {kinds}"
    starts = np.loadtxt(os.path.join("data/thesis-code", arm, "W4.csv"), delimiter=",")
    out = {}
    for _ in range(episodes):
        q0 = starts[rng.integers(len(starts))]
        for kind, seq in action_sequences(rng, n).items():
            for j, v in zip(joints, q0):
                p.resetJointState(rob, j, v, 0.0)
            r = np.zeros(n)
            rows = []
            for a in seq:
                q = np.array([s[0] for s in p.getJointStates(rob, joints)])
                p.setJointMotorControlArray(rob, joints, p.POSITION_CONTROL, targetPositions=q + DT * a, forces=forces)
                for _ in range(20):
                    p.stepSimulation()
                st = p.getJointStates(rob, joints)
                qn = np.array([s[0] for s in st])
                rn = np.array([s[1] for s in st])
                rows.append(np.stack([a, r, (qn - q) / DT, rn], axis=1))
                r = rn
            out.setdefault(kind, []).append(np.concatenate(rows[5:]))
    return {k: np.concatenate(v) for k, v in out.items()}


def fit(rows):
    """Least squares of rate and read-back on (a, r_prev): the four coefficients and R²."""
    x = rows[:, :2]
    coef = {}
    for name, col in (("displacement", 2), ("readback", 3)):
        c, *_ = np.linalg.lstsq(x, rows[:, col], rcond=None)
        pred = x @ c
        r2 = 1 - np.sum((rows[:, col] - pred) ** 2) / np.sum((rows[:, col] - rows[:, col].mean()) ** 2)
        coef[name] = (c[0], c[1], r2)
    return coef


def medians(a, rate, r):
    """The measurement script's statistics: median |r|/|a| and |rate|/|a| (per step, as norms)."""
    na = np.linalg.norm(a, axis=1)
    keep = na > 1e-6
    return np.median(np.linalg.norm(r, axis=1)[keep] / na[keep]), np.median(np.linalg.norm(rate, axis=1)[keep] / na[keep])


def simulate(coef, a):
    """The model's rate and read-back along one command sequence (steps × n)."""
    (d, dc, _), (b, bc, _) = coef["displacement"], coef["readback"]
    r = np.zeros(a.shape[1])
    rates, reads = [], []
    for v in a:
        rates.append(d * v + dc * r)
        r = b * v + bc * r
        reads.append(r)
    return np.array(rates), np.array(reads)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--thesis-code", default="../shared/thesis-code")
    ap.add_argument("--episodes", type=int, default=24)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    p.connect(p.DIRECT)
    for arm in ARMS:
        rng = np.random.default_rng(args.seed)
        by_kind = measure(arm, args.thesis_code, args.episodes, rng)
        coef = fit(np.concatenate(list(by_kind.values())))
        (d, dc, dr2), (b, bc, br2) = coef["displacement"], coef["readback"]
        print(f"## {arm}: rate = {d:.3f}·v + {dc:.3f}·r (R² {dr2:.3f}); read-back = {b:.3f}·v + {bc:.3f}·r (R² {br2:.3f})")
        print("| actions | measured read-back/cmd | model | measured displacement/cmd | model |")
        print("|---|---|---|---|---|")
        n = len(ARMS[arm][1])
        test_rng = np.random.default_rng(args.seed + 1)
        for kind in by_kind:
            rows = by_kind[kind]
            a = rows[:, 0].reshape(-1, n)
            m_r, m_d = medians(a, rows[:, 2].reshape(-1, n), rows[:, 3].reshape(-1, n))
            seq = action_sequences(test_rng, n)[kind]
            rate, read = simulate(coef, seq)
            s_r, s_d = medians(seq[5:], rate[5:], read[5:])
            print(f"| {kind} | {m_r:.3f} | {s_r:.3f} | {m_d:.3f} | {s_d:.3f} |")
        print(
            f'    ("{arm}", ServoModel {{ displacement: {d:.4f}, displacement_carry: {dc:.4f}, '
            f"readback: {b:.4f}, readback_carry: {bc:.4f} }}),\n"
        )


if __name__ == "__main__":
    main()
