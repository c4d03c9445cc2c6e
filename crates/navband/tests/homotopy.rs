//! The homotopy-class planner on the paper's scenarios and test_optim: several classes, the
//! selected band within every limit and clear of every obstacle at every instant, and the same
//! bits whatever the thread count.

use navband::homotopy::{HomotopyPlanner, Signature};
use navband::scenario::file::Scenario;
use navband::teb::{LocalPlan, Status};
use std::path::Path;

/// The last cycle's plan and each candidate's signature.
fn run(name: &str, cycles: usize, threads: Option<usize>) -> (LocalPlan, Vec<Signature>) {
    let sc = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)).unwrap();
    let obstacles = sc.predicted_obstacles();
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, None, &vias);
    let mut params = sc.planner.clone();
    params.homotopy.enable_multithreading = threads.is_some();
    let mut planner = HomotopyPlanner::new(params).unwrap();
    let mut go = || {
        let mut out = None;
        for _ in 0..cycles {
            out = Some(planner.plan(&req, 0.0));
        }
        let out = out.unwrap();
        let sigs = out
            .candidates
            .iter()
            .map(|c| planner.signature_of(c.id).unwrap().clone())
            .collect();
        (out, sigs)
    };
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(go),
        None => go(),
    }
}

#[test]
fn the_selected_band_holds_every_limit_and_the_predicted_clearance() {
    for (name, min_classes) in [
        ("paper-static.toml", 2),
        ("paper-constant-velocity.toml", 1),
        ("paper-constant-acceleration.toml", 2),
        ("paper-all.toml", 3),
        ("test-optim.toml", 3),
    ] {
        let (out, sigs) = run(name, 20, Some(2));
        let best = out.best();
        let f = best.figures;
        eprintln!(
            "{name}: {} classes, selected {} poses {:.2} s, predicted clearance {:.3} m, violation {:.4}",
            out.classes(),
            best.band.len(),
            best.band.duration(),
            f.min_predicted_clearance_m,
            f.limit_violation
        );
        // Parked (persistently infeasible) candidates still hold their classes.
        assert!(out.classes() >= min_classes, "{name}: {} classes", out.classes());
        assert_eq!(best.status, Status::Ok, "{name}: {:?}", best.status);
        assert!(f.limit_violation <= 0.01, "{name}: {}", f.limit_violation);
        assert!(
            f.min_predicted_clearance_m >= 0.99 * 0.5,
            "{name}: {}",
            f.min_predicted_clearance_m
        );
        // Candidates are pairwise in distinct classes.
        for (i, a) in sigs.iter().enumerate() {
            for b in &sigs[i + 1..] {
                assert!(!a.same_class(b), "{name}: two candidates in one class");
            }
        }
        // The selected one is the cheapest (hysteresis 1.0, initial preference in the cost).
        let cheapest = out.candidates.iter().map(|c| c.cost).fold(f64::INFINITY, f64::min);
        assert_eq!(out.candidates[out.selected].cost, cheapest, "{name}");
    }
}

#[test]
fn results_are_identical_for_one_two_and_no_worker_threads() {
    let bits = |p: &LocalPlan| -> Vec<u64> {
        p.candidates
            .iter()
            .flat_map(|c| {
                c.plan
                    .band
                    .poses
                    .iter()
                    .flat_map(|q| [q.x, q.y, q.theta])
                    .chain(c.plan.band.dts.iter().copied())
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    for name in ["paper-all.toml", "test-optim.toml"] {
        let serial = run(name, 5, None).0;
        let one = run(name, 5, Some(1)).0;
        let two = run(name, 5, Some(2)).0;
        assert!(serial.candidates.len() > 1);
        assert_eq!(bits(&serial), bits(&one), "{name}");
        assert_eq!(bits(&serial), bits(&two), "{name}");
        assert_eq!(serial.selected, two.selected);
    }
}
