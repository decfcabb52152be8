//! `[optimize]` end to end: optima against a dense grid refined independently (through the
//! engine's grid path, not the optimiser), for inactive, active, doubly active and
//! infeasible constraints; the ε-constraint curve against the grid's front; determinism
//! over threads and shards.

mod common;

use common::{assert_tables_identical, read_table, ridestudy, write_study};
use polars::prelude::*;
use std::path::Path;

/// The car of Fig. 10.7 on an ISO class C road at 25 m/s.
const CAR: &str = "[fixed]\nm_s = 1000.0\np = 560000.0\nmn_ms = 0.1\n";
const ROAD: &str = "[road]\nclass = \"C\"\nu = 25.0\nband = [0.5, 80.0]\n";
const COLUMNS: &str = "[output]\ncolumns = [\"rms_body_acc_wk\", \"rms_travel\", \"dlc\"]\n";

fn run(dir: &Path, name: &str, text: &str, extra: &[&str]) -> DataFrame {
    let path = write_study(dir, &format!("{name}.toml"), text);
    let out = ridestudy(dir).arg("run").arg(&path).args(["--out", "out", "--force"]).args(extra).output().unwrap();
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    read_table(&dir.join("out").join(name).join("results"))
}

fn col(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name).unwrap().cast(&DataType::Float64).unwrap().f64().unwrap().into_no_null_iter().collect()
}

fn statuses(df: &DataFrame) -> Vec<String> {
    df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect()
}

/// The best feasible design of an 81 × 81 log-spaced grid over (k, c), zoomed five times
/// to three cells either side of the best one: (objective, k, c). Bounds are
/// `column <= value`. On an active constraint the zoom closes in slowly (the best cell
/// sits on the boundary, anywhere along it), so it is a bound the optimum must beat and
/// come close to, not an equal.
fn refined_grid(dir: &Path, k: (f64, f64), c: (f64, f64), bounds: &[(&str, f64)]) -> (f64, f64, f64) {
    let (mut k, mut c) = (k, c);
    let box_ = (k, c);
    let mut best = (f64::INFINITY, f64::NAN, f64::NAN);
    for round in 0..6 {
        let text = format!(
            "name = \"grid-{round}\"\nmodel = \"quarter_car\"\n{CAR}[axes]\nk = {{ logspace = [{}, {}, 81] }}\nc = {{ logspace = [{}, {}, 81] }}\n{ROAD}{COLUMNS}",
            k.0, k.1, c.0, c.1
        );
        let df = run(dir, &format!("grid-{round}"), &text, &[]);
        let (ks, cs, f) = (col(&df, "k"), col(&df, "c"), col(&df, "rms_body_acc_wk"));
        let cols: Vec<Vec<f64>> = bounds.iter().map(|(n, _)| col(&df, n)).collect();
        for i in 0..f.len() {
            if bounds.iter().zip(&cols).all(|((_, b), v)| v[i] <= *b) && f[i] < best.0 {
                best = (f[i], ks[i], cs[i]);
            }
        }
        assert!(best.0.is_finite(), "no feasible grid point");
        // the next grid spans three cells either side of the best, in log, inside the box
        let zoom = |(lo, hi): (f64, f64), x: f64, (blo, bhi): (f64, f64)| {
            let step = (hi / lo).powf(3.0 / 80.0);
            ((x / step).max(blo), (x * step).min(bhi))
        };
        k = zoom(k, best.1, box_.0);
        c = zoom(c, best.2, box_.1);
    }
    best
}

fn optimum(dir: &Path, name: &str, vary: &str, subject_to: &str) -> DataFrame {
    let text = format!(
        "name = \"{name}\"\nmodel = \"quarter_car\"\n{CAR}{ROAD}[optimize]\nvary = {{ {vary} }}\nminimize = \"rms_body_acc_wk\"\nsubject_to = [{subject_to}]\n{COLUMNS}"
    );
    run(dir, name, &text, &[])
}

#[test]
fn optima_match_a_refined_grid() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (kb, cb) = ((5000.0, 150000.0), (500.0, 30000.0));
    let vary = "k = [5000.0, 150000.0], c = [500.0, 30000.0]";
    // (constraints, how many of them must be active at the optimum)
    let cases: [(&[(&str, f64)], usize); 3] =
        [(&[("rms_travel", 0.05)], 0), (&[("rms_travel", 0.012)], 1), (&[("rms_travel", 0.0145), ("dlc", 0.25)], 2)];
    for (i, (bounds, active)) in cases.iter().enumerate() {
        let text: Vec<String> = bounds.iter().map(|(n, b)| format!("\"{n} <= {b}\"")).collect();
        let df = optimum(dir, &format!("opt-{i}"), vary, &text.join(", "));
        assert_eq!(statuses(&df), ["ok"], "case {i}");
        let f = col(&df, "rms_body_acc_wk")[0];
        let margins: Vec<f64> = bounds.iter().map(|(n, b)| (b - col(&df, n)[0]) / b).collect();
        assert!(margins.iter().all(|&m| m >= -1e-6), "case {i}: a bound is violated: {margins:?}");
        let on = margins.iter().filter(|&&m| m < 1e-5).count();
        assert_eq!(on, *active, "case {i}: active constraints, margins {margins:?}");
        let (g, gk, gc) = refined_grid(dir, kb, cb, bounds);
        // never worse than any feasible grid design, and the grid closes in on it
        assert!(f <= g * (1.0 + 1e-7), "case {i}: optimum {f} above the grid's {g} (k {gk}, c {gc})");
        assert!((g - f) / f < 1e-3, "case {i}: optimum {f} vs refined grid {g} (k {gk}, c {gc})");
        let (k, c) = (col(&df, "k")[0], col(&df, "c")[0]);
        assert!((k / gk - 1.0).abs() < 0.02 && (c / gc - 1.0).abs() < 0.02, "case {i}: ({k}, {c}) vs ({gk}, {gc})");
        assert!(col(&df, "evaluations")[0] > 10.0);
    }
}

#[test]
fn one_variable_matches_the_models_own_damper_optimum() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // k fixed: the comfort-optimal damping is the model's c_min_rms_body_acc_wk (Brent)
    let text = format!(
        "name = \"c-only\"\nmodel = \"quarter_car\"\n{CAR}k = 70000.0\n{ROAD}[optimize]\nvary = {{ c = [300.0, 30000.0] }}\nminimize = \"rms_body_acc_wk\"\n[output]\ncolumns = [\"rms_body_acc_wk\", \"c_min_rms_body_acc_wk\", \"rms_body_acc_wk_min\"]\n"
    );
    let df = run(dir, "c-only", &text, &[]);
    assert_eq!(statuses(&df), ["ok"]);
    let (c, brent) = (col(&df, "c")[0], col(&df, "c_min_rms_body_acc_wk")[0]);
    assert!((c / brent - 1.0).abs() < 1e-3, "COBYLA {c} vs Brent {brent}");
    // the same least value, which each reports beside its argument
    let (f, least) = (col(&df, "rms_body_acc_wk")[0], col(&df, "rms_body_acc_wk_min")[0]);
    assert!((f / least - 1.0).abs() < 1e-7, "COBYLA {f} vs Brent {least}");
}

#[test]
fn infeasible_constraints_give_the_least_violating_design() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let df = optimum(dir, "none", "k = [30000.0, 150000.0], c = [500.0, 30000.0]", "\"dlc <= 0.1\"");
    assert_eq!(statuses(&df), ["infeasible"]);
    // the least dlc within the box, which a refined grid of dlc alone finds too
    let dlc = col(&df, "dlc")[0];
    let text = format!(
        "name = \"dlc-grid\"\nmodel = \"quarter_car\"\n{CAR}[axes]\nk = {{ logspace = [30000.0, 150000.0, 61] }}\nc = {{ logspace = [500.0, 30000.0, 121] }}\n{ROAD}{COLUMNS}"
    );
    let grid = col(&run(dir, "dlc-grid", &text, &[]), "dlc").into_iter().fold(f64::INFINITY, f64::min);
    assert!(dlc > 0.1 && dlc <= grid * (1.0 + 1e-7) && (grid - dlc) / dlc < 1e-3, "least dlc {dlc}, grid {grid}");
}

const CURVE: &str = "name = \"curve\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\np = 560000.0\n[axes]\nmn_ms = [0.1, 0.12]\n[road]\nclass = \"C\"\nu = 25.0\nband = [0.5, 80.0]\n[optimize]\nvary = { k = [30000.0, 150000.0], c = [500.0, 30000.0] }\nminimize = \"rms_body_acc_wk\"\nsubject_to = [\"rms_travel <= 0.03\"]\npareto = { against = \"dlc\", points = 9 }\n[output]\ncolumns = [\"rms_body_acc_wk\", \"rms_travel\", \"dlc\"]\n";

#[test]
fn the_trade_off_curve_is_monotone_and_never_worse_than_the_grid_front() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let df = run(dir, "curve", CURVE, &[]);
    assert_eq!(df.height(), 18);
    assert!(statuses(&df).iter().all(|s| s == "ok"), "{:?}", statuses(&df));
    let (f, a, eps, j) =
        (col(&df, "rms_body_acc_wk"), col(&df, "dlc"), col(&df, "pareto_epsilon"), col(&df, "pareto_index"));
    assert_eq!(col(&df, "point"), (0..18).map(f64::from).collect::<Vec<_>>());
    let grid_text = "name = \"front\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\np = 560000.0\n[axes]\nmn_ms = [0.1, 0.12]\nk = { logspace = [30000.0, 150000.0, 41] }\nc = { logspace = [500.0, 30000.0, 61] }\n[road]\nclass = \"C\"\nu = 25.0\nband = [0.5, 80.0]\n[output]\ncolumns = [\"rms_body_acc_wk\", \"rms_travel\", \"dlc\"]\n";
    let grid = run(dir, "front", grid_text, &[]);
    let (gm, gf, ga, gt) =
        (col(&grid, "mn_ms"), col(&grid, "rms_body_acc_wk"), col(&grid, "dlc"), col(&grid, "rms_travel"));
    for outer in 0..2 {
        let rows = outer * 9..outer * 9 + 9;
        let mn_ms = [0.1, 0.12][outer];
        for r in rows.clone() {
            assert_eq!(j[r], (r % 9) as f64);
            assert!(a[r] <= eps[r] * (1.0 + 1e-6), "row {r}: dlc {} above its epsilon {}", a[r], eps[r]);
            // the grid's best design within the same bounds is no better
            let front = (0..gf.len())
                .filter(|&i| gm[i] == mn_ms && ga[i] <= eps[r] && gt[i] <= 0.03)
                .map(|i| gf[i])
                .fold(f64::INFINITY, f64::min);
            assert!(f[r] <= front * (1.0 + 1e-7), "row {r}: curve {} above the grid front {front}", f[r]);
        }
        for r in rows.clone().skip(1) {
            assert!(eps[r] > eps[r - 1], "epsilon not increasing at row {r}");
            assert!(f[r] <= f[r - 1] * (1.0 + 1e-9), "objective not decreasing at row {r}: {} > {}", f[r], f[r - 1]);
        }
        // the ends: the least dlc the box allows, and the unconstrained optimum
        let least =
            (0..ga.len()).filter(|&i| gm[i] == mn_ms && gt[i] <= 0.03).map(|i| ga[i]).fold(f64::INFINITY, f64::min);
        assert!(
            eps[rows.start] <= least * (1.0 + 1e-7),
            "curve starts at {} above the grid's least dlc {least}",
            eps[rows.start]
        );
    }
}

#[test]
fn optimisations_are_the_same_on_any_thread_count_or_shard() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // 128 curves of 9 points: two parts, and chunks that cut curves
    let text = CURVE.replace("mn_ms = [0.1, 0.12]", "mn_ms = { linspace = [0.08, 0.16, 128] }");
    let one = run(dir, "curve", &text, &["--threads", "1"]);
    assert_eq!(one.height(), 1152);
    let two = run(dir, "curve", &text, &["--threads", "2"]);
    assert_tables_identical(&one, &two);
    let path = write_study(dir, "curve.toml", &text);
    for shard in ["0/2", "1/2"] {
        let out = ridestudy(dir).arg("run").arg(&path).args(["--out", "sharded", "--shard", shard]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    assert_tables_identical(&one, &read_table(&dir.join("sharded/curve/results")));
}

#[test]
fn a_ratio_varied_reaches_the_same_optimum() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // c through c/c_opt (c_opt depends on k, which varies too): the same design
    let by_c = optimum(dir, "by-c", "k = [5000.0, 150000.0], c = [200.0, 30000.0]", "\"rms_travel <= 0.012\"");
    let by_ratio = optimum(dir, "by-ratio", "k = [5000.0, 150000.0], c_copt = [0.05, 5.0]", "\"rms_travel <= 0.012\"");
    for name in ["k", "c", "rms_body_acc_wk"] {
        let (a, b) = (col(&by_c, name)[0], col(&by_ratio, name)[0]);
        assert!((a / b - 1.0).abs() < 1e-5, "{name}: {a} by c, {b} by c/c_opt");
    }
    assert!(col(&by_ratio, "c_copt")[0] > 0.05 && col(&by_ratio, "c_copt")[0] < 5.0);
}

/// One time-domain optimisation (a 2 s pothole simulation per evaluation, 12 starts): a
/// study of one chunk that takes seconds.
const LONG: &str = r#"name = "long"
model = "quarter_car"
[fixed]
m_s = 320.0
m_n = 42.0
k = 24000.0
p = 210000.0
bump_stop_gap = 0.05
k_bump_stop = 250000.0
[road]
u = 10.0
events = [{ pothole = { depth = 0.05, length = 0.8, at = 5.0 } }]
[time]
duration = 2.0
[optimize]
vary = { c_bump = [300.0, 6000.0], c_rebound = [300.0, 10000.0] }
minimize = "vdv_body_acc_wk"
starts = 12
subject_to = ["min_travel >= -0.045", "lift_off_time <= 0.03"]
[output]
columns = ["vdv_body_acc_wk", "min_travel", "lift_off_time"]
"#;

/// Starts `ridestudy run long.toml --threads 1 --out <out>` and returns once it says it
/// computes its points (what comes before, such as a preview, is not timed): the child, its
/// stderr so far and the rest of it, and when the computing began.
fn start_long(dir: &Path, out: &str) -> (std::process::Child, String, impl std::io::Read, std::time::Instant) {
    use std::io::BufRead;
    let mut child = ridestudy(dir)
        .args(["run", "long.toml", "--threads", "1", "--out", out])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut seen = String::new();
    while !seen.contains("points to compute") {
        assert!(stderr.read_line(&mut seen).unwrap() > 0, "the run ended before it started: {seen}");
    }
    (child, seen, stderr, std::time::Instant::now())
}

#[test]
fn a_signal_stops_a_long_optimisation_inside_its_chunk_and_resume_completes_it() {
    use std::io::Read;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_study(dir, "long.toml", LONG);
    // the uninterrupted run: its one chunk is nearly all of its computing time
    let (mut child, mut seen, mut stderr, started) = start_long(dir, "reference");
    stderr.read_to_string(&mut seen).unwrap();
    let done = child.wait().unwrap();
    let chunk = started.elapsed();
    assert!(done.success(), "{seen}");
    let reference = read_table(&dir.join("reference/long/results"));
    assert_eq!(statuses(&reference), ["ok"]);
    // SIGINT a tenth of the way into the chunk
    let (mut child, mut seen, mut stderr, started) = start_long(dir, "stopped");
    std::thread::sleep(chunk / 10);
    // SAFETY: signalling our own child process.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let signalled = std::time::Instant::now();
    stderr.read_to_string(&mut seen).unwrap();
    let code = child.wait().unwrap().code();
    let (stopped, latency) = (started.elapsed(), signalled.elapsed());
    assert_eq!(code, Some(130), "{seen}");
    assert!(seen.contains("long: interrupted by SIGINT"), "{seen}");
    let manifest = std::fs::read_to_string(dir.join("stopped/long/manifest.json")).unwrap();
    let manifest: serde_json::Value = serde_json::from_str(&manifest).unwrap();
    assert_eq!(manifest["shards"]["0/1"]["state"], "interrupted", "{manifest}");
    // the optimisation in flight was abandoned, not finished, and nothing of it written
    assert!(
        stopped < chunk / 3,
        "stopped {stopped:?} into its chunk ({latency:?} after the signal); the uninterrupted chunk took {chunk:?}"
    );
    let results = dir.join("stopped/long/results");
    assert_eq!(std::fs::read_dir(&results).map_or(0, |d| d.count()), 0, "a part of the interrupted run was written");
    let out = ridestudy(dir)
        .args(["run", "long.toml", "--threads", "1", "--out", "stopped", "--resume", "-q"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_tables_identical(&reference, &read_table(&results));
}

/// `check` says how the search goes on when no start converges: the restarts from the best
/// design so far, how many and with what budget.
#[test]
fn check_states_the_restarts() {
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/optimum-comfort.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = ridestudy(dir.path()).arg("check").arg(&study).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    let restarts = ridestudy::numeric::constrained::Settings::default().restarts;
    let line =
        stdout.lines().find(|l| l.contains("restart")).unwrap_or_else(|| panic!("no line on the restarts:\n{stdout}"));
    assert!(line.contains(&format!("up to {restarts} restarts")) && line.contains("best design so far"), "{line}");
}
