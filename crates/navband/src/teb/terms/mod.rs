//! Cost terms of the band, one file each. A term computes a residual r and its Jacobian over a
//! few variables and hands them to a [`Sink`], which accumulates cost = Σ r², the gradient Jᵀr
//! and the banded Gauss-Newton matrix JᵀJ. Variables: pose k is (x, y, θ) at 4k, 4k+1, 4k+2,
//! interval k is ΔT_k at 4k+3.

pub mod acceleration;
pub mod costmap;
pub mod dynamic_obstacle;
pub mod kinematics;
pub mod obstacle;
pub mod path;
pub mod time_optimal;
pub mod velocity;

use super::solver::BandMatrix;

/// Index of pose k's x.
#[inline]
pub const fn px(k: usize) -> usize {
    4 * k
}
/// Index of interval k's ΔT.
#[inline]
pub const fn pdt(k: usize) -> usize {
    4 * k + 3
}

/// Where residuals go: the cost, and with a matrix the gradient and JᵀJ.
pub struct Sink<'a> {
    /// Σ r².
    pub cost: f64,
    /// JᵀJ (banded) and Jᵀr, or None when only the cost is wanted.
    pub lin: Option<(&'a mut BandMatrix, &'a mut [f64])>,
}

impl Sink<'_> {
    /// Adds residual `r` with Jacobian entries `jac[i]` = ∂r/∂z[idx[i]].
    #[inline]
    pub fn add<const M: usize>(&mut self, r: f64, idx: [usize; M], jac: [f64; M]) {
        self.cost += r * r;
        if let Some((h, g)) = self.lin.as_mut() {
            for a in 0..M {
                if jac[a] == 0.0 {
                    continue;
                }
                g[idx[a]] += jac[a] * r;
                for b in 0..M {
                    if idx[b] <= idx[a] {
                        h.add(idx[a], idx[b], jac[a] * jac[b]);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod fd {
    //! Finite-difference check of a term's Jacobian.

    /// Checks that `jac` matches central differences of `f` at `z` (relative 1e-5).
    pub fn check<const M: usize>(f: impl Fn(&[f64; M]) -> f64, z: [f64; M], jac: [f64; M], what: &str) {
        let h = 1e-6;
        for i in 0..M {
            let (mut a, mut b) = (z, z);
            a[i] += h;
            b[i] -= h;
            let num = (f(&a) - f(&b)) / (2.0 * h);
            assert!(
                (num - jac[i]).abs() <= 1e-5 * (1.0 + num.abs()),
                "{what}: d/dz[{i}] analytic {} vs numeric {num}",
                jac[i]
            );
        }
    }
}
