//! `manifest.json`: what a study's output folder holds. The part files are the truth; the
//! manifest records which parts are complete with their status counts, the shards that ran,
//! and the identity of the study (hash, version), so that a resume or a second shard can tell
//! whether the folder is theirs. Every update is read–modify–write under an exclusive lock
//! and lands atomically (write, fsync, rename).

use super::{OutputDir, SinkError, dir::write_atomic};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::File;

/// A completed part.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartRecord {
    /// Rows in the part.
    pub rows: u64,
    /// Rows per status.
    pub status: BTreeMap<String, u64>,
}

/// A shard that ran (or runs) into this folder.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// "running", "done", "failed" or "interrupted" (by a signal).
    pub state: String,
    /// Host name.
    pub host: String,
    /// Process id.
    pub pid: u32,
    /// Start, seconds since the Unix epoch.
    pub started_unix: u64,
    /// End, seconds since the Unix epoch (0 while running).
    pub finished_unix: u64,
}

/// The manifest.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// ridestudy version that wrote the parts.
    pub ridestudy: String,
    /// Study name.
    pub study: String,
    /// Model name.
    pub model: String,
    /// Hash of what determines the results ([`crate::study::Study::hash`]).
    pub study_hash: String,
    /// Points in the study.
    pub points: u64,
    /// Points per part.
    pub part_size: u64,
    /// Number of parts.
    pub parts: u64,
    /// Whether the study writes a frequency-response table.
    pub frf: bool,
    /// Completed parts by number.
    pub parts_done: BTreeMap<u64, PartRecord>,
    /// Shards by "I/N".
    pub shards: BTreeMap<String, ShardRecord>,
    /// Points in completed parts.
    pub points_done: u64,
    /// Rows per status over the completed parts.
    pub status_counts: BTreeMap<String, u64>,
    /// Whether the columns that need every row (`pareto`) have been filled in.
    #[serde(default)]
    pub analyzed: bool,
}

impl Manifest {
    /// Reads the manifest of a folder, `None` when there is none.
    pub fn read(dir: &OutputDir) -> Result<Option<Manifest>, SinkError> {
        let path = dir.manifest();
        match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str(&text).map(Some).map_err(|e| {
                SinkError::Manifest(format!(
                    "{} is not a ridestudy manifest ({e}); move it away or run with --force",
                    path.display()
                ))
            }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(SinkError::io("cannot read", &path)(e)),
        }
    }

    /// Applies `f` to the manifest under the folder's manifest lock and writes it back.
    pub fn update(
        dir: &OutputDir,
        f: impl FnOnce(&mut Manifest) -> Result<(), SinkError>,
    ) -> Result<Manifest, SinkError> {
        let lock_path = dir.private().join("manifest.lock");
        let lock = File::create(&lock_path).map_err(SinkError::io("cannot create", &lock_path))?;
        lock.lock().map_err(SinkError::io("cannot lock", &lock_path))?;
        let mut manifest = Self::read(dir)?.unwrap_or_default();
        f(&mut manifest)?;
        manifest.recount();
        let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
        write_atomic(&dir.manifest(), text.as_bytes())?;
        Ok(manifest)
    }

    /// Recomputes the totals from the part records.
    fn recount(&mut self) {
        self.points_done = self.parts_done.values().map(|p| p.rows).sum();
        self.status_counts.clear();
        for part in self.parts_done.values() {
            for (status, n) in &part.status {
                *self.status_counts.entry(status.clone()).or_default() += n;
            }
        }
    }

    /// Whether every part is complete.
    pub fn complete(&self) -> bool {
        self.parts_done.len() as u64 == self.parts
    }
}

/// Seconds since the Unix epoch.
pub fn now_unix() -> u64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
}

/// A Unix time as this machine's local time, e.g. `2026-12-16 19:30:02 CET` (the TZ
/// environment variable and /etc/localtime decide the zone, as for `date`).
pub fn local_time(unix: u64) -> String {
    let t = unix as libc::time_t;
    // SAFETY: localtime_r and strftime write only into the buffers given; tm is plain data.
    unsafe {
        let mut tm: libc::tm = std::mem::zeroed();
        if libc::localtime_r(&t, &mut tm).is_null() {
            return format!("{unix} s after the Unix epoch");
        }
        let mut buf = [0u8; 64];
        let n = libc::strftime(buf.as_mut_ptr().cast(), buf.len(), c"%Y-%m-%d %H:%M:%S %Z".as_ptr(), &tm);
        String::from_utf8_lossy(&buf[..n]).into_owned()
    }
}

/// This machine's host name.
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into())
}

#[cfg(test)]
mod tests {
    use super::local_time;

    #[test]
    fn local_time_is_a_calendar_time() {
        // 2026-12-16 19:26:21 UTC; whatever the zone, the year and the clock's shape show
        let text = local_time(1_797_449_181);
        assert!(text.starts_with("2026-12-1"), "{text}");
        assert_eq!(text.as_bytes()[13], b':', "{text}");
        assert!(!text.contains("1797449181"), "{text}");
    }
}
