"""janus_bem.series against the CLI (to the last digit), broadcasting, errors and the GIL."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import janus_bem
from janus_bem import series

from conftest import ROOT, read_csv

README = dict(chi=0.3, beta=-2.0, alpha=10.0, u0=1.0, r=2.5, theta=0.7)


def rust_e(x: float, digits: int = 15) -> str:
    """Python's f"{x:.15e}" in Rust's `{:.15e}` spelling (README prints e0, e-1)."""
    mant, exp = f"{x:.{digits}e}".split("e")
    return f"{mant}e{int(exp)}"


README_COMMANDS = [
    (["series", "velocity", "--chi", "0.3", "--beta", "-2", "--alpha", "10", "--u0", "1", "--r", "2.5",
      "--theta", "0.7"], {}),
    (["series", "velocity", "--chi", "0.3", "--beta", "-2", "--alpha", "10", "--r", "2.5", "--theta",
      "0.7", "--formula", "printed", "--terms", "400"], dict(terms=400, formula="printed")),
]


def line(v) -> str:
    """The CLI's single-case line, from Python."""
    return (f"U_R = {rust_e(v.u_r)}  U_phi = {rust_e(v.u_phi)}  Omega_z = {rust_e(v.omega_z)}"
            f"  (err_bound {rust_e(v.err_bound, 2)}, {v.terms} terms)")


@pytest.mark.parametrize("args,kw", README_COMMANDS)
def test_readme_worked_example_equals_cli_line(args, kw, run_cli):
    """The README's two worked-example commands: Python prints the CLI's line character for character."""
    v = series.velocity(0.3, -2, 10, 2.5, 0.7, u0=1, **kw)
    assert line(v) == run_cli(args).strip()


def readme_example_lines():
    text = (ROOT / "README.md").read_text()
    return [l.strip() for l in text.splitlines() if l.strip().startswith("U_R = ")]


def test_readme_text_matches_the_code():
    lines = readme_example_lines()
    assert len(lines) == 2
    for (_, kw), want in zip(README_COMMANDS, lines):
        assert line(series.velocity(0.3, -2, 10, 2.5, 0.7, u0=1, **kw)) == want


CASES = [
    (0.3, -2.0, 10.0, 1.0, 2.5, 0.7),
    (0.0, 0.0, 1.0, 1.0, 2.0, 0.9),
    (-0.6, 3.5, -20.0, -1.0, 1.05, 2.9),
    (0.9, 1.0, 0.0, 2.0, 7.0, 0.0),
    (0.2, -5.0, 100.0, 1.0, 1.001, np.pi),
]


@pytest.mark.parametrize("case", CASES)
def test_single_case_equals_cli_json(case, cli_json):
    chi, beta, alpha, u0, r, theta = case
    args = ["series", "velocity", "--chi", repr(chi), "--beta", repr(beta), "--alpha",
            repr(alpha), "--u0", repr(u0), "--r", repr(r), "--theta", repr(theta), "--json"]
    want = cli_json(args)
    got = series.velocity(chi, beta, alpha, r, theta, u0=u0)
    for key in ["u_r", "u_phi", "omega_z", "err_bound", "terms", "converged"]:
        assert getattr(got, key) == want[key], key


def test_fixed_terms_and_tolerance_equal_cli_json(cli_json):
    base = ["series", "velocity", "--chi", "0.3", "--beta", "-2", "--alpha", "10", "--r", "2.5",
            "--theta", "0.7", "--json"]
    for extra, kw in [(["--terms", "40"], dict(terms=40)), (["--tol", "1e-6"], dict(tol=1e-6)),
                      (["--formula", "printed", "--terms", "400"],
                       dict(formula="printed", terms=400))]:
        want = cli_json(base + extra)
        got = series.velocity(0.3, -2, 10, 2.5, 0.7, **kw)
        assert (got.u_r, got.u_phi, got.omega_z, got.err_bound, got.terms) == (
            want["u_r"], want["u_phi"], want["omega_z"], want["err_bound"], want["terms"]
        ), extra


def random_cases(n: int, seed: int):
    rng = np.random.default_rng(seed)
    return dict(
        chi=rng.uniform(-0.95, 0.95, n),
        beta=rng.uniform(-10, 10, n),
        alpha=rng.uniform(-50, 50, n),
        u0=rng.choice([1.0, -1.0, 2.5], n),
        r=1.0 + np.exp(rng.uniform(np.log(1e-2), np.log(50), n)),
        theta=rng.uniform(0, np.pi, n),
    )


def test_batch_equals_cli_batch(tmp_path, run_cli):
    c = random_cases(500, 1)
    cols = ["chi", "beta", "alpha", "u0", "r", "theta"]
    rows = np.column_stack([c[k] for k in cols])
    cases = tmp_path / "in.csv"
    cases.write_text(",".join(cols) + "\n" + "\n".join(",".join(repr(float(x)) for x in r)
                                                       for r in rows) + "\n")
    out = tmp_path / "out.csv"
    run_cli(["series", "velocity", "--cases", str(cases), "--out", str(out)])
    header, cells = read_csv(out)
    assert header == cols + ["u_r", "u_phi", "omega_z", "err_bound", "terms"]
    want = np.array([[float(x) for x in row[6:10]] for row in cells])
    terms = np.array([int(row[10]) for row in cells])
    got = series.velocity(c["chi"], c["beta"], c["alpha"], c["r"], c["theta"], c["u0"])
    assert got.u_r.shape == (500,)
    np.testing.assert_array_equal(got.u_r, want[:, 0])
    np.testing.assert_array_equal(got.u_phi, want[:, 1])
    np.testing.assert_array_equal(got.omega_z, want[:, 2])
    np.testing.assert_array_equal(got.err_bound, want[:, 3])
    np.testing.assert_array_equal(got.terms, terms)


def test_concentration_equals_cli_batch(tmp_path, run_cli):
    rng = np.random.default_rng(2)
    n = 300
    c = dict(
        chi=rng.uniform(-0.9, 0.9, n),
        alpha=rng.uniform(-20, 20, n),
        r=rng.uniform(1.2, 6, n),
        theta=rng.uniform(0, np.pi, n),
        theta_s=rng.uniform(0, np.pi, n),
        phi_s=rng.uniform(-np.pi, np.pi, n),
        r_p=np.where(rng.uniform(size=n) < 0.5, 1.0, rng.uniform(1.0, 4.0, n)),
    )
    cols = list(c)
    rows = np.column_stack([c[k] for k in cols])
    cases = tmp_path / "in.csv"
    cases.write_text(",".join(cols) + "\n" + "\n".join(",".join(repr(float(x)) for x in r)
                                                       for r in rows) + "\n")
    out = tmp_path / "out.csv"
    run_cli(["series", "concentration", "--cases", str(cases), "--out", str(out)])
    header, cells = read_csv(out)
    assert header == cols + ["c", "err_bound"]
    want = np.array([[float(x) for x in row[7:9]] for row in cells])
    got = series.concentration(c["chi"], c["alpha"], c["r"], c["theta"], c["theta_s"],
                               c["phi_s"], c["r_p"])
    np.testing.assert_array_equal(got.c, want[:, 0])
    np.testing.assert_array_equal(got.err_bound, want[:, 1])


def test_concentration_next_to_the_singularity_is_within_its_bound():
    """(chi, alpha, R, Theta, theta_s, phi_s) = (0.3, 10, 2.5, 0, pi, 0) at r_p = R + 1e-4..1e-12:
    c = alpha / dist + (a regular part smooth at the singularity) within err_bound, with dist formed
    here from the differences (theta_s = pi misses pi by PI_LO) and the regular part's value at the
    singularity: the image 1 / (R^2 - 1) + ln(1 - 1 / R^2) and C_a there (alpha = 0); its gradient is
    below 20 here. Next to contact (R = 1 + 1e-7) the surface point under the singularity has
    c (R - 1) / (2 alpha) -> 1."""
    pi_lo = 1.2246467991473532e-16
    chi, alpha, r = 0.3, 10.0, 2.5
    d = 10.0 ** -np.arange(4, 13)
    r_p = r + d
    dist = np.hypot(r_p - r, r * pi_lo)
    got = series.concentration(chi, alpha, r, 0.0, np.pi, 0.0, r_p)
    c_a = series.concentration(chi, 0.0, r, 0.0, np.pi, 0.0, r).c
    regular = c_a + alpha * (1.0 / (r * r - 1.0) + np.log1p(-1.0 / (r * r)))
    want = alpha / dist + regular
    tol = got.err_bound + 4e-16 * np.abs(want) + 20.0 * dist
    assert np.all(np.abs(got.c - want) <= tol), (got.c - want, tol)
    assert np.all(got.err_bound <= 1e-14 * np.abs(want))
    gap = 1e-7
    s = series.concentration(chi, alpha, 1.0 + gap, 0.0, np.pi, 0.0)
    product = float(s.c) * ((1.0 + gap) - 1.0) / (2.0 * alpha)
    assert abs(product - 1.0) < 3.0 * gap ** 0.5, product


def test_broadcasting_shapes_follow_numpy():
    chi = np.array([[0.0], [0.3], [-0.5]])  # (3, 1)
    theta = np.linspace(0, np.pi, 4)  # (4,)
    v = series.velocity(chi, -2.0, 10.0, 2.5, theta)
    assert np.broadcast_shapes(chi.shape, theta.shape) == (3, 4)
    for f in v:
        assert f.shape == (3, 4)
    assert v.terms.dtype == np.int64 and v.converged.dtype == np.bool_
    # Each element is the scalar call's.
    for i in range(3):
        for j in range(4):
            s = series.velocity(float(chi[i, 0]), -2.0, 10.0, 2.5, float(theta[j]))
            assert (v.u_r[i, j], v.u_phi[i, j], v.omega_z[i, j]) == (s.u_r, s.u_phi, s.omega_z)
    # Scalars in: numpy scalars out; lists and 0-d arrays are arrays too.
    s = series.velocity(0.3, -2, 10, 2.5, 0.7)
    assert isinstance(s.u_r, np.float64) and isinstance(s.terms, np.int64)
    assert series.velocity([0.3, 0.1], -2, 10, 2.5, 0.7).u_r.shape == (2,)
    assert series.velocity(np.float64(0.3), -2, 10, np.array(2.5), 0.7).u_r.shape == ()
    # Empty and 3-d shapes.
    assert series.velocity(np.zeros((0,)), -2, 10, 2.5, 0.7).u_r.shape == (0,)
    r = np.full((2, 1, 3), 2.0)
    assert series.velocity(0.1, np.ones((5, 1)), 1, r, 0.3).omega_z.shape == (2, 5, 3)
    # u0 = -1 reverses every velocity.
    a = series.velocity(0.3, -2, 10, 2.5, 0.7, u0=1.0)
    b = series.velocity(0.3, -2, 10, 2.5, 0.7, u0=-1.0)
    assert (b.u_r, b.u_phi, b.omega_z) == (-a.u_r, -a.u_phi, -a.omega_z)
    c = series.concentration(0.1, 2.0, 3.0, 0.4, np.linspace(0, np.pi, 7)[:, None],
                             np.zeros(2), r_p=[1.0, 2.0])
    assert c.c.shape == (7, 2) and c.err_bound.shape == (7, 2)


def unaligned(a) -> np.ndarray:
    """A copy of `a` whose data start one byte past an aligned address (as a buffer received from
    another process may)."""
    a = np.asarray(a)
    buf = np.empty(a.nbytes + 1, dtype=np.uint8)
    u = buf[1:].view(a.dtype).reshape(a.shape)
    u[...] = a
    assert not u.flags.aligned
    return u


def test_unaligned_arrays_are_read_as_their_aligned_copies():
    r = np.linspace(1.5, 6.0, 9).reshape(3, 3)
    theta = np.linspace(0.1, 3.0, 3)
    want = series.velocity(0.3, -2.0, 10.0, r, theta)
    got = series.velocity(unaligned([0.3]), -2.0, 10.0, unaligned(r), unaligned(theta))
    for a, b in zip(got, want):
        np.testing.assert_array_equal(a, b)
    c = series.concentration(0.3, 10.0, unaligned(r), 0.7, 0.4, 0.2, r_p=unaligned([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(c.c, series.concentration(0.3, 10.0, r, 0.7, 0.4, 0.2,
                                                            r_p=[1.0, 2.0, 3.0]).c)


def test_incompatible_shapes_raise_value_error():
    with pytest.raises(ValueError, match="broadcast"):
        series.velocity(np.zeros(3), 0, 1, np.full(4, 2.0), 0.5)


def test_errors_are_value_errors_with_the_rust_message():
    with pytest.raises(ValueError, match=r"chi must lie in \(-1, 1\), got 1.5"):
        series.velocity(1.5, 0, 1, 2, 0)
    with pytest.raises(ValueError, match=r"R > 1\), got R = 0.5 at index \(2\)"):
        series.velocity(0.0, 0, 1, [2.0, 3.0, 0.5, 0.2], 0)
    with pytest.raises(ValueError, match=r"`alpha` must be finite, got NaN at index \(1, 0\)"):
        series.velocity(0.0, 0, [[1.0], [np.nan]], 2.0, 0)
    with pytest.raises(ValueError, match="tolerance must lie in"):
        series.velocity(0.0, 0, 1, 2, 0, tol=2.0)
    with pytest.raises(ValueError, match="number of terms"):
        series.velocity(0.0, 0, 1, 2, 0, terms=0)
    with pytest.raises(ValueError, match="formula"):
        series.velocity(0.0, 0, 1, 2, 0, formula="typo")
    with pytest.raises(ValueError, match=r"r_p >= 1\), got r_p = 0.5"):
        series.concentration(0.0, 1, 2, 0, 0.3, 0, r_p=0.5)
    with pytest.raises(ValueError, match=r"theta_s must lie in \[0, pi\]"):
        series.concentration(0.0, 1, 2, 0, -0.3, 0)
    with pytest.raises(ValueError, match="overflows"):
        series.velocity(0.0, 0, 1e308, 1.5, 0.3)
    # Non-numeric input is numpy's own error.
    with pytest.raises((TypeError, ValueError)):
        series.velocity("x", 0, 1, 2, 0)
    assert issubclass(janus_bem.JanusError, RuntimeError)


def test_zero_u0_is_refused_as_the_velocity_unit_and_huge_values_read_compactly():
    from janus_bem import dynamics

    # One rule and one message for U0 = 0: the CLI's, the scene files' (janus_core::U0_NONZERO).
    why = r"`u0` must be non-zero: U0 is the velocity unit"
    with pytest.raises(ValueError, match=why):
        series.velocity(0.3, -2, 1, 2.5, 0.5, u0=0.0)
    with pytest.raises(ValueError, match=why):
        series.velocity(0.3, -2, 1, 2.5, [0.5, 0.7], u0=[1.0, 0.0])
    with pytest.raises(ValueError, match=why):
        dynamics.trajectory(0.0, -2, 5, 3.0, 1.0, u0=0.0)
    # A value of 1e308 in a message reads 1e308, not as its 309 digits.
    with pytest.raises(ValueError) as e:
        series.velocity(0.0, 0, 1e308, 1.5, 0.3)
    longest = max(len(run) for run in "".join(c if c.isdigit() else " " for c in str(e.value)).split())
    assert "1e308" in str(e.value) and longest <= 20, str(e.value)
    with pytest.raises(ValueError) as e:
        series.velocity(1e308, 0, 1, 2, 0)
    assert "got 1e308" in str(e.value), str(e.value)


def box_cases(n: int, seed: int):
    """The parameter box of `janus study series-batch` (R in [2, 8], every row its own chi)."""
    rng = np.random.default_rng(seed)
    return dict(chi=rng.uniform(-0.9, 0.9, n), beta=rng.uniform(-15, 10, n),
                alpha=rng.uniform(-10, 10, n), u0=np.ones(n), r=rng.uniform(2, 8, n),
                theta=rng.uniform(0, np.pi, n))


def test_gil_is_released_during_a_long_call():
    c = box_cases(1_000_000, 3)
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    while not ticks:
        time.sleep(0.001)
    t0 = time.perf_counter()
    v = series.velocity(c["chi"], c["beta"], c["alpha"], c["r"], c["theta"], c["u0"])
    t1 = time.perf_counter()
    stop.set()
    t.join()
    assert v.u_r.shape == (1_000_000,) and np.isfinite(v.u_r).all()
    assert t1 - t0 > 0.2, f"the call took only {t1 - t0:.3f} s"
    margin = 0.05 * (t1 - t0)
    inside = [s for s in ticks if t0 + margin < s < t1 - margin]
    # With the GIL held no tick could run inside the call; released, about one per millisecond.
    assert len(inside) >= 10, f"{len(inside)} ticks during a {t1 - t0:.2f} s call"
