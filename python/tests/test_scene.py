"""janus_bem.scene against `janus field` (the grid CSV to its printed digits) and its errors."""

from __future__ import annotations

import numpy as np
import pytest

from janus_bem import scene

from conftest import read_csv

SCENE = {
    "title": "python test",
    "particle": {"chi": 0.2, "beta": -2, "theta": 0.7, "mesh_level": 1, "stokes_level": 1},
    "singularity": {"alpha": 10, "r": 2.5},
    "outputs": {
        "velocities": True,
        "grid": {"x": [-2.0, 3.0], "y": [-2, 2], "nx": 6, "ny": 5, "concentration": True,
                 "flow": False, "series_check": True},
    },
}

TOML = """title = "python test"
[particle]
chi = 0.2
beta = -2.0
theta = 0.7
mesh_level = 1
stokes_level = 1
[singularity]
alpha = 10.0
r = 2.5
[outputs]
velocities = true
[outputs.grid]
x = [-2.0, 3.0]
y = [-2.0, 2.0]
nx = 6
ny = 5
concentration = true
flow = false
series_check = true
"""


def cells(values):
    """Python's f"{x:.12e}" as the float the CSV's `{:.12e}` cell reads as (NaN for empty)."""
    return np.array([float(f"{x:.12e}") if np.isfinite(x) else np.nan for x in values])


def test_grid_equals_janus_field_csv(tmp_path, run_cli):
    path = tmp_path / "s.toml"
    path.write_text(TOML)
    run_cli(["field", str(path), "--out", str(tmp_path / "out")])
    header, rows = read_csv(tmp_path / "out" / "s.csv")
    assert header == ["x", "y", "r", "status", "c", "c_series", "u_r", "u_phi", "u_z"]
    res = scene.run(SCENE)
    assert res["x"].shape == (5, 6) and res["status"].dtype == np.uint8
    col = {k: i for i, k in enumerate(header)}
    num = lambda s: float(s) if s else np.nan
    want = {k: np.array([num(r[col[k]]) for r in rows]) for k in ["x", "y", "c", "c_series"]}
    status = np.array([int(r[col["status"]]) for r in rows])
    np.testing.assert_array_equal(res["status"].ravel(), status)
    np.testing.assert_allclose(res["x"].ravel(), want["x"], atol=1e-9)
    np.testing.assert_allclose(res["y"].ravel(), want["y"], atol=1e-9)
    for k in ["c", "c_series"]:
        np.testing.assert_array_equal(cells(res[k].ravel()), want[k], err_msg=k)
    assert np.isnan(res["c"][res["status"] != 0]).all()
    assert res["u"] is None and res["points"] is None and res["surface"] is None
    v = res["velocities"]
    assert v["bem_eq3"] is not None and v["stokes_full"] is None
    # The same scene from its file.
    res2 = scene.run(path)
    np.testing.assert_array_equal(res2["c"], res["c"])
    assert res2["velocities"] == res["velocities"]


def test_points_array_replaces_the_points_file():
    s = {k: v for k, v in SCENE.items()}
    s["outputs"] = {"velocities": True}
    pts = np.array([[2.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 3.0, 1.0]])
    res = scene.run(s, points=pts)
    p = res["points"]
    assert p["status"].tolist() == [0, 1, 0]
    assert np.isfinite(p["c"][[0, 2]]).all() and np.isnan(p["c"][1])
    np.testing.assert_allclose(p["c"][[0, 2]], p["c_series"][[0, 2]], rtol=5e-2)
    assert "x" not in res


def test_scene_errors(tmp_path):
    bad = {**SCENE, "particle": {**SCENE["particle"], "chi": 1.5}}
    with pytest.raises(ValueError, match="particle.chi"):
        scene.run(bad)
    with pytest.raises(ValueError, match="unknown field"):
        scene.run({**SCENE, "typo": 1})
    with pytest.raises(OSError, match="cannot read"):
        scene.run(tmp_path / "missing.toml")
