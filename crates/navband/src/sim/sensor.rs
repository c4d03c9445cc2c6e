//! Simulated sensors for ground-truth circular obstacles, both seeded: one reports noisy
//! centroids with dropouts (and optional clutter), the other rasterises the obstacles into a
//! costmap with missed and spurious cells.

use crate::geom::Vec2;
use crate::map::{cost, Costmap};
use crate::track::Detection;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// A ground-truth circle: centre (m) and radius (m).
pub type Circle = (Vec2, f64);

/// Noisy centroid detections.
#[derive(Debug, Clone)]
pub struct CentroidSensor {
    /// Position noise standard deviation (m).
    pub std: f64,
    /// Probability that an obstacle goes undetected in a scan.
    pub dropout: f64,
    rng: ChaCha8Rng,
}

impl CentroidSensor {
    /// A sensor with noise `std` (m) and `dropout` probability, seeded.
    pub fn new(std: f64, dropout: f64, seed: u64) -> Self {
        Self {
            std: std.max(0.0),
            dropout: dropout.clamp(0.0, 1.0),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// One scan of `truth`: detections in a shuffled order.
    pub fn scan(&mut self, truth: &[Circle]) -> Vec<Detection> {
        let n = Normal::new(0.0, self.std.max(1e-300)).unwrap_or_else(|_| unreachable!("non-negative std"));
        let mut out: Vec<Detection> = truth
            .iter()
            .filter_map(|&(c, r)| {
                if self.rng.random_bool(self.dropout) {
                    return None;
                }
                let e = if self.std > 0.0 {
                    Vec2::new(n.sample(&mut self.rng), n.sample(&mut self.rng))
                } else {
                    Vec2::default()
                };
                Some(Detection {
                    position: c + e,
                    radius: r,
                })
            })
            .collect();
        // Fisher-Yates with the sensor's generator: the tracker must not rely on order.
        for i in (1..out.len()).rev() {
            let j = self.rng.random_range(0..=i);
            out.swap(i, j);
        }
        out
    }
}

/// Rasterises circles into a costmap.
#[derive(Debug, Clone)]
pub struct CostmapSensor {
    /// Probability that an obstacle cell is not marked.
    pub miss: f64,
    /// Probability that a free cell is marked lethal.
    pub false_positive: f64,
    rng: ChaCha8Rng,
}

impl CostmapSensor {
    /// A sensor with the given miss and false-positive probabilities, seeded.
    pub fn new(miss: f64, false_positive: f64, seed: u64) -> Self {
        Self {
            miss: miss.clamp(0.0, 1.0),
            false_positive: false_positive.clamp(0.0, 1.0),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// `base` (the static map) with every cell whose centre lies in a circle marked lethal, then
    /// the noise applied to the cells of free space.
    pub fn scan(&mut self, base: &Costmap, truth: &[Circle]) -> Costmap {
        let mut cm = base.clone();
        let info = cm.info;
        for y in 0..info.height {
            for x in 0..info.width {
                let i = info.index(x, y);
                if base.cost[i] == cost::LETHAL {
                    continue;
                }
                let c = info.cell_center(x, y);
                let inside = truth.iter().any(|&(p, r)| p.dist(c) <= r);
                let mark = if inside {
                    !self.rng.random_bool(self.miss)
                } else {
                    self.false_positive > 0.0 && self.rng.random_bool(self.false_positive)
                };
                if mark {
                    cm.cost[i] = cost::LETHAL;
                }
            }
        }
        cm
    }
}
