//! The polyphase interpolator of the ISO 2631-1 weighting filter (`weighting.rs`): a
//! Kaiser-windowed sinc (β = 9, ±K input samples) giving the L − 1 internal samples between
//! two inputs, the signal held constant before the first and after the last sample.
//!
//! Each internal sample is a dot product over the 2K taps of its phase, summed serially from
//! 0 in tap order. All phases are computed in one pass over the taps, with one accumulator per
//! phase (`BLOCK` phases side by side: independent, so vectorised and latency-hidden); each
//! accumulator adds the same products in the same order as a dot product of its own, so the
//! sums are the same bits (issue 17).

use std::f64::consts::PI;

/// Kaiser window shape of the interpolator (stop band ≈ 90 dB).
const BETA: f64 = 9.0;

/// Phases accumulated side by side (the last block padded with zero taps).
const BLOCK: usize = 8;

/// The interpolator for `L` internal samples per input.
#[derive(Debug, Clone)]
pub(crate) struct Interpolator {
    half_width: usize,
    phases: usize,
    /// the taps of phases 1 + b·BLOCK + j, j < BLOCK, tap-major: `blocks[b][k][j]` weights
    /// input n + k + 1 − K for the internal sample at n + (1 + b·BLOCK + j)/L
    blocks: Vec<Vec<[f64; BLOCK]>>,
}

impl Interpolator {
    /// `l` internal samples per input (phase 0 is the input itself), half-width `half_width`.
    pub(crate) fn new(l: usize, half_width: usize) -> Self {
        let taps = taps(l, half_width);
        let blocks = taps[1..]
            .chunks(BLOCK)
            .map(|phases| {
                (0..2 * half_width)
                    .map(|k| std::array::from_fn(|j| phases.get(j).map_or(0.0, |t| t[k])))
                    .collect()
            })
            .collect();
        Interpolator {
            half_width,
            phases: l - 1,
            blocks,
        }
    }

    pub(crate) fn half_width(&self) -> usize {
        self.half_width
    }

    /// The internal samples between inputs i and i + 1 (phases 1..L) into `out` (length
    /// L − 1); `window` (length 2K) is scratch for the ends of the record.
    #[inline]
    pub(crate) fn phases_at(&self, x: &[f64], i: usize, window: &mut [f64], out: &mut [f64]) {
        if self.phases == 0 {
            return;
        }
        let (n, taps) = (x.len() as isize, 2 * self.half_width);
        let j0 = i as isize + 1 - self.half_width as isize;
        let seg = if j0 >= 0 && j0 + taps as isize <= n {
            &x[j0 as usize..j0 as usize + taps]
        } else {
            for (k, w) in window.iter_mut().enumerate() {
                *w = x[(j0 + k as isize).clamp(0, n - 1) as usize];
            }
            &*window
        };
        for (b, block) in self.blocks.iter().enumerate() {
            let mut acc = [0.0; BLOCK];
            for (h, &xv) in block.iter().zip(seg) {
                for j in 0..BLOCK {
                    acc[j] += h[j] * xv;
                }
            }
            let lo = b * BLOCK;
            let hi = (lo + BLOCK).min(self.phases);
            out[lo..hi].copy_from_slice(&acc[..hi - lo]);
        }
    }
}

/// Kaiser-windowed sinc taps for each phase r/L, r = 1..L−1 (phase 0 is the sample itself:
/// no taps); each phase normalised to unit sum so a constant passes unchanged.
pub(crate) fn taps(l: usize, half_width: usize) -> Vec<Vec<f64>> {
    let k = half_width as f64;
    let i0_beta = bessel_i0(BETA);
    (0..l)
        .map(|r| {
            if r == 0 {
                return Vec::new();
            }
            let frac = r as f64 / l as f64;
            let mut taps: Vec<f64> = (0..2 * half_width)
                .map(|kk| {
                    // input index j = n + kk + 1 − K sits at distance t = frac − (kk + 1 − K)
                    let t = frac - (kk as f64 + 1.0 - k);
                    let sinc = (PI * t).sin() / (PI * t);
                    let z = 1.0 - (t / k).powi(2);
                    let win = if z > 0.0 {
                        bessel_i0(BETA * z.sqrt()) / i0_beta
                    } else {
                        0.0
                    };
                    sinc * win
                })
                .collect();
            let sum: f64 = taps.iter().sum();
            taps.iter_mut().for_each(|h| *h /= sum);
            taps
        })
        .collect()
}

/// Modified Bessel function of the first kind, order 0 (power series; x ≤ 20 here).
fn bessel_i0(x: f64) -> f64 {
    let q = x * x / 4.0;
    let mut term = 1.0;
    let mut sum = 1.0;
    for m in 1..200 {
        term *= q / (m as f64 * m as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}
