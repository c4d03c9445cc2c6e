//! Figures and reports: SVG drawings of maps, potentials, bands and runs, time series of the
//! filter experiments, the HTML index and replay, the files of runs and of the paper's table, and
//! the pedestrian prediction benchmark's.

pub mod band_svg;
pub mod commonroad_replay;
pub mod commonroad_report;
pub mod commonroad_svg;
pub mod crowd_report;
pub mod crowd_svg;
pub mod doc_tables;
pub mod filter_plot;
pub mod index;
pub mod paper_report;
pub mod prediction_report;
pub mod replay;
pub mod run_report;
pub mod run_svg;
pub mod svg;
pub mod timeseries;
pub mod words;
pub mod xyt_svg;
