//! CommonRoad: the reader on every shared scenario (what commonroad-io 2024.3 reads from the same
//! files), the solution writer and the KS model judged by the official checker
//! (commonroad-drivability-checker 2025.4.0 in the CI venv `.venv-commonroad`): the reference solutions accepted
//! (the harness can say yes), navband's closed-loop solutions of the six scenarios it solves
//! by default, and of ZAM_Tjunction with via-points along the lane route, accepted and, where a reference solution exists, costing no more than it under the
//! scenario's cost function, and one of them with a state moved rejected (the harness can say no).

use navband::scenario::commonroad::{self, vehicle, Role};
use navband::sim::commonroad::{solve, CrOptions, CrPrediction};
use std::path::Path;

mod common;

fn check(py: &Path, scenario: &Path, solution: &Path) -> serde_json::Value {
    let req = serde_json::json!({"scenario": scenario, "solution": solution});
    common::run_reference(py, "commonroad_check.py", &req.to_string())
}

#[test]
fn every_shared_scenario_reads_as_commonroad_io_reads_it() {
    let Some(dir) = common::shared_data("commonroad") else {
        return;
    };
    // (file, dynamic, static, planning problems, lanelets), as commonroad-io 2024.3 counts them.
    for (f, dynamic, fixed, problems, lanelets) in [
        ("DEU_A9-3_1_T-1", 9, 0, 1, 32),
        ("DEU_Test-1_1_T-1", 1, 1, 1, 4),
        ("FRA_Anglet-1_1_T-1", 8, 0, 1, 20),
        ("USA_US101-3_3_T-1", 12, 0, 1, 12),
        ("ZAM_Loading_Bay-1_1_T", 0, 67, 12, 3),
        ("ZAM_Over-1_1", 0, 1, 1, 2),
        ("ZAM_Tjunction-1_18_T-1", 5, 0, 1, 12),
        ("ZAM_Tutorial-1_2_T-1", 2, 1, 1, 3),
    ] {
        let sc = commonroad::read(&dir.join(format!("{f}.xml"))).unwrap();
        let n = |r| sc.obstacles.iter().filter(|o| o.role == r).count();
        assert_eq!(
            (n(Role::Dynamic), n(Role::Static), sc.problems.len(), sc.lanelets.len()),
            (dynamic, fixed, problems, lanelets),
            "{f}"
        );
    }
    let a9 = commonroad::read(&dir.join("DEU_A9-3_1_T-1.xml")).unwrap();
    assert_eq!(a9.dt, 0.2);
    // Uncertain positions (2018b rectangles) are read as their centre and half their extent.
    assert!(a9.obstacles[0].states[1].position_spread > 0.0);
    // The occupancy of an uncertain state is the rectangle commonroad-io encloses it in: car
    // 3582 at step 10 (uncertain position and orientation), as commonroad-io 2024.3's
    // occupancy_at_time(10) gives it — 4.151145 x 2.692248 m about (372.068465, -5866.674175).
    let car = a9.obstacles.iter().find(|o| o.id == 3582).unwrap();
    let occ = car.occupancy(car.state_at(10).unwrap());
    let (l, w) = (occ[0].dist(occ[1]), occ[1].dist(occ[2]));
    let c = occ.iter().fold(navband::geom::Vec2::default(), |a, &v| a + v) * 0.25;
    assert!((l - 4.151145).abs() < 1e-5 && (w - 2.692248).abs() < 1e-5, "{l} x {w}");
    assert!(
        c.dist(navband::geom::Vec2::new(372.068465, -5866.674175)) < 1e-5,
        "{c:?}"
    );
}

#[test]
fn the_official_checker_accepts_references_navbands_solutions_and_rejects_a_moved_state() {
    let Some(dir) = common::shared_data("commonroad") else {
        return;
    };
    let Some(py) = common::commonroad_python() else { return };
    let tmp = common::temp_dir("commonroad");
    // The reference solutions' costs under their cost function (WX1), to hold ours against.
    let mut reference_cost = std::collections::HashMap::new();
    for (sc, sol) in [
        ("USA_US101-3_3_T-1", "sol_ref_KS3_WX1_USA_US101-3_3_T-1"),
        ("ZAM_Tutorial-1_2_T-1", "sol_ref_KS3_WX1_ZAM_Tutorial-1_2_T-1"),
    ] {
        let v = check(&py, &dir.join(format!("{sc}.xml")), &dir.join(format!("{sol}.xml")));
        assert_eq!(v["valid"], true, "{sc}: {v}");
        let cost = v["cost"]
            .as_f64()
            .unwrap_or_else(|| panic!("{sc}: the cost is not evaluated: {v}"));
        reference_cost.insert(sc, cost);
    }
    // Every scenario navband solves today, each judged by the checker.
    let mut us101 = None;
    for (name, prediction) in [
        ("USA_US101-3_3_T-1", CrPrediction::Recorded),
        ("FRA_Anglet-1_1_T-1", CrPrediction::Recorded),
        ("ZAM_Tutorial-1_2_T-1", CrPrediction::Recorded),
        ("DEU_Test-1_1_T-1", CrPrediction::Recorded),
        ("DEU_A9-3_1_T-1", CrPrediction::Recorded),
        ("ZAM_Over-1_1", CrPrediction::Recorded),
        ("DEU_A9-3_1_T-1", CrPrediction::ConstantVelocity),
        ("DEU_A9-3_1_T-1", CrPrediction::ConstantAcceleration),
        // With via-points along the lane route every metre (`--viapoint-sep 1`), not the default.
        ("ZAM_Tjunction-1_18_T-1", CrPrediction::Recorded),
        ("ZAM_Tjunction-1_18_T-1", CrPrediction::ConstantVelocity),
    ] {
        let path = dir.join(format!("{name}.xml"));
        let sc = commonroad::read(&path).unwrap();
        // A deadline that cannot bind: the same run on any machine.
        let mut opts = CrOptions::new(vehicle::vehicle(2).unwrap(), prediction);
        if name.starts_with("ZAM_Tjunction") {
            opts.viapoint_sep = 1.0;
        }
        let (summary, xml) = solve(&sc, &opts);
        assert!(summary.solved, "{name}: {:?}", summary.problems[0].status);
        assert_eq!(summary.status, "solved");
        let out = tmp.join(format!("{name}-{}-{}.xml", prediction.name(), opts.viapoint_sep));
        std::fs::write(&out, xml.unwrap()).unwrap();
        let v = check(&py, &path, &out);
        assert_eq!(v["valid"], true, "{name}: {v}");
        // Where a reference solution exists, ours (recorded prediction) costs no more under
        // the scenario's cost function: a smooth drive, not only a valid one.
        if let (Some(r), CrPrediction::Recorded) = (reference_cost.get(name), prediction) {
            let c = v["cost"]
                .as_f64()
                .unwrap_or_else(|| panic!("{name}: the cost is not evaluated: {v}"));
            assert!(c <= *r, "{name}: cost {c} above the reference solution's {r}");
        }
        if us101.is_none() {
            us101 = Some((path, summary));
        }
    }
    let (path, summary) = us101.unwrap();
    // One state 0.5 m off the KS motion: the checker must say no.
    let run = &summary.problems[0];
    let mut states = run.states.clone();
    states[10].y += 0.5;
    let bad = commonroad::solution::to_xml(
        &summary.benchmark_id,
        &[commonroad::solution::ProblemSolution {
            problem_id: run.problem_id,
            states,
        }],
    );
    let out = tmp.join("moved.xml");
    std::fs::write(&out, bad).unwrap();
    let v = check(&py, &path, &out);
    assert_eq!(v["valid"], false, "{v}");
}
