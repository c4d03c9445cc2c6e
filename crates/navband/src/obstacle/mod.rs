//! Obstacles: how they move (motion models with `position_at(t)`), and their extraction from a
//! costmap as clusters, polygons and circles.

pub mod extract;
mod motion;
pub mod shape;

pub use motion::ObstacleMotion;
pub use shape::Shape;
