//! The paper's trajectory density, measured: how a band's poses are distributed between bends
//! and straights (`navband density`).

use crate::scenario::file::{Scenario, ScenarioError};
use crate::teb::{Band, TebParamError, TebPlanner};
use serde::Serialize;
use std::path::Path;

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

/// One band of the comparison: with or without the trajectory density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensityRow {
    /// Whether the trajectory density was on.
    pub trajectory_density: bool,
    /// The plan's status (`ok`, `infeasible`).
    pub status: &'static str,
    /// Its figures.
    pub stats: DensityStats,
}

/// Why a comparison could not run.
#[derive(Debug, thiserror::Error)]
pub enum DensityError {
    /// The scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Its planner parameters.
    #[error(transparent)]
    Params(#[from] TebParamError),
}

/// `sc` (read from `path`, its obstacles frozen) planned with the trajectory density off and on,
/// `cycles` warm-started cycles each.
pub fn compare(sc: &Scenario, path: &Path, cycles: usize) -> Result<Vec<DensityRow>, DensityError> {
    let obstacles = sc.frozen_obstacles();
    let field = sc.distance_field(path)?;
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, field.as_ref(), &vias);
    let mut rows = Vec::new();
    for density in [false, true] {
        let mut params = sc.planner.clone();
        params.navband.trajectory_density = density;
        let mut planner = TebPlanner::new(params)?;
        let mut plan = planner.plan(&req);
        for _ in 1..cycles.max(1) {
            plan = planner.plan(&req);
        }
        rows.push(DensityRow {
            trajectory_density: density,
            status: plan.status.as_str(),
            stats: density_stats(&plan.band),
        });
    }
    Ok(rows)
}
