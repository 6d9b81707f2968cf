"""Trajectories (paper Eq. 1) and fixed points, as ``janus dynamics trajectory`` and
``janus dynamics fixed-points`` compute them.

The particle moves in the plane through the singularity: dR/dt = U_R, dphi/dt = U_phi / R,
dgamma/dt = Omega_z, Theta = gamma - phi, with (U_R, U_phi, Omega_z) from the series (Eq. 7) or the
Laplace BEM (``velocity="bem"``: a factorized level-3 mesh, one solve per evaluation). Time in a / U0,
lengths in a, angles in radians; x = R cos(phi), y = R sin(phi) with the singularity at the origin.
"""

from __future__ import annotations

from typing import Any, Dict, List

import numpy as np

from . import _native

__all__ = ["trajectory", "fixed_points"]


def trajectory(
    chi: float,
    beta: float,
    alpha: float,
    r0: float,
    theta0: float,
    *,
    phi0: float = 0.0,
    u0: float = 1.0,
    method: str = "rk45",
    dt: float = 1e-3,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    t_max: float = 200.0,
    contact_margin: float = 1e-3,
    r_escape: float = 100.0,
    fixed_point_tol: float = 1e-9,
    every: int = 1,
    velocity: str = "series",
) -> Dict[str, Any]:
    """Integrate one trajectory; the defaults are the CLI's.

    Args:
        chi, beta, alpha, u0: the particle (Janus balance, mobility ratio, velocity unit) and the
            singularity strength (the paper's alpha-tilde; > 0 source, < 0 sink).
        r0, theta0, phi0: initial distance (> 1 + contact_margin), orientation and polar angle.
        method: ``"rk45"`` (adaptive Dormand-Prince 5(4), tolerances rtol, atol) or ``"euler"``
            (fixed step dt, paper Eq. D1).
        t_max: final time (a / U0).
        contact_margin: contact when R <= 1 + contact_margin.
        r_escape: escape when R >= r_escape.
        fixed_point_tol: stop when |dR/dt| and |dTheta/dt| fall below it (0: never).
        every: record every n-th accepted step (the first and last are always recorded).
        velocity: ``"series"`` or ``"bem"``.

    Returns:
        A dict: arrays ``t``, ``r``, ``phi``, ``gamma``, ``theta``, ``x``, ``y`` (one entry per recorded
        step, the rows of the CLI's trajectory.csv), ``end`` (``{"reason": "contact" | "escape" |
        "fixed_point" | "max_time" | "max_steps", "r" or "kind" where it applies, "message"}``),
        ``steps``, ``rejected``, ``evaluations``.
    """
    return _native.dynamics.trajectory(
        float(chi), float(beta), float(alpha), float(u0), float(r0), float(theta0), float(phi0),
        method, float(dt), float(rtol), float(atol), float(t_max), float(contact_margin),
        float(r_escape), float(fixed_point_tol), int(every), velocity,
    )


def fixed_points(
    chi: float,
    beta: float,
    alpha: float,
    *,
    u0: float = 1.0,
    r_min: float = 1.001,
    r_max: float = 200.0,
    orbiting: bool = True,
    velocity: str = "series",
) -> List[Dict[str, Any]]:
    """Stationary (Theta = 0, pi) then orbiting (0 < Theta < pi) fixed points, each sorted by R.

    Returns a list of dicts with the keys of ``janus dynamics fixed-points --json``: ``kind``
    ("stationary" or "orbiting"), ``r``, ``theta``, ``u_phi`` (orbital speed, U0), ``eigenvalues`` (two
    (re, im) pairs of the Jacobian of (dR/dt, dTheta/dt)), ``type`` (e.g. "stable_node", "saddle"),
    plus ``residual`` (dR/dt, dTheta/dt at the point) and ``jacobian`` (2 x 2, rows dF_i / d(R, Theta)).
    """
    return _native.dynamics.fixed_points(
        float(chi), float(beta), float(alpha), float(u0), float(r_min), float(r_max),
        bool(orbiting), velocity,
    )
