//! `manifest.json`: the authority on what a study's output folder holds. It records each
//! completed part with its row count, status counts, byte size and content hash (xxh3), the
//! steps that need every row (the `pareto` column, the Sobol' indices) and whether they are
//! done, the shards that ran, and the identity of the study (hash, text, version), so that a
//! resume or a second shard can tell whether the folder is theirs and every reader can tell
//! a part of this dataset from any other file ([`super::verify`]). Every update is
//! read–modify–write under an exclusive lock and lands atomically (write, fsync, rename).

use super::{OutputDir, SinkError, dir::write_atomic};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::File;

/// A file as it was written: its rows, its size and the xxh3 hash of its bytes.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileRecord {
    /// Rows in the file.
    pub rows: u64,
    /// Size in bytes.
    pub bytes: u64,
    /// xxh3 (64 bits) of the file's bytes, in hex.
    pub xxh3: String,
}

/// A completed part.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartRecord {
    /// Rows in the part.
    pub rows: u64,
    /// Rows per status.
    pub status: BTreeMap<String, u64>,
    /// The results file (`results/part-NNNNN.parquet`).
    #[serde(default)]
    pub file: Option<FileRecord>,
    /// The part's file in the second table (`frf/` or `history/`), when it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub second: Option<FileRecord>,
    /// The results file before a step rewrote it in place (the `pareto` pass): either is
    /// this part until the step is done, so that a step cut short anywhere is resumable.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub previous: Option<FileRecord>,
}

/// A step that needs every row: `pareto` (the column of `[output] pareto`) or
/// `sensitivity` (the Sobol' indices).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Whether it is done for the parts as they are.
    pub done: bool,
    /// What it was asked to compute (the settings the study hash leaves out, such as
    /// `[sensitivity] outputs`): a different one makes the step due again.
    pub spec: String,
    /// The file it wrote, when it writes one of its own (`sensitivity/indices.parquet`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<FileRecord>,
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
    /// Worker threads of its evaluation, recorded when it ends (0: not recorded, as by the
    /// versions before it, or a shard that had nothing left to evaluate).
    #[serde(default)]
    pub threads: usize,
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
    /// The folder of the second table (`frf` or `history`), empty when there is none.
    #[serde(default)]
    pub second: String,
    /// The study file's text as the last run read it (what `analyze` and `plot` use).
    #[serde(default)]
    pub study_text: String,
    /// Where that study file was (its relative paths, such as a road profile, resolve there).
    #[serde(default)]
    pub study_file: String,
    /// Completed parts by number.
    pub parts_done: BTreeMap<u64, PartRecord>,
    /// Shards by "I/N".
    pub shards: BTreeMap<String, ShardRecord>,
    /// Points in completed parts.
    pub points_done: u64,
    /// Rows per status over the completed parts.
    pub status_counts: BTreeMap<String, u64>,
    /// The steps that need every row, by name, and whether they are done.
    #[serde(default)]
    pub steps: BTreeMap<String, StepRecord>,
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

    /// The steps not done yet.
    pub fn steps_due(&self) -> Vec<&str> {
        self.steps.iter().filter(|(_, s)| !s.done).map(|(n, _)| n.as_str()).collect()
    }

    /// Marks every step due (the parts changed under them).
    pub fn steps_undone(&mut self) {
        for step in self.steps.values_mut() {
            step.done = false;
        }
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
