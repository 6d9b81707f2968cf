"""The Laplace boundary-element particle that keeps its factorization.

``Particle(chi, level=3, grading=2.0)`` meshes the sphere (rim-conforming, graded toward the rim,
curved P2 elements with exact sphere geometry: the mesh ``janus bem velocity --cap-flux meridian``
uses for a row with R >= 1.5 at the same ``--level`` and ``--grading``; the cap flux is borrowed from
the meridian solver, where the CLI's default subtracts the rim's singular part on the mesh), assembles the exterior Neumann operator and factors
it once (seconds at level 3, about 2000 DOF). Each configuration (alpha, R, Theta) is then one
right-hand side and one back substitution, the CLI's per-row cost: :meth:`Particle.velocity`,
:meth:`Particle.concentration`, :meth:`Particle.slip`.

Frames: :meth:`Particle.mesh` and :meth:`Particle.from_mesh` use the particle frame (d-hat = +z, centre
at the origin, rim plane z = -chi); points, slips and velocities use the global frame (R-hat, phi-hat,
z-hat) from the particle centre, as the CLI's and the scenes' points do (the singularity at
(-R, 0, 0)).

Several processes: a particle pickles as its specification (chi, level, grading, or its mesh), never
its factorization; unpickling goes through :func:`particle` / :func:`_rebuild`, which keep one particle
per specification per process. So the tasks a worker (e.g. a dask worker) runs with the same mesh share
one factorization, built on the worker the first time it is needed.
"""

from __future__ import annotations

import hashlib
import threading
from typing import Any, Dict, NamedTuple, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike

from . import _native
from ._util import unwrap0

__all__ = [
    "BemVelocity",
    "Particle",
    "particle",
    "clear_cache",
    "Spheroid",
    "VelocityEstimate",
    "spheroid",
]


class BemVelocity(NamedTuple):
    """Velocities from the BEM (arrays of the broadcast shape of the configurations)."""

    u_r: np.ndarray
    """U . R-hat, in units of U0."""
    u_phi: np.ndarray
    """U . phi-hat, in units of U0."""
    omega_z: np.ndarray
    """Omega . z-hat, in units of U0 / a."""
    dof: int
    """Degrees of freedom of the Laplace mesh."""


class Particle:
    """A Janus particle meshed, assembled and factored once (see the module docs).

    Args:
        chi: Janus balance in (-1, 1); the emitting cap is n.d > -chi.
        level: ring-generator level of the mesh, 1..5 (DOF about 2000 at level 3, 8000 at level 4).
        grading: rim grading in [1, 8] (edge length away from the rim over the edge on the rim).

    The GIL is released while the particle is built and while it computes.
    """

    __slots__ = ("_native",)

    def __init__(self, chi: float, level: int = 3, grading: float = 2.0) -> None:
        self._native = _native.bem.Particle(float(chi), int(level), float(grading))

    @classmethod
    def _wrap(cls, native: Any) -> "Particle":
        p = cls.__new__(cls)
        p._native = native
        return p

    @classmethod
    def from_mesh(
        cls,
        chi: float,
        vertices: ArrayLike,
        triangles: ArrayLike,
        caps: Optional[ArrayLike] = None,
    ) -> "Particle":
        """A particle on a closed, outward-oriented triangle mesh in the particle frame.

        Flat P1 elements on the mesh's triangles (as a scene's STL particle). The rim is the zigzag of
        edges between the caps; velocities need ``route="resistance"`` (Eq. 3 holds for the sphere only),
        which is the default for such a particle.

        Args:
            chi: Janus balance in (-1, 1).
            vertices: (n, 3) float array, particle frame (d-hat = +z).
            triangles: (m, 3) integer array of vertex indices, counter-clockwise seen from outside.
            caps: (m,) integer array, 0 emitting and 1 absorbing; default by triangle centroid
                (z > -chi emitting).
        """
        v = np.ascontiguousarray(vertices, dtype=np.float64)
        t = np.ascontiguousarray(triangles, dtype=np.int64)
        c = None if caps is None else np.ascontiguousarray(caps, dtype=np.int64)
        if v.ndim != 2 or t.ndim != 2:
            raise ValueError(
                f"vertices must have shape (n, 3) and triangles (m, 3), got {v.shape} and {t.shape}"
            )
        if c is not None and c.ndim != 1:
            raise ValueError(f"caps must have shape (m,), got {c.shape}")
        return cls._wrap(_native.bem.Particle.from_mesh(float(chi), v, t, c))

    @property
    def chi(self) -> float:
        """The Janus balance chi."""
        return self._native.chi

    @property
    def level(self) -> Optional[int]:
        """The mesh level (None for a particle from a mesh)."""
        return self._native.level

    @property
    def grading(self) -> Optional[float]:
        """The rim grading (None for a particle from a mesh)."""
        return self._native.grading

    @property
    def dof(self) -> int:
        """Degrees of freedom of the Laplace mesh."""
        return self._native.dof

    @property
    def is_sphere(self) -> bool:
        """Whether this is the built-in sphere (Eq. 3 applies) rather than a general mesh."""
        return self._native.is_sphere

    def velocity(
        self,
        alpha: ArrayLike,
        r: ArrayLike,
        theta: ArrayLike,
        beta: ArrayLike,
        u0: ArrayLike = 1.0,
        route: Optional[str] = None,
    ) -> BemVelocity:
        """U_R, U_phi, Omega_z from the BEM slip (``janus bem velocity``), per configuration.

        The arguments broadcast by numpy's rules; configurations run in parallel on the one
        factorization. Scalars in give numpy scalars out.

        Args:
            alpha: singularity strength (the paper's alpha-tilde).
            r: distance R / a of the singularity from the centre (> 1). The particle's mesh is fixed:
                near contact (R < 1.5) the CLI refines a mesh toward the singularity per row, this
                particle does not.
            theta: orientation Theta (radians).
            beta: mobility ratio b_a / b_e.
            u0: the velocity unit U0 (may be negative).
            route: ``"eq3"`` (the sphere's reciprocal-theorem formulas, paper Eq. 3; the default for
                the sphere) or ``"resistance"`` (the Stokes BEM resistance route, built once on first
                use; the default for a mesh particle).
        """
        if route is None:
            route = "eq3" if self.is_sphere else "resistance"
        u_r, u_phi, omega_z = self._native.velocity(alpha, r, theta, beta, u0, route)
        return BemVelocity(unwrap0(u_r), unwrap0(u_phi), unwrap0(omega_z), self.dof)

    def concentration(
        self, points: ArrayLike, alpha: float, r: float, theta: float
    ) -> np.ndarray:
        """(C - C_inf) / C0 at exterior points for one configuration (representation formula).

        Args:
            points: (..., 3) array in the global frame (R-hat, phi-hat, z-hat) from the particle
                centre, in the fluid (a point inside or on the particle raises ValueError).
            alpha, r, theta: the configuration (singularity strength, distance, orientation).

        Returns:
            An array of shape ``points.shape[:-1]``, in units of C0 = a Q_e / D.
        """
        return self._native.concentration(points, float(alpha), float(r), float(theta))

    def slip(
        self, alpha: float, r: float, theta: float, beta: float, u0: float = 1.0
    ) -> Dict[str, np.ndarray]:
        """The surface fields at the mesh nodes for one configuration (global frame).

        Returns a dict of arrays: ``nodes`` (n, 3) node positions, ``c`` (n,) concentration in C0,
        ``grad`` (n, 3) the recovered surface gradient grad_s C in C0 / a, ``slip`` (n, 3) the slip
        u_s = -2 (b / b_e) grad_s C times u0 (units of U0; b / b_e = 1 emitting, beta absorbing; the
        mean of the two one-sided values at a rim node), ``cap`` (n,) 0 emitting, 1 absorbing, 2 rim,
        and ``triangles`` (m, 3) flat triangles over the nodes.
        """
        return self._native.slip(float(alpha), float(r), float(theta), float(beta), float(u0))

    def mesh(self) -> Tuple[np.ndarray, np.ndarray]:
        """(vertices (n, 3), triangles (m, 3)) of the Laplace mesh in the particle frame (d-hat = +z).

        A curved 6-node element is split into its 4 flat corner/mid-edge triangles, so the vertices are
        the BEM nodes (the rows of :meth:`slip`'s arrays, in the particle frame).
        """
        return self._native.mesh()

    def triangle_caps(self) -> np.ndarray:
        """The cap of each triangle of :meth:`mesh` (uint8: 0 emitting, 1 absorbing)."""
        return self._native.triangle_caps()

    def spec(self) -> tuple:
        """What pickling sends: ``("sphere", chi, level, grading)`` or
        ``("mesh", chi, vertices, triangles, caps)``."""
        return self._native.spec()

    def __reduce__(self) -> tuple:
        return (_rebuild, (self.spec(),))

    def __repr__(self) -> str:
        return repr(self._native)


_CACHE: Dict[tuple, Particle] = {}
_LOCK = threading.Lock()


def _key(spec: tuple) -> tuple:
    if spec[0] == "sphere":
        _, chi, level, grading = spec
        return ("sphere", float(chi), int(level), float(grading))
    _, chi, v, t, c = spec
    h = hashlib.sha256()
    for a in (np.ascontiguousarray(v, np.float64), np.ascontiguousarray(t, np.int64),
              np.ascontiguousarray(c, np.int64)):
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return ("mesh", float(chi), h.hexdigest())


def _rebuild(spec: tuple) -> Particle:
    """The particle of ``spec``, built at most once per process (the unpickling path)."""
    key = _key(spec)
    with _LOCK:
        p = _CACHE.get(key)
    if p is not None:
        return p
    if spec[0] == "sphere":
        p = Particle(spec[1], spec[2], spec[3])
    else:
        p = Particle.from_mesh(spec[1], spec[2], spec[3], spec[4])
    with _LOCK:
        return _CACHE.setdefault(key, p)


def particle(chi: float, level: int = 3, grading: float = 2.0) -> Particle:
    """``Particle(chi, level, grading)``, built once per process and then shared (a cache)."""
    return _rebuild(("sphere", chi, level, grading))


def clear_cache() -> None:
    """Forget the particles :func:`particle`, :func:`spheroid` and unpickling keep."""
    with _LOCK:
        _CACHE.clear()
        _SPHEROIDS.clear()


class VelocityEstimate(NamedTuple):
    """Velocities with their estimated error (the seam's Estimate of a planar velocity; arrays of the
    broadcast shape of the configurations)."""

    u_r: np.ndarray
    """U . R-hat, in units of U0."""
    u_phi: np.ndarray
    """U . phi-hat, in units of U0."""
    omega_z: np.ndarray
    """Omega . z-hat, in units of U0 / a."""
    err_est: np.ndarray
    """Estimated absolute error (the largest component's): the two cuts' difference plus a floor."""


class Spheroid:
    """The equal-volume Janus spheroid on the axisymmetric BEM (``janus bem velocity --shape spheroid``).

    Semi-axes ``b = aspect**(-1/3)`` across and ``c = aspect**(2/3)`` along the axis d-hat
    (``b**2 c = 1``); the emitting cap is the part above the plane at ``-chi c`` along d-hat, the
    absorbing cap's flux the area ratio (zero net flux). ``aspect = 1`` is the unit sphere. Set-up
    (two cuts of the meridian, a few seconds) once; each configuration then costs milliseconds.
    The axis lies in the plane of R-hat and phi-hat at the orientation Theta, as for the sphere; the
    singularity must lie outside the body (:meth:`gap` > 0). Accuracy against the separable
    references (docs/spheroids.md): about 1e-10 relative for aspect ratios 1/4 to 4.

    Args:
        aspect: c / b in [1/4, 4].
        chi: Janus balance in (-1, 1).
    """

    __slots__ = ("_native",)

    def __init__(self, aspect: float, chi: float) -> None:
        self._native = _native.bem.Spheroid(float(aspect), float(chi))

    @property
    def aspect(self) -> float:
        """The aspect ratio c / b."""
        return self._native.aspect

    @property
    def chi(self) -> float:
        """The Janus balance chi."""
        return self._native.chi

    @property
    def dof(self) -> int:
        """Unknowns of the fine cut (both azimuthal modes)."""
        return self._native.dof

    def gap(self, r: float, theta: float) -> float:
        """The distance from the singularity at (r, theta) to the surface (negative inside)."""
        return self._native.gap(float(r), float(theta))

    def velocity(
        self,
        alpha: ArrayLike,
        r: ArrayLike,
        theta: ArrayLike,
        beta: ArrayLike,
        u0: ArrayLike = 1.0,
    ) -> VelocityEstimate:
        """U_R, U_phi, Omega_z and their error estimate over the broadcast configurations."""
        u_r, u_phi, omega_z, err = self._native.velocity(alpha, r, theta, beta, u0)
        return VelocityEstimate(unwrap0(u_r), unwrap0(u_phi), unwrap0(omega_z), unwrap0(err))

    def __reduce__(self) -> tuple:
        return (spheroid, (self.aspect, self.chi))

    def __repr__(self) -> str:
        return repr(self._native)


_SPHEROIDS: Dict[tuple, Spheroid] = {}


def spheroid(aspect: float, chi: float) -> Spheroid:
    """``Spheroid(aspect, chi)``, built once per process and then shared (the unpickling path)."""
    key = (float(aspect), float(chi))
    with _LOCK:
        p = _SPHEROIDS.get(key)
    if p is not None:
        return p
    p = Spheroid(aspect, chi)
    with _LOCK:
        return _SPHEROIDS.setdefault(key, p)
