//! The bridge's unit tests: staleness, frames, rejections and the commands it publishes.

use super::*;

fn free_map() -> msg::OccupancyGrid {
    let mut m = msg::OccupancyGrid::default();
    m.header.frame_id = "map".into();
    m.info.width = 200;
    m.info.height = 100;
    m.info.resolution = 0.05;
    m.info.origin.position = msg::Point {
        x: -5.0,
        y: -2.5,
        z: 0.0,
    };
    m.data = vec![0; 200 * 100];
    m
}

fn odom_at(x: f64, y: f64) -> msg::Odometry {
    let mut o = msg::Odometry::default();
    o.header.frame_id = "odom".into();
    o.pose.pose.position = msg::Point { x, y, z: 0.0 };
    o
}

fn goal(x: f64, y: f64) -> msg::PoseStamped {
    let mut g = msg::PoseStamped::default();
    g.header.frame_id = "map".into();
    g.pose.position = msg::Point { x, y, z: 0.0 };
    g
}

fn bridge() -> Bridge {
    let mut cfg = Config::default();
    cfg.node.obstacle_source = ObstacleSource::None;
    Bridge::new(cfg).unwrap()
}

#[test]
fn holds_still_until_map_odometry_and_goal_then_drives() {
    let mut b = bridge();
    assert_eq!(b.control(0.0).status.unwrap().state, State::WaitingForMap);
    b.on_map(&free_map(), 0.0);
    assert_eq!(b.control(0.0).status.unwrap().state, State::WaitingForOdometry);
    b.on_odom(&odom_at(-3.0, 0.0), 0.0);
    let s = b.control(0.0).status.unwrap();
    assert!(
        matches!(s.mode, Some(Mode::SafeStop(navband::nav::StopReason::NoGoal))),
        "{s:?}"
    );
    b.on_goal(&goal(3.0, 0.0), 0.0);
    let mut moved = false;
    for k in 1..5 {
        b.on_odom(&odom_at(-3.0, 0.0), k as f64 * 0.1);
        let out = b.control(k as f64 * 0.1);
        moved |= out.cmd.0 > 0.0;
        if k == 1 {
            assert!(out.plan.is_some() && out.local_plan.is_some() && out.candidates.is_some());
        }
    }
    assert!(moved);
}

#[test]
fn a_speed_limit_caps_the_commands_holds_across_a_new_map_and_bad_ones_are_refused() {
    let mut b = bridge();
    let limit = |percentage: bool, speed_limit: f64| msg::SpeedLimit {
        percentage,
        speed_limit,
        ..msg::SpeedLimit::default()
    };
    // Given before the map: held until the navigator exists.
    b.on_speed_limit(&limit(true, 20.0), 0.0);
    b.on_map(&free_map(), 0.0);
    b.on_goal(&goal(3.0, 0.0), 0.0);
    let cap = b.config().teb.robot.max_vel_x * 20.0 / 100.0;
    let drive = |b: &mut Bridge, from: usize| {
        let mut top = 0.0f64;
        for k in from..from + 10 {
            b.on_odom(&odom_at(-3.0, 0.0), k as f64 * 0.1);
            top = top.max(b.control(k as f64 * 0.1).cmd.0);
        }
        top
    };
    let top = drive(&mut b, 1);
    assert!(top > 0.0 && top <= cap + 1e-9, "{top} against {cap}");
    assert_eq!(b.control(1.1).status.unwrap().speed_limit_mps, Some(cap));
    // A new map makes a new navigator: the limit holds.
    let mut other = free_map();
    other.data[0] = 100;
    b.on_map(&other, 1.2);
    assert_eq!(b.nav.as_ref().map(|n| n.stats().cycles), Some(0));
    b.on_goal(&goal(3.0, 0.0), 1.2);
    let top = drive(&mut b, 13);
    assert!(top > 0.0 && top <= cap + 1e-9, "{top} against {cap}");
    for (pct, v) in [(true, 150.0), (true, -5.0), (false, f64::NAN), (false, 1e-5)] {
        b.on_speed_limit(&limit(pct, v), 3.0);
        let r = b.control(3.0).status.unwrap().last_rejection.unwrap();
        assert!(r.topic == "/speed_limit" && r.reason.contains("speed_limit"), "{r:?}");
    }
    assert_eq!(b.control(3.0).status.unwrap().speed_limit_mps, Some(cap));
    // 0 lifts it (Nav2's no-limit), and an absolute limit is taken as m/s.
    b.on_speed_limit(&limit(false, 0.0), 3.0);
    assert_eq!(b.control(3.0).status.unwrap().speed_limit_mps, None);
    b.on_speed_limit(&limit(false, 0.05), 3.0);
    assert_eq!(b.control(3.0).status.unwrap().speed_limit_mps, Some(0.05));
}

#[test]
fn stale_odometry_stops_the_robot() {
    let mut b = bridge();
    b.on_map(&free_map(), 0.0);
    b.on_goal(&goal(3.0, 0.0), 0.0);
    b.on_odom(&odom_at(-3.0, 0.0), 0.0);
    let out = b.control(2.0);
    assert_eq!(out.cmd, (0.0, 0.0));
    assert!(matches!(out.status.unwrap().state, State::StaleOdometry { .. }));
}

#[test]
fn goals_off_the_map_and_unknown_frames_are_refused_with_a_reason() {
    let mut b = bridge();
    b.on_map(&free_map(), 0.0);
    b.on_goal(&goal(30.0, 0.0), 1.0);
    let s = b.control(1.0).status.unwrap();
    assert!(s.goal.is_none());
    let r = s.last_rejection.unwrap();
    assert!(r.topic == "/goal_pose" && r.reason.contains("outside the map"), "{r:?}");
    let mut g = goal(1.0, 0.0);
    g.header.frame_id = "camera".into();
    b.on_goal(&g, 2.0);
    let r = b.control(2.0).status.unwrap().last_rejection.unwrap();
    assert!(r.reason.contains("camera"), "{r:?}");
}

#[test]
fn obstacles_source_waits_for_and_times_out_obstacles() {
    let mut b = Bridge::new(Config::default()).unwrap();
    b.on_map(&free_map(), 0.0);
    b.on_odom(&odom_at(-3.0, 0.0), 0.0);
    b.on_goal(&goal(3.0, 0.0), 0.0);
    assert_eq!(b.control(0.0).status.unwrap().state, State::WaitingForObstacles);
    b.on_obstacles(&msg::ObstacleArrayMsg::default(), 0.0);
    b.on_odom(&odom_at(-3.0, 0.0), 1.4);
    let s = b.control(1.5).status.unwrap();
    assert!(matches!(s.state, State::StaleObstacles { .. }), "{s:?}");
}

#[test]
fn a_local_costmap_source_tracks_a_moving_blob() {
    let mut cfg = Config::default();
    cfg.node.obstacle_source = ObstacleSource::Costmap;
    let mut b = Bridge::new(cfg).unwrap();
    b.on_map(&free_map(), 0.0);
    let mut seen = Vec::new();
    for k in 0..25 {
        let t = 0.1 * k as f64;
        // A 3 x 3 cell blob at 0.05 m moving +x at 0.5 m/s, from x = -1 m.
        let mut cm = free_map();
        let cx = 80 + (k as f64 * 0.05 / 0.05) as usize;
        for y in 49..52 {
            for x in cx - 1..=cx + 1 {
                cm.data[y * 200 + x] = 100;
            }
        }
        b.on_costmap(&cm, t);
        seen = b.obstacles_now(t).unwrap();
    }
    let moving: Vec<_> = seen.iter().filter(|o| o.motion.is_some()).collect();
    assert_eq!(moving.len(), 1, "{seen:?}");
    let v = moving[0].at(1.0) - moving[0].at(0.0);
    assert!((v.x - 0.5).abs() < 0.15 && v.y.abs() < 0.1, "{v:?}");
}

#[test]
fn the_same_map_again_keeps_the_navigator() {
    let mut b = bridge();
    b.on_map(&free_map(), 0.0);
    b.on_odom(&odom_at(-3.0, 0.0), 0.0);
    b.on_goal(&goal(3.0, 0.0), 0.0);
    b.on_odom(&odom_at(-3.0, 0.0), 0.1);
    b.control(0.1);
    let cycles = b.nav.as_ref().map(|n| n.stats().cycles);
    b.on_map(&free_map(), 0.2);
    assert_eq!(b.nav.as_ref().map(|n| n.stats().cycles), cycles);
    let mut other = free_map();
    other.data[0] = 100;
    b.on_map(&other, 0.3);
    assert_eq!(b.nav.as_ref().map(|n| n.stats().cycles), Some(0));
    assert!(b.goal.is_some(), "the goal is kept on the new map");
}

#[test]
fn unicycle_integrates_arcs() {
    let q = unicycle(Pose2::new(0.0, 0.0, 0.0), 1.0, std::f64::consts::FRAC_PI_2, 1.0);
    let r = 2.0 / std::f64::consts::PI;
    assert!((q.x - r).abs() < 1e-9 && (q.y - r).abs() < 1e-9);
}
