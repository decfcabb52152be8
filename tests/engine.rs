//! End-to-end tests of the study engine: the binary on real studies, its tables read back.

mod common;

use approx::assert_relative_eq;
use common::*;
use polars::prelude::{ParquetReader, SerReader};
use ridestudy::models::quarter_car::QuarterCar;

const QUARTER: &str = r#"
name = "qc"
model = "quarter_car"
description = "quarter car over damping and inertance"

[fixed]
m_s = 1000.0
k = 70000.0
p_k = 8.0

[axes]
mn_ms = [0.05, 0.1, 0.2]
c_copt = { linspace = [0.25, 3.0, 12] }
b = { linspace = [0.0, 90.0, 4] }

[road]
B = 1e-6
u = 20.0
band = [0.5, 80.0]
"#;

/// Rows, the point column, a few values against the model, and the metadata.
#[test]
fn quarter_car_study_end_to_end() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "qc.toml", QUARTER);
    let out = ridestudy(tmp.path()).args(["run", "qc.toml"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("144 points computed") && stdout.contains("ok: 144"), "{stdout}");
    let df = read_table(&tmp.path().join("outputs/qc/results"));
    assert_eq!(df.height(), 144);
    let points: Vec<u64> = df.column("point").unwrap().u64().unwrap().into_no_null_iter().collect();
    assert_eq!(points, (0..144).collect::<Vec<u64>>());
    // point 5 = mn_ms[0], c_copt[1], b[1]: last axis fastest
    let (mn, cc, b) = (floats(&df, "mn_ms")[5], floats(&df, "c_copt")[5], floats(&df, "b")[5]);
    assert_relative_eq!(mn, 0.05);
    assert_relative_eq!(cc, 0.25 + 2.75 / 11.0, max_relative = 1e-15);
    assert_relative_eq!(b, 30.0, max_relative = 1e-15);
    let car = QuarterCar::new(1000.0, 50.0, 70e3, 1.0, 30.0, 560e3).unwrap();
    let car = car.with_c(cc * car.c_opt());
    let [w1, _] = car.undamped_omegas();
    assert_relative_eq!(floats(&df, "f_u1")[5], w1 / std::f64::consts::TAU, max_relative = 1e-14);
    assert_relative_eq!(floats(&df, "c")[5], car.c, max_relative = 1e-14);
    let modes = car.damped_modes(&mut QuarterCar::eigen_workspace()).unwrap();
    assert_relative_eq!(floats(&df, "zeta_1")[5], modes.modes[0].zeta, max_relative = 1e-12);
    // metadata: units per field, the study and the version per file
    let file = std::fs::File::open(tmp.path().join("outputs/qc/results/part-00000.parquet")).unwrap();
    let mut reader = ParquetReader::new(file);
    let schema = reader.schema().unwrap();
    let unit = |name: &str| {
        schema.get(name).and_then(|f| f.metadata.as_ref()).and_then(|m| m.get("unit")).map(|u| u.to_string())
    };
    assert_eq!(unit("rms_body_acc").as_deref(), Some("m/s^2"));
    assert_eq!(unit("c").as_deref(), Some("N s/m"));
    let md = reader.get_metadata().unwrap().clone();
    let kv = md.key_value_metadata().as_ref().unwrap();
    let get = |k: &str| kv.iter().find(|e| e.key == k).and_then(|e| e.value.clone());
    assert!(get("ridestudy.study").unwrap().contains("name = \"qc\""));
    assert_eq!(get("ridestudy.version").as_deref(), Some(env!("CARGO_PKG_VERSION")));
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("outputs/qc/manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["points_done"], 144);
    assert_eq!(manifest["status_counts"]["ok"], 144);
}

fn stderr_of(args: &[&str], dir: &std::path::Path) -> (i32, String) {
    let out = ridestudy(dir).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Bad keys, bad values and an over-determined ratio each give the documented error:
/// exit code 2, the key, its line and what would be valid.
#[test]
fn invalid_studies_are_refused_with_the_key_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (QUARTER.replace("p_k = 8.0", "p_k = 8.0\nspring = 3.0"), "`fixed.spring`", ":10:", "accepts: m_s, m_n"),
        (QUARTER.replace("u = 20.0", "u = -20.0"), "`road.u`", ":18:", "a speed > 0"),
        (QUARTER.replace("p_k = 8.0", "p_k = 8.0\np = 500000.0"), "`p`", ":10:", "over-determined"),
        (QUARTER.replace("name = \"qc\"", "name = \"../x\""), "`name`", ":2:", "lower-case letters"),
        (
            QUARTER.replace("model = \"quarter_car\"", "model = \"quater_car\""),
            "`model`",
            ":3:",
            "quarter_car, pitch_plane, half_car",
        ),
        (
            QUARTER.replace("b = { linspace = [0.0, 90.0, 4] }", "b = { linspace = [0.0, 90.0] }"),
            "`axes.b`",
            ":14:",
            "linspace = [a, b, n]",
        ),
        (QUARTER.replace("[road]", "[road]\nspeed = 3"), "speed", "line 17", "expected one of"),
        (QUARTER.replace("m_s = 1000.0", "m_s = -1000.0"), "`m_s`", ":7:", "must be finite and > 0"),
        // a key given nowhere is reported at the table where it belongs
        (QUARTER.replace("m_s = 1000.0\n", ""), "`m_s`", ":6:", "under-determined"),
        (QUARTER.replace("k = 70000.0\n", ""), "`k`", ":6:", "give `k` in [fixed] or [axes]"),
        (QUARTER.replace("u = 20.0\n", ""), "`u`", ":16:", "give the speed `u`"),
        // a band says which end is wrong
        (
            QUARTER.replace("band = [0.5, 80.0]", "band = [80.0, 0.5]"),
            "`road.band`",
            ":19:",
            "f_lo = 80 Hz is not below",
        ),
        // typos get the closest valid name
        (QUARTER.replace("[road]", "[raod]"), "raod", "line 16", "did you mean `road`?"),
        (QUARTER.replace("m_s = 1000.0", "ms = 1000.0"), "`fixed.ms`", ":7:", "did you mean `m_s`?"),
        (
            QUARTER.replace("model = \"quarter_car\"", "model = \"quater_car\""),
            "`model`",
            ":3:",
            "did you mean `quarter_car`?",
        ),
    ];
    for (text, key, line, hint) in cases {
        write_study(tmp.path(), "bad.toml", &text);
        for cmd in ["check", "run"] {
            let (code, err) = stderr_of(&[cmd, "bad.toml"], tmp.path());
            assert_eq!(code, 2, "{cmd}: {err}");
            assert!(
                err.contains(key) && err.contains(line) && err.contains(hint),
                "{cmd} should name {key} {line} {hint}:\n{err}"
            );
        }
    }
    assert!(!tmp.path().join("outputs/x").exists());
}

/// A point the grid makes over-determined is a per-point status, not a failed run.
#[test]
fn per_point_status_for_axis_conflicts() {
    let tmp = tempfile::tempdir().unwrap();
    let text = QUARTER.replace("p_k = 8.0", "p_k = 8.0\nm_n = 100.0");
    write_study(tmp.path(), "q.toml", &text);
    let out = ridestudy(tmp.path()).args(["run", "q.toml"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join("outputs/qc/results"));
    let status: Vec<String> =
        df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect();
    assert_eq!(status.iter().filter(|s| *s == "ok").count(), 48, "mn_ms = 0.1 agrees with m_n = 100");
    assert!(status.iter().filter(|s| *s != "ok").all(|s| s.contains("over-determined") && s.contains("m_n")));
    // --fail-fast stops at the first bad point with exit code 1
    let out = ridestudy(tmp.path()).args(["run", "q.toml", "--force", "--fail-fast"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("point 0 failed"));
}

/// A second run of the same study is up to date; a different study into the same folder is
/// refused unless --force; an earlier partial run needs --resume.
#[test]
fn reruns_and_other_studies() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "qc.toml", QUARTER);
    assert!(ridestudy(tmp.path()).args(["run", "qc.toml"]).status().unwrap().success());
    let out = ridestudy(tmp.path()).args(["run", "qc.toml"]).output().unwrap();
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("up to date"));
    write_study(tmp.path(), "qc.toml", &QUARTER.replace("u = 20.0", "u = 25.0"));
    let (code, err) = stderr_of(&["run", "qc.toml"], tmp.path());
    assert_eq!(code, 2, "a rerun that needs --force is a usage error");
    assert!(err.contains("different study") && err.contains("--force"), "{err}");
    assert!(ridestudy(tmp.path()).args(["run", "qc.toml", "--force"]).status().unwrap().success());
    let df = read_table(&tmp.path().join("outputs/qc/results"));
    assert!(floats(&df, "u").iter().all(|&u| u == 25.0));
}

/// A folder with an invalid study in the middle runs the valid ones before and after it,
/// then reports the invalid one with its error and exits 2.
#[test]
fn folder_runs_every_valid_study_and_reports_the_invalid_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("studies");
    std::fs::create_dir(&dir).unwrap();
    write_study(&dir, "a.toml", &QUARTER.replace("name = \"qc\"", "name = \"first\""));
    write_study(
        &dir,
        "b.toml",
        &QUARTER.replace("name = \"qc\"", "name = \"broken\"").replace("m_s = 1000.0", "m_s = -1.0"),
    );
    write_study(&dir, "c.toml", &QUARTER.replace("name = \"qc\"", "name = \"last\""));
    let out = ridestudy(tmp.path()).args(["run", "studies", "-q"]).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    for name in ["first", "last"] {
        assert_eq!(status_of(tmp.path(), &format!("outputs/{name}")), 0, "{name} ran: {stdout}");
    }
    assert!(!tmp.path().join("outputs/broken").exists());
    // the error comes after the runs, with its file and line
    let error = stderr.find("error: studies/b.toml:7: `m_s`").unwrap_or_else(|| panic!("{stderr}"));
    assert!(stderr[error..].contains("must be finite and > 0"), "{stderr}");
    assert!(stderr.contains("1 of 3 studies are invalid (their errors are above); the other 2 ran"), "{stderr}");
    assert!(stdout.find("first:").unwrap() < stdout.find("last:").unwrap(), "{stdout}");
}

fn status_of(dir: &std::path::Path, folder: &str) -> i32 {
    ridestudy(dir).args(["status", folder]).output().unwrap().status.code().unwrap()
}

/// `[output] feasible` adds a boolean column: status ok and every bound met, on outputs and
/// on inputs alike; malformed or unknown bounds are refused at their line.
#[test]
fn feasible_column() {
    let tmp = tempfile::tempdir().unwrap();
    let study = format!(
        "{QUARTER}[output]\ncolumns = [\"rms_travel\", \"dlc\"]\nfeasible = [\"rms_travel <= 0.0035\", \"c_copt >= 1.0\"]\n"
    );
    write_study(tmp.path(), "qc.toml", &study);
    let out = ridestudy(tmp.path()).args(["run", "qc.toml", "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join("outputs/qc/results"));
    let feasible: Vec<bool> = df.column("feasible").unwrap().bool().unwrap().iter().map(|b| b.unwrap()).collect();
    let (travel, ratio) = (floats(&df, "rms_travel"), floats(&df, "c_copt"));
    let status: Vec<&str> = df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap()).collect();
    let mut counts = [0, 0];
    for i in 0..df.height() {
        let want = status[i] == "ok" && travel[i] <= 0.0035 && ratio[i] >= 1.0;
        assert_eq!(feasible[i], want, "row {i}: travel {} c/c_opt {}", travel[i], ratio[i]);
        counts[usize::from(want)] += 1;
    }
    assert!(counts[0] > 0 && counts[1] > 0, "both feasible and infeasible rows: {counts:?}");
    let line = 22; // the feasible line: QUARTER ends at line 19, then [output] and columns
    let cases = [
        ("\"rms_travel < 0.01\"", "expected `<=` or `>=`"),
        ("\"rms_travle <= 0.01\"", "did you mean `rms_travel`?"),
        ("\"rms_tyre_load <= 900\"", "add \"rms_tyre_load\" to [output] columns"),
        ("\"dlc <= 0.3 or\"", "at character 12"),
    ];
    for (bound, needle) in cases {
        let text = format!("{QUARTER}[output]\ncolumns = [\"rms_travel\", \"dlc\"]\nfeasible = [{bound}]\n");
        write_study(tmp.path(), "bad.toml", &text);
        let (code, err) = stderr_of(&["check", "bad.toml"], tmp.path());
        assert_eq!(code, 2, "{needle}: {err}");
        assert!(
            err.contains(needle) && err.contains(&format!("bad.toml:{line}:")) && err.contains("output.feasible"),
            "{needle}: {err}"
        );
    }
}

/// `[output] pareto` flags the ok rows that no row of their group beats in both columns: null
/// until the folder is complete, then filled in by the run that completes it (or by
/// `ridestudy analyze`), the same however the folder was run.
#[test]
fn pareto_column() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // 3 × 21 × 21 = 1323 points: two parts
    let study = "name = \"front\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\np = 560000.0\n[axes]\nmn_ms = [0.08, 0.12, 0.16]\nk = { linspace = [30000.0, 150000.0, 21] }\nc = { logspace = [500.0, 30000.0, 21] }\n[road]\nclass = \"C\"\nu = 25.0\n[output]\ncolumns = [\"rms_body_acc_wk\", \"dlc\"]\npareto = { columns = [\"rms_body_acc_wk\", \"dlc\"], by = [\"mn_ms\"] }\n";
    write_study(dir, "front.toml", study);
    let out = ridestudy(dir).args(["run", "front.toml", "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&dir.join("outputs/front/results"));
    let flags: Vec<bool> = df.column("pareto").unwrap().bool().unwrap().iter().map(|b| b.unwrap()).collect();
    let (m, x, y) = (floats(&df, "mn_ms"), floats(&df, "rms_body_acc_wk"), floats(&df, "dlc"));
    for i in 0..df.height() {
        let beaten =
            (0..df.height()).any(|j| m[j] == m[i] && x[j] <= x[i] && y[j] <= y[i] && (x[j] < x[i] || y[j] < y[i]));
        assert_eq!(flags[i], !beaten, "row {i}: ({}, {}) at m_n/m_s {}", x[i], y[i], m[i]);
    }
    let on = flags.iter().filter(|&&f| f).count();
    assert!((3 * 5..200).contains(&on), "{on} rows on the fronts");
    // by shards: null after the first, filled in by the second, equal to the single run
    for shard in ["0/2", "1/2"] {
        let out =
            ridestudy(dir).args(["run", "front.toml", "-q", "--out", "sharded", "--shard", shard]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        if shard == "0/2" {
            let part = read_table(&dir.join("sharded/front/results"));
            assert_eq!(part.column("pareto").unwrap().null_count(), part.height(), "unknown until complete");
            let (code, err) = stderr_of(&["analyze", "sharded/front"], dir);
            assert!(code == 2 && err.contains("not complete"), "{code}: {err}");
        }
    }
    assert_tables_identical(&df, &read_table(&dir.join("sharded/front/results")));
    let out = ridestudy(dir).args(["analyze", "sharded/front"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains(&format!("pareto: {on} of 1323 rows")));
    assert_tables_identical(&df, &read_table(&dir.join("sharded/front/results")));
    assert_eq!(status_of(dir, "sharded/front"), 0);
}

/// `summary_sort` shows the best rows of the whole table (over every part), least first.
#[test]
fn summary_shows_the_best_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let study =
        format!("{QUARTER}[output]\nsummary = [\"c_copt\", \"rms_body_acc_wk\"]\nsummary_sort = \"rms_body_acc_wk\"\n");
    write_study(tmp.path(), "qc.toml", &study);
    let out = ridestudy(tmp.path()).args(["run", "qc.toml", "-q"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && stdout.contains("the 12 ok rows with the least rms_body_acc_wk:"), "{stdout}");
    let df = read_table(&tmp.path().join("outputs/qc/results"));
    let mut all: Vec<(f64, u64)> = floats(&df, "rms_body_acc_wk")
        .into_iter()
        .zip(df.column("point").unwrap().u64().unwrap().into_no_null_iter())
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let start = stdout.lines().position(|l| l.trim_start().starts_with("point")).unwrap() + 1;
    let shown: Vec<u64> =
        stdout.lines().skip(start).take(12).map(|l| l.split_whitespace().next().unwrap().parse().unwrap()).collect();
    let best: Vec<u64> = all.iter().take(12).map(|r| r.1).collect();
    assert_eq!(shown, best, "{stdout}");
}

/// `check` evaluates (a sample of) the points and counts their statuses before any run.
#[test]
fn check_counts_the_statuses_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let study = QUARTER.replace("p_k = 8.0", "p_k = 8.0\nm_n = 100.0");
    // m_n = 100 kg agrees with m_s = 1000 kg only where mn_ms = 0.1, a third of the points
    write_study(tmp.path(), "qc.toml", &study);
    let out = ridestudy(tmp.path()).args(["check", "qc.toml"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let statuses = stdout.find("statuses of all").unwrap_or_else(|| panic!("{stdout}"));
    let counts: Vec<(u64, &str)> = stdout[statuses..]
        .lines()
        .skip(1)
        .map(|l| l.trim().split_once("  ").unwrap())
        .map(|(n, s)| (n.parse().unwrap(), s))
        .collect();
    let total: u64 = counts.iter().map(|c| c.0).sum();
    let ok = counts.iter().find(|c| c.1 == "ok").unwrap().0;
    assert_eq!(ok * 3, total, "{stdout}");
    assert!(counts.iter().any(|c| c.1.starts_with("over-determined")), "{stdout}");
    assert!(!tmp.path().join("outputs").exists(), "check writes nothing");
}

/// The frequency-response table: one row per point and frequency, gains against the model.
#[test]
fn frequency_response_table() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"
name = "frf"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
[axes]
c_copt = [0.5, 1.0, inf]
[output]
columns = ["c_opt"]
frf = true
frf_band = [0.1, 100.0]
frf_points = 50
"#;
    write_study(tmp.path(), "frf.toml", text);
    let out = ridestudy(tmp.path()).args(["run", "frf.toml"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join("outputs/frf/frf"));
    assert_eq!(df.height(), 150);
    let names: Vec<String> = df.get_column_names().iter().map(|s| s.to_string()).collect();
    assert_eq!(&names[..4], ["point", "f", "body_acc", "body_acc_phase"]);
    let (f, acc) = (floats(&df, "f"), floats(&df, "body_acc"));
    assert_eq!((f[0], f[49]), (0.1, 100.0));
    let car = QuarterCar::new(1000.0, 100.0, 70e3, 1.0, 0.0, 560e3).unwrap();
    for row in [0usize, 17, 49, 50 + 23, 100 + 31] {
        let c = [0.5, 1.0, f64::INFINITY][row / 50] * car.c_opt();
        let g = car.with_c(c).gains(std::f64::consts::TAU * f[row]);
        assert_relative_eq!(acc[row], g.body_acc.norm(), max_relative = 1e-12);
    }
}

/// The default layout, given explicitly, computes exactly what the plain model does.
#[test]
fn default_layout_equals_no_layout() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "qc.toml", QUARTER);
    let with = QUARTER
        .replace("name = \"qc\"", "name = \"qc-layout\"")
        .replace("p_k = 8.0", "p_k = 8.0\nlayout = \"k | c | b\"");
    write_study(tmp.path(), "with.toml", &with);
    for file in ["qc.toml", "with.toml"] {
        let out = ridestudy(tmp.path()).args(["run", file, "-q"]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let mut a = read_table(&tmp.path().join("outputs/qc/results"));
    let b = read_table(&tmp.path().join("outputs/qc-layout/results")).drop("layout").unwrap();
    a = a.select(b.get_column_names().iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap();
    assert_tables_identical(&a, &b);
}

/// A layout study: a row against the layout model itself, and the documented errors.
#[test]
fn layout_studies() {
    let tmp = tempfile::tempdir().unwrap();
    let base = r#"
name = "lay"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
c_s = 8000.0
b_s = 800.0
[axes]
layout = ["k | (c_s - b_s)"]
[road]
B = 1e-6
u = 20.0
band = "full"
"#;
    write_study(tmp.path(), "lay.toml", base);
    let out = ridestudy(tmp.path()).args(["run", "lay.toml", "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join("outputs/lay/results"));
    let net = ridestudy::models::network::Network::parse("k | (c_s - b_s)").unwrap();
    let mut values = [0.0; 9];
    values[0] = 70e3;
    values[4] = 8000.0;
    values[5] = 800.0;
    let car = ridestudy::models::quarter_car::LayoutCar::new(1000.0, 100.0, 560e3, &net, values).unwrap();
    let q = 2.0 * std::f64::consts::PI.powi(2) * 1e-6 * 20.0;
    let v = car.variances(q, true, &mut ridestudy::numeric::state_space::CovarianceWorkspace::default()).unwrap();
    assert_relative_eq!(floats(&df, "rms_body_acc_wk")[0], v.body_acc_wk.sqrt(), max_relative = 1e-12);
    assert_relative_eq!(floats(&df, "rms_tyre_load")[0], v.tyre_load.sqrt(), max_relative = 1e-12);
    assert!(!df.get_column_names().iter().any(|c| c.as_str() == "f_u1"), "plain-only columns are not written");
    // the inputs no layout uses are left out (no column of NaN for c and c_copt, nor of 0 for b)
    let names: Vec<&str> = df.get_column_names().iter().map(|c| c.as_str()).collect();
    for unused in ["c", "c_copt", "b", "k_s", "k_n", "c_n", "b_n"] {
        assert!(!names.contains(&unused), "{unused} is written: {names:?}");
    }
    for used in ["k", "c_s", "b_s", "layout", "m_s", "m_n", "p"] {
        assert!(names.contains(&used), "{used} is missing: {names:?}");
    }
    let cases = [
        (base.replace("k | (c_s - b_s)", "k | (x_s - b_s)"), "first letter must be k"),
        (base.replace("k | (c_s - b_s)", "k | (c_q - b_s)"), "unknown element `c_q`"),
        (base.replace("k | (c_s - b_s)", "k - (c_s | b_s)"), "no path of springs"),
        (base.replace("k | (c_s - b_s)", "k_s | (c_s - b_s)"), "no main spring `k`"),
        (base.replace("c_s = 8000.0", "c_s = 0.0"), "`c_s`"),
        (base.replace("b_s = 800.0\n", ""), "uses element `b_s` but no value is given"),
        (base.replace("b_s = 800.0", "b_s = 800.0\nk_n = 1.0"), "`k_n` is not in any of the study's layouts"),
        (base.replace("band = \"full\"", "band = \"full\"\n[output]\ncolumns = [\"f_u1\"]"), "k | c | b layout only"),
    ];
    for (text, needle) in cases {
        write_study(tmp.path(), "bad.toml", &text);
        let (code, err) = stderr_of(&["check", "bad.toml"], tmp.path());
        assert_eq!(code, 2, "{needle}: {err}");
        assert!(err.contains(needle), "expected {needle:?} in:\n{err}");
    }
}

/// `ridestudy model` lists every input and output of each model from its specification, and
/// `--help` names every registered model; an unknown model is a usage error.
#[test]
fn model_listing_reads_the_specifications() {
    let tmp = tempfile::tempdir().unwrap();
    let help = String::from_utf8(ridestudy(tmp.path()).arg("--help").output().unwrap().stdout).unwrap();
    for model in ridestudy::models::ModelKind::ALL {
        assert!(help.contains(model.name()), "--help lists {model}");
        let o = ridestudy(tmp.path()).args(["model", model.name()]).output().unwrap();
        assert!(o.status.success());
        let text = String::from_utf8(o.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for name in model.inputs().iter().map(|i| i.name).chain(model.outputs().iter().map(|c| c.name)) {
            assert!(lines.iter().any(|l| l.split_whitespace().next() == Some(name)), "{model}: {name}");
        }
    }
    let (code, err) = stderr_of(&["model", "quater_car"], tmp.path());
    assert_eq!(code, 2);
    assert!(err.contains("quarter_car, pitch_plane, half_car"), "{err}");
}
