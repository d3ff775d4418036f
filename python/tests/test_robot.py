"""Kinematics from Python: the Jacobian against finite differences of FK, FK against the
environment's own position error."""

import numpy as np
import pytest

import reachrl


def test_the_jacobian_is_the_derivative_of_forward_kinematics():
    robot = reachrl.Robot("panda")
    assert robot.dof == 7 and robot.joint_names[0] == "fer_joint1"
    rng = np.random.default_rng(0)
    q = rng.uniform(robot.lower, robot.upper, (5, robot.dof)).astype(np.float32)
    jac = robot.jacobian(q)
    assert jac.shape == (5, 6, 7)
    h = 1e-3
    for k in range(robot.dof):
        dq = np.zeros_like(q)
        dq[:, k] = h
        (p1, _), (p0, _) = robot.fk(q + dq), robot.fk(q - dq)
        np.testing.assert_allclose((p1 - p0) / (2 * h), jac[:, :3, k], atol=2e-3)


def test_forward_kinematics_agrees_with_the_environment(cache):
    env = reachrl.VectorEnv(16, robot="ur5", task="reach", agent=3, cache_dir=cache,
                            set={"workspace.samples": 2000})
    obs, _ = env.reset(seed=1)
    state = env.state()
    pos, quat = reachrl.Robot("ur5").fk(state["q"])
    start = {name: s for name, s, _, _ in env.obs_layout}["dx"]
    np.testing.assert_allclose(obs[:, start:start + 3], state["target_pos"] - pos, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-5)


def test_a_configuration_of_the_wrong_width_is_an_error():
    with pytest.raises(ValueError, match=r"expected \(n, 6\)"):
        reachrl.Robot("jaco6").fk(np.zeros((2, 7)))
    with pytest.raises(ValueError, match="Panda"):
        reachrl.Robot("Panda")
