//! Exact Euler–Bernoulli eigenfunctions of a uniform single-span beam.
//!
//! The clamped-left families use the classical mode shape
//! (Blevins, *Formulas for Natural Frequency and Mode Shape*, 1979, Table 8-1)
//!
//! ```text
//! φ(x) = cosh βx − cos βx − σ (sinh βx − sin βx),   β = λ/L,
//! ```
//!
//! which cancels catastrophically for large βx. It is evaluated here as
//!
//! ```text
//! φ(x) = A e^{β(x−L)} + B e^{−βx} − cos βx + σ sin βx,
//! A = ½(1 − σ) e^{λ},   B = ½(1 + σ),
//! ```
//!
//! with (1 − σ)e^{λ} obtained in closed form (no cancellation, no overflow),
//! so every exponential has a non-positive argument and every term is O(1)
//! for any mode number. With this σ the Table 8-1 shapes satisfy
//! ∫₀ᴸ φ² dx = L (Blevins 1979, §8.2), hence the factor 1/√L.

use std::f64::consts::PI;

/// End conditions of a single-span beam, left end (x = 0) first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeFamily {
    /// Hinged at both ends.
    PinnedPinned,
    /// Clamped at both ends.
    FixedFixed,
    /// Clamped at x = 0, free at x = L (cantilever).
    FixedFree,
    /// Clamped at x = 0, hinged at x = L (propped cantilever).
    FixedPinned,
}

impl ModeFamily {
    /// βᵢL, i = 1, 2, … (roots: iπ; cos λ cosh λ = 1; cos λ cosh λ = −1; tan λ = tanh λ),
    /// from `reference::beta_l` (Blevins 1979, Table 8-1): the end of the bisected bracket
    /// with the smaller residual.
    pub fn lambda(&self, i: usize) -> f64 {
        use crate::reference::beta_l::FrequencyEquation::*;
        assert!(i >= 1, "mode numbers start at 1");
        let eq = match self {
            Self::PinnedPinned => return i as f64 * PI,
            Self::FixedFixed => CosCosh,
            Self::FixedFree => CosCoshNegative,
            Self::FixedPinned => TanTanh,
        };
        eq.root(i).best()
    }

    /// [φ, φ', φ''] of mode i at x ∈ [0, L], normalised so that ∫₀ᴸ φᵢ² dx = 1
    /// (for PinnedPinned exactly φ = √(2/L) sin(iπx/L), the seed paper's eq. 24).
    ///
    /// Solves for the root on every call; use [`ModeShape`] for repeated evaluation.
    #[cfg(test)]
    pub fn eval(&self, i: usize, x: f64, length: f64) -> [f64; 3] {
        let [w, w1, w2, _] = ModeShape::new(*self, i, length).derivatives(x);
        [w, w1, w2]
    }
}

/// One mode with its root and coefficients precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeShape {
    family: ModeFamily,
    lambda: f64,
    length: f64,
    /// ½(1 − σ)e^{λ}.
    a: f64,
    /// ½(1 + σ).
    b: f64,
    sigma: f64,
    /// Normalisation factor: √(2/L) (pinned–pinned) or 1/√L.
    scale: f64,
}

impl ModeShape {
    /// Mode i (≥ 1) of `family` on a span of `length`.
    pub fn new(family: ModeFamily, i: usize, length: f64) -> Self {
        assert!(
            length > 0.0 && length.is_finite(),
            "length must be positive"
        );
        let lambda = family.lambda(i);
        let e = (-lambda).exp();
        let (s, c) = lambda.sin_cos();
        // (1 − σ)e^{λ}, from σ as given per family (Blevins 1979, Table 8-1):
        //  fixed–fixed:  σ = (cosh λ − cos λ)/(sinh λ − sin λ)   [φ(L) = 0]
        //  fixed–free:   σ = (cosh λ + cos λ)/(sinh λ + sin λ)   [φ''(L) = 0]
        //  fixed–pinned: σ = (cosh λ − cos λ)/(sinh λ − sin λ) = coth λ  (tan λ = tanh λ)
        // using sinh λ − cosh λ = −e^{−λ} and sinh λ = ½e^{λ}(1 − e^{−2λ}).
        let one_minus_sigma_e = match family {
            ModeFamily::PinnedPinned => 0.0,
            ModeFamily::FixedFixed => 2.0 * (c - s - e) / (1.0 - e * e - 2.0 * s * e),
            ModeFamily::FixedFree => 2.0 * (s - c - e) / (1.0 - e * e + 2.0 * s * e),
            ModeFamily::FixedPinned => -2.0 * e / (1.0 - e * e),
        };
        let one_minus_sigma = one_minus_sigma_e * e;
        let scale = match family {
            ModeFamily::PinnedPinned => (2.0 / length).sqrt(),
            _ => 1.0 / length.sqrt(),
        };
        Self {
            family,
            lambda,
            length,
            a: 0.5 * one_minus_sigma_e,
            b: 1.0 - 0.5 * one_minus_sigma,
            sigma: 1.0 - one_minus_sigma,
            scale,
        }
    }

    /// Wavenumber β = λ/L (ω = β² √(EI/m)).
    pub fn beta(&self) -> f64 {
        self.lambda / self.length
    }

    /// [φ, φ', φ''] at x ∈ [0, L].
    #[cfg(test)]
    pub fn eval(&self, x: f64) -> [f64; 3] {
        let [w, w1, w2, _] = self.derivatives(x);
        [w, w1, w2]
    }

    /// [φ, φ', φ'', φ'''] at x ∈ [0, L].
    pub fn derivatives(&self, x: f64) -> [f64; 4] {
        let beta = self.beta();
        let bx = self.lambda * x / self.length;
        let (s, c) = bx.sin_cos();
        let n = self.scale;
        let (n1, n2, n3) = (n * beta, n * beta * beta, n * beta * beta * beta);
        if self.family == ModeFamily::PinnedPinned {
            return [n * s, n1 * c, -n2 * s, -n3 * c];
        }
        let ep = self.a * (self.lambda * (x - self.length) / self.length).exp();
        let em = self.b * (-bx).exp();
        let sg = self.sigma;
        [
            n * (ep + em - c + sg * s),
            n1 * (ep - em + s + sg * c),
            n2 * (ep + em + c - sg * s),
            n3 * (ep - em - s - sg * c),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CLAMPED: [ModeFamily; 3] = [
        ModeFamily::FixedFixed,
        ModeFamily::FixedFree,
        ModeFamily::FixedPinned,
    ];
    const ALL: [ModeFamily; 4] = [
        ModeFamily::PinnedPinned,
        ModeFamily::FixedFixed,
        ModeFamily::FixedFree,
        ModeFamily::FixedPinned,
    ];

    /// n-point Gauss–Legendre nodes/weights on [−1, 1] (Newton on Pₙ).
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        (1..=n)
            .map(|k| {
                let mut x = (PI * (k as f64 - 0.25) / (n as f64 + 0.5)).cos();
                let mut dp = 0.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for j in 2..=n {
                        let jf = j as f64;
                        let p2 = ((2.0 * jf - 1.0) * x * p1 - (jf - 1.0) * p0) / jf;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// Composite 20-point Gauss–Legendre over `m` equal panels of [0, L].
    fn integrate(f: impl Fn(f64) -> f64, length: f64, m: usize) -> f64 {
        let gl = gauss_legendre(20);
        let h = length / m as f64;
        (0..m)
            .map(|p| {
                let mid = (p as f64 + 0.5) * h;
                gl.iter()
                    .map(|&(t, w)| w * f(mid + 0.5 * h * t))
                    .sum::<f64>()
                    * 0.5
                    * h
            })
            .sum()
    }

    #[test]
    fn roots_match_tables_and_asymptotics() {
        let tab = [
            (ModeFamily::FixedFixed, [4.7300407, 7.8532046, 10.9956078]),
            (ModeFamily::FixedFree, [1.8751041, 4.6940911, 7.8547574]),
            (ModeFamily::FixedPinned, [3.9266023, 7.0685827, 10.2101761]),
        ];
        for (fam, vals) in tab {
            for (k, v) in vals.iter().enumerate() {
                let l = fam.lambda(k + 1);
                assert!((l - v).abs() < 1e-7, "{fam:?} {}: {l} vs {v}", k + 1);
            }
        }
        // Asymptotic roots (Blevins 1979, Table 8-1), exact to ~e^{−λ}.
        for i in [20usize, 50, 100] {
            let n = i as f64;
            assert!((ModeFamily::FixedFixed.lambda(i) - (n + 0.5) * PI).abs() < 1e-12);
            assert!((ModeFamily::FixedFree.lambda(i) - (n - 0.5) * PI).abs() < 1e-12);
            assert!((ModeFamily::FixedPinned.lambda(i) - (n + 0.25) * PI).abs() < 1e-12);
            assert_eq!(ModeFamily::PinnedPinned.lambda(i), n * PI);
        }
    }

    #[test]
    fn boundary_conditions() {
        let length = 25.0;
        for fam in ALL {
            for i in [1usize, 5, 50] {
                let m = ModeShape::new(fam, i, length);
                let b = m.beta();
                let sc = 1.0 / length.sqrt();
                let rel = |x: f64, k: usize| m.derivatives(x)[k].abs() / (sc * b.powi(k as i32));
                let (left, right): (&[usize], &[usize]) = match fam {
                    ModeFamily::PinnedPinned => (&[0, 2], &[0, 2]),
                    ModeFamily::FixedFixed => (&[0, 1], &[0, 1]),
                    ModeFamily::FixedFree => (&[0, 1], &[2, 3]),
                    ModeFamily::FixedPinned => (&[0, 1], &[0, 2]),
                };
                for &k in left {
                    assert!(
                        rel(0.0, k) < 1e-8,
                        "{fam:?} i={i} x=0 d{k}: {}",
                        rel(0.0, k)
                    );
                }
                for &k in right {
                    let r = rel(length, k);
                    assert!(r < 1e-8, "{fam:?} i={i} x=L d{k}: {r}");
                }
            }
        }
    }

    #[test]
    fn orthonormality() {
        let length = 37.5;
        let mut pairs: Vec<(usize, usize)> =
            (1..=8).flat_map(|i| (1..=8).map(move |j| (i, j))).collect();
        pairs.extend([(40, 41), (60, 60)]);
        let mut worst: f64 = 0.0;
        for fam in ALL {
            for &(i, j) in &pairs {
                let (mi, mj) = (
                    ModeShape::new(fam, i, length),
                    ModeShape::new(fam, j, length),
                );
                let panels = 8 * i.max(j) + 16;
                let g = integrate(|x| mi.eval(x)[0] * mj.eval(x)[0], length, panels);
                let err = (g - if i == j { 1.0 } else { 0.0 }).abs();
                worst = worst.max(err);
                assert!(err < 1e-9, "{fam:?} ({i},{j}): {g}");
            }
        }
        eprintln!("orthonormality worst error {worst:e}");
    }

    #[test]
    fn satisfies_beam_ode() {
        // φ'''' = β⁴ φ, φ'''' by Richardson-extrapolated central differences of φ''.
        let length = 1.0;
        for fam in CLAMPED {
            for i in [3usize, 60] {
                let m = ModeShape::new(fam, i, length);
                let b = m.beta();
                let d2 = |x: f64| m.eval(x)[2];
                let fd = |x: f64, h: f64| (d2(x + h) - 2.0 * d2(x) + d2(x - h)) / (h * h);
                for x in [0.03, 0.21, 0.5, 0.77, 0.98] {
                    let h = 0.02 / b;
                    let d4 = (4.0 * fd(x, 0.5 * h) - fd(x, h)) / 3.0;
                    let err = (d4 - b.powi(4) * m.eval(x)[0]).abs() / b.powi(4);
                    assert!(err < 1e-6, "{fam:?} i={i} x={x}: {err}");
                }
            }
        }
    }

    #[test]
    fn derivatives_consistent_with_finite_differences() {
        let length = 10.0;
        for fam in ALL {
            for i in [2usize, 30] {
                let m = ModeShape::new(fam, i, length);
                let b = m.beta();
                let h = 1e-3 / b;
                for x in [0.7, 3.3, 9.1] {
                    let (p, q) = (m.derivatives(x + h), m.derivatives(x - h));
                    for k in 0..3 {
                        let fd = (p[k] - q[k]) / (2.0 * h);
                        let exact = m.derivatives(x)[k + 1];
                        let err = (fd - exact).abs() * length.sqrt() / b.powi(k as i32 + 1);
                        assert!(err < 1e-6, "{fam:?} i={i} x={x} d{}: {err}", k + 1);
                    }
                }
            }
        }
    }

    #[test]
    fn pinned_pinned_is_sine() {
        for length in [1.0, 30.0] {
            for i in [1usize, 2, 7, 100] {
                for k in 0..=40 {
                    let x = length * k as f64 / 40.0;
                    let w = ModeFamily::PinnedPinned.eval(i, x, length)[0];
                    let exact = (2.0 / length).sqrt() * (i as f64 * PI * x / length).sin();
                    assert!((w - exact).abs() < 1e-14, "i={i} x={x}");
                }
            }
        }
    }

    #[test]
    fn finite_and_bounded_up_to_mode_150() {
        let length = 20.0;
        for fam in ALL {
            for i in 1..=150 {
                let m = ModeShape::new(fam, i, length);
                let b = m.beta();
                for k in 0..50 {
                    let x = length * k as f64 / 49.0;
                    let d = m.derivatives(x);
                    for (j, v) in d.iter().enumerate() {
                        assert!(v.is_finite(), "{fam:?} i={i} x={x}");
                        // Normalised |φ^(j)|·√L/β^j never exceeds ~2 (|φ(L)| = 2 for a cantilever).
                        assert!(v.abs() * length.sqrt() / b.powi(j as i32) < 2.5);
                    }
                    assert_eq!(fam.eval(i, x, length), m.eval(x));
                }
            }
        }
    }

    #[test]
    fn low_modes_match_classical_form() {
        // Direct Table 8-1 form, accurate while e^{λ} is small; σ from the *other*
        // boundary condition than the one used in `ModeShape::new`.
        let length = 3.0;
        for fam in CLAMPED {
            for i in 1..=4 {
                let l = fam.lambda(i);
                let sigma = match fam {
                    ModeFamily::FixedFixed => (l.sinh() + l.sin()) / (l.cosh() - l.cos()),
                    ModeFamily::FixedFree => (l.sinh() - l.sin()) / (l.cosh() + l.cos()),
                    _ => 1.0 / l.tanh(),
                };
                for k in 0..=20 {
                    let x = length * k as f64 / 20.0;
                    let bx = l * x / length;
                    let w = (bx.cosh() - bx.cos() - sigma * (bx.sinh() - bx.sin())) / length.sqrt();
                    let err = (fam.eval(i, x, length)[0] - w).abs();
                    assert!(err < 1e-10, "{fam:?} i={i} x={x}: {err}");
                }
            }
        }
    }
}
