"""Sweeps on a local Ray: exactly the results of `navband batch` for the same seeds, a parameter
grid, failures kept as rows, CSV out."""

import csv
import json
import os
import shutil
import subprocess
import sys

import pytest

import navband
from conftest import SCENARIOS, without_wall_clock

os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage report from a test run
try:
    import ray
except ImportError:
    if os.environ.get("CI"):
        raise  # CI installs ray (tests/reference/requirements.txt): a missing one is a failure
    pytest.skip("ray is not installed", allow_module_level=True)
import navband.sweep  # noqa: E402


@pytest.fixture(scope="module", autouse=True)
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield
    ray.shutdown()


def test_sweep_equals_batch_for_the_same_seeds():
    rows = navband.sweep.sweep(random=6, seed=3, deadline_ms=1e7)
    want = navband.batch(random=6, seed=3, deadline_ms=1e7, jobs=2)
    assert [r["scenario"] for r in rows] == [f"random-3-{i}" for i in range(6)]
    assert without_wall_clock(rows) == without_wall_clock(want)


def test_grid_over_a_folder(tmp_path):
    for name in ["paper-static", "paper-constant-velocity", "kf-vertical"]:
        shutil.copy(SCENARIOS / f"{name}.toml", tmp_path)
    rows = navband.sweep.sweep(tmp_path, grid={"max_vel_x": [0.3, 0.4]}, deadline_ms=1e7)
    # The filter experiment is not a closed-loop scenario and is left out, as `navband batch` does.
    assert [(r["scenario"], r["params"]["max_vel_x"]) for r in rows] == [
        ("paper-constant-velocity", 0.3),
        ("paper-constant-velocity", 0.4),
        ("paper-static", 0.3),
        ("paper-static", 0.4),
    ]
    for r in rows:
        alone = navband.run(tmp_path / f"{r['scenario']}.toml", deadline_ms=1e7, params=r["params"])
        assert without_wall_clock({k: v for k, v in r.items() if k != "params"}) == without_wall_clock(alone)
    slow, fast = rows[2], rows[3]
    assert slow["time_to_goal_s"] > fast["time_to_goal_s"]
    out = tmp_path / "sweep.csv"
    navband.sweep.write(rows, out)
    table = list(csv.DictReader(out.open()))
    assert len(table) == 4 and {"scenario", "outcome", "cycle_ms.median", "params.max_vel_x"} <= set(table[0])


def test_failures_are_rows_with_their_reason(tmp_path):
    bad = 'name = "broken"\nstart = [0, 0, 0]\ngoal = [1, 0, 0]\n[planner]\nmax_vel_x = -1\n'
    rows = navband.sweep.sweep([bad, navband.random_scenario(1, 0)], deadline_ms=1e7)
    assert rows[0]["outcome"] == "error" and "max_vel_x" in rows[0]["reason"]
    assert rows[1]["scenario"] == "random-1-0" and rows[1]["outcome"] != "error"
    with pytest.raises(ValueError, match="max_vel_x"):
        navband.sweep.sweep(random=1, grid={"max_vel_x": 0.3})


def test_module_command_line(tmp_path):
    out = tmp_path / "rows.csv"
    r = subprocess.run(
        [sys.executable, "-m", "navband.sweep", "--random", "2", "--seed", "3", "--deadline-ms", "1e7", "--num-cpus", "2", "--csv", str(out), "--json"],
        capture_output=True,
        text=True,
        env={**os.environ, "RAY_ADDRESS": ""},
        timeout=300,
    )
    assert r.returncode in (0, 1), r.stderr
    rows = json.loads(r.stdout)
    assert without_wall_clock(rows) == without_wall_clock(navband.batch(random=2, seed=3, deadline_ms=1e7))
    assert len(list(csv.DictReader(out.open()))) == 2
    bad = subprocess.run([sys.executable, "-m", "navband.sweep"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "random" in bad.stderr
