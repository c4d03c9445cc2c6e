//! Order statistics of measured samples (cycle times, errors): the one percentile rule every
//! report and benchmark uses.

use serde::{Deserialize, Deserializer, Serialize};

/// The `p`-quantile (0 ≤ p ≤ 1) of ascending `sorted` samples: the sample at the nearest rank
/// round((n − 1) · p); 0 for no samples.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((sorted.len() - 1) as f64 * p.clamp(0.0, 1.0)).round() as usize;
    sorted[k]
}

/// Reads a number written by serde_json, where NaN becomes `null`, back as NaN.
pub fn nan_from_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Median, 90th and 99th percentile and largest of a set of times (ms).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
pub struct Summary {
    /// Median.
    #[serde(deserialize_with = "nan_from_null")]
    pub median: f64,
    /// 90th percentile.
    #[serde(deserialize_with = "nan_from_null")]
    pub p90: f64,
    /// 99th percentile.
    #[serde(deserialize_with = "nan_from_null")]
    pub p99: f64,
    /// Largest.
    #[serde(deserialize_with = "nan_from_null")]
    pub max: f64,
}

impl Summary {
    /// The summary of `samples` in any order (sorted here; NaN sorts last).
    pub fn of(samples: &[f64]) -> Self {
        let mut s = samples.to_vec();
        s.sort_by(f64::total_cmp);
        Self {
            median: percentile(&s, 0.5),
            p90: percentile(&s, 0.9),
            p99: percentile(&s, 0.99),
            max: s.last().copied().unwrap_or(0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let s: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(percentile(&s, 0.5), 50.0);
        assert_eq!(percentile(&s, 0.9), 90.0);
        assert_eq!(percentile(&[3.0, 1.0][..1], 0.99), 3.0);
        assert_eq!(percentile(&[], 0.5), 0.0);
        let m = Summary::of(&[5.0, 1.0, 3.0, 2.0, 4.0]);
        assert_eq!((m.median, m.p90, m.max), (3.0, 5.0, 5.0));
    }
}
