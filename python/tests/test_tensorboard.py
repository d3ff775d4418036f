"""A training run's TensorBoard event files, read back by tbparse (TensorBoard's own reader),
hold metrics.csv's numbers. Needs the program (REACHRL_BIN, set by tests/python_package.rs)."""

import csv
import os
import subprocess

import numpy as np
import pytest

tbparse = pytest.importorskip("tbparse")


def test_event_files_hold_the_metrics_log(repo, tmp_path):
    binary = os.environ.get("REACHRL_BIN")
    if not binary:
        pytest.skip("REACHRL_BIN is not set (tests/python_package.rs sets it)")
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(
        f'robot = "{repo / "robots" / "planar2"}"\ntask = "reach"\nagent = 1\ntotal_steps = 1200\n'
        "[ppo]\nn_envs = 8\nn_steps = 50\nbatch_size = 100\nhidden = [16, 16]\n"
        "[workspace]\nsamples = 2000\n[eval]\nepisodes = 8\n"
    )
    subprocess.run([binary, "train", "--config", str(cfg), "--runs-dir", str(tmp_path / "runs"),
                    "--cache-dir", str(tmp_path / "cache"), "--quiet"], check=True, capture_output=True)
    run = tmp_path / "runs" / "tiny"
    with open(run / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 3
    df = tbparse.SummaryReader(str(run / "tensorboard")).scalars
    # Columns without a number (no episode ended in these short rollouts) are left out.
    assert {"rollout/region", "train/policy_loss", "train/entropy", "time/sps"} <= set(df["tag"])
    for tag, column in [("train/policy_loss", "policy_loss"), ("train/entropy", "entropy"),
                        ("train/approx_kl", "approx_kl")]:
        got = df[df["tag"] == tag].sort_values("step")
        assert list(got["step"]) == [int(r["env_steps"]) for r in rows]
        np.testing.assert_allclose(got["value"], [float(r[column]) for r in rows], rtol=1e-6, atol=1e-6)
