//! Timing of the post-run filters (issue 17) on a record the size of the default sweep's:
//! 9,000 steps × 105 columns. Run: cargo run --release --example filters_timing
use std::time::Instant;
use vbi::lowpass::LowPass;

fn noise(len: usize) -> Vec<f64> {
    let mut s = 0x9e37_79b9_u64;
    (0..len)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

/// The scalar path before issue 17: gather a column, filter it, take its peak.
fn per_column(f: &LowPass, rows: &[f64], width: usize) -> f64 {
    let n = rows.len() / width;
    let (mut raw, mut out, mut scratch) = (Vec::with_capacity(n), Vec::new(), Vec::new());
    let mut sum = 0.0;
    for k in 0..width {
        raw.clear();
        raw.extend(rows.iter().skip(k).step_by(width));
        f.filtfilt(&raw, &mut out, &mut scratch);
        sum += out.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    }
    sum
}

fn main() {
    let (n, width) = (9000, 105);
    let f = LowPass::butterworth(4, 30.0, 1000.0).unwrap();
    let src = noise(n * width);
    // a fresh copy per run, as a run's record is fresh: not in the cache
    let mut evict = vec![0.0f64; 8 << 20];
    for rep in 0..5 {
        let rows = src.clone();
        evict.iter_mut().for_each(|v| *v += 1.0);
        let t = Instant::now();
        let a = per_column(&f, &rows, width);
        let t_old = t.elapsed();
        let rows = src.clone();
        evict.iter_mut().for_each(|v| *v += 1.0);
        let t = Instant::now();
        let b: f64 = f.peaks_columns(&rows, width).iter().map(|p| p.abs).sum();
        let t_new = t.elapsed();
        let t = Instant::now();
        let c: f64 = f.peaks_columns(&rows, width).iter().map(|p| p.abs).sum();
        let t_warm = t.elapsed();
        println!(
            "rep {rep}: per column {t_old:?}, all columns {t_new:?} (warm {t_warm:?}); {}",
            a == b && b == c
        );
    }
    let x = noise(9000);
    for dt in [1e-3, 5e-3] {
        let w = vbi::weighting::WeightingFilter::new(vbi::Weighting::Wk, dt).unwrap();
        let t = Instant::now();
        let mut s = 0.0;
        for _ in 0..20 {
            s += w.apply(&x)[8000];
        }
        println!(
            "weighting Wk, dt {dt}: {:?} per 9,000 samples ({s})",
            t.elapsed() / 20
        );
    }
}
