//! Adaptive Dormand–Prince 5(4) integration of ẋ = f(t, x) (Dormand & Prince, *J. Comput. Appl.
//! Math.* 6, 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5), used by the modal method so
//! its cross-check shares nothing with the FE path's Newmark discretisation. Steps land exactly
//! on given breakpoints (contact stage changes, output times).

use crate::error::{Result, VbiError};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopriParams {
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
}

impl Default for DopriParams {
    fn default() -> Self {
        DopriParams {
            rtol: 1e-10,
            atol: 1e-14,
            max_steps: 10_000_000,
        }
    }
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights minus the embedded 4th-order ones.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// The integrator with its stage buffers (allocated once).
pub struct Dopri {
    k: Vec<Vec<f64>>,
    tmp: Vec<f64>,
    h: f64,
    pub params: DopriParams,
    /// accepted and rejected steps so far
    pub accepted: usize,
    pub rejected: usize,
    fsal_valid: bool,
}

impl Dopri {
    pub fn new(n: usize, params: DopriParams) -> Dopri {
        Dopri {
            k: vec![vec![0.0; n]; 7],
            tmp: vec![0.0; n],
            h: 0.0,
            params,
            accepted: 0,
            rejected: 0,
            fsal_valid: false,
        }
    }

    /// Forget the stored derivative (call when f changes discontinuously at a breakpoint).
    pub fn reset(&mut self) {
        self.fsal_valid = false;
    }

    /// The derivative f(t, x) at the end of the last step (first-same-as-last).
    pub fn last_derivative(&self) -> &[f64] {
        &self.k[0]
    }

    /// Advance x from t0 to exactly t1. `f(t, x, dx)` writes the derivative.
    pub fn advance(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]),
        t0: f64,
        t1: f64,
        x: &mut [f64],
    ) -> Result<()> {
        let n = x.len();
        let mut t = t0;
        if !self.fsal_valid {
            f(t, x, &mut self.k[0]);
            self.fsal_valid = true;
        }
        if self.h <= 0.0 {
            self.h = (t1 - t0).clamp(1e-9, 1e-3);
        }
        let mut steps = 0;
        while t < t1 {
            steps += 1;
            if steps > self.params.max_steps {
                return Err(VbiError::Numerical(format!(
                    "modal integration: more than {} steps between t = {t0} s and {t1} s",
                    self.params.max_steps
                )));
            }
            let last = t + self.h >= t1 - 1e-12 * t1.abs().max(1.0);
            let h = if last { t1 - t } else { self.h };
            for s in 1..7 {
                for i in 0..n {
                    let mut acc = x[i];
                    for (j, a) in A[s].iter().enumerate().take(s) {
                        acc += h * a * self.k[j][i];
                    }
                    self.tmp[i] = acc;
                }
                // stage s; for s = 6 the point is the 5th-order solution and k[6] is FSAL
                f(t + C[s] * h, &self.tmp, &mut self.k[s]);
            }
            let xn = std::mem::take(&mut self.tmp);
            let mut err = 0.0;
            for i in 0..n {
                let mut e = 0.0;
                for (j, ej) in E.iter().enumerate() {
                    e += ej * self.k[j][i];
                }
                let sc = self.params.atol + self.params.rtol * x[i].abs().max(xn[i].abs());
                err += (h * e / sc).powi(2);
            }
            let err = (err / n as f64).sqrt();
            if !err.is_finite() {
                self.tmp = xn;
                return Err(VbiError::Numerical(format!(
                    "modal integration: non-finite state at t = {t:.6} s"
                )));
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                t = if last { t1 } else { t + h };
                x.copy_from_slice(&xn);
                self.k.swap(0, 6);
                self.accepted += 1;
                if !last {
                    self.h = h * factor;
                } else {
                    // keep the step size that was proposed before clipping to the breakpoint
                    self.h = self.h.max(h * factor.min(1.0));
                }
            } else {
                self.rejected += 1;
                self.h = h * factor.min(1.0);
            }
            self.tmp = xn;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damped_oscillator_matches_the_exact_solution() {
        // x'' + 2ζω x' + ω² x = 0, x(0) = 1, x'(0) = 0
        let (w, z) = (7.0f64, 0.05f64);
        let wd = w * (1.0 - z * z).sqrt();
        let mut d = Dopri::new(2, DopriParams::default());
        let mut x = vec![1.0, 0.0];
        let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -2.0 * z * w * x[1] - w * w * x[0];
        };
        let mut t = 0.0;
        for k in 1..=50 {
            let t1 = 0.1 * k as f64;
            d.advance(&mut f, t, t1, &mut x).unwrap();
            t = t1;
        }
        let exact = (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
        assert!((x[0] - exact).abs() < 1e-9, "{} vs {exact}", x[0]);
        assert!(d.accepted > 50);
    }
}
