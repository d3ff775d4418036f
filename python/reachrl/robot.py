"""Forward kinematics and Jacobians of a shipped arm or any URDF."""

import numpy as np

from . import _native
from ._config import rows


class Robot:
    """A robot arm: ``Robot("panda")``, a ``robot.toml`` or a URDF path.

    Poses are in the base link's frame; quaternions are (x, y, z, w) everywhere in this package.
    """

    def __init__(self, spec: str):
        self._native = _native.Robot(spec)
        self.name = self._native.name
        self.dof = self._native.dof
        self.joint_names = list(self._native.joint_names)
        self.lower = np.array(self._native.lower, dtype=np.float32)
        self.upper = np.array(self._native.upper, dtype=np.float32)
        self.velocity_limits = np.array(self._native.velocity_limits, dtype=np.float32)
        self.base_link = self._native.base_link
        self.ee_link = self._native.ee_link

    def fk(self, q):
        """End-effector positions ``(n, 3)`` and orientations ``(n, 4)`` of configurations ``(n, dof)``."""
        return self._native.fk(rows(q, self.dof, "q"))

    def jacobian(self, q):
        """End-effector Jacobians ``(n, 6, dof)``: rows 0–2 linear, 3–5 angular velocity."""
        return self._native.jacobian(rows(q, self.dof, "q"))

    def __repr__(self):
        return repr(self._native)
