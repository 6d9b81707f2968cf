"""Fixtures: the workspace's `janus` CLI binary, to check the package against it number for number.

The binary is `$JANUS_CLI`, else `target/debug/janus` of the workspace root (CI's `cargo test` builds
it), else it is built here once with `cargo build -p janus-cli`.
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
from typing import List

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def janus_cli() -> pathlib.Path:
    env = os.environ.get("JANUS_CLI")
    if env:
        return pathlib.Path(env)
    exe = ROOT / "target" / "debug" / "janus"
    if not exe.exists():
        subprocess.run(["cargo", "build", "-p", "janus-cli"], cwd=ROOT, check=True)
    return exe


@pytest.fixture(scope="session")
def run_cli(janus_cli):
    """Run the CLI with the given arguments; its stdout (the exit status must be 0)."""

    def run(args: List[str], check: bool = True) -> str:
        p = subprocess.run(
            [str(janus_cli), *args], capture_output=True, text=True, cwd=ROOT
        )
        if check and p.returncode != 0:
            raise AssertionError(f"janus {' '.join(args)} failed ({p.returncode}): {p.stderr}")
        return p.stdout

    return run


@pytest.fixture(scope="session")
def cli_json(run_cli):
    def run(args: List[str]):
        return json.loads(run_cli(args, check=False))

    return run


def read_csv(path: pathlib.Path):
    """A CSV as (header, rows of strings)."""
    lines = path.read_text().strip().splitlines()
    header = lines[0].split(",")
    return header, [l.split(",") for l in lines[1:]]
