//! The advisory lock of an output directory, `.NAME.vbi-lock` beside it, holding the pid of
//! the vbi writing it. The pid is written to a private file first and hard-linked to the
//! lock's name, so a lock never exists without its pid: a lock whose process is not running
//! (or that holds no pid) is stale and taken over at once.

use crate::error::{msg, Param, Result, VbiError};
use crate::report::output::pid_alive;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The private file a lock is linked from: `<lock>-<pid>`.
pub(super) fn private_name(lock: &Path) -> PathBuf {
    let name = lock.file_name().unwrap_or_default().to_string_lossy();
    lock.with_file_name(format!("{name}-{}", std::process::id()))
}

/// Take the lock `lock` for this process; `shown` names the output directory in messages.
/// A lock that could not be written is removed (nothing is left to block the next run).
pub(super) fn take_lock(lock: &Path, shown: &str) -> Result<()> {
    take_lock_writing(lock, shown, &|f, pid| writeln!(f, "{pid}"))
}

/// [`take_lock`] with the pid written by `write` (the tests make it fail, as a full disk does).
pub(super) fn take_lock_writing(
    lock: &Path,
    shown: &str,
    write: &dyn Fn(&mut std::fs::File, u32) -> std::io::Result<()>,
) -> Result<()> {
    let mine = private_name(lock);
    let fresh = || -> std::io::Result<()> {
        let _ = std::fs::remove_file(&mine);
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&mine)?;
        write(&mut f, std::process::id())?;
        f.sync_all()
    };
    if let Err(e) = fresh() {
        let _ = std::fs::remove_file(&mine);
        return Err(VbiError::write(lock, e));
    }
    let result = link(&mine, lock, shown);
    let _ = std::fs::remove_file(&mine);
    result
}

/// Link `mine` to `lock`, replacing a stale lock once.
fn link(mine: &Path, lock: &Path, shown: &str) -> Result<()> {
    for _ in 0..2 {
        match std::fs::hard_link(mine, lock) {
            Ok(()) => return Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let holder = std::fs::read_to_string(lock)
                    .ok()
                    .and_then(|s| s.trim().parse::<u32>().ok());
                match holder {
                    Some(pid) if pid_alive(pid) => {
                        return Err(VbiError::usage(msg![
                            format!(
                                "output directory {shown} is being written by another vbi (pid {pid}, lock file {}): wait for it to finish, or choose another ",
                                lock.display()
                            ),
                            Param::Out
                        ]))
                    }
                    // a dead process's lock, or one without a pid (no vbi writes those)
                    _ => {
                        let _ = std::fs::remove_file(lock);
                    }
                }
            }
            // a file system without hard links: the pid's file is renamed into place instead,
            // where no lock exists yet
            Err(_) if std::fs::symlink_metadata(lock).is_err() => {
                return std::fs::rename(mine, lock).map_err(|e| VbiError::write(lock, e));
            }
            Err(e) => return Err(VbiError::write(lock, e)),
        }
    }
    Err(VbiError::usage(format!(
        "output directory {shown}: could not take the lock {}",
        lock.display()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("vbi-lock-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_lock_that_cannot_be_written_is_not_left_behind() {
        let d = scratch("full");
        let lock = d.join(".run.vbi-lock");
        let full = |_: &mut std::fs::File, _: u32| -> std::io::Result<()> {
            Err(std::io::Error::from_raw_os_error(28)) // ENOSPC
        };
        let e = take_lock_writing(&lock, "run", &full).unwrap_err();
        assert_eq!(e.exit_code(), crate::error::EXIT_WRITE, "{e}");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "a file was left");
        // the next run takes the lock at once
        take_lock(&lock, "run").unwrap();
        assert_eq!(
            std::fs::read_to_string(&lock).unwrap().trim(),
            std::process::id().to_string()
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn an_empty_lock_is_stale_however_young() {
        let d = scratch("empty");
        let lock = d.join(".run.vbi-lock");
        std::fs::write(&lock, "").unwrap();
        take_lock(&lock, "run").unwrap();
        assert!(std::fs::read_to_string(&lock).unwrap().trim() == std::process::id().to_string());
        assert!(!private_name(&lock).exists());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
