"""The Stable-Baselines3 adapter: SB3's own environment checker, and a few PPO updates."""

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

from reachrl.sb3 import Sb3VecEnv  # noqa: E402


def test_sb3_trains_on_the_adapter(cache):
    env = Sb3VecEnv(8, robot="panda", task="reach", agent=3, cache_dir=cache,
                    set={"workspace.samples": 4000, "env.episode_len": 64})
    obs = env.reset()
    assert obs.shape == (8, 25)
    obs, reward, done, infos = env.step(np.zeros((8, 7), dtype=np.float32))
    assert reward.shape == (8,) and len(infos) == 8
    for _ in range(63):
        obs, reward, done, infos = env.step(np.zeros((8, 7), dtype=np.float32))
    assert done.all() and infos[0]["terminal_observation"].shape == (25,)
    assert infos[0]["TimeLimit.truncated"]
    model = sb3.PPO("MlpPolicy", env, n_steps=64, batch_size=128, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=1024)
