//! Optima that are optima: the layouts' `best_*` columns and `[optimize]` on the half and full
//! car, against exhaustive grids refined around the optimum (the optimum on a bound, on two
//! bounds and inside), run in process.

mod common;

use common::{floats, read_table};
use polars::prelude::*;
use ridestudy::run::{RunOptions, Silent, run_study};
use ridestudy::study::Study;
use std::path::Path;

/// Runs the study `text` (named `name`) under `dir` and returns its table.
fn run(dir: &Path, name: &str, text: &str) -> DataFrame {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let study = Study::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let opts = RunOptions {
        out_base: dir.join("out"),
        threads: 2,
        resume: false,
        force: true,
        shard: ridestudy::points::Shard::ALL,
        fail_fast: false,
    };
    run_study(&study, &opts, &mut Silent).unwrap_or_else(|e| panic!("{name}: {e}"));
    read_table(&dir.join("out").join(name).join("results"))
}

fn statuses(df: &DataFrame) -> Vec<String> {
    df.column("status").unwrap().str().unwrap().iter().map(|s| s.unwrap().to_string()).collect()
}

/// The half car of section 10.7.2's body on stiff tyres, class C at 25 m/s.
const HALF_CAR: &str = "model = \"half_car\"\n[fixed]\nm_s = 1000.0\nJ_y = 1620.0\na1 = 1.2\na2 = 1.5\nmn_ms = 0.1\np1 = 250000.0\np2 = 250000.0\nx_seat = 0.0\n[road]\nclass = \"C\"\nu = 25.0\nband = [0.5, 80.0]\n";

/// A half-car comfort optimum under travel and dlc bounds with a 20-point trade-off curve,
/// at the default budget: every row converges (the least-dlc end, row 0, ran out of
/// evaluations from every start, 4000 per start included: its bound dlc_1 <= the least dlc_1
/// leaves a single valley of designs).
#[test]
fn half_car_tradeoff_converges_at_the_defaults() {
    let tmp = tempfile::tempdir().unwrap();
    let text = format!(
        "name = \"half-curve\"\n{HALF_CAR}[optimize]\nvary = {{ k1 = [10000.0, 100000.0], k2 = [10000.0, 100000.0], c1 = [300.0, 10000.0], c2 = [300.0, 10000.0] }}\nminimize = \"rms_seat_acc_wk\"\nsubject_to = [\"rms_travel_1 <= 0.012\", \"dlc_1 <= 0.25\", \"dlc_2 <= 0.25\"]\npareto = {{ against = \"dlc_1\", points = 20 }}\n[output]\ncolumns = [\"rms_seat_acc_wk\", \"dlc_1\", \"dlc_2\", \"rms_travel_1\", \"rms_travel_2\"]\n"
    );
    let df = run(tmp.path(), "half-curve", &text);
    let s = statuses(&df);
    assert_eq!(s.len(), 20);
    assert!(s.iter().all(|s| s == "ok"), "{s:?}");
}

/// The road car of Fig. 10.7 on a class C road at 25 m/s, full band (exact).
const ROAD_CAR: &str = "m_s = 1000.0\nmn_ms = 0.1\nk = 70000.0\np = 560000.0\n";
const ROAD: &str = "[road]\nclass = \"C\"\nu = 25.0\nband = \"full\"\n";

/// The least `rms_<target>` of `layout` with the element values `elements` over the box
/// (each element within a factor 30 of its value), by an exhaustive log-spaced grid through
/// the engine's grid path, zoomed six times to three cells either side of its best one.
fn refined_grid(dir: &Path, layout: &str, elements: &[(&str, f64)], target: &str) -> (f64, Vec<f64>) {
    let n = match elements.len() {
        1 => 201,
        2 => 41,
        3 => 17,
        _ => 11,
    };
    let column = format!("rms_{target}");
    let mut boxes: Vec<(f64, f64)> = elements.iter().map(|&(_, v)| (v / 30.0, v * 30.0)).collect();
    let whole = boxes.clone();
    let mut best = (f64::INFINITY, vec![f64::NAN; elements.len()]);
    for round in 0..7 {
        let name = format!("grid-{round}");
        let axes: String = elements
            .iter()
            .zip(&boxes)
            .map(|((e, _), (lo, hi))| format!("{e} = {{ logspace = [{lo:e}, {hi:e}, {n}] }}\n"))
            .collect();
        let text = format!(
            "name = \"{name}\"\nmodel = \"quarter_car\"\n[fixed]\n{ROAD_CAR}layout = \"{layout}\"\n[axes]\n{axes}{ROAD}[output]\ncolumns = [\"{column}\"]\n"
        );
        let df = run(dir, &name, &text);
        let (f, s) = (floats(&df, &column), statuses(&df));
        let xs: Vec<Vec<f64>> = elements.iter().map(|(e, _)| floats(&df, e)).collect();
        for i in (0..f.len()).filter(|&i| s[i] == "ok") {
            if f[i] < best.0 {
                best = (f[i], xs.iter().map(|x| x[i]).collect());
            }
        }
        for ((b, w), &x) in boxes.iter_mut().zip(&whole).zip(&best.1) {
            let step = (b.1 / b.0).powf(3.0 / (n - 1) as f64);
            *b = ((x / step).max(w.0), (x * step).min(w.1));
        }
    }
    best
}

/// `best_rms_<target>` of `layout` and where it is reached (the elements' columns), checked
/// against [`refined_grid`]: never above it, within 1e-5 of it when ok, and the RMS at the
/// reported element values (evaluated again as a grid point) is the reported value. `on`:
/// the elements expected on a bound of the box, low (-1) or high (+1), the others inside
/// (`None`: not checked).
fn check_layout(dir: &Path, layout: &str, elements: &[(&str, f64)], target: &str, on: Option<&[(&str, i32)]>) {
    let best_col = format!("best_rms_{target}");
    let fixed: String = elements.iter().map(|(e, v)| format!("{e} = {v:e}\n")).collect();
    let text = format!(
        "name = \"best\"\nmodel = \"quarter_car\"\n[fixed]\n{ROAD_CAR}layout = \"{layout}\"\n{fixed}{ROAD}[output]\ncolumns = [\"{best_col}\"]\n"
    );
    let df = run(dir, "best", &text);
    let (best, status) = (floats(&df, &best_col)[0], statuses(&df).remove(0));
    let (grid, at_grid) = refined_grid(dir, layout, elements, target);
    let what = format!("{layout} {target}: best {best:.9e} ({status}), grid {grid:.9e} at {at_grid:?}");
    assert!(best <= grid * (1.0 + 1e-9), "{what}: above the grid");
    if status == "ok" {
        assert!(best >= grid * (1.0 - 1e-5), "{what}: further below the refined grid than it can close in");
    } else {
        assert!(status.starts_with("local optimum") || status.starts_with("not converged"), "{what}");
    }
    // where it is reached: the columns, the bounds expected, and the value there
    let at: Vec<String> = elements.iter().map(|(e, _)| format!("\"{best_col}_at_{e}\"")).collect();
    let text =
        text.replace(&format!("columns = [\"{best_col}\"]"), &format!("columns = [\"{best_col}\", {}]", at.join(", ")));
    let df = run(dir, "best", &text);
    let x: Vec<f64> = elements.iter().map(|(e, _)| floats(&df, &format!("{best_col}_at_{e}"))[0]).collect();
    for (&(e, v), &xe) in elements.iter().zip(&x) {
        assert!(xe >= v / 30.0 * (1.0 - 1e-12) && xe <= v * 30.0 * (1.0 + 1e-12), "{what}: {e} = {xe} outside its box");
        let Some(on) = on else { continue };
        let side = on.iter().find(|(n, _)| *n == e).map_or(0, |o| o.1);
        let bound = match side {
            -1 => Some(v / 30.0),
            1 => Some(v * 30.0),
            _ => None,
        };
        match bound {
            Some(b) => assert!((xe - b).abs() <= 1e-6 * b, "{what}: {e} = {xe}, expected on its bound {b}"),
            None => assert!(xe > v / 30.0 * 1.001 && xe < v * 30.0 / 1.001, "{what}: {e} = {xe}, expected inside"),
        }
    }
    let fixed_at: String = elements.iter().zip(&x).map(|((e, _), xe)| format!("{e} = {xe:e}\n")).collect();
    let text = format!(
        "name = \"again\"\nmodel = \"quarter_car\"\n[fixed]\n{ROAD_CAR}layout = \"{layout}\"\n{fixed_at}{ROAD}[output]\ncolumns = [\"rms_{target}\"]\n"
    );
    let again = floats(&run(dir, "again", &text), &format!("rms_{target}"))[0];
    assert!((again - best).abs() <= 1e-9 * best, "{what}: the rms at the reported elements is {again:.12e}");
}

/// The optimum inside the box: `k | c` (comfort and road holding), `k | (c_s - b_s)`.
#[test]
fn layout_optimum_inside_the_box() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    check_layout(dir, "k | c", &[("c", 6614.0)], "body_acc_wk", Some(&[]));
    check_layout(dir, "k | c", &[("c", 6614.0)], "tyre_load", Some(&[]));
    check_layout(dir, "k | (c_s - b_s)", &[("c_s", 6614.0), ("b_s", 100.0)], "body_acc_wk", Some(&[]));
    check_layout(dir, "k | (c_s - b_s)", &[("c_s", 6614.0), ("b_s", 100.0)], "tyre_load", Some(&[]));
}

/// The optimum on one bound: the inerter of `k | c | b_s` at its least for road holding, the
/// chapter's `k | c | b` likewise, the series spring of `k | (k_s - c_s)` at its stiffest.
#[test]
fn layout_optimum_on_a_bound() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    check_layout(dir, "k | c | b_s", &[("c", 6614.0), ("b_s", 100.0)], "tyre_load", Some(&[("b_s", -1)]));
    check_layout(dir, "k | c | b", &[("c", 6614.0), ("b", 100.0)], "tyre_load", Some(&[("b", -1)]));
    check_layout(dir, "k | (k_s - c_s)", &[("k_s", 35000.0), ("c_s", 6614.0)], "body_acc_wk", Some(&[("k_s", 1)]));
}

/// The optimum on two bounds: `k | c | b_s` for road holding from a damper of 100 N s/m (its
/// box, 3.3–3000 N s/m, below the best damping) and the least inerter.
#[test]
fn layout_optimum_on_two_bounds() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    check_layout(dir, "k | c | b_s", &[("c", 100.0), ("b_s", 100.0)], "tyre_load", Some(&[("c", 1), ("b_s", -1)]));
}

/// The layouts with three and four free elements, whose boxes hold several local optima: the
/// value is never above the refined grid, and ok only where every start agrees.
#[test]
fn layout_optimum_of_three_and_four_elements() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let three = [("c", 6614.0), ("c_s", 6614.0), ("b_s", 100.0)];
    check_layout(dir, "k | c | (c_s - b_s)", &three, "body_acc_wk", Some(&[("c_s", 1)]));
    check_layout(dir, "k | c | (c_s - b_s)", &three, "tyre_load", Some(&[("c", -1)]));
    let four = [("c", 6614.0), ("k_s", 35000.0), ("c_s", 6614.0), ("b_s", 100.0)];
    check_layout(dir, "k | c | ((k_s | c_s) - b_s)", &four, "body_acc_wk", Some(&[("c", -1)]));
}

/// Where the bounded Nelder–Mead stalled (as a new user would try them): `k | c | (k_s -
/// b_s)` for comfort came out 4.6 % above the least value, `k | c | ((k_s | c_s) - b_s)`
/// 3.7 % (comfort, every element a tenth of the road car's) and 8.7 % (road holding, ten
/// times).
#[test]
fn layout_optima_where_the_old_search_stalled() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    check_layout(dir, "k | c | (k_s - b_s)", &[("c", 6614.0), ("k_s", 35000.0), ("b_s", 100.0)], "body_acc_wk", None);
    let four = |x: f64| [("c", 6614.0 * x), ("k_s", 35000.0 * x), ("c_s", 6614.0 * x), ("b_s", 100.0 * x)];
    check_layout(dir, "k | c | ((k_s | c_s) - b_s)", &four(0.1), "body_acc_wk", None);
    check_layout(dir, "k | c | ((k_s | c_s) - b_s)", &four(10.0), "tyre_load", None);
}

/// The full car of `full-car-optimum` (identical tracks, class C at 25 m/s).
const FULL_CAR: &str = "model = \"full_car\"\n[fixed]\nm_s = 1400.0\nr_x = 0.6\nrho = 1.0\na1 = 1.215\na2 = 1.485\nt1 = 1.55\nt2 = 1.53\nk_arb1 = 20000.0\nk_arb2 = 8000.0\nmn_ms = 0.11\np1 = 220000.0\np2 = 220000.0\nx_seat = 0.1\ny_seat = 0.37\n[road]\ncoherence = \"identical\"\nclass = \"C\"\nu = 25.0\nband = [0.5, 80.0]\n";

/// `[optimize]` of `car` (a model line, `[fixed]` and `[road]`; `fixed` more inputs) over
/// `vary` minimising `objective`, against a log-spaced 21 × 21 grid of the same box through
/// the engine's grid path, zoomed five times to three cells either side of its best one: the
/// optimum is ok, never above the grid, within 1e-5 of it, and each design input on the
/// bound `on` expects (-1 low, +1 high, 0 inside).
fn check_optimum(dir: &Path, car: &str, fixed: &str, vary: [(&str, f64, f64); 2], objective: &str, on: [i32; 2]) {
    let car = car.replace("[fixed]\n", &format!("[fixed]\n{fixed}"));
    let mut boxes: Vec<(f64, f64)> = vary.iter().map(|v| (v.1, v.2)).collect();
    let mut grid = (f64::INFINITY, [f64::NAN; 2]);
    for round in 0..6 {
        let name = format!("grid-{round}");
        let axes: String = vary
            .iter()
            .zip(&boxes)
            .map(|(v, b)| format!("{} = {{ logspace = [{:e}, {:e}, 21] }}\n", v.0, b.0, b.1))
            .collect();
        let text = format!("name = \"{name}\"\n{car}[axes]\n{axes}[output]\ncolumns = [\"{objective}\"]\n");
        let df = run(dir, &name, &text);
        let (f, s, x0, x1) = (floats(&df, objective), statuses(&df), floats(&df, vary[0].0), floats(&df, vary[1].0));
        for i in (0..f.len()).filter(|&i| s[i] == "ok") {
            if f[i] < grid.0 {
                grid = (f[i], [x0[i], x1[i]]);
            }
        }
        for (k, b) in boxes.iter_mut().enumerate() {
            let step = (b.1 / b.0).powf(3.0 / 20.0);
            *b = ((grid.1[k] / step).max(vary[k].1), (grid.1[k] * step).min(vary[k].2));
        }
    }
    let spec: Vec<String> = vary.iter().map(|v| format!("{} = [{:e}, {:e}]", v.0, v.1, v.2)).collect();
    let text = format!(
        "name = \"optimum\"\n{car}[optimize]\nvary = {{ {} }}\nminimize = \"{objective}\"\n[output]\ncolumns = [\"{objective}\"]\n",
        spec.join(", ")
    );
    let df = run(dir, "optimum", &text);
    let (best, status) = (floats(&df, objective)[0], statuses(&df).remove(0));
    let x = [floats(&df, vary[0].0)[0], floats(&df, vary[1].0)[0]];
    let what = format!("{objective}: optimum {best:.9e} ({status}) at {x:?}, grid {:.9e} at {:?}", grid.0, grid.1);
    assert_eq!(status, "ok", "{what}");
    assert!(best <= grid.0 * (1.0 + 1e-9), "{what}: above the grid");
    assert!(best >= grid.0 * (1.0 - 1e-5), "{what}: further below the refined grid than it can close in");
    for k in 0..2 {
        let (lo, hi) = (vary[k].1, vary[k].2);
        match on[k] {
            -1 => assert!((x[k] - lo).abs() <= 1e-6 * lo, "{what}: {} expected on {lo}", vary[k].0),
            1 => assert!((x[k] - hi).abs() <= 1e-6 * hi, "{what}: {} expected on {hi}", vary[k].0),
            _ => assert!(x[k] > lo * 1.001 && x[k] < hi / 1.001, "{what}: {} expected inside", vary[k].0),
        }
    }
}

const HALF_SPRINGS: &str = "k1 = 31500.0\nk2 = 28000.0\n";

/// The half car's seat comfort over its two dampers: inside the box, with the front damper
/// held below its best (on a bound), and with both (on two bounds).
#[test]
fn half_car_optimum_against_a_refined_grid() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let wide = [("c1", 300.0, 10000.0), ("c2", 300.0, 10000.0)];
    check_optimum(dir, HALF_CAR, HALF_SPRINGS, wide, "rms_seat_acc_wk", [0, 0]);
    let one = [("c1", 100.0, 400.0), ("c2", 300.0, 10000.0)];
    check_optimum(dir, HALF_CAR, HALF_SPRINGS, one, "rms_seat_acc_wk", [1, 0]);
    let two = [("c1", 100.0, 400.0), ("c2", 100.0, 400.0)];
    check_optimum(dir, HALF_CAR, HALF_SPRINGS, two, "rms_seat_acc_wk", [1, 1]);
}

/// The full car's seat comfort over its front and rear dampers, inside the box and with the
/// rear damper held below its best.
#[test]
fn full_car_optimum_against_a_refined_grid() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let springs = "k1 = 25000.0\nk2 = 25000.0\n";
    check_optimum(dir, FULL_CAR, springs, [("c1", 300.0, 10000.0), ("c2", 300.0, 10000.0)], "rms_seat_acc_wk", [0, 0]);
    check_optimum(dir, FULL_CAR, springs, [("c1", 300.0, 10000.0), ("c2", 100.0, 400.0)], "rms_seat_acc_wk", [0, 1]);
}

/// A `not converged` row is drawn, marked and named in the legend, in the `optimum` plot
/// and in the trade-off curve's `pareto` plot (a budget of 20 evaluations per start, so that
/// no row converges).
#[test]
fn not_converged_rows_are_drawn_and_named() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = "name = \"starved\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\np = 560000.0\n[axes]\nmn_ms = [0.08, 0.12]\n[road]\nclass = \"C\"\nu = 25.0\n[optimize]\nvary = { k = [10000.0, 100000.0], c = [300.0, 10000.0] }\nminimize = \"rms_body_acc_wk\"\nsubject_to = [\"rms_travel <= 0.02\"]\npareto = { against = \"dlc\", points = 4 }\nmax_evaluations = 20\n[output]\ncolumns = [\"rms_body_acc_wk\", \"rms_travel\", \"dlc\"]\nplots = [\"optimum\", \"pareto\"]\n";
    let df = run(dir, "starved", text);
    assert!(statuses(&df).iter().any(|s| s == "not converged"), "{:?}", statuses(&df));
    let study = Study::load(&dir.join("starved.toml")).unwrap();
    let out = ridestudy::sink::OutputDir::new(&dir.join("out"), "starved");
    ridestudy::plot::draw(&study, &out).unwrap();
    for plot in ["optimum", "pareto"] {
        let svg = std::fs::read_to_string(dir.join("out/starved/plots").join(format!("{plot}.svg"))).unwrap();
        // the subtitle says what the hollow markers are, and the legend names them
        assert!(svg.matches("not converged").count() >= 2, "{plot}: no legend entry");
    }
}
