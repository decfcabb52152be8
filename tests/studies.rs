//! The shipped studies reproduce the chapter. `ridestudy run studies/` is run once, as the
//! README's first command does (the manual `overnight` must be skipped), and the key numbers of
//! each study's table are checked against the corrected values of
//! `../shared/reference/errata.md` (quoted here with their section), against closed forms, or
//! against the physics the study is meant to show. `overnight` runs on a 3⁴ subset of its grid.

mod common;

use common::*;
use polars::prelude::*;
use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

/// The shipped studies, run once into a temporary folder by `ridestudy run studies/`.
fn shipped() -> &'static Path {
    static RUN: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    RUN.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let o =
            ridestudy(tmp.path()).arg("run").arg(studies()).arg("--out").arg(tmp.path()).arg("-q").output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        tmp
    })
    .path()
}

/// The results table of a shipped study, sorted by point; every row must be `ok`.
fn table(study: &str) -> DataFrame {
    let df = read_table(&shipped().join(study).join("results"));
    let status = strings(&df, "status");
    assert!(status.iter().all(|s| s == "ok"), "{study}: {status:?}");
    df
}

fn strings(df: &DataFrame, name: &str) -> Vec<String> {
    df.column(name).unwrap().str().unwrap().iter().map(|s| s.unwrap_or("(null)").to_string()).collect()
}

/// Asserts |x − want| ≤ rel·|want|.
#[track_caller]
fn close(what: &str, x: f64, want: f64, rel: f64) {
    assert!((x - want).abs() <= rel * want.abs(), "{what}: {x} against {want} (rel {rel:e})");
}

/// The row whose columns `a`, `b` equal the given values.
fn row2(df: &DataFrame, a: (&str, f64), b: (&str, f64)) -> usize {
    let (xa, xb) = (floats(df, a.0), floats(df, b.0));
    let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs();
    (0..df.height()).find(|&i| same(xa[i], a.1) && same(xb[i], b.1)).unwrap_or_else(|| panic!("no row {a:?}, {b:?}"))
}

#[test]
fn the_folder_run_skips_overnight_and_runs_the_rest() {
    let mut expected: Vec<String> = std::fs::read_dir(studies())
        .unwrap()
        .flatten()
        .filter_map(|e| e.file_name().to_string_lossy().strip_suffix(".toml").map(str::to_string))
        .filter(|s| s != "overnight")
        .collect();
    expected.sort();
    let mut ran: Vec<String> = std::fs::read_dir(shipped())
        .unwrap()
        .flatten()
        .filter(|e| e.path().join("manifest.json").exists())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    ran.sort();
    assert_eq!(ran, expected);
}

/// Exercises 10.10.1 and 10.10.2: the node tables at the book's rounding, and the errata's
/// six-digit values of three cases; d_rear·d_front = −ρ a1 a2 on every row.
#[test]
fn exercise_node_tables() {
    // the book's tables (l = 2.6 m, χ = 0.5), as corrected by the errata: (η, ρ, d_rear, d_front)
    type Case = (f64, f64, f64, f64);
    let book: [(&str, &[Case]); 2] = [
        (
            "exercise-10-10-1",
            &[
                (0.95, 0.95, 3.06, -0.52),
                (0.99, 0.95, 13.06, -0.12),
                (0.9, 0.95, 2.03, -0.79),
                (0.6, 0.95, 1.40, -1.14),
                (0.3, 0.95, 1.33, -1.21),
            ],
        ),
        (
            "exercise-10-10-2",
            &[
                (0.95, 0.95, 3.06, -0.52),
                (0.95, 0.9, 5.35, -0.28),
                (0.95, 0.8, 10.27, -0.13),
                (0.95, 1.0, 1.3, -1.3),
                (0.95, 1.1, 0.34, -5.41),
                (1.1, 1.1, 3.29, -0.56),
            ],
        ),
    ];
    for (study, cases) in book {
        let df = table(study);
        assert_eq!(df.height(), cases.len(), "{study}");
        let (d_rear, d_front) = (floats(&df, "d_rear"), floats(&df, "d_front"));
        for &(eta, rho, rear, front) in cases {
            let i = row2(&df, ("eta", eta), ("rho", rho));
            assert!((d_rear[i] - rear).abs() <= 0.0051, "{study} η = {eta}, ρ = {rho}: d_rear {}", d_rear[i]);
            assert!((d_front[i] - front).abs() <= 0.0051, "{study} η = {eta}, ρ = {rho}: d_front {}", d_front[i]);
        }
        let rho = floats(&df, "rho");
        for i in 0..df.height() {
            close("d_rear·d_front = −ρ a1 a2", d_rear[i] * d_front[i], -rho[i] * 1.3 * 1.3, 1e-12);
        }
    }
    // errata, "Exercises 10.10.1 and 10.10.2"
    for (study, eta, rho, rear, front) in [
        ("exercise-10-10-1", 0.95, 0.95, 3.05972, -0.524721),
        ("exercise-10-10-2", 0.95, 1.1, 0.343407, -5.41341),
        ("exercise-10-10-2", 1.1, 1.1, 3.29431, -0.564307),
    ] {
        let df = table(study);
        let i = row2(&df, ("eta", eta), ("rho", rho));
        close("d_rear", floats(&df, "d_rear")[i], rear, 2e-6);
        close("d_front", floats(&df, "d_front")[i], front, 2e-6);
    }
}

/// Section 10.7.2 and its J_y = 1980 variant (errata, "Pitch plane, section 10.7.2").
#[test]
fn example_10_7_2() {
    let df = table("example-10-7-2");
    let j_y = floats(&df, "J_y");
    let [f_1, f_2, d_1, d_2, f_d1, f_d2, zeta_1, zeta_2] =
        ["f_1", "f_2", "d_1", "d_2", "f_d1", "f_d2", "zeta_1", "zeta_2"].map(|c| floats(&df, c));
    let bounce: Vec<u32> = df.column("bounce_mode").unwrap().u32().unwrap().into_no_null_iter().collect();
    let i = j_y.iter().position(|&j| j == 1620.0).unwrap();
    close("f_1", f_1[i], 58.2409f64.sqrt() / TAU, 1e-6);
    close("f_2", f_2[i], 68.1480f64.sqrt() / TAU, 1e-6);
    close("d_1", d_1[i], 3.33566, 2e-6);
    close("d_2", d_2[i], -0.485661, 2e-6);
    assert_eq!(bounce[i], 1);
    // μ with the printed β = 0.0936: −2.72567 ± 7.12822i, −3.18933 ± 7.61421i
    for (f_d, zeta, re, im) in [(f_d1[i], zeta_1[i], 2.72567, 7.12822), (f_d2[i], zeta_2[i], 3.18933, 7.61421)] {
        close("f_d", f_d, im / TAU, 2e-6);
        close("ζ", zeta, re / f64::hypot(re, im), 5e-6);
    }
    // J_y = 1980: the lower mode pitches about a node 0.6766 m behind G_s, the higher one bounces
    let i = j_y.iter().position(|&j| j == 1980.0).unwrap();
    close("f_1 (J_y = 1980)", f_1[i], 1.1619, 5e-5);
    close("f_2 (J_y = 1980)", f_2[i], 1.2424, 5e-5);
    close("d_1 (J_y = 1980)", d_1[i], 0.6766, 1e-4);
    close("d_2 (J_y = 1980)", d_2[i], -2.9266, 5e-5);
    assert_eq!(bounce[i], 2);
}

/// Fig. 10.7's car (errata, "Quarter car ... Fig. 10.7 data"), at c = 0, c_opt/2, c_opt,
/// 2 c_opt and ∞.
#[test]
fn fig_10_07_quarter_car() {
    let df = table("fig-10-07");
    let c_copt = floats(&df, "c_copt");
    let [f_u1, f_u2, f_c, c_opt, c_tangent, zeta_1, zeta_2, f_d1, f_d2] =
        ["f_u1", "f_u2", "f_c", "c_opt", "c_tangent", "zeta_1", "zeta_2", "f_d1", "f_d2"].map(|c| floats(&df, c));
    for i in 0..df.height() {
        close("f_u1", f_u1[i], 1.254649, 1e-6);
        close("f_u2", f_u2[i], 12.6404, 5e-6);
        close("f_c", f_c[i], 3.5910, 2e-5);
        close("c_opt", c_opt[i], 6614.378, 1e-6);
        close("c_tangent", c_tangent[i], 6521.77, 2e-6);
    }
    let at = |x: f64| c_copt.iter().position(|&c| c == x).unwrap();
    let i = at(1.0);
    close("ζ1 at c_opt", zeta_1[i], 0.33792, 2e-5);
    close("ζ2 at c_opt", zeta_2[i], 0.43659, 2e-5);
    close("f_d1 at c_opt", f_d1[i], 1.21742, 5e-6);
    close("f_d2 at c_opt", f_d2[i], 11.0304, 5e-6);
    let i = at(0.0);
    assert_eq!((zeta_1[i], zeta_2[i]), (0.0, 0.0));
    close("f_d1 at c = 0", f_d1[i], f_u1[i], 1e-12);
    close("f_d2 at c = 0", f_d2[i], f_u2[i], 1e-12);
    let i = at(f64::INFINITY);
    close("stuck damper: body and wheel on the tyre", f_d1[i], f_c[i], 1e-12);
}

/// The Formula car of figs. 10.12–10.13 is calibrated to the chapter's description: modes of
/// about 5 Hz with z = 2.5 y and about 32 Hz with z = −y/25.
#[test]
fn formula_car_calibration() {
    let df = table("fig-10-12");
    let i = floats(&df, "c_copt").iter().position(|&c| c == 0.0).unwrap();
    close("f_u1", floats(&df, "f_u1")[i], 5.0, 0.01);
    close("f_u2", floats(&df, "f_u2")[i], 32.9, 0.01);
    close("|Z/Y| of mode 1", floats(&df, "shape_1")[i], 2.5, 0.01);
    close("|Y/Z| of mode 2", floats(&df, "shape_2")[i], 25.0, 0.02);
    // fig-10-13: the stiffer spring and the inerter lower the tyre-load peak at c_opt
    let df = table("fig-10-13");
    let peak = floats(&df, "peak_tyre_load");
    assert!(peak[2] < peak[1] && peak[3] < peak[2], "inertance lowers the peak: {peak:?}");
}

/// Road classes: on one band the variances are proportional to B u (10.47 with w = 2), B
/// quadruples from one ISO class to the next, and the labels follow ISO 2631-1 Annex C. The
/// class C row at 20 m/s is the errata's road (B = 1e-6, u = 20) scaled by 2.56 · 1: the
/// 0.5–80 Hz band holds all but a fraction of a percent of these full-band values.
#[test]
fn road_classes() {
    let df = table("road-classes");
    let (class, u) = (strings(&df, "class"), floats(&df, "u"));
    let scale: Vec<f64> = (0..df.height())
        .map(|i| {
            let n = "ABCDE".find(class[i].as_str()).unwrap() as i32;
            (16e-6 * 4f64.powi(n) * 0.01 * u[i]).sqrt()
        })
        .collect();
    for name in ["rms_body_acc", "rms_body_acc_wk", "rms_tyre_load", "rms_travel"] {
        let x = floats(&df, name);
        for i in 0..df.height() {
            close(name, x[i] / scale[i], x[0] / scale[0], 1e-12);
        }
    }
    let i = (0..df.height()).find(|&i| class[i] == "C" && u[i] == 20.0).unwrap();
    let road = (2.56e-6f64 * 20.0 / (1e-6 * 20.0)).sqrt();
    close("rms_body_acc", floats(&df, "rms_body_acc")[i], 0.944459 * road, 0.005);
    close("rms_body_acc_wk", floats(&df, "rms_body_acc_wk")[i], 0.796211 * road, 0.005);
    close("rms_travel", floats(&df, "rms_travel")[i], 0.0057295 * road, 0.005);
    let (wk, comfort) = (floats(&df, "rms_body_acc_wk"), strings(&df, "comfort"));
    let limits = [0.315, 0.63, 1.0, 1.6, 2.5];
    let labels = ["not", "a little", "fairly", "uncomfortable", "very", "extremely"];
    for i in 0..df.height() {
        let band = limits.iter().take_while(|&&l| wk[i] >= l).count();
        assert!(comfort[i].starts_with(labels[band]), "a_w = {} labelled {:?}", wk[i], comfort[i]);
    }
}

/// Damper map: at every (m_n/m_s, k) the damper that minimises RMS body acceleration is the
/// full-band optimum k √((m_s + m_n)/p) (errata) to within half the grid's spacing (3.5 %:
/// neighbouring c are 7 % apart) and the band's small effect.
#[test]
fn damper_map_optimum() {
    let df = table("damper-map");
    let [mn_ms, k, c, acc] = ["mn_ms", "k", "c", "rms_body_acc"].map(|n| floats(&df, n));
    let (m_s, p) = (1000.0, 560000.0);
    let mut cars: Vec<(f64, f64)> = mn_ms.iter().zip(&k).map(|(&a, &b)| (a, b)).collect();
    cars.dedup();
    assert_eq!(cars.len(), 3 * 41);
    for (r, kk) in cars {
        let rows = (0..df.height()).filter(|&i| mn_ms[i] == r && k[i] == kk);
        let best = rows.min_by(|&a, &b| acc[a].total_cmp(&acc[b])).unwrap();
        let want = kk * ((m_s * (1.0 + r)) / p).sqrt();
        close(&format!("c minimising rms_body_acc at m_n/m_s = {r}, k = {kk}"), c[best], want, 0.045);
    }
}

/// Inerter map: the undamped frequencies with the inerter are the roots of
/// det(K − ω² M) = 0 with M = [m_s + b, −b; −b, m_n + b] (10.13–10.15), solved here directly.
#[test]
fn inerter_map_frequencies() {
    let df = table("inerter-map");
    let [k, b, f_u1, f_u2] = ["k", "b", "f_u1", "f_u2"].map(|n| floats(&df, n));
    let (m_s, m_n, p) = (1000.0, 100.0, 560000.0);
    for i in 0..df.height() {
        let qa = m_s * m_n + b[i] * (m_s + m_n);
        let qb = -((m_s + b[i]) * (k[i] + p) + k[i] * m_n - k[i] * b[i]);
        let qc = k[i] * p;
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let (lo, hi) = (2.0 * qc / (-qb + disc), (-qb + disc) / (2.0 * qa));
        close("f_u1", f_u1[i], lo.sqrt() / (2.0 * PI), 1e-10);
        close("f_u2", f_u2[i], hi.sqrt() / (2.0 * PI), 1e-10);
    }
}

/// Layouts: the road car's `k | c` at c_opt on the full band is exact, so its RMS values are
/// the errata's (B = 1e-6, u = 20) scaled to class C at 25 m/s; every layout's best is no worse
/// than its given element values. The comfort of the three- and four-element layouts has
/// several local optima in the box, which their rows say (`local optimum`: the starts of the
/// layout's optimum disagree); every other row is ok.
#[test]
fn layouts_study() {
    let df = read_table(&shipped().join("layouts").join("results"));
    let status = strings(&df, "status");
    let local = "local optimum: the starts of best_rms_body_acc_wk disagree";
    for (s, l) in status.iter().zip(strings(&df, "layout")) {
        let several = l == "k | c | (c_s - b_s)" || l == "k | c | ((k_s | c_s) - b_s)";
        assert_eq!(s, if several { local } else { "ok" }, "layouts: {l}");
    }
    let (m_s, layout) = (floats(&df, "m_s"), strings(&df, "layout"));
    let i = (0..df.height()).find(|&i| m_s[i] == 1000.0 && layout[i] == "k | c").unwrap();
    let road = (2.56e-6f64 * 25.0 / (1e-6 * 20.0)).sqrt();
    close("rms_body_acc_wk", floats(&df, "rms_body_acc_wk")[i], 0.796211 * road, 2e-6);
    close("rms_tyre_load", floats(&df, "rms_tyre_load")[i], 1325.83 * road, 2e-6);
    for (value, best) in [("rms_body_acc_wk", "best_rms_body_acc_wk"), ("rms_tyre_load", "best_rms_tyre_load")] {
        let (x, y) = (floats(&df, value), floats(&df, best));
        for j in 0..df.height() {
            assert!(y[j] <= x[j] * (1.0 + 1e-9), "{}: {best} {} above {value} {}", layout[j], y[j], x[j]);
        }
    }
}

/// Variance of the travel z − y of a quarter car without inerter on the road S_h(f) = B u/f²
/// (one-sided, w = 2) over `lo`–`hi` Hz, by a direct complex solve of
/// (K − Ω² M + iΩ C)(Z, Y) = (0, pH) at each frequency and Simpson's rule in ln f on 20 000
/// intervals: an oracle independent of the engine's gains and quadrature.
fn travel_variance(m_s: f64, m_n: f64, k: f64, c: f64, p: f64, b_u: f64, (lo, hi): (f64, f64)) -> f64 {
    use nalgebra::Complex;
    let integrand = |x: f64| {
        let f = x.exp();
        let w = TAU * f;
        let s = Complex::new(k, w * c);
        let (a11, a22) = (Complex::from(-w * w * m_s) + s, Complex::from(-w * w * m_n + p) + s);
        let det = a11 * a22 - s * s;
        let (z, y) = (s * p / det, a11 * p / det);
        (z - y).norm_sqr() * b_u / (f * f) * f
    };
    let (a, b, n) = (lo.ln(), hi.ln(), 20_000);
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|i| integrand(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    (integrand(a) + inner + integrand(b)) * h / 3.0
}

/// `overnight` on a 3⁴ subset of its grid: it runs when named; c_opt is 10.43 and, where b = 0,
/// the 0.5–50 Hz RMS travel is the direct band integral of [`travel_variance`] (whose full band
/// is the errata's closed form σ² = q M/(2c), q = 2π² B u, checked first).
#[test]
fn overnight_subset() {
    let (m_s, m_n, k, c, p) = (1000.0, 100.0, 70000.0, 6614.378, 560000.0);
    let full = travel_variance(m_s, m_n, k, c, p, 1e-6 * 20.0, (1e-4, 1e5));
    close("travel, full band", full.sqrt(), 0.0057295, 2e-5);
    close("travel, closed form", full, 2.0 * PI * PI * 1e-6 * 20.0 * (m_s + m_n) / (2.0 * c), 1e-6);

    let text = std::fs::read_to_string(studies().join("overnight.toml")).unwrap();
    let small = text.replace(", 32] }", ", 3] }").replace(", 128] }", ", 3] }");
    assert_ne!(small, text);
    let tmp = tempfile::tempdir().unwrap();
    let study = write_study(tmp.path(), "overnight.toml", &small);
    let o = ridestudy(tmp.path()).arg("run").arg(&study).arg("--out").arg(tmp.path()).arg("-q").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let df = read_table(&tmp.path().join("overnight/results"));
    assert_eq!(df.height(), 81);
    let [m_s, m_n, k, p, c, b, c_opt, travel] =
        ["m_s", "m_n", "k", "p", "c", "b", "c_opt", "rms_travel"].map(|n| floats(&df, n));
    let mut checked = 0;
    for i in 0..df.height() {
        close("c_opt", c_opt[i], (m_s[i] * k[i] / 2.0).sqrt() * ((p[i] + 2.0 * k[i]) / p[i]).sqrt(), 1e-12);
        if b[i] == 0.0 {
            let var = travel_variance(m_s[i], m_n[i], k[i], c[i], p[i], 1e-6 * 25.0, (0.5, 50.0));
            close("rms_travel", travel[i], var.sqrt(), 1e-6);
            checked += 1;
        }
    }
    assert_eq!(checked, 27);
}

/// `full-car-arb`: on identical tracks the front bar changes nothing but the roll mode and
/// there is no roll; on isotropic and independent tracks roll acceleration and Wk seat
/// acceleration grow with the bar, more on independent tracks; left and right wheels agree.
#[test]
fn full_car_arb_shows_what_the_bar_costs() {
    let df = table("full-car-arb");
    let coherence = strings(&df, "coherence");
    let (bar, roll, wk) = (floats(&df, "k_arb1"), floats(&df, "rms_roll_acc"), floats(&df, "rms_seat_acc_wk"));
    let (fl, fr) = (floats(&df, "dlc_fl"), floats(&df, "dlc_fr"));
    let rows = |c: &str| (0..df.height()).filter(|&i| coherence[i] == c).collect::<Vec<_>>();
    let identical = rows("identical");
    assert_eq!(identical.len(), 9);
    for &i in &identical {
        assert!(roll[i].abs() < f64::MIN_POSITIVE, "row {i}: roll {}", roll[i]);
        close("Wk comfort without the bar", wk[i], wk[identical[0]], 1e-8);
    }
    let growth = |c: &str| {
        let r = rows(c);
        assert!(r.windows(2).all(|w| bar[w[1]] > bar[w[0]] && roll[w[1]] > roll[w[0]]), "{c}: roll {roll:?}");
        let (first, last) = (r[0], r[r.len() - 1]);
        (roll[last] / roll[first], wk[last] / wk[first])
    };
    let (isotropic, independent) = (growth("isotropic"), growth("independent"));
    assert!(independent.0 > isotropic.0 && isotropic.0 > 1.1, "{isotropic:?} {independent:?}");
    assert!(independent.1 > isotropic.1 && isotropic.1 > 1.0, "{isotropic:?} {independent:?}");
    for i in 0..df.height() {
        close("dlc_fl = dlc_fr", fl[i], fr[i], 1e-12);
    }
}
