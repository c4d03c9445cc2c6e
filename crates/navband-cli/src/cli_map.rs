//! Map and costmap arguments shared by the subcommands.

use anyhow::{bail, Context};
use navband::geom::Pose2;
use navband::map::{Costmap, MapFile};
use std::path::Path;

/// Costmap options (costmap_2d names).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CostmapArgs {
    /// Inscribed radius of the robot (m) (costmap_2d robot_radius; default 0.46, 0 for MovingAI maps).
    #[arg(long, allow_hyphen_values = true)]
    pub robot_radius: Option<f64>,
    /// Inflation radius (m) (default 0.55, 0 for MovingAI maps).
    #[arg(long, allow_hyphen_values = true)]
    pub inflation_radius: Option<f64>,
    /// Exponential decay of inflated costs (1/m) (default 10).
    #[arg(long, allow_hyphen_values = true)]
    pub cost_scaling_factor: Option<f64>,
}

/// A loaded map with its costmap and how to read coordinates on it.
pub struct LoadedMap {
    /// The costmap the planner runs on.
    pub costmap: Costmap,
    /// The file's grid and its user coordinates.
    pub file: MapFile,
}

impl LoadedMap {
    /// Converts a user coordinate (metres, or benchmark cells for MovingAI) to a world pose.
    pub fn to_world(&self, p: Pose2) -> Pose2 {
        self.file.to_world(p)
    }
    /// Converts a world pose back to user coordinates.
    pub fn to_user(&self, p: Pose2) -> Pose2 {
        self.file.to_user(p)
    }
}

/// Loads `path` and builds its costmap.
pub fn load(path: &Path, c: &CostmapArgs) -> anyhow::Result<LoadedMap> {
    let file = MapFile::load(path)?;
    let mut p = file.default_costmap_params();
    if let Some(v) = c.robot_radius {
        p.robot_radius = v;
    }
    if let Some(v) = c.inflation_radius {
        p.inflation_radius = v;
    }
    if let Some(v) = c.cost_scaling_factor {
        p.cost_scaling_factor = v;
    }
    p.validate(Path::new("command line"))?;
    Ok(LoadedMap {
        costmap: Costmap::from_occupancy(&file.grid, &p),
        file,
    })
}

/// Parses `X,Y` or `X,Y,YAW`.
pub fn parse_pose(s: &str) -> anyhow::Result<Pose2> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("`{s}`: expected X,Y or X,Y,YAW (numbers)"))?;
    if !(v.len() == 2 || v.len() == 3) || v.iter().any(|x| !x.is_finite()) {
        bail!("`{s}`: expected X,Y or X,Y,YAW with finite numbers");
    }
    Ok(Pose2::new(v[0], v[1], v.get(2).copied().unwrap_or(0.0)))
}

/// Writes `bytes` whole or not at all, naming the file on failure.
pub fn write_out(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    navband::fsio::write_atomic(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}
