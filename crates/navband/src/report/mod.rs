//! Figures: SVG drawings of maps, potentials and paths.

pub mod svg;
pub mod timeseries;
