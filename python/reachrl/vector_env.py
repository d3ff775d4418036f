"""A training config's environments as a Gymnasium ``VectorEnv``.

The program steps every environment at once (no per-environment Python loop); finished
episodes restart in the same step, Gymnasium's ``SAME_STEP`` autoreset: the returned
observation is the new episode's, and ``info["final_obs"]`` holds the final observation of
each environment whose episode ended (``info["_final_obs"]`` marks them), beside
``info["final_distance"]`` (m).
"""

from typing import Any, Dict, Optional

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector.utils import batch_space

from . import _native
from ._config import config_keys


class VectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` environments of a training config.

    ``config`` is a TOML file or a shipped config's name (``panda_reach_agent3``); keywords
    set its top-level keys (``robot``, ``task``, ``agent``, ``collisions``, ``profile``,
    ``threads``, ``backend``, ...), ``set`` any key by its dotted path. Actions are joint
    velocities (rad/s): for hybrid agents (3, 4) the residual added to the base controller's.
    """

    metadata = {"autoreset_mode": gymnasium.vector.AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int, config: Optional[str] = None, *, seed: Optional[int] = None,
                 set: Optional[Dict[str, Any]] = None, cache_dir: Optional[str] = None, **keys):
        self._args = (num_envs, config, config_keys(keys, set), cache_dir)
        self._env = _native.Env(num_envs, config, self._args[2], seed, cache_dir)
        self.num_envs = num_envs
        self.dof = self._env.dof
        self.obs_layout = list(self._env.obs_layout)
        self.config_toml = self._env.config_toml
        self.total_steps = self._env.total_steps
        self.device = self._env.device
        limits = np.array(self._env.action_limits, dtype=np.float32)
        self.single_action_space = spaces.Box(-limits, limits, dtype=np.float32)
        dim = self._env.obs_dim
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (dim,), dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        """Fresh episodes everywhere. ``seed`` rebuilds the environments with that seed;
        ``options={"starts": [...], "targets": [...]}`` starts environment i at workspace point
        ``starts[i]`` with the target of point ``targets[i]`` (``test_episodes`` gives the
        program's fixed ones)."""
        super().reset(seed=seed)
        if seed is not None:
            n, config, keys, cache = self._args
            self._env = _native.Env(n, config, keys, int(seed), cache)
        if options and "starts" in options:
            obs = self._env.reset_to(list(map(int, options["starts"])), list(map(int, options["targets"])))
        else:
            obs = self._env.reset()
        return obs, {}

    def step(self, actions):
        a = np.ascontiguousarray(actions, dtype=np.float32)
        if a.size != self.num_envs * self.dof:
            raise ValueError(f"actions: shape {np.shape(actions)}, expected ({self.num_envs}, {self.dof})")
        a = a.reshape(self.num_envs, self.dof)
        obs, reward, terminated, truncated, final_obs, final_distance = self._env.step(a)
        info: Dict[str, Any] = {}
        done = terminated | truncated
        if done.any():
            finals = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(done):
                finals[i] = final_obs[i]
            info = {"final_obs": finals, "_final_obs": done,
                    "final_distance": np.where(done, final_distance, np.nan), "_final_distance": done}
        return obs, reward, terminated, truncated, info

    def test_episodes(self, count: int):
        """The first ``count`` fixed test episodes as (start points, target points)."""
        return self._env.test_episodes(count)

    def state(self) -> Dict[str, np.ndarray]:
        """``q``, ``qd`` ``(n, dof)``, ``target_pos`` ``(n, 3)``, ``target_quat`` ``(n, 4)``
        (x, y, z, w) and ``t`` (steps into the episode)."""
        return self._env.state()
