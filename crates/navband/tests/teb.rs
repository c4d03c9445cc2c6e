//! The Timed Elastic Band on the shipped scenarios: the returned trajectory meets every limit
//! within 1% and keeps min_obstacle_dist along the densely interpolated path; warm starts repeat;
//! bad scenario files name the field.

use navband::scenario::file::Scenario;
use navband::teb::clearance::dense_clearance_with;
use navband::teb::{Request, Status, TebPlanner};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)).unwrap()
}

fn plan(sc: &Scenario, cycles: usize) -> navband::teb::Plan {
    let mut planner = TebPlanner::new(sc.planner.clone()).unwrap();
    let obstacles = sc.frozen_obstacles();
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, None, &vias);
    let mut last = None;
    for _ in 0..cycles {
        last = Some(planner.plan(&req));
    }
    last.unwrap()
}

#[test]
fn limits_and_clearance_hold_on_every_scenario() {
    for name in [
        "test-optim.toml",
        "paper-static.toml",
        "paper-constant-velocity.toml",
        "paper-constant-acceleration.toml",
        "paper-all.toml",
        "paper-fig2.toml",
        "car-like.toml",
    ] {
        let sc = scenario(name);
        let p = plan(&sc, 5);
        assert_eq!(p.status, Status::Ok, "{name}");
        let f = p.figures;
        let lim = &sc.planner;
        // Re-check from the returned poses and intervals, not from the planner's own figures.
        let b = &p.band;
        let mut prev_v = sc.start_velocity[0];
        for k in 0..b.dts.len() {
            let (a, c) = (b.poses[k], b.poses[k + 1]);
            let v = a.pos().dist(c.pos()) / b.dts[k];
            let w = navband::geom::normalize_angle(c.theta - a.theta).abs() / b.dts[k];
            assert!(v <= lim.robot.max_vel_x * 1.01, "{name}: speed {v} at interval {k}");
            assert!(
                w <= lim.robot.max_vel_theta * 1.01,
                "{name}: turn rate {w} at interval {k}"
            );
            let dt = if k == 0 {
                b.dts[0]
            } else {
                0.5 * (b.dts[k - 1] + b.dts[k])
            };
            assert!(
                ((v - prev_v) / dt).abs() <= lim.robot.acc_lim_x * 1.01,
                "{name}: acceleration at {k}"
            );
            prev_v = v;
        }
        assert!(
            (prev_v / b.dts[b.dts.len() - 1]).abs() <= lim.robot.acc_lim_x * 1.01,
            "{name}: stop at the goal"
        );
        assert!(f.limit_violation <= 0.01, "{name}: {}", f.limit_violation);
        let c = dense_clearance_with(b, &sc.frozen_obstacles(), None, &sc.vehicle.footprint, 0.01);
        assert!(c >= 0.99 * lim.obstacles.min_obstacle_dist, "{name}: clearance {c}");
        assert_eq!(b.poses[0], sc.start_pose());
        assert_eq!(*b.poses.last().unwrap(), sc.goal_pose());
    }
}

#[test]
fn no_jump_across_the_static_obstacle() {
    // teb's single band keeps every pose 0.55 m away yet jumps across (-2, 0); navband's does not.
    let p = plan(&scenario("paper-static.toml"), 1);
    for k in 0..p.band.dts.len() {
        let (a, c) = (p.band.poses[k].pos(), p.band.poses[k + 1].pos());
        if (a.x + 2.0) * (c.x + 2.0) <= 0.0 {
            let y = a.y + (c.y - a.y) * (-2.0 - a.x) / (c.x - a.x);
            assert!(y.abs() >= 0.5, "the band crosses x = -2 at y = {y}");
        }
    }
}

#[test]
fn warm_started_cycles_repeat_exactly() {
    let sc = scenario("test-optim.toml");
    let a = plan(&sc, 3);
    let b = plan(&sc, 3);
    assert_eq!(a.band, b.band);
}

#[test]
fn bad_scenarios_name_the_field() {
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-static.toml"))
        .unwrap();
    for (from, to, needle) in [
        ("start = [-4.0, 0.0, 0.0]", "start = [-4.0, 0.0]", "start"),
        ("start = [-4.0, 0.0, 0.0]", "start = [-4.0, nan, 0.0]", "start"),
        ("position = [-2.0, 0.0]", "position = [-2.0, 0.0]\nspeed = 3", "speed"),
        (
            "goal = [4.0, 0.0, 0.0]",
            "goal = [4.0, 0.0, 0.0]\n[planner]\nmax_vel_x = -0.4",
            "max_vel_x",
        ),
    ] {
        let text = base.replace(from, to);
        let e = Scenario::parse(Path::new("bad.toml"), &text).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains(needle), "{e}");
    }
}

#[test]
fn walls_of_a_map_are_kept_at_min_obstacle_dist() {
    // A 10 m x 4 m map at 0.05 m, origin (-5, -2); a wall block below the axis, 0.3 m from it.
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-teb-map-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let (w, h) = (200usize, 80usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for row in 0..h {
        let y = -2.0 + (h - 1 - row) as f64 * 0.05 + 0.025;
        for col in 0..w {
            let x = -5.0 + col as f64 * 0.05 + 0.025;
            let wall = (-1.0..=1.0).contains(&x) && (-1.0..=-0.3).contains(&y);
            pgm.push(if wall { 0 } else { 254 });
        }
    }
    std::fs::write(d.join("m.pgm"), pgm).unwrap();
    std::fs::write(d.join("m.yaml"), "image: m.pgm\nresolution: 0.05\norigin: [-5.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n").unwrap();
    let text = "name = \"wall\"\nstart = [-4.0, 0.0, 0.0]\ngoal = [4.0, 0.0, 0.0]\nmap = \"m.yaml\"\n";
    let path = d.join("s.toml");
    std::fs::write(&path, text).unwrap();
    let sc = Scenario::load(&path).unwrap();
    let field = sc.distance_field(&path).unwrap().unwrap();
    let mut planner = TebPlanner::new(sc.planner.clone()).unwrap();
    let req = Request {
        start: sc.start_pose(),
        goal: sc.goal_pose(),
        start_vel: (0.0, 0.0),
        obstacles: &[],
        kinematics: sc.vehicle.kinematics,
        footprint: sc.vehicle.footprint,
        initial_path: None,
        field: Some(&field),
        via_points: &[],
        deadline: None,
    };
    let mut p = planner.plan(&req);
    for _ in 0..4 {
        p = planner.plan(&req);
    }
    assert_eq!(p.status, Status::Ok, "{:?}", p.status);
    let c = dense_clearance_with(&p.band, &[], Some(&field), &navband::vehicle::Footprint::Point, 0.01);
    assert!(c >= 0.49, "wall clearance {c}");
    assert!(
        p.band.poses.iter().any(|q| q.y > 0.15),
        "the band moved away from the wall"
    );
    // A scenario whose map is missing names the field.
    std::fs::write(&path, text.replace("m.yaml", "nope.yaml")).unwrap();
    let sc = Scenario::load(&path).unwrap();
    let e = sc.distance_field(&path).unwrap_err().to_string();
    assert!(e.contains("`map`") && e.contains("nope.yaml"), "{e}");
}

#[test]
fn car_like_turning_radius_holds_and_steering_follows() {
    let sc = scenario("car-like.toml");
    let p = plan(&sc, 5);
    assert_eq!(p.status, Status::Ok, "{:?}", p.status);
    let b = &p.band;
    for k in 0..b.dts.len() {
        let (a, c) = (b.poses[k], b.poses[k + 1]);
        let dth = navband::geom::normalize_angle(c.theta - a.theta).abs();
        if dth > 1e-9 {
            let r = a.pos().dist(c.pos()) / dth;
            assert!(r >= 1.5 * 0.99, "interval {k}: radius {r}");
        }
    }
    let (v, w, steer) = p.command(sc.vehicle.kinematics);
    let steer = steer.expect("a car-like robot gets a steering angle");
    assert!((steer - (1.0 * w / v).atan()).abs() < 1e-12);
    assert!(steer.abs() <= (1.0f64 / 1.5).atan() * 1.01);
}

#[test]
fn footprints_keep_their_outline_clear() {
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-static.toml"))
        .unwrap();
    for fp in [
        "footprint = { type = \"circular\", radius = 0.25 }",
        "footprint = { type = \"two_circles\", front_offset = 0.2, front_radius = 0.2, rear_offset = 0.2, rear_radius = 0.2 }",
        "footprint = { type = \"line\", line_start = [-0.3, 0.0], line_end = [0.3, 0.0] }",
        "footprint = { type = \"polygon\", vertices = [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]] }",
    ] {
        let text = format!("{base}\n[vehicle]\n{fp}\n");
        let sc = Scenario::parse(Path::new("fp.toml"), &text).unwrap();
        let p = plan(&sc, 5);
        assert_eq!(p.status, Status::Ok, "{fp}: {:?}", p.status);
        let c = dense_clearance_with(&p.band, &sc.frozen_obstacles(), None, &sc.vehicle.footprint, 0.01);
        assert!(c >= 0.99 * sc.planner.obstacles.min_obstacle_dist, "{fp}: clearance {c}");
    }
    let bad = format!("{base}\n[vehicle]\nfootprint = {{ type = \"polygon\", vertices = [[0.3, 0.2], [0.1, 0.1]] }}\n");
    let e = Scenario::parse(Path::new("fp.toml"), &bad).unwrap_err().to_string();
    assert!(e.contains("vehicle.footprint"), "{e}");
}

#[test]
fn via_points_pull_the_band() {
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-static.toml"))
        .unwrap();
    let text = base.replace(
        "goal = [4.0, 0.0, 0.0]",
        "goal = [4.0, 0.0, 0.0]\nvia_points = [[2.0, -0.5]]\n[planner]\nweight_viapoint = 100.0",
    );
    let sc = Scenario::parse(Path::new("via.toml"), &text).unwrap();
    let with = plan(&sc, 5);
    let without = plan(&scenario("paper-static.toml"), 5);
    let near = |p: &navband::teb::Plan| {
        p.band
            .poses
            .iter()
            .map(|q| q.pos().dist(navband::geom::Vec2::new(2.0, -0.5)))
            .fold(f64::INFINITY, f64::min)
    };
    assert_eq!(with.status, Status::Ok, "{:?}", with.status);
    assert!(
        near(&with) < 0.3 && near(&with) < 0.5 * near(&without),
        "{} vs {}",
        near(&with),
        near(&without)
    );
}
