//! `navband track`: run one of the paper's Kalman filter experiments.

use crate::cli_map::write_out;
use crate::Outcome;
use clap::ValueEnum;
use navband::eval::filters::{self, Experiment, FilterKind};
use navband::report::filter_plot::figure;
use navband::track::Formulation;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(ValueEnum, Clone, Copy, Debug)]
enum Form {
    /// Constant acceleration, standard equations.
    Standard,
    /// Constant acceleration, the paper's augmented state (consistently derived).
    Augmented,
    /// Constant acceleration, the paper's augmented equations exactly as printed.
    AugmentedPrinted,
    /// Constant velocity.
    Cv,
}

/// Arguments of `navband track`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Experiment file (TOML), e.g. scenarios/kf-vertical.toml.
    scenario: PathBuf,
    /// Filter equations.
    #[arg(long, value_enum, default_value = "standard")]
    formulation: Form,
    /// Print one JSON object with the figures and the whole series.
    #[arg(long)]
    json: bool,
    /// Plot truth, measurement and estimate over time into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let e = Experiment::load(&a.scenario)?;
    let (kind, label) = match a.formulation {
        Form::Standard => (
            FilterKind::Ca(Formulation::Standard),
            "constant-acceleration (standard)",
        ),
        Form::Augmented => (
            FilterKind::Ca(Formulation::Augmented),
            "constant-acceleration (augmented)",
        ),
        Form::AugmentedPrinted => (FilterKind::Ca(Formulation::AugmentedAsPrinted), "augmented as printed"),
        Form::Cv => (FilterKind::Cv, "constant-velocity"),
    };
    let r = filters::run(&e, kind);
    if let Some(f) = &a.svg {
        write_out(f, figure(&e.name, label, &r).as_bytes())?;
    }
    if a.json {
        outln!("{}", serde_json::to_string(&r)?);
    } else {
        let m = &r.rmse;
        outln!(
            "{}: {} steps at {} s, {label}\n  RMSE measured pos {:.3} / {:.3} m, pos {:.3} / {:.3} m, vel {:.3} / {:.3} m/s, acc {:.3} / {:.3} m/s² (x / y)",
            e.name, r.steps, r.dt, m.measured_pos[0], m.measured_pos[1], m.pos[0], m.pos[1], m.vel[0], m.vel[1], m.acc[0], m.acc[1]
        );
    }
    Ok(ExitCode::SUCCESS)
}
