"""Shared fixtures: the repository, the shared data folder, and the `navband` CLI to compare with."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
SHARED = REPO.parent / "shared" / "data"
SCENARIOS = REPO / "scenarios"


def shared(*parts: str) -> Path:
    """A file of ../shared/data, or a skip when the folder is absent."""
    p = SHARED.joinpath(*parts)
    if not p.exists():
        pytest.skip(f"{p} is absent (../shared/data not beside the repository)")
    return p


@pytest.fixture(scope="session")
def cli() -> Path:
    """The release `navband` binary (built by `cargo test --workspace --release`; built here if absent)."""
    exe = REPO / "target" / "release" / "navband"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "navband-cli"], cwd=REPO, check=True)
    return exe


def run_cli(exe: Path, *args: str, ok=(0,)) -> subprocess.CompletedProcess:
    """Runs the CLI from the repository root; asserts its exit code is one of `ok`."""
    r = subprocess.run([str(exe), *args], cwd=REPO, capture_output=True, text=True, env={**os.environ})
    assert r.returncode in ok, f"navband {' '.join(args)}: exit {r.returncode}\n{r.stderr}"
    return r


def without_wall_clock(rows):
    """Metrics without the measured cycle times, the only field that is not a function of the inputs."""
    if isinstance(rows, dict):
        return {k: v for k, v in rows.items() if k != "cycle_ms"}
    return [without_wall_clock(r) for r in rows]
