//! Crash safety, resume and sharding: whatever happens to a run — killed with SIGKILL at
//! random moments and resumed, split into shards, run on one thread or two — the final table
//! equals the uninterrupted run bit for bit, and no reader ever sees a half-written file.

mod common;

use common::*;
use std::path::Path;
use std::time::Duration;

/// 90 000 points in 44 parts; one to two seconds in the test build.
const STUDY: &str = r#"
name = "crash"
model = "quarter_car"
description = "resume and shard tests"
[fixed]
m_s = 1000.0
k = 70000.0
[axes]
mn_ms = { linspace = [0.05, 0.2, 10] }
p_k = { linspace = [4.0, 12.0, 10] }
c_copt = { linspace = [0.0, 3.0, 30] }
b = { linspace = [0.0, 100.0, 30] }
[road]
B = 1e-6
u = 25.0
band = [0.5, 50.0]
[output]
columns = ["c_opt", "zeta_1", "zeta_2", "f_d1", "peak_body_acc", "f_peak_body_acc", "rms_body_acc", "rms_body_acc_wk", "rms_tyre_load", "rms_travel", "comfort"]
"#;

fn run(dir: &Path, out: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "crash.toml", "--out", out, "-q"];
    args.extend_from_slice(extra);
    let output = ridestudy(dir).args(&args).output().unwrap();
    assert!(output.status.success(), "{args:?}: {}", String::from_utf8_lossy(&output.stderr));
    output
}

fn status_code(dir: &Path, folder: &str) -> i32 {
    ridestudy(dir).args(["status", folder]).output().unwrap().status.code().unwrap()
}

/// A small deterministic generator for the kill moments (xorshift64).
struct Seeded(u64);

impl Seeded {
    fn next(&mut self, lo: u64, hi: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + self.0 % (hi - lo)
    }
}

/// Starts a run (stderr captured) and returns once `results` holds `target` completed parts.
fn run_until_parts(dir: &Path, args: &[&str], results: &Path, target: usize) -> std::process::Child {
    let mut child = ridestudy(dir).args(args).stderr(std::process::Stdio::piped()).spawn().unwrap();
    while parts_done(results) < target {
        assert!(child.try_wait().unwrap().is_none(), "{args:?}: the run ended before {target} parts");
        std::thread::sleep(Duration::from_micros(200));
    }
    child
}

/// Completed parts in a results folder.
fn parts_done(results: &Path) -> usize {
    std::fs::read_dir(results)
        .map_or(0, |d| d.flatten().filter(|e| e.file_name().to_string_lossy().ends_with(".parquet")).count())
}

/// Every file at a final name in a table folder is a complete Parquet file.
fn assert_every_part_readable(folder: &Path) {
    for entry in std::fs::read_dir(folder).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        assert!(name.starts_with("part-") && name.ends_with(".parquet"), "stray file {name} among the results");
        ridestudy::sink::read_points(&entry.path()).unwrap_or_else(|e| panic!("{name} is not a complete part: {e}"));
    }
}

#[test]
fn killed_runs_resume_to_the_uninterrupted_table() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "crash.toml", STUDY);
    run(tmp.path(), "reference", &[]);
    let reference = read_table(&tmp.path().join("reference/crash/results"));
    let mut rng = Seeded(0x5eed_2026);
    let mut stale_reported = false;
    let results = tmp.path().join("killed/crash/results");
    // kill on progress, not on time: once the run has written a given number of its 44
    // parts (more each round), at a random moment within the next part
    for (round, target) in [2, 10, 21, 33].into_iter().enumerate() {
        let mut args = vec!["run", "crash.toml", "--out", "killed"];
        if round > 0 {
            args.push("--resume");
        }
        let mut child = run_until_parts(tmp.path(), &args, &results, target);
        std::thread::sleep(Duration::from_micros(rng.next(0, 3000)));
        child.kill().unwrap(); // SIGKILL
        let out = child.wait_with_output().unwrap();
        stale_reported |= String::from_utf8_lossy(&out.stderr).contains("stale lock");
        if results.exists() {
            assert_every_part_readable(&results);
        }
        assert_ne!(status_code(tmp.path(), "killed/crash"), 0, "a killed run is incomplete");
    }
    assert!(stale_reported, "the lock left by a killed run is reported when cleared");
    run(tmp.path(), "killed", &["--resume"]);
    assert_eq!(status_code(tmp.path(), "killed/crash"), 0);
    assert_tables_identical(&reference, &read_table(&tmp.path().join("killed/crash/results")));
}

#[test]
fn shards_and_threads_give_the_single_run_table() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "crash.toml", STUDY);
    run(tmp.path(), "single", &["--threads", "2"]);
    let reference = read_table(&tmp.path().join("single/crash/results"));
    for i in 0..3 {
        assert_ne!(status_code(tmp.path(), "sharded/crash"), 0, "incomplete before shard {i}");
        run(tmp.path(), "sharded", &["--shard", &format!("{i}/3")]);
    }
    let status = ridestudy(tmp.path()).args(["status", "sharded/crash"]).output().unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stdout));
    let report = String::from_utf8_lossy(&status.stdout);
    assert!(report.contains("complete: 90000 of 90000") && report.contains("shard 2/3: done"), "{report}");
    assert_tables_identical(&reference, &read_table(&tmp.path().join("sharded/crash/results")));
    run(tmp.path(), "one-thread", &["--threads", "1"]);
    assert_tables_identical(&reference, &read_table(&tmp.path().join("one-thread/crash/results")));
}

/// A Slurm array task takes its shard from the environment.
#[test]
fn shard_from_slurm_environment() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "crash.toml", STUDY);
    let out = ridestudy(tmp.path())
        .args(["run", "crash.toml", "--out", "slurm", "-q"])
        .env("SLURM_ARRAY_TASK_ID", "5")
        .env("SLURM_ARRAY_TASK_MIN", "4")
        .env("SLURM_ARRAY_TASK_COUNT", "4")
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("(shard 1/4)"), "{}", String::from_utf8_lossy(&out.stdout));
    let parts = ridestudy::sink::OutputDir::parts_present(&tmp.path().join("slurm/crash/results"));
    assert!(!parts.is_empty() && parts.iter().all(|j| j % 4 == 1), "{parts:?}");
}

/// Ctrl-C and SIGTERM end a run cleanly: exit 130 or 143, the manifest says `interrupted`,
/// no temporary file is left, the printed command resumes it, and the resumed table equals
/// the uninterrupted one.
#[test]
fn signals_stop_cleanly_and_the_printed_command_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "crash.toml", STUDY);
    run(tmp.path(), "reference", &[]);
    let reference = read_table(&tmp.path().join("reference/crash/results"));
    let results = tmp.path().join("stopped/crash/results");
    let mut resume = Vec::new();
    for (round, (signal, code, target)) in [(libc::SIGINT, 130, 5), (libc::SIGTERM, 143, 20)].into_iter().enumerate() {
        let mut args = vec!["run", "crash.toml", "--out", "stopped", "--threads", "2"];
        if round > 0 {
            args.push("--resume");
        }
        let child = run_until_parts(tmp.path(), &args, &results, target);
        // SAFETY: signalling our own child process.
        assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "round {round}: {stderr}");
        let name = if signal == libc::SIGINT { "SIGINT" } else { "SIGTERM" };
        assert!(stderr.contains(&format!("crash: interrupted by {name}")), "{stderr}");
        let line = stderr.lines().find_map(|l| l.strip_prefix("resume with: ")).unwrap_or_else(|| panic!("{stderr}"));
        resume = line.split(' ').skip(1).map(str::to_string).collect();
        assert_eq!(resume, ["run", "crash.toml", "--out", "stopped", "--threads", "2", "--resume"]);
        let manifest = std::fs::read_to_string(tmp.path().join("stopped/crash/manifest.json")).unwrap();
        let manifest: serde_json::Value = serde_json::from_str(&manifest).unwrap();
        assert_eq!(manifest["shards"]["0/1"]["state"], "interrupted", "{manifest}");
        let status = ridestudy(tmp.path()).args(["status", "stopped/crash"]).output().unwrap();
        assert_eq!(status.status.code(), Some(1));
        assert!(String::from_utf8_lossy(&status.stdout).contains("shard 0/1: interrupted"));
        assert_every_part_readable(&results);
        let done = parts_done(&results);
        assert!((target..44).contains(&done), "{done} parts after stopping at {target}");
        let tmp_files = std::fs::read_dir(tmp.path().join("stopped/crash/.ridestudy/tmp")).unwrap().count();
        assert_eq!(tmp_files, 0, "the part in flight is dropped, not left behind");
    }
    let out = ridestudy(tmp.path()).args(&resume).arg("-q").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(status_code(tmp.path(), "stopped/crash"), 0);
    assert_tables_identical(&reference, &read_table(&results));
}
