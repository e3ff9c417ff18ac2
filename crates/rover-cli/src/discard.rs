//! Earlier results replaced under `--force`: renamed out of the way at once (so no run ever
//! sees them under their name, and a kill cannot leave them half removed there), then
//! removed on a thread of their own while the new run computes. Unlinking the straight
//! line's 4 MB `timeseries.csv` takes about 3 ms, which the run no longer waits for.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;

/// Removals under way; dropped (or [`Discards::finish`]ed), it waits for them.
#[derive(Debug, Default)]
pub(crate) struct Discards {
    removals: Vec<(PathBuf, JoinHandle<std::io::Result<()>>)>,
}

impl Discards {
    /// Takes `dir` away: renamed to a hidden sibling and removed in the background, or
    /// removed here if it cannot be renamed.
    ///
    /// # Errors
    /// The error of removing it here.
    pub(crate) fn discard(&mut self, dir: &Path) -> std::io::Result<()> {
        let name = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let trash = dir.with_file_name(format!(".{name}.discarded-{}-{}", std::process::id(), self.removals.len()));
        if std::fs::rename(dir, &trash).is_err() {
            return std::fs::remove_dir_all(dir);
        }
        let removing = trash.clone();
        match std::thread::Builder::new().name("discard".into()).spawn(move || std::fs::remove_dir_all(&removing)) {
            Ok(handle) => self.removals.push((trash, handle)),
            Err(_) => std::fs::remove_dir_all(&trash)?,
        }
        Ok(())
    }

    /// Waits for the removals.
    ///
    /// # Errors
    /// The first removal's error, with its path.
    pub(crate) fn finish(mut self) -> Result<(), (PathBuf, std::io::Error)> {
        let mut first = Ok(());
        for (path, handle) in self.removals.drain(..) {
            let result = handle.join().unwrap_or_else(|_| Err(std::io::Error::other("the removal panicked")));
            if let (Err(e), Ok(())) = (result, &first) {
                first = Err((path, e));
            }
        }
        first
    }
}

impl Drop for Discards {
    fn drop(&mut self) {
        for (_, handle) in self.removals.drain(..) {
            let _ = handle.join();
        }
    }
}
