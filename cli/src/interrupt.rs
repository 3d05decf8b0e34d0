//! What an interrupted command leaves behind: nothing of its own. The files a command writes
//! go to temporary files first ([`crate::files`]); each is registered here while it exists,
//! and SIGINT, SIGTERM or SIGHUP removes every registered one before the process exits. A
//! folder's files are renamed over their targets together, under the same lock the handler
//! takes ([`commit`]), so an output folder holds all the old files or all the new ones, and
//! never a `.partial`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The exit code of a command stopped by a signal (128 + SIGINT's number, as shells report it).
const INTERRUPTED: i32 = 130;

/// The temporary files that exist now.
static PENDING: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

fn pending() -> MutexGuard<'static, BTreeSet<PathBuf>> {
    // A thread that panicked while holding the list leaves it as usable as before.
    PENDING.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Installs the handler; a failure to install it (a handler already set) only means an
/// interrupt leaves temporary files, so it is not an error of the command.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        // The list stays locked until the process is gone: a write that starts after the
        // files are removed would otherwise leave its own temporary file behind.
        let list = pending();
        for path in list.iter() {
            let _ = std::fs::remove_file(path);
        }
        std::process::exit(INTERRUPTED);
    });
}

/// A temporary file for a target, registered from its creation until it is renamed over
/// the target or removed. Creating it under the list's lock means the handler never runs
/// between the file's appearance and its registration.
pub struct Pending {
    /// `None` once renamed.
    file: Option<tempfile::NamedTempFile>,
    path: PathBuf,
    target: PathBuf,
}

impl Pending {
    /// A temporary file made by `builder` in `folder`, to become `target`, created with the
    /// list locked and registered.
    pub fn create(
        builder: &tempfile::Builder<'_, '_>,
        folder: &Path,
        target: &Path,
    ) -> std::io::Result<Pending> {
        let mut list = pending();
        let file = builder.tempfile_in(folder)?;
        let path = file.path().to_path_buf();
        list.insert(path.clone());
        Ok(Pending { file: Some(file), path, target: target.to_path_buf() })
    }

    /// Writes all of `bytes` to the temporary file.
    pub fn write_all(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        use std::io::Write;
        let file = self.file.as_mut().ok_or_else(|| std::io::Error::other("already renamed"))?;
        file.write_all(bytes).and_then(|()| file.flush())
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        // The file goes before its registration: an interrupt in between finds it listed.
        drop(self.file.take());
        pending().remove(&self.path);
    }
}

/// Renames every file of `batch` over its target with the list locked, so that an
/// interrupt either comes before the first rename (and removes every temporary file: the
/// targets stay as they were) or waits for the last (the targets are all new). On an error
/// the renames stop there, and the files not renamed are removed; the error names the
/// target.
pub fn commit(batch: Vec<Pending>) -> Result<(), (PathBuf, std::io::Error)> {
    let mut list = pending();
    let mut outcome = Ok(());
    let mut finished = Vec::with_capacity(batch.len());
    for mut entry in batch {
        if let (Ok(()), Some(file)) = (&outcome, entry.file.take()) {
            match file.persist(&entry.target) {
                Ok(_) => {
                    list.remove(&entry.path);
                }
                Err(error) => {
                    outcome = Err((entry.target.clone(), error.error));
                    entry.file = Some(error.file);
                }
            }
        }
        finished.push(entry);
    }
    // Unlocked first: dropping an entry takes the lock to unregister it.
    drop(list);
    drop(finished);
    outcome
}
