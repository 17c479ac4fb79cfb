//! A case's file names made absolute, so that the case still runs when it is written elsewhere
//! (`vbi study --print-case I > task.toml`, run from any folder).

use crate::error::{Result, VbiError};
use crate::input::case::CaseSource;
use std::path::{Path, PathBuf};

/// `text` (a case file's TOML, named inside `source`) with every file it names — `bridge.mesh`,
/// `road.path`, `vehicle.path` and each `vehicles[i].path` — made absolute, each resolved as a
/// run resolves it (the mesh and the road table by [`CaseSource::resolve`], a train table
/// beside the case file).
pub fn with_absolute_paths(text: &str, source: &CaseSource) -> Result<String> {
    let mut t: toml::Table = toml::from_str(text)
        .map_err(|e| VbiError::input(&source.name(), "", format!("not a case: {e}")))?;
    let beside = |p: &str| match source {
        CaseSource::File(f) => f.parent().unwrap_or(Path::new("")).join(p),
        CaseSource::Embedded => PathBuf::from(p),
    };
    let resolved = |p: &str| source.resolve(p);
    set_path(&mut t, "bridge", "mesh", &resolved);
    set_path(&mut t, "road", "path", &resolved);
    set_path(&mut t, "vehicle", "path", &beside);
    if let Some(toml::Value::Array(vs)) = t.get_mut("vehicles") {
        for v in vs.iter_mut() {
            if let toml::Value::Table(v) = v {
                if let Some(toml::Value::String(p)) = v.get_mut("path") {
                    absolute(p, &beside);
                }
            }
        }
    }
    toml::to_string(&t).map_err(|e| VbiError::Numerical(format!("writing a case: {e}")))
}

/// `table.key` made absolute by `resolve`, if it is a string.
fn set_path(t: &mut toml::Table, table: &str, key: &str, resolve: &dyn Fn(&str) -> PathBuf) {
    if let Some(toml::Value::Table(s)) = t.get_mut(table) {
        if let Some(toml::Value::String(p)) = s.get_mut(key) {
            absolute(p, resolve);
        }
    }
}

/// `p` replaced by its resolved absolute form (left as it is when that is not UTF-8).
fn absolute(p: &mut String, resolve: &dyn Fn(&str) -> PathBuf) {
    if Path::new(p.as_str()).is_absolute() {
        return;
    }
    if let Ok(a) = std::path::absolute(resolve(p)) {
        if let Some(s) = a.to_str() {
            *p = s.to_string();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_names_become_absolute_beside_the_case() {
        let d = std::env::temp_dir().join(format!("vbi-abs-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("r.csv"), "x_m,z_m\n0,0\n").unwrap();
        let text = "[bridge]\nmesh = \"/m.toml\"\n[road]\npath = \"r.csv\"\n\
                    [[vehicles]]\npath = \"t.csv\"\n";
        let out = with_absolute_paths(text, &CaseSource::File(d.join("case.toml"))).unwrap();
        let t: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(
            t["road"]["path"].as_str().unwrap(),
            d.join("r.csv").to_str().unwrap()
        );
        assert_eq!(t["bridge"]["mesh"].as_str().unwrap(), "/m.toml");
        assert_eq!(
            t["vehicles"][0]["path"].as_str().unwrap(),
            d.join("t.csv").to_str().unwrap()
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
