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


def test_the_cross_check_example_takes_the_configs_settings_and_continues(repo, tmp_path):
    """`examples/train_sb3.py`: SB3's PPO gets the config's `[ppo]` settings; a run given its
    checkpoint directory again continues to the new total, and the figures are written."""
    import json
    import subprocess
    import sys

    cfg = tmp_path / "tiny.toml"
    cfg.write_text('robot = "panda"\ntask = "reach"\nagent = 3\ntotal_steps = 1024\n'
                   "[env]\nepisode_len = 64\n[workspace]\nsamples = 4000\n"
                   "[ppo]\nn_envs = 8\nn_steps = 64\nbatch_size = 128\nepochs = 2\ngamma = 0.9\n"
                   "learning_rate = 0.001\nhidden = [16, 8]\nclip_range = 0.3\n")
    example = repo / "python" / "examples" / "train_sb3.py"
    run = lambda *extra: subprocess.run(  # noqa: E731
        [sys.executable, str(example), "--config", str(cfg), "--episodes", "8", "--threads", "1",
         "--checkpoint-dir", str(tmp_path / "ckpt"), "--save-every", "1", "--out", str(tmp_path / "out.json"), *extra],
        capture_output=True, text=True, cwd=tmp_path)
    first = run()
    assert first.returncode == 0, first.stderr
    figures = json.loads((tmp_path / "out.json").read_text())
    assert figures["env_steps"] == 1024 and figures["episodes"] == 8
    assert 0 <= figures["success_5cm"] <= 1 and figures["mae_cm"] > 0
    model = sb3.PPO.load(str(tmp_path / "ckpt" / "model.zip"), device="cpu")
    assert (model.n_steps, model.batch_size, model.n_epochs, model.gamma) == (64, 128, 2, 0.9)
    assert model.learning_rate == 0.001 and model.clip_range(1.0) == 0.3
    assert model.policy.net_arch == {"pi": [16, 8], "vf": [16, 8]}
    second = run("--steps", "2048")
    assert second.returncode == 0, second.stderr
    assert "continuing" in second.stdout + second.stderr
    assert json.loads((tmp_path / "out.json").read_text())["env_steps"] == 2048
