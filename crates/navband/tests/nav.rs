//! The navigator as a robot embeds it: typed modes and stop reasons, a goal inside a wall
//! refused by name, the goal check, cancelling; and on the real TurtleBot3 sandbox map a robot
//! whose band cannot fit between the pillars stops with `NoProgress` and the passage that blocks
//! it, while one configured to fit drives through to the goal.

mod common;

use navband::geom::Pose2;
use navband::map::{Costmap, CostmapParams};
use navband::nav::{Blockage, Mode, NavError, NavParams, Navigator, Odometry, StopReason};
use navband::obstacle::{ObstacleMotion, PredictedObstacle, Shape};
use navband::scenario::file::Scenario;
use navband::sim::{run, Outcome, RunStop};
use navband::teb::TebParams;
use navband::vehicle::{Footprint, Kinematics};
use std::path::{Path, PathBuf};

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)
}

fn navigator() -> Navigator {
    navigator_with(NavParams::default(), Kinematics::DiffDrive)
}

/// A navigator with teb's defaults, a 0.2 m circle and no map.
fn navigator_with(params: NavParams, kinematics: Kinematics) -> Navigator {
    Navigator::new(
        TebParams::default(),
        params,
        kinematics,
        Footprint::Circular { radius: 0.2 },
        None,
    )
    .unwrap()
}

#[test]
fn without_a_goal_it_stops_and_at_the_goal_it_reports_reached() {
    let mut nav = navigator();
    let odom = Odometry::default();
    let c = nav.update(0.0, &odom, &[]);
    assert_eq!(c.mode, Mode::SafeStop(StopReason::NoGoal));
    assert_eq!((c.v, c.omega), (0.0, 0.0));
    assert!(nav.plan_route(Pose2::default(), 0.0).is_err());
    nav.set_goal(Pose2::new(0.1, 0.0, 0.05)).unwrap();
    let c = nav.update(0.0, &odom, &[]);
    assert_eq!(c.mode, Mode::Reached);
    assert!(c.is_final());
}

#[test]
fn it_follows_a_band_past_a_moving_person_and_cancelling_stops_it() {
    let mut nav = navigator();
    nav.set_goal(Pose2::new(6.0, 0.0, 0.0)).unwrap();
    let person = PredictedObstacle::moving(
        Shape::Circle { radius: 0.25 },
        ObstacleMotion::ConstantVelocity {
            position: navband::geom::Vec2::new(3.0, -2.0),
            velocity: navband::geom::Vec2::new(0.0, 0.4),
        },
    );
    let odom = Odometry::default();
    let c = nav.update(0.0, &odom, std::slice::from_ref(&person));
    match c.mode {
        Mode::Follow { feasible, .. } => assert!(feasible, "{c:?}"),
        m => panic!("expected to follow a band, got {m:?}"),
    }
    assert!(c.v >= 0.0 && c.v <= 0.4 + 1e-9 && c.omega.abs() <= 0.3 + 1e-9, "{c:?}");
    let cycle = nav.last_cycle().unwrap();
    assert_eq!(cycle.followed, Some(cycle.plan.selected));
    assert_eq!(nav.stats().cycles, 1);
    nav.cancel();
    let c = nav.update(0.1, &odom, &[]);
    assert_eq!(c.mode, Mode::SafeStop(StopReason::Cancelled));
    assert!(c.is_final());
    assert_eq!(nav.stats().cycles, 1, "a cancelled goal plans nothing");
}

#[test]
fn a_goal_inside_a_wall_is_refused_by_name() {
    let grid = navband::scenario::parking::occupancy();
    let cm = Costmap::from_occupancy(&grid, &CostmapParams::default());
    let mut nav = Navigator::new(
        TebParams::default(),
        NavParams::default(),
        Kinematics::DiffDrive,
        Footprint::Point,
        Some(cm.clone()),
    )
    .unwrap();
    // A lethal cell of the parking lot.
    let info = cm.info;
    let k = (0..info.width * info.height)
        .find(|&k| cm.cost[k] == 254)
        .expect("a wall");
    let (x, y) = info.coords(k);
    let wall = info.cell_center(x, y);
    match nav.set_goal(Pose2::new(wall.x, wall.y, 0.0)) {
        Err(e @ NavError::GoalInWall { .. }) => assert!(e.to_string().starts_with("goal:"), "{e}"),
        r => panic!("a goal in a wall was taken: {r:?}"),
    }
    // Off the map: its own outcome, not "inside a wall".
    match nav.set_goal(Pose2::new(info.origin.x - 50.0, info.origin.y, 0.0)) {
        Err(e @ NavError::GoalOffMap { .. }) => assert!(e.to_string().contains("outside the map"), "{e}"),
        r => panic!("a goal off the map was taken: {r:?}"),
    }
    let bad = NavParams {
        deadline_ms: -1.0,
        ..NavParams::default()
    };
    let e = Navigator::new(TebParams::default(), bad, Kinematics::DiffDrive, Footprint::Point, None).unwrap_err();
    assert!(e.to_string().contains("deadline_ms"), "{e}");
}

/// The sandbox scenario, or None (skipped) without ../shared/data.
fn sandbox(name: &str) -> Option<(Scenario, Option<Costmap>)> {
    common::shared_data("maps/tb3_sandbox.yaml")?;
    let path = scenario_path(name);
    let sc = Scenario::load(&path).unwrap();
    let cm = sc.costmap(&path).unwrap();
    assert!(cm.is_some(), "{name} has a map");
    Some((sc, cm))
}

#[test]
fn the_turtlebot_sandbox_with_default_clearance_stops_with_no_progress_and_the_passage() {
    let Some((sc, cm)) = sandbox("tb3-sandbox.toml") else {
        return;
    };
    let log = run(&sc, cm.as_ref()).unwrap();
    let m = &log.metrics;
    eprintln!("tb3-sandbox: {} ({})", m.outcome, m.reason);
    assert_eq!(m.outcome, Outcome::SafeStop);
    assert!(!m.collision);
    let Some(RunStop::Navigator { at_s, reason }) = m.stop else {
        panic!("expected the navigator to stop: {:?}", m.stop)
    };
    assert!(at_s <= 15.0, "stopped at {at_s} s");
    let StopReason::NoProgress { reason, .. } = reason else {
        panic!("expected no progress: {reason:?}")
    };
    let Blockage::NarrowPassage { at, width_m, needed_m } = reason else {
        panic!("expected a narrow passage: {reason:?}")
    };
    // Pillars of ~0.35 m on a 1.1 m grid: the gaps are ~0.75 m; the band needs 2 x (0.5 + 0.12).
    assert!((needed_m - 1.24).abs() < 1e-9, "{needed_m}");
    assert!(width_m > 0.6 && width_m < 0.9, "width {width_m} at {at:?}");
    assert!(at[0].abs() < 2.0 && at[1].abs() < 2.0, "inside the pillar grid: {at:?}");
    // The stop is at rest and the log ends there.
    let last = log.steps.last().unwrap();
    assert!(
        last.state.v.abs() < 1e-6 && last.t <= 15.5,
        "{:?} at {}",
        last.state,
        last.t
    );
}

#[test]
fn the_turtlebot_sandbox_with_a_clearance_that_fits_reaches_the_goal() {
    let Some((sc, cm)) = sandbox("tb3-sandbox-fits.toml") else {
        return;
    };
    let log = run(&sc, cm.as_ref()).unwrap();
    let m = &log.metrics;
    eprintln!(
        "tb3-sandbox-fits: {} ({}), clearance {:.3} m, path {:.2} m",
        m.outcome, m.reason, m.min_clearance_m, m.path_length_m
    );
    assert_eq!(m.outcome, Outcome::Reached, "{}", m.reason);
    assert!(
        m.min_clearance_m >= 0.99 * sc.planner.obstacles.min_obstacle_dist,
        "{}",
        m.min_clearance_m
    );
    assert!(m.limit_violation <= 0.01, "{}", m.limit_violation);
}

#[test]
fn a_plant_that_cannot_follow_its_feasible_band_is_stopped_for_no_progress() {
    // A plant/model mismatch: the planner believes in 0.4 m/s, the plant's motors give 5 mm/s
    // (and barely turn). Every band is feasible, yet the robot goes nowhere: after the
    // no-progress window the navigator gives up instead of commanding for the whole minute.
    let text = "name = \"stalled\"\nstart = [0.0, 0.0, 0.0]\ngoal = [6.0, 0.0, 0.0]\n\
                [vehicle]\nfootprint = { type = \"circular\", radius = 0.2 }\n\
                plant_limits = { max_vel_x = 0.005, max_vel_x_backwards = 0.005, max_vel_theta = 0.01, \
                acc_lim_x = 0.5, acc_lim_theta = 0.5, max_steer = 1.57, max_steer_rate = 1.0 }\n";
    let sc = Scenario::parse(Path::new("stalled.toml"), text).unwrap();
    let m = run(&sc, None).unwrap().metrics;
    eprintln!("stalled: {} ({})", m.outcome, m.reason);
    assert_eq!(m.outcome, Outcome::SafeStop, "{}", m.reason);
    let Some(RunStop::Navigator { at_s, reason }) = m.stop else {
        panic!("expected the navigator to stop: {:?}", m.stop)
    };
    let window = NavParams::default().no_progress_window_s;
    assert!(at_s >= window && at_s <= window + 1.0, "stopped at {at_s} s");
    match reason {
        StopReason::NoProgress {
            reason: Blockage::Unknown,
            for_s,
            ..
        } => assert_eq!(for_s, window),
        r => panic!("expected no progress with nothing in the way: {r:?}"),
    }
    assert!(m.path_length_m < 0.1, "{}", m.path_length_m);
    // The driven motion is measured against the planner's limits, which the plant never reaches.
    assert_eq!(m.limit_violation, 0.0);
    // A plant_limits table with a bad value is refused by name.
    let bad = text.replace("max_vel_x = 0.005", "max_vel_x = -1.0");
    let e = Scenario::parse(Path::new("stalled.toml"), &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("vehicle.plant_limits"), "{e}");
}

#[test]
fn the_braking_guard_slows_a_robot_that_could_not_stop_short_of_a_person_ahead() {
    // A person 0.25 m ahead of a robot at 0.4 m/s, predicted to walk off at 1.5 m/s: the band
    // drives on, but if the prediction is wrong the robot cannot stop in time even braking now
    // (0.16 m from 0.4 m/s at acc_lim_x 0.5 m/s², against 0.15 m to the 0.1 m margin). The
    // guard stops it; without the guard it drives on.
    let person = PredictedObstacle::moving(
        Shape::Circle { radius: 0.25 },
        ObstacleMotion::ConstantVelocity {
            position: navband::geom::Vec2::new(0.7, 0.0),
            velocity: navband::geom::Vec2::new(1.5, 0.0),
        },
    );
    let odom = Odometry {
        pose: Pose2::new(0.0, 0.0, 0.0),
        v: 0.4,
        omega: 0.0,
    };
    let cycle = |guard: bool| {
        let mut tp = TebParams::default();
        tp.obstacles.min_obstacle_dist = 0.1;
        let np = NavParams {
            braking_guard: guard,
            ..NavParams::default()
        };
        let fp = Footprint::Circular { radius: 0.2 };
        let mut nav = Navigator::new(tp, np, Kinematics::DiffDrive, fp, None).unwrap();
        nav.set_goal(Pose2::new(6.0, 0.0, 0.0)).unwrap();
        let c = nav.update(0.0, &odom, std::slice::from_ref(&person));
        (c, nav.stats().braking_guard_cycles)
    };
    let (free, n_free) = cycle(false);
    let (guarded, n_guarded) = cycle(true);
    assert!(matches!(free.mode, Mode::Follow { .. }), "{free:?}");
    assert_eq!(free.mode, guarded.mode, "the guard changes the speed, not the choice");
    assert!(free.v > 0.0 && n_free == 0, "{free:?}");
    assert!(
        guarded.v == 0.0 && guarded.omega == 0.0 && n_guarded == 1,
        "{guarded:?}"
    );
}

#[test]
fn a_speed_limit_caps_the_band_slows_a_faster_robot_gradually_and_can_be_lifted() {
    let mut nav = navigator();
    let configured = nav.planner_params().robot.max_vel_x;
    nav.set_goal(Pose2::new(6.0, 0.0, 0.0)).unwrap();
    for bad in [f64::NAN, f64::INFINITY, 0.0, -1.0, 1e-4] {
        assert!(
            matches!(nav.set_speed_limit(Some(bad)), Err(NavError::Params(_))),
            "{bad}"
        );
    }
    let band_speed = |nav: &Navigator| {
        let c = nav.last_cycle().unwrap();
        c.plan.candidates[c.followed.unwrap()].plan.figures.max_speed_mps
    };
    let odom = Odometry::default();
    nav.update(0.0, &odom, &[]);
    assert!(band_speed(&nav) > 0.3, "unlimited: {}", band_speed(&nav));
    nav.set_speed_limit(Some(0.15)).unwrap();
    let c = nav.update(0.1, &odom, &[]);
    assert_eq!(nav.planner_params().robot.max_vel_x, 0.15);
    assert!(c.v <= 0.15 + 1e-9, "{c:?}");
    assert!(band_speed(&nav) <= 0.15 * 1.01, "limited: {}", band_speed(&nav));
    // A robot at 0.4 m/s is slowed at acc_lim_x: this cycle's cap is 0.4 - acc_lim_x · dt_ref.
    let fast = Odometry {
        v: 0.4,
        ..Odometry::default()
    };
    nav.update(0.2, &fast, &[]);
    let p = nav.planner_params();
    let want = 0.4 - p.robot.acc_lim_x * p.trajectory.dt_ref;
    assert!(
        (p.robot.max_vel_x - want.max(0.15)).abs() < 1e-12,
        "{}",
        p.robot.max_vel_x
    );
    nav.set_speed_limit(None).unwrap();
    nav.update(0.3, &odom, &[]);
    assert_eq!(nav.planner_params().robot.max_vel_x, configured);
    assert!(band_speed(&nav) > 0.3, "lifted: {}", band_speed(&nav));
}

/// Largest distance (m) of the followed band's poses from the polyline `route`.
fn band_offset(nav: &Navigator, route: &[navband::geom::Vec2]) -> f64 {
    let c = nav.last_cycle().unwrap();
    let band = &c.plan.candidates[c.followed.unwrap()].plan.band;
    band.poses
        .iter()
        .map(|q| {
            route
                .windows(2)
                .map(|w| {
                    let (a, b, p) = (w[0], w[1], q.pos());
                    let ab = b - a;
                    let t = ((p - a).dot(ab) / ab.dot(ab)).clamp(0.0, 1.0);
                    p.dist(a + ab * t)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn via_points_along_the_route_keep_the_band_from_cutting_its_corner() {
    use navband::geom::Vec2;
    let route = vec![Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0), Vec2::new(4.0, 4.0)];
    let offset = |sep: f64, w: f64| {
        let mut p = TebParams::default();
        p.trajectory.global_plan_viapoint_sep = sep;
        p.optim.weight_viapoint = w;
        let mut nav = Navigator::new(
            p,
            NavParams::default(),
            Kinematics::DiffDrive,
            Footprint::Circular { radius: 0.2 },
            None,
        )
        .unwrap();
        nav.set_goal(Pose2::new(4.0, 4.0, std::f64::consts::FRAC_PI_2)).unwrap();
        nav.set_route(route.clone(), 0.0);
        let odom = Odometry::default();
        for k in 0..5 {
            nav.update(0.1 * k as f64, &odom, &[]);
        }
        band_offset(&nav, &route)
    };
    // teb's default weight_viapoint (1) barely pulls against the time-optimal term here; a
    // strong one holds the band to the route.
    let (free, held) = (offset(-0.1, 50.0), offset(0.5, 50.0));
    eprintln!("band offset from the route: without via-points {free:.3} m, every 0.5 m {held:.3} m");
    assert!(free > 0.15, "the time-optimal band cuts the corner: {free}");
    assert!(
        held < 0.5 * free,
        "via-points hold it to the route: {held} against {free}"
    );
}

/// Drives `nav` from `odom` at 10 Hz with a plant that does what it is told, up to `cycles`;
/// the modes commanded and the odometry at the end.
fn drive(nav: &mut Navigator, mut odom: Odometry, cycles: usize) -> (Vec<Mode>, Odometry) {
    let mut modes = Vec::new();
    for i in 0..cycles {
        let c = nav.update(i as f64 * 0.1, &odom, &[]);
        modes.push(c.mode);
        if c.is_final() {
            break;
        }
        let p = &mut odom.pose;
        p.x += c.v * p.theta.cos() * 0.1;
        p.y += c.v * p.theta.sin() * 0.1;
        p.theta += c.omega * 0.1;
        (odom.v, odom.omega) = (c.v, c.omega);
    }
    (modes, odom)
}

#[test]
fn at_its_goal_position_a_diff_drive_robot_turns_on_the_spot_to_the_heading() {
    let mut nav = navigator();
    // 0.1 m from the goal (xy_goal_tolerance 0.2 m), 1.5 rad off its heading, still moving.
    nav.set_goal(Pose2::new(0.1, 0.0, 1.5)).unwrap();
    let odom = Odometry {
        pose: Pose2::new(0.0, 0.0, 0.0),
        v: 0.05,
        omega: 0.0,
    };
    let (modes, end) = drive(&mut nav, odom, 100);
    assert_eq!(modes.last(), Some(&Mode::Reached), "{modes:?}");
    assert!(modes.iter().filter(|m| **m == Mode::Align).count() >= 10, "{modes:?}");
    // About 1.5 rad at up to max_vel_theta 0.3 rad/s: 5-6 s, then reached.
    assert!(modes.len() <= 70, "{}", modes.len());
    assert!(
        end.pose.pos().dist(Pose2::new(0.0, 0.0, 0.0).pos()) < 0.01,
        "braked, not driven: {end:?}"
    );
    assert!((end.pose.theta - 1.5).abs() <= TebParams::default().goal_tolerance.yaw_goal_tolerance);

    // Switched off, or for a car that cannot turn on the spot, the band does the arriving.
    let off_params = NavParams {
        rotate_to_goal: false,
        ..NavParams::default()
    };
    let mut off = navigator_with(off_params, Kinematics::DiffDrive);
    off.set_goal(Pose2::new(0.1, 0.0, 1.5)).unwrap();
    let (modes, _) = drive(&mut off, odom, 20);
    assert!(!modes.contains(&Mode::Align), "{modes:?}");
    let car = Kinematics::CarLike {
        min_turning_radius: 1.0,
        wheelbase: 0.5,
    };
    let mut car_nav = navigator_with(NavParams::default(), car);
    car_nav.set_goal(Pose2::new(0.1, 0.0, 1.5)).unwrap();
    let (modes, _) = drive(&mut car_nav, odom, 20);
    assert!(!modes.contains(&Mode::Align), "{modes:?}");
}

#[test]
fn a_latched_goal_position_stays_reached_while_the_robot_turns() {
    let latched = |latch: bool| {
        let params = NavParams {
            latch_xy_goal_tolerance: latch,
            ..NavParams::default()
        };
        let mut nav = navigator_with(params, Kinematics::DiffDrive);
        nav.set_goal(Pose2::new(0.0, 0.0, 1.0)).unwrap();
        // Within the 0.2 m tolerance, off the heading: the position is reached (and latched).
        let inside = Odometry {
            pose: Pose2::new(0.15, 0.0, 0.0),
            ..Odometry::default()
        };
        assert_eq!(nav.update(0.0, &inside, &[]).mode, Mode::Align);
        // Drifted 0.25 m out while turning, now at the heading.
        let drifted = Odometry {
            pose: Pose2::new(0.25, 0.0, 1.0),
            ..Odometry::default()
        };
        let reached = nav.goal_reached(&drifted);
        // Far out (beyond twice the tolerance) the latch lets go.
        let far = Odometry {
            pose: Pose2::new(0.5, 0.0, 1.0),
            ..Odometry::default()
        };
        nav.update(0.1, &far, &[]);
        (reached, nav.goal_reached(&drifted))
    };
    assert_eq!(latched(true), (true, false));
    assert_eq!(latched(false), (false, false));
}
