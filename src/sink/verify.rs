//! Whether a folder holds the dataset its manifest describes, and nothing else. The manifest
//! is the authority ([`super::Manifest`]): a part belongs to the dataset when it is recorded
//! there and its file is the one recorded. Two depths:
//!
//! - [`Depth::Quick`] (`status`, `run`, `analyze`, `plot`): per recorded file one `stat` and
//!   one read of the Parquet footer (a few kilobytes), which catch a missing, truncated,
//!   rewritten or foreign file (its size, its rows, its study hash, its part number); and a
//!   listing of the table folders, which catches any file the manifest does not list
//!   (`status` of a folder of 64 parts: 11 ms, start-up included).
//! - [`Depth::Full`] (`status --verify`, `run --resume`): the same, and the xxh3 hash of every
//!   byte of every file against the record, which also catches a flipped bit in a data page.
//!   It reads the whole dataset once, at the speed of the disk.

use super::{FileRecord, Manifest, OutputDir, PartRecord, SinkError};
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// How deep a check goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Depth {
    /// Sizes, footers and listings.
    Quick,
    /// And the content hash of every file.
    Full,
}

/// A file that is not what the manifest says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Problem {
    /// A recorded file is not at its name.
    Missing {
        /// The file.
        path: PathBuf,
        /// The part.
        part: u64,
    },
    /// A recorded file that is not the one written: truncated, rewritten, not Parquet, or
    /// another part's copy.
    Damaged {
        /// The file.
        path: PathBuf,
        /// The part.
        part: u64,
        /// What differs.
        why: String,
    },
    /// A file written by another study (its metadata carries another study hash).
    Foreign {
        /// The file.
        path: PathBuf,
        /// The part it stands in for.
        part: u64,
        /// Its study hash.
        hash: String,
    },
    /// A file in a table folder that the manifest does not list.
    Unlisted {
        /// The file.
        path: PathBuf,
        /// Its part number, when its name is a part's; beyond the study's parts it is stray.
        part: Option<u64>,
        /// The study's parts.
        parts: u64,
    },
}

impl Problem {
    /// The file.
    pub fn path(&self) -> &Path {
        match self {
            Problem::Missing { path, .. }
            | Problem::Damaged { path, .. }
            | Problem::Foreign { path, .. }
            | Problem::Unlisted { path, .. } => path,
        }
    }

    /// The part whose record it concerns (a recorded part that must be computed again).
    pub fn recorded_part(&self) -> Option<u64> {
        match self {
            Problem::Missing { part, .. } | Problem::Damaged { part, .. } | Problem::Foreign { part, .. } => {
                Some(*part)
            }
            Problem::Unlisted { .. } => None,
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path().display();
        match self {
            Problem::Missing { .. } => write!(f, "{path}: missing (the manifest records it as complete)"),
            Problem::Damaged { why, .. } => write!(f, "{path}: damaged ({why})"),
            Problem::Foreign { hash, .. } => write!(f, "{path}: another study's file (its study hash is {hash})"),
            Problem::Unlisted { part: Some(j), parts, .. } if j >= parts => {
                write!(f, "{path}: stray (part {j}, but the study has {parts} parts)")
            }
            Problem::Unlisted { .. } => write!(
                f,
                "{path}: not in the manifest (another run's or another study's file, or a part whose run was killed before recording it)"
            ),
        }
    }
}

/// What a check found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Report {
    /// Files that are not what the manifest says.
    pub problems: Vec<Problem>,
    /// Parts the manifest does not record as complete.
    pub missing_parts: u64,
    /// The first of them (at most [`SHOWN`]).
    pub first_missing: Vec<u64>,
    /// Rows in the recorded parts.
    pub rows: u64,
}

/// How many problems or missing parts a report shows.
pub const SHOWN: usize = 20;

impl Report {
    /// Whether every recorded file is as recorded and nothing else is in the tables.
    pub fn sound(&self) -> bool {
        self.problems.is_empty()
    }

    /// The problems, one a line (the first [`SHOWN`]), indented by `indent`.
    pub fn render_problems(&self, indent: &str) -> String {
        let mut out = String::new();
        for p in self.problems.iter().take(SHOWN) {
            out.push_str(&format!("{indent}{p}\n"));
        }
        if self.problems.len() > SHOWN {
            out.push_str(&format!("{indent}… ({} files in all)\n", self.problems.len()));
        }
        out
    }
}

/// Checks the folder against its manifest.
pub fn check(dir: &OutputDir, manifest: &Manifest, depth: Depth) -> Result<Report, SinkError> {
    dir.refuse_links()?;
    let mut report = Report::default();
    let second = (!manifest.second.is_empty()).then(|| dir.root().join(&manifest.second));
    for (&j, record) in &manifest.parts_done {
        report.rows += record.rows;
        let path = OutputDir::part_file(&dir.results(), j);
        let accepted: Vec<&FileRecord> = record.file.iter().chain(&record.previous).collect();
        if let Some(problem) = check_file(&path, j, &accepted, &manifest.study_hash, depth) {
            report.problems.push(problem);
        }
        if let (Some(folder), Some(file)) = (&second, &record.second) {
            let path = OutputDir::part_file(folder, j);
            if let Some(problem) = check_file(&path, j, &[file], &manifest.study_hash, depth) {
                report.problems.push(problem);
            }
        }
    }
    list_unlisted(&dir.results(), manifest, |r| r.file.is_some(), &mut report);
    if let Some(folder) = &second {
        list_unlisted(folder, manifest, |r| r.second.is_some(), &mut report);
    }
    // counted from the records, not by walking every part number (10⁸ parts in a large study)
    let recorded = manifest.parts_done.range(..manifest.parts).count() as u64;
    report.missing_parts = manifest.parts - recorded;
    report.first_missing = (0..manifest.parts).filter(|j| !manifest.parts_done.contains_key(j)).take(SHOWN).collect();
    Ok(report)
}

/// Whether a problem is a part another live run has just renamed and not yet recorded: a
/// part of a shard the manifest lists as running whose lock is held.
pub fn in_flight(dir: &OutputDir, m: &Manifest, problem: &Problem) -> bool {
    let Problem::Unlisted { part: Some(j), .. } = problem else { return false };
    m.shards.iter().any(|(name, record)| {
        record.state == "running"
            && name
                .parse::<crate::points::Shard>()
                .is_ok_and(|shard| *j < m.parts && *j % shard.count == shard.index && super::RunLock::held(dir, shard))
    })
}

/// Checks the dataset for a reader that needs all of it (`analyze`, `plot`): an error that
/// names every problem and the repair when it is incomplete or not sound; the manifest
/// otherwise.
pub fn complete_dataset(dir: &OutputDir) -> Result<Manifest, SinkError> {
    let manifest = Manifest::read(dir)?.ok_or_else(|| {
        SinkError::Manifest(format!(
            "{} has no manifest.json: it is not a ridestudy output folder (or nothing ran yet)",
            dir.root().display()
        ))
    })?;
    let report = check(dir, &manifest, Depth::Quick)?;
    if !report.sound() {
        return Err(SinkError::Damaged(format!(
            "{} holds files its manifest does not vouch for, which are never read into a result:\n{}  repair: `ridestudy run STUDY --resume` moves them to rejected/ and computes their parts again",
            dir.root().display(),
            report.render_problems("  ")
        )));
    }
    if report.missing_parts > 0 {
        return Err(SinkError::Damaged(format!(
            "{} is not complete: {} of {} parts missing (the first: {}); run the missing shards, or `ridestudy run STUDY --resume`",
            dir.root().display(),
            report.missing_parts,
            manifest.parts,
            report.first_missing.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
        )));
    }
    Ok(manifest)
}

/// The recorded parts' results files, in part order.
pub fn part_files(dir: &OutputDir, manifest: &Manifest) -> Vec<(u64, PathBuf)> {
    manifest.parts_done.keys().map(|&j| (j, OutputDir::part_file(&dir.results(), j))).collect()
}

/// The files of `folder` that no record lists (`listed` says whether a record lists its
/// file in this folder). Hidden files (`.name`) are no one's table and are left alone, as
/// the Parquet readers skip them.
fn list_unlisted(folder: &Path, manifest: &Manifest, listed: impl Fn(&PartRecord) -> bool, report: &mut Report) {
    let Ok(entries) = std::fs::read_dir(folder) else { return };
    let mut found: Vec<(PathBuf, Option<u64>)> = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let part = name.strip_prefix("part-").and_then(|n| n.strip_suffix(".parquet")).and_then(|n| n.parse().ok());
        let canonical = part.is_some_and(|j| OutputDir::part_file(folder, j) == entry.path());
        if canonical && part.and_then(|j| manifest.parts_done.get(&j)).is_some_and(&listed) {
            continue;
        }
        found.push((entry.path(), part));
    }
    found.sort();
    let parts = manifest.parts;
    report.problems.extend(found.into_iter().map(|(path, part)| Problem::Unlisted { path, part, parts }));
}

/// What is wrong with the file of part `j` at `path`, if anything: it must match one of the
/// `accepted` records (the current one, or the one before a step's rewrite).
fn check_file(path: &Path, j: u64, accepted: &[&FileRecord], study_hash: &str, depth: Depth) -> Option<Problem> {
    let damaged = |why: String| Some(Problem::Damaged { path: path.to_path_buf(), part: j, why });
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Some(Problem::Missing { path: path.to_path_buf(), part: j });
        }
        Err(e) => return damaged(format!("cannot read it: {e}")),
    };
    if !meta.is_file() {
        return damaged("not a regular file".into());
    }
    // the footer first: a foreign file is named as such whatever its size
    let footer = match Footer::read(path) {
        Ok(footer) => footer,
        Err(why) => return damaged(why),
    };
    if footer.study_hash != study_hash {
        return Some(Problem::Foreign { path: path.to_path_buf(), part: j, hash: footer.study_hash });
    }
    if footer.part != Some(j) {
        let holds = footer.part.map_or("no part number".to_string(), |p| format!("part {p}"));
        return damaged(format!("it holds {holds}: a copy of another file"));
    }
    let Some(expected) = accepted.iter().find(|r| r.bytes == meta.len()) else {
        let want = accepted.iter().map(|r| r.bytes.to_string()).collect::<Vec<_>>().join(" or ");
        return if want.is_empty() {
            damaged("recorded without its size and hash".into())
        } else {
            damaged(format!("{} bytes where {want} were written: truncated or rewritten", meta.len()))
        };
    };
    if footer.rows != expected.rows {
        return damaged(format!("{} rows where {} were written", footer.rows, expected.rows));
    }
    if depth == Depth::Full {
        match hash_file(path) {
            Ok((_, hash)) if accepted.iter().any(|r| r.xxh3 == hash) => {}
            Ok(_) => return damaged("its content differs from what was written (content hash)".into()),
            Err(e) => return damaged(format!("cannot read it: {e}")),
        }
    }
    None
}

/// What a part file's footer says about it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Footer {
    /// Rows.
    pub rows: u64,
    /// `ridestudy.study_hash` (empty when absent).
    pub study_hash: String,
    /// `ridestudy.part`, when present.
    pub part: Option<u64>,
}

impl Footer {
    /// Reads the footer of a Parquet file; the error says why it is not one.
    pub fn read(path: &Path) -> Result<Footer, String> {
        let mut file = std::fs::File::open(path).map_err(|e| format!("cannot open it: {e}"))?;
        let meta =
            polars_parquet::read::read_metadata(&mut file).map_err(|e| format!("not a complete Parquet file: {e}"))?;
        let key =
            |k: &str| meta.key_value_metadata().iter().flatten().find(|kv| kv.key == k).and_then(|kv| kv.value.clone());
        Ok(Footer {
            rows: meta.num_rows as u64,
            study_hash: key("ridestudy.study_hash").unwrap_or_default(),
            part: key("ridestudy.part").and_then(|p| p.parse().ok()),
        })
    }
}

/// The size and the xxh3 hash (hex) of a file's bytes, read in 1 MiB blocks.
pub fn hash_file(path: &Path) -> std::io::Result<(u64, String)> {
    let mut file = std::fs::File::open(path)?;
    let mut hasher = xxhash_rust::xxh3::Xxh3::new();
    let mut buf = vec![0u8; 1 << 20];
    let mut bytes = 0u64;
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.update(&buf[..n]);
        bytes += n as u64;
    }
    Ok((bytes, super::parquet::hex(hasher.digest())))
}

/// The record of a file already written (an adopted part): its size and hash, and `rows`.
pub fn record_of(path: &Path, rows: u64) -> Result<FileRecord, SinkError> {
    let (bytes, xxh3) = hash_file(path).map_err(SinkError::io("cannot read", path))?;
    Ok(FileRecord { rows, bytes, xxh3 })
}
