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
