"""janus_bem.dynamics against `janus dynamics fixed-points --json` and `janus dynamics trajectory`."""

from __future__ import annotations

import numpy as np
import pytest

from janus_bem import dynamics

from conftest import read_csv


def test_fixed_points_equal_cli_json(cli_json):
    for chi, beta, alpha in [(0.0, -2.0, 10.0), (0.3, 5.0, -10.0)]:
        want = cli_json(["dynamics", "fixed-points", "--chi", repr(chi), "--beta", repr(beta),
                         "--alpha", repr(alpha), "--json"])
        got = dynamics.fixed_points(chi, beta, alpha)
        assert len(got) == len(want)
        for g, w in zip(got, want):
            for k in ["kind", "r", "theta", "u_phi", "type"]:
                assert g[k] == w[k], k
            assert [list(e) for e in g["eigenvalues"]] == w["eigenvalues"]
    assert len(dynamics.fixed_points(0.0, -2.0, 10.0)) > 0


def test_trajectory_equals_cli_csv(tmp_path, run_cli):
    out = tmp_path / "traj"
    run_cli(["dynamics", "trajectory", "--chi", "0.0", "--beta", "-2", "--alpha", "10",
             "--r0", "4", "--theta0", "1.0", "--t-max", "20", "--out", str(out)])
    header, rows = read_csv(out / "trajectory.csv")
    assert header == ["t", "R", "phi", "gamma", "Theta", "x", "y"]
    tr = dynamics.trajectory(0.0, -2.0, 10.0, 4.0, 1.0, t_max=20.0)
    assert len(tr["t"]) == len(rows)
    for k, name, digits in [(0, "t", 12), (1, "r", 15), (2, "phi", 15), (3, "gamma", 15),
                            (4, "theta", 15), (5, "x", 15), (6, "y", 15)]:
        want = np.array([float(r[k]) for r in rows])
        got = np.array([float(f"{x:.{digits}e}") for x in tr[name]])
        np.testing.assert_array_equal(got, want, err_msg=name)
    assert tr["end"]["reason"] in {"contact", "escape", "fixed_point", "max_time", "max_steps"}
    assert tr["steps"] >= len(rows) - 1


def test_dynamics_errors():
    with pytest.raises(ValueError, match="r0"):
        dynamics.trajectory(0.0, -2.0, 10.0, 0.5, 1.0)
    with pytest.raises(ValueError, match="chi"):
        dynamics.fixed_points(2.0, -2.0, 10.0)
    with pytest.raises(ValueError, match="r_min"):
        dynamics.fixed_points(0.0, -2.0, 10.0, r_min=0.5)
    with pytest.raises(ValueError, match="method"):
        dynamics.trajectory(0.0, -2.0, 10.0, 4.0, 1.0, method="rk4")
