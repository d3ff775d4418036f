"""The batched environment as a Gymnasium VectorEnv."""

import gymnasium
import numpy as np
import pytest

import reachrl


def make(cache, n=32, **keys):
    keys.setdefault("set", {})
    keys["set"] = {"workspace.samples": 4000, "env.episode_len": 300, **keys["set"]}
    return reachrl.VectorEnv(n, robot="panda", task="reach", agent=3, cache_dir=cache, **keys)


def test_spaces_shapes_and_a_zero_residual_that_is_plain_dls(cache):
    env = make(cache)
    assert isinstance(env, gymnasium.vector.VectorEnv)
    assert env.single_observation_space.shape == (7 + 7 + 3 + 1 + 7,)
    assert env.action_space.shape == (32, 7)
    # The training length the config implies: agent 3's default, or the key where set.
    assert env.total_steps == 18_000_000
    assert make(cache, n=1, set={"total_steps": 5000}).total_steps == 5000
    obs, info = env.reset(seed=0)
    assert obs.shape == (32, 25) and obs.dtype == np.float32 and info == {}
    d0 = np.linalg.norm(obs[:, 14:17], axis=1)
    zero = np.zeros((32, 7), dtype=np.float32)
    for t in range(299):
        obs, reward, term, trunc, info = env.step(zero)
        assert reward.shape == (32,) and np.all(np.isfinite(reward))
        assert not trunc.any()
    obs, reward, term, trunc, info = env.step(zero)
    assert trunc.all() and not term.any()
    assert info["_final_obs"].all() and info["final_obs"][3].shape == (25,)
    # The episode restarted: the new observation is not the final one.
    assert not np.allclose(obs[3], info["final_obs"][3])
    # DLS alone closes most of the distance.
    assert np.median(info["final_distance"]) < 0.25 * np.median(d0)


def test_seeds_repeat_and_differ(cache):
    a, _ = make(cache).reset(seed=4)
    b, _ = make(cache).reset(seed=4)
    c, _ = make(cache).reset(seed=5)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_fixed_episodes_start_where_asked(cache):
    env = make(cache, n=8)
    starts, targets = env.test_episodes(8)
    env.reset(options={"starts": starts, "targets": targets})
    first = env.state()["q"].copy()
    env.reset(options={"starts": starts, "targets": targets})
    np.testing.assert_array_equal(env.state()["q"], first)


def test_collisions_terminate_and_penalise(cache):
    env = make(cache, n=64, collisions=True, set={"env.episode_len": 400})
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    terminated = 0
    for _ in range(400):
        a = rng.uniform(-2, 2, (64, 7)).astype(np.float32)
        _, reward, term, _, _ = env.step(a)
        terminated += int(term.sum())
        if term.any():
            assert reward[term].max() < -5  # λ_coll = 10
    assert terminated > 0


def test_bad_keys_are_errors_naming_them(cache):
    with pytest.raises(ValueError, match="velocty"):
        make(cache, set={"env.reward.velocty": 0.0})
    with pytest.raises(TypeError, match="dotted path"):
        reachrl.VectorEnv(4, robot="panda", task="reach", agent=3, gamma=0.9)
    with pytest.raises(ValueError, match="actions"):
        make(cache, n=4).step(np.zeros((3, 7)))
