//! What a shard's manifest says about its study, as `vbi study merge` reads it back: the
//! identity (hash, task count, seed, samples, bootstrap) checked for range, the varied keys with
//! their grids and distributions, and each row of `results.csv` checked cell by cell against it
//! (a task index of that shard, the task's own parameter values, finite outputs).

use crate::campaign::sample::{Bounded, Distribution};
use crate::campaign::vary::{grid_digits, Values, Varied, MAX_TASKS};
use crate::error::{Result, VbiError};

/// Grids up to this many values are written out in the manifest (and checked value by value);
/// longer ones by their count and bounds.
const LISTED: usize = 10_000;

/// The output columns that always hold a number (the others may be empty).
const REQUIRED: [&str; 2] = [
    crate::results::schema::Q::YMaxmax.name(),
    crate::results::schema::Q::MMaxmax.name(),
];

/// The manifest fields that every shard of one study has the same.
pub const IDENTITY: [&str; 11] = [
    "study_hash",
    "tasks_total",
    "seed",
    "samples",
    "bootstrap",
    "method",
    "group_by",
    "parameters",
    "outputs",
    "statistics",
    "varied",
];

/// A varied key in the manifest: `key`, `column`, `integer` and `grid` (its values), or
/// `grid_count`, `grid_min`, `grid_max`, or `distribution` with its parameters and bounds.
pub fn describe(v: &Varied) -> serde_json::Value {
    let mut o = serde_json::json!({ "key": v.key, "column": v.column, "integer": v.integer });
    match &v.values {
        Values::Grid(g) if g.len() <= LISTED => o["grid"] = serde_json::json!(g),
        Values::Grid(g) => {
            let (lo, hi) = g
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            o["grid_count"] = serde_json::json!(g.len());
            o["grid_min"] = serde_json::json!(lo);
            o["grid_max"] = serde_json::json!(hi);
        }
        Values::Random(b) => {
            o["distribution"] = match b.dist {
                Distribution::Normal { mean, sd } => {
                    serde_json::json!({ "name": "normal", "mean": mean, "sd": sd })
                }
                Distribution::Uniform { low, high } => {
                    serde_json::json!({ "name": "uniform", "low": low, "high": high })
                }
                Distribution::LogNormal { mu, sigma } => {
                    serde_json::json!({ "name": "lognormal", "mu": mu, "sigma": sigma })
                }
            };
            o["distribution"]["min"] = serde_json::json!(b.min);
            o["distribution"]["max"] = serde_json::json!(b.max);
        }
    }
    o
}

/// How one parameter column is checked.
#[derive(Debug, Clone)]
enum Param {
    /// a grid key: its values (None: too many to list) with their count and bounds
    Grid {
        values: Option<Vec<f64>>,
        count: u64,
        min: f64,
        max: f64,
    },
    /// a random key, drawn again for the task
    Random(Bounded),
}

#[derive(Debug, Clone)]
struct Column {
    key: String,
    name: String,
    integer: bool,
    param: Param,
}

/// A study as its manifest describes it.
#[derive(Debug, Clone)]
pub struct Schema {
    pub hash: String,
    pub total: u64,
    pub seed: u64,
    pub samples: u64,
    pub bootstrap: usize,
    params: Vec<Column>,
    outputs: Vec<String>,
}

/// The manifest's `field` as a whole number in `range`, or an error naming it.
fn whole(
    m: &serde_json::Value,
    field: &str,
    range: std::ops::RangeInclusive<u64>,
    bad: &dyn Fn(&str, String) -> VbiError,
) -> Result<u64> {
    m[field]
        .as_u64()
        .filter(|v| range.contains(v))
        .ok_or_else(|| {
            bad(
                field,
                format!(
                    "= {}: expected a whole number from {} to {}",
                    m[field],
                    range.start(),
                    range.end()
                ),
            )
        })
}

fn number(v: &serde_json::Value) -> Option<f64> {
    v.as_f64().filter(|x| x.is_finite())
}

fn strings(m: &serde_json::Value, field: &str) -> Option<Vec<String>> {
    m[field]
        .as_array()?
        .iter()
        .map(|v| v.as_str().map(String::from))
        .collect()
}

impl Schema {
    /// The study of a manifest; `bad(field, message)` makes its errors.
    pub fn from_manifest(
        m: &serde_json::Value,
        bad: &dyn Fn(&str, String) -> VbiError,
    ) -> Result<Schema> {
        let hash = m["study_hash"]
            .as_str()
            .filter(|h| h.len() == 16 && h.bytes().all(|b| b.is_ascii_hexdigit()))
            .ok_or_else(|| {
                bad(
                    "study_hash",
                    format!("= {}: expected 16 hex digits", m["study_hash"]),
                )
            })?
            .to_string();
        let total = whole(m, "tasks_total", 1..=MAX_TASKS, bad)?;
        let seed = whole(m, "seed", 0..=u64::MAX, bad)?;
        let samples = whole(m, "samples", 1..=MAX_TASKS, bad)?;
        let bootstrap = whole(m, "bootstrap", 10..=100_000, bad)? as usize;
        let outputs = strings(m, "outputs")
            .filter(|o| REQUIRED.iter().all(|r| o.iter().any(|c| c == r)))
            .ok_or_else(|| {
                bad(
                    "outputs",
                    format!(
                        "= {}: expected the output columns of `vbi study`",
                        m["outputs"]
                    ),
                )
            })?;
        let list = m["varied"].as_array().filter(|v| !v.is_empty()).ok_or_else(|| {
            bad(
                "varied",
                "missing or empty: expected the varied keys (a manifest of this vbi version; re-run the shard)".into(),
            )
        })?;
        let params = list
            .iter()
            .enumerate()
            .map(|(i, v)| {
                column(v).ok_or_else(|| {
                    bad(
                        &format!("varied[{i}]"),
                        format!("= {v}: expected a varied key with its grid or distribution"),
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let grid = params.iter().try_fold(1u64, |a, c| match c.param {
            Param::Grid { count, .. } => a.checked_mul(count),
            Param::Random(_) => Some(a),
        });
        if grid.and_then(|g| g.checked_mul(samples)) != Some(total) {
            return Err(bad(
                "tasks_total",
                format!("= {total}: expected the grid's combinations times `samples` = {samples}"),
            ));
        }
        Ok(Schema {
            hash,
            total,
            seed,
            samples,
            bootstrap,
            params,
            outputs,
        })
    }

    /// The columns of `results.csv`: `task`, the varied keys, the outputs.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["task".to_string()];
        h.extend(self.params.iter().map(|c| c.name.clone()));
        h.extend(self.outputs.iter().cloned());
        h
    }

    /// The parameter values of task `index` (grid values; None where a grid is too long to
    /// list, drawn values for the random keys).
    fn values(&self, index: u64) -> Result<Vec<Option<f64>>> {
        let sizes: Vec<u64> = (self.params.iter())
            .filter_map(|c| match c.param {
                Param::Grid { count, .. } => Some(count),
                Param::Random(_) => None,
            })
            .collect();
        let mut digits = grid_digits(&sizes, self.samples, index).into_iter();
        self.params
            .iter()
            .map(|c| match &c.param {
                Param::Grid { values, .. } => {
                    let d = digits.next().unwrap_or(0) as usize;
                    Ok(values.as_ref().and_then(|v| v.get(d).copied()))
                }
                Param::Random(b) => b.draw(self.seed, index, &c.key).map(Some),
            })
            .collect()
    }

    /// Check one row of shard `k`/`n`'s table and give its task index; `at(column, message)`
    /// makes the error, which names the row's line and the column.
    pub fn check_row(
        &self,
        row: &[String],
        (k, n): (u64, u64),
        at: &dyn Fn(&str, String) -> VbiError,
    ) -> Result<u64> {
        let task = row[0].as_str();
        let index: u64 = task
            .parse()
            .ok()
            .filter(|&i| i < self.total)
            .ok_or_else(|| {
                at(
                    "task",
                    format!(
                        "= {task:?}: expected a task of this study, a whole number from 0 to {}",
                        self.total - 1
                    ),
                )
            })?;
        if index % n != k {
            return Err(at(
                "task",
                format!("= {index}: not a task of this shard {k}/{n} (its tasks are ≡ {k} mod {n}): was the row moved from another shard?"),
            ));
        }
        let expected = self.values(index)?;
        for ((c, cell), want) in self.params.iter().zip(&row[1..]).zip(expected) {
            let x = cell
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| at(&c.name, format!("= {cell:?}: expected a finite number")))?;
            let fits = match (&c.param, want) {
                (_, Some(w)) => x == w,
                (Param::Grid { min, max, .. }, None) => {
                    (*min..=*max).contains(&x) && (!c.integer || x.fract() == 0.0)
                }
                (Param::Random(_), None) => false,
            };
            if !fits {
                let w = want.map_or("a value of its grid".into(), |w| format!("{w}"));
                return Err(at(
                    &c.name,
                    format!("= {cell}: task {index} has {} = {w} in this study: the table was edited or belongs to another study", c.key),
                ));
            }
        }
        for (name, cell) in self.outputs.iter().zip(&row[1 + self.params.len()..]) {
            let empty_ok = !REQUIRED.contains(&name.as_str());
            if cell.is_empty() && empty_ok {
                continue;
            }
            if !cell.parse::<f64>().is_ok_and(|x| x.is_finite()) {
                let what = if empty_ok { " or an empty cell" } else { "" };
                return Err(at(
                    name,
                    format!("= {cell:?}: expected a finite number{what}"),
                ));
            }
        }
        Ok(index)
    }
}

/// A varied key of the manifest (None when malformed).
fn column(v: &serde_json::Value) -> Option<Column> {
    let key = v["key"].as_str()?.to_string();
    let name = v["column"].as_str()?.to_string();
    let integer = v["integer"].as_bool()?;
    let param = if let Some(g) = v["grid"].as_array() {
        let values: Vec<f64> = g.iter().map(number).collect::<Option<_>>()?;
        if values.is_empty() {
            return None;
        }
        let (min, max) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        Param::Grid {
            count: values.len() as u64,
            values: Some(values),
            min,
            max,
        }
    } else if let Some(count) = v["grid_count"].as_u64().filter(|&c| c >= 1) {
        Param::Grid {
            values: None,
            count,
            min: number(&v["grid_min"])?,
            max: number(&v["grid_max"])?,
        }
    } else {
        let d = &v["distribution"];
        let p = |k: &str| number(&d[k]);
        let dist = match d["name"].as_str()? {
            "normal" => Distribution::Normal {
                mean: p("mean")?,
                sd: p("sd")?,
            },
            "uniform" => Distribution::Uniform {
                low: p("low")?,
                high: p("high")?,
            },
            "lognormal" => Distribution::LogNormal {
                mu: p("mu")?,
                sigma: p("sigma")?,
            },
            _ => return None,
        };
        let bound = |k: &str| match &d[k] {
            serde_json::Value::Null => Some(None),
            x => number(x).map(Some),
        };
        Param::Random(Bounded {
            dist,
            min: bound("min")?,
            max: bound("max")?,
        })
    };
    Some(Column {
        key,
        name,
        integer,
        param,
    })
}
