"""Stable-Baselines3's PPO trained on reachrl's environments with a training config's PPO
settings, then evaluated on the program's fixed test episodes. Needs
`pip install stable-baselines3`.

A short run:

    python python/examples/train_sb3.py --steps 200000

The cross-check of the program's own PPO (docs/python.md, "PPO cross-check"): the config's full
length, one seed per call, the figures written as JSON beside `reachrl eval --json`'s:

    python python/examples/train_sb3.py --config panda_reach_agent3 --seed 0 --out sb3-s0.json

With `--checkpoint-dir DIR` the model is saved there after every `--save-every` rollouts (SB3's
own zip: policy and optimiser) and a later call with the same directory continues from it: the
episodes restart, the policy and optimiser carry on, and the training wall time adds up. Such a
continued run is not bit-identical to an uninterrupted one.

The settings come from the config's `[ppo]` table: environments, rollout length, minibatch,
epochs, learning rate, Adam's epsilon, gamma, GAE lambda, clip range, value and entropy
coefficients, gradient clipping, hidden layers (separate tanh actor and critic, as the program's)
and the initial log-std. Total steps default to the config's.
"""

import argparse
import json
import os
import time
import tomllib

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

import reachrl
from reachrl.sb3 import Sb3VecEnv


def sb3_settings(ppo: dict) -> dict:
    """SB3 PPO keywords for a config's `[ppo]` table."""
    if ppo.get("normalize_observations"):
        raise SystemExit("[ppo] normalize_observations = true has no SB3 counterpart here")
    return dict(n_steps=ppo["n_steps"], batch_size=ppo["batch_size"], n_epochs=ppo["epochs"],
                learning_rate=ppo["learning_rate"], gamma=ppo["gamma"], gae_lambda=ppo["gae_lambda"],
                clip_range=ppo["clip_range"], vf_coef=ppo["vf_coef"], ent_coef=ppo["ent_coef"],
                max_grad_norm=ppo["max_grad_norm"],
                policy_kwargs=dict(net_arch=dict(pi=list(ppo["hidden"]), vf=list(ppo["hidden"])),
                                   activation_fn=torch.nn.Tanh, log_std_init=ppo["log_std_init"],
                                   optimizer_kwargs=dict(eps=ppo["adam_eps"])))


class Checkpoints(BaseCallback):
    """Saves the model and the wall time so far to `dir` after every `every` rollouts."""

    def __init__(self, dir: str, every: int, wall_before: float):
        super().__init__()
        self.dir, self.every, self.wall_before = dir, every, wall_before
        self.start, self.rollouts = time.perf_counter(), 0

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.rollouts += 1
        if self.rollouts % self.every == 0:
            self.save()

    def wall(self) -> float:
        return self.wall_before + time.perf_counter() - self.start

    def save(self) -> None:
        self.model.save(os.path.join(self.dir, "model.tmp.zip"))
        os.replace(os.path.join(self.dir, "model.tmp.zip"), os.path.join(self.dir, "model.zip"))
        with open(os.path.join(self.dir, "progress.json.tmp"), "w") as f:
            json.dump({"env_steps": int(self.model.num_timesteps), "train_wall_s": self.wall()}, f)
        os.replace(os.path.join(self.dir, "progress.json.tmp"), os.path.join(self.dir, "progress.json"))


def evaluate(model, config: str, episodes: int) -> dict:
    """Deterministic actions on the config's first `episodes` fixed test episodes, each run to
    its end: MAE, SR@1cm and SR@5cm of the final distance, as `reachrl eval` reports them."""
    test = reachrl.VectorEnv(episodes, config)
    starts, targets = test.test_episodes(episodes)
    obs, _ = test.reset(options={"starts": starts, "targets": targets})
    final = np.full(episodes, np.nan)
    while np.isnan(final).any():
        action, _ = model.predict(obs, deterministic=True)
        obs, _, _, _, info = test.step(action)
        if "final_distance" in info:
            ended = info["_final_distance"] & np.isnan(final)
            final[ended] = info["final_distance"][ended]
    return {"episodes": episodes, "mae_cm": float(100 * final.mean()),
            "success_1cm": float((final < 0.01).mean()), "success_5cm": float((final < 0.05).mean())}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="panda_reach_agent3", help="training config: a TOML file or a shipped config's name")
    ap.add_argument("--steps", type=int, help="training steps (default: the config's)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the environments and of SB3")
    ap.add_argument("--episodes", type=int, default=1000, help="test episodes")
    ap.add_argument("--threads", type=int, default=2, help="torch threads")
    ap.add_argument("--out", help="write the figures here as JSON")
    ap.add_argument("--checkpoint-dir", help="save the model here, and continue from the one saved here")
    ap.add_argument("--save-every", type=int, default=10, help="rollouts between checkpoints")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    probe = reachrl.VectorEnv(1, a.config)
    ppo = tomllib.loads(probe.config_toml)["ppo"]
    steps = a.steps or probe.total_steps
    env = Sb3VecEnv(ppo["n_envs"], a.config)
    saved = a.checkpoint_dir and os.path.join(a.checkpoint_dir, "model.zip")
    if saved and os.path.exists(saved):
        model = PPO.load(saved, env=env, device="cpu")
        with open(os.path.join(a.checkpoint_dir, "progress.json")) as f:
            wall_before = json.load(f)["train_wall_s"]
        print(f"continuing {saved} at {model.num_timesteps} steps")
    else:
        model = PPO("MlpPolicy", env, seed=a.seed, device="cpu", verbose=1, **sb3_settings(ppo))
        wall_before = 0.0
    if a.checkpoint_dir:
        os.makedirs(a.checkpoint_dir, exist_ok=True)
    callback = Checkpoints(a.checkpoint_dir, a.save_every, wall_before) if a.checkpoint_dir else None
    start = time.perf_counter()
    model.learn(total_timesteps=max(steps - model.num_timesteps, 0), callback=callback,
                reset_num_timesteps=False)
    wall = callback.wall() if callback else time.perf_counter() - start
    if callback:
        callback.save()
    figures = {"trainer": f"stable-baselines3 {__import__('stable_baselines3').__version__}",
               "torch": torch.__version__, "config": a.config, "seed": a.seed, "env_steps": int(model.num_timesteps),
               "train_wall_s": wall, **evaluate(model, a.config, a.episodes)}
    print(json.dumps(figures, indent=2))
    if a.out:
        with open(a.out, "w") as f:
            json.dump(figures, f, indent=2)


if __name__ == "__main__":
    main()
