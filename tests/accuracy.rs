//! The certified road statistics end to end: what a row says about its own accuracy. An
//! undamped resonance in the band is +inf with a status; a lightly damped car is certified
//! (status ok, `rms_error` within `rtol`); a deliberately coarse fixed grid keeps its value
//! and says it is not within `rtol`; a bad `rtol` is refused at check time.

mod common;

use common::*;

const STUDY: &str = r#"
name = "acc"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 77500.0
p = 560000.0
[axes]
c = [0.0, 200.0, 6614.0]
[road]
B = 1e-6
u = 20.0
band = [0.5, 80.0]
METHOD
[output]
columns = ["rms_body_acc", "rms_body_acc_wk", "rms_tyre_load", "rms_travel", "dlc", "rms_error"]
"#;

fn run(method: &str) -> (Vec<String>, polars::prelude::DataFrame) {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "acc.toml", &STUDY.replace("METHOD", method));
    let out = ridestudy(tmp.path()).args(["run", "acc.toml", "-q"]).output().unwrap();
    let df = read_table(&tmp.path().join("outputs/acc/results"));
    let status: Vec<String> =
        df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect();
    // a study none of whose points is ok is an error (exit 1), its rows written all the same
    let code = if status.iter().any(|s| s == "ok") { 0 } else { 1 };
    assert_eq!(out.status.code(), Some(code), "{}", String::from_utf8_lossy(&out.stderr));
    (status, df)
}

#[test]
fn undamped_resonance_is_infinite_and_light_damping_is_certified() {
    let (status, df) = run("");
    assert!(status[0].contains("undamped resonance"), "{status:?}");
    for column in ["rms_body_acc", "rms_tyre_load", "rms_travel", "dlc"] {
        assert_eq!(floats(&df, column)[0], f64::INFINITY, "{column}");
    }
    assert_eq!(&status[1..], ["ok", "ok"], "c = 200 N s/m (ζ = 0.011) is certified");
    let errors = floats(&df, "rms_error");
    assert!(errors[1] <= 0.5e-8 && errors[2] <= 0.5e-8, "{errors:?}");
    // the same row from a fixed grid fine enough for ζ = 0.011 (16 385 points, whose own
    // estimate certifies it), a second method end to end
    let (fine_status, fine) = run("method = \"quadrature\"\npoints = 16385");
    assert_eq!(fine_status[1], "ok");
    for column in ["rms_body_acc", "rms_body_acc_wk", "rms_tyre_load", "rms_travel"] {
        let (a, b) = (floats(&df, column)[1], floats(&fine, column)[1]);
        assert!((a / b - 1.0).abs() < 1e-8, "{column}: {a} vs {b}");
    }
}

#[test]
fn a_coarse_fixed_grid_says_it_is_not_within_rtol() {
    let (status, df) = run("method = \"quadrature\"\npoints = 32");
    assert!(status[1].starts_with("uncertified"), "{status:?}");
    let errors = floats(&df, "rms_error");
    assert!(errors[1] > 0.5e-8, "{errors:?}");
    assert!(floats(&df, "rms_tyre_load")[1].is_finite(), "the value is kept");
    // a fine grid on the well-damped car is within rtol
    let (status, _) = run("method = \"quadrature\"\npoints = 4096");
    assert_eq!(status[2], "ok", "{status:?}");
}

#[test]
fn rtol_is_validated() {
    let tmp = tempfile::tempdir().unwrap();
    for (rtol, ok) in [("0.0", false), ("1e-16", false), ("0.5", false), ("1e-6", true)] {
        write_study(tmp.path(), "r.toml", &STUDY.replace("METHOD", &format!("rtol = {rtol}")));
        let out = ridestudy(tmp.path()).args(["check", "r.toml"]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.success(), ok, "rtol = {rtol}: {err}");
        if !ok {
            assert_eq!(out.status.code(), Some(2));
            assert!(err.contains("road.rtol") && err.contains("1e-13"), "{err}");
        }
    }
}
