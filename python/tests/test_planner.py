"""Agent 8's planner from Python: plans start at the given configuration and end at a goal
whose forward kinematics reaches the target."""

import numpy as np

import reachrl


def test_plans_run_from_the_start_to_a_goal_at_the_target(cache):
    keys = dict(robot="panda", task="reach", agent=3, collisions=True, cache_dir=cache,
                set={"workspace.samples": 4000})
    env = reachrl.VectorEnv(6, seed=3, **keys)
    env.reset(seed=3)
    starts = env.state()["q"]
    # Reachable targets: the end-effector positions of other collision-free starts.
    other = reachrl.VectorEnv(6, seed=4, **keys)
    other.reset(seed=4)
    robot = reachrl.Robot("panda")
    targets, _ = robot.fk(other.state()["q"])
    plans = reachrl.Planner(**keys).plan(starts, targets)
    assert len(plans) == 6
    found = [p for p in plans if not isinstance(p, str)]
    assert len(found) >= 5, plans
    for i, p in enumerate(plans):
        if isinstance(p, str):
            assert p in ("no goal", "no free goal", "no path")
            continue
        assert p.ndim == 2 and p.shape[1] == 7 and len(p) >= 2
        np.testing.assert_allclose(p[0], starts[i], atol=1e-6)
        reached, _ = robot.fk(p[-1:])
        assert np.linalg.norm(reached[0] - targets[i]) < 2e-3
    bad = reachrl.Planner(**keys)
    try:
        bad.plan(starts[:, :6], targets)
    except ValueError as e:
        assert "q" in str(e)
    else:
        raise AssertionError("a 6-joint batch for the 7-joint Panda is refused")
