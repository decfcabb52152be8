//! `ridestudy status`: is a dataset complete? The part files are read back (their `point`
//! columns) and every point is accounted for: present once, missing, or duplicated; the
//! manifest's shard records say which shards are done, running or died.

use crate::points::{Parts, Shard};
use crate::sink::{Manifest, OutputDir, RunLock, SinkError, read_points};
use std::fmt::Write;
use std::path::Path;

/// The state of a dataset.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DatasetStatus {
    /// Study name.
    pub study: String,
    /// Points in the study.
    pub points: u64,
    /// Distinct points present.
    pub present: u64,
    /// Points present more than once.
    pub duplicated: u64,
    /// Points outside the study's range.
    pub stray: u64,
    /// Parts not at their final name.
    pub missing_parts: Vec<u64>,
    /// Shards by state: (shard, state) where state is done, running, failed, interrupted or died.
    pub shards: Vec<(String, String)>,
    /// Rows per status.
    pub status_counts: Vec<(String, u64)>,
}

impl DatasetStatus {
    /// Every point present exactly once.
    pub fn complete(&self) -> bool {
        self.present == self.points && self.duplicated == 0 && self.stray == 0
    }

    /// A report for the terminal.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let state = if self.complete() { "complete" } else { "INCOMPLETE" };
        let _ = writeln!(out, "{}: {state}: {} of {} points present", self.study, self.present, self.points);
        if self.duplicated > 0 || self.stray > 0 {
            let _ = writeln!(out, "  {} duplicated points, {} points outside the grid", self.duplicated, self.stray);
        }
        if !self.missing_parts.is_empty() {
            let shown: Vec<String> = self.missing_parts.iter().take(20).map(|j| j.to_string()).collect();
            let more = if self.missing_parts.len() > 20 {
                format!(" … ({} in all)", self.missing_parts.len())
            } else {
                String::new()
            };
            let _ = writeln!(out, "  missing parts: {}{more}", shown.join(", "));
        }
        for (shard, state) in &self.shards {
            let _ = writeln!(out, "  shard {shard}: {state}");
        }
        let counts: Vec<String> = self.status_counts.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        if !counts.is_empty() {
            let _ = writeln!(out, "  status  {}", counts.join(", "));
        }
        out
    }
}

/// Reads the state of the dataset in `root` (a study's output folder).
pub fn dataset_status(root: &Path) -> Result<DatasetStatus, SinkError> {
    let dir = OutputDir::existing(root);
    let manifest = Manifest::read(&dir)?.ok_or_else(|| {
        SinkError::Manifest(format!(
            "{} has no manifest.json: it is not a ridestudy output folder (or nothing ran yet)",
            root.display()
        ))
    })?;
    let parts = Parts::with_size(manifest.points, manifest.part_size);
    let mut seen = vec![0u64; manifest.points.div_ceil(64) as usize];
    let mut status =
        DatasetStatus { study: manifest.study.clone(), points: manifest.points, ..DatasetStatus::default() };
    let present = OutputDir::parts_present(&dir.results());
    for &j in &present {
        for p in read_points(&OutputDir::part_file(&dir.results(), j))? {
            if p >= manifest.points {
                status.stray += 1;
                continue;
            }
            let (word, bit) = ((p / 64) as usize, p % 64);
            if seen[word] & (1 << bit) != 0 {
                status.duplicated += 1;
            } else {
                seen[word] |= 1 << bit;
                status.present += 1;
            }
        }
    }
    status.missing_parts = (0..parts.count()).filter(|j| present.binary_search(j).is_err()).collect();
    for (name, record) in &manifest.shards {
        let mut state = record.state.clone();
        if state == "running"
            && let Ok(shard) = name.parse::<Shard>()
            && !RunLock::held(&dir, shard)
        {
            state = format!(
                "died (pid {} on {} stopped without finishing; run it again with --resume)",
                record.pid, record.host
            );
        }
        if state == "interrupted" {
            state = "interrupted (stopped by a signal; run it again with --resume)".into();
        }
        status.shards.push((name.clone(), state));
    }
    status.status_counts = manifest.status_counts.into_iter().collect();
    Ok(status)
}
