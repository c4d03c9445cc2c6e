"""The Python API gives exactly what the CLI gives on the same inputs: the same global path, the
same band, the same closed-loop metrics, the same batch."""

import json

import numpy as np
import pytest

import navband
from conftest import REPO, SCENARIOS, run_cli, shared, without_wall_clock


@pytest.mark.parametrize(
    "map_parts, start, goal",
    [
        (("maps", "willow-2010-02-18-0.10.yaml"), (10.0, 10.0), (40.0, 45.0, 1.57)),
        (("movingai", "maze512-8-6.map"), (5.0, 1.0), (500.0, 506.0)),
    ],
)
def test_global_plan_equals_cli(cli, map_parts, start, goal):
    path = shared(*map_parts)
    fmt = lambda p: ",".join(repr(float(x)) for x in p)  # noqa: E731
    r = run_cli(cli, "plan", "--map", str(path), "--start", fmt(start), "--goal", fmt(goal), "--json", ok=(0, 1))
    want = json.loads(r.stdout)
    got = navband.GlobalPlanner().plan(navband.Costmap(navband.Map.load(path)), start, goal, check=False)
    assert got.status == want["status"]
    if want["status"] == "ok":
        assert got.path.shape == (len(want["path"]), 3)
        assert got.path.dtype == np.float64
        np.testing.assert_array_equal(got.path, np.array(want["path"]))
        assert got.length_m == want["length_m"]
        assert got.expanded_cells == want["expanded_cells"]
        assert list(got.goal_used) == want["goal_used"]
        assert got.smoothness == want["smoothness"]


def test_parking_lot_with_cli_costmap_options(cli, tmp_path):
    run_cli(cli, "maps", "--out", str(tmp_path))
    yaml = tmp_path / "parking.yaml"
    args = ["--robot-radius", "0.9", "--inflation-radius", "2.0", "--cost-scaling-factor", "2.5"]
    r = run_cli(cli, "plan", "--map", str(yaml), "--start", "2,8,0", "--goal", "24.25,17.6,-1.57", *args, "--json")
    want = json.loads(r.stdout)
    cm = navband.Costmap(navband.Map.load(yaml), robot_radius=0.9, inflation_radius=2.0, cost_scaling_factor=2.5)
    got = navband.GlobalPlanner().plan(cm, (2, 8, 0), (24.25, 17.6, -1.57))
    np.testing.assert_array_equal(got.path, np.array(want["path"]))


@pytest.mark.parametrize("scenario, planner", [("paper-all", "teb"), ("test-optim", "homotopy"), ("paper-static", "homotopy")])
def test_band_equals_cli_optimize(cli, scenario, planner):
    f = SCENARIOS / f"{scenario}.toml"
    r = run_cli(cli, "optimize", str(f), "--cycles", "20", "--planner", planner, "--json", ok=(0, 1))
    want = json.loads(r.stdout)
    # The scenario's own parameters, vehicle and obstacles, as `optimize` reads them.
    import tomllib

    sc = tomllib.loads(f.read_text())
    params = sc.get("planner", {})
    cls = navband.TebPlanner if planner == "teb" else navband.HomotopyPlanner
    vehicle = sc.get("vehicle", {})
    p = cls(kinematics=vehicle.get("kinematics"), footprint=vehicle.get("footprint"), **params)
    obstacles = []
    for o in sc.get("obstacles", []):
        shape = o.get("shape", {"type": "point"})
        kw = {}
        if shape["type"] == "circle":
            kw["radius"] = shape["radius"]
        elif shape["type"] == "polygon":
            kw["polygon"] = shape["vertices"]
        elif shape["type"] == "segment":
            kw["segment"] = [shape["a"], shape["b"]]
        obstacles.append(
            navband.Obstacle(o["position"], velocity=o.get("velocity"), acceleration=o.get("acceleration"), **kw)
        )
    band = p.plan(
        sc["start"],
        sc["goal"],
        obstacles=obstacles,
        via=sc.get("via_points") or None,
        start_vel=tuple(sc.get("start_velocity", (0.0, 0.0))),
        cycles=20,
    )
    assert band.status == want["status"]
    assert band.classes == want["classes"]
    assert len(band) == want["poses"]
    assert band.duration_s == want["duration_s"]
    np.testing.assert_array_equal(band.trajectory, np.array(want["trajectory"]))
    assert band.figures["min_predicted_clearance_m"] == want["min_predicted_clearance_m"]
    assert band.poses.shape == (want["poses"], 3) and band.dt.shape == (want["poses"] - 1,)
    assert band.times[-1] == pytest.approx(band.duration_s, abs=1e-9)


@pytest.mark.parametrize("scenario", ["paper-static", "paper-all"])
def test_run_equals_cli_run(cli, tmp_path, scenario):
    f = SCENARIOS / f"{scenario}.toml"
    run_cli(cli, "run", str(f), "--deadline-ms", "1e7", "--out", str(tmp_path / "cli"))
    want = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    got = navband.run(f, deadline_ms=1e7, out=tmp_path / "py")
    assert set(got) == set(want)
    assert without_wall_clock(got) == without_wall_clock(want)
    assert without_wall_clock(json.loads((tmp_path / "py" / "metrics.json").read_text())) == without_wall_clock(want)
    assert (tmp_path / "py" / "replay.html").exists()
    # The same scenario given as TOML text and as a dict of its tables.
    import tomllib

    text = f.read_text()
    assert without_wall_clock(navband.run(text, deadline_ms=1e7)) == without_wall_clock(want)
    assert without_wall_clock(navband.run(tomllib.loads(text), deadline_ms=1e7)) == without_wall_clock(want)


def test_batch_equals_cli_batch(cli, tmp_path):
    run_cli(cli, "batch", "--random", "6", "--seed", "3", "--deadline-ms", "1e7", "--jobs", "2", "--out", str(tmp_path / "cli"), ok=(0, 1))
    want = json.loads((tmp_path / "cli" / "runs.json").read_text())
    got = navband.batch(random=6, seed=3, deadline_ms=1e7, jobs=2, out=tmp_path / "py")
    assert without_wall_clock(got) == without_wall_clock(want)
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    mine = navband.summarize(got)
    assert {k: v for k, v in mine.items() if k != "cycle_ms_p99"} == {
        k: v for k, v in summary.items() if k != "cycle_ms_p99"
    }
    assert sorted(p.name for p in (tmp_path / "py" / "failed").iterdir()) == sorted(
        p.name for p in (tmp_path / "cli" / "failed").iterdir()
    )


def test_random_scenario_is_the_batch_one(cli, tmp_path):
    # The scenarios as written (the batch writes them with its deadline override, if any).
    run_cli(cli, "batch", "--random", "2", "--seed", "5", "--keep-all", "--out", str(tmp_path), ok=(0, 1))
    import tomllib

    for i in range(2):
        cli_sc = tomllib.loads((tmp_path / "scenarios" / f"random-5-{i}.toml").read_text())
        assert tomllib.loads(navband.random_scenario(5, i)) == cli_sc


def test_patterns_generator_with_centroids_equals_cli_batch(cli, tmp_path):
    run_cli(cli, "batch", "--random", "3", "--seed", "2", "--generator", "patterns", "--perception", "centroids",
            "--deadline-ms", "1e7", "--keep-all", "--out", str(tmp_path / "cli"), ok=(0, 1))
    want = json.loads((tmp_path / "cli" / "runs.json").read_text())
    got = navband.batch(random=3, seed=2, generator="patterns", perception="centroids", deadline_ms=1e7, jobs=2)
    assert without_wall_clock(got) == without_wall_clock(want)
    import tomllib

    for i in range(3):
        cli_sc = tomllib.loads((tmp_path / "cli" / "scenarios" / f"patterns-2-{i}.toml").read_text())
        mine = tomllib.loads(navband.random_scenario(2, i, generator="patterns"))
        mine["sim"]["perception"] = "centroids"
        mine["sim"]["deadline_ms"] = 1e7
        assert mine == cli_sc
    with pytest.raises(ValueError, match="generator"):
        navband.random_scenario(2, 0, generator="nope")


def test_teb_yaml_loads_as_cli(tmp_path):
    y = tmp_path / "teb.yaml"
    y.write_text("TebLocalPlannerROS:\n  max_vel_x: 0.6\n  odom_topic: odom\n  dt_ref: 0.25\n")
    with pytest.warns(UserWarning, match="odom_topic"):
        d = navband.load_teb_yaml(y)
    assert d == {"max_vel_x": 0.6, "dt_ref": 0.25}
    p = navband.TebPlanner(**d)
    assert p.params["max_vel_x"] == 0.6 and p.params["dt_ref"] == 0.25
    with pytest.warns(UserWarning):
        q = navband.TebPlanner(params_file=y, min_obstacle_dist=0.3)
    assert q.params["max_vel_x"] == 0.6 and q.params["min_obstacle_dist"] == 0.3
    assert set(navband.teb_defaults()) >= {"max_vel_x", "acc_lim_x", "dt_ref", "min_obstacle_dist", "weight_optimaltime"}


@pytest.mark.parametrize("protocol", ["schoeller", "sgan"])
def test_predict_benchmark_equals_cli_predict(cli, protocol):
    path = shared("pedestrians", "biwi_hotel.txt")
    r = run_cli(cli, "predict", str(path), "--protocol", protocol, "--json")
    want = json.loads(r.stdout)
    got = navband.predict_benchmark([path], protocol=protocol)
    assert got["windows"] == want["windows"] and got["protocol"] == protocol
    for g, w in zip(got["models"], want["models"], strict=True):
        g.pop("us_per_prediction"), w.pop("us_per_prediction")  # wall time, machine-dependent
        assert g == w


def test_predict_one_track():
    walk = np.array([[0.4 * i, 0.0] for i in range(8)])
    pos, cov = navband.predict(walk, model="cvm")
    assert pos.shape == (12, 2) and cov.shape == (12, 2, 2)
    np.testing.assert_allclose(pos[:, 0], 2.8 + 0.4 * np.arange(1, 13))
    assert not cov.any()
    pos, cov = navband.predict(walk)  # acv: short of the line by its heading diffusion only
    assert 0.0 < 7.6 - pos[-1, 0] < 0.2 and np.all(np.diff(cov[:, 0, 0]) > 0)
    with pytest.raises(ValueError, match="cvm, kf-cv, kf-ca, acv"):
        navband.predict(walk, model="lstm")


def test_crowd_equals_cli_crowd(cli, tmp_path):
    path = shared("pedestrians", "crowds_zara01.txt")
    args = ["--pairs", "2", "--seed", "4", "--variant", "acv-inflated", "--replays", "0"]
    r = run_cli(cli, "crowd", str(path), *args, "--out", str(tmp_path / "cli"), ok=(0, 1))
    want = json.loads((tmp_path / "cli" / "summary.json").read_text())
    got = navband.crowd(path, pairs=2, seed=4, variants=["acv-inflated"], replays=0, out=tmp_path / "py")
    for d in (want, got):
        for v in d["variants"]:
            v.pop("cycle_ms_p99")  # wall time
    assert got == want
    assert "acv-inflated" in r.stdout
    # The interactive crowd, the same way.
    r = run_cli(cli, "crowd", str(path), *args, "--social-force", "--out", str(tmp_path / "cli-sf"), ok=(0, 1))
    want = json.loads((tmp_path / "cli-sf" / "summary.json").read_text())
    got = navband.crowd(
        path, pairs=2, seed=4, variants=["acv-inflated"], replays=0, social_force=True, out=tmp_path / "py-sf"
    )
    for d in (want, got):
        for v in d["variants"]:
            v.pop("cycle_ms_p99")
    assert got == want
