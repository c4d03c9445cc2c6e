//! The band's linear algebra: a symmetric banded matrix (lower half stored) with a banded
//! Cholesky solve, O(n · b²). Every TEB term couples at most three consecutive poses, so the
//! Gauss-Newton matrix has half-bandwidth 10 in the interleaved variable order.

/// Half-bandwidth of the TEB normal matrix.
pub const BANDWIDTH: usize = 10;

/// A symmetric n x n matrix with entries only within `BANDWIDTH` of the diagonal.
#[derive(Debug, Clone, Default)]
pub struct BandMatrix {
    n: usize,
    /// Row i, column j <= i, at i * (B + 1) + (i - j).
    data: Vec<f64>,
}

impl BandMatrix {
    /// Resizes to n x n and zeroes, keeping the allocation.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        self.data.clear();
        self.data.resize(n * (BANDWIDTH + 1), 0.0);
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Adds `v` at (i, j), j <= i, i - j <= BANDWIDTH.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(j <= i && i - j <= BANDWIDTH);
        self.data[i * (BANDWIDTH + 1) + (i - j)] += v;
    }

    /// Entry (i, j), j <= i.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if i - j > BANDWIDTH {
            0.0
        } else {
            self.data[i * (BANDWIDTH + 1) + (i - j)]
        }
    }

    #[inline]
    fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i * (BANDWIDTH + 1) + (i - j)] = v;
    }

    /// Copies `other` into `self`, reusing the allocation.
    pub fn copy_from(&mut self, other: &BandMatrix) {
        self.n = other.n;
        self.data.clear();
        self.data.extend_from_slice(&other.data);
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
        // Row r holds L[r][r - t] at data[r * W + t], t = 0..=BANDWIDTH; the dot products below
        // run over contiguous slices of two rows.
        for j in 0..n {
            let (head, tail) = self.data.split_at_mut((j + 1) * W);
            let row_j = &mut head[j * W..];
            let cnt = BANDWIDTH.min(j);
            let diag = row_j[0] - row_j[1..=cnt].iter().map(|l| l * l).sum::<f64>();
            if !(diag > 0.0) {
                return false;
            }
            let diag = diag.sqrt();
            row_j[0] = diag;
            let inv = 1.0 / diag;
            let row_j = &*row_j;
            for m in 1..W.min(n - j) {
                let row_i = &mut tail[(m - 1) * W..m * W];
                let cnt = (BANDWIDTH - m).min(j);
                let dot: f64 = row_i[m + 1..=m + cnt]
                    .iter()
                    .zip(&row_j[1..=cnt])
                    .map(|(a, b)| a * b)
                    .sum();
                row_i[m] = (row_i[m] - dot) * inv;
            }
        }
        true
    }

    /// Solves L Lᵀ x = b in place after [`Self::cholesky`].
    pub fn solve(&self, x: &mut [f64]) {
        const W: usize = BANDWIDTH + 1;
        let n = self.n;
        let d = &self.data;
        for i in 0..n {
            let row = &d[i * W..(i + 1) * W];
            let cnt = BANDWIDTH.min(i);
            let dot: f64 = row[1..=cnt]
                .iter()
                .zip(x[i - cnt..i].iter().rev())
                .map(|(a, b)| a * b)
                .sum();
            x[i] = (x[i] - dot) / row[0];
        }
        for i in (0..n).rev() {
            let cnt = BANDWIDTH.min(n - 1 - i);
            let mut s = x[i];
            for m in 1..=cnt {
                s -= d[(i + m) * W + m] * x[i + m];
            }
            x[i] = s / d[i * W];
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
