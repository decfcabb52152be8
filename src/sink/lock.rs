//! One run per shard and folder: an exclusive advisory lock (flock) on
//! `.ridestudy/lock-I-of-N`, held for the whole run. The operating system releases it when
//! the process dies, however it dies, so a lock left by a killed run is stale by
//! construction: the next run acquires it, says whose it was, and carries on.
//!
//! Every run also holds `.ridestudy/lock-folder`: shared by the runs that only add parts
//! (any number of shards at once), exclusive by a run that deletes them (`--force`, a study
//! replaced). So one `--force` excludes every other run of the folder, whatever its shard.

use super::OutputDir;
use super::manifest::{host_name, local_time, now_unix};
use crate::points::Shard;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::PathBuf;

/// Why a run could not take its lock.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LockError {
    /// Another live run holds it.
    #[error(
        "another run is already writing shard {shard} into {dir} ({holder}); wait for it to finish or stop it, then run again (with --resume to keep its parts)"
    )]
    Busy {
        /// The shard.
        shard: Shard,
        /// The output folder.
        dir: PathBuf,
        /// Who holds it, as recorded in the lock file.
        holder: String,
    },
    /// Another live run writes into the folder, and this one would delete its parts.
    #[error(
        "another run is writing into {dir}{running}; --force deletes every part of the folder, so it waits for no run: stop the other runs or let them finish, then run again"
    )]
    FolderBusy {
        /// The output folder.
        dir: PathBuf,
        /// The shards the manifest lists as running.
        running: String,
    },
    /// A run that deletes parts (`--force`) holds the folder.
    #[error(
        "a run with --force is replacing the results in {dir}; wait for it to finish, then run again (with --resume to keep its parts)"
    )]
    BeingReplaced {
        /// The output folder.
        dir: PathBuf,
    },
    /// The lock file could not be used.
    #[error("cannot use the lock file {path}: {cause}")]
    Io {
        /// The lock file.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
}

/// A held run lock; released when dropped (or when the process ends).
#[derive(Debug)]
pub struct RunLock {
    file: File,
    _folder: File,
    /// The previous holder when the lock was stale (left by a run that died).
    pub stale: Option<String>,
}

impl RunLock {
    /// Takes the lock of `shard` in `dir` (whose private folder must exist), and the folder
    /// lock, exclusive when the run will delete parts (`deletes`).
    pub fn acquire(dir: &OutputDir, shard: Shard, deletes: bool) -> Result<RunLock, LockError> {
        let folder = Self::folder_lock(dir, deletes)?;
        let path = dir.private().join(format!("lock-{}-of-{}", shard.index, shard.count));
        let io = |cause| LockError::Io { path: path.clone(), cause };
        let mut file =
            OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path).map_err(io)?;
        let mut previous = String::new();
        let _ = file.read_to_string(&mut previous);
        // A few tries: `status` probes the lock for an instant with a shared lock.
        let mut tries = 0;
        loop {
            match file.try_lock() {
                Ok(()) => break,
                Err(TryLockError::WouldBlock) if tries < 5 => {
                    tries += 1;
                    std::thread::sleep(std::time::Duration::from_millis(40));
                }
                Err(TryLockError::WouldBlock) => {
                    let holder = previous.trim().to_string();
                    return Err(LockError::Busy { shard, dir: dir.root().to_path_buf(), holder });
                }
                Err(TryLockError::Error(e)) => return Err(io(e)),
            }
        }
        let me = format!("pid {} on {} since {}", std::process::id(), host_name(), local_time(now_unix()));
        file.set_len(0)
            .and_then(|_| file.rewind())
            .and_then(|_| file.write_all(me.as_bytes()))
            .and_then(|_| file.sync_all())
            .map_err(io)?;
        let stale = (!previous.trim().is_empty()).then(|| previous.trim().to_string());
        Ok(RunLock { file, _folder: folder, stale })
    }

    /// The folder lock, shared or exclusive, after a few tries (a run takes it for an instant
    /// before its shard lock).
    fn folder_lock(dir: &OutputDir, exclusive: bool) -> Result<File, LockError> {
        let path = dir.private().join("lock-folder");
        let io = |cause| LockError::Io { path: path.clone(), cause };
        let file = OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path).map_err(io)?;
        for _ in 0..6 {
            let got = if exclusive { file.try_lock() } else { file.try_lock_shared() };
            match got {
                Ok(()) => return Ok(file),
                Err(TryLockError::WouldBlock) => std::thread::sleep(std::time::Duration::from_millis(40)),
                Err(TryLockError::Error(e)) => return Err(io(e)),
            }
        }
        let root = dir.root().to_path_buf();
        if !exclusive {
            return Err(LockError::BeingReplaced { dir: root });
        }
        let running: Vec<String> = super::Manifest::read(dir)
            .ok()
            .flatten()
            .map(|m| {
                m.shards
                    .into_iter()
                    .filter(|(_, s)| s.state == "running")
                    .map(|(n, s)| format!("shard {n}, pid {} on {}", s.pid, s.host))
                    .collect()
            })
            .unwrap_or_default();
        let running = if running.is_empty() { String::new() } else { format!(" ({})", running.join("; ")) };
        Err(LockError::FolderBusy { dir: root, running })
    }
}

impl RunLock {
    /// Whether a live run holds the lock of `shard` in `dir`, without taking it over (the
    /// lock file keeps what it says).
    pub fn held(dir: &OutputDir, shard: Shard) -> bool {
        let path = dir.private().join(format!("lock-{}-of-{}", shard.index, shard.count));
        let Ok(file) = File::open(&path) else { return false };
        match file.try_lock_shared() {
            Ok(()) => {
                let _ = file.unlock();
                false
            }
            Err(_) => true,
        }
    }
}

impl Drop for RunLock {
    /// A run that ends normally empties its lock file, so only a run that died leaves its
    /// name behind.
    fn drop(&mut self) {
        let _ = self.file.set_len(0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_run_is_refused_and_released_lock_is_reused() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = OutputDir::new(tmp.path(), "lock-test");
        dir.create().unwrap();
        let first = RunLock::acquire(&dir, Shard::ALL, false).unwrap();
        let err = RunLock::acquire(&dir, Shard::ALL, false).unwrap_err();
        assert!(err.to_string().contains("another run"), "{err}");
        // another shard is independent, unless it deletes
        let err = RunLock::acquire(&dir, Shard { index: 1, count: 2 }, true).unwrap_err();
        assert!(matches!(err, LockError::FolderBusy { .. }), "{err}");
        let other = RunLock::acquire(&dir, Shard { index: 1, count: 2 }, false).unwrap();
        assert!(RunLock::held(&dir, Shard { index: 1, count: 2 }));
        drop(other);
        assert!(!RunLock::held(&dir, Shard { index: 1, count: 2 }));
        drop(first);
        let again = RunLock::acquire(&dir, Shard::ALL, true).unwrap();
        assert!(again.stale.is_none(), "a released lock is not stale");
        // a deleting run excludes every other
        let err = RunLock::acquire(&dir, Shard { index: 1, count: 2 }, false).unwrap_err();
        assert!(matches!(err, LockError::BeingReplaced { .. }), "{err}");
        drop(again);
        // a run that dies keeps its name in the file (the OS drops its flock): the next run
        // reports it as stale and takes over
        std::fs::write(dir.private().join("lock-0-of-1"), "pid 4242 on elsewhere since 0").unwrap();
        let after_crash = RunLock::acquire(&dir, Shard::ALL, false).unwrap();
        assert!(after_crash.stale.as_deref().is_some_and(|s| s.contains("pid")));
    }
}
