"""Helpers shared by the modules: 0-d results to numpy scalars."""

from __future__ import annotations

from typing import Any

import numpy as np


def unwrap0(a: Any) -> Any:
    """A 0-d array as its numpy scalar (np.float64, np.int64, np.bool_); other arrays unchanged."""
    if isinstance(a, np.ndarray) and a.ndim == 0:
        return a[()]
    return a
