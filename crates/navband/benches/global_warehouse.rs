//! The global planner on the shared ROS maps: 200 seeded start/goal queries per map (free cells,
//! connected), timed per plan. Compares navband's default (A* + quadratic + gradient) with
//! navband configured like ROS global_planner's default (Dijkstra + quadratic + gradient),
//! measured in the same run. Run: `cargo bench -p navband --bench global_warehouse`.
//! Skips when ../shared/data is absent.

use navband::global::queries::random_queries;
use navband::global::{GlobalPlanner, GlobalPlannerParams};
use navband::map::{load_ros_map, Costmap, CostmapParams};
use std::path::Path;
use std::time::Instant;

fn pct(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    navband::stats::percentile(v, p)
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/maps");
    if !dir.exists() {
        println!("skipped: {} not found", dir.display());
        return;
    }
    // Optional: map names, and NAVBAND_BENCH_QUERIES to use fewer than 200 queries (profiling).
    let n_queries: usize = std::env::var("NAVBAND_BENCH_QUERIES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200);
    let maps: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    let maps = if maps.is_empty() {
        vec![
            "warehouse".to_string(),
            "willow-2010-02-18-0.10".into(),
            "depot".into(),
            "tb3_sandbox".into(),
        ]
    } else {
        maps
    };
    println!(
        "{:<24} {:<22} {:>7} {:>9} {:>9} {:>11} {:>13}",
        "map", "planner", "success", "median_ms", "p90_ms", "med_cells", "cells_per_s"
    );
    for name in maps {
        let (grid, _) = load_ros_map(&dir.join(format!("{name}.yaml"))).expect("map");
        let cm = Costmap::from_occupancy(&grid, &CostmapParams::default());
        // Connected queries: keep pairs the octile search joins.
        let mut probe = GlobalPlanner::new(GlobalPlannerParams::default()).expect("params");
        let queries: Vec<_> = random_queries(&cm, 2000, 1, 42)
            .into_iter()
            .filter(|&(s, g)| probe.plan_octile(&cm, s, g).is_ok())
            .take(n_queries)
            .collect();
        let mut medians = Vec::new();
        for (label, use_dijkstra) in [("navband default (A*)", false), ("global_planner config", true)] {
            let params = GlobalPlannerParams {
                use_dijkstra,
                ..GlobalPlannerParams::default()
            };
            let mut planner = GlobalPlanner::new(params).expect("params");
            // Warm-up: allocate the buffers once.
            let _ = planner.plan(&cm, queries[0].0, queries[0].1);
            let (mut ms, mut cells) = (Vec::new(), Vec::new());
            let (mut ok, mut total_cells, mut total_s) = (0, 0usize, 0.0);
            for &(s, g) in &queries {
                let t0 = Instant::now();
                let r = planner.plan(&cm, s, g);
                let dt = t0.elapsed().as_secs_f64();
                ms.push(dt * 1e3);
                if let Ok(p) = r {
                    ok += 1;
                    cells.push(p.expanded_cells as f64);
                    total_cells += p.expanded_cells;
                    total_s += dt;
                }
            }
            let med = pct(&mut ms, 0.5);
            medians.push(med);
            println!(
                "{:<24} {:<22} {:>3}/{:<3} {:>9.3} {:>9.3} {:>11.0} {:>13.3e}",
                name,
                label,
                ok,
                queries.len(),
                med,
                pct(&mut ms, 0.9),
                pct(&mut cells, 0.5),
                total_cells as f64 / total_s
            );
        }
        println!(
            "{:<24} median ratio (global_planner config / default): {:.2}x",
            name,
            medians[1] / medians[0]
        );
    }
}
