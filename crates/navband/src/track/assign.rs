//! Optimal assignment (Hungarian / Kuhn-Munkres with potentials, O(n² m)) of rows to columns of
//! a rectangular cost matrix, rows <= columns; the tracker runs it per gated cluster.

/// Reusable buffers of the assignment.
#[derive(Debug, Default)]
pub struct Assignment {
    u: Vec<f64>,
    v: Vec<f64>,
    p: Vec<usize>,
    way: Vec<usize>,
    minv: Vec<f64>,
    used: Vec<bool>,
}

impl Assignment {
    /// For a `rows` x `cols` row-major cost matrix with `rows <= cols`, writes into `out[r]` the
    /// column given to row r, minimising the total cost.
    pub fn solve(&mut self, cost: &[f64], rows: usize, cols: usize, out: &mut Vec<usize>) {
        assert!(
            rows <= cols && cost.len() == rows * cols,
            "assignment needs rows <= cols"
        );
        let (n, m) = (rows, cols);
        let reset = |v: &mut Vec<f64>, len: usize| {
            v.clear();
            v.resize(len, 0.0);
        };
        reset(&mut self.u, n + 1);
        reset(&mut self.v, m + 1);
        self.p.clear();
        self.p.resize(m + 1, 0);
        self.way.clear();
        self.way.resize(m + 1, 0);
        for i in 1..=n {
            self.p[0] = i;
            let mut j0 = 0;
            self.minv.clear();
            self.minv.resize(m + 1, f64::INFINITY);
            self.used.clear();
            self.used.resize(m + 1, false);
            loop {
                self.used[j0] = true;
                let i0 = self.p[j0];
                let mut delta = f64::INFINITY;
                let mut j1 = 0;
                for j in 1..=m {
                    if !self.used[j] {
                        let cur = cost[(i0 - 1) * m + (j - 1)] - self.u[i0] - self.v[j];
                        if cur < self.minv[j] {
                            self.minv[j] = cur;
                            self.way[j] = j0;
                        }
                        if self.minv[j] < delta {
                            delta = self.minv[j];
                            j1 = j;
                        }
                    }
                }
                for j in 0..=m {
                    if self.used[j] {
                        self.u[self.p[j]] += delta;
                        self.v[j] -= delta;
                    } else {
                        self.minv[j] -= delta;
                    }
                }
                j0 = j1;
                if self.p[j0] == 0 {
                    break;
                }
            }
            loop {
                let j1 = self.way[j0];
                self.p[j0] = self.p[j1];
                j0 = j1;
                if j0 == 0 {
                    break;
                }
            }
        }
        out.clear();
        out.resize(n, usize::MAX);
        for j in 1..=m {
            if self.p[j] != 0 {
                out[self.p[j] - 1] = j - 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute(cost: &[f64], n: usize, m: usize) -> f64 {
        fn rec(cost: &[f64], n: usize, m: usize, r: usize, used: &mut Vec<bool>) -> f64 {
            if r == n {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for c in 0..m {
                if !used[c] {
                    used[c] = true;
                    best = best.min(cost[r * m + c] + rec(cost, n, m, r + 1, used));
                    used[c] = false;
                }
            }
            best
        }
        rec(cost, n, m, 0, &mut vec![false; m])
    }

    #[test]
    fn optimal_on_random_matrices() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let mut a = Assignment::default();
        let mut out = Vec::new();
        for _ in 0..200 {
            let n = rng.random_range(1..=5);
            let m = rng.random_range(n..=6);
            let cost: Vec<f64> = (0..n * m).map(|_| rng.random_range(0.0..10.0)).collect();
            a.solve(&cost, n, m, &mut out);
            let total: f64 = (0..n).map(|r| cost[r * m + out[r]]).sum();
            assert!((total - brute(&cost, n, m)).abs() < 1e-9);
            let mut cols = out.clone();
            cols.sort();
            cols.dedup();
            assert_eq!(cols.len(), n, "each row gets its own column");
        }
    }
}
