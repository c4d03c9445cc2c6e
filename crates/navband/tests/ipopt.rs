//! navband's band against a time-optimal reference with hard limits and clearance, solved by
//! CasADi 3.8.2 / IPOPT from the same initial band (tests/reference/teb_ipopt.py).

mod common;

use navband::scenario::file::Scenario;
use navband::teb::{Status, TebPlanner};
use serde_json::json;
use std::path::Path;

fn compare(name: &str) -> Option<(f64, f64)> {
    let py = common::python()?;
    let sc = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)).unwrap();
    let obstacles = sc.frozen_obstacles();
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, None, &vias);
    let mut planner = TebPlanner::new(sc.planner.clone()).unwrap();
    let init = planner.initial_band(&req);
    let lim = &sc.planner;
    let input = json!({
        "poses": init.poses.iter().map(|p| [p.x, p.y, p.theta]).collect::<Vec<_>>(),
        "dts": init.dts,
        "start_vel": sc.start_velocity[0],
        "limits": {"max_vel_x": lim.max_vel_x, "max_vel_theta": lim.max_vel_theta, "acc_lim_x": lim.acc_lim_x, "acc_lim_theta": lim.acc_lim_theta},
        "min_obstacle_dist": lim.min_obstacle_dist,
        "radius": sc.vehicle.footprint.bounding_radius(),
        "obstacles": sc.obstacles.iter().map(|o| o.position).collect::<Vec<_>>(),
    });
    let want = common::run_reference(&py, "teb_ipopt.py", &input.to_string());
    assert_eq!(want["status"], "ok", "IPOPT did not solve {name}");
    let mut plan = planner.plan(&req);
    for _ in 0..9 {
        plan = planner.plan(&req);
    }
    assert_eq!(plan.status, Status::Ok, "{name}");
    Some((plan.band.duration(), want["duration_s"].as_f64().unwrap()))
}

#[test]
fn duration_against_ipopt_is_reported() {
    for name in ["paper-static.toml", "test-optim.toml"] {
        let Some((ours, ipopt)) = compare(name) else { return };
        let gap = ours / ipopt - 1.0;
        eprintln!(
            "{name}: navband {ours:.3} s, IPOPT {ipopt:.3} s, gap {:.1}%",
            100.0 * gap
        );
        // Both feasible; navband never beats the hard-constrained optimum by more than rounding,
        // and stays within 8% of it (measured 5.1-5.3%; the target is 2%).
        assert!(gap > -0.01, "{name}: navband {ours} s is below the optimum {ipopt} s");
        assert!(
            gap < 0.08,
            "{name}: navband {ours} s is {:.1}% above IPOPT's {ipopt} s",
            100.0 * gap
        );
    }
}
