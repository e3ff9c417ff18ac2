//! Syncing a long file's data to disk while it is still being written: the writer asks
//! after every 128 KiB, a thread of its own syncs, and the sync that makes the final rename
//! safe is left only the last part and the file's metadata. On the 2-core VM the final sync
//! of a 4 MB time series took 4 to 10 ms after the last write, and under 1 ms synced ahead,
//! the syncs ahead overlapping the formatting (docs/performance.md, "Writing the time
//! series").

use std::fs::File;
use std::io;
use std::sync::mpsc::{SyncSender, sync_channel};
use std::thread::JoinHandle;

/// Bytes written between two requests: a file shorter than this never starts the thread.
/// The less is left for the final sync the sooner the rename: on the 2-core VM the written
/// straight line took 17.8, 15.5 and 15.4 ms (medians of 60 alternating rounds) syncing every
/// MiB, 128 KiB and 64 KiB. A request while a sync runs is dropped, so a slow disk sets the
/// pace and the writer never waits.
const SYNC_EVERY: u64 = 128 << 10;

/// The syncs of one file asked for so far, and the thread that runs them.
#[derive(Debug, Default)]
pub(crate) struct SyncAhead {
    requests: Option<SyncSender<()>>,
    thread: Option<JoinHandle<io::Result<()>>>,
    /// The bytes handed to the system at the last request.
    requested_at: u64,
}

impl SyncAhead {
    /// Called with the bytes of `file` handed to the system so far: asks for a sync of its
    /// data once [`SYNC_EVERY`] more have been since the last request, unless one is still
    /// waiting to run. Never blocks. Where no thread or second handle can be had, the final
    /// sync does all the work, as it would without this.
    pub(crate) fn written(&mut self, file: &File, handed_over: u64) {
        if handed_over - self.requested_at < SYNC_EVERY {
            return;
        }
        if self.requests.is_none() {
            let Ok(handle) = file.try_clone() else { return };
            let (requests, received) = sync_channel::<()>(1);
            let spawned = std::thread::Builder::new().name("sync ahead".into()).spawn(move || {
                for () in received {
                    handle.sync_data()?;
                }
                Ok(())
            });
            let Ok(thread) = spawned else { return };
            (self.requests, self.thread) = (Some(requests), Some(thread));
        }
        if self.requests.as_ref().is_some_and(|requests| requests.try_send(()).is_ok()) {
            self.requested_at = handed_over;
        }
    }

    /// Waits for the syncs asked for.
    ///
    /// # Errors
    /// The first error of one: the data may not be on disk.
    pub(crate) fn finish(&mut self) -> io::Result<()> {
        self.requests = None;
        match self.thread.take() {
            Some(thread) => thread.join().unwrap_or_else(|_| Err(io::Error::other("the sync thread panicked"))),
            None => Ok(()),
        }
    }
}

/// Dropped unfinished (a failed or interrupted write): the thread is stopped first.
impl Drop for SyncAhead {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    #[test]
    fn a_long_file_is_synced_ahead_and_a_short_one_starts_no_thread() {
        let mut file = tempfile::tempfile().unwrap();
        let mut ahead = SyncAhead::default();
        let block = vec![7_u8; (SYNC_EVERY / 2) as usize];
        let mut written = 0;
        file.write_all(&block).unwrap();
        written += block.len() as u64;
        ahead.written(&file, written);
        assert!(ahead.thread.is_none(), "half the interval starts nothing");
        for _ in 0..5 {
            file.write_all(&block).unwrap();
            written += block.len() as u64;
            ahead.written(&file, written);
        }
        assert!(ahead.thread.is_some() && ahead.requested_at >= SYNC_EVERY);
        ahead.finish().unwrap();
        assert!(ahead.thread.is_none() && ahead.requests.is_none());
        // Finished twice, or dropped after, it does nothing more.
        ahead.finish().unwrap();
    }
}
