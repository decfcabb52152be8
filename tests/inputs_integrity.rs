//! Inputs that must be refused before anything runs (issue #27): a fixed value out of its
//! range, a label bounded as if it were a number, a huge value echoed whole in an error,
//! Slurm variables that do not parse, absurd road values, point counts that overflow and a
//! thread count no machine can run. Each is exit code 2 with a message that names the key
//! or the option, the value and what would be valid.

mod common;

use common::*;
use std::path::Path;

/// Runs `ridestudy args…` in `dir` and returns the exit code and the standard error.
fn stderr_of(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = ridestudy(dir).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Writes `text` as `bad.toml` and asserts that `check` refuses it with exit code 2 and a
/// message holding every one of `wanted`; returns the message.
fn refused(dir: &Path, text: &str, wanted: &[&str]) -> String {
    write_study(dir, "bad.toml", text);
    let (code, err) = stderr_of(dir, &["check", "bad.toml"]);
    assert_eq!(code, 2, "check should refuse\n{text}\nbut said:\n{err}");
    for w in wanted {
        assert!(err.contains(w), "the error should contain {w:?}:\n{err}\nfor\n{text}");
    }
    err
}

/// Writes `text` as `good.toml` and asserts that `check` accepts it.
fn accepted(dir: &Path, text: &str) {
    write_study(dir, "good.toml", text);
    let (code, err) = stderr_of(dir, &["check", "good.toml"]);
    assert_eq!(code, 0, "check should accept\n{text}\nbut said:\n{err}");
}

/// A quarter car whose `[fixed]` and `[axes]` the cases fill in.
fn quarter(fixed: &str, axes: &str) -> String {
    format!("name = \"q\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\np = 200000.0\n{fixed}\n[axes]\n{axes}\n")
}

/// The README's promise: a physically invalid fixed value is an error at check time, at its
/// line, naming the key, the value and the allowed range, whatever the axes (an axis value
/// invalid in itself, or a derived parameter, used to hide it).
#[test]
fn fixed_values_out_of_range_are_refused_at_check_time() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // k = 0 behind an axis whose first value is invalid too (line 6: k)
    let text = quarter("k = 0\nc = 1000.0", "mn_ms = [-0.1, 0.1]");
    refused(dir, &text, &["bad.toml:6:", "`k`", "0 is invalid", "must be finite and > 0"]);
    // a negative mass ratio, which makes m_n negative at every point (line 6: mn_ms)
    let text = quarter("mn_ms = -0.1\nc = 1000.0", "k = [10000.0, 20000.0]");
    refused(dir, &text, &["bad.toml:6:", "`mn_ms`", "-0.1", "m_n = -40", "must be finite and > 0"]);
    // the same with every value fixed: the ratio's line, not line 1
    let text = quarter("mn_ms = -0.1\nc = 1000.0\nk = 20000.0", "");
    refused(dir, &text, &["bad.toml:6:", "`mn_ms`", "-0.1"]);
    // a pitch plane's negative stiffness ratio
    let pitch = "name = \"pp\"\nmodel = \"pitch_plane\"\n[fixed]\nm_s = 1000.0\nl = 2.6\nchi = 0.5\nk2 = 28000.0\n\
                 eta = -1.0\nbeta = 0.0\n[axes]\nrho = [0.8, 1.2]\n";
    refused(dir, pitch, &["bad.toml:8:", "`eta`", "-1", "k1"]);
    // the fixed values are fine and only an axis value is not: per-point statuses
    accepted(dir, &quarter("k = 20000.0\nc = 1000.0", "mn_ms = [-0.1, 0.1]"));
    accepted(dir, &quarter("mn_ms = 0.1\nc = 1000.0", "k = [0.0, 20000.0]"));
}

/// A label (string) column has no order a bound can compare: `comfort <= 2` compared the
/// label's hidden index. It is refused in `[output] feasible`, a heatmap's `feasible`,
/// `[optimize] subject_to` and as an objective, naming the label and the number behind it.
#[test]
fn label_columns_cannot_be_bounded() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let road = "[road]\nclass = \"B\"\nu = 20.0\n";
    let grid = format!("{}{road}", quarter("mn_ms = 0.1", "k = [20000.0, 40000.0]\nc = [1000.0, 2000.0]"));
    let optimum = format!(
        "name = \"o\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\np = 200000.0\nmn_ms = 0.1\n{road}\
         [optimize]\nvary = {{ k = [10000.0, 100000.0], c = [300.0, 10000.0] }}\nminimize = \"rms_body_acc_wk\"\n"
    );
    let columns = "columns = [\"rms_body_acc_wk\", \"comfort\"]\n";
    let label = ["`comfort`", "label", "rms_body_acc_wk"];
    refused(dir, &format!("{grid}[output]\n{columns}feasible = [\"comfort <= 2\"]\n"), &label);
    refused(dir, &format!("{optimum}[output]\n{columns}feasible = [\"comfort <= 2\"]\n"), &label);
    refused(dir, &format!("{optimum}subject_to = [\"comfort <= 2\"]\n"), &label);
    refused(dir, &optimum.replace("minimize = \"rms_body_acc_wk\"", "minimize = \"comfort\""), &label);
    let heatmap = "plots = [{ heatmap = \"rms_body_acc_wk\", x = \"c\", y = \"k\", feasible = [\"comfort <= 2\"] }]\n";
    refused(dir, &format!("{grid}[output]\n{columns}{heatmap}"), &label);
    // a label input: the ISO class's roughness is `B`
    refused(dir, &format!("{optimum}subject_to = [\"class <= 2\"]\n"), &["`class`", "label", "`B`"]);
    refused(dir, &format!("{grid}[output]\nfeasible = [\"class >= 1\"]\n"), &["`class`", "label", "`B`"]);
    // the number behind the label is fine
    accepted(dir, &format!("{grid}[output]\n{columns}feasible = [\"rms_body_acc_wk <= 1.0\"]\n"));
}

/// Every value a study error echoes is shortened: its first characters and its length, never
/// 10 MB of it; and the error comes at once.
#[test]
fn huge_values_are_shortened_in_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let big = "x".repeat(10_000_000);
    let list = vec!["1"; 1_000_000].join(", ");
    let head = "name = \"q\"\nmodel = \"quarter_car\"\n";
    let car = format!("{head}[fixed]\nm_s = 400.0\np = 200000.0\nmn_ms = 0.1\nk = 20000.0\nc = 1000.0\n");
    let cases = [
        format!("name = \"{big}\"\nmodel = \"quarter_car\"\n"),
        format!("name = \"q\"\nmodel = \"{big}\"\n"),
        format!("{car}{big} = 1.0\n"),
        format!("{car}layout = \"k | {big}\"\n"),
        format!("{car}[axes]\nb = {{ linspace = [{list}] }}\n"),
        format!("{car}[axes]\nb = {{ {big} = [1.0, 2.0, 3] }}\n"),
        format!("{car}[output]\ncolumns = [\"{big}\"]\n"),
        format!("{car}[output]\nplots = [\"{big}\"]\n"),
        format!("{car}[output]\nfeasible = [\"{big} <= 1\"]\n"),
        format!("{car}[road]\nclass = \"{big}\"\nu = 20.0\n"),
        format!("{head}description = {{ x = \"{big}\" }}\n"),
        format!("{head}{big} = 1\n"),
    ];
    for text in &cases {
        write_study(dir, "bad.toml", text);
        let started = std::time::Instant::now();
        let (code, err) = stderr_of(dir, &["check", "bad.toml"]);
        let seconds = started.elapsed().as_secs_f64();
        let start: String = text.chars().take(60).collect();
        assert_eq!(code, 2, "{start}…: {}", &err[..err.len().min(2000)]);
        assert!(err.len() < 2000, "{start}…: an error of {} bytes:\n{}", err.len(), &err[..2000]);
        assert!(err.contains(" characters)"), "{start}…: the length of the value is not said:\n{err}");
        assert!(seconds < 5.0, "{start}…: {seconds} s to refuse");
    }
}

/// Environment variables and their values.
type Vars<'a> = &'a [(&'a str, &'a str)];

/// On a Slurm array task `run` takes its shard from the environment; a variable that does not
/// parse, or one without the other, used to run the whole study silently.
#[test]
fn slurm_variables_that_do_not_parse_are_usage_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_study(dir, "s.toml", &quarter("k = 20000.0\nc = 1000.0", "mn_ms = [0.1, 0.2]"));
    let cases: [(Vars, &[&str]); 6] = [
        (&[("SLURM_ARRAY_TASK_ID", "abc"), ("SLURM_ARRAY_TASK_COUNT", "4")], &["SLURM_ARRAY_TASK_ID", "\"abc\""]),
        (&[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "four")], &["SLURM_ARRAY_TASK_COUNT", "\"four\""]),
        (&[("SLURM_ARRAY_TASK_ID", "1")], &["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "not set"]),
        (&[("SLURM_ARRAY_TASK_COUNT", "4")], &["SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_ID", "not set"]),
        (
            &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "4"), ("SLURM_ARRAY_TASK_MIN", "x")],
            &["SLURM_ARRAY_TASK_MIN", "\"x\""],
        ),
        (&[("SLURM_ARRAY_TASK_ID", "-1"), ("SLURM_ARRAY_TASK_COUNT", "4")], &["SLURM_ARRAY_TASK_ID", "\"-1\""]),
    ];
    for (vars, wanted) in cases {
        let mut cmd = ridestudy(dir);
        cmd.args(["run", "s.toml", "-q"]).env_remove("SLURM_ARRAY_TASK_MIN");
        for (k, v) in vars {
            cmd.env(k, v);
        }
        let out = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{vars:?}: {err}");
        for w in wanted.iter().chain(&["--shard I/N", "unset"]) {
            assert!(err.contains(w), "{vars:?}: the error should contain {w:?}:\n{err}");
        }
        assert!(!dir.join("outputs/q").exists(), "{vars:?}: nothing may run");
    }
    // neither set: the whole study; both set: that shard
    let out = ridestudy(dir).args(["run", "s.toml", "-q"]).env_remove("SLURM_ARRAY_TASK_MIN").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (code, err) = stderr_of(dir, &["status", "outputs/q"]);
    assert_eq!(code, 0, "{err}");
    let out = ridestudy(dir)
        .args(["run", "s.toml", "-q", "--out", "sharded"])
        .env("SLURM_ARRAY_TASK_ID", "0")
        .env("SLURM_ARRAY_TASK_COUNT", "1")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A road value no road has (B = 1e308 overflowed into an "undamped resonance"; so did w =
/// 200 and a speed of 1e300 m/s with a large w) is refused at check time with its range,
/// fixed or on an axis.
#[test]
fn absurd_road_values_are_refused_at_check_time() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let car = quarter("mn_ms = 0.1\nk = 20000.0\nc = 1500.0", "");
    let road = |r: &str| format!("{car}[road]\n{r}\n");
    let axis = |a: &str, r: &str| format!("{}[road]\n{r}\n", car.replace("[axes]\n", &format!("[axes]\n{a}\n")));
    refused(dir, &road("B = 1e308\nu = 20.0"), &["`road.B`", "1e308", "(0, 1]"]);
    refused(dir, &road("B = 1e-6\nw = 200.0\nu = 20.0"), &["`road.w`", "200", "[0, 10]"]);
    refused(dir, &road("B = 1e-6\nw = -2.0\nu = 20.0"), &["`road.w`", "-2", "[0, 10]"]);
    refused(dir, &road("class = \"C\"\nu = 1e300"), &["`road.u`", "1e300", "(0, 1000]"]);
    refused(dir, &axis("B = [1e-6, 1e308]", "u = 20.0"), &["`axes.B`", "1e308", "(0, 1]"]);
    refused(dir, &axis("u = { linspace = [10.0, 2000.0, 3] }", "class = \"C\""), &["`axes.u`", "2000", "(0, 1000]"]);
    let sampled = format!("{}[sample]\nn = 8\n", axis("u = { uniform = [10.0, 2000.0] }", "class = \"C\""));
    refused(dir, &sampled, &["`axes.u`", "2000", "(0, 1000]"]);
    // the ISO classes and generous values are fine
    accepted(dir, &road("B = 1.0\nw = 10.0\nu = 1000.0"));
    accepted(dir, &road("class = \"H\"\nu = 0.5"));
    accepted(dir, &axis("B = [1e-9, 1e-3]", "w = 0.0\nu = 20.0"));
}

/// The point count of an optimisation with a trade-off curve is the grid's times the curve's
/// points; it wrapped past 2^64 to 0 ("points: 0", and `run` wrote an empty "complete"
/// folder). Every product is checked, and a study of more than 2^64 - 1 points is refused.
#[test]
fn point_counts_that_overflow_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let optimum = |points: u64| {
        format!(
            "name = \"o\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\np = 200000.0\n[axes]\n\
             mn_ms = {{ linspace = [0.05, 0.2, 1073741824] }}\nu = {{ linspace = [10.0, 40.0, 1073741824] }}\n\
             [road]\nclass = \"B\"\n[optimize]\nvary = {{ k = [10000.0, 100000.0], c = [300.0, 10000.0] }}\n\
             minimize = \"rms_body_acc_wk\"\npareto = {{ against = \"dlc\", points = {points} }}\n"
        )
    };
    // 2^60 outer points times 16 is exactly 2^64, which wrapped to 0; times 20 wrapped to 2^62
    for points in [16, 20] {
        let err = refused(dir, &optimum(points), &["`optimize.pareto.points`", "points", "2^64"]);
        assert!(err.contains(&points.to_string()), "{err}");
        let (code, err) = stderr_of(dir, &["run", "bad.toml", "--yes", "-q"]);
        assert_eq!(code, 2, "{err}");
        assert!(!dir.join("outputs/o").exists(), "a refused study writes nothing");
    }
    // the grid's own product, as before
    let grid = quarter(
        "c = 1000.0",
        "k = { linspace = [1e4, 2e4, 4294967296] }\nm_n = { linspace = [10.0, 50.0, 4294967296] }",
    );
    refused(dir, &grid, &["`axes`", "2^64"]);
}

/// `--threads` is bounded (100 000 panicked then hung; 5 000 ignored SIGTERM for minutes):
/// above the bound, a usage error naming the option and the bound.
#[test]
fn threads_above_the_bound_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_study(dir, "s.toml", &quarter("k = 20000.0\nc = 1000.0", "mn_ms = [0.1, 0.2]"));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let bound = (4 * cores).max(64);
    for threads in [bound + 1, 5000, 100_000] {
        let (code, err) = stderr_of(dir, &["run", "s.toml", "-q", "--threads", &threads.to_string()]);
        assert_eq!(code, 2, "--threads {threads}: {err}");
        assert!(err.contains("--threads") && err.contains(&format!("at most {bound}")), "--threads {threads}: {err}");
        assert!(!dir.join("outputs/q").exists());
    }
    let (code, err) = stderr_of(dir, &["run", "s.toml", "-q", "--threads", &bound.to_string()]);
    assert_eq!(code, 0, "--threads {bound}: {err}");
    let help = ridestudy(dir).args(["run", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("at most 64 or 4 per core"), "{help}");
}
