"""janus_bem.bem: the factored particle against `janus bem velocity|concentration`, its errors, mesh
in and out, and pickling (the specification, not the factorization)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from janus_bem import bem, series

from conftest import read_csv

CASE = dict(chi=0.3, beta=-2.0, alpha=10.0, u0=1.0, r=2.5, theta=0.7)


@pytest.fixture(scope="module")
def p1():
    return bem.Particle(0.3, level=1)


def test_velocity_equals_cli_level_1(p1, tmp_path, run_cli):
    rows = [(0.3, -2.0, 10.0, 1.0, 2.5, 0.7), (0.3, 0.5, -4.0, -1.0, 3.0, 2.0),
            (0.3, 1.0, 2.0, 2.0, 1.8, 0.0)]
    cases = tmp_path / "in.csv"
    cases.write_text("chi,beta,alpha,u0,r,theta\n" + "\n".join(",".join(map(repr, r)) for r in rows)
                     + "\n")
    out = tmp_path / "out.csv"
    run_cli(["bem", "velocity", "--route", "eq3", "--level", "1", "--cap-flux", "meridian", "--cases", str(cases), "--out", str(out)])
    header, cells = read_csv(out)
    assert header[:9] == ["chi", "beta", "alpha", "u0", "r", "theta", "u_r", "u_phi", "omega_z"]
    dof_col = header.index("dof")
    for row, (chi, beta, alpha, u0, r, theta) in zip(cells, rows):
        want = np.array([float(x) for x in row[6:9]])
        v = p1.velocity(alpha, r, theta, beta=beta, u0=u0)
        got = np.array([v.u_r, v.u_phi, v.omega_z])
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())
        assert v.dof == int(row[dof_col]) == p1.dof
    # Close to the series at level 1 (the mesh error, a few 1e-3).
    s = series.velocity(0.3, -2.0, 10.0, 2.5, 0.7)
    v = p1.velocity(10.0, 2.5, 0.7, beta=-2.0)
    assert abs(v.u_r - s.u_r) < 5e-2 * abs(s.omega_z)


def test_velocity_broadcasts_over_configurations(p1):
    theta = np.linspace(0.1, 3.0, 5)
    beta = np.array([[-2.0], [1.0]])
    v = p1.velocity(10.0, 2.5, theta, beta=beta)
    assert v.u_r.shape == (2, 5) and v.omega_z.shape == (2, 5)
    for i in range(2):
        for j in range(5):
            s = p1.velocity(10.0, 2.5, float(theta[j]), beta=float(beta[i, 0]))
            assert (s.u_r, s.u_phi, s.omega_z) == (v.u_r[i, j], v.u_phi[i, j], v.omega_z[i, j])
    assert isinstance(p1.velocity(10.0, 2.5, 0.7, beta=-2.0).u_r, np.float64)
    # beta = 1: no rotation.
    assert abs(p1.velocity(10.0, 2.5, 0.7, beta=1.0).omega_z) < 1e-12


def global_point(r_p, theta_s, phi_s, theta):
    """The global-frame point of the particle's spherical coordinates (README Conventions)."""
    d = np.array([np.cos(theta), np.sin(theta), 0.0])
    e1 = np.array([np.sin(theta), -np.cos(theta), 0.0])
    e2 = np.array([0.0, 0.0, -1.0])
    n = np.cos(theta_s) * d + np.sin(theta_s) * (np.cos(phi_s) * e1 + np.sin(phi_s) * e2)
    return r_p * n


def test_concentration_equals_cli_exterior_points(p1, tmp_path, run_cli):
    pts = [(1.5, 0.5, 0.3), (2.0, 2.0, -1.0), (3.0, 1.2, 2.5)]
    alpha, r, theta = 10.0, 2.5, 0.7
    cases = tmp_path / "in.csv"
    cases.write_text("chi,alpha,r,theta,theta_s,phi_s,r_p\n" + "\n".join(
        f"0.3,{alpha!r},{r!r},{theta!r},{ts!r},{ps!r},{rp!r}" for rp, ts, ps in pts) + "\n")
    out = tmp_path / "out.csv"
    run_cli(["bem", "concentration", "--method", "mesh", "--level", "1", "--cap-flux", "meridian",
             "--cases", str(cases), "--out", str(out)])
    header, cells = read_csv(out)
    want = np.array([float(row[header.index("c")]) for row in cells])
    xyz = np.array([global_point(rp, ts, ps, theta) for rp, ts, ps in pts])
    got = p1.concentration(xyz, alpha, r, theta)
    assert got.shape == (3,)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    # Against the series (the level-1 mesh error).
    s = series.concentration(0.3, alpha, r, theta, [t for _, t, _ in pts], [q for _, _, q in pts],
                             r_p=[rp for rp, _, _ in pts])
    np.testing.assert_allclose(got, s.c, rtol=5e-2)
    # Any leading shape.
    assert p1.concentration(xyz.reshape(3, 1, 3), alpha, r, theta).shape == (3, 1)


def test_errors(p1):
    with pytest.raises(ValueError, match=r"chi must lie in \(-1, 1\)"):
        bem.Particle(1.0, level=1)
    with pytest.raises(ValueError, match="level"):
        bem.Particle(0.0, level=0)
    with pytest.raises(ValueError, match="grading"):
        bem.Particle(0.0, level=1, grading=0.5)
    with pytest.raises(ValueError, match=r"R = 0.9 \(need R > 1\) at index \(1\)"):
        p1.velocity(1.0, [2.0, 0.9], 0.3, beta=0.0)
    with pytest.raises(ValueError, match="must be finite"):
        p1.velocity(np.nan, 2.0, 0.3, beta=0.0)
    with pytest.raises(ValueError, match="inside"):
        p1.concentration([[0.5, 0.0, 0.0]], 1.0, 2.0, 0.3)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        p1.concentration([[2.0, 0.0]], 1.0, 2.0, 0.3)
    with pytest.raises(ValueError, match="route"):
        p1.velocity(1.0, 2.0, 0.3, beta=0.0, route="typo")


def test_mesh_out_and_in(p1):
    v, t = p1.mesh()
    caps = p1.triangle_caps()
    assert v.shape == (p1.dof, 3) and t.shape[1] == 3 and caps.shape == (t.shape[0],)
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-12)
    assert t.min() == 0 and t.max() == p1.dof - 1
    assert set(np.unique(caps)) == {0, 1}
    q = bem.Particle.from_mesh(0.3, v, t, caps)
    assert not q.is_sphere and q.dof == p1.dof and q.level is None
    # Flat P1 on the same nodes, resistance route: near the series (the mesh error).
    s = series.velocity(0.3, -2.0, 10.0, 2.5, 0.7)
    w = q.velocity(10.0, 2.5, 0.7, beta=-2.0)
    scale = max(abs(s.u_r), abs(s.u_phi), abs(s.omega_z))
    assert max(abs(w.u_r - s.u_r), abs(w.u_phi - s.u_phi), abs(w.omega_z - s.omega_z)) < 0.1 * scale
    with pytest.raises(ValueError):
        q.velocity(10.0, 2.5, 0.7, beta=-2.0, route="eq3")
    # An open mesh is refused with the mesh validator's message.
    with pytest.raises(ValueError):
        bem.Particle.from_mesh(0.3, v, t[:-1])
    with pytest.raises(ValueError, match="cap label of triangle 0"):
        bem.Particle.from_mesh(0.3, v, t, np.full(len(t), -1))
    with pytest.raises(ValueError, match="negative vertex index"):
        bem.Particle.from_mesh(0.3, v, -t)


def test_unaligned_arrays_are_read_as_their_aligned_copies(p1):
    from test_series import unaligned

    theta = np.linspace(0.1, 3.0, 5)
    want = p1.velocity(10.0, 2.5, theta, beta=-2.0)
    got = p1.velocity(unaligned([10.0]), 2.5, unaligned(theta), beta=-2.0)
    np.testing.assert_array_equal(got.u_r, want.u_r)
    np.testing.assert_array_equal(got.omega_z, want.omega_z)
    pts = np.array([[1.5, 0.2, 0.1], [0.0, 2.0, -1.0]])
    np.testing.assert_array_equal(p1.concentration(unaligned(pts), 10.0, 2.5, 0.7),
                                  p1.concentration(pts, 10.0, 2.5, 0.7))
    v, t = p1.mesh()
    caps = p1.triangle_caps().astype(np.int64)
    # from_mesh reaches the native call with its arrays as given (np.ascontiguousarray keeps them).
    m = bem._native.bem.Particle.from_mesh(0.3, unaligned(v), unaligned(t.astype(np.int64)),
                                           unaligned(caps))
    mv, mt = m.mesh()
    np.testing.assert_array_equal(mv, v)
    np.testing.assert_array_equal(mt, t)
    np.testing.assert_array_equal(m.triangle_caps(), caps)


def test_slip_fields(p1):
    f = p1.slip(10.0, 2.5, 0.7, beta=-2.0)
    n = p1.dof
    assert f["nodes"].shape == (n, 3) and f["slip"].shape == (n, 3) and f["c"].shape == (n,)
    assert set(np.unique(f["cap"])) == {0, 1, 2}
    # The slip is tangent to the sphere.
    radial = np.einsum("ij,ij->i", f["slip"], f["nodes"])
    assert np.abs(radial).max() < 1e-9 * np.abs(f["slip"]).max()
    # u0 scales it.
    g = p1.slip(10.0, 2.5, 0.7, beta=-2.0, u0=-2.0)
    np.testing.assert_array_equal(g["slip"], -2.0 * f["slip"])


def test_pickle_sends_the_spec_and_one_process_builds_once(p1):
    bem.clear_cache()
    q = pickle.loads(pickle.dumps(p1))
    assert q.spec() == ("sphere", 0.3, 1, 2.0)
    assert q is pickle.loads(pickle.dumps(p1))  # the process's cache
    assert bem.particle(0.3, 1, 2.0) is q
    a = p1.velocity(10.0, 2.5, 0.7, beta=-2.0)
    b = q.velocity(10.0, 2.5, 0.7, beta=-2.0)
    assert (a.u_r, a.u_phi, a.omega_z) == (b.u_r, b.u_phi, b.omega_z)
    assert len(pickle.dumps(p1)) < 1000
    v, t = p1.mesh()
    m = bem.Particle.from_mesh(0.3, v, t, p1.triangle_caps())
    m2 = pickle.loads(pickle.dumps(m))
    assert m2.dof == m.dof and not m2.is_sphere
    bem.clear_cache()


@pytest.fixture(scope="module")
def prolate():
    return bem.Spheroid(2.0, 0.0)


def test_spheroid_self_propulsion_has_its_closed_form(prolate):
    # Uniform mobility (beta = 1), chi = 0, zero net flux: U = 2 b / (b + c) along d-hat (the potential
    # flow plus the rigid motion of the normal surface velocity; docs/spheroids.md), b = A^(-1/3),
    # c = A^(2/3). d-hat = cos(Theta) R-hat + sin(Theta) phi-hat, no rotation.
    b, c = 2.0 ** (-1.0 / 3.0), 2.0 ** (2.0 / 3.0)
    u = 2.0 * b / (b + c)
    theta = np.array([0.0, 0.4, 2.0, -1.0])
    v = prolate.velocity(0.0, 5.0, theta, 1.0, u0=-1.5)
    np.testing.assert_allclose(v.u_r, -1.5 * u * np.cos(theta), rtol=0, atol=1e-9)
    np.testing.assert_allclose(v.u_phi, -1.5 * u * np.sin(theta), rtol=0, atol=1e-9)
    np.testing.assert_allclose(v.omega_z, 0.0, rtol=0, atol=1e-9)
    assert np.all(v.err_est > 0) and np.all(v.err_est < 1e-6)
    assert prolate.aspect == 2.0 and prolate.chi == 0.0 and prolate.dof > 1000


def test_spheroid_sphere_limit_matches_the_series():
    s = bem.Spheroid(1.0, 0.3)
    r, theta, beta, alpha = np.array([1.3, 2.5, 6.0]), np.array([0.7, 3.1, -2.0]), -2.0, 5.0
    v = s.velocity(alpha, r, theta, beta)
    w = series.velocity(0.3, beta, alpha, r, theta)
    for got, want in [(v.u_r, w.u_r), (v.u_phi, w.u_phi), (v.omega_z, w.omega_z)]:
        # Measured 3e-11 of the largest component.
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(w.u_r).max())


def test_spheroid_errors_and_pickling(prolate):
    with pytest.raises(ValueError, match="aspect"):
        bem.Spheroid(5.0, 0.0)
    with pytest.raises(ValueError, match="chi"):
        bem.Spheroid(2.0, 1.0)
    # c = 2^(2/3) = 1.59 along d-hat: R = 1.2 at Theta = 0 is inside.
    assert prolate.gap(1.2, 0.0) < 0 < prolate.gap(1.2, np.pi / 2)
    with pytest.raises(ValueError, match="inside or on the spheroid"):
        prolate.velocity(1.0, np.array([3.0, 1.2]), 0.0, 1.0)
    q = pickle.loads(pickle.dumps(bem.spheroid(2.0, 0.0)))
    assert q is bem.spheroid(2.0, 0.0)
