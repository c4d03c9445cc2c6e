//! Built-in maps and scenarios.

pub mod parking;
