//! `navband movingai`: score the octile A* on a MovingAI scenario file.

use crate::Outcome;
use clap::ValueEnum;
use navband::eval::movingai::{evaluate_observed, OctileSearch};
use navband::map::movingai::load_scen;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband movingai`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The `.map.scen` file; maps resolve by file name beside it.
    scen: PathBuf,
    /// Run only the first N queries.
    #[arg(long)]
    limit: Option<usize>,
    /// Search: jump point search (default) or plain octile A*; both are exact.
    #[arg(long, value_enum, default_value = "jps")]
    search: SearchKind,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum SearchKind {
    Jps,
    Astar,
}

/// Runs the subcommand; exit code 1 when any query is unsolved or not optimal.
pub fn run(a: Args) -> Outcome {
    let mut q = load_scen(&a.scen)?;
    if let Some(n) = a.limit {
        q.truncate(n);
    }
    let search = match a.search {
        SearchKind::Jps => OctileSearch::Jps,
        SearchKind::Astar => OctileSearch::AStar,
    };
    // Progress on a terminal; nothing when stderr is piped.
    let bar = crate::cli_progress::bar(
        q.len() as u64,
        "{bar:40} {pos}/{len} queries, {elapsed} elapsed, eta {eta}",
    );
    let r = evaluate_observed(&q, search, &mut || bar.inc(1))?;
    bar.finish_and_clear();
    if a.json {
        outln!("{}", serde_json::to_string(&r)?);
    } else {
        outln!(
            "{} queries: {} solved, {} optimal, max |error| {:.2e}, median {:.1} us, {:.3e} expansions/s",
            r.queries,
            r.solved,
            r.optimal,
            r.max_abs_error,
            r.median_us,
            r.expansions_per_s
        );
    }
    Ok(if r.optimal == r.queries {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
