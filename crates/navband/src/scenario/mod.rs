//! Scenario files and the built-in maps.

pub mod commonroad;
pub mod file;
pub mod overrides;
pub mod parking;
mod validate;
