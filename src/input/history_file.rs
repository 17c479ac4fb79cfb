//! An acceleration history from a CSV file for `vbi comfort`: one column against a time column,
//! made uniform in time; errors name the file, the line and the column.

use crate::error::{Result, VbiError};
use crate::number_text::num;
use crate::results::weighting::round_sig;
use serde::Serialize;
use std::path::Path;

/// Largest CSV file `read_history` reads (the cap of every input file, `read::read_input`).
pub const MAX_FILE_BYTES: u64 = crate::input::read::MAX_INPUT_BYTES;

/// Two time steps are the same if they differ by at most this fraction of the median step
/// (times printed to a few significant digits are not exactly uniform).
pub const UNIFORM_STEP_TOLERANCE: f64 = 0.01;

/// Uneven steps are resampled only within this factor of the median step (and
/// [`UNIFORM_STEP_TOLERANCE`] for rounding): a longer step is a gap in the record, a shorter one
/// would be lost by the resampling, and both are refused naming the row. It also bounds the
/// resampled history to twice the file's samples.
pub const MAX_STEP_RATIO: f64 = 2.0;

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
/// (naming its line and column), fewer than two rows, times that do not increase and a step
/// beyond [`MAX_STEP_RATIO`] of the median (naming its line). Steps differing from their
/// median by more than 1 % are resampled (see [`Resampling`]).
pub fn read_history(path: &Path, column: &str, time_column: &str) -> Result<History> {
    let file = path.display().to_string();
    let err = |line: Option<usize>, key: &str, message: String| VbiError::Input {
        file: file.clone(),
        line,
        key: key.to_string(),
        message,
    };
    let text = crate::input::read::read_input(path, "history file")?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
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
    let (t, v, lines) = read_rows(rdr, &file, it, iv, time_column, column)?;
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
                    num(t[i]),
                    num(t[i - 1])
                ),
            ));
        }
        steps.push(h);
    }
    let median = median(&steps);
    let slack = MAX_STEP_RATIO * (1.0 + UNIFORM_STEP_TOLERANCE);
    if let Some(i) = (1..n).find(|&i| !(median / slack..=median * slack).contains(&steps[i - 1])) {
        let h = steps[i - 1];
        let (what, ratio) = if h > median {
            ("longer than", h / median)
        } else {
            ("shorter than", median / h)
        };
        return Err(err(
            Some(lines[i]),
            time_column,
            format!(
                "time {} s is {} s after the previous row ({} s), {} times {what} the median step \
                 {} s (a gap, or uneven sampling): steps are resampled only within a factor {} \
                 of the median; split the record there, or sample it evenly",
                num(t[i]),
                num(h),
                num(t[i - 1]),
                num(round_sig(ratio)),
                num(median),
                num(MAX_STEP_RATIO)
            ),
        ));
    }
    Ok(uniform_grid(t, v, steps, median))
}

/// The median of `steps` (not empty).
fn median(steps: &[f64]) -> f64 {
    let mut sorted = steps.to_vec();
    sorted.sort_by(f64::total_cmp);
    let k = sorted.len();
    if k % 2 == 1 {
        sorted[k / 2]
    } else {
        0.5 * (sorted[k / 2 - 1] + sorted[k / 2])
    }
}

/// The time and value columns (`it`, `iv`) of every record, with each record's line.
fn read_rows(
    mut rdr: csv::Reader<&[u8]>,
    file: &str,
    it: usize,
    iv: usize,
    time_column: &str,
    column: &str,
) -> Result<(Vec<f64>, Vec<f64>, Vec<usize>)> {
    let err = |line: Option<usize>, key: &str, message: String| VbiError::Input {
        file: file.to_string(),
        line,
        key: key.to_string(),
        message,
    };
    let mut t = Vec::new();
    let mut v = Vec::new();
    let mut lines = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| csv_error(file, e))?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        let cell = |i: usize, name: &str| -> Result<f64> {
            let s = rec.get(i).unwrap_or("");
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(x) => Err(err(
                    Some(line),
                    name,
                    format!("{}: expected a finite number", num(x)),
                )),
                Err(_) => Err(err(Some(line), name, format!("`{s}` is not a number"))),
            }
        };
        t.push(cell(it, time_column)?);
        v.push(cell(iv, column)?);
        lines.push(line);
    }
    Ok((t, v, lines))
}

/// The samples on a uniform grid: as they are when every step is within
/// [`UNIFORM_STEP_TOLERANCE`] of the median, else interpolated linearly at the median step.
fn uniform_grid(t: Vec<f64>, v: Vec<f64>, steps: Vec<f64>, median: f64) -> History {
    let n = t.len();
    let (min, max) = steps
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &h| (a.min(h), b.max(h)));
    let uniform = (max - median).max(median - min) <= UNIFORM_STEP_TOLERANCE * median;
    if uniform {
        return History {
            t0_s: t[0],
            dt_s: (t[n - 1] - t[0]) / (n - 1) as f64,
            values: v,
            resampled: None,
        };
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
    History {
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
    }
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
