//! βᵢL, the roots of the frequency equations of a uniform single-span Euler–Bernoulli beam
//! (Blevins, *Formulas for Natural Frequency and Mode Shape*, 1979, Table 8-1), and the
//! bisection that finds them. The closed-form frequencies and the exact eigenfunctions of the
//! modal basis both take their roots from here.

use std::f64::consts::PI;

/// A frequency equation of the classical end conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrequencyEquation {
    /// sin λ = 0 (pinned–pinned): λ = iπ
    Sine,
    /// cos λ cosh λ = 1 (fixed–fixed, free–free elastic modes): root near (i + ½)π
    CosCosh,
    /// cos λ cosh λ = −1 (fixed–free): root near (i − ½)π
    CosCoshNegative,
    /// tan λ = tanh λ (fixed–pinned, pinned–free elastic modes): root near (i + ¼)π
    TanTanh,
}

impl FrequencyEquation {
    /// The bracket of λᵢ = βᵢL, i = 1, 2, …, bisected from one holding exactly one root.
    /// The equations are written to stay finite for high modes: cos λ ∓ 1/cosh λ = 0,
    /// sin λ − cos λ tanh λ = 0. `Sine` is exact: lo = hi = iπ.
    pub fn root(&self, i: usize) -> Bracket {
        let n = i as f64;
        match self {
            Self::Sine => Bracket {
                lo: n * PI,
                hi: n * PI,
                f_lo: 0.0,
                f_hi: 0.0,
            },
            Self::CosCosh => bisect(
                |l| l.cos() - 1.0 / l.cosh(),
                (n + 0.25) * PI,
                (n + 0.75) * PI,
            ),
            Self::CosCoshNegative => bisect(|l| l.cos() + 1.0 / l.cosh(), (n - 1.0) * PI, n * PI),
            Self::TanTanh => bisect(|l| l.sin() - l.cos() * l.tanh(), n * PI, (n + 0.5) * PI),
        }
    }
}

/// A bracket [lo, hi] with a sign change of f, shrunk by bisection until it cannot shrink
/// further in f64 (or collapsed onto an exact zero met on the way).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    pub lo: f64,
    pub hi: f64,
    pub f_lo: f64,
    pub f_hi: f64,
}

impl Bracket {
    /// The end with the smaller |f|: the eigenfunctions' root.
    pub fn best(&self) -> f64 {
        if self.f_lo.abs() <= self.f_hi.abs() {
            self.lo
        } else {
            self.hi
        }
    }

    /// The midpoint: the closed-form frequencies' root (the two picks differ in the last bit
    /// at most; each caller keeps its own so that no recorded number moves).
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }
}

/// Bisect `f` on (a, b), given a sign change.
pub fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> Bracket {
    let mut fa = f(a);
    let mut fb = f(b);
    debug_assert!(fa * fb <= 0.0, "bracket [{a}, {b}] holds no sign change");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = f(m);
        if fm == 0.0 {
            return Bracket {
                lo: m,
                hi: m,
                f_lo: 0.0,
                f_hi: 0.0,
            };
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
            fb = fm;
        }
    }
    Bracket {
        lo: a,
        hi: b,
        f_lo: fa,
        f_hi: fb,
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    /// The old midpoint rule of closed_form.rs, to show the merge changes no root.
    fn midpoint(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
        let mut flo = f(lo);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let fm = f(mid);
            if (fm < 0.0) == (flo < 0.0) {
                lo = mid;
                flo = fm;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The bracket's midpoint is the old closed-form rule, to the bit.
    #[test]
    fn midpoint_is_the_closed_form_rule() {
        for i in 1..200 {
            let n = i as f64;
            for (eq, f, lo, hi) in [
                (
                    FrequencyEquation::CosCosh,
                    (|l: f64| l.cos() - 1.0 / l.cosh()) as fn(f64) -> f64,
                    (n + 0.25) * PI,
                    (n + 0.75) * PI,
                ),
                (
                    FrequencyEquation::CosCoshNegative,
                    |l: f64| l.cos() + 1.0 / l.cosh(),
                    (n - 1.0) * PI,
                    n * PI,
                ),
                (
                    FrequencyEquation::TanTanh,
                    |l: f64| l.sin() - l.cos() * l.tanh(),
                    n * PI,
                    (n + 0.5) * PI,
                ),
            ] {
                assert_eq!(eq.root(i).midpoint(), midpoint(f, lo, hi), "{eq:?} {i}");
                let r = eq.root(i).best();
                assert!(f(r).abs() <= f(r - r * 1e-15).abs().max(f(r + r * 1e-15).abs()));
            }
        }
        assert_eq!(FrequencyEquation::Sine.root(3).best(), 3.0 * PI);
    }
}
