//! The layout of a study's output folder (conventions, "Output"):
//!
//! ```text
//! <out>/<name>/
//!   results/        part-NNNNN.parquet, nothing else
//!   frf/            the frequency-response table, same rule
//!   plots/          PNG and SVG
//!   manifest.json   study hash, version, point count, parts and shards done, status counts
//!   .ridestudy/     locks and files being written (hidden from every reader)
//! ```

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

    /// `.ridestudy/`, for locks and temporary files.
    pub fn private(&self) -> PathBuf {
        self.root.join(".ridestudy")
    }

    /// Final name of part j in a table folder.
    pub fn part_file(table: &Path, j: u64) -> PathBuf {
        table.join(format!("part-{j:05}.parquet"))
    }

    /// Creates the folders.
    pub fn create(&self) -> Result<(), SinkError> {
        for dir in [self.results(), self.private().join("tmp")] {
            std::fs::create_dir_all(&dir).map_err(SinkError::io("cannot create", &dir))?;
        }
        Ok(())
    }

    /// Removes everything a previous run wrote (parts, frequency responses, plots, the
    /// manifest) and nothing else, for `--force`.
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
        match std::fs::remove_file(self.manifest()) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(SinkError::io("cannot remove", self.manifest())(e))
            }
            _ => Ok(()),
        }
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
