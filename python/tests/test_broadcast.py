"""The memory check of the broadcasting functions (python/src/broadcast.rs): a broadcast result
larger than the limit (half the physical memory) raises MemoryError before anything is allocated,
instead of aborting the interpreter.

Each call runs in a child interpreter, so that a failed allocation (which aborts the process with
SIGABRT) fails the test instead of ending the test run.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

# 1e10 elements: at least 80 GB for one array of float64, above half of any machine's memory here.
CALLS = {
    "series.velocity": "series.velocity(np.zeros((100000, 1)), np.zeros((1, 100000)), 10, 2.5, 0.7)",
    "series.concentration": (
        "series.concentration(0.3, np.full((100000, 1), 10.0), 2.5, np.zeros((1, 100000)), 1.0, 0.0)"
    ),
    "bem.Particle.velocity": (
        "bem.Particle(0.3, level=1).velocity(np.full((100000, 1), 10.0), 2.5, "
        "np.zeros((1, 100000)), -2.0)"
    ),
    "bem.Spheroid.velocity": (
        "bem.Spheroid(2.0, 0.3).velocity(np.full((100000, 1), 10.0), 3.0, "
        "np.zeros((1, 100000)), -2.0)"
    ),
}


def run_child(call: str) -> subprocess.CompletedProcess:
    code = textwrap.dedent(
        f"""
        import numpy as np
        from janus_bem import bem, series
        try:
            {call}
        except MemoryError as e:
            print("MemoryError:", e)
        else:
            print("no error")
        """
    )
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=600
    )


@pytest.mark.parametrize("name", list(CALLS))
def test_a_broadcast_beyond_memory_raises_memory_error(name):
    p = run_child(CALLS[name])
    assert p.returncode == 0, f"{name}: exit {p.returncode}: {p.stderr[-2000:]}"
    out = p.stdout
    assert out.startswith("MemoryError:"), f"{name}: {out} {p.stderr[-2000:]}"
    # The message names the shape, the element count and the limit.
    assert "(100000, 100000)" in out or "[100000, 100000]" in out, out
    assert "10000000000 elements" in out and "half the physical memory" in out, out


def test_the_element_count_overflowing_64_bits_raises_memory_error():
    # 2^16 x 2^16 x 2^16 x 2^16 = 2^64 elements, from four broadcast axes.
    call = (
        "series.velocity(np.zeros((65536, 1, 1, 1)), np.zeros((1, 65536, 1, 1)), "
        "np.full((1, 1, 65536, 1), 10.0), np.full((1, 1, 1, 65536), 2.5), 0.7)"
    )
    p = run_child(call)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.startswith("MemoryError:") and "more than 2^64" in p.stdout, p.stdout


def test_a_broadcast_within_memory_still_computes():
    import numpy as np

    from janus_bem import series

    v = series.velocity(np.full((3, 1), 0.3), -2.0, 10.0, 2.5, np.linspace(0.1, 0.7, 4))
    assert v.u_r.shape == (3, 4)
    assert np.all(np.isfinite(v.u_r))
