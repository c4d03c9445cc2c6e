"""The Python API on its own: numpy shapes and dtypes, bad input raising with the library's
message, maps from arrays, the tracker, and a Navigator driving a simulated robot."""

import math
import threading

import numpy as np
import pytest

import navband
from conftest import SCENARIOS, shared


def corridor(width=60, height=30, res=0.1):
    occ = np.zeros((height, width), dtype=np.int8)
    occ[0, :] = occ[-1, :] = 100
    occ[:, 0] = occ[:, -1] = 100
    occ[5:25, 30] = 100  # a wall with gaps above and below
    return occ


def test_version_and_types():
    assert isinstance(navband.__version__, str) and navband.__version__.count(".") == 2
    assert issubclass(navband.PlanningError, navband.NavbandError)


def test_map_from_array_equals_the_same_grid_loaded(tmp_path):
    occ = corridor()
    m = navband.Map.from_array(occ, 0.1, origin=(-1.0, 2.0, 0.0))
    assert (m.width, m.height, m.resolution, m.origin) == (60, 30, 0.1, (-1.0, 2.0, 0.0))
    assert m.occupancy.dtype == np.int8 and m.occupancy.shape == (30, 60)
    np.testing.assert_array_equal(m.occupancy, occ)
    assert not m.occupancy.flags.writeable
    # Any integer dtype; row 0 is the origin row (ROS order).
    m2 = navband.Map.from_array(occ.astype(np.int64).tolist(), 0.1, origin=(-1.0, 2.0))
    np.testing.assert_array_equal(m2.occupancy, occ)
    cm = navband.Costmap(m, robot_radius=0.1, inflation_radius=0.3)
    assert cm.costs.dtype == np.uint8 and cm.costs.shape == (30, 60)
    assert cm.costs[0, 0] == 254 and cm.costs[15, 15] == 0
    assert cm.costs[15, 30] == 254 and 0 < cm.costs[15, 32] < 253
    plan = navband.GlobalPlanner().plan(cm, (0.5, 3.5), (4.5, 3.5))
    assert plan.path.shape[1] == 3 and plan.path.dtype == np.float64
    assert plan.path[0, :2] == pytest.approx((0.5, 3.5), abs=0.1)
    # The path goes around the wall: through a gap, above y = 4.5 or below y = 2.5.
    assert plan.path[:, 1].max() > 4.5 or plan.path[:, 1].min() < 2.5
    assert plan.length_m > 4.0
    pot = navband.GlobalPlanner().potential
    assert pot.size == 0 or pot.shape == (0,)


def test_bad_map_arrays_raise_value_error():
    with pytest.raises(ValueError, match=r"occupancy\[0, 1\].*found 120"):
        navband.Map.from_array([[0, 120]], 0.1)
    with pytest.raises(ValueError, match="integer"):
        navband.Map.from_array(np.zeros((2, 2)), 0.1)
    with pytest.raises(ValueError, match="resolution"):
        navband.Map.from_array(np.zeros((2, 2), dtype=np.int8), -1.0)
    with pytest.raises(ValueError, match="non-empty"):
        navband.Map.from_array(np.zeros((0, 2), dtype=np.int8), 0.1)
    with pytest.raises(FileNotFoundError, match="nope.yaml"):
        navband.Map.load("nope.yaml")


def test_bad_parameters_raise_with_their_names():
    m = navband.Map.from_array(corridor(), 0.1)
    with pytest.raises(ValueError, match="robot_radiu"):
        navband.Costmap(m, robot_radiu=0.2)
    with pytest.raises(ValueError, match="inflation_radius"):
        navband.Costmap(m, inflation_radius=float("nan"))
    with pytest.raises(ValueError, match="use_dijkstr"):
        navband.GlobalPlanner(use_dijkstr=True)
    with pytest.raises(TypeError, match="max_vel_xx"):
        navband.TebPlanner(max_vel_xx=1.0)
    with pytest.raises(ValueError, match="max_vel_x"):
        navband.HomotopyPlanner(max_vel_x=-1.0)
    with pytest.raises(ValueError, match="gate"):
        navband.Tracker(gate="wide")
    with pytest.raises(ValueError, match="`measurement_std`: expected a finite number above 0"):
        navband.Tracker(measurement_std=0.0)  # a singular innovation: refused, not NaN tracks
    with pytest.raises(ValueError, match="`birth_window`"):
        navband.Tracker(birth_window=40)  # wider than the 32-update hit mask
    with pytest.raises(ValueError, match="`imm.quiet_sojourn_s`"):
        navband.Tracker(imm={"quiet_sojourn_s": -1.0})
    with pytest.raises(ValueError, match="deadline_m"):
        navband.Navigator(nav={"deadline_m": 5})
    with pytest.raises(ValueError, match="kinematics"):
        navband.TebPlanner(kinematics="hovercraft")
    with pytest.raises(ValueError, match="acc_lim_x"):
        navband.TebPlanner(acc_lim_x=1e-300)  # outside its plausible range, named
    with pytest.raises(ValueError, match="start"):
        navband.TebPlanner().plan((1e300, 0.0, 0.0), (1.0, 0.0, 0.0))  # beyond ±1e6 m
    with pytest.raises(ValueError, match="jobs"):
        navband.batch(random=1, jobs=100000)
    with pytest.raises(TypeError, match="did you mean min_obstacle_dist"):
        navband.TebPlanner(min_obstacle_dst=0.2)
    with pytest.raises(ValueError, match="footprint"):
        navband.TebPlanner(footprint={"type": "circular", "radius": -1.0})


def test_teb_yaml_footprint_model_becomes_the_footprint(tmp_path):
    f = tmp_path / "teb.yaml"
    f.write_text(
        "TebLocalPlannerROS:\n  max_vel_x: 0.3\n  odom_topic: odom\n"
        "  footprint_model:\n    type: two_circles\n    front_offset: 0.2\n    front_radius: 0.2\n"
        "    rear_offset: 0.2\n    rear_radius: 0.2\n"
    )
    with pytest.warns(UserWarning, match="odom_topic"):
        d = navband.load_teb_yaml(f)
    assert d["footprint"] == {"type": "two_circles", "front_offset": 0.2, "front_radius": 0.2, "rear_offset": 0.2, "rear_radius": 0.2}
    assert "footprint_model" not in d and "odom_topic" not in d
    band = navband.TebPlanner(**d).plan((0.0, 0.0, 0.0), (2.0, 0.0, 0.0))
    assert band.status == "ok"
    f.write_text("TebLocalPlannerROS:\n  min_obstacle_dst: 0.2\n")
    with pytest.raises(ValueError, match="did you mean `min_obstacle_dist`"):
        navband.load_teb_yaml(f)


def test_planning_failures():
    cm = navband.Costmap(navband.Map.from_array(corridor(), 0.1), robot_radius=0.1, inflation_radius=0.3)
    gp = navband.GlobalPlanner()
    with pytest.raises(navband.PlanningError) as e:
        gp.plan(cm, (0.5, 1.5), (3.0, 1.5))  # the goal on the wall
    assert e.value.status == "goal_blocked"
    r = gp.plan(cm, (0.5, 1.5), (3.0, 1.5), check=False)
    assert r.status == "goal_blocked" and r.path.shape == (0, 3) and r.message
    with pytest.raises(ValueError, match="start"):
        gp.plan(cm, (100.0, 1.5), (4.5, 1.5))  # outside the map: bad input
    with pytest.raises(ValueError, match="goal"):
        gp.plan(cm, (0.5, 1.5), (float("nan"), 1.5))
    with pytest.raises(ValueError, match="start"):
        gp.plan(cm, (0.5,), (4.5, 1.5))


def test_band_arrays_and_obstacle_forms():
    t = navband.TebPlanner(footprint=0.2)
    listed = [navband.Obstacle((2.5, 0.05), radius=0.3, velocity=(0.0, 0.1))]
    a = t.plan((0, 0, 0), (5, 0, 0), obstacles=listed, cycles=5)
    t.reset()
    b = t.plan((0, 0, 0), (5, 0, 0), obstacles=np.array([[2.5, 0.05, 0.3, 0.0, 0.1]]), cycles=5)
    np.testing.assert_array_equal(a.poses, b.poses)
    n = len(a)
    assert a.poses.shape == (n, 3) and a.dt.shape == (n - 1,) and a.times.shape == (n,)
    assert a.poses.dtype == a.dt.dtype == np.float64
    assert a.times[0] == 0.0 and np.all(np.diff(a.times) > 0)
    assert a.status == "ok" and a.reason is None and a.infeasibility is None
    assert a.figures["limit_violation"] == 0.0
    assert a.figures["min_predicted_clearance_m"] >= 0.5 - 1e-6
    v, omega, steering = a.command()
    assert 0 < v <= t.params["max_vel_x"] + 1e-9 and steering is None
    o = listed[0]
    np.testing.assert_allclose(o.at([0.0, 2.0]), [[2.5, 0.05], [2.5, 0.25]])
    assert o.is_dynamic and o.shape == {"type": "circle", "radius": 0.3}
    s = navband.Obstacle.from_samples([0.0, 1.0], [[0, 0], [1, 0]], radius=0.2)
    np.testing.assert_allclose(s.at([0.5, 3.0]), [[0.5, 0.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match="shape"):
        t.plan((0, 0, 0), (5, 0, 0), obstacles=np.zeros((2, 4)))
    with pytest.raises(ValueError, match="row 0, column 1"):
        t.plan((0, 0, 0), (5, 0, 0), obstacles=np.array([[1.0, np.inf, 0.3]]))
    with pytest.raises(ValueError, match="radius"):
        navband.Obstacle((0, 0), radius=-1.0)
    with pytest.raises(ValueError, match="increasing"):
        navband.Obstacle.from_samples([1.0, 0.0], [[0, 0], [1, 0]])


def test_walls_from_a_distance_field_push_the_band():
    occ = np.zeros((40, 80), dtype=np.int8)
    occ[18:22, 35:45] = 100  # a block on the straight line
    cm = navband.Costmap(navband.Map.from_array(occ, 0.1), robot_radius=0.0, inflation_radius=0.0)
    field = cm.distance_field()
    d = field.distance([[4.0, 2.0], [1.0, 2.0]])
    assert d.shape == (2,) and d[0] < 0 < d[1]
    p = navband.TebPlanner(footprint=0.1, min_obstacle_dist=0.2)
    # Seeded straight through the block, the band cannot get out, and says so.
    straight = p.plan((0.5, 2.0, 0.0), (7.5, 2.0, 0.0), distance_field=field, cycles=30)
    assert straight.status == "infeasible" and straight.infeasibility["kind"] == "clearance"
    # Seeded along the global path (as the Navigator does), it keeps min_obstacle_dist.
    inflated = navband.Costmap(navband.Map.from_array(occ, 0.1), robot_radius=0.3, inflation_radius=0.5)
    route = navband.GlobalPlanner().plan(inflated, (0.5, 2.0), (7.5, 2.0, 0.0)).path[:, :2]
    p.reset()
    band = p.plan((0.5, 2.0, 0.0), (7.5, 2.0, 0.0), distance_field=field, initial_path=route, cycles=30)
    assert band.status == "ok"
    assert field.distance(band.poses[:, :2]).min() >= 0.2 + 0.1 - 0.02


def test_homotopy_candidates():
    h = navband.HomotopyPlanner(footprint=0.2, max_number_classes=4)
    b = h.plan((0, 0, 0), (6, 0, 0), obstacles=np.array([[3.0, 0.0, 0.3]]), cycles=10)
    assert b.classes == 2
    assert len(b.candidates) >= 2
    sel = b.candidates[b.selected]
    np.testing.assert_array_equal(sel["poses"], b.poses)
    assert {c["status"] for c in b.candidates} <= {"ok", "infeasible"}


def test_tracker_follows_a_walker():
    tr = navband.Tracker(measurement_std=0.05)
    rng = np.random.default_rng(7)
    tracks = []
    for k in range(40):
        t = 0.1 * k
        truth = np.array([[1.0 + 0.5 * t, 2.0]])
        tracks = tr.update(t, truth + rng.normal(0, 0.05, size=(1, 2)))
    assert len(tracks) == 1
    tk = tracks[0]
    assert tk.confirmed and tk.moving
    assert tk.velocity[0] == pytest.approx(0.5, abs=0.15)
    assert tk.covariance.shape == (2, 3, 3)
    np.testing.assert_allclose(tk.predict([0.0]), [tk.position])
    obs = tr.obstacles()
    assert len(obs) == 1 and obs[0].motion["kind"] == "constant_velocity"
    with pytest.raises(ValueError, match="previous update"):
        tr.update(1.0, [[0, 0]])


def unicycle_step(x, y, th, v, w, dt):
    return x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th + w * dt


def test_navigator_drives_a_simulated_robot_to_the_goal():
    occ = np.zeros((60, 100), dtype=np.int8)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = 100
    occ[20:40, 45:55] = 100  # a block in the way
    cm = navband.Costmap(navband.Map.from_array(occ, 0.1), robot_radius=0.2, inflation_radius=0.4)
    nav = navband.Navigator(footprint=0.2, costmap=cm, min_obstacle_dist=0.2, nav={"deadline_ms": 1e7})
    nav.set_goal((8.5, 3.0, 0.0))
    x, y, th, v, w = 1.5, 3.0, 0.0, 0.0, 0.0
    nav.plan_route((x, y, th), 0.0)
    assert nav.route is not None and nav.route.shape[1] == 2
    walker = navband.Obstacle((5.0, 0.5), radius=0.25, velocity=(0.0, 0.0))
    dt = 0.1
    modes = set()
    for k in range(600):
        cmd = nav.update(k * dt, (x, y, th, v, w), [walker])
        modes.add(cmd.mode)
        if cmd.is_final:
            break
        v, w = cmd.v, cmd.omega
        x, y, th = unicycle_step(x, y, th, v, w, dt)
    assert cmd.mode == "reached", cmd
    assert nav.goal_reached((x, y, th))
    assert math.hypot(x - 8.5, y - 3.0) <= 0.2 + 1e-9
    stats = nav.stats
    assert 0 < stats["cycles"] <= k + 1 and stats["deadline_stops"] == 0
    assert "follow" in modes
    assert nav.last_band is not None
    nav.cancel()
    c = nav.update(k * dt + dt, (x - 1.0, y, th))
    assert c.mode == "safe_stop" and "cancelled" in c.reason
    with pytest.raises(navband.PlanningError) as e:
        nav.set_goal((5.0, 3.0, 0.0))  # inside the block
    assert e.value.status == "goal_blocked"


def test_a_speed_limit_caps_the_navigators_band_and_bad_limits_are_refused():
    nav = navband.Navigator(footprint=0.2, nav={"deadline_ms": 1e7})
    nav.set_goal((6.0, 0.0, 0.0))
    for bad in (float("nan"), float("inf"), 0.0, -1.0):
        with pytest.raises(ValueError, match="speed limit"):
            nav.set_speed_limit(bad)
    nav.set_speed_limit(0.15)
    c = nav.update(0.0, (0.0, 0.0, 0.0))
    assert c.mode == "follow" and 0.0 < c.v <= 0.15 + 1e-9, c
    nav.set_speed_limit(None)
    v = 0.0
    for k in range(1, 20):
        c = nav.update(0.1 * k, (0.0, 0.0, 0.0, v, 0.0))
        v = c.v
    assert v > 0.3, c


def test_threads_plan_in_parallel_with_the_gil_released():
    # While one thread plans on a large map, another keeps running Python code: with the GIL
    # held through the plan the counter could only move before and after it.
    m = navband.Map.load(shared("maps", "willow-2010-02-18-0.10.yaml"))
    cm = navband.Costmap(m)
    gp = navband.GlobalPlanner(use_dijkstra=True)
    gp.plan(cm, (10, 10), (40, 45))  # warm the buffers
    during = []
    state = {"planning": False, "count": 0}

    def plan():
        for _ in range(5):
            state["planning"] = True
            gp.plan(cm, (10, 10), (40, 45))
            state["planning"] = False

    th = threading.Thread(target=plan)
    th.start()
    while th.is_alive():
        if state["planning"]:
            during.append(1)
    th.join()
    assert len(during) > 100
    # Planners are independent: two in two threads give the path one gives alone.
    alone = navband.GlobalPlanner().plan(cm, (10, 10), (40, 45)).path
    out = [None, None]

    def own(i):
        out[i] = navband.GlobalPlanner().plan(cm, (10, 10), (40, 45)).path

    ts = [threading.Thread(target=own, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    np.testing.assert_array_equal(out[0], alone)
    np.testing.assert_array_equal(out[1], alone)


def test_scenario_inputs_and_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        navband.run(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nstart = [0, 0]\ngoal = [1, 0, 0]\n')
    with pytest.raises(ValueError, match="bad.toml"):
        navband.run(bad)
    with pytest.raises(ValueError, match="deadline_ms"):
        navband.run(SCENARIOS / "paper-static.toml", deadline_ms=-1)
    with pytest.raises(TypeError, match="max_vel_xx"):
        navband.run(SCENARIOS / "paper-static.toml", params={"max_vel_xx": 1})
    m = navband.run(SCENARIOS / "paper-static.toml", deadline_ms=1e7, params={"max_vel_x": 0.3})
    assert m["reached_goal"] and m["time_to_goal_s"] > 20.6
    with pytest.raises(ValueError, match="random=N"):
        navband.batch()


def test_limits_are_settable_and_named_in_errors():
    default = navband.limits()["map-cells"]
    assert default == 1 << 26 and "text-bytes" in navband.limits()
    parking = SCENARIOS / "maps" / "parking.yaml"
    navband.Map.load(parking)
    try:
        navband.set_limit("map-cells", "1e3")
        assert navband.limits()["map-cells"] == 1000
        with pytest.raises(ValueError, match="map-cells limit is 1000"):
            navband.Map.load(parking)
    finally:
        navband.set_limit("map-cells", default)
    navband.Map.load(parking)
    with pytest.raises(ValueError, match="did you mean 'map-cells'"):
        navband.set_limit("map-cell", 5)
    with pytest.raises(ValueError, match="expected NAME=VALUE"):
        navband.set_limit("map-cells", -5)
