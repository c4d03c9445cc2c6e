//! navband's band against a time-optimal reference with hard limits and clearance, solved by
//! CasADi 3.8.2 / IPOPT from the same initial band (tests/reference/teb_ipopt.py).

mod common;

use navband::scenario::file::Scenario;
use navband::teb::{Status, TebPlanner};
use serde_json::json;
use std::path::Path;

/// (navband's duration, IPOPT's with intervals up to 2 s if it converged, IPOPT's with intervals
/// up to dt_ref + dt_hysteresis) (s).
fn compare(name: &str) -> Option<(f64, Option<f64>, f64)> {
    let py = common::python()?;
    let sc = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)).unwrap();
    let obstacles = sc.frozen_obstacles();
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, None, &vias);
    let mut planner = TebPlanner::new(sc.planner.clone()).unwrap();
    let init = planner.initial_band(&req);
    let lim = &sc.planner;
    let input = |max_dt: f64| {
        json!({
            "poses": init.poses.iter().map(|p| [p.x, p.y, p.theta]).collect::<Vec<_>>(),
            "dts": init.dts,
            "start_vel": sc.start_velocity[0],
            "limits": {"max_vel_x": lim.robot.max_vel_x, "max_vel_theta": lim.robot.max_vel_theta, "acc_lim_x": lim.robot.acc_lim_x, "acc_lim_theta": lim.robot.acc_lim_theta},
            "min_obstacle_dist": lim.obstacles.min_obstacle_dist,
            "radius": sc.vehicle.footprint.bounding_radius(),
            "obstacles": sc.obstacles.iter().map(|o| o.position).collect::<Vec<_>>(),
            "max_dt": max_dt,
        })
        .to_string()
    };
    let loose = common::run_reference(&py, "teb_ipopt.py", &input(2.0));
    let loose = (loose["status"] == "ok").then(|| loose["duration_s"].as_f64().unwrap());
    let banded = common::run_reference(
        &py,
        "teb_ipopt.py",
        &input(lim.trajectory.dt_ref + lim.trajectory.dt_hysteresis),
    );
    assert_eq!(banded["status"], "ok", "IPOPT did not solve {name}");
    let mut plan = planner.plan(&req);
    for _ in 0..9 {
        plan = planner.plan(&req);
    }
    assert_eq!(plan.status, Status::Ok, "{name}");
    Some((plan.band.duration(), loose, banded["duration_s"].as_f64().unwrap()))
}

#[test]
fn duration_against_ipopt_is_reported() {
    for name in ["paper-static.toml", "test-optim.toml"] {
        let Some((ours, loose, ipopt)) = compare(name) else {
            return;
        };
        let gap = ours / ipopt - 1.0;
        let loose = loose.map_or("did not converge".to_string(), |l| {
            format!("{l:.3} s (gap {:.1}%)", 100.0 * (ours / l - 1.0))
        });
        eprintln!(
            "{name}: navband {ours:.3} s; IPOPT, intervals <= dt_ref + dt_hysteresis: {ipopt:.3} s, gap {:.1}%; intervals <= 2 s: {loose}",
            100.0 * gap
        );
        // Both feasible; navband never beats the optimum of its own problem by more than
        // rounding, and stays within 2% of it (measured 1.7-1.8%).
        assert!(gap > -0.01, "{name}: navband {ours} s is below the optimum {ipopt} s");
        assert!(
            gap < 0.02,
            "{name}: navband {ours} s is {:.1}% above IPOPT's {ipopt} s",
            100.0 * gap
        );
    }
}
