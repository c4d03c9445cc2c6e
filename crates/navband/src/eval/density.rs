//! The paper's trajectory density, measured: how a band's poses are distributed between bends
//! and straights (`navband density`).

use crate::teb::Band;
use serde::Serialize;

/// How a band's poses are distributed: the paper's trajectory density, measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DensityStats {
    /// Poses.
    pub poses: usize,
    /// Duration (s).
    pub duration_s: f64,
    /// Path length in bends (interval curvature above `BEND_CURVATURE`) (m).
    pub bend_length_m: f64,
    /// Path length on straights (m).
    pub straight_length_m: f64,
    /// Intervals per metre in bends (1/m).
    pub bend_poses_per_m: f64,
    /// Intervals per metre on straights (1/m).
    pub straight_poses_per_m: f64,
}

/// Curvature above which an interval counts as a bend (1/m) (radius below 4 m).
pub const BEND_CURVATURE: f64 = 0.25;

/// The density figures of `b`.
pub fn density_stats(b: &Band) -> DensityStats {
    let (mut bl, mut bn, mut sl, mut sn) = (0.0, 0usize, 0.0, 0usize);
    for k in 0..b.dts.len() {
        let len = b.poses[k].pos().dist(b.poses[k + 1].pos());
        if b.curvature(k) > BEND_CURVATURE {
            bl += len;
            bn += 1;
        } else {
            sl += len;
            sn += 1;
        }
    }
    let per = |n: usize, l: f64| if l > 0.0 { n as f64 / l } else { 0.0 };
    DensityStats {
        poses: b.len(),
        duration_s: b.duration(),
        bend_length_m: bl,
        straight_length_m: sl,
        bend_poses_per_m: per(bn, bl),
        straight_poses_per_m: per(sn, sl),
    }
}
