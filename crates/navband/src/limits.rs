//! Resource limits: the most input bytes, map cells, simulated steps, runs and threads navband
//! takes on before it refuses with an error naming the limit. Each has a default that covers
//! every real input seen so far; a process raises (or lowers) one with [`Limit::set`], the CLI
//! with `--limit NAME=VALUE`, Python with `navband.set_limit(NAME, VALUE)`; the CLI, the Python
//! module (at import) and the ROS 2 node also read the environment variable
//! `NAVBAND_LIMIT_<NAME>` (see [`apply_env`]).
//!
//! The values are process-wide: limits guard the machine, not one planning problem.

use std::sync::atomic::{AtomicU64, Ordering};

/// One resource limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// The largest text input read (scenario TOML, parameter YAML, MovingAI and recording files,
    /// CommonRoad XML) (bytes).
    TextBytes,
    /// The largest binary input read (map images) (bytes).
    BinaryBytes,
    /// The most cells of a map or map image, checked before it is decoded (cells).
    MapCells,
    /// The most cells of the simulator's costmap perception (cells).
    PerceptionCells,
    /// The most cells of a rasterised CommonRoad road (cells).
    RoadCells,
    /// The most simulation steps of one run (max_time_s / step_s).
    SimSteps,
    /// The most runs of one batch.
    Runs,
    /// The most worker threads of a batch (default: 4 per core).
    Threads,
    /// The most optimisation cycles of `navband optimize`.
    Cycles,
    /// The most poses of a band (teb `max_samples`).
    BandPoses,
    /// The most samples of one recorded obstacle track in a scenario file.
    RecordedSamples,
    /// The most waypoints of one walking obstacle in a scenario file.
    WalkPoints,
}

/// A value per limit; 0 means "the default".
static VALUES: [AtomicU64; Limit::ALL.len()] = [const { AtomicU64::new(0) }; Limit::ALL.len()];

impl Limit {
    /// Every limit, in the order `navband limits` lists them.
    pub const ALL: [Limit; 12] = [
        Limit::TextBytes,
        Limit::BinaryBytes,
        Limit::MapCells,
        Limit::PerceptionCells,
        Limit::RoadCells,
        Limit::SimSteps,
        Limit::Runs,
        Limit::Threads,
        Limit::Cycles,
        Limit::BandPoses,
        Limit::RecordedSamples,
        Limit::WalkPoints,
    ];

    /// The limit's name on the command line (`map-cells`).
    pub fn name(self) -> &'static str {
        match self {
            Limit::TextBytes => "text-bytes",
            Limit::BinaryBytes => "binary-bytes",
            Limit::MapCells => "map-cells",
            Limit::PerceptionCells => "perception-cells",
            Limit::RoadCells => "road-cells",
            Limit::SimSteps => "sim-steps",
            Limit::Runs => "runs",
            Limit::Threads => "threads",
            Limit::Cycles => "cycles",
            Limit::BandPoses => "band-poses",
            Limit::RecordedSamples => "recorded-samples",
            Limit::WalkPoints => "walk-points",
        }
    }

    /// What the limit bounds, in a few words.
    pub fn about(self) -> &'static str {
        match self {
            Limit::TextBytes => "bytes of a text input (TOML, YAML, MovingAI, recordings, CommonRoad XML)",
            Limit::BinaryBytes => "bytes of a map image",
            Limit::MapCells => "cells of a map or map image, checked before decoding",
            Limit::PerceptionCells => "cells of the simulator's costmap perception",
            Limit::RoadCells => "cells of a rasterised CommonRoad road",
            Limit::SimSteps => "simulation steps of one run (max_time_s / step_s)",
            Limit::Runs => "runs of one batch",
            Limit::Threads => "worker threads of a batch",
            Limit::Cycles => "optimisation cycles of `navband optimize`",
            Limit::BandPoses => "poses of a band (teb max_samples)",
            Limit::RecordedSamples => "samples of one recorded obstacle track",
            Limit::WalkPoints => "waypoints of one walking obstacle",
        }
    }

    /// The value used when none is set.
    pub fn default_value(self) -> u64 {
        match self {
            Limit::TextBytes => 64 << 20,
            Limit::BinaryBytes => 256 << 20,
            Limit::MapCells => 1 << 26,
            Limit::PerceptionCells => 1 << 26,
            Limit::RoadCells => 20_000_000,
            Limit::SimSteps => 1_000_000,
            Limit::Runs => 100_000,
            Limit::Threads => 4 * std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get) as u64,
            Limit::Cycles => 1_000_000,
            Limit::BandPoses => 10_000,
            Limit::RecordedSamples => 100_000,
            Limit::WalkPoints => 1_000,
        }
    }

    /// The value in force.
    pub fn get(self) -> u64 {
        match VALUES[self as usize].load(Ordering::Relaxed) {
            0 => self.default_value(),
            v => v,
        }
    }

    /// The value in force as a `usize` (saturating).
    pub fn get_usize(self) -> usize {
        usize::try_from(self.get()).unwrap_or(usize::MAX)
    }

    /// Sets the value for the rest of the process (at least 1).
    pub fn set(self, value: u64) {
        VALUES[self as usize].store(value.max(1), Ordering::Relaxed);
    }

    /// Back to the default.
    pub fn reset(self) {
        VALUES[self as usize].store(0, Ordering::Relaxed);
    }

    /// The environment variable that sets it (`NAVBAND_LIMIT_MAP_CELLS`).
    pub fn env_var(self) -> String {
        format!("NAVBAND_LIMIT_{}", self.name().to_uppercase().replace('-', "_"))
    }

    /// What an error above the limit says about it: its name, value and how to raise it.
    pub fn hint(self) -> String {
        format!(
            "the {} limit is {}; raise it with --limit {}=N or {}=N",
            self.name(),
            self.get(),
            self.name(),
            self.env_var()
        )
    }

    /// The limit named `name`.
    pub fn from_name(name: &str) -> Option<Limit> {
        Limit::ALL.into_iter().find(|l| l.name() == name)
    }
}

/// One limit as `navband limits --json` and the main job's report list it.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct LimitRow {
    /// Its name (`map-cells`).
    pub name: &'static str,
    /// The value in force.
    pub value: u64,
    /// Its default.
    pub default: u64,
    /// The environment variable that sets it.
    pub env: String,
    /// What it bounds, with its unit.
    pub about: &'static str,
}

/// Every limit with the value in force, in the order of [`Limit::ALL`].
pub fn table() -> Vec<LimitRow> {
    Limit::ALL
        .iter()
        .map(|&l| LimitRow {
            name: l.name(),
            value: l.get(),
            default: l.default_value(),
            env: l.env_var(),
            about: l.about(),
        })
        .collect()
}

/// A `--limit` setting or `NAVBAND_LIMIT_*` variable that cannot be taken.
#[derive(Debug, thiserror::Error)]
pub enum LimitError {
    /// No limit of that name.
    #[error("no limit named '{found}'{hint}; the limits are: {}", names())]
    Unknown {
        /// The name given.
        found: String,
        /// " (did you mean ...?)" or empty.
        hint: String,
    },
    /// Not NAME=VALUE, or the value is not a whole number from 1.
    #[error(
        "{what}: expected NAME=VALUE with VALUE a whole number from 1 (1e8 and 64Mi are taken too), found '{found}'"
    )]
    Malformed {
        /// Where it came from (`--limit`, the variable's name).
        what: String,
        /// The text given.
        found: String,
    },
}

fn names() -> String {
    Limit::ALL.iter().map(|l| l.name()).collect::<Vec<_>>().join(", ")
}

/// A value: a whole number, a power-of-ten form (`1e8`) or a binary suffix (`64Ki`, `64Mi`,
/// `4Gi`).
fn parse_value(text: &str) -> Option<u64> {
    let t = text.trim().replace('_', "");
    let (num, scale) = match t.len().checked_sub(2).map(|i| t.split_at(i)) {
        Some((n, "Ki")) => (n.to_string(), 1u64 << 10),
        Some((n, "Mi")) => (n.to_string(), 1u64 << 20),
        Some((n, "Gi")) => (n.to_string(), 1u64 << 30),
        _ => (t.clone(), 1),
    };
    let v = match num.parse::<u64>() {
        Ok(v) => v,
        Err(_) => {
            let f: f64 = num.parse().ok()?;
            (f.is_finite() && f.fract() == 0.0 && (1.0..=u64::MAX as f64 / 2.0).contains(&f)).then_some(f as u64)?
        }
    };
    v.checked_mul(scale).filter(|&v| v >= 1)
}

/// Parses `NAME=VALUE` (from `what`, for the message).
pub fn parse_setting(what: &str, text: &str) -> Result<(Limit, u64), LimitError> {
    let malformed = || LimitError::Malformed {
        what: what.to_string(),
        found: text.to_string(),
    };
    let (name, value) = text.split_once('=').ok_or_else(malformed)?;
    let limit = Limit::from_name(name.trim()).ok_or_else(|| LimitError::Unknown {
        found: name.trim().to_string(),
        hint: closest(name.trim()).map_or(String::new(), |c| format!(" (did you mean '{c}'?)")),
    })?;
    Ok((limit, parse_value(value).ok_or_else(malformed)?))
}

/// The limit name nearest to `name` by edit distance, if near enough to be a typo.
fn closest(name: &str) -> Option<&'static str> {
    Limit::ALL
        .iter()
        .map(|l| (strsim::levenshtein(name, l.name()), l.name()))
        .filter(|&(d, n)| d <= 3.max(n.len() / 3))
        .min()
        .map(|(_, n)| n)
}

/// Sets every limit that a `NAVBAND_LIMIT_<NAME>` environment variable names.
pub fn apply_env() -> Result<(), LimitError> {
    for l in Limit::ALL {
        let var = l.env_var();
        if let Some(v) = std::env::var_os(&var) {
            let text = v.to_string_lossy();
            let value = parse_value(&text).ok_or_else(|| LimitError::Malformed {
                what: var.clone(),
                found: format!("{}={text}", l.name()),
            })?;
            l.set(value);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_with_their_suffixes_and_bad_ones_name_what_was_wrong() {
        assert_eq!(
            parse_setting("--limit", "map-cells=1e8").unwrap(),
            (Limit::MapCells, 100_000_000)
        );
        assert_eq!(
            parse_setting("--limit", "text-bytes=64Mi").unwrap(),
            (Limit::TextBytes, 64 << 20)
        );
        assert_eq!(parse_setting("--limit", "runs=1_000").unwrap(), (Limit::Runs, 1000));
        for bad in [
            "map-cells",
            "map-cells=0",
            "map-cells=-1",
            "map-cells=1.5",
            "map-cells=inf",
            "map-cells=1e300",
        ] {
            let e = parse_setting("--limit", bad).unwrap_err().to_string();
            assert!(e.contains("expected NAME=VALUE"), "{bad}: {e}");
        }
        let e = parse_setting("--limit", "map-cell=10").unwrap_err().to_string();
        assert!(e.contains("did you mean 'map-cells'"), "{e}");
    }

    #[test]
    fn names_are_distinct_and_round_trip() {
        for l in Limit::ALL {
            assert_eq!(Limit::from_name(l.name()), Some(l));
            assert!(l.default_value() >= 1);
            assert!(l.hint().contains(&l.env_var()));
        }
        let mut names: Vec<_> = Limit::ALL.iter().map(|l| l.name()).collect();
        names.dedup();
        assert_eq!(names.len(), Limit::ALL.len());
    }
}
