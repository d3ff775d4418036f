"""reachrl: robot arms that reach positions and poses, from Python.

The program's own environments, kinematics, base controllers and trained policies, batched
over numpy arrays (float32, one row per environment or configuration):

- :class:`VectorEnv` — a training config's environments as a Gymnasium ``VectorEnv``
  (``reachrl.sb3.Sb3VecEnv`` adapts it to Stable-Baselines3);
- :class:`Robot` — forward kinematics and Jacobians of a shipped arm or any URDF;
- :class:`BaseController` — Agents 5, 6 and 7 (DLS, joint-limit handling, the damper);
- :class:`Planner` — Agent 8's plans: a collision-free IK goal and a joint path to it;
- :class:`Policy` — a trained or shipped run: its residual, and the whole controller for states.

Config keys are given as keywords (``robot="panda", task="reach", agent=3``) or by their
dotted paths in ``set`` (``set={"env.reward.velocity": 0.0}``), read and checked exactly as
``reachrl train --config FILE --set KEY=VALUE`` reads them.
"""

from ._native import __version__
from .controllers import BaseController, Planner, Policy
from .robot import Robot
from .vector_env import VectorEnv

__all__ = ["BaseController", "Planner", "Policy", "Robot", "VectorEnv", "__version__"]
