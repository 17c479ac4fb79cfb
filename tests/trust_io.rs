//! Issue 26, third round: the CLI's printing, the reads and writes of `vbi comfort` and `vbi
//! plot`, output directories (locks, long names, `--force`), printed cases and numbers in
//! messages. Every test works in its own temporary directory; no real device node is used
//! (a FIFO, a sparse file or a read-only descriptor stands in for one).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

mod timed_run;
use timed_run::finish;

const VBI: &str = env!("CARGO_BIN_EXE_vbi");

/// Run vbi in `dir` with `stdout` and `stderr`, killed after `limit`.
fn run_with(
    dir: &Path,
    args: &[&str],
    stdout: Stdio,
    stderr: Stdio,
    limit: Duration,
) -> (i32, String, String) {
    let child = Command::new(VBI)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .unwrap();
    finish(child, limit)
}

/// A guard against hangs, never a timing check.
const GUARD: Duration = Duration::from_secs(300);

fn vbi_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    run_with(dir, args, Stdio::piped(), Stdio::piped(), GUARD)
}

/// An empty directory `vbi-<group>-<pid>-<name>` under the system's temporary directory.
fn scratch(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vbi-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

/// Run vbi in `dir` with `stdout` and `stderr` as they are; a regular file given as one of
/// them fails every write (EFBIG, as a full disk fails with ENOSPC): the file-size limit is 0
/// and SIGXFSZ ignored. (A read-only descriptor would not do: the standard library treats
/// EBADF on stdout and stderr as success.)
fn run_full(dir: &Path, args: &[&str], stdout: Stdio, stderr: Stdio) -> (i32, String, String) {
    let child = Command::new("sh")
        .arg("-c")
        .arg("ulimit -f 0 && trap '' XFSZ && exec \"$0\" \"$@\"")
        .arg(VBI)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .unwrap();
    finish(child, GUARD)
}

/// A new regular file in `d` to stand for a full disk in [`run_full`].
fn full(d: &Path, name: &str) -> Stdio {
    Stdio::from(std::fs::File::create(d.join(name)).unwrap())
}

/// The write end of a pipe whose read end is already closed (`| head -c0`).
fn closed_pipe() -> Stdio {
    let (r, w) = std::io::pipe().unwrap();
    drop(r);
    Stdio::from(w)
}

/// A 1 kHz sine history of 2 s, `t_s,acc_m_s2`; steps alternating 0.8 and 1.2 ms if `uneven`.
fn history(path: &Path, uneven: bool) -> PathBuf {
    let mut text = String::from("t_s,acc_m_s2\n");
    let mut t = 0.0f64;
    for i in 0..2001 {
        text += &format!("{t:.6},{:.6e}\n", (31.4 * t).sin());
        t += match (uneven, i % 2) {
            (false, _) => 0.001,
            (true, 0) => 0.0008,
            (true, _) => 0.0012,
        };
    }
    write(path, &text)
}

// ---------------------------------------------------------------- item 1: printing

/// The source files compiled only for tests: those declared by `#[cfg(test)] mod x;`.
fn test_only_files(src: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for f in sources(src) {
        let text = std::fs::read_to_string(&f).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for w in lines.windows(3) {
            if w[0].trim() == "#[cfg(test)]" {
                for l in &w[1..] {
                    if let Some(path) = l.trim().strip_prefix("#[path = \"") {
                        out.push(path.trim_end_matches("\"]").to_string());
                    }
                }
            }
        }
    }
    out
}

fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(sources(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}

/// Printing that panics when the stream fails (`println!` and friends) has no place in vbi:
/// the CLI prints through `say!` (stdout, a failure is an I/O error) and `note!` (stderr, a
/// failure ignored). Unit-test modules are exempt.
#[test]
fn no_panicking_print_macro_outside_tests() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let test_only = test_only_files(&src);
    let mut found = Vec::new();
    for f in sources(&src) {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        if test_only.contains(&name) || name.ends_with("_tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        for (i, line) in text.lines().enumerate() {
            if line.trim() == "#[cfg(test)]" {
                break; // the unit tests at the end of the file
            }
            let code = line.split("//").next().unwrap();
            for m in ["println!", "eprintln!", "print!", "eprint!"] {
                let hit = code.match_indices(m).any(|(k, _)| {
                    k == 0 || !code[..k].ends_with(|c: char| c.is_alphanumeric() || c == '_')
                });
                if hit {
                    found.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "panicking print macros:\n{}",
        found.join("\n")
    );
}

#[test]
fn comfort_with_a_closed_stdout_ends_quietly_and_with_a_failing_one_is_an_io_error() {
    let d = scratch("trust-io", "comfort-out");
    let h = history(&d.join("h.csv"), false);
    for json in [false, true] {
        let mut args = vec!["comfort", s(&h), "--column", "acc_m_s2"];
        if json {
            args.push("--json");
        }
        let (code, _, err) = run_with(&d, &args, closed_pipe(), Stdio::piped(), GUARD);
        assert_eq!(code, 0, "closed pipe, json {json}: {err}");
        assert!(!err.contains("internal error"), "{err}");
        let (code, _, err) = run_full(&d, &args, full(&d, "stdout"), Stdio::piped());
        assert_eq!(code, 3, "failing stdout, json {json}: {err}");
        assert!(
            err.contains("I/O error") && err.contains("standard output"),
            "{err}"
        );
    }
    // clap's --help goes through the same rule
    let (code, _, err) = run_full(&d, &["--help"], full(&d, "help"), Stdio::piped());
    assert_eq!(code, 3, "{err}");
    let (code, _, _) = run_with(&d, &["--help"], closed_pipe(), Stdio::piped(), GUARD);
    assert_eq!(code, 0);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A warning printed to a stderr that fails is dropped, not a panic (exit 101); so is the
/// message of an error.
#[test]
fn warnings_to_a_failing_stderr_are_dropped_not_a_panic() {
    let d = scratch("trust-io", "stderr");
    let h = history(&d.join("h.csv"), true);
    let (code, out, _) = run_full(
        &d,
        &["comfort", s(&h), "--column", "acc_m_s2"],
        Stdio::piped(),
        full(&d, "stderr"),
    );
    assert_eq!(code, 0);
    assert!(out.contains("a_w"), "{out}");
    let (code, _, _) = run_full(
        &d,
        &["comfort", "missing.csv", "--column", "acc_m_s2"],
        Stdio::piped(),
        full(&d, "stderr"),
    );
    assert_eq!(code, 2);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A study (its printing in cli/study.rs) with stdout and stderr closed pipes: its warning
/// (task 0's coarse dt) is dropped, not a panic; it writes its files and exits 0.
#[test]
fn a_study_with_closed_stdout_and_stderr_runs_and_writes_its_files() {
    let d = scratch("trust-io", "study-pipe");
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/studies/small.toml");
    let (code, _, err) = vbi_in(&d, &["study", s(&study), "--shard", "0/50", "--out", "a"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: task 0"),
        "the study no longer warns: {err}"
    );
    for args in [
        &["study", s(&study), "--shard", "0/50", "--out", "st"][..],
        &["study", s(&study), "--count"][..],
    ] {
        let (code, _, _) = run_with(&d, args, closed_pipe(), closed_pipe(), GUARD);
        assert_eq!(code, 0, "{args:?}");
    }
    assert!(d.join("st/results.csv").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

// ---------------------------------------------------------------- item 2: gaps in a history

#[test]
fn a_gapped_or_uneven_history_is_refused_naming_its_row() {
    let d = scratch("trust-io", "gap");
    let f = d.join("h.csv");
    // rows at 1 ms, one gap of 1e7 s (today: an 80 GB allocation) or of 1000 s (a million
    // invented samples) before line 6, or one step of 0.1 ms
    for (gap, words) in [
        (1e7, ["h.csv:6", "longer than", "10000000000 times"]),
        (1000.0, ["h.csv:6", "longer than", "1000000 times"]),
        (-0.0009, ["h.csv:6", "shorter than", "10 times"]),
    ] {
        let mut text = String::from("t_s,acc_m_s2\n");
        for i in 0..2000 {
            let t = i as f64 * 0.001 + if i >= 4 { gap } else { 0.0 };
            text += &format!("{t},{}\n", i % 3);
        }
        write(&f, &text);
        let (code, _, err) = vbi_in(&d, &["comfort", s(&f), "--column", "acc_m_s2"]);
        assert_eq!(code, 2, "{gap}: {err}");
        for w in words {
            assert!(err.contains(w), "{gap}: {w}: {err}");
        }
        assert!(err.contains("`t_s`") && err.contains("factor 2"), "{err}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

// ---------------------------------------------------------------- item 3: capped reads

/// Feed `header` then `bytes` newlines into the FIFO at `path` (from a thread); stops when the
/// reader goes away.
fn feed(path: &Path, header: &'static str, bytes: usize) -> std::thread::JoinHandle<()> {
    let ok = Command::new("mkfifo").arg(path).status().unwrap().success();
    assert!(ok);
    let p = path.to_path_buf();
    std::thread::spawn(move || {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().write(true).open(p).unwrap();
        if f.write_all(header.as_bytes()).is_err() {
            return;
        }
        let block = vec![b'\n'; 1 << 16];
        for _ in 0..bytes / block.len() {
            if f.write_all(&block).is_err() {
                return;
            }
        }
    })
}

/// Open the FIFO at `path` for reading without blocking and close it, so a feeder still
/// waiting for a reader goes on (and ends).
fn release(path: &Path) {
    use std::os::unix::fs::OpenOptionsExt;
    const O_NONBLOCK: i32 = 0o4000; // Linux
    let _ = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(O_NONBLOCK)
        .open(path);
}

#[test]
fn comfort_and_plot_read_at_most_64_mib() {
    let d = scratch("trust-io", "cap");
    // comfort: a history streaming 65 MiB (as /dev/zero streams without end)
    let fifo = d.join("h.csv");
    let feeder = feed(&fifo, "t_s,acc_m_s2\n", 65 << 20);
    let (code, _, err) = vbi_in(&d, &["comfort", s(&fifo), "--column", "acc_m_s2"]);
    release(&fifo);
    feeder.join().unwrap();
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("larger than 64 MiB"), "{err}");
    // plot: the figure index, then a figure's data, streaming 65 MiB
    let out = d.join("run");
    let figs = out.join("figures");
    std::fs::create_dir_all(&figs).unwrap();
    let index = figs.join("figures.json");
    let feeder = feed(&index, "", 65 << 20);
    let (code, _, err) = vbi_in(&d, &["plot", s(&out)]);
    release(&index);
    feeder.join().unwrap();
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("larger than 64 MiB"), "{err}");
    std::fs::remove_file(&index).unwrap();
    write(
        &index,
        "[{\"name\": \"f\", \"title\": \"t\", \"x_label\": \"x\", \"y_label\": \"y\", \"kind\": \"line\"}]",
    );
    let data = figs.join("f.csv");
    let feeder = feed(&data, "series,x,y\n", 65 << 20);
    let (code, _, err) = vbi_in(&d, &["plot", s(&out)]);
    release(&data);
    feeder.join().unwrap();
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("larger than 64 MiB") && err.contains("f.csv"),
        "{err}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

// ---------------------------------------------------------------- items 8, 11: plot

/// A `vbi plot` folder `d/run` with one line figure `f`, its index entries `entries`.
fn plot_dir(d: &Path, entries: &[&str]) -> PathBuf {
    let out = d.join("run");
    let figs = out.join("figures");
    std::fs::create_dir_all(&figs).unwrap();
    write(
        &figs.join("figures.json"),
        &format!("[{}]", entries.join(",")),
    );
    write(&figs.join("f.csv"), "series,x,y\na,0,0\na,1,1\n");
    out
}

const ENTRY: &str =
    "{\"name\": \"f\", \"title\": \"t\", \"x_label\": \"x\", \"y_label\": \"y\", \"kind\": \"line\"";

#[test]
fn plot_refuses_a_range_it_cannot_draw() {
    let d = scratch("trust-io", "range");
    for range in ["[-1e308, 1e308]", "[1, 1]", "[2, 1]"] {
        let out = plot_dir(&d, &[&format!("{ENTRY}, \"y_range\": {range}}}")]);
        // today's code lays out ticks without end on the first: the guard kills it
        let (code, _, err) = run_with(
            &d,
            &["plot", s(&out)],
            Stdio::piped(),
            Stdio::piped(),
            Duration::from_secs(60),
        );
        assert_eq!(code, 2, "{range}: {err}");
        assert!(
            err.contains("y_range") && err.contains("cannot be drawn"),
            "{err}"
        );
    }
    let (code, _, err) = vbi_in(&d, &["plot", s(&plot_dir(&d, &[&format!("{ENTRY}}}")]))]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn plot_replaces_a_planted_symlink_and_refuses_a_figure_listed_twice() {
    let d = scratch("trust-io", "symlink");
    let out = plot_dir(&d, &[&format!("{ENTRY}}}")]);
    let victim = write(&d.join("victim.png"), "the user's file");
    std::os::unix::fs::symlink(&victim, out.join("f.png")).unwrap();
    std::os::unix::fs::symlink(d.join("elsewhere.svg"), out.join("f.svg")).unwrap();
    let (code, _, err) = vbi_in(&d, &["plot", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "the user's file");
    assert!(!d.join("elsewhere.svg").exists());
    for ext in ["png", "svg"] {
        let m = std::fs::symlink_metadata(out.join(format!("f.{ext}"))).unwrap();
        assert!(m.is_file() && m.len() > 1000, "{ext}");
    }
    // the same figure twice
    let out = plot_dir(&d, &[&format!("{ENTRY}}}"), &format!("{ENTRY}}}")]);
    let (code, _, err) = vbi_in(&d, &["plot", s(&out)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("\"f\" is listed twice"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

// ---------------------------------------------------------------- items 15, 16, 21: folders

#[test]
fn a_lock_without_a_pid_is_stale_at_once() {
    let d = scratch("trust-io", "lock");
    // what a full disk left: the lock created, its pid never written
    write(&d.join(".run.vbi-lock"), "");
    let (code, _, err) = vbi_in(&d, &["simulate", "--out", "run"]);
    assert_eq!(code, 0, "{err}");
    assert!(d.join("run/summary.json").exists());
    let left: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".run."))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn output_names_up_to_255_bytes_work() {
    let d = scratch("trust-io", "long");
    for len in [236, 255] {
        let name = "r".repeat(len);
        let (code, _, err) = vbi_in(&d, &["simulate", "--out", &name]);
        assert_eq!(code, 0, "{len}: {err}");
        assert!(d.join(&name).join("summary.json").exists());
        // again with --force: its lock, temporary and old copy are short names too
        let (code, _, err) = vbi_in(&d, &["simulate", "--out", &name, "--force"]);
        assert_eq!(code, 0, "{len}: {err}");
        let names: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.len() == 1 && names[0] == name, "temporaries left");
        std::fs::remove_dir_all(d.join(&name)).unwrap();
    }
    // a single output file of 255 bytes (its temporary sibling)
    let name = "m".repeat(251) + ".csv";
    let (code, _, err) = vbi_in(&d, &["modes", "--count", "2", "--out", &name]);
    assert_eq!(code, 0, "{err}");
    assert!(d.join(&name).exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn force_refuses_a_folder_holding_files_vbi_did_not_write() {
    let d = scratch("trust-io", "force");
    let mine = d.join("mine");
    std::fs::create_dir_all(mine.join("figures")).unwrap();
    write(&mine.join("measurements.csv"), "t_s,a\n0,1\n");
    write(&mine.join("figures/notes.json"), "{}");
    let (code, _, err) = vbi_in(&d, &["simulate", "--out", "mine", "--force"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("did not write") && err.contains("figures/") && err.contains("1 more"),
        "{err}"
    );
    assert!(mine.join("measurements.csv").exists() && mine.join("figures/notes.json").exists());
    // vbi's own folder is replaced; one file added by the user afterwards is named
    let (code, _, err) = vbi_in(&d, &["simulate", "--out", "run"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = vbi_in(&d, &["simulate", "--out", "run", "--force"]);
    assert_eq!(code, 0, "{err}");
    write(&d.join("run/my_notes.csv"), "x\n");
    let (code, _, err) = vbi_in(&d, &["simulate", "--out", "run", "--force"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("my_notes.csv") && err.contains(".vbi-files"),
        "{err}"
    );
    assert!(d.join("run/my_notes.csv").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

// ---------------------------------------------------------------- item 17: printed cases

#[test]
fn a_printed_task_case_runs_from_another_folder() {
    let d = scratch("trust-io", "print-case");
    let study_dir = d.join("study");
    std::fs::create_dir_all(&study_dir).unwrap();
    let mut road = String::from("x_m,r_m\n");
    for i in 0..=1200 {
        road += &format!("{},0\n", -200.0 + 0.5 * i as f64);
    }
    write(&study_dir.join("r.csv"), &road);
    let study = write(
        &study_dir.join("st.toml"),
        "[study]\nseed = 1\nsamples = 1\n\n[case.bridge]\nspans = [20.0]\n\
         supports = [\"pinned\", \"pinned\"]\nE = 2.1e11\nI = 0.01\nmass_per_length = 5000.0\n\
         damping_per_length = 500.0\nelements_per_span = 4\n\n[case.vehicle]\n\
         model = \"half-car\"\npreset = \"seed-half-car\"\n\n[case.road]\nprofile = \"file\"\npath = \"r.csv\"\n\n\
         [case.run]\ndt = 0.005\nprobes = [10.0]\n\n[vary]\nrun.speed_kmh = [40.0, 60.0]\n",
    );
    let (code, case, err) = vbi_in(&study_dir, &["study", "st.toml", "--print-case", "1"]);
    assert_eq!(code, 0, "{err}");
    let elsewhere = d.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    write(&elsewhere.join("task1.toml"), &case);
    let (code, _, err) = vbi_in(&elsewhere, &["simulate", "task1.toml", "--out", "o"]);
    assert_eq!(code, 0, "{err}\n{case}");
    let real = std::fs::canonicalize(study_dir.join("r.csv")).unwrap();
    assert!(
        case.contains(s(&real)) || case.contains(s(&study_dir.join("r.csv"))),
        "{case}"
    );
    let _ = study;
    std::fs::remove_dir_all(&d).unwrap();
}

// ---------------------------------------------------------------- item 14: numbers

#[test]
fn huge_values_in_messages_are_in_exponent_form() {
    let d = scratch("trust-io", "numbers");
    for (from, to, shown) in [
        ("dt = 0.001", "dt = 1e300", "= 1e300 s"),
        ("E = 207e9", "E = -1e300", "= -1e300"),
        ("probes = [50.0]", "probes = [1e250]", "probe at 1e250 m"),
        (
            "speed_kmh = 72.0",
            "speed_kmh = -1e200",
            "= -1e200: expected",
        ),
    ] {
        let text = vbi::SEED_CASE.replacen(from, to, 1);
        assert_ne!(text, vbi::SEED_CASE, "{from}");
        let case = write(&d.join("c.toml"), &text);
        let (code, _, err) = vbi_in(&d, &["simulate", s(&case), "--out", "o"]);
        assert_eq!(code, 2, "{to}: {err}");
        assert!(err.contains(shown), "{to}: {err}");
        assert!(!err.contains("0000000000"), "{to}: {err}");
    }
    let (code, _, err) = vbi_in(&d, &["sweep", "--from", "1e300", "--out", "o"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--from 1e300 --to"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}
