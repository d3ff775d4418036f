"""Controllers for batches of states: the base controllers alone, and trained policies."""

import json
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _native
from ._config import config_keys, rows


def _states(dof, q, qd, target_pos, target_quat):
    q = rows(q, dof, "q")
    qd = np.zeros_like(q) if qd is None else rows(qd, dof, "qd")
    tp = rows(target_pos, 3, "target_pos")
    if target_quat is None:
        target_quat = np.tile(np.array([0.0, 0.0, 0.0, 1.0], dtype=np.float32), (len(q), 1))
    return q, qd, tp, rows(target_quat, 4, "target_quat")


class BaseController:
    """A task's base controller alone: Agent 5 (DLS), 6 (``env.base="nullspace"``: joint-limit
    handling) or 7 (Agent 6 with ``env.damper.*`` set: the self-collision damper).

    Keys as for :class:`reachrl.VectorEnv`; :meth:`agent` builds the numbered ones.
    """

    def __init__(self, config: Optional[str] = None, *, set: Optional[Dict[str, Any]] = None,
                 cache_dir: Optional[str] = None, **keys):
        keys.setdefault("agent", 3)
        self._native = _native.BaseController(config, config_keys(keys, set), cache_dir)
        self.dof = self._native.dof

    @classmethod
    def agent(cls, number: int, robot: str, task: str = "reach", **keys) -> "BaseController":
        """Agent 5, 6 or 7 of the program's tables on ``robot`` for ``task``."""
        bases = {
            5: {"env.base": "dls"},
            6: {"env.base": "nullspace"},
            7: {"env.base": "nullspace", "env.damper.influence": 0.03, "env.damper.safety": 0.01,
                "env.damper.gain": 1.0},
        }
        if number not in bases:
            raise ValueError(f"agent {number}: the base controllers are agents 5, 6 and 7")
        set_ = dict(bases[number], **keys.pop("set", {}))
        return cls(robot=robot, task=task, set=set_, **keys)

    def command(self, q, target_pos, target_quat=None, qd=None) -> np.ndarray:
        """Joint velocity commands ``(n, dof)`` (rad/s, before the joints' velocity limits)."""
        return self._native.command(_states(self.dof, q, qd, target_pos, target_quat))


class Planner:
    """Agent 8's planner: for each state, a collision-free joint goal from batched IK with
    restarts (the solution nearest the start), then a joint path to it checked on the sphere
    model where ``collisions=True`` (straight where free, else RRT-Connect), as ``reachrl eval
    --agent planner`` plans its episodes. Keys as for :class:`reachrl.VectorEnv`; the IK restarts
    come from the config's workspace.
    """

    def __init__(self, config: Optional[str] = None, *, set: Optional[Dict[str, Any]] = None,
                 cache_dir: Optional[str] = None, **keys):
        keys.setdefault("agent", 3)
        self._native = _native.Planner(config, config_keys(keys, set), cache_dir)
        self.dof = self._native.dof

    def plan(self, q, target_pos, target_quat=None) -> List[Union[np.ndarray, str]]:
        """One plan per row: the waypoints ``(k, dof)`` from ``q`` to the goal, or why there is
        none (``"no goal"``, ``"no free goal"``, ``"no path"``). ``target_quat`` (x, y, z, w) is
        read by the pose task only."""
        return self._native.plan(_states(self.dof, q, None, target_pos, target_quat))


class Policy:
    """A trained run directory (``runs/<name>``) or a shipped one (``results/best/panda-reach``).

    ``residual(obs)`` is what the network adds; ``act(q, qd, target_pos, target_quat)`` is the
    whole controller evaluation runs — base velocity, damper, residual, switching and action
    bound — so an arm outside the program runs the agent from its states alone.
    """

    def __init__(self, run_dir: str, cache_dir: Optional[str] = None):
        self._native = _native.Policy(str(run_dir), cache_dir)
        n = self._native
        self.name, self.agent, self.hybrid = n.name, n.agent, n.hybrid
        self.dof, self.obs_dim = n.dof, n.obs_dim
        self.switching_radius = n.switching_radius
        self.action_limits = np.array(n.action_limits, dtype=np.float32)
        self.obs_layout = list(n.obs_layout)
        self.config_toml = n.config_toml
        self.contract = json.loads(n.contract_json)

    def onnx(self) -> bytes:
        """The actor as ONNX, as ``reachrl export`` writes it; its metadata's ``contract_json``
        entry is :attr:`contract`."""
        return self._native.onnx()

    @classmethod
    def load(cls, run_dir: str, cache_dir: Optional[str] = None) -> "Policy":
        """The policy of ``run_dir``: its newest checkpoint, or a shipped policy."""
        return cls(run_dir, cache_dir)

    def residual(self, obs) -> np.ndarray:
        """Deterministic actions ``(n, dof)`` for observations ``(n, obs_dim)``."""
        return self._native.residual(rows(obs, self.obs_dim, "obs"))

    def observe(self, q, target_pos, target_quat=None, qd=None) -> np.ndarray:
        """The observations ``(n, obs_dim)`` the policy reads at these states."""
        return self._native.observe(_states(self.dof, q, qd, target_pos, target_quat))

    def act(self, q, target_pos, target_quat=None, qd=None,
            switching: Union[bool, float] = True) -> np.ndarray:
        """Joint velocity commands ``(n, dof)`` (rad/s, before the joints' velocity limits).

        ``qd`` is the velocity read back after the last step (zero at an episode start).
        ``switching``: True sends no residual within the run's switching radius of the target
        (the tables' "/Sw" rows, the shipped best agents' setting; hybrid agents only), False
        never switches, a number is the radius in metres.
        """
        if switching is True:
            radius = self.switching_radius if self.hybrid else None
        elif switching is False:
            radius = None
        else:
            radius = float(switching)
        return self._native.act(_states(self.dof, q, qd, target_pos, target_quat), radius)
