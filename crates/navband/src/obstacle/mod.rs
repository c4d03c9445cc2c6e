//! Obstacles: how they move (motion models with `position_at(t)`), the predicted obstacle the
//! planners take, and their extraction from a costmap as clusters, polygons and circles.

pub mod extract;
mod motion;
mod predicted;
pub mod shape;

pub use motion::ObstacleMotion;
pub use predicted::{PredictedObstacle, Spread};
pub use shape::Shape;
