//! The recorder's per-point running extremes, kept as structure of arrays so that the update
//! of every point at every step is a branch-free loop the compiler vectorises. Each update is
//! the scalar rule it replaces (a strict comparison keeps the first instant of a tie), so the
//! values and times are the same to the bit.

use crate::results::run_result::Extremes;

/// Running max and min, with the first instant of each, of one quantity at every point.
#[derive(Debug, Clone)]
pub struct Running {
    max: Vec<f64>,
    t_max: Vec<f64>,
    min: Vec<f64>,
    t_min: Vec<f64>,
}

impl Running {
    pub fn new(points: usize) -> Running {
        Running {
            max: vec![f64::NEG_INFINITY; points],
            t_max: vec![0.0; points],
            min: vec![f64::INFINITY; points],
            t_min: vec![0.0; points],
        }
    }

    /// Fold the values `x` of instant `t` in (`Extremes::add` at every point).
    #[inline]
    pub fn add(&mut self, t: f64, x: &[f64]) {
        keep_if(t, x, &mut self.max, &mut self.t_max, |v| v, false);
        keep_if(t, x, &mut self.min, &mut self.t_min, |v| v, true);
    }

    pub fn extremes(&self) -> Vec<Extremes> {
        (0..self.max.len())
            .map(|i| Extremes {
                max: self.max[i],
                t_max: self.t_max[i],
                min: self.min[i],
                t_min: self.t_min[i],
            })
            .collect()
    }

    /// The largest |x| at every point and the first instant it was reached, exactly what a
    /// running `if |x| > peak` from a zero peak at t = 0 gives: |x| reaches max(max, −min) first
    /// at that extreme's first instant (the earlier of the two on a tie); a point that stayed
    /// at zero keeps (0, 0).
    pub fn abs_peaks(&self) -> (Vec<f64>, Vec<f64>) {
        (0..self.max.len())
            .map(|i| {
                let (hi, lo) = (self.max[i], -self.min[i]);
                if !(hi > 0.0 || lo > 0.0) {
                    (0.0, 0.0)
                } else if hi > lo {
                    (hi, self.t_max[i])
                } else if lo > hi {
                    (lo, self.t_min[i])
                } else {
                    (hi, self.t_max[i].min(self.t_min[i]))
                }
            })
            .unzip()
    }
}

/// Running max |x| with its first instant, from zero at t = 0, at every point.
#[derive(Debug, Clone)]
pub struct RunningAbs {
    pub max: Vec<f64>,
    pub t: Vec<f64>,
}

impl RunningAbs {
    pub fn new(points: usize) -> RunningAbs {
        RunningAbs {
            max: vec![0.0; points],
            t: vec![0.0; points],
        }
    }

    #[inline]
    pub fn add(&mut self, t: f64, x: &[f64]) {
        keep_if(t, x, &mut self.max, &mut self.t, f64::abs, false);
    }
}

/// `best[i], at[i] = v, t` with v = `value(x[i])` where `v > best[i]` (or `v < best[i]` with
/// `below`), four points at a time as fixed-size arrays (the form the compiler turns into
/// packed compares and masks; a plain indexed loop stays scalar with a branch per point).
#[inline(always)]
fn keep_if(
    t: f64,
    x: &[f64],
    best: &mut [f64],
    at: &mut [f64],
    value: impl Fn(f64) -> f64,
    below: bool,
) {
    let better = |v: f64, b: f64| if below { v < b } else { v > b };
    let n = x.len();
    let (best, at) = (&mut best[..n], &mut at[..n]);
    let split = n - n % 4;
    let chunks = x[..split]
        .chunks_exact(4)
        .zip(best[..split].chunks_exact_mut(4))
        .zip(at[..split].chunks_exact_mut(4));
    for ((xc, bc), tc) in chunks {
        let xv: [f64; 4] = xc.try_into().expect("4 values");
        let mut bv: [f64; 4] = (&*bc).try_into().expect("4 values");
        let mut tv: [f64; 4] = (&*tc).try_into().expect("4 values");
        for k in 0..4 {
            let v = value(xv[k]);
            let up = better(v, bv[k]);
            bv[k] = if up { v } else { bv[k] };
            tv[k] = if up { t } else { tv[k] };
        }
        bc.copy_from_slice(&bv);
        tc.copy_from_slice(&tv);
    }
    for i in split..n {
        let v = value(x[i]);
        if better(v, best[i]) {
            (best[i], at[i]) = (v, t);
        }
    }
}

/// The largest |x| over the points (from zero) and the first point that reaches it, `None`
/// when every |x| is zero: the scalar scan `if |xᵢ| > m` in two exact passes (a lane-wise max,
/// then the first index equal to it).
#[inline]
pub fn abs_max_first(x: &[f64]) -> Option<(f64, usize)> {
    let mut lanes = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for k in 0..4 {
            let a = c[k].abs();
            lanes[k] = if a > lanes[k] { a } else { lanes[k] };
        }
    }
    for &v in rest {
        let a = v.abs();
        lanes[0] = if a > lanes[0] { a } else { lanes[0] };
    }
    let m = lanes.iter().fold(0.0f64, |m, &a| if a > m { a } else { m });
    if m > 0.0 {
        x.iter().position(|v| v.abs() == m).map(|i| (m, i))
    } else {
        None
    }
}

/// Whether every value of the three fields is finite (no NaN, no ±∞), in one pass without
/// branches.
#[inline]
pub fn all_finite(w: &[f64], m: &[f64], v: &[f64]) -> bool {
    let n = w.len();
    let (m, v) = (&m[..n], &v[..n]);
    let mut ok = true;
    for i in 0..n {
        ok &= (w[i].abs() <= f64::MAX) & (m[i].abs() <= f64::MAX) & (v[i].abs() <= f64::MAX);
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator of awkward values: ties, zeros, signs.
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let k = (s >> 33) % 7;
                match k {
                    0 => 0.0,
                    1 => -0.0,
                    2 => 1.5,
                    3 => -1.5,
                    _ => ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 4.0,
                }
            })
            .collect()
    }

    /// Against the scalar rules the recorder used before: `Extremes::add` and
    /// `if |x| > peak { peak = |x|; t_peak = t }`, at every point, ties and zeros included.
    #[test]
    fn running_extremes_and_abs_peaks_are_the_scalar_rules() {
        for (seed, points, steps) in [(1, 1, 1), (2, 7, 40), (3, 13, 200), (4, 4, 3)] {
            let mut run = Running::new(points);
            let mut abs = RunningAbs::new(points);
            let mut ext = vec![Extremes::default(); points];
            let (mut pk, mut tp) = (vec![0.0f64; points], vec![0.0; points]);
            for s in 0..steps {
                let t = s as f64 * 0.5;
                let x = values(seed * 1000 + s as u64, points);
                run.add(t, &x);
                abs.add(t, &x);
                for i in 0..points {
                    ext[i].add(t, x[i]);
                    if x[i].abs() > pk[i] {
                        (pk[i], tp[i]) = (x[i].abs(), t);
                    }
                }
            }
            let got = run.extremes();
            let (gp, gt) = run.abs_peaks();
            for i in 0..points {
                let (a, b) = (got[i], ext[i]);
                assert_eq!(
                    (a.max.to_bits(), a.t_max, a.min.to_bits(), a.t_min),
                    (b.max.to_bits(), b.t_max, b.min.to_bits(), b.t_min)
                );
                assert_eq!(
                    (gp[i].to_bits(), gt[i]),
                    (pk[i].to_bits(), tp[i]),
                    "point {i}"
                );
                assert_eq!((abs.max[i].to_bits(), abs.t[i]), (pk[i].to_bits(), tp[i]));
            }
        }
    }

    #[test]
    fn abs_max_first_is_the_first_strict_maximum() {
        for (seed, n) in [(5, 0), (6, 1), (7, 5), (8, 33), (9, 101)] {
            let x = values(seed, n);
            let (mut m, mut at) = (0.0f64, None);
            for (i, v) in x.iter().enumerate() {
                if v.abs() > m {
                    (m, at) = (v.abs(), Some(i));
                }
            }
            assert_eq!(abs_max_first(&x), at.map(|i| (m, i)));
        }
        assert_eq!(abs_max_first(&[0.0, -0.0]), None);
    }

    #[test]
    fn all_finite_finds_nan_and_infinities() {
        let w = vec![1.0; 9];
        assert!(all_finite(&w, &w, &w));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for i in [0, 4, 8] {
                let mut x = w.clone();
                x[i] = bad;
                assert!(!all_finite(&x, &w, &w) && !all_finite(&w, &x, &w));
                assert!(!all_finite(&w, &w, &x));
            }
        }
    }
}
