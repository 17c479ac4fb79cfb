//! Newmark-β constants (Newmark 1959; Bathe 1996, §9.2.4) in displacement form:
//! ÿₙ₊₁ = a0 yₙ₊₁ + ÿ*,  ẏₙ₊₁ = a1 yₙ₊₁ + ẏ*, with the predictors from step n.

use crate::error::Result;
use crate::model::run_params::NewmarkParams;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newmark {
    pub beta: f64,
    pub gamma: f64,
    pub dt: f64,
    pub a0: f64,
    pub a1: f64,
    a2: f64,
    a3: f64,
    a6: f64,
    a7: f64,
}

impl Newmark {
    pub fn new(beta: f64, gamma: f64, dt: f64) -> Result<Newmark> {
        NewmarkParams { beta, gamma }.validate(dt)?;
        Ok(Newmark {
            beta,
            gamma,
            dt,
            a0: 1.0 / (beta * dt * dt),
            a1: gamma / (beta * dt),
            a2: 1.0 / (beta * dt),
            a3: 1.0 / (2.0 * beta) - 1.0,
            a6: dt * (1.0 - gamma),
            a7: gamma * dt,
        })
    }

    fn params(&self) -> NewmarkParams {
        NewmarkParams {
            beta: self.beta,
            gamma: self.gamma,
        }
    }

    /// Unconditional stability of the linear method (`NewmarkParams::unconditionally_stable`).
    pub fn unconditionally_stable(&self) -> bool {
        self.params().unconditionally_stable()
    }

    /// The bound on ω·dt for conditionally stable parameters (`NewmarkParams::critical_omega_dt`).
    pub fn critical_omega_dt(&self) -> Option<f64> {
        self.params().critical_omega_dt()
    }

    /// Predictors (ẏ*, ÿ*) from the state at step n, written into `vs`, `as_`.
    #[inline]
    pub fn predict(&self, y: &[f64], v: &[f64], a: &[f64], vs: &mut [f64], as_: &mut [f64]) {
        for i in 0..y.len() {
            let acc = -self.a0 * y[i] - self.a2 * v[i] - self.a3 * a[i];
            as_[i] = acc;
            vs[i] = v[i] + self.a6 * a[i] + self.a7 * acc;
        }
    }

    /// New velocity and acceleration from the new displacement and the predictors.
    #[inline]
    pub fn correct(&self, y: &[f64], vs: &[f64], as_: &[f64], v: &mut [f64], a: &mut [f64]) {
        for i in 0..y.len() {
            a[i] = self.a0 * y[i] + as_[i];
            v[i] = self.a1 * y[i] + vs[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The linear acceleration method (β = 1/6, γ = ½) is stable for ω dt < √12 (Bathe 1996,
    /// table 9.3); a single undamped mode just below that stays bounded, just above it grows.
    #[test]
    fn conditional_stability_limit_matches_the_textbook_and_a_free_oscillator() {
        let omega = 10.0;
        let limit = Newmark::new(1.0 / 6.0, 0.5, 0.01)
            .unwrap()
            .critical_omega_dt()
            .unwrap();
        assert!((limit - 12f64.sqrt()).abs() < 1e-12);
        assert_eq!(
            Newmark::new(0.25, 0.5, 0.01).unwrap().critical_omega_dt(),
            None
        );
        assert_eq!(
            Newmark::new(0.25, 0.4, 0.01).unwrap().critical_omega_dt(),
            Some(0.0)
        );
        for (ratio, grows) in [(0.98, false), (1.02, true)] {
            let nm = Newmark::new(1.0 / 6.0, 0.5, ratio * limit / omega).unwrap();
            // ÿ + ω² y = 0: (a0 + ω²) y₁ = −ÿ*, displacement form as in the crossing
            let (mut y, mut v, mut a) = ([1.0], [0.0], [-omega * omega]);
            let (mut vs, mut as_) = ([0.0], [0.0]);
            let mut peak = 0.0f64;
            for _ in 0..2000 {
                nm.predict(&y, &v, &a, &mut vs, &mut as_);
                y[0] = -as_[0] / (nm.a0 + omega * omega);
                nm.correct(&y, &vs, &as_, &mut v, &mut a);
                peak = peak.max(y[0].abs());
            }
            assert_eq!(peak > 10.0, grows, "ω dt = {ratio} Ω: peak {peak}");
        }
    }

    #[test]
    fn predictor_corrector_reproduce_the_newmark_formulas() {
        let nm = Newmark::new(0.25, 0.5, 0.01).unwrap();
        let (y0, v0, a0, y1) = (0.3, -1.2, 4.0, 0.29);
        let (mut vs, mut as_) = ([0.0], [0.0]);
        nm.predict(&[y0], &[v0], &[a0], &mut vs, &mut as_);
        let (mut v1, mut a1) = ([0.0], [0.0]);
        nm.correct(&[y1], &vs, &as_, &mut v1, &mut a1);
        // Bathe (9.27)–(9.28): ÿ₁ = (y₁ − y₀)/(β dt²) − v₀/(β dt) − (1/(2β) − 1) a₀
        let acc = (y1 - y0) / (0.25 * 1e-4) - v0 / (0.25 * 0.01) - a0;
        assert!((a1[0] - acc).abs() < 1e-9);
        assert!((v1[0] - (v0 + 0.01 * (0.5 * a0 + 0.5 * acc))).abs() < 1e-12);
        assert!(nm.unconditionally_stable());
        assert!(Newmark::new(0.0, 0.5, 0.01).is_err());
        assert!(!Newmark::new(1.0 / 6.0, 0.5, 0.01)
            .unwrap()
            .unconditionally_stable());
    }
}
