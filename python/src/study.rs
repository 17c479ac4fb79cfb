//! `vbi.study_tasks`, `vbi.run_task`, `vbi.study_table` (issue 19): a study's tasks for Dask
//! (`distributed.Client.map`, `dask.bag`) or any pool. A parsed study is kept per file (and its
//! modification time and size), so a worker that runs many tasks of one study reads it once.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use vbi::study::{Study, TaskRow};

type Key = (PathBuf, Option<std::time::SystemTime>, u64);
static STUDIES: Mutex<Option<HashMap<Key, Arc<Study>>>> = Mutex::new(None);

/// The study at `path`, parsed once per version of the file.
fn load(path: &Path) -> vbi::Result<Arc<Study>> {
    let meta = std::fs::metadata(path).map_err(|e| vbi::VbiError::io(path, e))?;
    let key = (path.to_path_buf(), meta.modified().ok(), meta.len());
    if let Some(s) = STUDIES
        .lock()
        .ok()
        .and_then(|m| m.as_ref().and_then(|m| m.get(&key).cloned()))
    {
        return Ok(s);
    }
    let s = Arc::new(Study::load(path)?);
    if let Ok(mut m) = STUDIES.lock() {
        let m = m.get_or_insert_with(HashMap::new);
        if m.len() > 16 {
            m.clear();
        }
        m.insert(key, s.clone());
    }
    Ok(s)
}

/// The indices of every task of the study file (0 … n − 1).
#[pyfunction]
fn study_tasks(py: Python<'_>, study: PathBuf) -> PyResult<Vec<u64>> {
    let s = super::detached(py, move || load(&study))?;
    Ok((0..s.tasks()).collect())
}

/// Run task `index` of the study file: a dict of the results table's columns (`task`, the
/// varied keys, the outputs; None for an empty cell). Releases the GIL.
#[pyfunction]
fn run_task<'py>(py: Python<'py>, study: PathBuf, index: u64) -> PyResult<Bound<'py, PyDict>> {
    let (s, row) = super::detached(py, move || {
        let s = load(&study)?;
        let row = s.run_task(index)?;
        Ok((s, row))
    })?;
    let d = PyDict::new(py);
    let cols = s.columns();
    d.set_item(&cols[0], row.index)?;
    for (k, (v, x)) in s.varied.iter().zip(&row.params).enumerate() {
        if v.integer {
            d.set_item(&cols[1 + k], *x as i64)?;
        } else {
            d.set_item(&cols[1 + k], *x)?;
        }
    }
    for (name, v) in s.output_columns().iter().zip(&row.outputs) {
        d.set_item(name, *v)?;
    }
    Ok(d)
}

/// `results.csv` of the rows (dicts from `run_task`, any order), byte for byte as `vbi study`
/// and `vbi study merge` write it.
#[pyfunction]
fn study_table(py: Python<'_>, study: PathBuf, rows: &Bound<'_, PyList>) -> PyResult<String> {
    let s = super::detached(py, move || load(&study))?;
    let mut out = Vec::with_capacity(rows.len());
    let params: Vec<String> = s.varied.iter().map(|v| v.column.clone()).collect();
    for r in rows.iter() {
        let d = r.cast::<PyDict>()?;
        let get = |k: &str| -> PyResult<Option<f64>> {
            match d.get_item(k)? {
                Some(v) if !v.is_none() => Ok(Some(v.extract::<f64>()?)),
                Some(_) => Ok(None),
                None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                    "a row has no `{k}`: expected the dicts of vbi.run_task"
                ))),
            }
        };
        let index: u64 = d
            .get_item("task")?
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err("a row has no `task`"))?
            .extract()?;
        let p = params
            .iter()
            .map(|c| get(c).map(|v| v.unwrap_or(f64::NAN)))
            .collect::<PyResult<Vec<f64>>>()?;
        let o = s
            .output_columns()
            .iter()
            .map(|c| get(c))
            .collect::<PyResult<Vec<Option<f64>>>>()?;
        out.push(TaskRow {
            index,
            params: p,
            outputs: o,
        });
    }
    out.sort_by_key(|r| r.index);
    Ok(String::from_utf8_lossy(&s.table_csv(&out)).into_owned())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(study_tasks, m)?)?;
    m.add_function(wrap_pyfunction!(run_task, m)?)?;
    m.add_function(wrap_pyfunction!(study_table, m)?)?;
    Ok(())
}
