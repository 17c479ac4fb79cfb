//! Sturm counts of K φ = λ M φ: the number of eigenvalues below λ is the number of negative
//! pivots of L D Lᵀ = K − λM (Sylvester's law of inertia; Bathe 1996, §11.4.3, the Sturm
//! sequence check). One band LDLᵀ without pivoting, n b² multiply-adds, no iteration on
//! vectors, so clustered eigenvalues (N equal spans: N nearly equal lowest frequencies) are
//! counted and bracketed as easily as separated ones.

use super::shifted_factor::ShiftedFactor;
use crate::fe::assembly::BridgeSystem;

/// Bisection steps at most (halving from the bracket to double precision takes ~60).
const MAX_STEPS: usize = 200;

/// Counts eigenvalues of the assembled bridge below a value.
pub struct Sturm<'a> {
    sys: &'a BridgeSystem,
    factor: ShiftedFactor,
}

impl<'a> Sturm<'a> {
    /// `None` when the pattern's band is too wide for a band factor.
    pub fn new(sys: &'a BridgeSystem) -> Option<Sturm<'a>> {
        ShiftedFactor::new(sys).map(|factor| Sturm { sys, factor })
    }

    /// The number of eigenvalues ω² below `lambda` (rad²/s²) of the matrices as assembled
    /// (K − λM formed as `BridgeSystem::combine` forms it, so an SPD factor of K + σM fails
    /// exactly when the count at −σ is not 0); `None` when a pivot is not finite.
    pub fn count_below(&mut self, lambda: f64) -> Option<usize> {
        self.factor.factor(self.sys, lambda)
    }

    /// The `k`-th lowest eigenvalue ω² (from 1), by bisection on counts to a relative width
    /// `rel`, from a bracket grown by doubling from `start` > 0 (`None`: a pivot not finite, or
    /// fewer than k eigenvalues found below the largest double).
    pub fn eigenvalue(&mut self, k: usize, start: f64, rel: f64) -> Option<f64> {
        if self.count_below(0.0)? >= k {
            return Some(0.0);
        }
        let (mut lo, mut hi) = (0.0, start);
        while self.count_below(hi)? < k {
            lo = hi;
            hi *= 2.0;
            if !hi.is_finite() {
                return None;
            }
        }
        for _ in 0..MAX_STEPS {
            if hi - lo <= rel * hi {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if self.count_below(mid)? >= k {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh::{Mesh, Section};
    use crate::model::support::Support;

    /// N equal pinned spans: the first pass band holds exactly N eigenvalues, from the single
    /// span's pinned–pinned one (the lowest, all spans in antiphase) towards its fixed–fixed
    /// one (zero slope at every inner support; pinned–fixed for N = 2), and the second band
    /// starts at two half-waves a span, 16 times the first.
    #[test]
    fn equal_spans_count_their_cluster_exactly() {
        let (ei, m, l, spans) = (2.0e10, 5000.0, 20.0, 40);
        let section = Section {
            ei,
            mass: m,
            damping: 0.0,
            beam: Default::default(),
        };
        let supports = vec![Support::Pinned; spans + 1];
        let mesh = Mesh::uniform(&vec![l; spans], &supports, section, 16);
        let sys = BridgeSystem::assemble(&mesh);
        let mut st = Sturm::new(&sys).unwrap();
        let pp = (std::f64::consts::PI / l).powi(4) * ei / m;
        let ff = (4.730_040_744_862_704 / l).powi(4) * ei / m;
        assert_eq!(st.count_below(0.999 * pp), Some(0));
        assert_eq!(st.count_below(1.001 * pp), Some(1));
        assert_eq!(st.count_below(1.001 * ff), Some(spans));
        assert_eq!(st.count_below(0.999 * 16.0 * pp), Some(spans));
        assert!(st.count_below(1.001 * 16.0 * pp).unwrap() > spans);
        let l1 = st.eigenvalue(1, 1.0, 1e-12).unwrap();
        // 16 elements a span: the FE's ω² is high by about 1e-6
        assert!(l1 > pp && (l1 / pp - 1.0).abs() < 1e-5, "{l1} vs {pp}");
    }
}
