"""janus-bem's Laplace BEM side by side with bempp-cl on identical meshes (outside CI).

    python/benches/bempp_compare.sh [VENV_DIR]        # makes the venv, installs both, runs this
    python python/benches/bempp_compare.py [LEVELS]   # in a venv that has bempp-cl and janus_bem

LEVELS is a comma list of ring-mesh levels (default 1,2,3). For each level the Janus-conforming sphere
mesh of `janus_bem.bem.Particle(chi, level, grading=2)` is split into its flat triangles (the curved
6-node elements' corner and mid-edge nodes; `Particle.mesh()`), and three solvers run on it:

- `bempp P1`: bempp-cl 0.4 (numba backend), continuous P1 on the flat triangles, Galerkin
  `(1/2 I - K) u = -V g`, dense assembly, GMRES to 1e-12 (the cap flux as exact DP0 data, the point
  source's smooth Neumann data L2-projected onto P1);
- `janus P1`: `Particle.from_mesh` on the same flat triangles and nodes (flat P1 collocation);
- `janus P2`: the particle itself (curved P2 collocation on the same nodes, exact sphere geometry).

Cases, each against an exact answer:
1. a point source alpha = 1 at R = 2, Theta = 0.3 pi outside an impermeable sphere: surface C at the
   nodes against the closed form sum_l (2l+1)/(l+1) P_l(cos gamma) / R^(l+1) (janus: the difference of
   the alpha = 1 and alpha = 0 solutions, which removes the caps' flux);
2. the free Janus particle (chi = 0.3, alpha = 0, beta = 1): surface C at the nodes against the series
   (`janus_bem.series.concentration`, SI Eq. A9) and the speed against the series' free speed: for the
   two P1 solvers U = (1/2 pi) int grad_s C dS (paper Eq. 3 at beta = 1) with the flat-facet gradient
   of the nodal C, for janus P2 its own Eq. 3 route (`Particle.velocity`).

Errors are max |error| / max |exact| over the nodes (surface C) and |U - U_series| / |U_series|.
Times are wall seconds of set-up (mesh to factorization or operators) plus solve, on this machine, with
bempp-cl's first numba compilation excluded (one warm-up solve on a small sphere first).
"""

from __future__ import annotations

import sys
import time

import numpy as np

import bempp_cl.api as bempp
from janus_bem import bem, series

CHI = 0.3
R_SOURCE = 2.0
THETA_SOURCE = 0.3 * np.pi


def legendre_sum(cos_gamma: np.ndarray, r: float, lmax: int = 200) -> np.ndarray:
    """Surface C of a unit source at distance r outside the impermeable unit sphere."""
    p_prev, p = np.ones_like(cos_gamma), cos_gamma.copy()
    total = 1.0 / r + p * (3.0 / 2.0) / r**2
    for l in range(1, lmax):
        p_prev, p = p, ((2 * l + 1) * cos_gamma * p - l * p_prev) / (l + 1)
        n = l + 1
        total = total + p * (2 * n + 1) / (n + 1) / r ** (n + 1)
    return total


def facet_speed(vertices: np.ndarray, triangles: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(1/2 pi) sum over flat triangles of area * grad_s C (P1 gradient of the nodal values)."""
    total = np.zeros(3)
    for tri in triangles:
        p = vertices[tri]
        e1, e2 = p[1] - p[0], p[2] - p[0]
        nrm = np.cross(e1, e2)
        area2 = np.linalg.norm(nrm)
        # Gradient of the linear interpolant on the triangle: sum_i c_i grad(phi_i), with
        # grad(phi_i) = n x (opposite edge) / (2 A).
        n = nrm / area2
        g = np.zeros(3)
        for i in range(3):
            a, b = p[(i + 1) % 3], p[(i + 2) % 3]
            g += c[tri[i]] * np.cross(n, b - a) / area2
        total += 0.5 * area2 * g
    return total / (2.0 * np.pi)


def bempp_solve(vertices, triangles, caps, alpha, source):
    """Nodal C (at `vertices`) of the exterior Neumann problem by bempp-cl P1."""
    grid = bempp.Grid(vertices.T.copy(), triangles.T.astype(np.uint32).copy())
    p1 = bempp.function_space(grid, "P", 1)
    dp0 = bempp.function_space(grid, "DP", 0)
    ident = bempp.operators.boundary.sparse.identity(p1, p1, p1)
    dlp = bempp.operators.boundary.laplace.double_layer(p1, p1, p1)
    lhs = 0.5 * ident - dlp
    # Cap flux: dC'/dn = -1 on the emitting cap, (1 + chi) / (1 - chi) on the absorbing one.
    flux = np.where(caps == 0, -1.0, (1.0 + CHI) / (1.0 - CHI))
    rhs = -(bempp.operators.boundary.laplace.single_layer(dp0, p1, p1) * bempp.GridFunction(
        dp0, coefficients=flux))
    if alpha != 0.0:
        xs = np.asarray(source)

        @bempp.real_callable
        def g_sin(x, n, domain_index, result):
            d = x - xs
            result[0] = alpha * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / np.sqrt(
                d[0] ** 2 + d[1] ** 2 + d[2] ** 2) ** 3

        # dC'/dn = -alpha dC_sin/dn, C_sin = 1/|x - x_s|: -dC_sin/dn = (x - x_s).n / |x - x_s|^3.
        rhs = rhs - bempp.operators.boundary.laplace.single_layer(p1, p1, p1) * bempp.GridFunction(
            p1, fun=g_sin, dual_space=p1)
    sol, info = bempp.linalg.gmres(lhs, rhs, tol=1e-12)
    if info != 0:
        raise RuntimeError(f"bempp GMRES did not converge (info {info})")
    # bempp keeps the grid's vertex order: P1 coefficients are the nodal values.
    c = sol.coefficients.copy()
    if alpha != 0.0:
        c += alpha / np.linalg.norm(grid.vertices.T - np.asarray(source), axis=1)
    return grid.vertices.T, c


def warm_up() -> None:
    grid = bempp.shapes.regular_sphere(1)
    v, t = grid.vertices.T.copy(), grid.elements.T.copy()
    bempp_solve(v, t, (v[t].mean(axis=1)[:, 2] <= -CHI).astype(int), 1.0, (0.0, 0.0, -3.0))


def main() -> None:
    levels = [int(x) for x in sys.argv[1].split(",")] if len(sys.argv) > 1 else [1, 2, 3]
    warm_up()
    # The source in the particle frame (d-hat = +z): -R (sin Theta, 0, cos Theta).
    src_mesh = -R_SOURCE * np.array([np.sin(THETA_SOURCE), 0.0, np.cos(THETA_SOURCE)])
    u_exact = float(series.velocity(CHI, 1.0, 0.0, 10.0, 0.0, 1.0).u_r)
    rows = []
    for level in levels:
        t0 = time.perf_counter()
        p2 = bem.Particle(CHI, level, 2.0)
        t_p2_setup = time.perf_counter() - t0
        verts, tris = p2.mesh()
        caps = p2.triangle_caps()
        nodes_unit = verts / np.linalg.norm(verts, axis=1, keepdims=True)
        # Exact answers at the nodes (particle frame).
        c_ps = legendre_sum(nodes_unit @ (src_mesh / R_SOURCE), R_SOURCE)
        theta_s = np.arccos(np.clip(nodes_unit[:, 2], -1, 1))
        c_free = np.asarray(series.concentration(CHI, 0.0, 10.0, 0.0, theta_s, 0.0).c)

        def errs(c_ps_num, c_free_num, v_nodes):
            e_ps = np.max(np.abs(c_ps_num - c_ps)) / np.max(np.abs(c_ps))
            e_free = np.max(np.abs(c_free_num - c_free)) / np.max(np.abs(c_free))
            u = facet_speed(v_nodes, tris, c_free_num)[2]
            return e_ps, e_free, abs(u - u_exact) / abs(u_exact)

        # bempp-cl P1 on the flat triangles.
        t0 = time.perf_counter()
        vb, cb_ps = bempp_solve(verts, tris, caps, 1.0, src_mesh)
        _, cb_free0 = bempp_solve(verts, tris, caps, 0.0, src_mesh)
        t_b = time.perf_counter() - t0
        _, cb_ps0 = vb, cb_free0
        assert np.allclose(vb, verts)
        rows.append(("bempp-cl P1", level, len(verts), *errs(cb_ps - cb_ps0, cb_free0, verts), t_b))

        # janus flat P1 on the same triangles: the global frame's nodes map back to the mesh frame by
        # index (the slip's rows are the mesh's vertices).
        t0 = time.perf_counter()
        p1 = bem.Particle.from_mesh(CHI, verts, tris, caps)
        if not np.allclose(p1.mesh()[0], verts):
            raise RuntimeError("from_mesh reordered the nodes")
        s1 = p1.slip(1.0, R_SOURCE, THETA_SOURCE, 1.0)
        s0 = p1.slip(0.0, R_SOURCE, THETA_SOURCE, 1.0)
        t_p1 = time.perf_counter() - t0
        rows.append(("janus P1", level, p1.dof, *errs(s1["c"] - s0["c"], s0["c"], verts), t_p1))

        t0 = time.perf_counter()
        q1 = p2.slip(1.0, R_SOURCE, THETA_SOURCE, 1.0)
        q0 = p2.slip(0.0, R_SOURCE, THETA_SOURCE, 1.0)
        t_p2 = t_p2_setup + time.perf_counter() - t0
        e_ps, e_free, _ = errs(q1["c"] - q0["c"], q0["c"], verts)
        u_p2 = float(p2.velocity(0.0, 10.0, 0.0, 1.0).u_r)
        rows.append(("janus P2", level, p2.dof, e_ps, e_free, abs(u_p2 - u_exact) / abs(u_exact),
                     t_p2))

    print(f"chi = {CHI}; point source alpha = 1 at R = {R_SOURCE}, Theta = 0.3 pi; "
          f"free speed U_series = {u_exact:.12f}\n")
    print("| solver | level | DOF | point source: surface C | free particle: surface C "
          "| free particle: U | time (s) |")
    print("|---|---|---|---|---|---|---|")
    for name, level, dof, e_ps, e_free, e_u, t in rows:
        print(f"| {name} | {level} | {dof} | {e_ps:.2e} | {e_free:.2e} | {e_u:.2e} | {t:.2f} |")


if __name__ == "__main__":
    main()
