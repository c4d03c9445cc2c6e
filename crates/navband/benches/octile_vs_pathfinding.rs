//! Octile A* on the MovingAI maps: navband's plain `OctileAStar` and its jump point search
//! `OctileJps` against the `pathfinding` crate's `astar` on the same queries in the same run,
//! with lengths checked identical.
//! Run: `cargo bench -p navband --bench octile_vs_pathfinding`. Skips when ../shared/data is absent.

use navband::global::{OctileAStar, OctileGrid, OctileJps};
use navband::map::movingai::{load_map, load_scen, MovingAiMap, Query};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use std::path::Path;
use std::time::Instant;

/// Fixed-point costs for the peer (which needs `Ord` costs): 1 = 1e9 units.
const UNIT: u64 = 1_000_000_000;
const DIAG: u64 = 1_414_213_562;

fn peer(m: &MovingAiMap, s: (usize, usize), g: (usize, usize)) -> Option<(Vec<(usize, usize)>, u64)> {
    let free = |x: isize, y: isize| x >= 0 && y >= 0 && m.is_passable(x as usize, y as usize);
    pathfinding::directed::astar::astar(
        &s,
        |&(x, y)| {
            let (x, y) = (x as isize, y as isize);
            let mut v = Vec::with_capacity(8);
            for (dx, dy) in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)] {
                let (nx, ny) = (x + dx, y + dy);
                if !free(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    if !free(x + dx, y) || !free(x, y + dy) {
                        continue;
                    }
                    v.push(((nx as usize, ny as usize), DIAG));
                } else {
                    v.push(((nx as usize, ny as usize), UNIT));
                }
            }
            v
        },
        |&(x, y)| {
            let dx = (x as i64 - g.0 as i64).unsigned_abs();
            let dy = (y as i64 - g.1 as i64).unsigned_abs();
            dx.max(dy) * UNIT + dx.min(dy) * (DIAG - UNIT)
        },
        |&p| p == g,
    )
}

fn length(cells: &[(usize, usize)]) -> f64 {
    cells
        .windows(2)
        .map(|w| {
            if w[0].0 != w[1].0 && w[0].1 != w[1].1 {
                std::f64::consts::SQRT_2
            } else {
                1.0
            }
        })
        .sum()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/movingai");
    if !dir.exists() {
        println!("skipped: {} not found", dir.display());
        return;
    }
    println!(
        "{:<16} {:>7} {:>10} {:>10} {:>10} {:>11} {:>9} {:>10}",
        "map", "queries", "astar_us", "jps_us", "peer_us", "ratio_astar", "ratio_jps", "same_len"
    );
    let (mut all_n, mut all_j, mut all_p) = (0.0, 0.0, 0.0);
    for name in ["arena", "16room_004", "random512-10-1", "maze512-8-6"] {
        let scen = dir.join(format!("{name}.map.scen"));
        let mut qs: Vec<Query> = load_scen(&scen).expect("scenario file");
        // The two large maps: a seeded sample of 200 queries.
        if qs.len() > 400 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
            qs.shuffle(&mut rng);
            qs.truncate(200);
        }
        let m = load_map(&qs[0].map).expect("map file");
        let grid = OctileGrid::new(m.width, m.height, &m.passable);
        let mut ours = OctileAStar::default();
        let mut jps = OctileJps::default();
        let (mut tn, mut tj, mut tp) = (Vec::new(), Vec::new(), Vec::new());
        let mut same = 0;
        for q in &qs {
            let t0 = Instant::now();
            let a = ours.search(&grid, q.start, q.goal);
            tn.push(t0.elapsed().as_secs_f64() * 1e6);
            let t0 = Instant::now();
            let j = jps.search(&grid, q.start, q.goal);
            tj.push(t0.elapsed().as_secs_f64() * 1e6);
            let t0 = Instant::now();
            let b = peer(&m, q.start, q.goal);
            tp.push(t0.elapsed().as_secs_f64() * 1e6);
            if let (Some(a), Some(j), Some((cells, _))) = (a, j, b) {
                let l = length(&cells);
                if (a.length - l).abs() <= 1e-9 * l.max(1.0) && (j.length - l).abs() <= 1e-9 * l.max(1.0) {
                    same += 1;
                }
            }
        }
        let (sn, sj, sp): (f64, f64, f64) = (tn.iter().sum(), tj.iter().sum(), tp.iter().sum());
        all_n += sn;
        all_j += sj;
        all_p += sp;
        println!(
            "{:<16} {:>7} {:>10.1} {:>10.1} {:>10.1} {:>10.2}x {:>8.2}x {:>6}/{}",
            name,
            qs.len(),
            median(&mut tn),
            median(&mut tj),
            median(&mut tp),
            sp / sn,
            sp / sj,
            same,
            qs.len()
        );
    }
    println!(
        "total time ratio, pathfinding / navband: plain A* {:.2}x, jump point search {:.2}x",
        all_p / all_n,
        all_p / all_j
    );
}
