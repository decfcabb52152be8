//! The layout of a study's output folder (conventions, "Output"):
//!
//! ```text
//! <out>/<name>/
//!   results/        part-NNNNN.parquet, nothing else
//!   frf/            the frequency-response table, same rule
//!   plots/          PNG and SVG
//!   manifest.json   study hash, version, point count, parts and shards done, status counts
//!   report.html     the page of the results, built from the files above (`crate::report`)
//!   rejected/       files `run --resume` moved out of the tables (foreign, stray, damaged)
//!   .ridestudy/     locks and files being written (hidden from every reader)
//! ```
//!
//! The internal folders are never followed through a symbolic link: a link in place of one
//! is refused, so that no cleanup can reach outside the output folder.

use super::SinkError;
use std::path::{Path, PathBuf};

/// A study's output folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputDir {
    root: PathBuf,
}

impl OutputDir {
    /// The folder of study `name` under `base` (`outputs/` by default). `name` must be a
    /// valid study name (checked when the study was validated), so the folder is always a
    /// direct child of `base`.
    ///
    /// # Panics
    /// If `name` is not a valid study name.
    pub fn new(base: &Path, name: &str) -> Self {
        assert!(crate::study::is_valid_name(name), "invalid study name {name:?}");
        Self { root: base.join(name) }
    }

    /// An existing output folder, as given to `status` and `plot`.
    pub fn existing(root: &Path) -> Self {
        Self { root: root.to_path_buf() }
    }

    /// The folder itself.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `results/`.
    pub fn results(&self) -> PathBuf {
        self.root.join("results")
    }

    /// `frf/`.
    pub fn frf(&self) -> PathBuf {
        self.root.join("frf")
    }

    /// `history/`.
    pub fn history(&self) -> PathBuf {
        self.root.join("history")
    }

    /// The folder of a second table (`frf/` or `history/`).
    pub fn second(&self, table: crate::table::SecondTable) -> PathBuf {
        self.root.join(table.dir)
    }

    /// `plots/`.
    pub fn plots(&self) -> PathBuf {
        self.root.join("plots")
    }

    /// `sensitivity/`, the Sobol' indices of a `[sensitivity]` study.
    pub fn sensitivity(&self) -> PathBuf {
        self.root.join("sensitivity")
    }

    /// `manifest.json`.
    pub fn manifest(&self) -> PathBuf {
        self.root.join("manifest.json")
    }

    /// `report.html`, the page of the study's results (`crate::report`).
    pub fn report(&self) -> PathBuf {
        self.root.join("report.html")
    }

    /// `.ridestudy/`, for locks and temporary files.
    pub fn private(&self) -> PathBuf {
        self.root.join(".ridestudy")
    }

    /// `rejected/`, where a repairing run moves the files that do not belong to the dataset.
    pub fn rejected(&self) -> PathBuf {
        self.root.join("rejected")
    }

    /// A temporary file of this process for `stem`, in `.ridestudy/tmp/`: the name carries
    /// the host and the process id, so that a later run can tell a dead run's leftovers from
    /// the files of a live one.
    pub fn temporary(&self, stem: &str) -> PathBuf {
        self.private().join("tmp").join(format!("{stem}.{}.{}.tmp", host_tag(), std::process::id()))
    }

    /// Final name of part j in a table folder.
    pub fn part_file(table: &Path, j: u64) -> PathBuf {
        table.join(format!("part-{j:05}.parquet"))
    }

    /// Creates the folders, refusing any internal one that is a symbolic link.
    pub fn create(&self) -> Result<(), SinkError> {
        self.refuse_links()?;
        for dir in [self.results(), self.private().join("tmp")] {
            std::fs::create_dir_all(&dir).map_err(SinkError::io("cannot create", &dir))?;
        }
        self.refuse_links()
    }

    /// An error when one of the folders ridestudy writes into or cleans is a symbolic link.
    pub fn refuse_links(&self) -> Result<(), SinkError> {
        let internal = [
            self.private(),
            self.private().join("tmp"),
            self.results(),
            self.frf(),
            self.history(),
            self.plots(),
            self.sensitivity(),
            self.rejected(),
        ];
        for dir in internal {
            if std::fs::symlink_metadata(&dir).is_ok_and(|m| m.file_type().is_symlink()) {
                return Err(SinkError::Damaged(format!(
                    "{} is a symbolic link: ridestudy writes and cleans up its own folders only, and never follows a link there; remove the link (move what it points to elsewhere) and run again",
                    dir.display()
                )));
            }
        }
        Ok(())
    }

    /// Removes the temporary files left by runs that died: those of this host whose process
    /// is gone, and those of any host for the parts in `mine` (which no other live run
    /// writes, the shard lock being held).
    pub fn remove_leftovers(&self, mine: impl Fn(u64) -> bool) {
        let tmp = self.private().join("tmp");
        let Ok(entries) = std::fs::read_dir(&tmp) else { return };
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let Some(stem) = name.strip_suffix(".tmp") else { continue };
            let mut fields = stem.rsplitn(3, '.');
            let (pid, host, what) = (fields.next(), fields.next(), fields.next().unwrap_or(""));
            let dead = host == Some(host_tag().as_str())
                && pid.and_then(|p| p.parse::<i32>().ok()).is_some_and(|p| !process_alive(p));
            let part = what.split("-part-").nth(1).and_then(|n| n.parse::<u64>().ok());
            if dead || part.is_some_and(&mine) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }

    /// Moves `path` (a file in one of the tables) to `rejected/`, as `<table>-<name>`, with a
    /// numbered suffix when that name is taken; returns the new path.
    pub fn reject(&self, path: &Path) -> Result<PathBuf, SinkError> {
        let folder = self.rejected();
        std::fs::create_dir_all(&folder).map_err(SinkError::io("cannot create", &folder))?;
        let table = path.parent().and_then(|p| p.file_name()).map(|n| n.to_string_lossy()).unwrap_or_default();
        let name = path.file_name().map(|n| n.to_string_lossy()).unwrap_or_default();
        let mut dest = folder.join(format!("{table}-{name}"));
        let mut n = 1;
        while dest.exists() {
            dest = folder.join(format!("{table}-{name}.{n}"));
            n += 1;
        }
        std::fs::rename(path, &dest).map_err(SinkError::io("cannot move aside", path))?;
        Ok(dest)
    }

    /// Removes everything a previous run wrote (parts, frequency responses, plots, the
    /// report, the manifest) and nothing else, for `--force`.
    pub fn clear(&self) -> Result<(), SinkError> {
        for table in [self.results(), self.frf(), self.history(), self.plots(), self.sensitivity()] {
            let Ok(entries) = std::fs::read_dir(&table) else { continue };
            for entry in entries.flatten() {
                let name = entry.file_name();
                let name = name.to_string_lossy();
                let ours = (name.starts_with("part-") && name.ends_with(".parquet"))
                    || name == "indices.parquet"
                    || name.ends_with(".png")
                    || name.ends_with(".svg");
                if ours {
                    std::fs::remove_file(entry.path()).map_err(SinkError::io("cannot remove", entry.path()))?;
                }
            }
        }
        for file in [self.report(), self.manifest()] {
            match std::fs::remove_file(&file) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(SinkError::io("cannot remove", &file)(e));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Part numbers present at their final name in a table folder.
    pub fn parts_present(table: &Path) -> Vec<u64> {
        let mut found: Vec<u64> = std::fs::read_dir(table)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                name.strip_prefix("part-")?.strip_suffix(".parquet")?.parse().ok()
            })
            .collect();
        found.sort_unstable();
        found
    }
}

/// The host name as it appears in temporary file names (no dots, which separate the fields).
fn host_tag() -> String {
    super::host_name().replace(['.', '/'], "_")
}

/// Whether a process of this host is alive (signal 0 reaches it, or it is not ours to signal).
fn process_alive(pid: i32) -> bool {
    // SAFETY: kill with signal 0 checks for the process and sends nothing.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, fsynced, then renamed.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SinkError> {
    use std::io::Write;
    let tmp =
        path.with_file_name(format!(".{}.tmp", path.file_name().map(|n| n.to_string_lossy()).unwrap_or_default()));
    let mut file = std::fs::File::create(&tmp).map_err(SinkError::io("cannot create", &tmp))?;
    file.write_all(bytes).and_then(|_| file.sync_all()).map_err(SinkError::io("cannot write", &tmp))?;
    std::fs::rename(&tmp, path).map_err(SinkError::io("cannot rename into place", path))?;
    sync_dir(path.parent().unwrap_or(Path::new(".")));
    Ok(())
}

/// Best-effort fsync of a directory, so that a rename survives a power loss.
pub(crate) fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}
