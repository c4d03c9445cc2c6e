//! Figures: SVG drawings of maps, potentials and paths, and time series of filter experiments.

pub mod band_svg;
pub mod filter_plot;
pub mod svg;
pub mod timeseries;
pub mod xyt_svg;
