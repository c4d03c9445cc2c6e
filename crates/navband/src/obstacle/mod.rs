//! Obstacles: how they move (motion models with `position_at(t)`), the predicted obstacle the
//! planners take, their extraction from a costmap as clusters, polygons and circles, and recorded
//! tracks of people (the ETH/UCY format).

pub mod extract;
mod motion;
mod predicted;
pub mod recorded;
pub mod shape;

pub use motion::{MotionPrediction, ObstacleMotion};
pub use predicted::{PredictedObstacle, Spread};
pub use shape::Shape;
