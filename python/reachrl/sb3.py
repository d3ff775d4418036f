"""The environments as a Stable-Baselines3 ``VecEnv`` (``pip install stable-baselines3``).

SB3 expects a finished episode's final observation in ``infos[i]["terminal_observation"]``
and a per-environment list of info dicts; ``Sb3VecEnv`` gives both around
:class:`reachrl.VectorEnv`.
"""

from typing import Any, List, Optional

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from .vector_env import VectorEnv


class Sb3VecEnv(VecEnv):
    """``Sb3VecEnv(num_envs, config=None, **keys)``, keys as for :class:`reachrl.VectorEnv`."""

    def __init__(self, num_envs: int, config: Optional[str] = None, **keys):
        self.env = VectorEnv(num_envs, config, **keys)
        super().__init__(num_envs, self.env.single_observation_space, self.env.single_action_space)
        self._actions = None
        self._seed = None

    def reset(self):
        obs, _ = self.env.reset(seed=self._seed)
        self._seed = None
        return obs

    def seed(self, seed: Optional[int] = None):
        self._seed = seed
        return [seed] * self.num_envs

    def step_async(self, actions):
        self._actions = actions

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.env.step(self._actions)
        done = terminated | truncated
        infos: List[dict] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            infos[i] = {"terminal_observation": info["final_obs"][i],
                        "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
                        "final_distance": float(info["final_distance"][i])}
        return obs, reward, done, infos

    def close(self):
        pass

    def get_attr(self, attr_name: str, indices=None) -> List[Any]:
        return [getattr(self.env, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *args, indices=None, **kwargs) -> List[Any]:
        return [getattr(self.env, method_name)(*args, **kwargs)] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class, indices=None) -> List[bool]:
        return [False] * len(self._indices(indices))

    def _indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else list(indices)
