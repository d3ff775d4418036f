"""The deployment contract: a shipped agent rebuilt from its exported ONNX file and that file's
``contract_json`` metadata alone (the observation, the base controller, the command rule,
switching and the actuator written here in numpy; only the arm's kinematics come from
elsewhere, as they would from any URDF library), checked step by step against the program."""

import json

import numpy as np
import pytest

ort = pytest.importorskip("onnxruntime")

import reachrl  # noqa: E402


def qmul(a, b):
    """Hamilton product of (x, y, z, w) quaternions, row-wise."""
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=1)


def conj(q):
    return q * np.array([-1, -1, -1, 1])


def w_nonnegative(q):
    return np.where(q[:, 3:4] < 0, -q, q)


class ContractController:
    """A controller built from the contract's words and numbers, nothing else of the program."""

    def __init__(self, contract, onnx_bytes, robot):
        self.c, self.robot = contract, robot
        self.session = ort.InferenceSession(onnx_bytes)
        self.input = self.session.get_inputs()[0].name
        joints = contract["robot"]["joints"]
        self.lower = np.array([j["lower"] if j["lower"] is not None else -np.inf for j in joints])
        self.upper = np.array([j["upper"] if j["upper"] is not None else np.inf for j in joints])
        self.limited = np.array([j["lower"] is not None for j in joints])
        self.vel = np.array([j["velocity_limit"] for j in joints])

    def base_velocity(self, q, dx, ee_quat, target_quat):
        bc, task = self.c["base_controller"], self.c["task"]
        k, gain = bc["damping"], bc["gain_per_s"]
        jac = self.robot.jacobian(q).astype(np.float64)
        out = np.zeros(q.shape)
        for e in range(len(q)):
            if task == "reach":
                j, v = jac[e, :3], gain * dx[e]
                d = np.linalg.norm(dx[e])
                if bc["far_error_distance_m"] > 0 and d > bc["far_error_distance_m"]:
                    v = v / bc["far_error_divisor"]
            else:
                err = w_nonnegative(qmul(target_quat[e:e + 1], conj(ee_quat[e:e + 1])))[0]
                s = np.linalg.norm(err[:3])
                rot = err[:3] * (2 * np.arctan2(s, err[3]) / s if s > 1e-7 else 2.0)
                j, v = jac[e], gain * np.concatenate([dx[e], rot])
            eye = k * k * np.eye(len(v))
            plain = j.T @ np.linalg.solve(j @ j.T + eye, v)
            base = bc["base"]
            if base["kind"] == "nullspace" and np.linalg.norm(dx[e]) >= base["joint_limits"]["handover_m"]:
                jl = base["joint_limits"]
                lo, hi = np.where(self.limited, self.lower, -1.0), np.where(self.limited, self.upper, 1.0)
                s = np.where(self.limited, np.clip((q[e] - (lo + hi) / 2) / ((hi - lo) / 2), -1, 1), 0)
                z = -jl["gain"] * s
                w = 1 + jl["weighting"] * 2 * np.abs(s) / np.maximum(1 - s * s, 1e-3)
                winv = np.where(plain * s > 0, 1 / w, 1.0)
                jw = j * winv
                out[e] = winv * (j.T @ np.linalg.solve(jw @ j.T + eye, v - j @ z)) + z
            else:
                out[e] = plain
        return out

    def step(self, q, qd, target_pos, target_quat):
        """The command, and the state the actuator rule gives after one step."""
        c = self.c
        pos, ee_quat = (x.astype(np.float64) for x in self.robot.fk(q))
        dx = target_pos - pos
        qd_pinv = self.base_velocity(q, dx, ee_quat, target_quat)
        dq = w_nonnegative(qmul(ee_quat, conj(target_quat)))[:, [3, 0, 1, 2]]  # written (w, x, y, z)
        parts = {"q": np.where(self.limited, q, (q + np.pi) % (2 * np.pi) - np.pi), "qd": qd, "dx": dx,
                 "S": (np.linalg.norm(dx, axis=1) < c["success_radius_m"])[:, None].astype(float),
                 "qd_pinv": qd_pinv, "dq": dq, "x_ee": pos, "x_target": target_pos}
        obs = np.zeros((len(q), c["observation"]["dim"]), dtype=np.float32)
        for s in c["observation"]["slices"]:
            obs[:, s["start"]:s["start"] + s["len"]] = parts[s["name"]]
        outputs = [o.name for o in self.session.get_outputs()]
        action = self.session.run(None, {self.input: obs})[outputs.index("action")].astype(np.float64)
        radius = c["action"]["switching_radius_m"]
        if radius is not None:
            action[np.linalg.norm(dx, axis=1) < radius] = 0.0
        b = c["command"]["action_bound"]
        bound = (lambda x: np.clip(x, -b, b)) if b else (lambda x: x)
        cmd = bound(qd_pinv + bound(action)) if c["control"] == "hybrid" else bound(action)
        assert c["actuator"]["kind"] == "kinematic"
        v = np.clip(cmd, -self.vel, self.vel)
        free = q + v * c["dt_s"]
        nxt = np.where(self.limited, np.clip(free, self.lower, self.upper), (free + np.pi) % (2 * np.pi) - np.pi)
        return obs, nxt, np.where(self.limited, (nxt - q) / c["dt_s"], v)


@pytest.mark.parametrize("shipped", ["panda-reach", "jaco6-pose"])
def test_a_shipped_agent_rebuilt_from_its_onnx_contract_follows_the_program(repo, cache, shipped):
    run = repo / "results" / "best" / shipped
    policy = reachrl.Policy.load(str(run))
    session = ort.InferenceSession(policy.onnx())
    contract = json.loads(session.get_modelmeta().custom_metadata_map["contract_json"])
    assert contract == policy.contract
    robot = reachrl.Robot(contract["robot"]["name"])
    assert [j["name"] for j in contract["robot"]["joints"]] == robot.joint_names
    assert (contract["robot"]["base_link"], contract["robot"]["ee_link"]) == (robot.base_link, robot.ee_link)
    outside = ContractController(contract, policy.onnx(), robot)
    n = 12
    env = reachrl.VectorEnv(n, str(run / "config.toml"), cache_dir=cache, set={"workspace.samples": 4000})
    obs, _ = env.reset(seed=2)
    s = env.state()
    tp, tq = s["target_pos"].astype(np.float64), s["target_quat"].astype(np.float64)
    for t in range(120):
        q, qd = s["q"].astype(np.float64), s["qd"].astype(np.float64)
        mine, q_next, _ = outside.step(q, qd, tp, tq)
        np.testing.assert_allclose(mine, obs, atol=5e-4, rtol=1e-3, err_msg=f"observation at step {t}")
        residual = policy.residual(obs)
        residual[np.linalg.norm(obs[:, 2 * robot.dof:2 * robot.dof + 3], axis=1) < policy.switching_radius] = 0
        obs, *_ = env.step(residual)
        s = env.state()
        np.testing.assert_allclose(q_next, s["q"], atol=2e-3, err_msg=f"configuration after step {t}")

