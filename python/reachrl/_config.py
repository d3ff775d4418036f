"""Keyword config keys as the dotted keys the native module reads."""

from typing import Any, Dict, Optional

import numpy as np

# Top-level keys of a training config that may be given as keywords.
TOP_LEVEL = ("robot", "task", "agent", "collisions", "profile", "seed", "threads", "backend", "precision", "name")


def config_keys(keys: Dict[str, Any], set: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """The keyword keys and the ``set`` dict as one dict of dotted keys (``set`` wins)."""
    unknown = sorted(k for k in keys if k not in TOP_LEVEL)
    if unknown:
        raise TypeError(
            f"unknown keyword(s) {unknown}: give {', '.join(TOP_LEVEL)} as keywords "
            "and any other config key by its dotted path in set={...}, e.g. set={'env.reward.velocity': 0.0}"
        )
    out = {k: v for k, v in keys.items() if v is not None}
    out.update(set or {})
    return out


def rows(x, cols: int, what: str) -> np.ndarray:
    """``x`` as a C-contiguous float32 ``(n, cols)`` array (one row where 1-D)."""
    a = np.ascontiguousarray(x, dtype=np.float32)
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != cols:
        raise ValueError(f"{what}: shape {np.shape(x)}, expected (n, {cols})")
    return a
