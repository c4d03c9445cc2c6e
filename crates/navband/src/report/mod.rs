//! Figures: SVG drawings of maps, potentials and paths, and time series of filter experiments.

pub mod band_svg;
pub mod filter_plot;
pub mod index;
pub mod replay;
pub mod run_report;
pub mod run_svg;
pub mod svg;
pub mod timeseries;
pub mod xyt_svg;
