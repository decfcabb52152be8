//! Studies that cannot mean what they say are flagged (issue 28, part 2): plausibility notes
//! from the resolved points in `check` and at the start of `run`; a study whose every point
//! fails is an error; every error of a study file at once, in file order, with the same
//! did-you-mean everywhere; the distributions named; a refused rerun is a usage error; the
//! full car writes no NaN input in an `ok` row.

mod common;

use common::*;
use std::process::Output;

/// The quarter car of the tests: 400 kg on 20 kN/m, the tyre 8 k, c at c_opt.
const QUARTER: &str = "name = \"q\"\nmodel = \"quarter_car\"\ndescription = \"d\"\n[fixed]\nm_s = 400.0\nm_n = 40.0\np_k = 8.0\nc_copt = 1.0\n";

fn check(text: &str) -> (Output, String, String) {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "s.toml", text);
    let out = ridestudy(tmp.path()).args(["check", "s.toml"]).output().unwrap();
    let (o, e) = (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned());
    (out, o, e)
}

fn run(text: &str) -> (Output, String, tempfile::TempDir) {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "s.toml", text);
    let out = ridestudy(tmp.path()).args(["run", "s.toml", "-q"]).output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    (out, e, tmp)
}

fn notes(text: &str) -> Vec<String> {
    text.lines().filter(|l| l.contains("note:")).map(String::from).collect()
}

#[test]
fn a_spring_in_kn_per_m_gets_a_sag_and_a_mode_note() {
    let text = format!("{QUARTER}k = 25.0\n[axes]\nu = [20.0, 30.0]\n[road]\nclass = \"C\"\n");
    let (out, stdout, _) = check(&text);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    let n = notes(&stdout);
    let sag: Vec<&String> = n.iter().filter(|l| l.contains("static sag")).collect();
    assert_eq!(sag.len(), 1, "one sag note per study, not per point: {n:?}");
    assert!(sag[0].contains("k = 25") && sag[0].contains("m_s = 400") && sag[0].contains("1-50 cm"), "{}", sag[0]);
    assert!(n.iter().any(|l| l.contains("body mode") && l.contains("0.3-5 Hz")), "{n:?}");
    // the run says the same before it starts, and runs
    let (out, stderr, _tmp) = run(&text);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(notes(&stderr).iter().any(|l| l.contains("static sag") && l.contains("k = 25")), "{stderr}");
}

#[test]
fn a_range_of_offending_values_is_one_note() {
    let text = format!("{QUARTER}[axes]\nk = [10.0, 20.0, 40.0, 20000.0]\n");
    let (_, stdout, _) = check(&text);
    let sag: Vec<String> = notes(&stdout).into_iter().filter(|l| l.contains("static sag")).collect();
    assert_eq!(sag.len(), 1, "{stdout}");
    assert!(sag[0].contains("3 of 4 points") && sag[0].contains("k = 10-40"), "{}", sag[0]);
}

#[test]
fn a_plausible_car_gets_no_note() {
    let (out, stdout, _) = check(&format!("{QUARTER}k = 20000.0\n[road]\nclass = \"C\"\nu = 20.0\n"));
    assert_eq!(out.status.code(), Some(0));
    assert!(notes(&stdout).is_empty(), "{stdout}");
}

#[test]
fn a_road_band_above_every_mode_gets_a_note() {
    let (out, stdout, _) =
        check(&format!("{QUARTER}k = 20000.0\n[road]\nclass = \"C\"\nu = 20.0\nband = [200.0, 5000.0]\n"));
    assert_eq!(out.status.code(), Some(0));
    let n = notes(&stdout);
    assert!(n.iter().any(|l| l.contains("band = [200, 5000] Hz") && l.contains("no mode")), "{n:?}");
}

#[test]
fn a_peak_on_the_peak_band_edge_gets_a_note() {
    let text = format!(
        "{QUARTER}k = 20000.0\n[output]\ncolumns = [\"peak_body_acc\", \"f_peak_body_acc\"]\npeak_band = [200.0, 300.0]\n"
    );
    let (out, stdout, _) = check(&text);
    assert_eq!(out.status.code(), Some(0));
    let n = notes(&stdout);
    assert!(n.iter().any(|l| l.contains("f_peak_body_acc") && l.contains("edge") && l.contains("peak_band")), "{n:?}");
}

#[test]
fn contour_levels_outside_the_data_get_a_note() {
    let text = format!(
        "{QUARTER}[axes]\nk = [15000.0, 20000.0, 25000.0]\nc = [1000.0, 1500.0, 2000.0]\n[road]\nclass = \"C\"\nu = 20.0\n[output]\nplots = [{{ heatmap = \"rms_body_acc_wk\", x = \"k\", y = \"c\", levels = [100.0, 200.0] }}]\n"
    )
    .replace("c_copt = 1.0\n", "");
    let (out, stdout, stderr) = check(&text);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let n = notes(&stdout);
    assert!(
        n.iter().any(|l| l.contains("rms_body_acc_wk") && l.contains("levels") && l.contains("no contour")),
        "{n:?}"
    );
}

/// Every point over-determined: m_n = 40 kg is 0.1 of 400 kg, never 0.2 or 0.3.
fn all_failing() -> String {
    format!("{QUARTER}[axes]\nmn_ms = [0.2, 0.3]\nk = {{ linspace = [15000.0, 25000.0, 5] }}\n")
}

#[test]
fn a_study_whose_every_point_fails_is_an_error() {
    let (out, stderr, _tmp) = run(&all_failing());
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("every one of the 10 points failed"), "{stderr}");
    assert!(stderr.contains("10 over-determined"), "the status counts: {stderr}");
    assert!(stderr.contains("point 0: over-determined"), "the first point's reason: {stderr}");
    let (out, stdout, stderr) = check(&all_failing());
    assert_eq!(out.status.code(), Some(1), "{stdout}{stderr}");
    assert!(
        stderr.contains("every one of the 10 points fails") && stderr.contains("point 0: over-determined"),
        "{stderr}"
    );
}

#[test]
fn every_error_of_a_study_is_reported_in_file_order() {
    let text = "name = \"x\"\nmodel = \"quarter_car\"\ndescription = \"d\"\n[fixed]\nm_s = -400.0\nm_n = 40.0\np_k = 8.0\nc_copt = 1.0\nk = 20000.0\n[output]\ncolumns = [\"f_u3\"]\nplots = [\"nodes\"]\n";
    let (out, _, stderr) = check(text);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let mass = stderr.find(":5: `m_s`").unwrap_or_else(|| panic!("the negative mass: {stderr}"));
    let column = stderr.find(":11: `output.columns`").unwrap_or_else(|| panic!("the column: {stderr}"));
    // the plot of the same table is not hidden behind the column
    let plot = stderr.find(":12: `output.plots`").unwrap_or_else(|| panic!("the plot: {stderr}"));
    assert!(mass < column && column < plot, "file order: {stderr}");
    assert!(stderr.contains("did you mean `f_u1`?"), "{stderr}");
    assert!(stderr.contains("3 errors"), "{stderr}");
}

#[test]
fn errors_of_different_tables_are_all_reported() {
    let text = "name = \"x\"\nmodel = \"quarter_car\"\ndescription = \"d\"\n[fixed]\nm_s = -400.0\nm_n = 40.0\np_k = 8.0\nc_copt = 1.0\nk = 20000.0\n[output]\nplots = [\"nodes\"]\n";
    let (out, _, stderr) = check(text);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let mass = stderr.find(":5: `m_s`").unwrap_or_else(|| panic!("the negative mass: {stderr}"));
    let plot = stderr.find(":11: `output.plots`").unwrap_or_else(|| panic!("the plot: {stderr}"));
    assert!(mass < plot, "{stderr}");
}

#[test]
fn a_seat_column_on_the_quarter_car_suggests_the_body() {
    let (out, _, stderr) = check(&format!(
        "{QUARTER}k = 20000.0\n[road]\nclass = \"C\"\nu = 20.0\n[output]\ncolumns = [\"rms_seat_acc_wk\"]\n"
    ));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("did you mean `rms_body_acc_wk`?"), "{stderr}");
    let (_, _, stderr) = check(&format!(
        "{QUARTER}k = 20000.0\n[road]\nclass = \"C\"\nu = 20.0\n[output]\nsummary_sort = \"rms_seat_acc_wk\"\n"
    ));
    assert!(stderr.contains("did you mean `rms_body_acc_wk`?"), "{stderr}");
}

#[test]
fn an_unknown_distribution_names_those_that_exist() {
    let (out, _, stderr) = check(&format!("{QUARTER}[axes]\nk = {{ normal = [20000.0, 1000.0] }}\n[sample]\nn = 8\n"));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("`normal` is not a distribution"), "{stderr}");
    assert!(stderr.contains("uniform") && stderr.contains("log_uniform"), "{stderr}");
}

#[test]
fn a_rerun_that_needs_resume_or_force_is_a_usage_error() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "s.toml", &format!("{QUARTER}[axes]\nk = [15000.0, 20000.0]\n"));
    assert!(ridestudy(tmp.path()).args(["run", "s.toml", "-q"]).status().unwrap().success());
    write_study(tmp.path(), "s.toml", &format!("{QUARTER}[axes]\nk = [15000.0, 21000.0]\n"));
    let out = ridestudy(tmp.path()).args(["run", "s.toml", "-q"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--force"), "{stderr}");
    assert_eq!(out.status.code(), Some(2), "{stderr}");
}

#[test]
fn the_full_car_writes_no_nan_input_in_an_ok_row() {
    // c1/k1 != c2/k2 and p1/k1 != p2/k2: neither beta nor p_k exists for this car
    let text = "name = \"fc\"\nmodel = \"full_car\"\ndescription = \"d\"\n[fixed]\nm_s = 1400.0\nr_x = 0.6\nrho = 1.0\na1 = 1.2\na2 = 1.5\nt1 = 1.55\nt2 = 1.53\nk1 = 24000.0\nk2 = 22000.0\nc1 = 2000.0\nc2 = 1500.0\nmn_ms = 0.11\np1 = 220000.0\np2 = 200000.0\nx_seat = 0.1\ny_seat = 0.37\n[axes]\nk_arb1 = [0.0, 20000.0]\n[road]\nclass = \"C\"\nu = 25.0\ncoherence = \"identical\"\n";
    let (out, stderr, tmp) = run(text);
    assert!(out.status.success(), "{stderr}");
    let df = read_table(&tmp.path().join("outputs/fc/results"));
    let status: Vec<String> =
        df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect();
    assert!(status.iter().all(|s| s == "ok"), "{status:?}");
    for &i in ridestudy::models::ModelKind::FullCar.inputs().iter().map(|i| i.name).collect::<Vec<_>>().iter() {
        let Ok(c) = df.column(i) else { continue };
        let Ok(values) = c.f64() else { continue };
        assert!(values.iter().all(|v| v.is_some_and(|v| !v.is_nan())), "input {i} has NaN in an ok row");
    }
    // given, they are written
    let text = text
        .replace("c1 = 2000.0\nc2 = 1500.0\n", "beta = 0.08\n")
        .replace("p1 = 220000.0\np2 = 200000.0\n", "p_k = 9.0\n");
    let (out, stderr, tmp) = run(&text);
    assert!(out.status.success(), "{stderr}");
    let df = read_table(&tmp.path().join("outputs/fc/results"));
    assert_eq!(floats(&df, "beta"), vec![0.08, 0.08]);
    assert_eq!(floats(&df, "p_k"), vec![9.0, 9.0]);
}

#[test]
fn the_half_car_writes_no_nan_input_in_an_ok_row() {
    // the shipped Latin hypercube draws c1 and c2 apart: the car has no proportional damping
    let study = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/lhs-half-car.toml");
    let tmp = tempfile::tempdir().unwrap();
    let out = ridestudy(tmp.path()).arg("run").arg(&study).args(["--out", "out", "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let df = read_table(&tmp.path().join("out/lhs-half-car/results"));
    let status: Vec<String> =
        df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect();
    let ok: Vec<usize> = (0..status.len()).filter(|&r| status[r] == "ok").collect();
    assert!(!ok.is_empty(), "{status:?}");
    for input in ridestudy::models::ModelKind::HalfCar.inputs() {
        let Ok(c) = df.column(input.name) else { continue };
        let Ok(values) = c.f64() else { continue };
        let nan = ok.iter().filter(|&&r| values.get(r).is_none_or(f64::is_nan)).count();
        assert_eq!(nan, 0, "input {} is NaN in {nan} of {} ok rows", input.name, ok.len());
    }
    // p_k is given, and written
    assert!(floats(&df, "p_k").iter().all(|&p| p == 8.0));
}
