//! Summary statistics of a study's outputs: mean, standard deviation, percentiles (linear
//! interpolation between order statistics, Hyndman & Fan's definition 7, numpy's default) and
//! each percentile's bootstrap confidence interval (the percentile method, Efron & Tibshirani,
//! *An Introduction to the Bootstrap*, 1993, ch. 13), resampled with the study's seeded streams
//! so the intervals are the same on every run.

use crate::campaign::sample::Stream;

/// The percentiles reported for every output.
pub const PERCENTILES: [f64; 4] = [5.0, 50.0, 95.0, 99.0];
/// Coverage of the bootstrap confidence intervals.
pub const CONFIDENCE: f64 = 0.95;

/// The p-th percentile (0 ≤ p ≤ 100) of ascending `sorted` values (definition 7).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * p / 100.0;
            let lo = (h.floor() as usize).min(n - 1);
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// One percentile with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    pub value: f64,
    pub ci_low: f64,
    pub ci_high: f64,
}

/// The statistics of one output over one group of tasks.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// tasks with a value (an empty cell, e.g. no comfort rating, is left out)
    pub count: usize,
    pub mean: f64,
    /// sample standard deviation (n − 1)
    pub sd: f64,
    pub min: f64,
    pub max: f64,
    /// p5, p50, p95, p99 in the order of [`PERCENTILES`]
    pub percentiles: Vec<Estimate>,
}

/// Summarise `values` (NaN entries are skipped) with `resamples` bootstrap resamples drawn from
/// the streams of (`seed`, resample, `key`).
pub fn summarize(values: &[f64], resamples: usize, seed: u64, key: &str) -> Summary {
    let mut x: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
    x.sort_by(f64::total_cmp);
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    // the bootstrap distribution of every percentile
    let mut boot: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); PERCENTILES.len()];
    let mut r = vec![0.0; n];
    if n > 1 {
        for b in 0..resamples {
            let mut s = Stream::new(seed, b as u64, key);
            for v in r.iter_mut() {
                *v = x[s.below(n as u64) as usize];
            }
            r.sort_unstable_by(f64::total_cmp);
            for (k, &p) in PERCENTILES.iter().enumerate() {
                boot[k].push(percentile(&r, p));
            }
        }
    }
    let tail = 50.0 * (1.0 - CONFIDENCE);
    let percentiles = PERCENTILES
        .iter()
        .zip(boot.iter_mut())
        .map(|(&p, bs)| {
            bs.sort_unstable_by(f64::total_cmp);
            let value = percentile(&x, p);
            let (ci_low, ci_high) = if bs.is_empty() {
                (f64::NAN, f64::NAN)
            } else {
                (percentile(bs, tail), percentile(bs, 100.0 - tail))
            };
            Estimate {
                value,
                ci_low,
                ci_high,
            }
        })
        .collect();
    Summary {
        count: n,
        mean: if n > 0 { mean } else { f64::NAN },
        sd,
        min: x.first().copied().unwrap_or(f64::NAN),
        max: x.last().copied().unwrap_or(f64::NAN),
        percentiles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        // numpy.percentile([1, 2, 3, 4], [0, 25, 50, 90, 100]) = [1, 1.75, 2.5, 3.7, 4]
        let x = [1.0, 2.0, 3.0, 4.0];
        for (p, v) in [
            (0.0, 1.0),
            (25.0, 1.75),
            (50.0, 2.5),
            (90.0, 3.7),
            (100.0, 4.0),
        ] {
            assert!((percentile(&x, p) - v).abs() < 1e-12, "{p}");
        }
        assert_eq!(percentile(&[5.0], 95.0), 5.0);
        assert!(percentile(&[], 50.0).is_nan());
    }

    #[test]
    fn the_bootstrap_intervals_hold_the_estimate_and_shrink_with_the_sample() {
        // uniform samples on (0, 1): the p-th percentile is p/100, its standard error
        // sqrt(q (1 − q) / n) (the order statistic's asymptotic variance with density 1)
        let width = |n: u64| {
            let mut s = Stream::new(5, 0, "u");
            let x: Vec<f64> = (0..n).map(|_| s.uniform()).collect();
            let sm = summarize(&x, 400, 11, "u");
            assert_eq!(sm.count, n as usize);
            let e = sm.percentiles[2];
            assert!(e.ci_low <= e.value && e.value <= e.ci_high, "{e:?}");
            let se = (0.95f64 * 0.05 / n as f64).sqrt();
            // the 95 % interval is about 2 × 1.96 standard errors wide, and holds 0.95
            // within a few of them
            assert!((e.value - 0.95).abs() < 5.0 * se, "{e:?} n = {n}");
            assert!(e.ci_high - e.ci_low < 8.0 * se && e.ci_high - e.ci_low > 1.0 * se);
            e.ci_high - e.ci_low
        };
        let (w1, w2) = (width(1000), width(16_000));
        // a sixteenth the variance: a quarter the width, within the bootstrap's own scatter
        assert!((w1 / w2 - 4.0).abs() < 1.5, "{w1} {w2}");
        let s = summarize(&[1.0, f64::NAN, 3.0], 10, 1, "k");
        assert_eq!((s.count, s.mean, s.sd), (2, 2.0, 2f64.sqrt()));
    }
}
