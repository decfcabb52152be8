//! The manifest is the authority on what belongs to a dataset: another study's part, a stray
//! part, a truncated or altered part, a step cut short are each named by `status`, refused by
//! a plain `run`, never read into a result by `analyze`, and repaired by `run --resume` to
//! the table of the uninterrupted run. Also: a `--force` never deletes another shard's parts,
//! the internal folders are never followed through a link, leftovers of dead runs are removed,
//! and status and analyze do not grow with the study's size.

mod common;

use common::*;
use std::path::Path;
use std::process::Output;

/// 20 000 points in 20 parts with a `pareto` column (about half a second).
const GRID: &str = r#"
name = "g2"
model = "quarter_car"
[fixed]
m_s = 1000.0
k = 70000.0
[axes]
mn_ms = { linspace = [0.05, 0.2, 10] }
p_k = { linspace = [4.0, 12.0, 20] }
c_copt = { linspace = [0.2, 3.0, 100] }
[road]
B = 1e-6
u = 25.0
band = [0.5, 50.0]
[output]
columns = ["rms_body_acc_wk", "dlc", "rms_travel"]
pareto = { columns = ["rms_body_acc_wk", "dlc"], by = ["mn_ms"] }
"#;

fn cli(dir: &Path, args: &[&str]) -> Output {
    ridestudy(dir).args(args).output().unwrap()
}

fn text(out: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr))
}

fn ok(dir: &Path, args: &[&str]) -> Output {
    let out = cli(dir, args);
    assert!(out.status.success(), "{args:?}: {}", text(&out));
    out
}

/// Runs the study `file` into `out` and returns its results table.
fn reference(dir: &Path, file: &str, out: &str) -> polars::prelude::DataFrame {
    ok(dir, &["run", file, "--out", out, "-q"]);
    let name = file.trim_end_matches(".toml");
    read_table(&dir.join(out).join(name).join("results"))
}

fn part(dir: &Path, out: &str, name: &str, j: u64) -> std::path::PathBuf {
    dir.join(out).join(name).join(format!("results/part-{j:05}.parquet"))
}

/// Item 1: another study's part, copied over one of this study's, is named by status,
/// refused by run, never analysed, and replaced by `run --resume`.
#[test]
fn another_studys_part_is_named_and_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    let table = reference(t, "g2.toml", "base");
    std::fs::create_dir(t.join("other")).unwrap();
    write_study(&t.join("other"), "g2.toml", &GRID.replace("m_s = 1000.0", "m_s = 1100.0"));
    ok(&t.join("other"), &["run", "g2.toml", "--out", "out", "-q"]);
    std::fs::copy(part(&t.join("other"), "out", "g2", 0), part(t, "base", "g2", 0)).unwrap();

    let status = cli(t, &["status", "base/g2"]);
    assert_eq!(status.status.code(), Some(1), "{}", text(&status));
    assert!(text(&status).contains("part-00000.parquet: another study's file"), "{}", text(&status));
    let run = cli(t, &["run", "g2.toml", "--out", "base", "-q"]);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("part-00000.parquet") && text(&run).contains("--resume"), "{}", text(&run));
    let analyze = cli(t, &["analyze", "base/g2"]);
    assert_eq!(analyze.status.code(), Some(2), "{}", text(&analyze));
    assert!(text(&analyze).contains("another study's file"), "{}", text(&analyze));

    let resumed = ok(t, &["run", "g2.toml", "--out", "base", "--resume"]);
    assert!(text(&resumed).contains("moved to"), "{}", text(&resumed));
    assert!(t.join("base/g2/rejected/results-part-00000.parquet").exists());
    ok(t, &["status", "base/g2", "--verify"]);
    assert_tables_identical(&table, &read_table(&t.join("base/g2/results")));
}

/// Item 2: a part numbered past the study's parts is named as stray, and never read into
/// the Sobol' indices (which panicked on it) or the pareto flags.
#[test]
fn a_stray_part_is_never_read() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "sob.toml", SOBOL);
    reference(t, "sob.toml", "out");
    let indices = t.join("out/sob/sensitivity/indices.parquet");
    let before = std::fs::read(&indices).unwrap();
    std::fs::copy(part(t, "out", "sob", 0), part(t, "out", "sob", 99)).unwrap();
    let status = cli(t, &["status", "out/sob"]);
    assert_eq!(status.status.code(), Some(1), "{}", text(&status));
    assert!(text(&status).contains("part-00099.parquet: stray"), "{}", text(&status));
    for args in [&["run", "sob.toml", "-q", "--out", "out"][..], &["analyze", "out/sob"]] {
        let out = cli(t, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
        assert!(text(&out).contains("part-00099.parquet") && !text(&out).contains("panicked"), "{}", text(&out));
    }
    ok(t, &["run", "sob.toml", "-q", "--out", "out", "--resume"]);
    assert!(!part(t, "out", "sob", 99).exists());
    ok(t, &["analyze", "out/sob"]);
    assert_eq!(before, std::fs::read(&indices).unwrap(), "the indices of the dataset alone");
}

/// Item 4: a truncated part is caught by the plain status, a flipped bit by `--verify`;
/// `run --resume` computes both parts again, to the original table.
#[test]
fn truncated_and_altered_parts_are_caught_and_recomputed() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    let table = reference(t, "g2.toml", "out");
    let truncated = part(t, "out", "g2", 3);
    let bytes = std::fs::read(&truncated).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let status = cli(t, &["status", "out/g2"]);
    assert_eq!(status.status.code(), Some(1), "{}", text(&status));
    assert!(text(&status).contains("part-00003.parquet: damaged"), "{}", text(&status));
    let resumed = ok(t, &["run", "g2.toml", "-q", "--out", "out", "--resume"]);
    assert!(text(&resumed).contains("part-00003"), "{}", text(&resumed));
    assert_tables_identical(&table, &read_table(&t.join("out/g2/results")));

    // one bit in the first data page (the point column's values start right after the
    // 4-byte magic and a page header)
    let altered = part(t, "out", "g2", 5);
    let mut bytes = std::fs::read(&altered).unwrap();
    let at = bytes.len() / 4;
    bytes[at] ^= 0x10;
    std::fs::write(&altered, &bytes).unwrap();
    ok(t, &["status", "out/g2"]); // the quick check reads sizes and footers only
    let verify = cli(t, &["status", "out/g2", "--verify"]);
    assert_eq!(verify.status.code(), Some(1), "{}", text(&verify));
    assert!(text(&verify).contains("part-00005.parquet: damaged (its content differs"), "{}", text(&verify));
    ok(t, &["run", "g2.toml", "-q", "--out", "out", "--resume"]);
    ok(t, &["status", "out/g2", "--verify"]);
    assert_tables_identical(&table, &read_table(&t.join("out/g2/results")));
}

/// Item 3: a pareto step cut short leaves the step due: status says so (exit 1), and a plain
/// run finishes it, to the uninterrupted table.
#[test]
fn a_step_cut_short_is_reported_and_finished_by_a_plain_run() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    let table = reference(t, "g2.toml", "out");
    // what a kill in the middle of the pass leaves: the step due, the flags of part 2 gone
    // (its pre-pass file, which the manifest accepts until the step is done)
    let path = t.join("out/g2/manifest.json");
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    m["steps"]["pareto"]["done"] = false.into();
    std::fs::write(&path, serde_json::to_string(&m).unwrap()).unwrap();
    let status = cli(t, &["status", "out/g2"]);
    assert_eq!(status.status.code(), Some(1), "{}", text(&status));
    assert!(text(&status).contains("step pareto: not done"), "{}", text(&status));
    let rerun = ok(t, &["run", "g2.toml", "--out", "out"]);
    assert!(text(&rerun).contains("the pareto step"), "{}", text(&rerun));
    ok(t, &["status", "out/g2", "--verify"]);
    assert_tables_identical(&table, &read_table(&t.join("out/g2/results")));
}

/// Item 7: `analyze` uses the study the manifest records (as the last run read it), not the
/// copy in part 0: after an edit of `[sensitivity] outputs` (outside the study hash), the
/// indices answer the edited study.
#[test]
fn analyze_uses_the_manifest_study() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "sob.toml", SOBOL);
    reference(t, "sob.toml", "out");
    write_study(t, "sob.toml", &SOBOL.replace(r#"outputs = ["rms_body_acc_wk"]"#, r#"outputs = ["dlc"]"#));
    ok(t, &["run", "sob.toml", "-q", "--out", "out"]);
    ok(t, &["analyze", "out/sob"]);
    let indices = read_table_file(&t.join("out/sob/sensitivity/indices.parquet"));
    let outputs: Vec<String> =
        indices.column("output").unwrap().str().unwrap().iter().map(|s| s.unwrap_or("").to_string()).collect();
    assert!(!outputs.is_empty() && outputs.iter().all(|o| o == "dlc"), "{outputs:?}");
    // a study file given to analyze must be the same study
    write_study(t, "other.toml", &SOBOL.replace("m_s = 400.0", "m_s = 500.0"));
    let out = cli(t, &["analyze", "out/sob", "--study", "other.toml"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("another study"), "{}", text(&out));
}

fn read_table_file(path: &Path) -> polars::prelude::DataFrame {
    use polars::prelude::*;
    ParquetReader::new(std::fs::File::open(path).unwrap()).finish().unwrap()
}

/// Item 5: a `--force` of another shard while a shard runs is refused, and deletes nothing.
#[test]
fn force_of_another_shard_waits_for_no_run_and_deletes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    ok(t, &["run", "g2.toml", "-q", "--out", "out", "--shard", "0/2"]);
    let parts = ridestudy::sink::OutputDir::parts_present(&t.join("out/g2/results"));
    assert_eq!(parts, [0, 2, 4, 6, 8, 10, 12, 14, 16, 18]);
    // the test holds shard 0/2's locks, as a running `ridestudy run --shard 0/2` does
    let dir = ridestudy::sink::OutputDir::new(&t.join("out"), "g2");
    let shard = ridestudy::points::Shard { index: 0, count: 2 };
    let held = ridestudy::sink::RunLock::acquire(&dir, shard, false).unwrap();
    let out = cli(t, &["run", "g2.toml", "-q", "--out", "out", "--shard", "1/2", "--force"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("another run is writing into"), "{}", text(&out));
    assert_eq!(ridestudy::sink::OutputDir::parts_present(&t.join("out/g2/results")), parts);
    // a run that only adds parts goes alongside
    ok(t, &["run", "g2.toml", "-q", "--out", "out", "--shard", "1/2"]);
    drop(held);
    ok(t, &["status", "out/g2"]);
}

/// Item 10: a link in place of `.ridestudy/tmp` is refused; the file it points at stays.
#[test]
fn internal_folders_are_never_followed_through_a_link() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    ok(t, &["run", "g2.toml", "-q", "--out", "out"]);
    let outside = t.join("precious");
    std::fs::create_dir(&outside).unwrap();
    let victim = outside.join("results-part-00001.host.1.tmp");
    std::fs::write(&victim, b"not ridestudy's").unwrap();
    let private = t.join("out/g2/.ridestudy/tmp");
    std::fs::remove_dir_all(&private).unwrap();
    std::os::unix::fs::symlink(&outside, &private).unwrap();
    std::fs::remove_file(part(t, "out", "g2", 1)).unwrap();
    let out = cli(t, &["run", "g2.toml", "-q", "--out", "out", "--resume"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("is a symbolic link"), "{}", text(&out));
    assert!(victim.exists(), "a file outside the output folder was deleted");
}

/// Item 9: the temporary files of a dead run are removed by the next run.
#[test]
fn leftovers_of_dead_runs_are_removed() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    ok(t, &["run", "g2.toml", "-q", "--out", "out"]);
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap().trim().replace('.', "_");
    // no process has this pid (above the kernel's pid_max)
    let dead = t.join(format!("out/g2/.ridestudy/tmp/results-part-00007.{host}.2147483646.tmp"));
    std::fs::write(&dead, b"half a part").unwrap();
    std::fs::remove_file(part(t, "out", "g2", 1)).unwrap();
    ok(t, &["run", "g2.toml", "-q", "--out", "out", "--resume"]);
    assert!(!dead.exists(), "the leftover of a dead run stays");
}

/// Item 8: status and analyze of a study of 2·10¹² points hold memory independent of its
/// size (they allocated a bit per point, 250 GB, and aborted).
#[test]
fn status_of_a_huge_study_streams() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    write_study(t, "g2.toml", GRID);
    ok(t, &["run", "g2.toml", "-q", "--out", "out"]);
    // the manifest of a study of 2·10¹² points of which the first parts are done
    let path = t.join("out/g2/manifest.json");
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let size = m["part_size"].as_u64().unwrap();
    m["points"] = 2_000_000_000_000u64.into();
    m["parts"] = 2_000_000_000_000u64.div_ceil(size).into();
    std::fs::write(&path, serde_json::to_string(&m).unwrap()).unwrap();
    let status = cli(t, &["status", "out/g2"]);
    assert_eq!(status.status.code(), Some(1), "{}", text(&status));
    assert!(text(&status).contains("INCOMPLETE: 20000 of 2000000000000 points"), "{}", text(&status));
    assert!(text(&status).contains("missing parts: 20, 21,"), "{}", text(&status));
    let analyze = cli(t, &["analyze", "out/g2"]);
    assert_eq!(analyze.status.code(), Some(2), "{}", text(&analyze));
    assert!(text(&analyze).contains("is not complete"), "{}", text(&analyze));
}

/// Item 11: a read error says reading, and a failed analyze says how to finish it (not
/// `--resume`, which is about missing parts).
#[test]
fn read_and_step_errors_say_what_happened() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let garbage = t.join("garbage.parquet");
    std::fs::write(&garbage, b"not a parquet file at all").unwrap();
    let e = ridestudy::sink::read_points(&garbage).unwrap_err().to_string();
    assert!(e.starts_with("reading "), "{e}");
    write_study(t, "g2.toml", GRID);
    ok(t, &["run", "g2.toml", "-q", "--out", "out"]);
    // the pass cannot write its temporary files
    let private = t.join("out/g2/.ridestudy/tmp");
    std::fs::remove_dir_all(&private).unwrap();
    std::fs::write(&private, b"a file where the folder was").unwrap();
    let out = cli(t, &["analyze", "out/g2"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("the pareto step failed") && !text(&out).contains("--resume"), "{}", text(&out));
    std::fs::remove_file(&private).unwrap();
    ok(t, &["status", "out/g2"]);
}

/// A Sobol' study whose indices take most of a second (2048 samples, 20 000 bootstrap draws).
fn big_sobol() -> String {
    SOBOL
        .replace("name = \"sob\"", "name = \"sob2\"")
        .replace("n = 512", "n = 2048")
        .replace("bootstrap = 50", "bootstrap = 20000")
}

fn manifest(path: &Path) -> Option<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// Spawns `args` and returns once the dataset's parts are all recorded (the steps come
/// next), or once the run ended.
fn spawn_until_parts_done(dir: &Path, args: &[&str], manifest_path: &Path) -> std::process::Child {
    let mut child = ridestudy(dir).args(args).stderr(std::process::Stdio::piped()).spawn().unwrap();
    loop {
        let m = manifest(manifest_path);
        let done = m.is_some_and(|m| m["points"].as_u64().is_some() && m["points_done"] == m["points"]);
        if done || child.try_wait().unwrap().is_some() {
            return child;
        }
        std::thread::sleep(std::time::Duration::from_micros(300));
    }
}

fn signal(child: &std::process::Child, signal: i32) {
    // SAFETY: signalling our own child process.
    unsafe { libc::kill(child.id() as i32, signal) };
}

/// Whether the folder's steps are all done (the manifest says so).
fn steps_done(manifest_path: &Path) -> bool {
    let m = manifest(manifest_path).unwrap();
    m["steps"].as_object().unwrap().values().all(|s| s["done"] == true)
}

/// The done-means of the steps: kill -9 at moments spread over the pareto pass and the
/// index computation, then plain reruns (each killed too, until the last): the quick check
/// never finds a damaged file, status says the step is due, and the last rerun completes the
/// dataset bit for bit as the uninterrupted run wrote it.
#[test]
fn kill_9_during_the_steps_then_plain_reruns_give_the_uninterrupted_dataset() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    for (name, study) in [("front", PARETO.to_string()), ("sob2", big_sobol())] {
        let file = format!("{name}.toml");
        write_study(t, &file, &study);
        let table = reference(t, &file, "ref");
        let indices = std::fs::read(t.join(format!("ref/{name}/sensitivity/indices.parquet"))).ok();
        // how long the steps take, from a start: the kill moments are spread over it
        let started = std::time::Instant::now();
        ok(t, &["analyze", &format!("ref/{name}")]);
        let steps = started.elapsed();
        let manifest_path = t.join(format!("killed/{name}/manifest.json"));
        let mut killed_in_step = 0;
        for (round, fraction) in [0.1, 0.35, 0.6, 0.85].into_iter().enumerate() {
            let args = ["run", file.as_str(), "--out", "killed", "-q"];
            let mut child = if round == 0 {
                spawn_until_parts_done(t, &args, &manifest_path)
            } else {
                ridestudy(t).args(args).stderr(std::process::Stdio::piped()).spawn().unwrap()
            };
            std::thread::sleep(steps.mul_f64(fraction));
            child.kill().unwrap();
            child.wait().unwrap();
            let status = cli(t, &["status", &format!("killed/{name}")]);
            assert!(!text(&status).contains("does not vouch"), "round {round}: {}", text(&status));
            if !steps_done(&manifest_path) {
                killed_in_step += 1;
                assert_eq!(status.status.code(), Some(1), "{}", text(&status));
                assert!(text(&status).contains("not done"), "{}", text(&status));
            }
        }
        assert!(killed_in_step > 0, "{name}: no kill landed in a step (they took {steps:?})");
        ok(t, &["run", &file, "--out", "killed", "-q"]);
        ok(t, &["status", &format!("killed/{name}"), "--verify"]);
        assert_tables_identical(&table, &read_table(&t.join(format!("killed/{name}/results"))));
        let after = std::fs::read(t.join(format!("killed/{name}/sensitivity/indices.parquet"))).ok();
        assert_eq!(indices, after, "{name}: the indices");
    }
}

/// Marks the folder's steps due, as a run cut short leaves them.
fn mark_steps_due(manifest_path: &Path) {
    let mut m = manifest(manifest_path).unwrap();
    for step in m["steps"].as_object_mut().unwrap().values_mut() {
        step["done"] = false.into();
    }
    std::fs::write(manifest_path, serde_json::to_string(&m).unwrap()).unwrap();
}

/// Runs `args` on a folder whose steps are due and sends `sig` at moments spread over the
/// steps' time `steps`, earlier each try, until one lands in a step (a signal that comes
/// after the steps finds the command done, exit 0, and the steps are made due again);
/// returns the stopped command's stderr.
fn signal_in_steps(
    dir: &Path,
    args: &[&str],
    sig: i32,
    code: i32,
    steps: std::time::Duration,
    manifest_path: &Path,
) -> String {
    for fraction in [0.5, 0.3, 0.15, 0.05, 0.01] {
        let child = ridestudy(dir).args(args).stderr(std::process::Stdio::piped()).spawn().unwrap();
        std::thread::sleep(steps.mul_f64(fraction));
        signal(&child, sig);
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        if out.status.code() == Some(code) {
            return stderr;
        }
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        mark_steps_due(manifest_path);
    }
    panic!("{args:?}: no signal landed in a step (they take {steps:?})");
}

/// Item 6: SIGINT or SIGTERM during the pareto pass or the index computation stops it
/// (exit 130 or 143, saying which step), the step stays due, and a plain rerun finishes it.
#[test]
fn signals_stop_the_steps() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    for (name, study, sig, code) in
        [("front", PARETO.to_string(), libc::SIGINT, 130), ("sob2", big_sobol(), libc::SIGTERM, 143)]
    {
        let file = format!("{name}.toml");
        write_study(t, &file, &study);
        let table = reference(t, &file, "ref");
        let started = std::time::Instant::now();
        ok(t, &["analyze", &format!("ref/{name}")]);
        let steps = started.elapsed();
        ok(t, &["run", &file, "--out", "stopped", "-q"]);
        let folder = format!("stopped/{name}");
        let manifest_path = t.join(format!("{folder}/manifest.json"));
        mark_steps_due(&manifest_path);
        let stderr = signal_in_steps(t, &["run", &file, "--out", "stopped", "-q"], sig, code, steps, &manifest_path);
        assert!(stderr.contains("step") && stderr.contains("a plain rerun finishes it"), "{stderr}");
        assert!(!steps_done(&manifest_path));
        assert_eq!(cli(t, &["status", &folder]).status.code(), Some(1));
        // analyze stops the same way
        let stderr = signal_in_steps(t, &["analyze", &folder], sig, code, steps, &manifest_path);
        assert!(stderr.contains("finish it with: "), "{stderr}");
        ok(t, &["run", &file, "--out", "stopped", "-q"]);
        ok(t, &["status", &folder, "--verify"]);
        assert_tables_identical(&table, &read_table(&t.join(format!("{folder}/results"))));
    }
}

/// A part a killed run renamed but did not record is adopted by `run --resume` when whole
/// (its frequency-response file with it), not moved aside or computed again; a damaged
/// frequency-response file is named and its part computed again.
#[test]
fn a_whole_unrecorded_part_is_adopted() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let study = GRID
        .replace("p_k = { linspace = [4.0, 12.0, 20] }", "p_k = { linspace = [4.0, 12.0, 2] }")
        .replace("[output]", "[output]\nfrf = true\nfrf_points = 40");
    write_study(t, "g2.toml", &study);
    let table = reference(t, "g2.toml", "out");
    let frf = read_table(&t.join("out/g2/frf"));
    let path = t.join("out/g2/manifest.json");
    let mut m = manifest(&path).unwrap();
    m["parts_done"].as_object_mut().unwrap().remove("1");
    std::fs::write(&path, serde_json::to_string(&m).unwrap()).unwrap();
    let status = cli(t, &["status", "out/g2"]);
    assert_eq!(status.status.code(), Some(1), "{}", text(&status));
    assert!(text(&status).contains("results/part-00001.parquet: not in the manifest"), "{}", text(&status));
    let resumed = ok(t, &["run", "g2.toml", "--out", "out", "--resume"]);
    assert!(text(&resumed).contains("part-00001.parquet: adopted"), "{}", text(&resumed));
    assert!(text(&resumed).contains(": 0 points computed"), "{}", text(&resumed));
    assert!(!t.join("out/g2/rejected").exists());
    ok(t, &["status", "out/g2", "--verify"]);
    // a frequency-response file cut short
    let second = t.join("out/g2/frf/part-00000.parquet");
    let bytes = std::fs::read(&second).unwrap();
    std::fs::write(&second, &bytes[..bytes.len() - 100]).unwrap();
    let status = cli(t, &["status", "out/g2"]);
    assert!(text(&status).contains("frf/part-00000.parquet: damaged"), "{}", text(&status));
    ok(t, &["run", "g2.toml", "--out", "out", "--resume", "-q"]);
    ok(t, &["status", "out/g2", "--verify"]);
    assert_tables_identical(&table, &read_table(&t.join("out/g2/results")));
    assert_tables_identical(&frf, &read_table(&t.join("out/g2/frf")));
}
