use navband::global::queries::random_queries;
use navband::global::{GlobalPlanner, GlobalPlannerParams};
use navband::map::{load_ros_map, Costmap, CostmapParams};
fn main() {
    let name = std::env::args().nth(1).unwrap();
    let (grid, _) = load_ros_map(std::path::Path::new(&format!("../shared/data/maps/{name}.yaml"))).unwrap();
    let cm = Costmap::from_occupancy(&grid, &CostmapParams::default());
    let mut p = GlobalPlanner::new(GlobalPlannerParams::default()).unwrap();
    let mut bad = 0;
    for (k, (s, g)) in random_queries(&cm, 3000, 1, 42).into_iter().enumerate() {
        if p.plan_octile(&cm, s, g).is_err() {
            continue;
        }
        for dij in [false, true] {
            let mut q = GlobalPlanner::new(GlobalPlannerParams {
                use_dijkstra: dij,
                ..Default::default()
            })
            .unwrap();
            if let Err(e) = q.plan(&cm, s, g) {
                bad += 1;
                if bad < 10 {
                    println!("{k} dij={dij} {s:?} {g:?}: {e}");
                }
            }
        }
    }
    println!("bad {bad}");
}
