//! Physics edge cases never panic or print a silent NaN: η = 1, η = ρ = 1, c = 0, c = ∞, an
//! inertance large enough that k − bΩ² changes sign in the band, overdamped modes, p → ∞,
//! masses near zero and values at 1e±300. Every row either has finite (or meaningfully
//! infinite) outputs or a status that says why not; and the cars that make sense among them
//! compute (status `ok`, finite RMS), while the undamped ones give +inf with their status.

mod common;

use common::*;
use polars::prelude::*;

fn run_and_check(name: &str, text: &str) -> DataFrame {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "edge.toml", text);
    let out = ridestudy(tmp.path()).args(["run", "edge.toml", "-q"]).output().unwrap();
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join(format!("outputs/{name}/results")));
    let status: Vec<String> =
        df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect();
    for col in df.columns() {
        let Ok(values) = col.f64() else { continue };
        for (row, v) in values.iter().enumerate() {
            if v.is_some_and(f64::is_nan) && status[row] == "ok" && !is_input(name, col.name()) {
                panic!("{name}: row {row} has NaN in `{}` with status ok", col.name());
            }
        }
    }
    df
}

/// Inputs may legitimately be NaN (a ratio that does not exist, such as β of a car that is
/// not proportionally damped).
fn is_input(name: &str, column: &str) -> bool {
    let model = match name {
        "edge-qc" => ridestudy::models::ModelKind::QuarterCar,
        "edge-pp" => ridestudy::models::ModelKind::PitchPlane,
        _ => ridestudy::models::ModelKind::HalfCar,
    };
    model.input_index(column).is_some()
}

fn statuses(df: &DataFrame) -> Vec<String> {
    df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect()
}

fn col(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name).unwrap().f64().unwrap().iter().map(|v| v.unwrap_or(f64::NAN)).collect()
}

/// The status every row with an undamped resonance in the band must have.
const UNDAMPED: &str = "an undamped resonance inside the band makes the variance infinite";

#[test]
fn quarter_car_edges() {
    let df = run_and_check(
        "edge-qc",
        r#"
name = "edge-qc"
model = "quarter_car"
[fixed]
k = 70000.0
[axes]
m_s = [1e-300, 1e-3, 1000.0, 1e300]
mn_ms = [1e-12, 0.1]
p_k = [1.0, 8.0, 1e12]
c_copt = [0.0, 1.0, 50.0, inf]
b = [0.0, 10000.0]
[road]
B = 1e-6
u = 20.0
band = [0.5, 80.0]
"#,
    );
    assert_eq!(df.height(), 4 * 2 * 3 * 4 * 2);
    let s = statuses(&df);
    let (m_s, mn_ms, p_k, c_copt) = (col(&df, "m_s"), col(&df, "mn_ms"), col(&df, "p_k"), col(&df, "c_copt"));
    let acc = col(&df, "rms_body_acc");
    for i in 0..df.height() {
        let plausible = m_s[i] == 1000.0 && mn_ms[i] == 0.1 && p_k[i] == 8.0;
        if plausible && (c_copt[i] == 0.0 || c_copt[i].is_infinite()) {
            // c = 0 and the stuck damper resonate undamped: +inf kept, with the status
            assert_eq!(s[i], UNDAMPED, "row {i}");
            assert!(acc[i].is_infinite(), "row {i}: {}", acc[i]);
        } else if plausible {
            assert_eq!(s[i], "ok", "row {i}: c/c_opt = {}", c_copt[i]);
            assert!(acc[i].is_finite() && acc[i] > 0.0, "row {i}");
        }
    }
}

#[test]
fn quarter_car_full_band_edges() {
    run_and_check(
        "edge-qc",
        r#"
name = "edge-qc"
model = "quarter_car"
[fixed]
m_s = 1000.0
mn_ms = 0.1
k = 70000.0
[axes]
p_k = [1.0, 8.0, 1e15]
c_copt = [0.0, 1e-9, 1.0, 1e9, inf]
b = [0.0, 1e6]
[road]
B = 1e-6
u = 20.0
band = "full"
"#,
    );
}

#[test]
fn pitch_plane_edges() {
    let df = run_and_check(
        "edge-pp",
        r#"
name = "edge-pp"
model = "pitch_plane"
[fixed]
l = 2.6
chi = 0.5
k2 = 28000.0
[axes]
m_s = [1e-300, 1000.0, 1e300]
eta = [0.5, 1.0, 1.5]
rho = [0.5, 1.0, 1.5]
beta = [0.0, 0.09, 5.0]
"#,
    );
    let s = statuses(&df);
    let (m_s, eta, rho) = (col(&df, "m_s"), col(&df, "eta"), col(&df, "rho"));
    for i in 0..df.height() {
        if eta[i] == 1.0 && rho[i] == 1.0 {
            assert!(s[i].starts_with("degenerate: eta = rho = 1"), "row {i}: {}", s[i]);
        } else if m_s[i] == 1000.0 {
            assert_eq!(s[i], "ok", "row {i}: eta {} rho {}", eta[i], rho[i]);
        }
    }
}

#[test]
fn half_car_edges() {
    let df = run_and_check(
        "edge-hc",
        r#"
name = "edge-hc"
model = "half_car"
[fixed]
l = 2.7
chi = 0.55
k2 = 28000.0
x_seat = -0.3
mn_ms = 0.1
[axes]
m_s = [1e-300, 1000.0, 1e300]
eta = [1.0, 0.9]
rho = [1.0, 0.9]
beta = [0.0, 0.09, 5.0]
p_k = [8.0, 1e12]
[road]
class = "C"
u = 20.0
"#,
    );
    let s = statuses(&df);
    let (m_s, beta, p_k) = (col(&df, "m_s"), col(&df, "beta"), col(&df, "p_k"));
    let seat = col(&df, "rms_seat_acc");
    for i in 0..df.height() {
        if m_s[i] != 1000.0 || p_k[i] != 8.0 {
            continue;
        }
        if beta[i] == 0.0 {
            assert_eq!(s[i], UNDAMPED, "row {i}");
            assert!(seat[i].is_infinite(), "row {i}");
        } else {
            assert_eq!(s[i], "ok", "row {i}: beta {}", beta[i]);
            assert!(seat[i].is_finite() && seat[i] > 0.0, "row {i}");
        }
    }
}

/// At ρ = 1 the nodes sit exactly on the axles (10.80): a node on an axle is in the
/// wheelbase, and a node within 1e-9·l of one is on it, so `node_in_wheelbase_*` is 1 for
/// both modes on either side of ρ = 1 and at it, for every η ≠ 1, never flickering.
#[test]
fn nodes_on_the_axles_are_in_the_wheelbase() {
    let df = run_and_check(
        "edge-axle",
        r#"
name = "edge-axle"
model = "pitch_plane"
[fixed]
l = 2.6
chi = 0.45
m_s = 1000.0
k2 = 28000.0
beta = 0.09
[axes]
rho = [0.999999999999, 1.0, 1.000000000001]
eta = [0.5, 0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5]
[output]
columns = ["d_1", "d_2", "node_in_wheelbase_1", "node_in_wheelbase_2"]
"#,
    );
    let (d1, d2) = (col(&df, "d_1"), col(&df, "d_2"));
    let (w1, w2) = (col(&df, "node_in_wheelbase_1"), col(&df, "node_in_wheelbase_2"));
    for i in 0..df.height() {
        for d in [d1[i], d2[i]] {
            assert!((d - 1.17).abs() < 1e-9 || (d + 1.43).abs() < 1e-9, "row {i}: node {d} is not on an axle");
        }
        assert_eq!((w1[i], w2[i]), (1.0, 1.0), "row {i}");
    }
}
