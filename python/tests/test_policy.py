"""A shipped agent deployed from Python: the whole controller run from states alone (an arm
outside the program, integrated here in numpy) follows the program's own episodes."""

import numpy as np
import pytest

import reachrl


def integrate(robot, q, cmd, dt):
    """The kinematic arm: the command within the velocity limits, the positions within theirs."""
    v = np.clip(cmd, -robot.velocity_limits, robot.velocity_limits)
    nxt = np.clip(q + v * dt, robot.lower, robot.upper)
    return nxt, (nxt - q) / dt


@pytest.mark.parametrize("shipped", ["panda-reach", "panda-reach-coll"])
def test_a_shipped_agent_runs_from_its_states_as_the_program_runs_it(repo, cache, shipped):
    run = repo / "results" / "best" / shipped
    policy = reachrl.Policy.load(str(run))
    assert policy.hybrid and policy.dof == 7
    n, steps = 24, 150
    env = reachrl.VectorEnv(n, str(run / "config.toml"), cache_dir=cache,
                            set={"workspace.samples": 4000, "threads": 1})
    robot = reachrl.Robot("panda")
    obs, _ = env.reset(seed=3)
    s = env.state()
    q, qd, tp, tq = s["q"], s["qd"], s["target_pos"], s["target_quat"]
    start = np.linalg.norm(obs[:, 14:17], axis=1)
    dt = float(np.float32(0.01))
    radius = policy.switching_radius
    for t in range(steps):
        # The program: its observation, the residual with switching, its step.
        np.testing.assert_allclose(policy.observe(q, tp, tq, qd), obs, atol=2e-4, rtol=1e-4)
        residual = policy.residual(obs)
        near = np.linalg.norm(obs[:, 14:17], axis=1) < radius
        residual[near] = 0.0
        obs, _, term, trunc, _ = env.step(residual)
        assert not (term | trunc).any()
        # Outside: the whole controller from the state, the kinematic arm integrated here.
        q, qd = integrate(robot, q, policy.act(q, tp, tq, qd), dt)
        np.testing.assert_allclose(q, env.state()["q"], atol=1e-3, err_msg=f"step {t}")
        q, qd = env.state()["q"], env.state()["qd"]  # no drift between the two
    final = np.linalg.norm(tp - robot.fk(q)[0], axis=1)
    assert np.median(final) < min(0.05, 0.3 * np.median(start)), (final, start)


def test_the_base_controllers_are_agents_5_6_and_7(repo, cache):
    robot = reachrl.Robot("panda")
    rng = np.random.default_rng(1)
    q = rng.uniform(robot.lower, robot.upper, (10, 7)).astype(np.float32)
    target = robot.fk(rng.uniform(robot.lower, robot.upper, (10, 7)).astype(np.float32))[0]
    a5 = reachrl.BaseController.agent(5, "panda", cache_dir=cache).command(q, target)
    a6 = reachrl.BaseController.agent(6, "panda", cache_dir=cache).command(q, target)
    a7 = reachrl.BaseController.agent(7, "panda", cache_dir=cache).command(q, target)
    assert a5.shape == (10, 7) and not np.allclose(a5, a6)
    # DLS moves the end effector toward the target: J·qd has a positive share along dx.
    dx = target - robot.fk(q)[0]
    v = np.einsum("nij,nj->ni", robot.jacobian(q)[:, :3], a5)
    assert (np.sum(v * dx, axis=1) > 0).all()
    # The damper changes the command only near a self-collision.
    assert np.abs(a7 - a6).max() < 10 * np.abs(a6).max()
    with pytest.raises(ValueError, match="agents 5, 6 and 7"):
        reachrl.BaseController.agent(4, "panda")
