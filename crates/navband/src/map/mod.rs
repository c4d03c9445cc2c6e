//! Occupancy grids and costmaps: loaders (ROS map_server YAML+PGM/PNG, MovingAI `.map`),
//! costmap_2d cost values with the inflation layer, the exact Euclidean distance transform and
//! the signed distance field the local planner queries, and export for inspection.

mod costmap;
mod distance;
mod edt;
mod error;
pub mod export;
mod grid;
pub mod movingai;
mod pgm;
mod ros;
mod user;

pub use costmap::{cost, Costmap, CostmapParams};
pub use distance::{DistanceField, FIELD_LIPSCHITZ};
pub use edt::squared_edt;
pub use error::MapError;
pub use grid::{GridInfo, OccupancyGrid};
pub use pgm::{parse_pgm, GrayImage, PgmError};
pub use ros::{decode_image, image_to_grid, load_ros_map, parse_ros_yaml, MapMode, RosMapMeta};
pub use user::MapFile;

use std::path::Path;

/// Loads any supported map by its file name: `.yaml`/`.yml` (ROS map_server), `.map`
/// (MovingAI, resolution 1 m per cell, origin 0), `.pgm`/`.png` (an image read as a trinary
/// map_server map with resolution 1 m and origin 0).
pub fn load_map(path: &Path) -> Result<OccupancyGrid, MapError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "yaml" | "yml" => load_ros_map(path).map(|(g, _)| g),
        "map" => movingai::load_map(path).map(|m| m.to_occupancy()),
        "pgm" | "png" => ros::load_image_map(path, &RosMapMeta::image_default(path)),
        _ => Err(MapError::Unsupported {
            path: path.to_path_buf(),
            what: "a map file ending in .yaml, .yml, .map, .pgm or .png".into(),
        }),
    }
}
