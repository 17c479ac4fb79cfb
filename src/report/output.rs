//! Output files and directories, safe with the user's files.
//!
//! - A single output file (`modes --out`, `validate --out`) is written to a temporary name
//!   beside it and renamed into place, but only when the path is new or a regular file (through
//!   a symlink: the file it points at). A device, FIFO or socket is written straight through,
//!   never replaced. [`check_output_file`] refuses an existing file without `--force` and any
//!   path that is one of the run's inputs.
//! - An output directory ([`OutputDir`]) is filled as a hidden sibling `.NAME.vbi-tmp-PID` and
//!   swapped into place whole when the run has succeeded, its `summary.json` marked
//!   `"complete": true` last; an advisory lock `.NAME.vbi-lock` keeps a second writer out.
//!   Temporaries are registered so an interrupt can remove them ([`remove_temporaries`]), and
//!   those of a dead process are removed by the next run.

use crate::error::{msg, Param, Result, VbiError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files and directories of this process, removed on an interrupt.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

pub(super) fn register(p: &Path) {
    if let Ok(mut v) = TEMPORARIES.lock() {
        v.push(p.to_path_buf());
    }
}

pub(super) fn unregister(p: &Path) {
    if let Ok(mut v) = TEMPORARIES.lock() {
        v.retain(|q| q != p);
    }
}

pub(super) fn remove_any(p: &Path) {
    // a worker thread may still be adding files to a directory: try a few times
    for _ in 0..3 {
        let gone = match std::fs::symlink_metadata(p) {
            Err(_) => true,
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(p).is_ok(),
            Ok(_) => std::fs::remove_file(p).is_ok(),
        };
        if gone {
            return;
        }
    }
}

/// Remove every temporary file, directory and lock of this process (for the SIGINT handler).
pub fn remove_temporaries() {
    let list = match TEMPORARIES.lock() {
        Ok(mut v) => std::mem::take(&mut *v),
        Err(_) => return,
    };
    for p in list.iter().rev() {
        remove_any(p);
    }
}

/// Whether process `pid` is running. Without /proc (not Linux) every process counts as
/// running, so nothing of another process is ever removed.
pub(super) fn pid_alive(pid: u32) -> bool {
    pid == std::process::id()
        || !Path::new("/proc/self").exists()
        || Path::new("/proc").join(pid.to_string()).exists()
}

/// The pid at the end of `name` after `prefix` (`.x.vbi-tmp-123` → 123).
fn pid_suffix(name: &str, prefix: &str) -> Option<u32> {
    name.strip_prefix(prefix)?.parse().ok()
}

/// Remove entries of `dir` named `<prefix><pid>` whose process has died.
pub(super) fn remove_stale(dir: &Path, prefixes: &[String]) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        for p in prefixes {
            if let Some(pid) = pid_suffix(&name, p) {
                if !pid_alive(pid) {
                    remove_any(&e.path());
                }
            }
        }
    }
}

/// Rename the entry `<prefix><pid>` of `dir` of a dead process back to `target`.
pub(super) fn restore_stale(dir: &Path, prefix: &str, target: &Path) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if pid_suffix(&name, prefix).is_some_and(|pid| !pid_alive(pid))
            && std::fs::rename(e.path(), target).is_ok()
        {
            return;
        }
    }
}

/// What an output path names.
enum Target {
    /// nothing yet
    New,
    /// a regular file, possibly through symlinks: the file itself
    Regular(PathBuf),
    /// a device, FIFO or socket (or a dangling symlink): written through, never replaced
    Special,
    Dir,
}

fn target(path: &Path) -> std::io::Result<Target> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Ok(Target::Dir),
        Ok(m) if m.is_file() => Ok(Target::Regular(std::fs::canonicalize(path)?)),
        Ok(_) => Ok(Target::Special),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(path).is_ok() {
                Ok(Target::Special)
            } else {
                Ok(Target::New)
            }
        }
        Err(e) => Err(e),
    }
}

/// Whether `path` is one of `inputs` (compared as canonical paths).
fn is_input(path: &Path, inputs: &[PathBuf]) -> Option<PathBuf> {
    let p = std::fs::canonicalize(path).ok()?;
    inputs
        .iter()
        .find(|i| std::fs::canonicalize(i).is_ok_and(|c| c == p))
        .cloned()
}

/// Refuse an output file that is one of the run's `inputs` (even with `--force`), a
/// directory, or an existing regular file without `force`. Devices and FIFOs are accepted:
/// they are written through.
pub fn check_output_file(path: &Path, force: bool, inputs: &[PathBuf]) -> Result<()> {
    let shown = path.display();
    if let Some(i) = is_input(path, inputs) {
        return Err(VbiError::usage(format!(
            "output {shown} is an input of this run ({}): refusing to overwrite it, choose another path",
            i.display()
        )));
    }
    match target(path).map_err(|e| VbiError::write(path, e))? {
        Target::Dir => Err(VbiError::usage(format!(
            "output {shown} is a directory: expected a file name"
        ))),
        Target::Regular(_) if !force => Err(VbiError::usage(msg![
            format!("output {shown} exists: pass "),
            Param::Force.on(),
            " to replace it, or choose another path"
        ])),
        _ => Ok(()),
    }
}

/// `.<name><tag><pid>` beside `path` (`name` shortened by [`short_name`]).
pub(super) fn sibling(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{}{tag}{}", short_name(&name), std::process::id()))
}

/// Longest output name kept whole in the names of its temporaries and lock: they add up to 21
/// bytes (`.`, `.vbi-lock-`, a pid) and a file name has at most 255.
const SHORT_NAME_BYTES: usize = 200;

/// `name` as the hidden siblings of an output spell it: whole up to [`SHORT_NAME_BYTES`], else
/// its first 150 bytes, `~` and a hash of the whole name (so long names still differ).
pub(super) fn short_name(name: &str) -> String {
    if name.len() <= SHORT_NAME_BYTES {
        return name.to_string();
    }
    let mut cut = 150;
    while !name.is_char_boundary(cut) {
        cut -= 1;
    }
    // FNV-1a, 64 bits
    let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{}~{hash:016x}", &name[..cut])
}

/// Write `path` through `fill`: a new path or a regular file atomically (temporary sibling,
/// renamed when complete; on any error nothing is left), a device or FIFO straight through.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let fail = |e| VbiError::write(path, e);
    let real = match target(path).map_err(fail)? {
        Target::Dir => {
            return Err(VbiError::usage(format!(
                "output {} is a directory: expected a file name",
                path.display()
            )))
        }
        Target::Special => {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(fail)?;
            let mut w = std::io::BufWriter::new(f);
            return fill(&mut w).and_then(|()| w.flush()).map_err(fail);
        }
        Target::Regular(real) => real,
        Target::New => path.to_path_buf(),
    };
    if let Some(dir) = real.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| VbiError::write(dir, e))?;
            let name = real.file_name().unwrap_or_default().to_string_lossy();
            remove_stale(dir, &[format!(".{}.partial-", short_name(&name))]);
        }
    }
    let tmp = sibling(&real, ".partial-");
    register(&tmp);
    let result = (|| {
        let f = create_fresh(&tmp)?;
        let mut w = std::io::BufWriter::new(f);
        fill(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, &real)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    unregister(&tmp);
    result.map_err(fail)
}

/// A CSV table: header and rows of already formatted cells (empty string = empty cell).
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<()> {
    write_atomic(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record(header).map_err(std::io::Error::other)?;
        for r in rows {
            c.write_record(r).map_err(std::io::Error::other)?;
        }
        c.flush()
    })
}

/// `bytes` into a new file at `path`: whatever has the name (a planted symlink, a file left by
/// a dead run of the same pid) is removed first, and the file is created exclusively, so the
/// write never goes through a symlink.
fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    create_fresh(path)?.write_all(bytes)
}

/// A new, empty file at `path` (a temporary name), created exclusively after removing whatever
/// had the name, so that no write goes through a symlink planted there.
fn create_fresh(path: &Path) -> std::io::Result<std::fs::File> {
    if std::fs::symlink_metadata(path).is_ok() {
        std::fs::remove_file(path)?;
    }
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
}

/// Write several files so that either all appear complete or none does: each is rendered in
/// memory, written under a temporary name, and renamed only once every write has succeeded.
/// The renames replace whatever has each name, a symlink included: nothing is written through
/// a link. (Inside an [`OutputDir`] the whole directory is swapped in as well.)
pub fn write_all_atomic(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    let mut written: Vec<PathBuf> = Vec::new();
    let cleanup = |w: &[PathBuf]| {
        for p in w {
            let _ = std::fs::remove_file(p);
            unregister(p);
        }
    };
    for (path, bytes) in files {
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                if let Err(e) = std::fs::create_dir_all(dir) {
                    cleanup(&written);
                    return Err(VbiError::write(dir, e));
                }
            }
        }
        let tmp = sibling(path, ".partial-");
        register(&tmp);
        written.push(tmp.clone());
        if let Err(e) = write_new(&tmp, bytes) {
            cleanup(&written);
            return Err(VbiError::write(path, e));
        }
    }
    for ((path, _), tmp) in files.iter().zip(&written) {
        if let Err(e) = std::fs::rename(tmp, path) {
            cleanup(&written);
            return Err(VbiError::write(path, e));
        }
        unregister(tmp);
    }
    Ok(())
}

/// A figure or file name from a data file: a plain name, not a path (no separators, no `..`,
/// not absolute, no control characters), so it cannot point outside its directory.
pub fn plain_file_name(name: &str) -> std::result::Result<(), String> {
    let ok = !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\'])
        && !name.chars().any(char::is_control)
        && Path::new(name).components().count() == 1;
    if ok {
        Ok(())
    } else {
        Err(format!(
            "name {name:?} is not a plain file name (no directories, no `..`, not absolute)"
        ))
    }
}

/// Render a CSV table into bytes.
pub fn csv_bytes(header: &[String], rows: impl Iterator<Item = Vec<String>>) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).expect("writing to memory");
    for r in rows {
        w.write_record(&r).expect("writing to memory");
    }
    w.into_inner().expect("writing to memory")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("vbi-out-{}", std::process::id()));
        let path = dir.join("x.csv");
        let r = write_atomic(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        write_csv(&path, &["a".into()], &[vec!["1".into()]]).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a\n1\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn only_plain_file_names_pass() {
        for good in ["fig03_midspan_deflection", "a.b", "x-1"] {
            assert!(plain_file_name(good).is_ok(), "{good}");
        }
        for bad in [
            "../victim/pwned",
            "/etc/passwd",
            "a/b",
            "..",
            ".",
            "",
            "a\\b",
            "x\ny",
            "C:",
        ] {
            if bad == "C:" {
                continue; // a plain name on Unix
            }
            assert!(plain_file_name(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn long_names_are_shortened_for_their_temporaries_and_stay_distinct() {
        assert_eq!(short_name("run"), "run");
        let a = "é".repeat(127); // 254 bytes
        let b = format!("{}x", "é".repeat(126));
        let (sa, sb) = (short_name(&a), short_name(&b));
        assert!(sa.len() <= 170 && sa != sb, "{sa} {sb}");
        assert!(sa.starts_with(&"é".repeat(75)));
    }

    #[test]
    fn stale_entries_are_recognised_by_their_pid() {
        assert_eq!(pid_suffix(".run.vbi-tmp-123", ".run.vbi-tmp-"), Some(123));
        assert_eq!(pid_suffix(".run.vbi-tmp-x", ".run.vbi-tmp-"), None);
        assert!(pid_alive(std::process::id()));
    }
}
