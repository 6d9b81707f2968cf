"""Speed of janus_bem.series.velocity against the CLI batch on the same rows.

    python python/benches/series_batch.py [ROWS] [JANUS_BINARY]

Rows drawn uniformly from the box of `janus study series-batch` (chi in (-0.9, 0.9), beta in [-15, 10],
alpha in [-10, 10], U0 = 1, R in [2, 8], Theta in [0, pi]); every row has its own chi. Prints the
seconds of one `series.velocity` call over all rows, of `janus series velocity --cases IN --out OUT`
on the same rows (parse, compute, format, write), and checks that both agree to the last digit.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

from janus_bem import series

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    exe = sys.argv[2] if len(sys.argv) > 2 else str(ROOT / "target" / "debug" / "janus")
    rng = np.random.default_rng(7)
    cols = dict(
        chi=rng.uniform(-0.9, 0.9, n), beta=rng.uniform(-15, 10, n),
        alpha=rng.uniform(-10, 10, n), u0=np.ones(n), r=rng.uniform(2, 8, n),
        theta=rng.uniform(0, np.pi, n),
    )
    t = time.perf_counter()
    v = series.velocity(cols["chi"], cols["beta"], cols["alpha"], cols["r"], cols["theta"],
                        cols["u0"])
    py_s = time.perf_counter() - t
    print(f"series.velocity: {n} rows in {py_s:.2f} s ({n / py_s:.3g} rows/s), "
          f"{int((~v.converged).sum())} not converged")
    with tempfile.TemporaryDirectory() as d:
        inp, out = pathlib.Path(d, "in.csv"), pathlib.Path(d, "out.csv")
        rows = np.column_stack([cols[k] for k in ["chi", "beta", "alpha", "u0", "r", "theta"]])
        np.savetxt(inp, rows, delimiter=",", fmt="%.17g",
                   header="chi,beta,alpha,u0,r,theta", comments="")
        t = time.perf_counter()
        subprocess.run([exe, "series", "velocity", "--cases", str(inp), "--out", str(out)],
                       check=True)
        cli_s = time.perf_counter() - t
        print(f"janus series velocity --cases: {n} rows in {cli_s:.2f} s")
        got = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(6, 7, 8))
    same = (np.array_equal(got[:, 0], v.u_r) and np.array_equal(got[:, 1], v.u_phi)
            and np.array_equal(got[:, 2], v.omega_z))
    print(f"identical to the last digit: {same}")


if __name__ == "__main__":
    main()
