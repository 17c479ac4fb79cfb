//! An output directory written whole (see `output`): filled as a hidden sibling, swapped into
//! place on success, kept from a second writer by an advisory lock.

use crate::error::{msg, Message, Param, Result, VbiError};
use crate::report::output::{
    register, remove_any, remove_stale, restore_stale, short_name, sibling, unregister,
    write_atomic,
};
use crate::report::output_lock::take_lock;
use crate::report::output_record::{foreign_entries, write_record, RECORD};
use std::path::{Path, PathBuf};

/// An output directory written whole: files go into [`OutputDir::path`] (a hidden sibling of
/// the target), and [`OutputDir::commit`] swaps it into place. Dropped without a commit (an
/// error, a panic), it removes its temporary directory and its lock.
pub struct OutputDir {
    target: PathBuf,
    tmp: PathBuf,
    lock: PathBuf,
    committed: bool,
}

impl OutputDir {
    /// Lock `target` for this process and create the temporary directory. Refuses a target
    /// that is not a directory, one that holds an input, a non-empty one without `force`, and
    /// with `force` one holding entries its record (`.vbi-files`) does not list; a lock held
    /// by a live process is an error, a dead one's lock and temporaries are removed.
    pub fn create(target: &Path, force: bool, inputs: &[PathBuf]) -> Result<OutputDir> {
        let shown = target.display().to_string();
        let usage = |m: Message| {
            VbiError::usage(Message::from(format!("output directory {shown} ")).then(m))
        };
        // an absolute target with a plain last component (`--out .` works too)
        let target = if target.exists() {
            std::fs::canonicalize(target).map_err(|e| VbiError::write(target, e))?
        } else {
            let name = target
                .file_name()
                .ok_or_else(|| usage("has no directory name".into()))?;
            let parent = match target.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            std::fs::create_dir_all(parent).map_err(|e| VbiError::write(parent, e))?;
            std::fs::canonicalize(parent)
                .map_err(|e| VbiError::write(parent, e))?
                .join(name)
        };
        let meta = std::fs::metadata(&target).ok();
        if meta.as_ref().is_some_and(|m| !m.is_dir()) {
            return Err(usage("exists and is not a directory".into()));
        }
        for i in inputs {
            if let Ok(c) = std::fs::canonicalize(i) {
                if c.starts_with(&target) {
                    return Err(usage(msg![
                        format!(
                            "holds an input of this run ({}): choose another ",
                            i.display()
                        ),
                        Param::Out
                    ]));
                }
            }
        }
        let name = target
            .file_name()
            .ok_or_else(|| usage("is a file-system root".into()))?
            .to_string_lossy()
            .into_owned();
        // the hidden siblings spell a long name short (a file name has at most 255 bytes)
        let name = short_name(&name);
        let lock = target.with_file_name(format!(".{name}.vbi-lock"));
        take_lock(&lock, &shown)?;
        let mut out = OutputDir {
            tmp: sibling(&target, ".vbi-tmp-"),
            target,
            lock,
            committed: false,
        };
        register(&out.lock);
        let parent = out.target.parent().unwrap_or(Path::new("/")).to_path_buf();
        // a run that died between the two renames of its commit left the previous output
        // aside: put it back
        if !out.target.exists() {
            restore_stale(&parent, &format!(".{name}.vbi-old-"), &out.target);
        }
        remove_stale(
            &parent,
            &[
                format!(".{name}.vbi-tmp-"),
                format!(".{name}.vbi-old-"),
                format!(".{name}.vbi-lock-"),
            ],
        );
        if std::fs::metadata(&out.target).is_ok() {
            let entries: Vec<std::fs::DirEntry> = std::fs::read_dir(&out.target)
                .map_err(|e| VbiError::write(&out.target, e))?
                .flatten()
                .collect();
            if !entries.is_empty() && !force {
                return Err(usage(msg![
                    "exists and is not empty: pass ",
                    Param::Force.on(),
                    " to replace it, or choose another ",
                    Param::Out
                ]));
            }
            let foreign = foreign_entries(&out.target)?;
            if let Some(first) = foreign.first() {
                let more = match foreign.len() {
                    1 => String::new(),
                    n => format!(" and {} more", n - 1),
                };
                let why = if out.target.join(RECORD).exists() {
                    format!("not listed in its {RECORD}")
                } else {
                    format!("it has no {RECORD}, vbi's list of the files it wrote there")
                };
                return Err(usage(msg![
                    format!(
                        "holds files vbi did not write ({}{more}; {why}): ",
                        crate::input::diagnostics::printable(first)
                    ),
                    Param::Force.on(),
                    " replaces only a directory of vbi's own outputs; move them or choose another ",
                    Param::Out
                ]));
            }
        }
        remove_any(&out.tmp);
        std::fs::create_dir(&out.tmp).map_err(|e| VbiError::write(&out.tmp, e))?;
        register(&out.tmp);
        out.committed = false;
        Ok(out)
    }

    /// Where the run writes its files until the commit.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The final directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Record the files written (`.vbi-files`), mark `summary.json` (if any) `"complete":
    /// true`, written last, then swap the directory into place; an old one is moved aside
    /// first and removed after.
    pub fn commit(mut self) -> Result<()> {
        write_record(&self.tmp)?;
        let summary = self.tmp.join("summary.json");
        if summary.exists() {
            let text = std::fs::read(&summary).map_err(|e| VbiError::write(&summary, e))?;
            let mut v: serde_json::Value = serde_json::from_slice(&text)
                .map_err(|e| VbiError::write(&summary, std::io::Error::other(e.to_string())))?;
            if let Some(o) = v.as_object_mut() {
                o.insert("complete".into(), serde_json::Value::Bool(true));
            }
            let bytes = serde_json::to_vec_pretty(&v).expect("serialising a JSON value");
            write_atomic(&summary, |w| w.write_all(&bytes))?;
        }
        let fail = |e| VbiError::write(&self.target, e);
        if self.target.exists() {
            // the old output is not registered: an interrupt between the renames leaves it
            // aside, and the next run puts it back
            let old = sibling(&self.target, ".vbi-old-");
            remove_any(&old);
            std::fs::rename(&self.target, &old).map_err(fail)?;
            if let Err(e) = std::fs::rename(&self.tmp, &self.target) {
                let _ = std::fs::rename(&old, &self.target);
                return Err(fail(e));
            }
            remove_any(&old);
        } else {
            std::fs::rename(&self.tmp, &self.target).map_err(fail)?;
        }
        self.committed = true;
        unregister(&self.tmp);
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            remove_any(&self.tmp);
            unregister(&self.tmp);
        }
        let _ = std::fs::remove_file(&self.lock);
        unregister(&self.lock);
    }
}
