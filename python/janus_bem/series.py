"""The analytic solution (paper Eq. 7 and SI Eq. A9) over numpy arrays.

Every argument is anything :func:`numpy.asarray` turns into float64 and the arguments broadcast by
numpy's rules; the result fields have the broadcast shape. Scalar arguments (all 0-d) give numpy
scalars (``np.float64``, ``np.int64``, ``np.bool_``). The GIL is released and the elements are computed
in parallel; each element is computed exactly as one row of ``janus series velocity --cases`` (or
``janus series concentration --cases``), so the numbers equal the CLI's to the last digit.

An element whose parameters are invalid (chi outside (-1, 1), R <= 1, a non-finite value, a point
inside the particle, ...) raises :class:`ValueError` naming the first such element's index.
"""

from __future__ import annotations

from typing import NamedTuple, Optional

import numpy as np
from numpy.typing import ArrayLike

from . import _native
from ._util import unwrap0

__all__ = ["SeriesVelocity", "SeriesConcentration", "velocity", "concentration"]


class SeriesVelocity(NamedTuple):
    """The rigid-body velocity of Eq. 7 with its truncation error (arrays of the broadcast shape)."""

    u_r: np.ndarray
    """U . R-hat, in units of U0."""
    u_phi: np.ndarray
    """U . phi-hat, in units of U0."""
    omega_z: np.ndarray
    """Omega . z-hat, in units of U0 / a."""
    err_bound: np.ndarray
    """Bound on the absolute error of every component (same units)."""
    terms: np.ndarray
    """Terms summed in the M, N, omega series (int64; 0 when no series was needed)."""
    converged: np.ndarray
    """Whether the tolerance was reached relative to the velocity scale (bool; always True with terms)."""


class SeriesConcentration(NamedTuple):
    """(C - C_inf) / C0 with its error bound (arrays of the broadcast shape)."""

    c: np.ndarray
    """(C - C_inf) / C0, C0 = a Q_e / D."""
    err_bound: np.ndarray
    """Bound on the absolute error of c."""


def velocity(
    chi: ArrayLike,
    beta: ArrayLike,
    alpha: ArrayLike,
    r: ArrayLike,
    theta: ArrayLike,
    u0: ArrayLike = 1.0,
    tol: float = 1e-12,
    *,
    terms: Optional[int] = None,
    formula: str = "corrected",
) -> SeriesVelocity:
    """U_R, U_phi, Omega_z of paper Eq. 7 (``janus series velocity``).

    Args:
        chi: Janus balance in (-1, 1); the emitting cap is n.d > -chi.
        beta: mobility ratio b_a / b_e.
        alpha: singularity strength, the paper's alpha-tilde (> 0 source, < 0 sink, 0 free space).
        r: distance R / a from the singularity to the particle centre (> 1).
        theta: orientation Theta (radians) from R-hat to d-hat.
        u0: the velocity unit U0 = Q_e b_e / (2 D) (may be negative; the result scales with it).
        tol: relative tolerance of every series, in (0, 1) (``--tol``).
        terms: sum exactly this many terms instead (``--terms``; the paper uses 400).
        formula: ``"corrected"`` (default) or ``"printed"``, the SI's formulas as printed
            (``--formula``; see docs/errata.md).

    Returns:
        :class:`SeriesVelocity` (u_r, u_phi, omega_z, err_bound, terms, converged).
    """
    out = _native.series.velocity(chi, beta, alpha, r, theta, u0, float(tol), terms, formula)
    return SeriesVelocity(*(unwrap0(a) for a in out))


def concentration(
    chi: ArrayLike,
    alpha: ArrayLike,
    r: ArrayLike,
    theta: ArrayLike,
    theta_s: ArrayLike,
    phi_s: ArrayLike,
    r_p: ArrayLike = 1.0,
    tol: float = 1e-12,
    *,
    terms: Optional[int] = None,
) -> SeriesConcentration:
    """(C - C_inf) / C0 of SI Eq. A9 on the surface or in the fluid (``janus series concentration``).

    The point is (r_p, theta_s, phi_s) in the particle's spherical coordinates: r_p the distance from
    the particle centre (1 on the surface, > 1 in the fluid), theta_s the polar angle from d-hat in
    [0, pi], phi_s the azimuth about d-hat from the half-plane containing R-hat.

    Args:
        chi: Janus balance in (-1, 1).
        alpha: singularity strength (the paper's alpha-tilde).
        r: distance R / a of the singularity from the centre (> 1).
        theta: orientation Theta (radians).
        theta_s: polar angle of the point from d-hat (radians, in [0, pi]).
        phi_s: azimuth of the point about d-hat (radians).
        r_p: distance of the point from the particle centre (>= 1; default 1, the surface).
        tol: relative tolerance, in (0, 1).
        terms: sum exactly this many terms of the A9 series instead.

    Returns:
        :class:`SeriesConcentration` (c, err_bound), c in units of C0 = a Q_e / D.
    """
    out = _native.series.concentration(
        chi, alpha, r, theta, theta_s, phi_s, r_p, float(tol), terms
    )
    return SeriesConcentration(*(unwrap0(a) for a in out))
