//! The forward–backward low-pass of `lowpass.rs` over every column of a row-major record
//! (issue 17): `BLOCK` columns side by side, the recursion along the rows with the inner loop
//! across the block's columns, which are independent, so it vectorises, needs no gather and
//! hides the recursion's latency. Each column gets the operations of `LowPass::filtfilt`, in
//! the same order: the same bits.
//!
//! The record is only read. Scratch: a block's forward outputs over the record and the
//! mirrored end, (n + `pad_len`) × `BLOCK` values, which stay in the L2 cache between the
//! passes. The held start is not stored: its forward outputs only feed its own backward
//! outputs, which are dropped.

use crate::results::lowpass::LowPass;

/// Columns filtered side by side: 128 bytes of each row.
pub const BLOCK: usize = 16;

/// A column's largest |value| and the first row where it occurs, by the rule of a forward
/// scan `if |v| > max` from max = 0: `row` is `None` (and `abs` 0) when no value exceeds 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnPeak {
    pub abs: f64,
    pub row: Option<usize>,
}

impl ColumnPeak {
    /// Take `v` of row `i`, rows visited last to first: a tie moves the peak to the earlier
    /// row, so the result is the first strict maximum in row order (NaN is passed over).
    #[inline]
    fn visit_backward(&mut self, v: f64, i: usize) {
        let a = v.abs();
        if a > 0.0 && a >= self.abs {
            (self.abs, self.row) = (a, Some(i));
        }
    }
}

/// The states of `S` sections for a block: `z[k][0]`, `z[k][1]` of section k per column.
type States<const S: usize> = [[[f64; BLOCK]; 2]; S];

impl LowPass {
    /// Each column's peak after filtering forward and backward (`filtfilt_columns`).
    pub fn peaks_columns(&self, rows: &[f64], width: usize) -> Vec<ColumnPeak> {
        let mut peaks = vec![
            ColumnPeak {
                abs: 0.0,
                row: None
            };
            width
        ];
        self.filtfilt_columns(rows, width, |i, c0, y| {
            for (p, &v) in peaks[c0..].iter_mut().zip(y) {
                p.visit_backward(v, i);
            }
        });
        peaks
    }

    /// Every column of `rows` (row-major, `width` values per row) filtered forward and
    /// backward, each exactly as `filtfilt` filters it alone: `visit(i, c0, y)` gets row `i`'s
    /// filtered values of columns `c0..c0 + y.len()`, a block's rows last to first.
    pub fn filtfilt_columns(
        &self,
        rows: &[f64],
        width: usize,
        mut visit: impl FnMut(usize, usize, &[f64]),
    ) {
        if width == 0 {
            return;
        }
        assert_eq!(rows.len() % width, 0, "rows of {width} values");
        let n = rows.len() / width;
        if n < 2 {
            // `filtfilt` passes such a record unchanged
            if n == 1 {
                rows.chunks(BLOCK)
                    .enumerate()
                    .for_each(|(b, y)| visit(0, b * BLOCK, y));
            }
            return;
        }
        let pad = self.pad_len(n);
        let mut forward = vec![[0.0; BLOCK]; n + pad];
        for c in (0..width).step_by(BLOCK) {
            // the last block ends at the last column, overlapping the one before (whole
            // blocks are copied without a call); it visits only its new columns
            let c0 = c.min(width.saturating_sub(BLOCK));
            let bw = BLOCK.min(width - c0);
            // row e of the record extended by the mirrored end (x[n−1−k] at n − 1 + k)
            let at = |e: usize| (if e < n { e } else { 2 * (n - 1) - e }) * width + c0;
            let mut out = |i: usize, y: &[f64; BLOCK]| visit(i, c, &y[c - c0..bw]);
            touch(rows, width, c0, bw);
            if bw == BLOCK {
                // a whole block: a copy of known length, inlined
                let load =
                    |e: usize| -> [f64; BLOCK] { rows[at(e)..][..BLOCK].try_into().unwrap() };
                self.block(load, n, pad, &mut forward, &mut out);
            } else {
                let load = |e: usize| {
                    let mut v = [0.0; BLOCK];
                    v[..bw].copy_from_slice(&rows[at(e)..at(e) + bw]);
                    v
                };
                self.block(load, n, pad, &mut forward, &mut out);
            }
        }
    }
}

/// Read the cache lines of columns `c0..c0 + bw` of every row once, in a loop of loads alone:
/// the core keeps many such loads in flight, where a filter pass, with its arithmetic
/// between them, keeps a few, so the passes then read from the cache instead of waiting on
/// memory row by row (the record is written long before it is filtered).
fn touch(rows: &[f64], width: usize, c0: usize, bw: usize) {
    let mut any = 0.0;
    for row in rows.chunks_exact(width) {
        let b = &row[c0..c0 + bw];
        // 16 values span at most three lines: the first, the middle and the last value
        any += b[0] + b[bw / 2] + b[bw - 1];
    }
    std::hint::black_box(any);
}

impl LowPass {
    /// `block_n` with the number of sections fixed, so the states stay in registers.
    fn block(
        &self,
        load: impl Fn(usize) -> [f64; BLOCK],
        n: usize,
        pad: usize,
        forward: &mut [[f64; BLOCK]],
        out: &mut impl FnMut(usize, &[f64; BLOCK]),
    ) {
        let s = self.sections();
        match s.len() {
            1 => block_n::<1>(s, load, n, pad, forward, out),
            2 => block_n::<2>(s, load, n, pad, forward, out),
            3 => block_n::<3>(s, load, n, pad, forward, out),
            k => unreachable!("{k} sections: `butterworth` makes orders 2, 4 and 6 only"),
        }
    }
}

/// One block of columns forward and backward: `load(e)` gives row e of the record (e < n)
/// and its mirrored end (n ≤ e < n + pad); `forward` holds the forward outputs.
fn block_n<const S: usize>(
    sections: &[[f64; 5]],
    load: impl Fn(usize) -> [f64; BLOCK],
    n: usize,
    pad: usize,
    forward: &mut [[f64; BLOCK]],
    out: &mut impl FnMut(usize, &[f64; BLOCK]),
) {
    let sec: [[f64; 5]; S] = std::array::from_fn(|k| sections[k]);
    // forward: the held start (outputs not needed), the record, the mirrored end
    let x0 = load(0);
    let mut z = start(&sec, &x0);
    for _ in 0..pad {
        step(&sec, &mut z, x0);
    }
    for (e, f) in forward.iter_mut().enumerate() {
        *f = step(&sec, &mut z, load(e));
    }
    // backward: from the last forward output; the mirrored end's outputs (and the held
    // start's, not run) are dropped
    let mut z = start(&sec, &forward[n + pad - 1]);
    for (e, f) in forward.iter().enumerate().rev() {
        let y = step(&sec, &mut z, *f);
        if e < n {
            out(e, &y);
        }
    }
}

/// Every section in the steady state of a constant input `y0` (per column), as
/// `lowpass::pass_n` starts a pass.
fn start<const S: usize>(sec: &[[f64; 5]; S], y0: &[f64; BLOCK]) -> States<S> {
    std::array::from_fn(|k| {
        let [_, b1, b2, a1, a2] = sec[k];
        [
            std::array::from_fn(|j| (b1 - a1 + b2 - a2) * y0[j]),
            std::array::from_fn(|j| (b2 - a2) * y0[j]),
        ]
    })
}

/// One sample of a block through the cascade (direct form II transposed), each column's
/// arithmetic that of `lowpass::pass_n`.
#[inline(always)]
fn step<const S: usize>(
    sec: &[[f64; 5]; S],
    z: &mut States<S>,
    mut x: [f64; BLOCK],
) -> [f64; BLOCK] {
    for k in 0..S {
        let [b0, b1, b2, a1, a2] = sec[k];
        let [z0, z1] = &mut z[k];
        for j in 0..BLOCK {
            let out = b0 * x[j] + z0[j];
            z0[j] = b1 * x[j] - a1 * out + z1[j];
            z1[j] = b2 * x[j] - a2 * out;
            x[j] = out;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform in [−1, 1) from a splitmix64 stream.
    fn noise(seed: u64, len: usize) -> Vec<f64> {
        let mut s = seed;
        (0..len)
            .map(|_| {
                s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
                let mut z = s;
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                z ^= z >> 31;
                (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// The peak rule of `deck_acceleration` before issue 17: the largest |v| and its time,
    /// the first strict maximum of a forward scan.
    fn peak_abs(times: &[f64], values: &[f64]) -> (f64, f64) {
        values
            .iter()
            .zip(times)
            .fold((0.0, 0.0), |(m, tm), (v, t)| {
                if v.abs() > m {
                    (v.abs(), *t)
                } else {
                    (m, tm)
                }
            })
    }

    #[test]
    fn all_columns_equal_the_scalar_filter_bit_for_bit() {
        // 1 kHz with a 30 Hz cut-off pads 134 rows: lengths below 135 clamp the pad to n − 1
        for order in [2, 4, 6] {
            let f = LowPass::butterworth(order, 30.0, 1000.0).unwrap();
            for width in [1, 2, 3, 16, 17, 104] {
                for n in [0, 1, 2, 3, 16, 134, 135, 136, 1000] {
                    let mut rows = noise((order * 1000 + width * 10 + n) as u64, n * width);
                    // a tie: the peak's row is the first of equal maxima
                    if n > 3 && width > 1 {
                        rows[width + 1] = 0.0;
                    }
                    let mut filtered = vec![f64::NAN; rows.len()];
                    f.filtfilt_columns(&rows, width, |i, c0, y| {
                        filtered[i * width + c0..i * width + c0 + y.len()].copy_from_slice(y)
                    });
                    let peaks = f.peaks_columns(&rows, width);
                    let times: Vec<f64> = (0..n).map(|i| i as f64).collect();
                    let (mut col, mut out, mut s) = (Vec::new(), Vec::new(), Vec::new());
                    for k in 0..width {
                        col.clear();
                        col.extend(rows.iter().skip(k).step_by(width));
                        f.filtfilt(&col, &mut out, &mut s);
                        let got: Vec<u64> = filtered
                            .iter()
                            .skip(k)
                            .step_by(width)
                            .map(|v| v.to_bits())
                            .collect();
                        let want: Vec<u64> = out.iter().map(|v| v.to_bits()).collect();
                        assert_eq!(got, want, "order {order}, width {width}, n {n}, column {k}");
                        let (a, t) = peak_abs(&times, &out);
                        let p = peaks[k];
                        assert_eq!(p.abs.to_bits(), a.to_bits(), "n {n}, column {k}");
                        assert_eq!(p.row.map_or(0.0, |i| times[i]), t, "n {n}, column {k}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_peak_is_the_first_of_equal_maxima_and_zero_when_all_are_zero() {
        let f = LowPass::butterworth(4, 30.0, 1000.0).unwrap();
        // a constant passes unchanged to round-off; column 0 is exactly 0 throughout
        let rows: Vec<f64> = (0..500).flat_map(|_| [0.0, -2.0]).collect();
        let peaks = f.peaks_columns(&rows, 2);
        assert_eq!(
            peaks[0],
            ColumnPeak {
                abs: 0.0,
                row: None
            }
        );
        assert!((peaks[1].abs - 2.0).abs() < 1e-12, "{:?}", peaks[1]);
        let mut p = ColumnPeak {
            abs: 0.0,
            row: None,
        };
        for (i, v) in [1.0, 3.0, f64::NAN, -3.0, 2.0].iter().enumerate().rev() {
            p.visit_backward(*v, i);
        }
        assert_eq!(
            p,
            ColumnPeak {
                abs: 3.0,
                row: Some(1)
            }
        );
    }
}
