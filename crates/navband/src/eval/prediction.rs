//! The ETH/UCY pedestrian prediction benchmark: observe [`OBSERVED`] positions (3.2 s), predict
//! [`PREDICTED`] (4.8 s), under either of the two window rules in use ([`Protocol`]); ADE (mean
//! error over a window's predicted positions) and FDE (error at its last one), each averaged over
//! the scene's windows; calibration of the predicted covariance; time per prediction; and
//! leave-one-out tuning of navband's predictor.
//!
//! Several files form one scene: their windows are pooled (the published UNIV joins two files).

use crate::geom::Vec2;
use crate::obstacle::recorded::{Recording, SAMPLE_PERIOD_S};
use crate::track::predict::{AcvParams, Cov2, Predictor};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

/// Positions observed per window.
pub const OBSERVED: usize = 8;
/// Positions predicted per window.
pub const PREDICTED: usize = 12;
/// Positions in a full window.
pub const SEQUENCE: usize = OBSERVED + PREDICTED;
/// The Schöller rule keeps a clipped window with at least this many positions.
pub const SCHOELLER_MIN: usize = 10;
/// A 2-D Gaussian puts this fraction inside its 1σ ellipse (1 − e^(−1/2)).
pub const EXPECTED_1SIGMA: f64 = 0.393_469_340_287_366_6;
/// ... and this fraction inside its 2σ ellipse (1 − e^(−2)).
pub const EXPECTED_2SIGMA: f64 = 0.864_664_716_763_387_3;

/// Which windows a scene is scored on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Protocol {
    /// Schöller et al. 2020: a window starts at every position of every pedestrian, is cut at
    /// 20 positions and clipped at the track's end, and is kept with at least 10 positions
    /// (ADE over the available future positions, FDE at the last available one).
    Schoeller,
    /// Gupta et al. 2018 (Social GAN): a 20-frame window slides one frame at a time over the
    /// file's frame list; a pedestrian counts if present in all 20 frames, and a window is used
    /// only when more than one pedestrian is complete in it.
    Sgan,
}

impl Protocol {
    /// Both rules.
    pub const ALL: [Protocol; 2] = [Protocol::Schoeller, Protocol::Sgan];

    /// The rule's name as the CLI and JSON spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Schoeller => "schoeller",
            Self::Sgan => "sgan",
        }
    }
}

impl std::str::FromStr for Protocol {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::fsio::parse_named(&[("schoeller", Self::Schoeller), ("sgan", Self::Sgan)], s)
    }
}

/// A scene's windows, stored flat: window w observes `observed[w*8..]` and has `future_len[w]`
/// of the 12 positions in `future[w*12..]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Windows {
    /// Observed positions (m), [`OBSERVED`] per window.
    pub observed: Vec<Vec2>,
    /// Future positions (m), [`PREDICTED`] slots per window.
    pub future: Vec<Vec2>,
    /// How many future slots of each window are real (2..=12).
    pub future_len: Vec<u8>,
}

impl Windows {
    /// Number of windows.
    pub fn len(&self) -> usize {
        self.future_len.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.future_len.is_empty()
    }
    fn push(&mut self, seq: &[Vec2]) {
        debug_assert!(seq.len() > OBSERVED && seq.len() <= SEQUENCE);
        self.observed.extend_from_slice(&seq[..OBSERVED]);
        let fut = &seq[OBSERVED..];
        self.future.extend_from_slice(fut);
        self.future
            .extend(std::iter::repeat_n(Vec2::default(), PREDICTED - fut.len()));
        self.future_len.push(fut.len() as u8);
    }
    /// Window `w`'s observed positions.
    pub fn observed(&self, w: usize) -> &[Vec2] {
        &self.observed[w * OBSERVED..(w + 1) * OBSERVED]
    }
    /// Window `w`'s future positions (only the real ones).
    pub fn future(&self, w: usize) -> &[Vec2] {
        &self.future[w * PREDICTED..w * PREDICTED + self.future_len[w] as usize]
    }

    /// The windows of `recordings` (pooled) under `protocol`.
    pub fn of(recordings: &[Recording], protocol: Protocol) -> Self {
        let mut w = Self::default();
        for r in recordings {
            match protocol {
                Protocol::Schoeller => {
                    for t in &r.tracks {
                        for s in 0..t.positions.len() {
                            let seq = &t.positions[s..(s + SEQUENCE).min(t.positions.len())];
                            if seq.len() >= SCHOELLER_MIN {
                                w.push(seq);
                            }
                        }
                    }
                }
                Protocol::Sgan => w.add_sgan(r),
            }
        }
        w
    }

    fn add_sgan(&mut self, r: &Recording) {
        // Full 20-sample stretches of every track, by their first frame (tracks in file order).
        let mut starts: BTreeMap<i64, Vec<(usize, usize)>> = BTreeMap::new();
        for (ti, t) in r.tracks.iter().enumerate() {
            for s in 0..(t.positions.len() + 1).saturating_sub(SEQUENCE) {
                starts.entry(t.frames[s]).or_default().push((ti, s));
            }
        }
        let frames = r.frames();
        let span = (SEQUENCE as i64 - 1) * r.frame_step;
        for win in frames.windows(SEQUENCE) {
            // A pedestrian present in all 20 listed frames has them consecutive in its track,
            // so the listed frames cannot skip one of its samples.
            if win[SEQUENCE - 1] - win[0] != span {
                continue;
            }
            let Some(complete) = starts.get(&win[0]) else { continue };
            if complete.len() > 1 {
                for &(ti, s) in complete {
                    self.push(&r.tracks[ti].positions[s..s + SEQUENCE]);
                }
            }
        }
    }
}

/// The fraction of true future positions inside the predicted 1σ and 2σ ellipses, per horizon
/// step (over the windows that reach that step).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Per step 1..=12: fraction within 1σ (a calibrated Gaussian gives 0.393).
    pub within_1sigma: Vec<f64>,
    /// Per step 1..=12: fraction within 2σ (a calibrated Gaussian gives 0.865).
    pub within_2sigma: Vec<f64>,
}

/// One model's figures on one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelScore {
    /// The model's name.
    pub model: String,
    /// Its errors.
    #[serde(flatten)]
    pub errors: Errors,
    /// Wall time per window's prediction (µs), the best of several passes; machine-dependent.
    pub us_per_prediction: f64,
}

/// A scene scored under one rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneScore {
    /// The window rule.
    pub protocol: Protocol,
    /// The files pooled into the scene.
    pub files: Vec<String>,
    /// Windows scored.
    pub windows: usize,
    /// Each model's figures, in the order asked.
    pub models: Vec<ModelScore>,
}

/// A model's errors on a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Errors {
    /// Average displacement error (m).
    pub ade: f64,
    /// Final displacement error (m).
    pub fde: f64,
    /// Mean error per horizon step 1..=12 (m), over the windows that reach the step.
    pub error_by_step: Vec<f64>,
    /// Calibration of the predicted covariance; `None` for a model without one (`cvm`).
    pub calibration: Option<Calibration>,
}

/// The errors of `model` over `w`, with the calibration when the model has a covariance.
pub fn score(model: &Predictor, w: &Windows) -> Errors {
    let (mut pos, mut cov) = ([Vec2::default(); PREDICTED], [Cov2::default(); PREDICTED]);
    let (mut ade, mut fde) = (0.0, 0.0);
    let mut inside = [[0usize; PREDICTED]; 2];
    let mut reach = [0usize; PREDICTED];
    let mut by_step = [0.0; PREDICTED];
    for i in 0..w.len() {
        model.predict(w.observed(i), SAMPLE_PERIOD_S, &mut pos, &mut cov);
        let fut = w.future(i);
        let mut sum = 0.0;
        for (h, truth) in fut.iter().enumerate() {
            let e = *truth - pos[h];
            sum += e.norm();
            by_step[h] += e.norm();
            let d2 = cov[h].mahalanobis2(e);
            inside[0][h] += (d2 <= 1.0) as usize;
            inside[1][h] += (d2 <= 4.0) as usize;
            reach[h] += 1;
        }
        ade += sum / fut.len() as f64;
        fde += (fut[fut.len() - 1] - pos[fut.len() - 1]).norm();
    }
    let n = w.len().max(1) as f64;
    let per_step = |v: &[f64]| -> Vec<f64> { (0..PREDICTED).map(|h| v[h] / reach[h].max(1) as f64).collect() };
    let calibration = model.has_covariance().then(|| {
        let count = |k: usize| inside[k].map(|c| c as f64);
        Calibration {
            within_1sigma: per_step(&count(0)),
            within_2sigma: per_step(&count(1)),
        }
    });
    Errors {
        ade: ade / n,
        fde: fde / n,
        error_by_step: per_step(&by_step),
        calibration,
    }
}

/// Best wall time per window of predicting all of `w` with `model` (µs), over passes that
/// together take at least 50 ms (and at least three).
pub fn time_per_prediction(model: &Predictor, w: &Windows) -> f64 {
    if w.is_empty() {
        return 0.0;
    }
    let (mut pos, mut cov) = ([Vec2::default(); PREDICTED], [Cov2::default(); PREDICTED]);
    let (mut best, mut spent, mut passes) = (f64::INFINITY, 0.0, 0);
    while passes < 3 || spent < 0.05 {
        let t0 = Instant::now();
        for i in 0..w.len() {
            model.predict(w.observed(i), SAMPLE_PERIOD_S, &mut pos, &mut cov);
            std::hint::black_box(&pos);
        }
        let s = t0.elapsed().as_secs_f64();
        best = best.min(s);
        spent += s;
        passes += 1;
    }
    best * 1e6 / w.len() as f64
}

/// Scores `models` on the scene made of `recordings` under `protocol`.
pub fn evaluate(recordings: &[Recording], protocol: Protocol, models: &[Predictor]) -> SceneScore {
    let w = Windows::of(recordings, protocol);
    let models = models
        .iter()
        .map(|m| ModelScore {
            model: m.name().to_string(),
            errors: score(m, &w),
            us_per_prediction: time_per_prediction(m, &w),
        })
        .collect();
    SceneScore {
        protocol,
        files: recordings.iter().map(|r| r.path.display().to_string()).collect(),
        windows: w.len(),
        models,
    }
}

/// The grid [`tune_acv`] searches: smoothing window, heading-change gain, base heading diffusion
/// (rad²/s); and the covariance's velocity deviation per speed.
pub const TUNING_GRID: ([usize; 5], [f64; 5], [f64; 5], [f64; 6]) = (
    [2, 3, 4, 5, 6],
    [0.0, 0.05, 0.1, 0.2, 0.4],
    [0.0, 0.0125, 0.025, 0.05, 0.1],
    [0.03, 0.05, 0.1, 0.15, 0.2, 0.3],
);

/// The `acv` settings that minimise ADE + FDE on `w` over [`TUNING_GRID`], with the velocity
/// deviation whose mean 1σ coverage is closest to [`EXPECTED_1SIGMA`].
pub fn tune_acv(w: &Windows) -> AcvParams {
    let (windows, gains, rates, sigmas) = TUNING_GRID;
    let mut best = (f64::INFINITY, AcvParams::default());
    for &k in &windows {
        for &g in &gains {
            for &d in &rates {
                let p = AcvParams {
                    smoothing_window: k,
                    heading_change_gain: g,
                    heading_diffusion: d,
                    ..AcvParams::default()
                };
                let e = score(&Predictor::Acv(p), w);
                if e.ade + e.fde < best.0 {
                    best = (e.ade + e.fde, p);
                }
            }
        }
    }
    let mut p = best.1;
    let mut gap = f64::INFINITY;
    for &s in &sigmas {
        let trial = AcvParams {
            velocity_std_per_speed: s,
            ..p
        };
        if let Some(c) = score(&Predictor::Acv(trial), w).calibration {
            let mean = c.within_1sigma.iter().sum::<f64>() / c.within_1sigma.len() as f64;
            if (mean - EXPECTED_1SIGMA).abs() < gap {
                gap = (mean - EXPECTED_1SIGMA).abs();
                p.velocity_std_per_speed = s;
            }
        }
    }
    p
}

/// One scene's figures in a leave-one-out table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeldOut {
    /// The scene scored (its file).
    pub scene: String,
    /// The window rule.
    pub protocol: Protocol,
    /// Whether it is the scene the settings were tuned on.
    pub tuning_scene: bool,
    /// `acv` with the tuned settings: ADE, FDE (m).
    pub acv: (f64, f64),
    /// The baseline `cvm`: ADE, FDE (m).
    pub cvm: (f64, f64),
}

/// Settings tuned on one scene and scored on every scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeaveOneOut {
    /// The scene tuned on (Schöller rule).
    pub tuned_on: String,
    /// The settings found.
    pub params: AcvParams,
    /// Every scene under both rules.
    pub scores: Vec<HeldOut>,
}

/// For each recording in turn: tune `acv` on it (Schöller rule) and score those settings and the
/// baseline on every recording under both rules. Each recording is its own scene.
pub fn leave_one_out(recordings: &[Recording]) -> Vec<LeaveOneOut> {
    let windows: Vec<[Windows; 2]> = recordings
        .iter()
        .map(|r| Protocol::ALL.map(|p| Windows::of(std::slice::from_ref(r), p)))
        .collect();
    let mut out = Vec::new();
    for (ti, tune) in recordings.iter().enumerate() {
        let params = tune_acv(&windows[ti][0]);
        let mut scores = Vec::new();
        for (si, r) in recordings.iter().enumerate() {
            for (pi, protocol) in Protocol::ALL.into_iter().enumerate() {
                let w = &windows[si][pi];
                let (a, c) = (score(&Predictor::Acv(params), w), score(&Predictor::Cvm, w));
                scores.push(HeldOut {
                    scene: r.path.display().to_string(),
                    protocol,
                    tuning_scene: si == ti,
                    acv: (a.ade, a.fde),
                    cvm: (c.ade, c.fde),
                });
            }
        }
        out.push(LeaveOneOut {
            tuned_on: tune.path.display().to_string(),
            params,
            scores,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn rec(text: &str) -> Recording {
        Recording::parse(Path::new("t.txt"), text).unwrap()
    }

    /// Two people walking straight for `n` samples from frame 0, a third from frame 100.
    fn walkers(n: usize) -> String {
        let mut s = String::new();
        for i in 0..n {
            let f = 10 * i;
            s += &format!("{f} 1 {} 0\n{f} 2 {} 1\n", 0.4 * i as f64, -0.4 * i as f64);
            s += &format!("{} 3 0 {}\n", f + 100, 0.5 * i as f64);
        }
        s
    }

    #[test]
    fn window_rules_count_as_documented() {
        let r = rec(&walkers(25));
        // Schöller: every start with at least 10 positions left: 25 - 10 + 1 = 16 per person.
        let s = Windows::of(std::slice::from_ref(&r), Protocol::Schoeller);
        assert_eq!(s.len(), 3 * 16);
        assert_eq!(s.future_len.iter().filter(|&&l| l == 12).count(), 3 * 6);
        // Social GAN: persons 1 and 2 share frames 0..240; person 3 is alone from 250 on and
        // together with them in 100..240 (only 15 frames). Full 20-frame spans of 1 and 2
        // start at 0..=50: 6 windows of 2 people; person 3 never shares a full window.
        let g = Windows::of(std::slice::from_ref(&r), Protocol::Sgan);
        assert_eq!(g.len(), 12);
        assert_eq!(g.observed(0)[1], Vec2::new(0.4, 0.0));
        // Straight lines at constant speed: the baseline is exact.
        let e = score(&Predictor::Cvm, &g);
        assert!(e.ade < 1e-12 && e.fde < 1e-12 && e.calibration.is_none());
        assert!(e.error_by_step.iter().all(|&x| x < 1e-12));
        let two = Windows::of(&[r.clone(), r], Protocol::Sgan);
        assert_eq!(two.len(), 24, "files pool their windows");
    }

    #[test]
    fn calibration_is_reported_per_step() {
        let r = rec(&walkers(25));
        let w = Windows::of(std::slice::from_ref(&r), Protocol::Schoeller);
        let cal = score(&Predictor::Acv(AcvParams::default()), &w).calibration.unwrap();
        assert_eq!(cal.within_1sigma.len(), PREDICTED);
        assert!(cal
            .within_1sigma
            .iter()
            .zip(&cal.within_2sigma)
            .all(|(a, b)| (0.0..=1.0).contains(a) && a <= b));
        assert_eq!("sgan".parse::<Protocol>(), Ok(Protocol::Sgan));
        assert!("eth".parse::<Protocol>().is_err());
    }
}
