//! Ride comfort by ISO 2631-1:1997 §6: the weighted r.m.s. acceleration a_w, the maximum
//! transient vibration value MTVV, the fourth-power vibration dose value VDV, the crest
//! factor, and the comfort reactions of Annex C; and the reading of an acceleration history
//! from a CSV file for `vbi comfort`.
//!
//! Input: a uniformly sampled acceleration (m/s², or rad/s² for the rotational weighting We)
//! with its step `dt`. The whole record is weighted first ([`crate::results::weighting`]), then the
//! measures are taken over the evaluation window, so the filter's start-up lies outside a
//! window that starts late enough.

use crate::error::{Result, VbiError};
use crate::results::weighting::{round_sig, Weighting, WeightingFilter};
use serde::Serialize;
use std::path::Path;

/// Largest CSV file `read_history` reads.
pub const MAX_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Two time steps are the same if they differ by at most this fraction of the median step
/// (times printed to a few significant digits are not exactly uniform).
pub const UNIFORM_STEP_TOLERANCE: f64 = 0.01;

/// What to evaluate and over which time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComfortParams {
    pub weighting: Weighting,
    /// time of the first sample, s; `from_s` and `to_s` are on the same axis
    pub t0_s: f64,
    /// start of the evaluation window, s; `None`: the first sample
    pub from_s: Option<f64>,
    /// end of the evaluation window, s; `None`: the last sample
    pub to_s: Option<f64>,
    /// integration time τ of the running r.m.s. for the MTVV, s (ISO 2631-1 §6.3.1: 1 s)
    pub mtvv_tau_s: f64,
}

impl Default for ComfortParams {
    fn default() -> Self {
        ComfortParams {
            weighting: Weighting::Wk,
            t0_s: 0.0,
            from_s: None,
            to_s: None,
            mtvv_tau_s: 1.0,
        }
    }
}

impl ComfortParams {
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, m: String| Err(VbiError::input("", key, m));
        if !self.t0_s.is_finite() {
            return bad("t0", format!("time of the first sample {} s", self.t0_s));
        }
        for (key, v) in [("from", self.from_s), ("to", self.to_s)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return bad(key, format!("{v} s: expected a finite time"));
                }
            }
        }
        if let (Some(a), Some(b)) = (self.from_s, self.to_s) {
            if b <= a {
                return bad(
                    "to",
                    format!("window --from {a} s --to {b} s: expected from < to"),
                );
            }
        }
        if !(self.mtvv_tau_s.is_finite() && self.mtvv_tau_s > 0.0) {
            return bad(
                "mtvv_tau",
                format!(
                    "running r.m.s. integration time {} s: expected > 0",
                    self.mtvv_tau_s
                ),
            );
        }
        Ok(())
    }
}

/// The comfort reactions of ISO 2631-1:1997 Annex C (C.2.3) to the weighted r.m.s.
/// acceleration; the bands overlap, and every band containing a value is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Reaction {
    /// below 0.315 m/s²
    #[serde(rename = "not uncomfortable")]
    NotUncomfortable,
    /// 0.315 to 0.63 m/s²
    #[serde(rename = "a little uncomfortable")]
    ALittleUncomfortable,
    /// 0.5 to 1 m/s²
    #[serde(rename = "fairly uncomfortable")]
    FairlyUncomfortable,
    /// 0.8 to 1.6 m/s²
    #[serde(rename = "uncomfortable")]
    Uncomfortable,
    /// 1.25 to 2.5 m/s²
    #[serde(rename = "very uncomfortable")]
    VeryUncomfortable,
    /// greater than 2 m/s²
    #[serde(rename = "extremely uncomfortable")]
    ExtremelyUncomfortable,
}

impl Reaction {
    pub const ALL: [Reaction; 6] = [
        Reaction::NotUncomfortable,
        Reaction::ALittleUncomfortable,
        Reaction::FairlyUncomfortable,
        Reaction::Uncomfortable,
        Reaction::VeryUncomfortable,
        Reaction::ExtremelyUncomfortable,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Reaction::NotUncomfortable => "not uncomfortable",
            Reaction::ALittleUncomfortable => "a little uncomfortable",
            Reaction::FairlyUncomfortable => "fairly uncomfortable",
            Reaction::Uncomfortable => "uncomfortable",
            Reaction::VeryUncomfortable => "very uncomfortable",
            Reaction::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }

    /// The band's limits in m/s² (Annex C); `None` for an open end.
    pub fn limits(self) -> (Option<f64>, Option<f64>) {
        match self {
            Reaction::NotUncomfortable => (None, Some(0.315)),
            Reaction::ALittleUncomfortable => (Some(0.315), Some(0.63)),
            Reaction::FairlyUncomfortable => (Some(0.5), Some(1.0)),
            Reaction::Uncomfortable => (Some(0.8), Some(1.6)),
            Reaction::VeryUncomfortable => (Some(1.25), Some(2.5)),
            Reaction::ExtremelyUncomfortable => (Some(2.0), None),
        }
    }

    /// "Less than 0.315" and "greater than 2" are open at their limit; the bands between are
    /// closed ("0.315 to 0.63" includes both ends).
    pub fn contains(self, a_w: f64) -> bool {
        match self.limits() {
            (None, Some(hi)) => a_w < hi,
            (Some(lo), None) => a_w > lo,
            (Some(lo), Some(hi)) => (lo..=hi).contains(&a_w),
            (None, None) => true,
        }
    }
}

/// Every Annex C band containing `a_w` (m/s²), in increasing order.
pub fn reaction_bands(a_w: f64) -> Vec<Reaction> {
    Reaction::ALL
        .into_iter()
        .filter(|r| r.contains(a_w))
        .collect()
}

/// The ISO 2631-1 measures of one weighted acceleration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComfortMeasures {
    pub weighting: Weighting,
    /// sampling rate of the input, Hz
    pub sample_rate_hz: f64,
    /// the evaluation window (times of its first and last samples), s
    pub from_s: f64,
    pub to_s: f64,
    /// weighted r.m.s. over the window (§6.1), m/s² (rad/s² for We)
    pub a_w_m_s2: f64,
    /// weighted r.m.s. over the whole record, filter start-up included
    pub a_w_whole_m_s2: f64,
    /// maximum of the running r.m.s. with τ = `mtvv_tau_s`, linear integration (§6.3.1,
    /// eq. 2); `None` if the window is shorter than τ
    pub mtvv_m_s2: Option<f64>,
    pub mtvv_tau_s: f64,
    /// fourth-power vibration dose value (§6.3.2), m/s^1.75 (rad/s^1.75 for We)
    pub vdv_m_s1_75: f64,
    /// largest |weighted acceleration| in the window
    pub peak_m_s2: f64,
    /// peak / a_w (§6.2.1); `None` if a_w = 0
    pub crest_factor: Option<f64>,
    /// the Annex C bands containing a_w; `None` for We (Annex C is for translational
    /// acceleration)
    pub reaction: Option<Vec<Reaction>>,
}

impl ComfortMeasures {
    /// Duration of the window, s.
    pub fn duration_s(&self) -> f64 {
        self.to_s - self.from_s + 1.0 / self.sample_rate_hz
    }

    /// The checks of ISO 2631-1 §6.2.1 and §6.3.3 that say the basic method (a_w) may
    /// underestimate the vibration and the additional measures should be reported with it.
    pub fn notes(&self) -> Vec<String> {
        let mut v = Vec::new();
        if let Some(c) = self.crest_factor {
            if c > 9.0 {
                v.push(format!(
                    "crest factor {c:.2} > 9: a_w alone may underestimate the vibration \
                     (ISO 2631-1 §6.2.1); use MTVV or VDV beside it"
                ));
            }
        }
        if self.a_w_m_s2 > 0.0 {
            if let Some(m) = self.mtvv_m_s2 {
                let r = m / self.a_w_m_s2;
                if r > 1.5 {
                    v.push(format!(
                        "MTVV / a_w = {r:.2} > 1.5: report MTVV beside a_w (ISO 2631-1 §6.3.3)"
                    ));
                }
            }
            let r = self.vdv_m_s1_75 / (self.a_w_m_s2 * self.duration_s().powf(0.25));
            if r > 1.75 {
                v.push(format!(
                    "VDV / (a_w T^1/4) = {r:.2} > 1.75: report VDV beside a_w (ISO 2631-1 §6.3.3)"
                ));
            }
        }
        v
    }
}

/// Root mean square, (1/N Σ x²)^½: the r.m.s. of §6.1 by the rectangle rule.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Fourth-power vibration dose value (§6.3.2, eq. 3): (Σ x⁴ dt)^¼.
pub fn vdv(x: &[f64], dt: f64) -> f64 {
    (x.iter().map(|v| (v * v) * (v * v)).sum::<f64>() * dt).powf(0.25)
}

/// Maximum transient vibration value (§6.3.1): the largest running r.m.s.
/// [1/τ ∫ x² dt over (t − τ, t]]^½, linear integration over windows of round(τ/dt) samples;
/// `None` if `x` is shorter than one window.
///
/// Linear rather than exponential integration: it is the standard's eq. (2) itself, it needs
/// no choice of the state before the record, and a steady signal whose period divides τ has
/// MTVV = r.m.s. exactly (the exponential form ripples by ≈ 1/(2ωτ) about it).
pub fn mtvv(x: &[f64], dt: f64, tau_s: f64) -> Option<f64> {
    let w = ((tau_s / dt).round() as usize).max(1);
    if x.len() < w {
        return None;
    }
    let mut sum: f64 = x[..w].iter().map(|v| v * v).sum();
    let mut best = sum;
    for i in w..x.len() {
        sum += x[i] * x[i] - x[i - w] * x[i - w];
        // the running sum drifts by rounding; resum every window
        if (i + 1) % w == 0 {
            sum = x[i + 1 - w..=i].iter().map(|v| v * v).sum();
        }
        best = best.max(sum);
    }
    Some((best.max(0.0) / w as f64).sqrt())
}

/// The ISO 2631-1 measures of `accel`, sampled every `dt` seconds.
pub fn evaluate(accel: &[f64], dt: f64, params: &ComfortParams) -> Result<ComfortMeasures> {
    params.validate()?;
    let n = accel.len();
    if n < 2 {
        return Err(VbiError::input(
            "",
            "",
            format!("{n} sample(s): the comfort measures need at least two"),
        ));
    }
    if let Some(i) = accel.iter().position(|v| !v.is_finite()) {
        return Err(VbiError::input(
            "",
            "",
            format!(
                "acceleration sample {i} is {}: expected a finite value",
                accel[i]
            ),
        ));
    }
    let filter = WeightingFilter::new(params.weighting, dt)?;
    let y = filter.apply(accel);
    let (i0, i1) = window(n, dt, params)?;
    let seg = &y[i0..=i1];
    let a_w = rms(seg);
    let peak = seg.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    Ok(ComfortMeasures {
        weighting: params.weighting,
        sample_rate_hz: 1.0 / dt,
        from_s: params.t0_s + i0 as f64 * dt,
        to_s: params.t0_s + i1 as f64 * dt,
        a_w_m_s2: a_w,
        a_w_whole_m_s2: rms(&y),
        mtvv_m_s2: mtvv(seg, dt, params.mtvv_tau_s),
        mtvv_tau_s: params.mtvv_tau_s,
        vdv_m_s1_75: vdv(seg, dt),
        peak_m_s2: peak,
        crest_factor: (a_w > 0.0).then(|| peak / a_w),
        reaction: (params.weighting != Weighting::We).then(|| reaction_bands(a_w)),
    })
}

/// First and last sample index inside [from, to] (a millionth of a step of slack).
fn window(n: usize, dt: f64, p: &ComfortParams) -> Result<(usize, usize)> {
    let t_end = p.t0_s + (n - 1) as f64 * dt;
    let eps = 1e-6;
    let i0 = match p.from_s {
        None => 0,
        Some(f) => ((f - p.t0_s) / dt - eps).ceil().max(0.0) as usize,
    };
    let i1 = match p.to_s {
        None => n - 1,
        Some(t) => {
            let k = ((t - p.t0_s) / dt + eps).floor();
            if k < 0.0 {
                usize::MAX
            } else {
                (k as usize).min(n - 1)
            }
        }
    };
    if i1 == usize::MAX || i0 >= n || i1 <= i0 {
        return Err(VbiError::input(
            "",
            "",
            format!(
                "window {} … {} s holds fewer than two samples of the record {} … {} s",
                p.from_s.map_or("start".into(), |v| format!("{v}")),
                p.to_s.map_or("end".into(), |v| format!("{v}")),
                round_sig(p.t0_s),
                round_sig(t_end)
            ),
        ));
    }
    Ok((i0, i1))
}

/// How a history with non-uniform time steps was made uniform.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resampling {
    pub min_step_s: f64,
    pub max_step_s: f64,
    /// the uniform step used: the median of the file's steps
    pub step_s: f64,
    pub samples_in: usize,
    pub samples_out: usize,
}

/// One column of a CSV history, on a uniform time grid.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// time of the first sample, s
    pub t0_s: f64,
    /// uniform step, s
    pub dt_s: f64,
    pub values: Vec<f64>,
    /// `Some` if the file's steps were not uniform and the values were interpolated linearly
    /// onto a uniform grid at the median step
    pub resampled: Option<Resampling>,
}

impl History {
    pub fn sample_rate_hz(&self) -> f64 {
        1.0 / self.dt_s
    }

    /// Time of the last sample, s.
    pub fn t_end_s(&self) -> f64 {
        self.t0_s + (self.values.len() - 1) as f64 * self.dt_s
    }
}

/// Read `column` against `time_column` from the CSV file at `path` (a header row, then one
/// row per sample, times increasing). Refuses a file over 64 MiB, a missing column (naming
/// the columns there are), an empty, non-numeric or non-finite cell of the two columns
/// (naming its line and column), fewer than two rows, and times that do not increase.
/// Steps differing from their median by more than 1 % are resampled (see [`Resampling`]).
pub fn read_history(path: &Path, column: &str, time_column: &str) -> Result<History> {
    let file = path.display().to_string();
    let err = |line: Option<usize>, key: &str, message: String| VbiError::Input {
        file: file.clone(),
        line,
        key: key.to_string(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| VbiError::io(path, e))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(err(
            None,
            "",
            format!(
                "file of {:.1} MiB is over the {} MiB limit of `vbi comfort`",
                meta.len() as f64 / (1024.0 * 1024.0),
                MAX_FILE_BYTES / (1024 * 1024)
            ),
        ));
    }
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| csv_error(&file, e))?;
    let headers = rdr.headers().map_err(|e| csv_error(&file, e))?.clone();
    if headers.iter().all(str::is_empty) {
        return Err(err(
            Some(1),
            "",
            "no header row: expected the column names on the first line".into(),
        ));
    }
    let find = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            let cols: Vec<&str> = headers.iter().collect();
            err(
                Some(1),
                name,
                format!("no such column; the columns are: {}", cols.join(", ")),
            )
        })
    };
    let it = find(time_column)?;
    let iv = find(column)?;
    let mut t = Vec::new();
    let mut v = Vec::new();
    let mut lines = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| csv_error(&file, e))?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        let cell = |i: usize, name: &str| -> Result<f64> {
            let s = rec.get(i).unwrap_or("");
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(x) => Err(err(
                    Some(line),
                    name,
                    format!("{x}: expected a finite number"),
                )),
                Err(_) => Err(err(Some(line), name, format!("`{s}` is not a number"))),
            }
        };
        t.push(cell(it, time_column)?);
        v.push(cell(iv, column)?);
        lines.push(line);
    }
    let n = t.len();
    if n < 2 {
        return Err(err(
            None,
            "",
            format!("{n} data row(s): at least two samples are needed"),
        ));
    }
    let mut steps = Vec::with_capacity(n - 1);
    for i in 1..n {
        let h = t[i] - t[i - 1];
        if h <= 0.0 {
            return Err(err(
                Some(lines[i]),
                time_column,
                format!(
                    "time {} s does not increase (previous row {} s)",
                    t[i],
                    t[i - 1]
                ),
            ));
        }
        steps.push(h);
    }
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let k = sorted.len();
    let median = if k % 2 == 1 {
        sorted[k / 2]
    } else {
        0.5 * (sorted[k / 2 - 1] + sorted[k / 2])
    };
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let uniform = (max - median).max(median - min) <= UNIFORM_STEP_TOLERANCE * median;
    if uniform {
        return Ok(History {
            t0_s: t[0],
            dt_s: (t[n - 1] - t[0]) / (n - 1) as f64,
            values: v,
            resampled: None,
        });
    }
    let m = ((t[n - 1] - t[0]) / median + 1e-6).floor() as usize + 1;
    let mut out = Vec::with_capacity(m);
    let mut j = 0;
    for k in 0..m {
        let tk = t[0] + k as f64 * median;
        while j + 2 < n && t[j + 1] < tk {
            j += 1;
        }
        let s = ((tk - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
        out.push(v[j] + s * (v[j + 1] - v[j]));
    }
    Ok(History {
        t0_s: t[0],
        dt_s: median,
        resampled: Some(Resampling {
            min_step_s: min,
            max_step_s: max,
            step_s: median,
            samples_in: n,
            samples_out: out.len(),
        }),
        values: out,
    })
}

fn csv_error(file: &str, e: csv::Error) -> VbiError {
    let line = e.position().map(|p| p.line() as usize);
    match e.into_kind() {
        csv::ErrorKind::Io(source) => VbiError::io(file, source),
        kind => VbiError::Input {
            file: file.to_string(),
            line,
            key: String::new(),
            message: match kind {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("{len} field(s) where the header has {expected_len}"),
                csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
                other => format!("{other:?}"),
            },
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, SQRT_2};

    fn sine(f: f64, amplitude: f64, seconds: f64, fs: f64) -> Vec<f64> {
        let n = (seconds * fs).round() as usize;
        (0..n)
            .map(|i| amplitude * (2.0 * PI * f * i as f64 / fs).sin())
            .collect()
    }

    fn close(got: f64, want: f64, rel: f64) -> bool {
        ((got - want) / want).abs() < rel
    }

    #[test]
    fn a_w_of_unit_sines_matches_iso_2631_table_3() {
        // issue 15: 1 m/s² for 20 s at 5, 0.5 and 31.5 Hz; weighting factors of ISO 2631-1
        // Table 3 (Wk: 1.039, 0.418, 0.405); r.m.s. of a sine = amplitude/√2; ±1 %.
        // Evaluated over 4 … 20 s (whole periods of all three), past the start-up of the
        // 0.4 Hz high pass (its envelope exp(−0.707 · 2π · 0.4 t) is 8e-4 at 4 s).
        let p = ComfortParams {
            from_s: Some(4.0),
            to_s: Some(20.0),
            ..Default::default()
        };
        for (f, table) in [(5.0, 1.039), (0.5, 0.418), (31.5, 0.405)] {
            assert!(close(Weighting::Wk.magnitude(f), table, 0.001));
            let x = sine(f, 1.0, 20.0 + 0.5e-3, 1000.0);
            let m = evaluate(&x, 1e-3, &p).unwrap();
            assert!(
                close(m.a_w_m_s2, table / SQRT_2, 0.01),
                "{f} Hz: a_w {} vs {}",
                m.a_w_m_s2,
                table / SQRT_2
            );
        }
    }

    #[test]
    fn a_w_over_the_whole_20_s_record_includes_the_filter_start_up() {
        // over the whole record the start-up counts: within ±1 % of the table at 5 Hz and
        // 31.5 Hz, but not at 0.5 Hz, next to the 0.4 Hz high pass (−1.8 %); sources as above
        for (f, table) in [(5.0, 1.039), (31.5, 0.405)] {
            let x = sine(f, 1.0, 20.0, 1000.0);
            let m = evaluate(&x, 1e-3, &ComfortParams::default()).unwrap();
            assert!(close(m.a_w_m_s2, table / SQRT_2, 0.01), "{f} Hz");
            assert_eq!(m.a_w_m_s2, m.a_w_whole_m_s2);
        }
        let x = sine(0.5, 1.0, 20.0, 1000.0);
        let m = evaluate(&x, 1e-3, &ComfortParams::default()).unwrap();
        assert!(!close(m.a_w_m_s2, 0.418 / SQRT_2, 0.01), "{}", m.a_w_m_s2);
    }

    #[test]
    fn settled_window_measures_of_a_sine_match_their_closed_forms() {
        // 5 Hz, 2 m/s², 25 s at 1000 Hz; window 5 … 25 s, past the filter's start-up
        let (f, amp, fs) = (5.0, 2.0, 1000.0);
        let x = sine(f, amp, 25.0 + 0.5 / fs, fs);
        let p = ComfortParams {
            from_s: Some(5.0),
            to_s: Some(25.0),
            ..Default::default()
        };
        let m = evaluate(&x, 1.0 / fs, &p).unwrap();
        let a = amp * Weighting::Wk.magnitude(f); // weighted amplitude, exact |Wk|
        let t = m.duration_s();
        assert!(close(t, 20.0 + 1.0 / fs, 1e-12));
        // the digital filter's gain is within 0.05 % of |Wk| (weighting.rs); the window's
        // ends cut the sine at arbitrary phase, within one sample of 100 whole periods
        assert!(close(m.a_w_m_s2, a / SQRT_2, 1e-3), "{}", m.a_w_m_s2);
        // MTVV of a steady sine: its r.m.s. (τ = 1 s holds 5 periods)
        assert!(close(m.mtvv_m_s2.unwrap(), a / SQRT_2, 1e-3));
        // VDV: ∫ (a sin)⁴ dt over whole periods = 3 a⁴ T / 8
        assert!(close(m.vdv_m_s1_75, a * (3.0 * t / 8.0).powf(0.25), 1e-3));
        // crest factor of a sine: √2
        assert!(close(m.crest_factor.unwrap(), SQRT_2, 1e-3));
        assert!(m.notes().is_empty());
    }

    #[test]
    fn vdv_of_a_sine_is_its_closed_form() {
        // ∫₀ᵀ (A sin ωt)⁴ dt = 3 A⁴ T / 8 over whole periods; the rectangle rule is exact for
        // a trigonometric polynomial of degree 4 sampled more than 4 times a period
        let (amp, f, fs, secs) = (1.5, 2.0, 1000.0, 10.0);
        let x = sine(f, amp, secs, fs);
        let want = amp * (3.0 * secs / 8.0).powf(0.25);
        assert!(close(vdv(&x, 1.0 / fs), want, 1e-12));
    }

    #[test]
    fn mtvv_of_a_steady_sine_is_its_rms() {
        // 5 Hz at 1000 Hz: each 1 s window holds 5 whole periods, mean of sin² = ½ exactly
        let x = sine(5.0, 1.0, 10.0, 1000.0);
        let m = mtvv(&x, 1e-3, 1.0).unwrap();
        assert!((m - rms(&x)).abs() < 1e-12);
        assert!((m - 1.0 / SQRT_2).abs() < 1e-12);
    }

    #[test]
    fn mtvv_of_a_sine_not_fitting_the_window_is_its_closed_form() {
        // mean of sin²(ωt) over (t − τ, t] = ½ − cos(2ωt − ωτ) sin(ωτ) / (2ωτ); its maximum
        // ½ + |sin ωτ| / (2ωτ); at 1.3 Hz, τ = 1 s; sampling at 1000 Hz
        let f = 1.3;
        let w = 2.0 * PI * f;
        let want = (0.5 + (w * 1.0).sin().abs() / (2.0 * w)).sqrt();
        let x = sine(f, 1.0, 10.0, 1000.0);
        let got = mtvv(&x, 1e-3, 1.0).unwrap();
        assert!(close(got, want, 1e-4), "{got} vs {want}");
        assert!(got > rms(&x) * 1.02);
        // shorter than one window: no MTVV
        assert!(mtvv(&x[..999], 1e-3, 1.0).is_none());
    }

    #[test]
    fn reaction_bands_at_their_edges() {
        use Reaction::*;
        // ISO 2631-1 Annex C: < 0.315; 0.315–0.63; 0.5–1; 0.8–1.6; 1.25–2.5; > 2 (m/s²)
        let cases: [(f64, &[Reaction]); 14] = [
            (0.0, &[NotUncomfortable]),
            (0.3149, &[NotUncomfortable]),
            (0.315, &[ALittleUncomfortable]),
            (0.4999, &[ALittleUncomfortable]),
            (0.5, &[ALittleUncomfortable, FairlyUncomfortable]),
            (0.63, &[ALittleUncomfortable, FairlyUncomfortable]),
            (0.6301, &[FairlyUncomfortable]),
            (0.8, &[FairlyUncomfortable, Uncomfortable]),
            (1.0, &[FairlyUncomfortable, Uncomfortable]),
            (1.0001, &[Uncomfortable]),
            (1.25, &[Uncomfortable, VeryUncomfortable]),
            (2.0, &[VeryUncomfortable]),
            (2.5, &[VeryUncomfortable, ExtremelyUncomfortable]),
            (2.5001, &[ExtremelyUncomfortable]),
        ];
        for (a, want) in cases {
            assert_eq!(reaction_bands(a), want, "a_w = {a}");
        }
        assert_eq!(reaction_bands(1.6), [Uncomfortable, VeryUncomfortable]);
        assert_eq!(
            reaction_bands(1.6001),
            [VeryUncomfortable],
            "1.6 closes `uncomfortable`"
        );
        assert_eq!(
            serde_json::to_string(&reaction_bands(0.5)).unwrap(),
            r#"["a little uncomfortable","fairly uncomfortable"]"#
        );
    }

    #[test]
    fn rotational_weighting_reports_no_annex_c_band() {
        let x = sine(1.0, 0.1, 5.0, 1000.0);
        let p = ComfortParams {
            weighting: Weighting::We,
            ..Default::default()
        };
        assert!(evaluate(&x, 1e-3, &p).unwrap().reaction.is_none());
    }

    #[test]
    fn bad_input_is_refused() {
        let p = ComfortParams::default();
        assert!(evaluate(&[1.0], 1e-3, &p).is_err());
        assert!(evaluate(&[1.0, f64::NAN, 0.0], 1e-3, &p).is_err());
        let e = evaluate(&[0.0; 100], 0.01, &p).unwrap_err();
        assert!(e.to_string().contains("sampling rate 100 Hz"), "{e}");
        let backwards = ComfortParams {
            from_s: Some(2.0),
            to_s: Some(1.0),
            ..p
        };
        assert!(backwards.validate().is_err());
        let outside = ComfortParams {
            from_s: Some(5.0),
            ..p
        };
        assert!(evaluate(&[0.0; 100], 1e-3, &outside).is_err());
        let tau = ComfortParams {
            mtvv_tau_s: 0.0,
            ..p
        };
        assert!(tau.validate().is_err());
        assert!(ComfortParams::default().validate().is_ok());
    }

    fn temp_csv(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("vbi-comfort-{}-{name}.csv", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn read_history_resamples_non_uniform_steps_linearly_at_the_median_step() {
        // a straight line v = 3 t + 1 is reproduced exactly by linear interpolation
        let times = [0.0, 0.001, 0.002, 0.0035, 0.004, 0.005, 0.0062, 0.007];
        let mut text = String::from("t_s,a\n");
        for t in times {
            text += &format!("{t},{}\n", 3.0 * t + 1.0);
        }
        let p = temp_csv("resample", &text);
        let h = read_history(&p, "a", "t_s").unwrap();
        let r = h.resampled.clone().unwrap();
        assert_eq!(r.step_s, 0.001); // median of the steps
        assert_eq!((r.samples_in, r.samples_out), (8, 8));
        for (k, v) in h.values.iter().enumerate() {
            assert!((v - (3.0 * k as f64 * 0.001 + 1.0)).abs() < 1e-12);
        }
        std::fs::remove_file(p).ok();
    }

    #[test]
    fn read_history_keeps_nearly_uniform_steps() {
        // times printed to 4 decimals of a 1/3 ms step: steps 0.0003 or 0.0004 differ from
        // the median by more than 1 %, so they are resampled; printed to 7 decimals they are
        // uniform within 1 % and kept
        let mut text = String::from("t_s,a\n");
        for i in 0..30 {
            text += &format!("{:.7},{i}\n", i as f64 / 3000.0);
        }
        let p = temp_csv("uniform", &text);
        let h = read_history(&p, "a", "t_s").unwrap();
        assert!(h.resampled.is_none());
        // step from the end times, each printed within 5e-8 s: error ≤ 1e-7 / 29
        assert!((h.dt_s - 1.0 / 3000.0).abs() < 1e-7 / 29.0);
        std::fs::remove_file(&p).ok();
        let mut text = String::from("t_s,a\n");
        for i in 0..30 {
            text += &format!("{:.4},{i}\n", i as f64 / 3000.0);
        }
        std::fs::write(&p, text).unwrap();
        assert!(read_history(&p, "a", "t_s").unwrap().resampled.is_some());
        std::fs::remove_file(p).ok();
    }

    #[test]
    fn measures_serialise_with_the_issue_s_field_names() {
        let x = sine(5.0, 1.0, 3.0, 1000.0);
        let m = evaluate(&x, 1e-3, &ComfortParams::default()).unwrap();
        let j = serde_json::to_value(&m).unwrap();
        for key in [
            "a_w_m_s2",
            "mtvv_m_s2",
            "vdv_m_s1_75",
            "crest_factor",
            "reaction",
        ] {
            assert!(j.get(key).is_some(), "{key}");
        }
        assert_eq!(j["weighting"], "wk");
    }
}
