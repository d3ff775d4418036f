"""A run on Agent 8's base (`env.base = "planner"`) from Python: the vector environment plans
every episode and shows the path velocity in `qd_pinv`; the state-only controller methods are
refused, since the base velocity depends on each episode's plan."""

import shutil

import numpy as np
import pytest

import reachrl


def test_the_planned_base_shows_path_velocities_and_refuses_state_only_control(repo, cache, tmp_path):
    run = tmp_path / "planned"
    shutil.copytree(repo / "results" / "best" / "panda-reach-coll", run)
    config = run / "config.toml"
    text = config.read_text()
    assert 'base = "nullspace"' in text
    config.write_text(text.replace('base = "nullspace"', 'base = "planner"'))
    keys = dict(cache_dir=cache, set={"workspace.samples": 4000, "threads": 1})
    planned = reachrl.VectorEnv(8, str(config), **keys)
    plain = reachrl.VectorEnv(8, str(config), cache_dir=cache,
                              set={"workspace.samples": 4000, "threads": 1, "env.base": "nullspace"})
    a, _ = planned.reset(seed=3)
    b, _ = plain.reset(seed=3)
    pinv = next(s for s in planned.obs_layout if s[0] == "qd_pinv")
    lo, hi = pinv[1], pinv[1] + pinv[2]
    np.testing.assert_array_equal(a[:, :lo], b[:, :lo])
    assert np.abs(a[:, lo:hi] - b[:, lo:hi]).max() > 1e-3, "path velocities, not Agent 7's"

    policy = reachrl.Policy.load(str(run))
    assert policy.residual(a).shape == (8, 7)
    s = planned.state()
    for method in (policy.observe, policy.act):
        with pytest.raises(ValueError, match="env.base"):
            method(s["q"], s["target_pos"], s["target_quat"], qd=s["qd"])
