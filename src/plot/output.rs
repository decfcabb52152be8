//! Writing a plot file: it is written under a temporary name in the output folder's
//! `.ridestudy/tmp/` (`plot-<pid>-<file name>`), checked whole, synced to disk, and only
//! then renamed to its final name in `plots/`. A crash, a full disk or a drawing error
//! never leaves a partial file under a plot's name: a failed plot removes its temporary
//! file, and [`remove_leftovers`] removes those of a process that died before it could.
//! Neither `.ridestudy` nor its `tmp` is ever followed through a symbolic link.

use super::PlotError;
use crate::sink::OutputDir;
use std::fs::{File, OpenOptions};
use std::io::{ErrorKind, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// The start of every temporary plot file's name.
const PREFIX: &str = "plot-";

/// The last 12 bytes of every PNG file: the empty IEND chunk and its CRC.
const PNG_END: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];

/// Where plots go: `plots/`, and the folder their temporary files are written in.
pub(crate) struct Folder {
    plots: PathBuf,
    tmp: PathBuf,
}

impl Folder {
    /// `plots/` and `.ridestudy/tmp/` of `dir`, created.
    pub(crate) fn of(dir: &OutputDir) -> Result<Self, PlotError> {
        let plots = dir.plots();
        std::fs::create_dir_all(&plots).map_err(|source| PlotError::Io { path: plots.clone(), source })?;
        let tmp = private_tmp(dir, true)?.expect("created");
        Ok(Self { plots, tmp })
    }

    /// The file `name` of `plots/`, to be written.
    pub(crate) fn target(&self, name: &str) -> Result<Target, PlotError> {
        let target = Target {
            tmp: self.tmp.join(format!("{PREFIX}{}-{name}", std::process::id())),
            path: self.plots.join(name),
            placed: false,
        };
        // a leftover of an earlier draw by a process of the same id; never written through
        match std::fs::remove_file(&target.tmp) {
            Err(e) if e.kind() != ErrorKind::NotFound => Err(target.error("cannot remove an old temporary file of")(e)),
            _ => Ok(target),
        }
    }
}

/// One plot file being written: its temporary file is removed unless it was placed.
pub(crate) struct Target {
    tmp: PathBuf,
    path: PathBuf,
    placed: bool,
}

impl Target {
    /// The final name.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Creates the temporary file, empty and new (a symbolic link in its place is refused),
    /// for a writer that takes a path; returns its path.
    pub(crate) fn create(&self) -> Result<&Path, PlotError> {
        self.create_file()?;
        Ok(&self.tmp)
    }

    fn create_file(&self) -> Result<File, PlotError> {
        OpenOptions::new().read(true).write(true).create_new(true).open(&self.tmp).map_err(self.error("cannot create"))
    }

    /// Writes `bytes` as the file's content.
    pub(crate) fn write(&self, bytes: &[u8]) -> Result<(), PlotError> {
        let mut file = self.create_file()?;
        file.write_all(bytes).map_err(self.error("cannot write"))?;
        self.sync(&file)
    }

    /// Checks that the temporary file a writer wrote ends as a PNG file does (the writer
    /// may lose its last buffer without a word), and syncs it.
    pub(crate) fn check_png(&self) -> Result<(), PlotError> {
        let mut file = File::open(&self.tmp).map_err(self.error("cannot open"))?;
        let mut end = [0u8; PNG_END.len()];
        let read = file.seek(SeekFrom::End(-(PNG_END.len() as i64))).and_then(|_| file.read_exact(&mut end));
        if read.is_err() || end != PNG_END {
            let message = "the PNG encoder stopped before the end of the image (is the disk full?)".to_string();
            return Err(PlotError::Draw { path: self.path.clone(), message });
        }
        self.sync(&file)
    }

    fn sync(&self, file: &File) -> Result<(), PlotError> {
        file.sync_all().map_err(self.error("cannot write"))
    }

    /// Renames the written file to its final name; returns that name.
    pub(crate) fn place(mut self) -> Result<PathBuf, PlotError> {
        std::fs::rename(&self.tmp, &self.path).map_err(self.error("cannot rename into place"))?;
        self.placed = true;
        if let Some(dir) = self.path.parent()
            && let Ok(dir) = File::open(dir)
        {
            let _ = dir.sync_all(); // best effort: the rename survives a power loss
        }
        Ok(std::mem::take(&mut self.path))
    }
}

impl Drop for Target {
    fn drop(&mut self) {
        if !self.placed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Removes the temporary plot files (`plot-<pid>-<name>.png` or `.svg`) that a process
/// no longer running left in `.ridestudy/tmp/` of `dir`, and nothing else.
pub(crate) fn remove_leftovers(dir: &OutputDir) -> Result<(), PlotError> {
    let Some(tmp) = private_tmp(dir, false)? else { return Ok(()) };
    let Ok(entries) = std::fs::read_dir(&tmp) else { return Ok(()) };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(leftover_pid) else { continue };
        if !running(pid) && entry.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
    Ok(())
}

/// The process id in the name of a temporary plot file.
fn leftover_pid(name: &str) -> Option<u32> {
    let (pid, file) = name.strip_prefix(PREFIX)?.split_once('-')?;
    let plot = file.len() > 4 && (file.ends_with(".png") || file.ends_with(".svg"));
    let digits = !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit());
    if plot && digits { pid.parse().ok() } else { None }
}

/// Whether process `pid` is running on this host (an id no process can have is not).
fn running(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let Ok(id) = libc::pid_t::try_from(pid) else { return false };
    if id <= 0 {
        return false;
    }
    // SAFETY: signal 0 sends nothing; it only asks whether the process exists.
    let found = unsafe { libc::kill(id, 0) } == 0;
    found || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// `.ridestudy/tmp/` of `dir` if it exists (created first when `create`); an error when
/// it or `.ridestudy` is a symbolic link or not a folder.
fn private_tmp(dir: &OutputDir, create: bool) -> Result<Option<PathBuf>, PlotError> {
    let private = dir.private();
    let tmp = private.join("tmp");
    for folder in [&private, &tmp] {
        if !real_folder(folder, create)? {
            return Ok(None);
        }
    }
    Ok(Some(tmp))
}

/// Whether `path` is a folder (created when missing and `create`), refusing anything else.
fn real_folder(path: &Path, create: bool) -> Result<bool, PlotError> {
    let meta = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == ErrorKind::NotFound && !create => return Ok(false),
        Err(e) if e.kind() == ErrorKind::NotFound => match std::fs::create_dir(path) {
            Ok(()) => return Ok(true),
            Err(e) if e.kind() == ErrorKind::AlreadyExists => std::fs::symlink_metadata(path),
            Err(e) => Err(e),
        },
        meta => meta,
    }
    .map_err(|source| PlotError::Io { path: path.to_path_buf(), source })?;
    if meta.file_type().is_symlink() || !meta.is_dir() {
        return Err(PlotError::NotAFolder { path: path.to_path_buf() });
    }
    Ok(true)
}

impl Target {
    fn error(&self, action: &'static str) -> impl FnOnce(std::io::Error) -> PlotError {
        let (path, tmp) = (self.path.clone(), self.tmp.clone());
        move |source| PlotError::Write { action, path, tmp, source }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder() -> (tempfile::TempDir, OutputDir, Folder) {
        let root = tempfile::tempdir().unwrap();
        let dir = OutputDir::existing(root.path());
        let folder = Folder::of(&dir).unwrap();
        (root, dir, folder)
    }

    fn names(path: &Path) -> Vec<String> {
        let mut names: Vec<String> =
            std::fs::read_dir(path).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    }

    #[test]
    fn a_file_appears_under_its_name_only_when_placed() {
        let (_root, dir, folder) = folder();
        let target = folder.target("fig.svg").unwrap();
        target.write(b"<svg/>").unwrap();
        assert!(names(&dir.plots()).is_empty(), "nothing under the final name before the rename");
        assert_eq!(names(&dir.private().join("tmp")), [format!("plot-{}-fig.svg", std::process::id())]);
        let path = target.place().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"<svg/>");
        assert!(names(&dir.private().join("tmp")).is_empty());
    }

    #[test]
    fn a_failed_file_leaves_nothing() {
        let (_root, dir, folder) = folder();
        // a writer that stopped short: the PNG's end is missing
        let target = folder.target("fig.png").unwrap();
        std::fs::write(target.create().unwrap(), b"\x89PNG\r\n\x1a\n cut short").unwrap();
        let e = target.check_png().unwrap_err().to_string();
        assert!(e.contains("fig.png") && e.contains("stopped before the end"), "{e}");
        drop(target);
        // a rename that fails: a folder under the final name
        std::fs::create_dir(dir.plots().join("fig.svg")).unwrap();
        let target = folder.target("fig.svg").unwrap();
        target.write(b"<svg/>").unwrap();
        let e = target.place().unwrap_err().to_string();
        assert!(e.contains("cannot rename into place") && e.contains("fig.svg"), "{e}");
        assert!(names(&dir.private().join("tmp")).is_empty(), "the temporary files are removed");
        assert_eq!(names(&dir.plots()), ["fig.svg"]);
        assert!(dir.plots().join("fig.svg").is_dir());
    }

    #[test]
    fn leftovers_of_dead_processes_go_and_nothing_else() {
        let (_root, dir, _folder) = folder();
        let tmp = dir.private().join("tmp");
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let me = std::process::id();
        let kept = [
            format!("plot-{me}-fig.png"),
            format!("plot-{dead}-notes.txt"),
            "plot-x-fig.png".to_string(),
            format!("results-part-00001.{dead}.tmp"),
        ];
        for name in kept.iter().chain(&[format!("plot-{dead}-fig.png"), format!("plot-{dead}-heatmap-dlc-k-1.svg")]) {
            std::fs::write(tmp.join(name), b"x").unwrap();
        }
        remove_leftovers(&dir).unwrap();
        let mut kept = kept.to_vec();
        kept.sort();
        assert_eq!(names(&tmp), kept);
        assert_eq!(leftover_pid("plot-0-a.png"), Some(0));
        assert!(!running(0) && !running(u32::MAX));
    }

    #[test]
    fn a_linked_temporary_folder_is_refused() {
        let root = tempfile::tempdir().unwrap();
        let elsewhere = tempfile::tempdir().unwrap();
        let dir = OutputDir::existing(root.path());
        std::fs::create_dir(dir.private()).unwrap();
        std::os::unix::fs::symlink(elsewhere.path(), dir.private().join("tmp")).unwrap();
        let e = Folder::of(&dir).err().expect("refused").to_string();
        assert!(e.contains(".ridestudy/tmp") && e.contains("symbolic link"), "{e}");
        assert!(remove_leftovers(&dir).is_err());
        assert!(names(elsewhere.path()).is_empty());
    }
}
