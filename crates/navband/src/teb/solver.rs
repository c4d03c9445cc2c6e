//! The band's linear algebra: a symmetric banded matrix (lower half stored) with a banded
//! Cholesky solve, O(n · b²). Every TEB term couples at most three consecutive poses, so the
//! Gauss-Newton matrix has half-bandwidth 10 in the interleaved variable order.

/// Half-bandwidth of the TEB normal matrix.
pub const BANDWIDTH: usize = 10;

/// A symmetric n x n matrix with entries only within `BANDWIDTH` of the diagonal.
#[derive(Debug, Clone, Default)]
pub struct BandMatrix {
    n: usize,
    /// Row i holds columns i - t, t = 0..=B, at rows[i][t].
    rows: Vec<[f64; BANDWIDTH + 1]>,
}

impl BandMatrix {
    /// Resizes to n x n and zeroes, keeping the allocation.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.rows.clear();
        self.rows.resize(n, [0.0; BANDWIDTH + 1]);
    }

    /// Dimension.
    #[cfg_attr(not(feature = "internals"), allow(dead_code))]
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Adds `v` at (i, j), j <= i, i - j <= BANDWIDTH.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(j <= i && i - j <= BANDWIDTH);
        self.rows[i][i - j] += v;
    }

    /// Entry (i, j), j <= i.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if i - j > BANDWIDTH {
            0.0
        } else {
            self.rows[i][i - j]
        }
    }

    #[inline]
    fn set(&mut self, i: usize, j: usize, v: f64) {
        self.rows[i][i - j] = v;
    }

    /// Copies `other` into `self`, reusing the allocation.
    pub fn copy_from(&mut self, other: &BandMatrix) {
        self.n = other.n;
        self.rows.clear();
        self.rows.extend_from_slice(&other.rows);
    }

    /// Sets the diagonal to `base · (1 + λ) + λ · 1e-6` (Levenberg-Marquardt damping of the
    /// undamped diagonal `base`).
    pub fn damp(&mut self, base: &[f64], lambda: f64) {
        for (i, &b) in base.iter().enumerate() {
            self.set(i, i, b * (1.0 + lambda) + lambda * 1e-6);
        }
    }

    /// Makes variable i fixed: its row and column become the identity's.
    pub fn fix(&mut self, i: usize) {
        for j in i.saturating_sub(BANDWIDTH)..=i {
            self.set(i, j, 0.0);
        }
        for r in i + 1..(i + BANDWIDTH + 1).min(self.n) {
            self.set(r, i, 0.0);
        }
        self.set(i, i, 1.0);
    }

    /// Factorises in place (L Lᵀ); false when not positive definite.
    pub fn cholesky(&mut self) -> bool {
        const W: usize = BANDWIDTH + 1;
        let n = self.n;
        // Row r holds L[r][r - t] at rows[r][t]. Entries left of column 0 stay zero (nothing
        // writes them), so every dot product runs over the full, fixed width: the loops unroll.
        let rows = &mut self.rows[..];
        for j in 0..n {
            let (head, tail) = rows.split_at_mut(j + 1);
            let row_j = &mut head[j];
            let diag = row_j[0] - row_j[1..].iter().map(|l| l * l).sum::<f64>();
            if !(diag > 0.0) {
                return false;
            }
            let diag = diag.sqrt();
            row_j[0] = diag;
            let inv = 1.0 / diag;
            let row_j = &*row_j;
            if let Some(block) = tail.first_chunk_mut::<BANDWIDTH>() {
                // All BANDWIDTH rows below exist: constant trip counts, fully unrolled.
                for (m, row_i) in (1..W).zip(block.iter_mut()) {
                    let mut dot = 0.0;
                    for t in 1..W - m {
                        dot += row_i[m + t] * row_j[t];
                    }
                    row_i[m] = (row_i[m] - dot) * inv;
                }
            } else {
                for (m, row_i) in (1..W).zip(tail.iter_mut()) {
                    let mut dot = 0.0;
                    for t in 1..W - m {
                        dot += row_i[m + t] * row_j[t];
                    }
                    row_i[m] = (row_i[m] - dot) * inv;
                }
            }
        }
        true
    }

    /// Solves L Lᵀ x = b in place after [`Self::cholesky`].
    pub fn solve(&self, x: &mut [f64]) {
        const W: usize = BANDWIDTH + 1;
        let n = self.n;
        let rows = &self.rows[..];
        for i in 0..n {
            let row = &rows[i];
            let mut s = x[i];
            if i >= BANDWIDTH {
                let prev = x[..i].last_chunk::<BANDWIDTH>().unwrap_or(&[0.0; BANDWIDTH]);
                for t in 1..W {
                    s -= row[t] * prev[BANDWIDTH - t];
                }
            } else {
                for t in 1..=i {
                    s -= row[t] * x[i - t];
                }
            }
            x[i] = s / row[0];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            if let (Some(next), Some(block)) = (
                x[i + 1..].first_chunk::<BANDWIDTH>(),
                rows[i + 1..].first_chunk::<BANDWIDTH>(),
            ) {
                for m in 1..W {
                    s -= block[m - 1][m] * next[m - 1];
                }
            } else {
                for m in 1..n - i {
                    s -= rows[i + m][m] * x[i + m];
                }
            }
            x[i] = s / rows[i][0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn banded_cholesky_matches_a_dense_solve() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let n = 60;
        let mut m = BandMatrix::default();
        m.reset(n);
        let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in i.saturating_sub(BANDWIDTH)..=i {
                let v: f64 = if i == j {
                    20.0 + rng.random_range(0.0..1.0)
                } else {
                    rng.random_range(-1.0..1.0)
                };
                m.add(i, j, v);
                dense[(i, j)] = v;
                dense[(j, i)] = v;
            }
        }
        m.fix(7);
        for j in 0..n {
            dense[(7, j)] = 0.0;
            dense[(j, 7)] = 0.0;
        }
        dense[(7, 7)] = 1.0;
        let rhs: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let want = dense
            .clone()
            .cholesky()
            .unwrap()
            .solve(&nalgebra::DVector::from_vec(rhs.clone()));
        assert!(m.cholesky());
        let mut x = rhs;
        m.solve(&mut x);
        for i in 0..n {
            assert!((x[i] - want[i]).abs() < 1e-10);
        }
    }
}
