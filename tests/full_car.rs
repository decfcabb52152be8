//! The full car's study file end to end: `[road] coherence` is required, refused elsewhere
//! and checked at its line; a car that is not physical (a negative track) and a missing
//! parameter are named at check time; a coherence axis runs and the frequency-response table
//! is written on request.

mod common;

use common::*;

const STUDY: &str = r#"
name = "fc"
model = "full_car"
[fixed]
m_s = 1400.0
r_x = 0.6
rho = 1.0
a1 = 1.215
a2 = 1.485
t1 = 1.55
t2 = 1.53
k1 = 24000.0
k2 = 22000.0
beta = 0.08
mn_ms = 0.11
p_k = 9.0
x_seat = 0.1
y_seat = 0.37
k_arb1 = 20000.0
[road]
class = "C"
u = 25.0
COHERENCE
"#;

/// `ridestudy check` on `text`: (success, stderr).
fn check(text: &str) -> (bool, String) {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "fc.toml", text);
    let out = ridestudy(tmp.path()).args(["check", "fc.toml"]).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn coherence_is_required_and_checked() {
    for good in ["coherence = \"independent\"", "coherence = { model = \"isotropic\" }"] {
        let (ok, err) = check(&STUDY.replace("COHERENCE", good));
        assert!(ok, "{good}: {err}");
    }
    for (bad, says) in [
        ("", "`coherence`: under-determined"),
        ("coherence = \"partial\"", "unknown coherence \"partial\""),
        ("coherence = { model = \"isotropic\", b = 1.0 }", "`road.coherence.b`: unknown key"),
        ("coherence = 0.5", "road.coherence"),
    ] {
        let (ok, err) = check(&STUDY.replace("COHERENCE", bad));
        assert!(!ok && err.contains(says), "{bad:?}: {err}");
    }
    let half = r#"
name = "hc"
model = "half_car"
[fixed]
m_s = 1000.0
J_y = 1620.0
a1 = 1.2
a2 = 1.5
k1 = 31500.0
k2 = 28000.0
beta = 0.0936
mn_ms = 0.1
p_k = 8.0
x_seat = 0.0
[road]
class = "C"
u = 20.0
coherence = "independent"
"#;
    let (ok, err) = check(half);
    assert!(!ok && err.contains("`road.coherence`: half_car runs on one track"), "{err}");
}

#[test]
fn unphysical_and_missing_parameters_are_named() {
    let study = STUDY.replace("COHERENCE", "coherence = \"independent\"");
    let (ok, err) = check(&study.replace("t1 = 1.55", "t1 = -1.55"));
    assert!(!ok && err.contains("`t1`: -1.55 is invalid: must be finite and > 0"), "{err}");
    let (ok, err) = check(&study.replace("r_x = 0.6\n", ""));
    assert!(!ok && err.contains("`J_x`") && err.contains("`r_x`"), "{err}");
    let (ok, err) = check(&study.replace("t2 = 1.53\n", ""));
    assert!(!ok && err.contains("track widths `t1` and `t2`"), "{err}");
    // a seat outside the car is a point of the rigid body: allowed
    let (ok, err) = check(&study.replace("y_seat = 0.37", "y_seat = 2.5"));
    assert!(ok, "{err}");
}

/// A coherence axis and the frequency-response table: on identical tracks no roll, the
/// antisymmetric gains there as elsewhere (they do not depend on the coherence).
#[test]
fn a_coherence_axis_runs_with_its_frequency_responses() {
    let tmp = tempfile::tempdir().unwrap();
    let text = STUDY.replace("COHERENCE", "")
        + "[axes]\ncoherence = [\"identical\", \"isotropic\"]\n[output]\nfrf = true\nfrf_band = [0.5, 20.0]\nfrf_points = 16\n";
    write_study(tmp.path(), "fc.toml", &text);
    let out = ridestudy(tmp.path()).args(["run", "fc.toml", "--out"]).arg(tmp.path()).arg("-q").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join("fc").join("results"));
    let roll = floats(&df, "rms_roll_acc");
    assert!(roll[0].abs() < f64::MIN_POSITIVE && roll[1] > 0.1, "{roll:?}");
    let frf = read_table(&tmp.path().join("fc").join("frf"));
    assert_eq!(frf.height(), 32);
    let roll_gain = floats(&frf, "roll_acc_a");
    for i in 0..16 {
        assert!((roll_gain[i] - roll_gain[16 + i]).abs() <= 1e-12 * roll_gain[i], "{i}");
    }
}
