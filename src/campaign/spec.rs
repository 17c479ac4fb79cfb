//! The study file (TOML): a `[study]` table (seed, samples, method, the base case), the base
//! case inline as `[case]` or named by `study.case`, and `[vary]`: for each varied numeric case
//! key a list, a range or a distribution. Errors follow the case file's conventions: file,
//! line, key and the expected value.

use crate::campaign::vary::{flatten, grid_digits, parse_varied, set, written_order};
pub use crate::campaign::vary::{Values, Varied, MAX_TASKS};
use crate::error::{Result, VbiError};
use crate::input::case::{read_input, Case, CaseSource};
use crate::input::diagnostics::{key_line, parse_toml};
use crate::model::scenario::Method;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    study: StudySpec,
    case: Option<toml::Table>,
    vary: Option<toml::Table>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudySpec {
    title: Option<String>,
    /// a base case file, relative to the study file
    case: Option<String>,
    seed: u64,
    samples: Option<u64>,
    method: Option<String>,
    modes: Option<usize>,
    bootstrap: Option<usize>,
}

/// A parsed and checked study.
#[derive(Debug, Clone)]
pub struct Study {
    pub title: Option<String>,
    /// the study file's name, for messages
    pub file: String,
    /// the study file's text, for line numbers
    pub text: String,
    pub seed: u64,
    pub samples: u64,
    pub method: Method,
    /// bootstrap resamples of the statistics
    pub bootstrap: usize,
    /// grid keys first, then the random ones, each in the study file's order
    pub varied: Vec<Varied>,
    /// the base case as checked
    pub base: Case,
    /// the base case's table, onto which each task writes its values
    base_table: toml::Table,
    /// the base case is the study file's `[case]` table (its errors point into the study file)
    inline: bool,
    /// 16 hex digits: the study's content and its input files
    pub hash: String,
}

impl Study {
    /// Read and check a study file.
    pub fn load(path: &Path) -> Result<Study> {
        let text = read_input(path, "study file")?;
        Study::parse(&text, path)
    }

    /// An input error at `key` of the study file.
    pub fn error(&self, key: &str, message: impl Into<String>) -> VbiError {
        input_error(&self.file, &self.text, key, message)
    }

    /// Parse and check study text read from `path` (relative paths resolve beside it).
    pub fn parse(text: &str, path: &Path) -> Result<Study> {
        let file = path.display().to_string();
        let spec: StudyFile = parse_toml(text, &file).map_err(|e| match e {
            VbiError::Input {
                file,
                line,
                key,
                message,
            } => {
                let message = match message.as_str() {
                    "missing field `study`" => "missing the [study] table: expected [study] with seed = N (a whole number), and [vary]".to_string(),
                    "missing field `seed`" => "missing `seed`: expected a whole number >= 0, the study's random seed".to_string(),
                    _ => message,
                };
                VbiError::Input { file, line, key, message }
            }
            other => other,
        })?;
        let err = |key: &str, m: String| input_error(&file, text, key, m);
        let s = &spec.study;
        let method = match (s.method.as_deref().unwrap_or("fe"), s.modes) {
            ("fe", None) => Method::Fe,
            ("fe", Some(_)) => {
                return Err(err(
                    "study.modes",
                    "is for method = \"modal\": remove it or set method = \"modal\"".into(),
                ))
            }
            ("modal", Some(0)) => {
                return Err(err(
                    "study.modes",
                    "= 0: expected a whole number >= 1".into(),
                ))
            }
            ("modal", m) => Method::Modal {
                modes: m.unwrap_or(4),
            },
            (other, _) => {
                return Err(err(
                    "study.method",
                    format!("= \"{other}\": expected \"fe\" or \"modal\""),
                ))
            }
        };
        let samples = s.samples.unwrap_or(1);
        if samples == 0 {
            return Err(err(
                "study.samples",
                "= 0: expected a whole number >= 1 (random draws per grid point)".into(),
            ));
        }
        let bootstrap = s.bootstrap.unwrap_or(1000);
        if !(10..=100_000).contains(&bootstrap) {
            return Err(err(
                "study.bootstrap",
                format!("= {bootstrap}: expected a whole number of resamples from 10 to 100000"),
            ));
        }
        let (base, base_table, inline) = base_case(&spec, text, path, &file)?;
        let mut varied = Vec::new();
        if let Some(v) = &spec.vary {
            flatten(v, "", &mut |key, value| {
                varied.push(parse_varied(key, value, &base_table, &err)?);
                Ok(())
            })?;
        }
        if varied.is_empty() {
            return Err(err(
                "vary",
                "missing or empty: expected at least one varied key, e.g. run.speed_kmh = { from = 40.0, to = 120.0, step = 10.0 }".into(),
            ));
        }
        // the file's order (the last grid key fastest), grid keys before random ones
        let written = written_order(text);
        let at = |k: &str| {
            written
                .iter()
                .find(|w| w.0 == k)
                .map_or(usize::MAX, |w| w.1)
        };
        varied.sort_by_key(|v| (matches!(v.values, Values::Random(_)), at(&v.key)));
        let mut study = Study {
            title: s.title.clone(),
            file,
            text: text.to_string(),
            seed: s.seed,
            samples,
            method,
            bootstrap,
            varied,
            base,
            base_table,
            inline,
            hash: String::new(),
        };
        let grid = study
            .grid_size()
            .filter(|&g| g.saturating_mul(samples) <= MAX_TASKS);
        if grid.is_none() {
            return Err(study.error(
                "study.samples",
                format!(
                    "the grid times the samples is more than {MAX_TASKS} tasks: expected fewer"
                ),
            ));
        }
        study.check_cases()?;
        study.hash = study.content_hash()?;
        Ok(study)
    }

    fn grid_size(&self) -> Option<u64> {
        self.varied.iter().try_fold(1u64, |acc, v| match &v.values {
            Values::Grid(g) => acc.checked_mul(g.len() as u64),
            Values::Random(_) => Some(acc),
        })
    }

    /// The number of tasks: every grid combination, `samples` times.
    pub fn tasks(&self) -> u64 {
        self.grid_size().unwrap_or(0) * self.samples
    }

    /// The column of the grid speed, when `run.speed_kmh` is a list or a range (the statistics
    /// are then given per speed too).
    pub fn speed_column(&self) -> Option<&str> {
        self.varied
            .iter()
            .find(|v| v.key == "run.speed_kmh" && matches!(v.values, Values::Grid(_)))
            .map(|v| v.column.as_str())
    }

    /// The values of the varied keys for task `index`, in the order of [`Study::varied`]: a
    /// pure function of (seed, index). Grid keys are the digits of `index / samples` in the
    /// mixed radix of the grid sizes (in the file's order, the last key fastest).
    pub fn params(&self, index: u64) -> Result<Vec<f64>> {
        if index >= self.tasks() {
            return Err(VbiError::usage(format!(
                "task {index}: the study has tasks 0 to {}",
                self.tasks().saturating_sub(1)
            )));
        }
        let grids: Vec<(usize, &Vec<f64>)> = (self.varied.iter().enumerate())
            .filter_map(|(k, v)| match &v.values {
                Values::Grid(g) => Some((k, g)),
                Values::Random(_) => None,
            })
            .collect();
        let sizes: Vec<u64> = grids.iter().map(|(_, g)| g.len() as u64).collect();
        let mut out = vec![0.0; self.varied.len()];
        for ((k, g), d) in grids.iter().zip(grid_digits(&sizes, self.samples, index)) {
            out[*k] = g[d as usize];
        }
        for (k, v) in self.varied.iter().enumerate() {
            if let Values::Random(b) = &v.values {
                out[k] = b.draw(self.seed, index, &v.key)?;
            }
        }
        Ok(out)
    }

    /// The case file text of task `index`: the base case with the task's values written in.
    pub fn task_toml(&self, index: u64) -> Result<String> {
        let values = self.params(index)?;
        self.toml_with(&values)
    }

    fn toml_with(&self, values: &[f64]) -> Result<String> {
        let mut t = self.base_table.clone();
        for (v, &x) in self.varied.iter().zip(values) {
            let value = if v.integer {
                toml::Value::Integer(x as i64)
            } else {
                toml::Value::Float(x)
            };
            set(&mut t, &v.key, value).map_err(|m| self.error(&format!("vary.{}", v.key), m))?;
        }
        toml::to_string(&t).map_err(|e| VbiError::Numerical(format!("writing a task's case: {e}")))
    }

    /// The case of task `index`, checked like a case file; an error in a varied value names
    /// the study file's line of that key, the task and the value.
    pub fn task_case(&self, index: u64) -> Result<Case> {
        let values = self.params(index)?;
        self.case_with(&values, &format!("task {index}"))
    }

    pub(crate) fn case_with(&self, values: &[f64], what: &str) -> Result<Case> {
        let text = self.toml_with(values)?;
        Case::parse(&text, self.base.source.clone()).map_err(|e| self.relocate(e, values, what))
    }

    /// An error of a task's case, placed where the user wrote the key.
    pub fn relocate(&self, e: VbiError, values: &[f64], what: &str) -> VbiError {
        let VbiError::Input { key, message, .. } = e else {
            return match e {
                VbiError::Numerical(m) => VbiError::Numerical(format!("{what}: {m}")),
                other => other,
            };
        };
        let hit = self.varied.iter().zip(values).find(|(v, _)| {
            key == v.key
                || key.starts_with(&format!("{}.", v.key))
                || v.key.starts_with(&format!("{key}."))
        });
        match hit {
            Some((v, x)) if !key.is_empty() => {
                // "= -3: expected …" repeats the value just given
                let m = message
                    .strip_prefix("= ")
                    .and_then(|r| r.split_once(": "))
                    .map_or(message.as_str(), |(_, rest)| rest);
                let hint = match v.values {
                    Values::Random(b) if b.min.is_none() && b.max.is_none() => {
                        "; bound the distribution with `min` and `max`"
                    }
                    _ => "",
                };
                self.error(
                    &format!("vary.{}", v.key),
                    format!("{what} has {} = {x}: {m}{hint}", v.key),
                )
            }
            _ if self.inline => self.error(&format!("case.{key}"), message),
            _ => VbiError::Input {
                file: self.base.source.name(),
                line: key_line(&self.base.text, &key),
                key,
                message,
            },
        }
    }

    /// Build the first task's case and, for every grid key, its first and last values, so that
    /// a wrong key or an unusable value is refused before any crossing runs.
    fn check_cases(&self) -> Result<()> {
        let first = self.params(0)?;
        self.case_with(&first, "task 0")?;
        for (k, v) in self.varied.iter().enumerate() {
            if let Values::Grid(g) = &v.values {
                for &x in [g[0], g[g.len() - 1]].iter() {
                    let mut vals = first.clone();
                    vals[k] = x;
                    self.case_with(&vals, "the grid")?;
                }
            }
        }
        Ok(())
    }

    /// FNV-1a of the study's canonical TOML (comments and layout do not count), the base
    /// case's text and the files it reads.
    fn content_hash(&self) -> Result<String> {
        use crate::campaign::sample::fnv1a;
        let table: toml::Table = toml::from_str(&self.text).unwrap_or_default();
        let mut bytes = toml::to_string(&table).unwrap_or_default().into_bytes();
        bytes.push(0);
        bytes.extend_from_slice(self.base.text.as_bytes());
        for f in self.base.input_files() {
            bytes.push(0);
            bytes.extend(std::fs::read(&f).map_err(|e| VbiError::io(&f, e))?);
        }
        Ok(format!("{:016x}", fnv1a(&bytes)))
    }

    /// The files the study reads: itself, its base case and that case's files.
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut v = vec![PathBuf::from(&self.file)];
        v.extend(self.base.input_files());
        v
    }
}

fn input_error(file: &str, text: &str, key: &str, message: impl Into<String>) -> VbiError {
    VbiError::Input {
        file: file.to_string(),
        line: key_line(text, key),
        key: key.to_string(),
        message: message.into(),
    }
}

/// The base case: `study.case` (a file), the `[case]` table, or the embedded seed case.
fn base_case(
    spec: &StudyFile,
    text: &str,
    path: &Path,
    file: &str,
) -> Result<(Case, toml::Table, bool)> {
    let (case, inline) = match (&spec.study.case, &spec.case) {
        (Some(_), Some(_)) => {
            return Err(input_error(
                file,
                text,
                "study.case",
                "given together with a [case] table: name a case file or write the case inline, not both",
            ))
        }
        (Some(p), None) => {
            let dir = path.parent().unwrap_or(Path::new(""));
            let resolved = CaseSource::File(path.to_path_buf()).resolve(p);
            let resolved = if resolved.exists() { resolved } else { dir.join(p) };
            if !resolved.exists() {
                return Err(input_error(
                    file,
                    text,
                    "study.case",
                    format!("= \"{p}\": no such file (expected a case file, relative to the study file)"),
                ));
            }
            (Case::load(&resolved)?, false)
        }
        (None, Some(t)) => {
            let body = toml::to_string(t)
                .map_err(|e| input_error(file, text, "case", format!("cannot be written back as TOML: {e}")))?;
            let case = Case::parse(&body, CaseSource::File(path.to_path_buf())).map_err(|e| match e {
                VbiError::Input { key, message, .. } => {
                    let k = if key.is_empty() { "case".to_string() } else { format!("case.{key}") };
                    input_error(file, text, &k, message)
                }
                other => other,
            })?;
            (case, true)
        }
        (None, None) => (Case::seed(), false),
    };
    let table: toml::Table = toml::from_str(&case.text)
        .map_err(|e| VbiError::input(file, "case", format!("cannot be read back: {e}")))?;
    Ok((case, table, inline))
}
