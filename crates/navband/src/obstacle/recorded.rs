//! Recorded trajectories of people in the ETH/UCY benchmark format: one row per observation,
//! tab- or space-separated `frame ped_id x y` (frame and id whole numbers, x and y in metres).
//!
//! A track is one id's rows in frame order. Its sampling step in frames is the most common frame
//! difference within tracks over the whole file (10 in the published files), which is
//! [`SAMPLE_PERIOD_S`] (0.4 s). A track with a gap (a frame difference other than that step) is
//! split there into separate tracks, so every track is sampled evenly; the benchmark's files have
//! no gaps.

use crate::geom::Vec2;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The time between two samples of a track (s): 10 frames at 25 Hz in ETH/UCY.
pub const SAMPLE_PERIOD_S: f64 = 0.4;

/// Why a recording is unusable; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A line that is not `frame ped_id x y`.
    #[error("{path}:{line}: {msg}")]
    Line {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what was expected.
        msg: String,
    },
    /// The file has no rows.
    #[error("{path}: no `frame ped_id x y` rows")]
    Empty {
        /// The file.
        path: PathBuf,
    },
}

/// One person's evenly sampled track.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedTrack {
    /// The id in the file (unique within the file only).
    pub id: i64,
    /// Frame of each sample, increasing by the recording's step.
    pub frames: Vec<i64>,
    /// Position of each sample (m).
    pub positions: Vec<Vec2>,
}

/// A recording: its tracks in (id, first frame) order.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The file it was read from.
    pub path: PathBuf,
    /// Frames between two samples of a track.
    pub frame_step: i64,
    /// The tracks.
    pub tracks: Vec<RecordedTrack>,
}

fn whole(field: &str, name: &str) -> Result<i64, String> {
    let v: f64 = field.parse().map_err(|_| format!("{name} `{field}` is not a number"))?;
    if !(v.is_finite() && v.fract() == 0.0 && v.abs() < 1e15) {
        return Err(format!("{name} `{field}`: expected a whole number"));
    }
    Ok(v as i64)
}

fn coordinate(field: &str, name: &str) -> Result<f64, String> {
    let v: f64 = field.parse().map_err(|_| format!("{name} `{field}` is not a number"))?;
    if !(v.is_finite() && v.abs() <= 1e6) {
        return Err(format!("{name} `{field}`: expected a finite coordinate within ±1e6 m"));
    }
    Ok(v)
}

impl Recording {
    /// Reads a recording (at most [`crate::limits::Limit::TextBytes`]).
    pub fn load(path: &Path) -> Result<Self, RecordingError> {
        let text = crate::fsio::read_text_bounded(path).map_err(|source| RecordingError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// Parses a recording's text; `path` names it in errors. Blank lines and lines starting
    /// with `#` are skipped; a repeated (frame, id) pair is an error.
    pub fn parse(path: &Path, text: &str) -> Result<Self, RecordingError> {
        let mut rows: BTreeMap<(i64, i64), Vec2> = BTreeMap::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let bad = |msg: String| RecordingError::Line {
                path: path.to_path_buf(),
                line: n + 1,
                msg,
            };
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() != 4 {
                return Err(bad(format!("expected 4 fields `frame ped_id x y`, found {}", f.len())));
            }
            let frame = whole(f[0], "frame").map_err(bad)?;
            let id = whole(f[1], "ped_id").map_err(bad)?;
            let x = coordinate(f[2], "x").map_err(bad)?;
            let y = coordinate(f[3], "y").map_err(bad)?;
            if rows.insert((id, frame), Vec2::new(x, y)).is_some() {
                return Err(bad(format!("pedestrian {id} appears twice in frame {frame}")));
            }
        }
        if rows.is_empty() {
            return Err(RecordingError::Empty {
                path: path.to_path_buf(),
            });
        }
        let frame_step = common_step(&rows);
        let mut tracks: Vec<RecordedTrack> = Vec::new();
        let mut last: Option<(i64, i64)> = None;
        for (&(id, frame), &p) in &rows {
            let continues = last.is_some_and(|(lid, lf)| lid == id && frame - lf == frame_step);
            if !continues {
                tracks.push(RecordedTrack {
                    id,
                    frames: Vec::new(),
                    positions: Vec::new(),
                });
            }
            if let Some(t) = tracks.last_mut() {
                t.frames.push(frame);
                t.positions.push(p);
            }
            last = Some((id, frame));
        }
        Ok(Self {
            path: path.to_path_buf(),
            frame_step,
            tracks,
        })
    }

    /// Every frame in which someone is seen, increasing.
    pub fn frames(&self) -> Vec<i64> {
        let mut f: Vec<i64> = self.tracks.iter().flat_map(|t| t.frames.iter().copied()).collect();
        f.sort_unstable();
        f.dedup();
        f
    }
}

/// The most common positive frame difference between consecutive rows of one id (the smallest
/// of equally common ones); 1 when no id has two rows.
fn common_step(rows: &BTreeMap<(i64, i64), Vec2>) -> i64 {
    let mut counts: BTreeMap<i64, usize> = BTreeMap::new();
    let mut prev: Option<(i64, i64)> = None;
    for &(id, frame) in rows.keys() {
        if let Some((pid, pf)) = prev {
            if pid == id {
                *counts.entry(frame - pf).or_default() += 1;
            }
        }
        prev = Some((id, frame));
    }
    counts
        .iter()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
        .map_or(1, |(&step, _)| step)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Recording, RecordingError> {
        Recording::parse(Path::new("t.txt"), text)
    }

    #[test]
    fn tracks_are_split_by_id_and_at_gaps() {
        let r = parse(
            "10\t1.0\t0.0\t0.0\n0\t1.0\t-1.0\t0.0\n20\t1.0\t1.0\t0.0\n50\t1.0\t4.0\t0.0\n0\t2\t5\t5\n10\t2\t5\t6\n",
        )
        .unwrap();
        assert_eq!(r.frame_step, 10);
        let lens: Vec<(i64, usize)> = r.tracks.iter().map(|t| (t.id, t.frames.len())).collect();
        assert_eq!(lens, vec![(1, 3), (1, 1), (2, 2)]);
        assert_eq!(r.tracks[0].positions[0], Vec2::new(-1.0, 0.0));
        assert_eq!(r.frames(), vec![0, 10, 20, 50]);
    }

    #[test]
    fn bad_lines_name_the_line_and_what_was_expected() {
        let cases = [
            ("0 1 2\n", "expected 4 fields"),
            ("0 1 2 x\n", "y `x` is not a number"),
            ("0.5 1 2 3\n", "frame `0.5`: expected a whole number"),
            ("0 1 inf 3\n", "x `inf`: expected a finite coordinate"),
            ("0 1 2 3\n0 1 2 3\n", "pedestrian 1 appears twice in frame 0"),
        ];
        for (text, want) in cases {
            let e = parse(&format!("# header\n{text}")).unwrap_err().to_string();
            assert!(e.starts_with("t.txt:"), "{e}");
            assert!(e.contains(want), "{text:?}: {e}");
        }
        assert!(parse("0 1 2 3\n0 1 2 3\n")
            .unwrap_err()
            .to_string()
            .starts_with("t.txt:2:"));
        assert!(matches!(parse("\n# nothing\n"), Err(RecordingError::Empty { .. })));
    }
}
