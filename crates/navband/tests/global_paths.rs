//! The potential-field planner on the shared ROS maps with seeded random queries: the gradient
//! path never enters a lethal or inscribed cell, ends at the goal, and exists wherever the exact
//! octile search finds a path; defined outcomes for blocked and unreachable goals.

mod common;

use navband::geom::{Pose2, Vec2};
use navband::global::queries::random_queries;
use navband::global::{GlobalPlanner, GlobalPlannerParams, PlanError, Traceback};
use navband::map::{cost, load_ros_map, Costmap, CostmapParams};

fn check_map(name: &str, n: usize, seed: u64) {
    let Some(dir) = common::shared_data("maps") else { return };
    let (grid, _) = load_ros_map(&dir.join(format!("{name}.yaml"))).unwrap();
    let cm = Costmap::from_occupancy(&grid, &CostmapParams::default());
    let mut octile = GlobalPlanner::new(GlobalPlannerParams::default()).unwrap();
    let mut checked = 0;
    for use_dijkstra in [false, true] {
        let mut planner = GlobalPlanner::new(GlobalPlannerParams {
            use_dijkstra,
            ..Default::default()
        })
        .unwrap();
        for (s, g) in random_queries(&cm, n, cost::INSCRIBED, seed) {
            let exact = octile.plan_octile(&cm, s, g);
            let plan = planner.plan(&cm, s, g);
            match (&exact, &plan) {
                (Ok(e), Ok(p)) => {
                    checked += 1;
                    let last = p.poses.last().unwrap().pos();
                    assert!(last.dist(g.pos()) < 1e-9, "{name}: path ends at {last:?}, goal {g:?}");
                    assert!(p.poses[0].pos().dist(s.pos()) < 1e-9);
                    for pose in &p.poses[1..] {
                        let (x, y) = cm.info.world_to_cell(pose.pos()).expect("path stays on the map");
                        let c = cm.get(x, y);
                        assert!(
                            c != cost::INSCRIBED && c != cost::LETHAL,
                            "{name}: path enters cell ({x},{y}) of cost {c}"
                        );
                    }
                    // An any-angle path is at most 8.24% shorter than the 8-connected optimum
                    // (octile / Euclidean <= 1.0824), less a cell for the continuous endpoints.
                    let res = cm.info.resolution;
                    assert!(
                        p.length_m >= e.length_m / 1.0824 - 2.0 * res,
                        "{name}: {} vs {}",
                        p.length_m,
                        e.length_m
                    );
                }
                (Err(_), Err(_)) => {}
                (a, b) => panic!(
                    "{name} {s:?} -> {g:?}: octile {:?}, potential planner {:?}",
                    a.as_ref().err(),
                    b.as_ref().err()
                ),
            }
        }
    }
    assert!(checked >= n / 10, "{name}: only {checked} connected queries");
}

#[test]
fn tb3_sandbox_random_queries() {
    // Seed 42 holds the queries that once looped in a narrow passage (see traceback.rs).
    check_map("tb3_sandbox", 3000, 42);
}

#[test]
fn depot_random_queries() {
    check_map("depot", 150, 7);
}

#[test]
fn willow_random_queries() {
    check_map("willow-2010-02-18-0.10", 150, 7);
}

fn corridor() -> Costmap {
    // 40 x 20 cells of 0.1 m; a wall at x = 2.0 m with a gap at the top, and a closed box.
    let occ = navband::map::OccupancyGrid {
        info: navband::map::GridInfo {
            width: 40,
            height: 20,
            resolution: 0.1,
            origin: Vec2::new(0.0, 0.0),
            origin_yaw: 0.0,
        },
        data: (0..800)
            .map(|i| {
                let (x, y) = (i % 40, i / 40);
                let wall = x == 20 && y < 15;
                let bx =
                    (30..=36).contains(&x) && (3..=9).contains(&y) && !((31..=35).contains(&x) && (4..=8).contains(&y));
                if wall || bx {
                    100
                } else {
                    0
                }
            })
            .collect(),
    };
    let p = CostmapParams {
        robot_radius: 0.1,
        inflation_radius: 0.2,
        ..Default::default()
    };
    Costmap::from_occupancy(&occ, &p)
}

#[test]
fn defined_outcomes_for_bad_requests() {
    let cm = corridor();
    let mut planner = GlobalPlanner::new(GlobalPlannerParams::default()).unwrap();
    let start = Pose2::new(0.5, 0.5, 0.0);
    let ok = planner.plan(&cm, start, Pose2::new(2.8, 0.5, 0.0)).unwrap();
    // Around the wall's top end (gap above y = 1.5 m, inflated by 0.2 m): at least 3.37 m.
    assert!(ok.length_m > 3.3, "the path goes over the wall's gap: {}", ok.length_m);
    let e = planner.plan(&cm, start, Pose2::new(2.05, 0.5, 0.0)).unwrap_err();
    assert_eq!(e.status(), "goal_blocked");
    let e = planner.plan(&cm, Pose2::new(2.05, 0.5, 0.0), start).unwrap_err();
    assert_eq!(e.status(), "start_blocked");
    // A free start on the outlined border says so rather than reporting its cost as the reason.
    let e = planner.plan(&cm, Pose2::new(0.05, 0.5, 0.0), start).unwrap_err();
    assert!(matches!(e, PlanError::StartOnBorder(0, 5)), "{e}");
    assert!(e.to_string().contains("border"), "{e}");
    let e = planner.plan(&cm, start, Pose2::new(3.35, 0.65, 0.0)).unwrap_err();
    assert!(matches!(e, PlanError::NoPath { .. }), "{e}");
    let e = planner.plan(&cm, Pose2::new(-1.0, 0.5, 0.0), start).unwrap_err();
    assert!(e.is_bad_input() && e.status() == "start_outside");
    // With a tolerance the blocked goal resolves to the nearest free cell, and the boxed-in goal
    // to the nearest reachable cell outside the box.
    let mut tol = GlobalPlanner::new(GlobalPlannerParams {
        default_tolerance: 0.5,
        ..Default::default()
    })
    .unwrap();
    let p = tol.plan(&cm, start, Pose2::new(2.05, 0.5, 0.0)).unwrap();
    assert!(p.goal.pos().dist(Vec2::new(2.05, 0.5)) <= 0.5);
    let p = tol.plan(&cm, start, Pose2::new(3.35, 0.65, 0.0)).unwrap();
    let (x, y) = cm.info.world_to_cell(p.goal.pos()).unwrap();
    assert!(
        !(30..=36).contains(&x) || !(3..=9).contains(&y),
        "goal inside the box: ({x},{y})"
    );
    // Grid and gradient tracebacks of the same potential both reach the goal; the grid path
    // turns more.
    let g = planner
        .plan_with(&cm, start, Pose2::new(2.8, 0.5, 0.0), Traceback::Grid)
        .unwrap();
    let smooth = |pts: &[Vec2]| navband::global::path::smoothness(pts, 0.1).total_turn_rad;
    let (a, b) = (smooth(&ok.points()), smooth(&g.points()));
    eprintln!(
        "{a} {b} {:?}",
        ok.points().iter().map(|p| (p.x * 10.0, p.y * 10.0)).collect::<Vec<_>>()
    );
    assert!(a < b, "{a} vs {b}");
}

#[test]
fn buffers_are_reused_and_results_repeat() {
    let cm = corridor();
    let mut planner = GlobalPlanner::new(GlobalPlannerParams::default()).unwrap();
    let (s, g) = (Pose2::new(0.5, 0.5, 0.0), Pose2::new(2.8, 0.5, 0.0));
    let a = planner.plan(&cm, s, g).unwrap();
    let _ = planner.plan(&cm, g, s).unwrap();
    let b = planner.plan(&cm, s, g).unwrap();
    assert_eq!(a, b);
}
