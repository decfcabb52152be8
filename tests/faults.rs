//! Faults and misuse: a full disk, a read-only output folder, a missing study file, two runs
//! into one folder, a grid too large to start without asking. Each gives a clear error and
//! leaves earlier results intact.
//!
//! The disk tests mount small tmpfs file systems and so need root: they are `#[ignore]`d, so
//! that `cargo test` reports them as ignored rather than passing them unrun, and CI (as root)
//! runs them with `cargo test --release --test faults -- --ignored`.

mod common;

use common::*;
use std::path::Path;
use std::process::Command;

const SMALL: &str = r#"
name = "small"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
[axes]
c_copt = { linspace = [0.5, 2.0, 20] }
"#;

/// About 6 MB of results: more than the 2 MB disk below.
const BIG: &str = r#"
name = "big"
model = "quarter_car"
[fixed]
m_s = 1000.0
k = 70000.0
[axes]
mn_ms = { linspace = [0.05, 0.2, 20] }
p_k = { linspace = [4.0, 12.0, 20] }
c_copt = { linspace = [0.3, 3.0, 100] }
b = { linspace = [0.0, 100.0, 20] }
[road]
B = 1e-6
u = 25.0
band = "full"
[output]
columns = ["c_opt", "rms_body_acc", "rms_tyre_load", "rms_travel"]
"#;

/// A tmpfs of `size` at a fresh folder, unmounted on drop.
struct Mount(tempfile::TempDir);

impl Mount {
    fn new(size: &str) -> Mount {
        let dir = tempfile::tempdir().unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .status()
            .unwrap()
            .success();
        assert!(ok, "cannot mount a tmpfs: these tests need root");
        Mount(dir)
    }

    fn path(&self) -> &Path {
        self.0.path()
    }

    fn remount(&self, options: &str) {
        assert!(
            Command::new("mount")
                .args(["-o", &format!("remount,{options}")])
                .arg(self.path())
                .status()
                .unwrap()
                .success()
        );
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.0.path()).status();
    }
}

fn run(dir: &Path, study: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    ridestudy(dir).args(["run", study, "-q", "--out"]).arg(out).args(extra).output().unwrap()
}

#[test]
#[ignore = "mounts a tmpfs, so needs root: cargo test --release --test faults -- --ignored"]
fn full_disk_fails_clearly_and_keeps_earlier_results() {
    let disk = Mount::new("2m");
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "small.toml", SMALL);
    write_study(tmp.path(), "big.toml", BIG);
    assert!(run(tmp.path(), "small.toml", disk.path(), &[]).status.success());
    let before = read_table(&disk.path().join("small/results"));
    let out = run(tmp.path(), "big.toml", disk.path(), &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("No space left on device") && err.contains("big"), "{err}");
    // the first error, the part that could not be written, not the manifest's update after it
    assert!(!err.contains("manifest.json"), "{err}");
    assert_tables_identical(&before, &read_table(&disk.path().join("small/results")));
    // no half-written file at a final name
    for entry in std::fs::read_dir(disk.path().join("big/results")).unwrap().flatten() {
        ridestudy::sink::read_points(&entry.path()).unwrap();
    }
}

#[test]
#[ignore = "mounts a tmpfs, so needs root: cargo test --release --test faults -- --ignored"]
fn read_only_folder_fails_clearly_and_keeps_earlier_results() {
    let disk = Mount::new("8m");
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "small.toml", SMALL);
    assert!(run(tmp.path(), "small.toml", disk.path(), &[]).status.success());
    let before = read_table(&disk.path().join("small/results"));
    disk.remount("ro");
    let out = run(tmp.path(), "small.toml", disk.path(), &["--force"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("Read-only file system"), "{err}");
    assert_tables_identical(&before, &read_table(&disk.path().join("small/results")));
    disk.remount("rw");
}

#[test]
fn missing_study_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = ridestudy(tmp.path()).args(["run", "nowhere.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no study file or folder at nowhere.toml"));
    let out = ridestudy(tmp.path()).args(["check", "nowhere.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read study file nowhere.toml"));
}

/// A second run into the folder of a running one is refused, naming the holder (here the
/// test itself holds the run lock, as a running `ridestudy run` would).
#[test]
fn second_run_into_the_same_folder_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "small.toml", SMALL);
    let dir = ridestudy::sink::OutputDir::new(&tmp.path().join("outputs"), "small");
    dir.create().unwrap();
    let held = ridestudy::sink::RunLock::acquire(&dir, ridestudy::points::Shard::ALL, false).unwrap();
    let second = ridestudy(tmp.path()).args(["run", "small.toml", "-q"]).output().unwrap();
    assert_eq!(second.status.code(), Some(1));
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(
        err.contains("another run is already writing shard 0/1")
            && err.contains(&format!("pid {}", std::process::id())),
        "{err}"
    );
    drop(held);
    assert!(ridestudy(tmp.path()).args(["run", "small.toml", "-q"]).status().unwrap().success());
}

/// Above 10⁹ points a run asks for --yes, with the count and the estimated time and size.
#[test]
fn huge_grid_needs_yes() {
    let tmp = tempfile::tempdir().unwrap();
    let text = SMALL.replace("name = \"small\"", "name = \"huge\"").replace(
        "c_copt = { linspace = [0.5, 2.0, 20] }",
        "c_copt = { linspace = [0.5, 2.0, 1001] }\nb = { linspace = [0.0, 100.0, 1001] }\nk = { linspace = [5e4, 9e4, 1001] }",
    );
    write_study(tmp.path(), "huge.toml", &text.replace("k = 70000.0\n", ""));
    let out = ridestudy(tmp.path()).args(["run", "huge.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1003003001 points") && err.contains("GB of Parquet") && err.contains("--yes"), "{err}");
    assert!(!tmp.path().join("outputs/huge/results").exists());
}

/// Fills the file system of `dir` but for about `free` bytes; returns the filler file.
fn fill(dir: &Path, free: u64) -> std::path::PathBuf {
    use std::io::Write;
    let path = dir.join("filler");
    let mut file = std::fs::File::create(&path).unwrap();
    for block in [1 << 20, 4096] {
        let bytes = vec![0u8; block];
        while file.write_all(&bytes).is_ok() {}
    }
    let _ = file.flush();
    let len = file.metadata().unwrap().len();
    file.set_len(len.saturating_sub(free)).unwrap();
    path
}

fn mark_steps_due(manifest: &Path) {
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(manifest).unwrap()).unwrap();
    for step in m["steps"].as_object_mut().unwrap().values_mut() {
        step["done"] = false.into();
    }
    std::fs::write(manifest, serde_json::to_string(&m).unwrap()).unwrap();
}

/// A full disk during the pareto pass (a plain rerun with 40 kB left, less than a part) and
/// during the index computation (`analyze` on a full disk): the step fails naming the file
/// it could not write, leaves no temporary file, status says the step is due (exit 1), and
/// once space is freed a plain rerun completes the dataset as the uninterrupted run wrote it.
#[test]
#[ignore = "mounts a tmpfs, so needs root: cargo test --release --test faults -- --ignored"]
fn full_disk_during_the_steps_is_reported_and_finished_later() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, study, free, command) in [("front", PARETO, 40_000, "run"), ("sob", SOBOL, 0, "analyze")] {
        let disk = Mount::new("32m");
        let file = format!("{name}.toml");
        write_study(tmp.path(), &file, study);
        assert!(run(tmp.path(), &file, &tmp.path().join("ref"), &[]).status.success());
        let table = read_table(&tmp.path().join(format!("ref/{name}/results")));
        let indices = std::fs::read(tmp.path().join(format!("ref/{name}/sensitivity/indices.parquet"))).ok();
        assert!(run(tmp.path(), &file, disk.path(), &[]).status.success());
        let folder = disk.path().join(name);
        mark_steps_due(&folder.join("manifest.json"));
        let filler = fill(disk.path(), free);
        let out = if command == "run" {
            run(tmp.path(), &file, disk.path(), &[])
        } else {
            ridestudy(tmp.path()).arg("analyze").arg(&folder).output().unwrap()
        };
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains("No space left on device") && err.contains("step failed"), "{name}: {err}");
        assert!(!err.contains("manifest.json") && !err.contains("--resume"), "{name}: {err}");
        let left = std::fs::read_dir(folder.join(".ridestudy/tmp")).unwrap().count();
        assert_eq!(left, 0, "{name}: temporary files left");
        let status = ridestudy(tmp.path()).arg("status").arg(&folder).output().unwrap();
        assert_eq!(status.status.code(), Some(1), "{}", String::from_utf8_lossy(&status.stdout));
        assert!(String::from_utf8_lossy(&status.stdout).contains("not done"));
        std::fs::remove_file(filler).unwrap();
        assert!(run(tmp.path(), &file, disk.path(), &[]).status.success());
        let status = ridestudy(tmp.path()).arg("status").arg(&folder).arg("--verify").output().unwrap();
        assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stdout));
        assert_tables_identical(&table, &read_table(&folder.join("results")));
        assert_eq!(indices, std::fs::read(folder.join("sensitivity/indices.parquet")).ok(), "{name}");
    }
}
