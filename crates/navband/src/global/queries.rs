//! Seeded random start/goal queries on a costmap, for tests and benchmarks.

use crate::geom::Pose2;
use crate::map::Costmap;
use rand::{Rng, SeedableRng};

/// `n` start/goal pairs of cell centres whose cost is below `max_cost`, drawn with a seeded
/// ChaCha8 generator (same seed, same queries). Pairs are not checked for connectivity.
pub fn random_queries(cm: &Costmap, n: usize, max_cost: u8, seed: u64) -> Vec<(Pose2, Pose2)> {
    let free: Vec<usize> = (0..cm.cost.len()).filter(|&i| cm.cost[i] < max_cost).collect();
    if free.is_empty() {
        return Vec::new();
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let pick = |rng: &mut rand_chacha::ChaCha8Rng| {
        let i = free[rng.random_range(0..free.len())];
        let (x, y) = cm.info.coords(i);
        let c = cm.info.cell_center(x, y);
        Pose2::new(c.x, c.y, rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
    };
    (0..n).map(|_| (pick(&mut rng), pick(&mut rng))).collect()
}
