//! Numbers recorded before the architecture change (issue 13): the same inputs must give the
//! same numbers, digit for digit. The recorded files are in tests/golden/. Columns and keys may
//! be added by later features; every recorded one must still be there with the same text.

mod common;

use common::{scratch, vbi};
use std::collections::HashMap;
use std::path::Path;

fn golden(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/golden")
            .join(name),
    )
    .unwrap()
}

/// FNV-1a 64: a hash that is the same on every platform and Rust version.
fn fnv(s: &str) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// The columns of a CSV table by header name.
fn columns(text: &str) -> HashMap<String, Vec<String>> {
    let mut rd = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    let mut cols: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    for rec in rd.records() {
        for (j, v) in rec.unwrap().iter().enumerate() {
            cols[j].push(v.to_string());
        }
    }
    names.into_iter().zip(cols).collect()
}

/// Every column of `recorded` is in `now`, with the same values as text.
fn same_columns(what: &str, recorded: &str, now: &str) {
    let (old, new) = (columns(recorded), columns(now));
    for (name, values) in &old {
        let got = new
            .get(name)
            .unwrap_or_else(|| panic!("{what}: column {name} is gone"));
        for (i, (a, b)) in values.iter().zip(got).enumerate() {
            assert_eq!(a, b, "{what}: column {name}, row {}", i + 1);
        }
        assert_eq!(values.len(), got.len(), "{what}: rows of {name}");
    }
}

/// Every key of `recorded` is in `now` with an equal value (objects compared key by key,
/// arrays element by element, so the objects in them may gain keys too).
fn same_json(path: &str, recorded: &serde_json::Value, now: &serde_json::Value) {
    match (recorded, now) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            for (k, v) in a {
                let w = b
                    .get(k)
                    .unwrap_or_else(|| panic!("{path}.{k} is gone from the summary"));
                same_json(&format!("{path}.{k}"), v, w);
            }
        }
        (serde_json::Value::Array(a), serde_json::Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{path}: entries");
            for (i, (v, w)) in a.iter().zip(b).enumerate() {
                same_json(&format!("{path}[{i}]"), v, w);
            }
        }
        _ => assert_eq!(recorded, now, "{path}"),
    }
}

fn same_summary(what: &str, recorded: &str, dir: &Path) {
    let now = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    same_json(
        what,
        &serde_json::from_str(recorded).unwrap(),
        &serde_json::from_str(&now).unwrap(),
    );
}

#[test]
fn validate_prints_the_recorded_numbers() {
    // run where a `validation/report.md` already exists, as in a fresh checkout (issue 29):
    // the default report goes to out/validate/report.md and the file there is left alone
    let d = scratch("golden", "validate");
    std::fs::create_dir_all(d.join("validation")).unwrap();
    std::fs::write(d.join("validation/report.md"), "the user's own\n").unwrap();
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/suite");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["validate", "--suite", suite.to_str().unwrap()])
        .current_dir(&d)
        .output()
        .unwrap();
    let (code, out, err) = (
        run.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&run.stdout).into_owned(),
        String::from_utf8_lossy(&run.stderr).into_owned(),
    );
    assert_eq!(code, 0, "{err}");
    let report = std::fs::read_to_string(d.join("out/validate/report.md")).unwrap();
    assert!(
        report.contains("| moving-force-fryba | deflection_history |"),
        "{report}"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("validation/report.md")).unwrap(),
        "the user's own\n"
    );
    let recorded = golden("validate.txt");
    let (old, new): (Vec<&str>, Vec<&str>) = (recorded.lines().collect(), out.lines().collect());
    // the recorded rows come first, digit for digit; cases added to the suite since (sorted
    // after them) add rows before the closing line, which must still report no failure
    let (old_last, old_rows) = old.split_last().unwrap();
    let (new_last, new_rows) = new.split_last().unwrap();
    assert!(new_rows.len() >= old_rows.len(), "{out}");
    for (a, b) in old_rows.iter().zip(new_rows) {
        assert_eq!(a, b);
    }
    assert!(
        old_last.contains(" 0 failed, 0 cases could not run"),
        "{old_last}"
    );
    assert!(
        new_last.contains(" 0 failed, 0 cases could not run"),
        "{new_last}"
    );
}

#[test]
fn default_simulate_gives_the_recorded_numbers() {
    let d = scratch("golden", "simulate");
    let (code, _, err) = vbi(&["simulate", "--out", d.to_str().unwrap(), "--force"]);
    assert_eq!(code, 0, "{err}");
    same_summary("simulate", &golden("simulate_summary.json"), &d);
    let env = std::fs::read_to_string(d.join("envelope.csv")).unwrap();
    same_columns("envelope.csv", &golden("simulate_envelope.csv"), &env);
    let hist = std::fs::read_to_string(d.join("history.csv")).unwrap();
    let cols = columns(&hist);
    let recorded = golden("simulate_history_columns.txt");
    let mut lines = recorded.lines();
    let rows: usize = lines.next().unwrap().split_whitespace().nth(2).unwrap()[..4]
        .parse()
        .unwrap();
    for l in lines {
        let (name, hash) = l.split_once(' ').unwrap();
        let col = cols
            .get(name)
            .unwrap_or_else(|| panic!("history.csv: column {name} is gone"));
        assert_eq!(col.len(), rows, "history.csv rows");
        assert_eq!(
            format!("{:016x}", fnv(&col.join("\n"))),
            hash,
            "history.csv: column {name} changed"
        );
    }
}

#[test]
fn default_sweeps_give_the_recorded_numbers() {
    for (method, csv_name, summary, stdout) in [
        ("fe", "sweep.csv", "sweep_summary.json", "sweep_stdout.txt"),
        (
            "modal",
            "sweep_modal.csv",
            "sweep_modal_summary.json",
            "sweep_modal_stdout.txt",
        ),
    ] {
        let d = scratch("golden", method);
        let (code, out, err) = vbi(&[
            "sweep",
            "--method",
            method,
            "--no-plots",
            "--force",
            "--out",
            d.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let printed: Vec<&str> = out
            .lines()
            .filter(|l| l.contains("critical speed"))
            .collect();
        assert_eq!(printed, golden(stdout).lines().collect::<Vec<_>>());
        let now = std::fs::read_to_string(d.join("sweep.csv")).unwrap();
        same_columns(csv_name, &golden(csv_name), &now);
        same_summary(summary, &golden(summary), &d);
    }
}
