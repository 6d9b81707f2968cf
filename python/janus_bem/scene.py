"""Scenes: a scene file (TOML, docs/fields.md) or the same table as a dict, to numpy arrays.

:func:`run` does the solves the scene asks for, as ``janus field`` does (no files are written), and
returns a dict:

- the grid's fields (when the scene has ``[outputs.grid]``), (ny, nx) arrays with ``[j, i]`` the point
  (x_i, y_j): ``x`` (along R-hat) and ``y`` (along phi-hat) from the particle centre (the singularity at
  (-R, 0)), ``status`` (uint8: 0 fluid, 1 inside the particle, 2 at the singularity), ``c`` the BEM
  concentration (C - C_inf) / C0, ``c_series`` the series' (if checked), ``u`` (ny, nx, 3) the flow
  (u_R, u_phi, u_z) in U0 in the scene's frame; masked or not computed: NaN, and None when not asked;
- ``points``: the same for the scene's points (``points`` (n, 3), ``status``, ``c``, ``c_series``,
  ``u``), or None;
- ``surface``: the surface fields at the mesh nodes (``nodes``, ``triangles``, ``cap``, ``c``, ``grad``,
  ``slip``, ``traction``), or None;
- ``velocities``: ``series`` ({u_r, u_phi, omega_z}), ``series_err_bound``, ``bem_eq3``,
  ``stokes_by_parts``, ``stokes_full_uncorrected``, ``stokes_full`` (None when not computed);
- ``title``, ``dofs`` (Laplace, Stokes) and ``times`` (seconds per stage).
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Optional, Union

import numpy as np
from numpy.typing import ArrayLike

from . import _native

__all__ = ["run"]

# Keys whose values are integers in a scene file; every other integer of a dict is a float.
_INT_KEYS = {"mesh_level", "stokes_level", "nx", "ny"}


def _floats(obj: Any, key: Optional[str] = None) -> Any:
    """The dict with its integers turned into floats, except the keys that are integers."""
    if isinstance(obj, dict):
        return {k: _floats(v, k) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_floats(v, key) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, int) and not isinstance(obj, bool) and key not in _INT_KEYS:
        return float(obj)
    return obj


def run(
    scene: Union[str, "os.PathLike[str]", Dict[str, Any]],
    *,
    base: Optional[Union[str, "os.PathLike[str]"]] = None,
    points: Optional[ArrayLike] = None,
) -> Dict[str, Any]:
    """Run a scene and return its fields as numpy arrays (see the module docs).

    Args:
        scene: the path of a scene file, or a dict with the file's tables (``{"particle": {...},
            "singularity": {...}, "outputs": {...}}``).
        base: the folder that files named by a dict scene are relative to (default: the current
            folder; for a file, its own folder).
        points: an (n, 3) array of points in the lab frame (from the particle centre, global frame)
            replacing the scene's ``[outputs.points]`` file, as ``janus bem flow --points`` does
            (concentration and the series check unless the scene's points table says otherwise).

    Raises:
        ValueError: a malformed scene or a value out of range (the message names the key and line).
        OSError: a file that cannot be read.
        JanusError: a solver failed.
    """
    pts = None if points is None else np.ascontiguousarray(points, dtype=np.float64)
    if pts is not None and pts.ndim != 2:
        raise ValueError(f"points must have shape (n, 3), got {pts.shape}")
    if isinstance(scene, dict):
        text = json.dumps(_floats(scene))
        return _native.scene.run_json(text, os.fspath(base) if base is not None else ".", pts)
    return _native.scene.run_file(os.fspath(scene), pts)
