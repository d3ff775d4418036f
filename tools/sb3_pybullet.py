#!/usr/bin/env python3
"""Train Stable-Baselines3's PPO on a PyBullet Panda — the stack the thesis's agents ran on —
and print its training rate in env-steps/s, for the program's own rate beside it
(`tools/speed_vs_sb3_pybullet.sh` runs the two alternately).

The environment is the thesis's agent 3 on reach targets, built the way its author's code steps
PyBullet (the same step as `tools/fit_servo.py`): pybullet_data's `franka_panda/panda.urdf`
(fixed base, gravity), one physics client per environment. Each step reads the joint angles,
the end effector's position and its Jacobian (`calculateJacobian`), forms the damped
least-squares velocity J^T (J J^T + λ² I)^-1 K e (λ 0.05, K 1 s⁻¹), adds the policy's action,
bounds the command at the joints' speed limits and sends the position target q + dt·v
(dt 10 ms) to PyBullet's position servo, then runs 20 substeps of 0.5 ms (`--actuator servo`,
the thesis-code profile's actuator); or, as the program's default kinematic actuator does, sets
the joints to q + dt·v with no physics step (`--actuator kinematic`). The observation is
the joint angles, the DLS velocity and the position error; the reward −100·|e| − 0.1·|v|²;
1000-step episodes between uniform random joint vectors (the target is the end effector's
position at the second).

PPO takes the `[ppo]` table of a resolved training config (`--config`, by default the shipped
Panda reach agent 3 run's, the thesis's settings: 100 environments × 1000 steps, minibatch 2048,
10 epochs, learning rate 3e-4, Adam ε 1e-5, γ 0.95, GAE λ 0.95, clip 0.2, separate tanh actor
and critic of three 128-unit layers, initial log-std 0), mapped to SB3's keywords as
`python/examples/train_sb3.py` maps them; torch on `--threads`. The figure is the wall time of
`learn` alone (environment set-up excluded).

Needs: pybullet, numpy, torch, gymnasium, stable-baselines3 (measurement only; the program
never runs Python).
Usage: python3 tools/sb3_pybullet.py [--actuator kinematic|servo] [--steps 200000]
       [--config results/sweep/panda-reach-a3/config.toml] [--threads 2] [--seed 0] [--json FILE]
"""

import argparse
import json
import time
import tomllib

import gymnasium as gym
import numpy as np
import pybullet as p
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

ARM = list(range(7))
FINGERS = [9, 10]
EE_LINK = 11
FORCES = [87, 87, 87, 87, 12, 120, 120]
DT = 0.01
SUBSTEPS = 20
DAMPING = 0.05
GAIN = 1.0
EPISODE = 1000
SHIPPED_RUN_CONFIG = "results/sweep/panda-reach-a3/config.toml"


class PandaReachBullet(gym.Env):
    """One PyBullet Panda: DLS plus the policy's correction toward a reach target."""

    def __init__(self, seed, actuator):
        self.actuator = actuator
        self.sim = BulletClient(connection_mode=p.DIRECT)
        self.sim.setAdditionalSearchPath(pybullet_data.getDataPath())
        self.sim.setTimeStep(DT / SUBSTEPS)
        self.sim.setGravity(0, 0, -9.81)
        self.robot = self.sim.loadURDF("franka_panda/panda.urdf", useFixedBase=True)
        info = [self.sim.getJointInfo(self.robot, j) for j in ARM]
        self.lower = np.array([i[8] for i in info])
        self.upper = np.array([i[9] for i in info])
        self.speed = np.array([i[11] for i in info])
        self.rng = np.random.default_rng(seed)
        n = len(ARM)
        self.action_space = gym.spaces.Box(-self.speed.astype(np.float32), self.speed.astype(np.float32))
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (2 * n + 3,), np.float32)
        self.target = np.zeros(3)
        self.t = 0

    def _set(self, q):
        for j, v in zip(ARM, q):
            self.sim.resetJointState(self.robot, j, v, 0.0)

    def _ee(self):
        return np.array(self.sim.getLinkState(self.robot, EE_LINK, computeForwardKinematics=True)[4])

    def _read(self):
        q = np.array([s[0] for s in self.sim.getJointStates(self.robot, ARM)])
        e = self.target - self._ee()
        movable = list(q) + [0.0] * len(FINGERS)
        zeros = [0.0] * len(movable)
        jac, _ = self.sim.calculateJacobian(self.robot, EE_LINK, [0.0, 0.0, 0.0], movable, zeros, zeros)
        jac = np.array(jac)[:, : len(ARM)]
        pinv = jac.T @ np.linalg.solve(jac @ jac.T + DAMPING**2 * np.eye(3), GAIN * e)
        return q, pinv, e

    def _obs(self):
        self.q, self.pinv, self.e = self._read()
        return np.concatenate([self.q, self.pinv, self.e]).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self._set(self.rng.uniform(self.lower, self.upper))
        self.target = self._ee()
        self._set(self.rng.uniform(self.lower, self.upper))
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        v = np.clip(self.pinv + action, -self.speed, self.speed)
        if self.actuator == "servo":
            self.sim.setJointMotorControlArray(
                self.robot, ARM, p.POSITION_CONTROL, targetPositions=self.q + DT * v, forces=FORCES
            )
            for _ in range(SUBSTEPS):
                self.sim.stepSimulation()
        else:
            self._set(np.clip(self.q + DT * v, self.lower, self.upper))
        obs = self._obs()
        self.t += 1
        reward = -100.0 * np.linalg.norm(self.e) - 0.1 * float(v @ v)
        return obs, reward, False, self.t >= EPISODE, {}


def sb3_settings(ppo, torch):
    """SB3 PPO keywords for a config's `[ppo]` table, as `python/examples/train_sb3.py` maps them."""
    return dict(n_steps=ppo["n_steps"], batch_size=ppo["batch_size"], n_epochs=ppo["epochs"],
                learning_rate=ppo["learning_rate"], gamma=ppo["gamma"], gae_lambda=ppo["gae_lambda"],
                clip_range=ppo["clip_range"], vf_coef=ppo["vf_coef"], ent_coef=ppo["ent_coef"],
                max_grad_norm=ppo["max_grad_norm"],
                policy_kwargs=dict(net_arch=dict(pi=list(ppo["hidden"]), vf=list(ppo["hidden"])),
                                   activation_fn=torch.nn.Tanh, log_std_init=ppo["log_std_init"],
                                   optimizer_kwargs=dict(eps=ppo["adam_eps"])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--actuator", choices=["kinematic", "servo"], default="kinematic")
    ap.add_argument("--steps", type=int, default=200_000, help="environment steps to train")
    ap.add_argument("--config", default=SHIPPED_RUN_CONFIG, help="a resolved training config (a run's config.toml)")
    ap.add_argument("--threads", type=int, default=2, help="torch threads")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="also write the figures to this JSON file")
    args = ap.parse_args()

    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    torch.set_num_threads(args.threads)
    with open(args.config, "rb") as f:
        ppo = tomllib.load(f)["ppo"]
    venv = DummyVecEnv([lambda k=k: PandaReachBullet(args.seed * 1000 + k, args.actuator) for k in range(ppo["n_envs"])])
    model = PPO("MlpPolicy", venv, seed=args.seed, device="cpu", verbose=0, **sb3_settings(ppo, torch))
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.steps)
    wall = time.perf_counter() - t0
    steps = model.num_timesteps
    figures = {"trainer": "SB3 + PyBullet", "actuator": args.actuator, "env_steps": steps, "seconds": wall, "env_steps_per_s": steps / wall}
    print(f"SB3 + PyBullet ({args.actuator}): {steps} env steps in {wall:.1f} s: {steps / wall:,.0f} env-steps/s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1)


if __name__ == "__main__":
    main()
