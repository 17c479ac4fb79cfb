//! The band LDLᵀ of K − σM for any σ, positive definite or not, with its inertia: the number of
//! negative pivots is the number of eigenvalues below σ (Sylvester's law of inertia; Bathe
//! 1996, §11.4.3), so one factorisation both solves a shift-invert step of the spectrum slice
//! at σ and certifies how many modes lie below it (Ericsson & Ruhe 1980, spectrum slicing).
//!
//! Without pivoting, as `banded::BandLdlt` (whose factor refuses indefinite matrices): a shift
//! between two eigenvalues, well away from both, keeps the pivots of a beam's band matrix
//! bounded, and the solves are refined on the exact operator anyway (`lanczos`).

use crate::fe::assembly::BridgeSystem;
use crate::fe::banded::{half_bandwidth, ldlt_row};

/// Widest half-bandwidth factored (a beam numbered along its length has 3).
pub(super) const MAX_BAND: usize = 64;

/// L D Lᵀ = K − σM of the assembled matrices, reused from shift to shift.
#[derive(Debug, Clone)]
pub(super) struct ShiftedFactor {
    n: usize,
    b: usize,
    /// n rows of b + 1 (strictly lower band of L, then 1/dᵢ) and b zero rows, as `banded`
    rows: Vec<f64>,
    d: Vec<f64>,
    v: Vec<f64>,
    values: Vec<f64>,
    negative: usize,
    sigma: f64,
}

impl ShiftedFactor {
    /// Storage for the bridge's band; `None` when its band is too wide for a band factor.
    pub fn new(sys: &BridgeSystem) -> Option<ShiftedFactor> {
        let b = half_bandwidth(&sys.col_ptr, &sys.row_idx);
        let n = sys.size();
        (b <= MAX_BAND).then(|| ShiftedFactor {
            n,
            b,
            rows: vec![0.0; (n + b) * (b + 1)],
            d: vec![0.0; n],
            v: vec![0.0; b],
            values: vec![0.0; sys.row_idx.len()],
            negative: 0,
            sigma: f64::NAN,
        })
    }

    /// Factorise K − σM (formed as `BridgeSystem::combine` forms it, so that the count at
    /// σ = −s is 0 exactly when an SPD factor of K + sM exists) and return the number of
    /// eigenvalues ω² below σ; `None` when a pivot is not finite. An exact zero pivot (σ an
    /// eigenvalue to the last bit) counts as positive and is kept tiny, as in a Sturm count.
    pub fn factor(&mut self, sys: &BridgeSystem, sigma: f64) -> Option<usize> {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        for ((o, k), m) in self.values.iter_mut().zip(&sys.k).zip(&sys.m) {
            *o = 0.0;
            *o += 1.0 * k;
            *o += -sigma * m;
        }
        self.rows.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..n {
            for p in sys.col_ptr[j]..sys.col_ptr[j + 1] {
                let i = sys.row_idx[p];
                if i >= j {
                    self.rows[i * w + b - (i - j)] += self.values[p];
                }
            }
        }
        self.negative = 0;
        self.sigma = f64::NAN;
        for i in 0..n {
            let di = ldlt_row(&mut self.rows, &self.d, &mut self.v, i, b);
            if !di.is_finite() {
                return None;
            }
            if di < 0.0 {
                self.negative += 1;
            }
            self.d[i] = if di == 0.0 { f64::MIN_POSITIVE } else { di };
        }
        for i in 0..n {
            self.rows[i * w + b] = 1.0 / self.d[i];
        }
        self.sigma = sigma;
        Some(self.negative)
    }

    /// x ← (K − σM)⁻¹ x with the last factorisation (forward, diagonal, backward).
    pub fn solve(&self, x: &mut [f64]) {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        let f = &self.rows;
        for i in 0..n {
            let lo = i.saturating_sub(b);
            let row = &f[i * w + b - (i - lo)..i * w + b];
            let mut s = x[i];
            for (l, y) in row.iter().zip(&x[lo..i]) {
                s -= l * y;
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let hi = (i + b).min(n.saturating_sub(1));
            let mut s = x[i] * f[i * w + b];
            for k in 1..=hi - i {
                s -= f[(i + k) * w + b - k] * x[i + k];
            }
            x[i] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh::{Mesh, Section};
    use crate::model::support::Support;

    /// Between the first two eigenvalues of a pinned span (closed form π⁴EI/(ρL⁴) · k⁴) the
    /// factor counts one below and solves (K − σM) x = b to round-off of the assembled matrix.
    #[test]
    fn an_indefinite_shift_counts_and_solves() {
        let section = Section {
            ei: 2.0e10,
            mass: 5000.0,
            damping: 0.0,
            beam: Default::default(),
        };
        let l = 20.0;
        let mesh = Mesh::uniform(&[l], &[Support::Pinned, Support::Pinned], section, 32);
        let sys = BridgeSystem::assemble(&mesh);
        let l1 = (std::f64::consts::PI / l).powi(4) * 2.0e10 / 5000.0;
        let mut f = ShiftedFactor::new(&sys).unwrap();
        let sigma = 5.0 * l1;
        assert_eq!(f.factor(&sys, sigma), Some(1));
        assert_eq!(f.factor(&sys, 17.0 * l1), Some(2));
        f.factor(&sys, sigma).unwrap();
        let n = sys.size();
        let x: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin()).collect();
        let a = sys.combine(&[(1.0, &sys.k), (-sigma, &sys.m)]);
        let mut rhs = vec![0.0; n];
        sys.matvec(&a, &x, &mut rhs);
        f.solve(&mut rhs);
        let err = rhs
            .iter()
            .zip(&x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "{err}");
    }
}
