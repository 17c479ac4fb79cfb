//! A zero-phase low-pass filter for recorded histories: a Butterworth filter (bilinear
//! transform with the cut-off pre-warped, as second-order sections) run forward and then
//! backward over the record, so its phase cancels and its gain is |H(f)|².
//!
//! Edge handling, `pad_len` samples (four cut-off periods) at each end, dropped afterwards:
//! - before the record, the first value held constant, which is exact for a run that starts at
//!   rest (the deck's ẅ is 0 before the first axle arrives); each section starts in the steady
//!   state of that value, so nothing rings;
//! - after it, the record's mirror image (xₙ₋₁₊ₖ = xₙ₋₁₋ₖ), since what follows is unknown. The
//!   mirror keeps the value continuous, not the slope, so within about one cut-off period of
//!   the end the filtered record is smoothed over a kink (an error of about the slope over
//!   2π f_c for content below f_c, about (f_c/f) of the amplitude for content at f above it).
//!   SciPy's odd reflection (2xₙ₋₁ − xₙ₋₁₋ₖ) keeps the slope but pins the filtered end value
//!   to the raw one, high-frequency content and all, which would let the unfiltered
//!   acceleration at the end of a run pass as a filtered peak.
//!
//! The digital Butterworth of order N with pre-warped cut-off f_c has, exactly,
//! |H(f)|² = 1 / (1 + (tan(π f/f_s) / tan(π f_c/f_s))^(2N)), so the forward–backward gain
//! is that value (−6 dB at f_c): `LowPass::gain`.

use crate::error::{Result, VbiError};
use std::f64::consts::PI;

/// The Butterworth order of vbi's deck-acceleration filter (forward and backward: 8 in gain).
pub const ORDER: usize = 4;

/// Below this many time steps per cut-off period a cut-off is refused: Newmark's average
/// acceleration lengthens a period of ω dt by about (ω dt)²/12, 21 % at 4 steps, and the
/// filter's transition band is squeezed against the Nyquist frequency.
pub const MIN_STEPS_PER_PERIOD: f64 = 4.0;
/// Below this many steps per cut-off period a warning is given ((2π/10)²/12 = 3.3 % period
/// error at the cut-off).
pub const WARN_STEPS_PER_PERIOD: f64 = 10.0;

/// A Butterworth low-pass as second-order sections [b0, b1, b2, a1, a2] (a0 = 1).
#[derive(Debug, Clone, PartialEq)]
pub struct LowPass {
    sections: Vec<[f64; 5]>,
    pub order: usize,
    pub cutoff_hz: f64,
    pub sample_hz: f64,
}

impl LowPass {
    /// The order-`order` (2, 4 or 6) Butterworth low-pass at `cutoff_hz` for samples at
    /// `sample_hz`. Errors when the cut-off is not positive or not below the Nyquist frequency.
    pub fn butterworth(order: usize, cutoff_hz: f64, sample_hz: f64) -> Result<LowPass> {
        if ![2, 4, 6].contains(&order) {
            return Err(VbiError::usage(format!(
                "Butterworth order {order}: expected 2, 4 or 6"
            )));
        }
        let nyquist = 0.5 * sample_hz;
        if !(cutoff_hz > 0.0 && cutoff_hz < nyquist && sample_hz.is_finite()) {
            return Err(VbiError::usage(format!(
                "low-pass cut-off {cutoff_hz} Hz: expected a frequency > 0 Hz and below the Nyquist frequency {nyquist} Hz of samples at {sample_hz} Hz"
            )));
        }
        // pre-warped analogue cut-off for s = (1 − z⁻¹)/(1 + z⁻¹)
        let w = (PI * cutoff_hz / sample_hz).tan();
        let sections = (0..order / 2)
            .map(|k| {
                // analogue pole pair s² + q s + w², q = 2 w sin((2k + 1)π / (2N))
                let q = 2.0 * w * (PI * (2 * k + 1) as f64 / (2 * order) as f64).sin();
                let a0 = 1.0 + q + w * w;
                let b0 = w * w / a0;
                [
                    b0,
                    2.0 * b0,
                    b0,
                    (2.0 * w * w - 2.0) / a0,
                    (1.0 - q + w * w) / a0,
                ]
            })
            .collect();
        Ok(LowPass {
            sections,
            order,
            cutoff_hz,
            sample_hz,
        })
    }

    /// The forward–backward gain at `f_hz`: |H(f)|² of the digital Butterworth (exact).
    pub fn gain(&self, f_hz: f64) -> f64 {
        let r = (PI * f_hz / self.sample_hz).tan() / (PI * self.cutoff_hz / self.sample_hz).tan();
        1.0 / (1.0 + r.powi(2 * self.order as i32))
    }

    /// Samples of the extension at each end of a record of `n` (`pad_rows`).
    pub fn pad_len(&self, n: usize) -> usize {
        pad_rows(self.order, self.cutoff_hz, self.sample_hz, n)
    }

    /// The second-order sections [b0, b1, b2, a1, a2].
    pub(crate) fn sections(&self) -> &[[f64; 5]] {
        &self.sections
    }

    /// `x` filtered forward and backward into `out` (resized to `x.len()`); `scratch` holds
    /// the extended record (both are reused between calls).
    pub fn filtfilt(&self, x: &[f64], out: &mut Vec<f64>, scratch: &mut Vec<f64>) {
        out.clear();
        let n = x.len();
        if n < 2 {
            out.extend_from_slice(x);
            return;
        }
        let pad = self.pad_len(n);
        scratch.clear();
        scratch.extend(std::iter::repeat_n(x[0], pad));
        scratch.extend_from_slice(x);
        scratch.extend((1..=pad).map(|k| x[n - 1 - k]));
        let first = scratch[0];
        self.pass(scratch.iter_mut(), first);
        let last = scratch[scratch.len() - 1];
        self.pass(scratch.iter_mut().rev(), last);
        out.extend_from_slice(&scratch[pad..pad + n]);
    }

    /// One pass of the cascade over `y` in place (direct form II transposed, the sections
    /// fused per sample), each section started in its steady state for a constant input `y0`,
    /// the pass's first sample (every section has unit DC gain).
    fn pass<'y>(&self, y: impl Iterator<Item = &'y mut f64>, y0: f64) {
        // a fixed number of sections keeps their states in registers
        match self.sections.len() {
            1 => pass_n::<1>(&self.sections, y, y0),
            2 => pass_n::<2>(&self.sections, y, y0),
            3 => pass_n::<3>(&self.sections, y, y0),
            n => unreachable!("{n} sections: `butterworth` makes orders 2, 4 and 6 only"),
        }
    }
}

/// `pass` with `S` sections.
fn pass_n<'y, const S: usize>(
    sections: &[[f64; 5]],
    y: impl Iterator<Item = &'y mut f64>,
    y0: f64,
) {
    let sec: [[f64; 5]; S] = std::array::from_fn(|k| sections[k]);
    let mut z: [[f64; 2]; S] = std::array::from_fn(|k| {
        let [_, b1, b2, a1, a2] = sec[k];
        [(b1 - a1 + b2 - a2) * y0, (b2 - a2) * y0]
    });
    for v in y {
        let mut x = *v;
        for k in 0..S {
            let [b0, b1, b2, a1, a2] = sec[k];
            let out = b0 * x + z[k][0];
            z[k][0] = b1 * x - a1 * out + z[k][1];
            z[k][1] = b2 * x - a2 * out;
            x = out;
        }
        *v = x;
    }
}

/// Samples of the extension at each end of a record of `n` for an order-`order` filter at
/// `cutoff_hz`: four cut-off periods (at least three per filter coefficient), fewer when the
/// record is shorter.
pub fn pad_rows(order: usize, cutoff_hz: f64, sample_hz: f64, n: usize) -> usize {
    let periods = (4.0 * sample_hz / cutoff_hz).ceil() as usize;
    periods.max(3 * (order + 1)).min(n.saturating_sub(1))
}

/// Whether steps of `dt` s resolve a cut-off of `cutoff_hz`: an error below
/// `MIN_STEPS_PER_PERIOD` steps per cut-off period, a warning below `WARN_STEPS_PER_PERIOD`.
/// The messages name `run.dt` and `run.acceleration_cutoff_hz`.
pub fn check_step(cutoff_hz: f64, dt: f64) -> Result<Option<String>> {
    let steps = 1.0 / (cutoff_hz * dt);
    let advice = |k: f64| {
        format!(
            "run.dt = {dt} s gives {steps:.1} steps per period of the deck-acceleration cut-off {cutoff_hz:.4} Hz (`run.acceleration_cutoff_hz`); dt <= {:.3e} s gives {k}",
            1.0 / (k * cutoff_hz)
        )
    };
    if steps.is_nan() || steps < MIN_STEPS_PER_PERIOD {
        return Err(VbiError::input(
            "",
            "run.dt",
            format!(
                "{}: the step cannot resolve the cut-off (Nyquist frequency {:.4} Hz); use a smaller run.dt, a lower run.acceleration_cutoff_hz, or \"none\"",
                advice(MIN_STEPS_PER_PERIOD),
                0.5 / dt
            ),
        ));
    }
    Ok((steps < WARN_STEPS_PER_PERIOD).then(|| {
        format!(
            "{}: Newmark's period error at the cut-off is about {:.1} %",
            advice(WARN_STEPS_PER_PERIOD),
            100.0 * (2.0 * PI / steps).powi(2) / 12.0
        )
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_passes_unchanged_and_dc_gain_is_one() {
        let f = LowPass::butterworth(4, 30.0, 1000.0).unwrap();
        let (mut out, mut s) = (Vec::new(), Vec::new());
        f.filtfilt(&[2.5; 500], &mut out, &mut s);
        assert!(
            out.iter().all(|v| (v - 2.5).abs() < 1e-12),
            "{:?}",
            &out[..4]
        );
        assert_eq!(f.gain(0.0), 1.0);
        // −6 dB at the cut-off: |H|² = 1/2
        assert!((f.gain(30.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn bad_settings_are_refused() {
        assert!(LowPass::butterworth(4, 600.0, 1000.0).is_err());
        assert!(LowPass::butterworth(4, 0.0, 1000.0).is_err());
        assert!(LowPass::butterworth(3, 30.0, 1000.0).is_err());
        assert!(check_step(30.0, 1e-2).is_err());
        assert!(check_step(30.0, 5e-3).unwrap().is_some());
        assert_eq!(check_step(30.0, 1e-3).unwrap(), None);
    }
}
