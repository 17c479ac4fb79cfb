//! A train table: `x_m,load_n` rows (positions behind the first axle, loads in N) into an
//! `AxleTrain`; errors name the file, the line and the column.

use crate::error::{Result, VbiError};
use crate::input::read::read_input;
use crate::model::vehicle::AxleTrain;
use std::path::Path;

/// Read and parse the train table at `path` (at most [`crate::input::read::MAX_INPUT_BYTES`]).
pub fn load(path: &Path) -> Result<AxleTrain> {
    let text = read_input(path, "train table")?;
    parse(path, &text)
}

/// A table of `x_m,load_n` rows (header first; positions behind the first axle, sorted;
/// loads downward, > 0). Errors name the file, the line and the column.
pub fn parse(path: &Path, text: &str) -> Result<AxleTrain> {
    let file = path.display().to_string();
    let err = |line: usize, key: &str, m: String| VbiError::Input {
        file: file.clone(),
        line: Some(line),
        key: key.to_string(),
        message: m,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, h)) if h.split(',').map(str::trim).eq(["x_m", "load_n"]) => {}
        Some((i, h)) => {
            return Err(err(
                i + 1,
                "header",
                format!("= \"{h}\": expected the columns x_m,load_n"),
            ))
        }
        None => {
            return Err(err(
                1,
                "header",
                "the file is empty: expected x_m,load_n and one row per axle".into(),
            ))
        }
    }
    let (mut loads, mut offsets) = (Vec::new(), Vec::new());
    for (i, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != 2 {
            return Err(err(
                i + 1,
                "row",
                format!("= \"{l}\": expected two numbers, x_m and load_n"),
            ));
        }
        let num = |k: usize, key: &str, unit: &str| {
            cells[k]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(
                        i + 1,
                        key,
                        format!("= \"{}\": expected a finite number in {unit}", cells[k]),
                    )
                })
        };
        let (x, p) = (num(0, "x_m", "m")?, num(1, "load_n", "N")?);
        if p <= 0.0 {
            return Err(err(
                i + 1,
                "load_n",
                format!(
                    "= {}: expected a downward axle force > 0 N",
                    crate::number_text::num(p)
                ),
            ));
        }
        if let Some(&last) = offsets.last() {
            if x < last {
                return Err(err(
                    i + 1,
                    "x_m",
                    format!(
                        "= {} after {}: rows must be sorted by position behind the first axle (m)",
                        crate::number_text::num(x),
                        crate::number_text::num(last)
                    ),
                ));
            }
        } else if x != 0.0 {
            return Err(err(
                i + 1,
                "x_m",
                format!(
                    "= {}: the first axle is the reference, its position must be 0 m",
                    crate::number_text::num(x)
                ),
            ));
        }
        offsets.push(x);
        loads.push(p);
    }
    if loads.is_empty() {
        return Err(err(1, "row", "no axles: expected one row per axle".into()));
    }
    Ok(AxleTrain {
        name: path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        loads,
        offsets,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_train_table_is_read_and_bad_rows_are_named() {
        let p = std::path::Path::new("train.csv");
        let t = parse(p, "x_m,load_n\n0,1e5\n2.5,1.2e5\n").unwrap();
        assert_eq!(
            (t.loads.clone(), t.offsets.clone()),
            (vec![1e5, 1.2e5], vec![0.0, 2.5])
        );
        let e = parse(p, "x_m,load_n\n0,1e5\n3,1e5\n2,1e5\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("train.csv:4") && e.contains("sorted"), "{e}");
        let e = parse(p, "x_m,load_n\n0,-1e5\n").unwrap_err().to_string();
        assert!(
            e.contains("train.csv:2") && e.contains("load_n") && e.contains("> 0 N"),
            "{e}"
        );
        let e = parse(p, "x,p\n0,1\n").unwrap_err().to_string();
        assert!(e.contains("x_m,load_n"), "{e}");
    }
}
