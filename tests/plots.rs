//! The plots, end to end: each shipped study that asks for plots is run into a temporary
//! folder; every plot file must exist, the PNG must decode at 1200×800 and not be blank, the
//! SVG must carry its text (axis labels) as <text> elements; `ridestudy plot DIR` must redraw
//! the same files from the Parquet files alone; and a plot asked of a folder without its
//! table must fail with the documented message.

mod common;

use common::*;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

/// Runs a shipped study into `out`; returns the run's stdout.
fn run(study: &str, out: &Path) -> String {
    let file = studies().join(format!("{study}.toml"));
    let o = ridestudy(out).arg("run").arg(&file).arg("--out").arg(out).arg("--quiet").output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{study}: {}\n{stdout}", String::from_utf8_lossy(&o.stderr));
    stdout
}

/// Checks a PNG: decodes, 1200×800, many colours and enough ink.
fn check_png(path: &Path) {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8();
    assert_eq!(img.dimensions(), (1200, 800), "{}", path.display());
    let colours: HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    let ink = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    assert!(colours.len() > 60, "{}: only {} colours", path.display(), colours.len());
    assert!(ink > 1200 * 800 / 40, "{}: nearly blank ({ink} coloured pixels)", path.display());
}

/// Every shipped study that folder runs run (not `manual`) draws at least one plot.
#[test]
fn every_shipped_study_draws_a_plot() {
    for entry in std::fs::read_dir(studies()).unwrap().flatten() {
        let study = ridestudy::study::Study::load(&entry.path()).unwrap();
        if !study.manual {
            let plots = study.output.plots.len() + study.output.heatmaps.len() + study.output.line_plots.len();
            assert!(plots > 0, "{} draws no plot", study.name);
        }
    }
}

/// Checks an SVG: an <svg> with text, including each of `labels`.
fn check_svg(path: &Path, labels: &[&str]) {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(svg.contains("<svg"), "{}", path.display());
    let texts = svg.matches("<text").count();
    assert!(texts >= 10, "{}: {texts} text elements", path.display());
    for label in labels {
        assert!(svg.contains(label), "{}: no {label:?}", path.display());
    }
}

/// The plot files of a study folder, sorted.
fn plot_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("plots"))
        .map(|d| d.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    names.sort();
    names
}

/// Checks that the study's folder holds exactly the PNG and SVG of `stems`, each valid, with
/// `labels` in the SVG.
fn check_plots(dir: &Path, stems: &[&str], labels: &[&str]) {
    let mut want: Vec<String> = stems.iter().flat_map(|s| [format!("{s}.png"), format!("{s}.svg")]).collect();
    want.sort();
    assert_eq!(plot_files(dir), want, "{}", dir.display());
    for stem in stems {
        check_png(&dir.join("plots").join(format!("{stem}.png")));
        check_svg(&dir.join("plots").join(format!("{stem}.svg")), labels);
    }
}

/// Runs the study, checks its plots, deletes them, redraws them with `ridestudy plot` and
/// checks again; returns the folder of the redrawn plots.
fn run_and_redraw(study: &str, stems: &[&str], labels: &[&str]) -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let stdout = run(study, tmp.path());
    assert!(stdout.contains("plots (PNG and SVG) in "), "{study}: {stdout}");
    let dir = tmp.path().join(study);
    check_plots(&dir, stems, labels);
    std::fs::remove_dir_all(dir.join("plots")).unwrap();
    let o = ridestudy(tmp.path()).arg("plot").arg(&dir).output().unwrap();
    assert!(o.status.success(), "{study}: {}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines = stdout.lines().filter(|l| !l.starts_with("plot note: ")).count();
    assert_eq!(lines, 2 * stems.len() + 1, "{study}: one line per file, then the report page's");
    check_plots(&dir, stems, labels);
    let plots = dir.join("plots");
    (tmp, plots)
}

#[test]
fn frequency_responses_of_figs_10_7_to_10_13() {
    let body = ["frequency f [Hz]", "body acceleration Ω²|Z/H| [1/s²]", "c/c_opt = 1"];
    run_and_redraw("fig-10-07", &["frf_body_acc"], &body);
    run_and_redraw("fig-10-08", &["frf_body_acc"], &["frequency f [Hz]", "m_n/m_s = 0.1"]);
    let tyre = ["frequency f [Hz]", "dynamic tyre load N/(pH) [-]", "c = ∞ (stuck damper)"];
    for study in ["fig-10-10", "fig-10-12"] {
        run_and_redraw(study, &["frf_tyre_load"], &tyre);
    }
    run_and_redraw("fig-10-11", &["frf_tyre_load"], &["m_n/m_s = 0.2"]);
    run_and_redraw("fig-10-13", &["frf_tyre_load"], &["k = 1.32e6 N/m, b = 200 kg"]);
}

#[test]
fn damper_map_heatmaps_and_pareto_fronts() {
    let stems = [
        "heatmap-rms_body_acc_wk-mn_ms-0.08",
        "heatmap-rms_body_acc_wk-mn_ms-0.12",
        "heatmap-rms_body_acc_wk-mn_ms-0.16",
        "heatmap-dlc-mn_ms-0.08",
        "heatmap-dlc-mn_ms-0.12",
        "heatmap-dlc-mn_ms-0.16",
        "pareto",
        "heatmap-rms_body_acc_wk-c-k-mn_ms-0.08",
        "heatmap-rms_body_acc_wk-c-k-mn_ms-0.12",
        "heatmap-rms_body_acc_wk-c-k-mn_ms-0.16",
        "heatmap-rms_travel-c-k-mn_ms-0.08",
        "heatmap-rms_travel-c-k-mn_ms-0.12",
        "heatmap-rms_travel-c-k-mn_ms-0.16",
    ];
    let (_tmp, plots) = run_and_redraw("damper-map", &stems, &["damper-map"]);
    // the chosen heatmaps: the feasible set and its best point, the travel's contour levels
    check_svg(
        &plots.join("heatmap-rms_body_acc_wk-c-k-mn_ms-0.12.svg"),
        &[
            "Red: the bounds rms_travel",
            "0.012, dlc &lt;= 0.3; shaded: outside them.",
            "Marked: the least rms_body_acc_wk within them",
        ],
    );
    check_svg(&plots.join("heatmap-rms_travel-c-k-mn_ms-0.08.svg"), &["rms_travel [m]", "0.01 m"]);
    check_svg(
        &plots.join("heatmap-rms_body_acc_wk-mn_ms-0.08.svg"),
        &["c [N s/m]", "k [N/m]", "rms_body_acc_wk [m/s²]", "1.6 m/s²"],
    );
    check_svg(&plots.join("heatmap-dlc-mn_ms-0.08.svg"), &["dlc [-]"]);
    check_svg(
        &plots.join("pareto.svg"),
        &["rms_body_acc_wk [m/s²] (comfort)", "dlc [-] (road holding)", "Pareto front, m_n/m_s = 0.12"],
    );
}

#[test]
fn maps_of_the_other_studies() {
    run_and_redraw("node-map", &["heatmap-d_front", "heatmap-d_rear", "nodes"], &["η [-]", "ρ"]);
    let iso = ["rms_body_acc_wk [m/s²]", "0.63 m/s²", "Annex C"];
    let (_tmp, plots) =
        run_and_redraw("road-classes", &["heatmap-dlc", "heatmap-rms_body_acc_wk"], &["ISO road class", "u [m/s]"]);
    check_svg(&plots.join("heatmap-rms_body_acc_wk.svg"), &iso);
    run_and_redraw("inerter-map", &["heatmap-dlc", "heatmap-rms_body_acc_wk"], &["b [kg]", "k [N/m]"]);
    let (_tmp, plots) = run_and_redraw(
        "half-car-seat",
        &["heatmap-rms_seat_acc_wk", "line-rms_seat_acc_wk-x_seat-by-u"],
        &["x_seat [m]", "rms_seat_acc_wk [m/s²]"],
    );
    check_svg(&plots.join("line-rms_seat_acc_wk-x_seat-by-u.svg"), &["u = 10 m/s", "u = 30 m/s"]);
    run_and_redraw("layouts", &["layouts"], &["k | (c_s - b_s)", "m_s = 700 kg", "(road holding)"]);
}

#[test]
fn nodes_and_free_oscillations_of_the_pitch_plane() {
    let nodes = ["node position d [m], positive rearward", "rear axle", "front axle", "G_s", "d_rear"];
    run_and_redraw("exercise-10-10-1", &["nodes"], &nodes);
    run_and_redraw("exercise-10-10-2", &["nodes"], &[&nodes[..], &["ρ [-]", "η = 0.95"]].concat());
    let modes =
        ["x from G_s, positive rearward [m]", "mode 1: bounce, f_1 = 1.21 Hz, node d_1 = 3.34 m", "J_y = 1980 kg m²"];
    run_and_redraw(
        "example-10-7-2",
        &["modes"],
        &[&modes[..], &["mode 2: bounce, f_2 = 1.24 Hz, node d_2 = −2.93 m"]].concat(),
    );
    let free = ["time t [s]", "z_s [m]", "θ [rad]", "node d_j [m]", "mode 1 alone (bounce"];
    run_and_redraw("fig-10-16-22", &["free_oscillation-0", "free_oscillation-1"], &free);
}

const NO_FRF: &str = r#"
name = "no-frf"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
[axes]
c_copt = [0.5, 1.0]
[output]
plots = ["frf_body_acc"]
"#;

const NO_ROAD: &str = r#"
name = "no-road"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
[axes]
c_copt = [0.5, 1.0]
[output]
plots = ["pareto"]
"#;

/// A plot the study cannot draw is refused at check time (before any run), naming the plot,
/// why, and what to add.
#[test]
fn a_plot_the_study_cannot_draw_is_refused_at_check_time() {
    let tmp = tempfile::tempdir().unwrap();
    for (file, text, message, fix) in [
        (
            "no-frf.toml",
            NO_FRF,
            "`frf_body_acc` cannot be drawn: it draws the frequency-response table",
            "set `frf = true` in [output]",
        ),
        ("no-road.toml", NO_ROAD, "`pareto` cannot be drawn: it draws road statistics", "add a [road] table"),
    ] {
        let study = write_study(tmp.path(), file, text);
        for cmd in ["check", "run"] {
            let mut command = ridestudy(tmp.path());
            command.arg(cmd).arg(&study);
            if cmd == "run" {
                command.arg("--out").arg(tmp.path());
            }
            let o = command.output().unwrap();
            assert_eq!(o.status.code(), Some(2), "{cmd}");
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(stderr.contains("output.plots") && stderr.contains(message) && stderr.contains(fix), "{stderr}");
        }
        assert!(!tmp.path().join(file.trim_end_matches(".toml")).exists(), "nothing is run");
    }
    let o = ridestudy(tmp.path()).arg("plot").arg(tmp.path().join("nowhere")).output().unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no results/ table: run the study first"));
}

/// The frequency-response plot draws one curve per value of the damping axis, the other
/// swept axis held at its first value and named in the title (not a stride through the
/// points, which changed two inputs between curves).
#[test]
fn frequency_response_curves_follow_the_study_axes() {
    let tmp = tempfile::tempdir().unwrap();
    let study = r#"
name = "frf-axes"
model = "quarter_car"
description = "two swept axes"
[fixed]
m_s = 1000.0
k = 70000.0
p = 560000.0
[axes]
mn_ms = [0.05, 0.1, 0.2]
c_copt = [0.25, 0.5, 1.0, 2.0, 4.0]
[output]
columns = ["c_opt"]
frf = true
frf_points = 200
plots = ["frf_body_acc"]
"#;
    write_study(tmp.path(), "frf-axes.toml", study);
    let o = ridestudy(tmp.path()).args(["run", "frf-axes.toml", "-q", "--out", "."]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = tmp.path().join("frf-axes/plots/frf_body_acc.svg");
    check_svg(&svg, &["(m_n/m_s = 0.05)"]);
    let text = std::fs::read_to_string(&svg).unwrap();
    for r in ["0.25", "0.5", "1", "2", "4"] {
        assert!(text.contains(&format!("(c/c_opt = {r})")), "no curve for c/c_opt = {r}");
    }
    assert!(!text.contains("m_n/m_s = 0.1"), "m_n/m_s changes between curves");
    assert_eq!(text.matches("(c/c_opt = ").count(), 5, "one legend entry per damping");
}

const CUT_SHORT: &str = r#"
name = "cut-short"
model = "quarter_car"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
[axes]
c_copt = [0.5, 1.0]
[output]
frf = true
plots = ["frf_body_acc"]
"#;

/// Every file below `root`, relative to it, sorted; the locks in `.ridestudy/` aside.
fn files_below(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            let lock = dir.ends_with(".ridestudy") && entry.file_name().to_string_lossy().contains("lock");
            if entry.file_type().unwrap().is_dir() {
                stack.push(path);
            } else if !lock {
                out.push(path.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// `ridestudy plot DIR` with every file it writes limited to `bytes` (a full disk, as the
/// process sees it: a write past the limit fails with EFBIG).
fn plot_limited(dir: &Path, bytes: u64) -> std::process::Output {
    use std::os::unix::process::CommandExt;
    let mut command = ridestudy(dir);
    command.arg("plot").arg(dir);
    // SAFETY: setrlimit and signal are async-signal-safe; nothing else runs in the child.
    unsafe {
        command.pre_exec(move || {
            let limit = libc::rlimit { rlim_cur: bytes as libc::rlim_t, rlim_max: bytes as libc::rlim_t };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0
                || libc::signal(libc::SIGXFSZ, libc::SIG_IGN) == libc::SIG_ERR
            {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    command.output().unwrap()
}

/// A plot whose writing fails part way (the disk full) leaves nothing under its final name
/// and no temporary file anywhere in the folder, and the command says why and fails; the
/// next plot draws every file whole and removes what a crashed draw left.
#[test]
fn a_plot_cut_short_leaves_no_partial_file_and_no_temporary() {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), "cut-short.toml", CUT_SHORT);
    let o = ridestudy(tmp.path()).args(["run", "cut-short.toml", "-q", "--out", "."]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = tmp.path().join("cut-short");
    check_plots(&dir, &["frf_body_acc"], &["frequency f [Hz]"]);
    std::fs::remove_dir_all(dir.join("plots")).unwrap();
    let before = files_below(&dir);

    let o = plot_limited(&dir, 16 * 1024);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "a plot that could not be written is an error: {stderr}");
    assert!(stderr.contains("frf_body_acc.png"), "the error names the plot: {stderr}");
    assert_eq!(files_below(&dir), before, "a partial plot or a temporary file was left behind");

    // what a process killed while drawing leaves; the next draw removes it
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let leftover = dir.join(format!(".ridestudy/tmp/plot-{dead}-frf_body_acc.png"));
    std::fs::write(&leftover, b"\x89PNG cut short").unwrap();
    let o = ridestudy(tmp.path()).arg("plot").arg(&dir).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check_plots(&dir, &["frf_body_acc"], &["frequency f [Hz]"]);
    assert!(!leftover.exists(), "a crashed draw's temporary file is left");
}

/// Writes `text` as `<name>.toml` in `dir`, runs it there and returns the study's folder and
/// the run's stdout.
fn run_text(dir: &Path, name: &str, text: &str) -> (PathBuf, String) {
    write_study(dir, &format!("{name}.toml"), text);
    let o = ridestudy(dir).args(["run", &format!("{name}.toml"), "--out", "."]).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{name}: {}\n{stdout}", String::from_utf8_lossy(&o.stderr));
    (dir.join(name), stdout)
}

/// The text of a study's SVG plot.
fn svg_text(dir: &Path, stem: &str) -> String {
    std::fs::read_to_string(dir.join("plots").join(format!("{stem}.svg")))
        .unwrap_or_else(|e| panic!("{}/plots/{stem}.svg: {e}", dir.display()))
}

/// The code of a file before its test module, line comments removed.
fn code_of(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    code.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// A plot kind depends on what a study has, never on which model it names: no code of
/// `src/plot/`, of `src/study/plots.rs` or of `src/study/plots/` names `ModelKind` (what a
/// plot needs of a model is the model's `geometry`).
#[test]
fn no_plot_code_names_a_model() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files_of = |dir: &str| std::fs::read_dir(root.join(dir)).unwrap().flatten().map(|e| e.path());
    let mut files: Vec<PathBuf> = files_of("plot").chain(files_of("study/plots")).collect();
    files.push(root.join("study/plots.rs"));
    assert!(files.len() > 12);
    for file in files {
        assert!(!code_of(&file).contains("ModelKind"), "{} names ModelKind", file.display());
    }
}

const HALF_CAR: &str = r#"
model = "half_car"
[fixed]
m_s = 1000.0
J_y = 1620.0
a1 = 1.2
a2 = 1.5
k2 = 28000.0
beta = 0.0936
mn_ms = 0.1
p_k = 8.0
x_seat = 0.3
[road]
class = "C"
u = 20.0
band = [0.5, 80.0]
"#;

const FULL_CAR: &str = r#"
model = "full_car"
[fixed]
m_s = 1400.0
r_x = 0.6
rho = 1.0
a1 = 1.215
a2 = 1.485
t1 = 1.55
t2 = 1.53
k_arb1 = 20000.0
k_arb2 = 8000.0
mn_ms = 0.11
p1 = 220000.0
p2 = 220000.0
x_seat = 0.1
y_seat = 0.37
k2 = 25000.0
beta = 0.08
[road]
class = "C"
u = 25.0
band = [0.5, 80.0]
coherence = "isotropic"
"#;

/// The half and the full car draw their frequency responses (seat acceleration, each
/// axle's tyre load), their undamped modes and comfort against road holding (the worst
/// axle), which were refused as quarter-car or pitch-plane plots.
#[test]
fn half_and_full_cars_draw_frequency_responses_modes_and_pareto() {
    let tmp = tempfile::tempdir().unwrap();
    let plots = r#"[output]
frf = true
frf_points = 120
plots = ["frf_body_acc", "frf_tyre_load", "modes", "pareto"]
"#;
    let half = format!("name = \"half\"\n{HALF_CAR}[axes]\nk1 = [25000.0, 31500.0, 40000.0]\n{plots}");
    let (dir, _) = run_text(tmp.path(), "half", &half);
    check_plots(&dir, &["frf_body_acc", "frf_tyre_load", "modes", "pareto"], &[]);
    let frf = svg_text(&dir, "frf_tyre_load");
    assert!(frf.contains("k1 = 25000 N/m, front") && frf.contains("k1 = 40000 N/m, rear"), "one curve per axle");
    assert!(svg_text(&dir, "frf_body_acc").contains("seat acceleration"));
    let modes = svg_text(&dir, "modes");
    assert!(modes.contains("the four undamped modes"), "half-car modes");
    assert!(modes.contains("bounce") && modes.contains("pitch") && modes.contains("front axle hop"));
    assert!(modes.contains("rear axle hop"));
    assert!(svg_text(&dir, "pareto").contains("max(dlc_1, dlc_2) [-] (road holding)"));

    let full = format!("name = \"full\"\n{FULL_CAR}[axes]\nk1 = [22000.0, 30000.0]\n{plots}");
    let (dir, _) = run_text(tmp.path(), "full", &full);
    check_plots(&dir, &["frf_body_acc", "frf_tyre_load", "modes", "pareto"], &[]);
    assert!(svg_text(&dir, "modes").contains("the seven undamped modes"));
    assert!(svg_text(&dir, "frf_tyre_load").contains("k1 = 30000 N/m, rear"));
    assert!(svg_text(&dir, "pareto").contains("max(dlc_fl, dlc_rl) [-] (road holding)"));
}

/// `pareto` and `optimum` of a half-car `[optimize]` study with a trade-off curve, and
/// `pareto` of a half-car Sobol' sample (refused before: "it is a quarter_car plot").
#[test]
fn half_car_optimisations_and_samples_draw_pareto() {
    let tmp = tempfile::tempdir().unwrap();
    let opt = format!(
        "name = \"half-opt\"\n{}[axes]\nk1 = [25000.0, 35000.0]\n[optimize]\nvary = {{ beta = [0.03, 0.3] }}\n\
         minimize = \"rms_seat_acc_wk\"\npareto = {{ against = \"dlc_1\", points = 4 }}\n\
         [output]\ncolumns = [\"rms_seat_acc_wk\", \"dlc_1\", \"dlc_2\"]\nplots = [\"pareto\", \"optimum\"]\n",
        HALF_CAR.replace("beta = 0.0936\n", "")
    );
    let (dir, _) = run_text(tmp.path(), "half-opt", &opt);
    check_plots(&dir, &["optimum", "pareto"], &["rms_seat_acc_wk"]);
    assert!(svg_text(&dir, "pareto").contains("exact trade-off of rms_seat_acc_wk against dlc_1"));

    let sampled = format!(
        "name = \"half-sobol\"\n{}[axes]\nk1 = {{ uniform = [20000.0, 45000.0] }}\nc2 = {{ log_uniform = [1000.0, 6000.0] }}\n\
         [sample]\nmethod = \"sobol\"\nn = 64\nseed = 1\n[output]\ncolumns = [\"rms_seat_acc_wk\", \"dlc_1\", \"dlc_2\"]\n\
         plots = [\"pareto\"]\n",
        HALF_CAR.replace("beta = 0.0936\n", "c1 = 2500.0\n")
    );
    let (dir, _) = run_text(tmp.path(), "half-sobol", &sampled);
    check_plots(&dir, &["pareto"], &["rms_seat_acc_wk [m/s²] (comfort)"]);
}

const QUARTER_CAR: &str = r#"
model = "quarter_car"
[fixed]
m_s = 1000.0
k = 70000.0
p_k = 8.0
[road]
class = "C"
band = [0.5, 80.0]
"#;

/// A study whose plots are all chosen heatmaps draws them: `check` names them and `run`
/// writes them (it drew nothing, silently), saying which contour levels lie outside the
/// values (they were dropped silently); a chosen heatmap of a headline column beside
/// `"heatmap"` writes a file of its own (they wrote the same name, one lost).
#[test]
fn chosen_heatmaps_alone_are_drawn_and_keep_their_own_files() {
    let tmp = tempfile::tempdir().unwrap();
    let axes = "[axes]\nmn_ms = [0.08, 0.16]\nc_copt = [0.5, 1.0, 2.0]\n";
    let text = format!(
        "name = \"chosen\"\n{QUARTER_CAR}u = 20.0\n{axes}[output]\nplots = [{{ heatmap = \"dlc\" }}, {{ heatmap = \"rms_travel\", levels = [0.01, 5.0] }}]\n"
    );
    write_study(tmp.path(), "chosen.toml", &text);
    let o = ridestudy(tmp.path()).args(["check", "chosen.toml"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("plots: heatmap of dlc, heatmap of rms_travel"), "{stdout}");
    let (dir, stdout) = run_text(tmp.path(), "chosen", &text);
    assert!(stdout.contains("plots (PNG and SVG) in"), "{stdout}");
    check_plots(&dir, &["heatmap-dlc-c_copt-mn_ms", "heatmap-rms_travel-c_copt-mn_ms"], &["c/c_opt"]);
    // a level outside the values is said, in the run's output and in the plot
    let note = "heatmap-rms_travel-c_copt-mn_ms: Level 5 m lies outside the values (";
    assert!(stdout.contains(&format!("plot note: {note}")), "{stdout}");
    assert!(svg_text(&dir, "heatmap-rms_travel-c_copt-mn_ms").contains("Level 5 m lies outside the values"));
    // and in the output of `ridestudy plot`, as `run` says it
    let o = ridestudy(tmp.path()).arg("plot").arg(&dir).output().unwrap();
    let redrawn = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && redrawn.contains(&format!("plot note: {note}")), "{redrawn}");

    let both = text.replace("plots = [", "plots = [\"heatmap\", ").replace("name = \"chosen\"", "name = \"both\"");
    let (dir, _) = run_text(tmp.path(), "both", &both);
    let files = plot_files(&dir);
    for stem in
        ["heatmap-dlc", "heatmap-rms_body_acc_wk", "heatmap-dlc-c_copt-mn_ms", "heatmap-rms_travel-c_copt-mn_ms"]
    {
        assert!(files.contains(&format!("{stem}.png")), "no {stem}: {files:?}");
    }
}

/// The Pareto plot of a grid draws one front per group of `[output] pareto.by` (it drew one
/// front across every speed), and a study without a description has no subtitle starting
/// with ". ".
#[test]
fn pareto_fronts_follow_the_pareto_groups() {
    let tmp = tempfile::tempdir().unwrap();
    let text = format!(
        "name = \"groups\"\n{QUARTER_CAR}[axes]\nmn_ms = [0.08, 0.16]\nu = [10.0, 30.0]\nc_copt = [0.3, 0.5, 0.7, 1.0, 1.4, 2.0]\n\
         [output]\npareto = {{ columns = [\"rms_body_acc_wk\", \"dlc\"], by = [\"mn_ms\", \"u\"] }}\nplots = [\"pareto\"]\n"
    );
    let (dir, _) = run_text(tmp.path(), "groups", &text);
    let svg = svg_text(&dir, "pareto");
    assert_eq!(svg.matches("Pareto front, ").count(), 4, "a front per (m_n/m_s, u)");
    assert!(svg.contains("Pareto front, m_n/m_s = 0.16, u = 30 m/s"));
    assert!(!svg.contains(">. "), "a subtitle starting with \". \"");
}

/// The default half-car heatmap over the seat position and a spring draws only the columns
/// that depend on both (it drew the damped frequency f_d1, which no seat changes).
#[test]
fn default_heatmaps_draw_columns_that_depend_on_both_axes() {
    let tmp = tempfile::tempdir().unwrap();
    let text = format!("name = \"seat\"\n{HALF_CAR}[axes]\nk1 = [25000.0, 31500.0, 40000.0]\nx_seat = [-0.5, 0.0, 0.5, 1.0]\n[output]\nplots = [\"heatmap\"]\n")
        .replace("x_seat = 0.3\n", "");
    let (dir, _) = run_text(tmp.path(), "seat", &text);
    check_plots(&dir, &["heatmap-rms_seat_acc_wk"], &["x_seat [m]"]);
}

/// The scatter matrix of a Saltelli design says how many samples the study asked for (n),
/// not its A and B rows as if they were n.
#[test]
fn the_scatter_subtitle_counts_the_samples() {
    let tmp = tempfile::tempdir().unwrap();
    let text = format!(
        "name = \"saltelli\"\n{QUARTER_CAR}u = 20.0\n[axes]\nmn_ms = {{ uniform = [0.08, 0.16] }}\nc_copt = {{ uniform = [0.4, 1.5] }}\n\
         [sample]\nmethod = \"sobol\"\nn = 64\nseed = 3\n[sensitivity]\noutputs = [\"rms_body_acc_wk\"]\n[output]\nplots = [\"scatter\"]\n"
    );
    let (dir, _) = run_text(tmp.path(), "saltelli", &text);
    let svg = svg_text(&dir, "scatter");
    let line = svg.lines().find(|l| l.contains("designs")).unwrap_or_default();
    assert!(line.contains("n = 64 scrambled Sobol") && line.contains("A and B rows: 128 ok designs"), "{line}");
}

/// Chosen line plots: `check` names each, `run` draws each in a file of its own with the
/// column's unit, a curve per `by` value named in the key, a panel per `panels` value and the
/// other swept axes held (named in the subtitle); the report page shows each with its
/// caption, and `ridestudy plot DIR` draws them again.
#[test]
fn chosen_line_plots_are_drawn_in_files_of_their_own() {
    let tmp = tempfile::tempdir().unwrap();
    let text = format!(
        "name = \"lines\"\n{QUARTER_CAR}[axes]\nmn_ms = [0.08, 0.16]\nu = [10.0, 20.0, 30.0, 40.0]\nc_copt = [0.5, 1.0, 2.0]\n[output]\n\
         plots = [{{ line = \"rms_body_acc_wk\", x = \"u\", by = \"c_copt\", panels = \"mn_ms\" }}, {{ line = \"dlc\", x = \"u\" }}]\n"
    );
    write_study(tmp.path(), "lines.toml", &text);
    let o = ridestudy(tmp.path()).args(["check", "lines.toml"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let named = "plots: line of rms_body_acc_wk against u, by c_copt, in panels of mn_ms, line of dlc against u";
    assert!(o.status.success() && stdout.contains(named), "{stdout}");
    let (dir, _) = run_text(tmp.path(), "lines", &text);
    let stems = ["line-dlc-u", "line-rms_body_acc_wk-u-by-c_copt-panels-mn_ms"];
    check_plots(&dir, &stems, &["u [m/s]"]);
    let chosen = svg_text(&dir, stems[1]);
    for words in ["rms_body_acc_wk [m/s²]", "c/c_opt = 0.5", "c/c_opt = 2", "m_n/m_s = 0.08", "m_n/m_s = 0.16"] {
        assert!(chosen.contains(words), "no {words:?}");
    }
    let held = svg_text(&dir, stems[0]);
    assert!(held.contains("dlc [-]") && held.contains("at their first value: m_n/m_s = 0.08, c/c_opt = 0.5"));
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    for (stem, caption) in
        [(stems[0], "dlc against u"), (stems[1], "rms_body_acc_wk against u, a curve per c_copt, a panel per mn_ms")]
    {
        assert!(page.contains(&format!("data-stem=\"{stem}\"")), "no figure {stem} on the page");
        assert!(page.contains(&format!("<figcaption>{caption} <span")), "no caption {caption:?}");
    }
    std::fs::remove_dir_all(dir.join("plots")).unwrap();
    let o = ridestudy(tmp.path()).arg("plot").arg(&dir).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check_plots(&dir, &stems, &["u [m/s]"]);
}
