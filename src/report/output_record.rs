//! The list of what vbi wrote into an output directory (`.vbi-files`, written at the commit),
//! so that `--force` replaces a directory of vbi's outputs only, never the user's own files.

use crate::error::{Result, VbiError};
use std::collections::BTreeSet;
use std::path::Path;

/// The record's name inside an output directory: one relative path a line, folders with `/`.
pub const RECORD: &str = ".vbi-files";

/// Every entry under `dir` as a relative path (`figures/`, `figures/a.csv`), sorted; a folder's
/// contents only if `descend(its path)`.
fn entries(dir: &Path, descend: &dyn Fn(&str) -> bool) -> std::io::Result<Vec<String>> {
    let mut out = Vec::new();
    let mut stack = vec![(dir.to_path_buf(), String::new())];
    while let Some((d, prefix)) = stack.pop() {
        for e in std::fs::read_dir(&d)? {
            let e = e?;
            let mut name = format!("{prefix}{}", e.file_name().to_string_lossy());
            // a symlink is an entry of its own, never followed
            if e.file_type()?.is_dir() {
                name.push('/');
                if descend(&name) {
                    stack.push((e.path(), name.clone()));
                }
            }
            out.push(name);
        }
    }
    out.sort();
    Ok(out)
}

/// Write the record of `dir`: every entry it holds now.
pub fn write_record(dir: &Path) -> Result<()> {
    let path = dir.join(RECORD);
    let mut text = String::new();
    for name in entries(dir, &|_| true).map_err(|e| VbiError::write(dir, e))? {
        if name != RECORD {
            text.push_str(&name);
            text.push('\n');
        }
    }
    crate::report::output::write_all_atomic(&[(path, text.into_bytes())])
}

/// The entries of `dir` that its record does not list (all of them without a record), except
/// the unfinished temporaries (`.partial-`) vbi leaves when killed.
pub fn foreign_entries(dir: &Path) -> Result<Vec<String>> {
    let listed: BTreeSet<String> = std::fs::read_to_string(dir.join(RECORD))
        .map(|t| t.lines().map(String::from).collect())
        .unwrap_or_default();
    let all = entries(dir, &|d| listed.contains(d)).map_err(|e| VbiError::write(dir, e))?;
    Ok(all
        .into_iter()
        .filter(|n| n != RECORD && !n.contains(".partial-") && !listed.contains(n))
        .collect())
}
