//! `ridestudy status`: is a dataset complete, and is it what its manifest says? The manifest
//! is the authority: a dataset is complete when every part is recorded, every recorded file
//! passes the check ([`crate::sink::verify`]: quick by default, the content hash of every
//! byte with `--verify`), no other file is in its tables, and every step that needs all rows
//! is done. Memory and time grow with the parts recorded, not with the study's points.

use crate::points::Shard;
use crate::sink::verify::{self, Depth, Report};
use crate::sink::{Manifest, OutputDir, RunLock, SinkError};
use std::fmt::Write;
use std::path::Path;

/// The state of a dataset.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DatasetStatus {
    /// Study name.
    pub study: String,
    /// Points in the study.
    pub points: u64,
    /// Points in the recorded parts.
    pub present: u64,
    /// Parts in the study.
    pub parts: u64,
    /// What the check of the files found.
    pub report: Report,
    /// The steps not done yet.
    pub steps_due: Vec<String>,
    /// Shards by state: (shard, state) where state is done, running, failed, interrupted or died.
    pub shards: Vec<(String, String)>,
    /// Rows per status.
    pub status_counts: Vec<(String, u64)>,
    /// How deep the files were checked.
    pub verified: bool,
}

impl DatasetStatus {
    /// Every part present, sound, and every step done.
    pub fn complete(&self) -> bool {
        self.report.missing_parts == 0 && self.report.sound() && self.steps_due.is_empty()
    }

    /// A report for the terminal.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let state = if self.complete() { "complete" } else { "INCOMPLETE" };
        let how = if self.verified { "every byte verified" } else { "sizes and footers checked" };
        let _ = writeln!(out, "{}: {state}: {} of {} points present ({how})", self.study, self.present, self.points);
        if !self.report.sound() {
            let _ = writeln!(out, "  files the manifest does not vouch for (never read into a result):");
            out.push_str(&self.report.render_problems("    "));
            let _ = writeln!(
                out,
                "  repair: `ridestudy run STUDY --resume` moves them to rejected/ and computes their parts again"
            );
        }
        if self.report.missing_parts > 0 {
            let shown: Vec<String> = self.report.first_missing.iter().map(u64::to_string).collect();
            let more = if self.report.missing_parts > shown.len() as u64 {
                format!(" … ({} of {} parts)", self.report.missing_parts, self.parts)
            } else {
                String::new()
            };
            let _ = writeln!(out, "  missing parts: {}{more}", shown.join(", "));
        }
        for step in &self.steps_due {
            let _ = writeln!(
                out,
                "  step {step}: not done (a run cut short before it finished): run the study again, or `ridestudy analyze DIR`"
            );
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

/// Reads the state of the dataset in `root` (a study's output folder); `depth` says how
/// deep its files are checked.
pub fn dataset_status(root: &Path, depth: Depth) -> Result<DatasetStatus, SinkError> {
    let dir = OutputDir::existing(root);
    let manifest = Manifest::read(&dir)?.ok_or_else(|| {
        SinkError::Manifest(format!(
            "{} has no manifest.json: it is not a ridestudy output folder (or nothing ran yet)",
            root.display()
        ))
    })?;
    let mut report = verify::check(&dir, &manifest, depth)?;
    // a part a running shard has just renamed is its, not a problem (it records it next)
    report.problems.retain(|p| !verify::in_flight(&dir, &manifest, p));
    let mut status = DatasetStatus {
        study: manifest.study.clone(),
        points: manifest.points,
        present: report.rows,
        parts: manifest.parts,
        steps_due: manifest.steps_due().into_iter().map(String::from).collect(),
        verified: depth == Depth::Full,
        report,
        ..DatasetStatus::default()
    };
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
