//! Experiments and benchmarks over the library: the paper's motion-planning table and its
//! closed-loop runs, its Kalman filter experiments with their seeded truth, the gradient and grid
//! tracebacks compared (Fig. 1), MovingAI scenarios scored against their published optima, the
//! trajectory density measured, and the ETH/UCY pedestrian prediction benchmark. Nothing here is
//! on a robot's path; `report` writes it as files.

pub mod density;
pub mod filters;
pub mod movingai;
pub mod paper;
pub mod prediction;
pub mod tracebacks;
pub mod truth;
