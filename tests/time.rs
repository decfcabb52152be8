//! The time domain's study file end to end: every check-time refusal of `[time]`, `[road]
//! profile` and `events`, `[dampers]`, the nonlinear elements and `[output] history` is
//! reported at the line of the offending key and names it; a run of a quarter car with a
//! bilinear damper and a bump stop, of a half car comparing damper curves on a measured
//! profile and of a full car on a synthesised two-track road completes.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::Output;

/// The study file's name in every test folder.
const STUDY: &str = "t.toml";

/// A quarter car without its damper (CONVENTIONS.md units: kg, N/m).
const QUARTER: &str = r#"name = "qt"
model = "quarter_car"
[fixed]
m_s = 320.0
m_n = 42.0
k = 24000.0
p = 210000.0
"#;

/// A half car without its dampers.
const HALF: &str = r#"name = "ht"
model = "half_car"
[fixed]
m_s = 1200.0
J_y = 1800.0
a1 = 1.1
a2 = 1.5
m_n1 = 40.0
m_n2 = 45.0
k1 = 38000.0
k2 = 32000.0
p1 = 200000.0
p2 = 200000.0
x_seat = 0.3
"#;

/// The full car of tests/full_car.rs, without its road.
const FULL: &str = r#"name = "ft"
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
"#;

/// A flat road at 10 m/s with one bump 5 m in, driven for 2 s (20 m).
const BUMP_ROAD: &str = r#"[road]
u = 10.0
events = [ { bump = { height = 0.05, length = 1.0, at = 5.0 } } ]
[time]
duration = 2.0
"#;

/// A road of ISO class C at 20 m/s for the frequency domain.
const PSD_ROAD: &str = r#"[road]
class = "C"
u = 20.0
"#;

/// One curve of `[dampers]`, "soft".
const SOFT: &str = r#"[dampers]
soft = { v = [-1.0, -0.1, 0.0, 0.1, 1.0], f = [-3000.0, -600.0, 0.0, 300.0, 1500.0] }
"#;

/// A one-track profile 20 m long, x from 0.
const SHORT_CSV: &[u8] = b"x,z\n0,0\n10,0.01\n20,0\n";

/// Runs `ridestudy ARGS` in a fresh folder holding the study `text` (as `t.toml`) and the
/// `files`; returns the folder (kept while the caller holds it) and the output.
fn in_folder(text: &str, files: &[(&str, &[u8])], args: &[&str]) -> (tempfile::TempDir, Output) {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), STUDY, text);
    for (name, bytes) in files {
        std::fs::write(tmp.path().join(name), bytes).unwrap();
    }
    let out = ridestudy(tmp.path()).args(args).output().unwrap();
    (tmp, out)
}

/// `ridestudy check t.toml`: (exit code, stdout, stderr).
fn check(text: &str, files: &[(&str, &[u8])]) -> (Option<i32>, String, String) {
    let (_tmp, out) = in_folder(text, files, &["check", STUDY]);
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code(), text(&out.stdout), text(&out.stderr))
}

/// The 1-based line of the one line of `text` that starts (after indentation) with `start`.
#[track_caller]
fn line_of(text: &str, start: &str) -> usize {
    let lines: Vec<usize> =
        text.lines().enumerate().filter(|(_, l)| l.trim_start().starts_with(start)).map(|(i, _)| i + 1).collect();
    assert_eq!(lines.len(), 1, "{start:?} should start exactly one line of the study:\n{text}");
    lines[0]
}

/// The (line, key) of the first `t.toml:LINE: `KEY`: ` error in `stderr`.
fn reported(stderr: &str) -> Option<(usize, String)> {
    let head = format!("{STUDY}:");
    let rest = stderr.lines().find_map(|l| l.split_once(&head).map(|(_, r)| r))?;
    let (line, rest) = rest.split_once(": `")?;
    let (key, _) = rest.split_once("`: ")?;
    Some((line.parse().ok()?, key.to_string()))
}

/// Asserts that `check` refuses `text` with exit code 2 and an error at the line of `text`
/// starting with `at`, naming `key`, whose problem or hint contains each of `says`.
#[track_caller]
fn assert_refused(text: &str, files: &[(&str, &[u8])], at: &str, key: &str, says: &[&str]) {
    let (code, _, err) = check(text, files);
    assert_eq!(code, Some(2), "{key} at {at:?}: expected exit code 2, stderr:\n{err}");
    assert_eq!(reported(&err), Some((line_of(text, at), key.to_string())), "{key} at {at:?}; stderr:\n{err}");
    for s in says {
        assert!(err.contains(s), "{key}: expected {s:?} in:\n{err}");
    }
}

/// Asserts that `check` accepts `text`; returns its stdout and stderr together.
#[track_caller]
fn assert_accepted(text: &str, files: &[(&str, &[u8])]) -> String {
    let (code, out, err) = check(text, files);
    assert_eq!(code, Some(0), "expected success, stderr:\n{err}\nstudy:\n{text}");
    out + &err
}

/// `ridestudy run t.toml --out DIR`, asserted to exit 0, to write
/// `DIR/<name>/results/part-00000.parquet` and to leave a folder that `ridestudy status`
/// reports complete (exit 0); returns the folder and `run`'s stdout.
#[track_caller]
fn run_complete(text: &str, files: &[(&str, &[u8])], name: &str) -> (tempfile::TempDir, String) {
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), STUDY, text);
    for (file, bytes) in files {
        std::fs::write(tmp.path().join(file), bytes).unwrap();
    }
    let out_dir: PathBuf = tmp.path().join("out");
    let out = ridestudy(tmp.path()).args(["run", STUDY, "--out"]).arg(&out_dir).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "run: {stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    let dataset = out_dir.join(name);
    assert!(dataset.join("results").join("part-00000.parquet").is_file(), "no results in {}", dataset.display());
    let status = ridestudy(tmp.path()).arg("status").arg(&dataset).output().unwrap();
    assert!(status.status.success(), "status: {}", String::from_utf8_lossy(&status.stdout));
    (tmp, stdout)
}

/// The cells of column `name` in the summary table that `run` prints (a header line starting
/// with `point`, then one line per row).
fn summary_column(stdout: &str, name: &str) -> Vec<String> {
    let mut lines = stdout.lines().skip_while(|l| !l.trim_start().starts_with("point "));
    let header: Vec<&str> = lines.next().map(|h| h.split_whitespace().collect()).unwrap_or_default();
    let Some(c) = header.iter().position(|h| *h == name) else { return Vec::new() };
    lines
        .map_while(|l| {
            let cells: Vec<&str> = l.split_whitespace().collect();
            cells.first().filter(|p| p.parse::<u64>().is_ok()).and(cells.get(c)).map(|s| s.to_string())
        })
        .collect()
}

/// The study text of a quarter car with damping `c = 1500` over `road`.
fn quarter_on(road: &str) -> String {
    [QUARTER, "c = 1500.0\n", road].concat()
}

/// A missing file, a directory and a file that is not UTF-8 are refused at `profile =`,
/// naming the file and why it cannot be read.
#[test]
fn an_unreadable_profile_is_refused_at_its_key() {
    let road = |file: &str| format!("[road]\nu = 10.0\nprofile = \"{file}\"\n[time]\nduration = 2.0\n");
    let text = quarter_on(&road("missing.csv"));
    assert_refused(&text, &[], "profile =", "road.profile", &["cannot read the profile", "missing.csv"]);
    let not_utf8: &[u8] = b"x,z\n0,0\n\xff\xfe,0.01\n";
    let text = quarter_on(&road("latin.csv"));
    assert_refused(&text, &[("latin.csv", not_utf8)], "profile =", "road.profile", &["cannot read the profile"]);
    // a directory
    let text = quarter_on(&road("roads"));
    let tmp = tempfile::tempdir().unwrap();
    write_study(tmp.path(), STUDY, &text);
    std::fs::create_dir(tmp.path().join("roads")).unwrap();
    let out = ridestudy(tmp.path()).args(["check", STUDY]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(reported(&err), Some((line_of(&text, "profile ="), "road.profile".into())), "{err}");
    assert!(err.contains("cannot read the profile roads"), "{err}");
}

/// A profile whose x does not increase, with NaN in z, with the wrong columns or in
/// millimetres is refused at `profile =`, and the problem names the file's own line.
#[test]
fn a_bad_profile_is_refused_at_its_key_with_the_files_line() {
    let text = quarter_on("[road]\nu = 10.0\nprofile = \"road.csv\"\n[time]\nduration = 2.0\n");
    let cases: [(&[u8], &[&str]); 6] = [
        (b"x,z\n0,0\n10,0.01\n5,0\n", &["road.csv:4:", "x = 5 after x = 10", "x must increase strictly"]),
        (b"x,z\n0,0\n10,0.01\n10,0.02\n", &["road.csv:4:", "x must increase strictly"]),
        (b"x,z\n0,0\n10,nan\n20,0\n", &["road.csv:3:", "z = nan", "finite"]),
        (b"x,y\n0,0\n10,0\n", &["road.csv:1:", "the header is `x,y`", "`x,z`"]),
        (b"x,z_right,z_left\n0,0,0\n10,0,0\n", &["road.csv:1:", "x,z_left,z_right"]),
        (b"x,z\n0,0\n10,0.004\n20,12.5\n", &["road.csv:4:", "z = 12.5 m", "millimetres", "divide the heights by 1000"]),
    ];
    for (csv, says) in cases {
        assert_refused(&text, &[("road.csv", csv)], "profile =", "road.profile", says);
    }
    // the same file, corrected, is accepted
    assert_accepted(&text, &[("road.csv", b"x,z\n0,0\n10,0.004\n20,0.0125\n")]);
}

/// An unknown event kind is refused at its line: the `events` key's on one line, the
/// event's own line in a list written over several.
#[test]
fn an_unknown_event_kind_is_refused_at_its_line() {
    let one_line =
        "[road]\nu = 10.0\nevents = [ { ramp = { height = 0.05, length = 1.0, at = 5.0 } } ]\n[time]\nduration = 2.0\n";
    assert_refused(&quarter_on(one_line), &[], "events =", "road.events", &["unknown event `ramp`", "pothole"]);
    let listed = r#"[road]
u = 10.0
events = [
  { bump = { height = 0.05, length = 1.0, at = 5.0 } },
  { ramp = { height = 0.05, length = 1.0, at = 8.0 } },
]
[time]
duration = 2.0
"#;
    assert_refused(&quarter_on(listed), &[], "{ ramp", "road.events", &["unknown event `ramp`"]);
}

/// An event beyond the stretch the car reaches in `duration` at `u` (or before a profile's
/// start) is refused at `events =`; one inside it is accepted.
#[test]
fn an_event_outside_the_road_is_refused() {
    let road = |at: &str| {
        format!(
            "[road]\nu = 10.0\nevents = [ {{ bump = {{ height = 0.05, length = 1.0, at = {at} }} }} ]\n[time]\nduration = 2.0\n"
        )
    };
    assert_refused(
        &quarter_on(&road("25.0")),
        &[],
        "events =",
        "road.events",
        &["the event at 25 m is outside the road the car drives (0 to 20 m)"],
    );
    assert_refused(&quarter_on(&road("20.0")), &[], "events =", "road.events", &["outside the road"]);
    assert_accepted(&quarter_on(&road("19.0")), &[]);
    // a profile from x = 100 m: an event at 50 m is behind the car
    let csv: &[u8] = b"x,z\n100,0\n200,0.01\n";
    let text = quarter_on(
        "[road]\nu = 10.0\nprofile = \"road.csv\"\nevents = [ { pothole = { depth = 0.03, length = 0.4, at = 50.0 } } ]\n[time]\nduration = 2.0\n",
    );
    assert_refused(&text, &[("road.csv", csv)], "events =", "road.events", &["the event at 50 m", "(100 to 120 m)"]);
}

/// `profile = { synth = ... }` without the road's PSD (no `class`, no `B`) is refused at
/// `profile =`; with `class` it is accepted.
#[test]
fn a_synthesised_profile_needs_a_psd() {
    let road = "[road]\nu = 10.0\nprofile = { synth = { seed = 1 } }\n[time]\nduration = 2.0\n";
    assert_refused(
        &quarter_on(road),
        &[],
        "profile =",
        "road.profile",
        &["a synthesised profile needs the road's PSD", "`class`"],
    );
    assert_accepted(&quarter_on(&road.replace("u = 10.0", "u = 10.0\nclass = \"C\"")), &[]);
}

/// A duration not after `settle` is refused at `duration =` (or at `[time]` when the
/// duration comes from the profile's length).
#[test]
fn a_duration_not_after_settle_is_refused() {
    for (settle, says) in
        [("2.0", "duration = 2 s is not after settle = 2 s"), ("3.0", "duration = 2 s is not after settle = 3 s")]
    {
        let text = quarter_on(&format!("{BUMP_ROAD}settle = {settle}\n"));
        assert_refused(&text, &[], "duration =", "time.duration", &[says, "larger than `settle`"]);
    }
    // the duration from a 20 m profile at 10 m/s is 2 s
    let text = quarter_on("[road]\nu = 10.0\nprofile = \"road.csv\"\n[time]\nsettle = 3.0\n");
    assert_refused(
        &text,
        &[("road.csv", SHORT_CSV)],
        "[time]",
        "time.duration",
        &["duration = 2 s is not after settle = 3 s"],
    );
    // a synthesised road
    let text = quarter_on(
        "[road]\nu = 10.0\nclass = \"C\"\nprofile = { synth = { seed = 1 } }\n[time]\nduration = 2.0\nsettle = 3.0\n",
    );
    assert_refused(&text, &[], "duration =", "time.duration", &["duration = 2 s is not after settle = 3 s"]);
    // settle before the duration is accepted
    assert_accepted(&quarter_on(&format!("{BUMP_ROAD}settle = 0.5\n")), &[]);
}

/// A flat road (no profile) without a duration is refused at `[time]`, the table that
/// lacks `duration`.
#[test]
fn a_flat_road_needs_a_duration() {
    let text = quarter_on(
        "[road]\nu = 10.0\nevents = [ { bump = { height = 0.05, length = 1.0, at = 5.0 } } ]\n[time]\nsettle = 0.5\n",
    );
    assert_refused(&text, &[], "[time]", "time.duration", &["a flat road has no length", "give `duration`"]);
}

/// A duration that drives past the profile file's end is accepted with a note that the road
/// is flat beyond it; a duration inside the profile gets no note.
#[test]
fn driving_past_the_profiles_end_is_a_note() {
    let road = |d: &str| format!("[road]\nu = 10.0\nprofile = \"road.csv\"\n[time]\nduration = {d}\n");
    let said = assert_accepted(&quarter_on(&road("4.0")), &[("road.csv", SHORT_CSV)]);
    assert!(said.contains("note: road.profile:"), "{said}");
    assert!(said.contains("pass the profile's end x = 20 m before 4 s"), "{said}");
    assert!(said.contains("flat at its last height"), "{said}");
    let said = assert_accepted(&quarter_on(&road("1.5")), &[("road.csv", SHORT_CSV)]);
    assert!(!said.contains("note:"), "{said}");
}

/// A two-track profile (x, z_left, z_right) is refused for the one-track cars at
/// `profile =`; the full car accepts it.
#[test]
fn two_tracks_are_refused_for_a_one_track_car() {
    let csv: &[u8] = b"x,z_left,z_right\n0,0,0\n50,0.01,-0.01\n100,0,0\n";
    let road = "[road]\nu = 10.0\nprofile = \"road.csv\"\n[time]\nduration = 2.0\n";
    let says: &[&str] = &["the profile has two tracks (z_left, z_right) and this car runs on one", "x, z"];
    assert_refused(&quarter_on(road), &[("road.csv", csv)], "profile =", "road.profile", says);
    let half = [HALF, "c1 = 2500.0\nc2 = 2200.0\n", road].concat();
    assert_refused(&half, &[("road.csv", csv)], "profile =", "road.profile", says);
    assert_accepted(&[FULL, road].concat(), &[("road.csv", csv)]);
}

/// A `[dampers]` curve whose velocities do not increase is refused at its line.
#[test]
fn a_damper_curve_must_increase_in_v() {
    for v in ["[-1.0, 0.5, 0.0, 1.0]", "[-1.0, 0.0, 0.0, 1.0]"] {
        let text = [
            QUARTER,
            "damper = \"soft\"\n[dampers]\n",
            &format!("soft = {{ v = {v}, f = [-3000.0, -100.0, 0.0, 1500.0] }}\n"),
            BUMP_ROAD,
        ]
        .concat();
        assert_refused(&text, &[], "soft =", "dampers.soft", &["v is not increasing"]);
    }
}

/// A `[dampers]` curve with the wrong sign (a force > 0 in rebound, < 0 in compression, or
/// F(0) != 0) is refused at its line; a force that falls as v grows too.
#[test]
fn a_damper_curve_must_have_the_right_sign() {
    for (curve, says) in [
        ("v = [-1.0, 0.0, 1.0], f = [100.0, 200.0, 1500.0]", "the force has the wrong sign: F(-1) = 100 N"),
        ("v = [-1.0, 0.5, 1.0], f = [-3000.0, -200.0, -100.0]", "the force has the wrong sign: F(0.5) = -200 N"),
        ("v = [-1.0, 1.0], f = [-1000.0, 3000.0]", "the force has the wrong sign: F(0) = 1000 N"),
        ("v = [-1.0, 0.0, 1.0], f = [-3000.0, 0.0, -1500.0]", "the force falls from 0 to -1500 N"),
    ] {
        let text = [QUARTER, "damper = \"hard\"\n[dampers]\n", &format!("hard = {{ {curve} }}\n"), BUMP_ROAD].concat();
        assert_refused(&text, &[], "hard =", "dampers.hard", &[says]);
    }
    assert_accepted(&[QUARTER, "damper = \"soft\"\n", SOFT, BUMP_ROAD].concat(), &[]);
}

/// A `damper` naming no curve of `[dampers]` is refused at its line, in `[fixed]` and in an
/// axis.
#[test]
fn a_damper_must_name_a_curve() {
    let text = [QUARTER, "damper = \"nope\"\n", SOFT, BUMP_ROAD].concat();
    assert_refused(&text, &[], "damper = \"nope\"", "fixed.damper", &["no damper curve \"nope\" in [dampers]"]);
    let text = [QUARTER, "[axes]\ndamper = [\"soft\", \"nope\"]\n", SOFT, BUMP_ROAD].concat();
    assert_refused(&text, &[], "damper = [", "axes.damper", &["no damper curve \"nope\""]);
    let text = [HALF, "c1 = 2500.0\ndamper2 = \"nope\"\n", SOFT, BUMP_ROAD].concat();
    assert_refused(&text, &[], "damper2 =", "fixed.damper2", &["no damper curve \"nope\""]);
}

/// A damper naming a curve that `[dampers]` refused is not reported again: the curve's
/// error, at its line, is the study's one.
#[test]
fn a_damper_naming_a_refused_curve_is_reported_once() {
    let curve = "hard = { v = [1.0, 0.0], f = [0.0, 0.0] }\n";
    let text = [QUARTER, "damper = \"hard\"\n[dampers]\n", curve, BUMP_ROAD].concat();
    assert_refused(&text, &[], "hard =", "dampers.hard", &["v is not increasing"]);
    let (_, _, err) = check(&text, &[]);
    assert!(!err.contains("no damper curve"), "the damper reported again:\n{err}");
}

/// A nonlinear element in a frequency-domain study (no `[time]`) is refused at its line
/// with the hint to add `[time]`.
#[test]
fn nonlinear_inputs_need_time() {
    let add_time = "add a [time] table";
    let text = [QUARTER, "c_bump = 1000.0\nc_rebound = 2000.0\n", PSD_ROAD].concat();
    assert_refused(&text, &[], "c_bump =", "fixed.c_bump", &["`c_bump` is a nonlinear element", add_time]);
    let text = [QUARTER, "c = 1500.0\nbump_stop_gap = 0.05\nk_bump_stop = 2e5\n", PSD_ROAD].concat();
    assert_refused(&text, &[], "bump_stop_gap =", "fixed.bump_stop_gap", &["nonlinear element", add_time]);
    let text = [QUARTER, "c = 1500.0\n[axes]\nc_rebound = [1000.0, 2000.0]\n", PSD_ROAD].concat();
    assert_refused(&text, &[], "c_rebound =", "axes.c_rebound", &["`c_rebound` is a nonlinear element", add_time]);
    let text = [HALF, "c1 = 2500.0\nc2 = 2200.0\nk_rebound_stop2 = 1e5\n", PSD_ROAD].concat();
    assert_refused(&text, &[], "k_rebound_stop2 =", "fixed.k_rebound_stop2", &["nonlinear element", add_time]);
    // the linear car is accepted
    assert_accepted(&[QUARTER, "c = 1500.0\n", PSD_ROAD].concat(), &[]);
}

/// `[dampers]`, `[road] events`, `[road] profile` and `[output] history` without `[time]`
/// are refused at their lines with the hint to add `[time]`.
#[test]
fn time_tables_and_keys_need_time() {
    let add_time = "add a [time] table";
    let text = [QUARTER, "c = 1500.0\n", SOFT, PSD_ROAD].concat();
    assert_refused(&text, &[], "[dampers]", "dampers", &["only in the time domain", add_time]);
    let road = [PSD_ROAD, "events = [ { bump = { height = 0.05, length = 1.0, at = 5.0 } } ]\n"].concat();
    assert_refused(&quarter_on(&road), &[], "events =", "road.events", &["only in the time domain", add_time]);
    let road = [PSD_ROAD, "profile = \"road.csv\"\n"].concat();
    let file: &[(&str, &[u8])] = &[("road.csv", SHORT_CSV)];
    assert_refused(&quarter_on(&road), file, "profile =", "road.profile", &["only in the time domain", add_time]);
    let text = quarter_on(&[PSD_ROAD, "[output]\nhistory = { points = [0] }\n"].concat());
    assert_refused(&text, &[], "history =", "output.history", &["only in the time domain", add_time]);
}

/// `[time]` with the pitch plane (no tyres) is refused at `[time]`, pointing to the half car.
#[test]
fn the_pitch_plane_has_no_time_domain() {
    let text = r#"name = "pt"
model = "pitch_plane"
[fixed]
m_s = 1200.0
J_y = 1800.0
a1 = 1.1
a2 = 1.5
k1 = 38000.0
k2 = 32000.0
c1 = 2500.0
c2 = 2200.0
"#
    .to_string()
        + BUMP_ROAD;
    assert_refused(&text, &[], "[time]", "time", &["pitch_plane has no tyres", "model = \"half_car\""]);
}

/// `[time]` with a suspension layout (or one of its elements) is refused at that key.
#[test]
fn time_refuses_suspension_layouts() {
    for (key, line) in [("layout", "layout = \"k | c | b\"\n"), ("k_s", "k_s = 8000.0\n"), ("c_n", "c_n = 300.0\n")] {
        let text = [QUARTER, "c = 1500.0\n", line, BUMP_ROAD].concat();
        assert_refused(&text, &[], &format!("{key} ="), key, &["suspension layouts", "k | c | b"]);
    }
}

/// `c` with `c_bump` and `c_rebound` is over-determined, refused at `c =` (per axle for the
/// half car); so are `damper` with them and `c_copt` with them.
#[test]
fn a_linear_and_a_nonlinear_damper_are_over_determined() {
    let text = [QUARTER, "c = 1500.0\nc_bump = 1000.0\nc_rebound = 2000.0\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "c =", "c", &["over-determined", "a nonlinear damper replaces `c`"]);
    let text = [HALF, "c1 = 2500.0\nc2 = 2200.0\nc_bump1 = 1000.0\nc_rebound1 = 2000.0\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "c1 =", "c1", &["over-determined", "replaces `c1`"]);
    let text = [QUARTER, "damper = \"soft\"\nc_bump = 1000.0\nc_rebound = 2000.0\n", SOFT, BUMP_ROAD].concat();
    assert_refused(&text, &[], "c_bump =", "c_bump", &["over-determined", "or `damper`, not both"]);
    let text = [QUARTER, "c_copt = 1.0\nc_bump = 1000.0\nc_rebound = 2000.0\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "c_copt =", "c_copt", &["over-determined"]);
}

/// `c_bump` without `c_rebound` is under-determined, refused at `c_bump =` asking for
/// `c_rebound`.
#[test]
fn a_bilinear_damper_needs_both_coefficients() {
    let text = [QUARTER, "c_bump = 1000.0\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "c_bump =", "c_bump", &["under-determined", "give `c_rebound`"]);
    let text = [HALF, "c1 = 2500.0\nc_bump2 = 1000.0\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "c_bump2 =", "c_bump2", &["under-determined", "give `c_rebound2`"]);
}

/// A `bump_stop_gap` without `k_bump_stop` is under-determined, refused at the gap's line
/// naming the stiffness it lacks (per axle for the half car, and for the rebound stop).
#[test]
fn a_stop_needs_its_stiffness() {
    let text = [QUARTER, "c = 1500.0\nbump_stop_gap = 0.05\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "bump_stop_gap =", "bump_stop_gap", &["under-determined", "`k_bump_stop`"]);
    let text = [QUARTER, "c = 1500.0\nrebound_stop_gap = 0.08\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "rebound_stop_gap =", "rebound_stop_gap", &["under-determined", "`k_rebound_stop`"]);
    let text = [HALF, "c1 = 2500.0\nc2 = 2200.0\nbump_stop_gap2 = 0.04\n", BUMP_ROAD].concat();
    assert_refused(&text, &[], "bump_stop_gap2 =", "bump_stop_gap2", &["under-determined", "`k_bump_stop2`"]);
}

/// `[output] history` naming a point the study does not have is refused at `history =`.
#[test]
fn a_history_must_name_existing_points() {
    let text = quarter_on(&[BUMP_ROAD, "[output]\nhistory = { points = [99] }\n"].concat());
    assert_refused(&text, &[], "history =", "output.history", &["point 99 does not exist", "from 0 to 0"]);
    let axes = "[axes]\nc = [1000.0, 2000.0]\n";
    let text = [QUARTER, axes, BUMP_ROAD, "[output]\nhistory = { points = [0, 2] }\n"].concat();
    assert_refused(&text, &[], "history =", "output.history", &["point 2 does not exist", "from 0 to 1"]);
    assert_accepted(&[QUARTER, axes, BUMP_ROAD, "[output]\nhistory = { points = [0, 1] }\n"].concat(), &[]);
}

/// A quarter car over a bump with a bilinear damper zipped against a linear pair and a
/// bump stop: both rows ok, the stop engaged in both.
#[test]
fn a_quarter_car_with_a_bilinear_damper_and_a_bump_stop_runs() {
    let text = [
        QUARTER,
        "bump_stop_gap = 0.03\nk_bump_stop = 200000.0\n",
        "[axes]\nc_bump = [1200.0, 1800.0]\nc_rebound = [2400.0, 1800.0]\n[grid]\nzip = [[\"c_bump\", \"c_rebound\"]]\n",
        "[road]\nu = 10.0\nevents = [ { bump = { height = 0.08, length = 0.6, at = 5.0 } } ]\n",
        "[time]\nduration = 3.0\nsettle = 0.2\n",
        "[output]\nsummary = [\"c_bump\", \"c_rebound\", \"bump_stop_time\", \"max_damper_force\"]\n",
    ]
    .concat();
    let (_tmp, stdout) = run_complete(&text, &[], "qt");
    assert!(stdout.contains("status  ok: 2"), "{stdout}");
    assert_eq!(summary_column(&stdout, "c_rebound"), ["2400", "1800"], "{stdout}");
    let on_stop: Vec<f64> = summary_column(&stdout, "bump_stop_time").iter().map(|s| s.parse().unwrap()).collect();
    assert!(on_stop.len() == 2 && on_stop.iter().all(|t| *t > 1e-3 && *t < 1.0), "{stdout}");
    let force: Vec<f64> = summary_column(&stdout, "max_damper_force").iter().map(|s| s.parse().unwrap()).collect();
    assert!(force.len() == 2 && force.iter().all(|f| f.is_finite() && *f > 0.0), "{stdout}");
}

/// A half car comparing two `[dampers]` curves on the front axle (an axis of names), the
/// rear on one curve, over a profile file written here: the run completes with both rows.
#[test]
fn a_half_car_with_a_damper_curve_axis_runs_on_a_profile_file() {
    let mut csv = String::from("x,z\n");
    for i in 0..=160 {
        let x = 0.25 * f64::from(i);
        let z = 0.005 * (std::f64::consts::TAU * x / 4.0).sin() + 0.002 * (std::f64::consts::TAU * x / 1.3).sin();
        csv.push_str(&format!("{x},{z:.6}\n"));
    }
    let text = [
        HALF,
        "damper2 = \"soft\"\n[axes]\ndamper1 = [\"soft\", \"hard\"]\n",
        SOFT,
        "hard = { v = [-1.0, -0.1, 0.0, 0.1, 1.0], f = [-5000.0, -1000.0, 0.0, 500.0, 2500.0] }\n",
        "[road]\nu = 10.0\nprofile = \"roads/wavy.csv\"\n[time]\nduration = 3.0\nsettle = 0.5\n",
        "[output]\nsummary = [\"damper1\", \"max_damper_force_1\"]\n",
    ]
    .concat();
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("roads")).unwrap();
    std::fs::write(tmp.path().join("roads").join("wavy.csv"), &csv).unwrap();
    write_study(tmp.path(), STUDY, &text);
    let out_dir = tmp.path().join("out");
    let out = ridestudy(tmp.path()).args(["run", STUDY, "--out"]).arg(&out_dir).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("2 of 2 points"), "{stdout}");
    assert!(out_dir.join("ht").join("results").join("part-00000.parquet").is_file());
    assert_eq!(summary_column(&stdout, "damper1"), ["soft", "hard"], "{stdout}");
    let status = ridestudy(tmp.path()).arg("status").arg(out_dir.join("ht")).output().unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stdout));
    // both rows ok (a curve's linear damping is set without resolving the car again), and
    // the hard front damper pushes harder than the soft one
    assert!(stdout.contains("status  ok: 2"), "{stdout}");
    let force: Vec<f64> = summary_column(&stdout, "max_damper_force_1").iter().map(|f| f.parse().unwrap()).collect();
    assert!(force[1] > force[0], "{force:?}");
}

/// A full car on a synthesised two-track road with isotropic coherence (class C) runs to an
/// ok row.
#[test]
fn a_full_car_on_a_synthesised_two_track_road_runs() {
    let road = r#"[road]
class = "C"
u = 25.0
coherence = "isotropic"
profile = { synth = { seed = 3 } }
[time]
duration = 4.0
settle = 1.0
"#;
    let (_tmp, stdout) = run_complete(&[FULL, road].concat(), &[], "ft");
    assert!(stdout.contains("status  ok: 1"), "{stdout}");
    let roll: Vec<f64> = summary_column(&stdout, "rms_roll_acc").iter().map(|s| s.parse().unwrap()).collect();
    assert!(roll.len() == 1 && roll[0] > 0.0 && roll[0].is_finite(), "two different tracks roll the car: {stdout}");
}

/// Paths stay relative to the study file: a study checked from another folder finds its
/// profile next to it.
#[test]
fn a_profile_path_is_relative_to_the_study_file() {
    let tmp = tempfile::tempdir().unwrap();
    let sub: &Path = &tmp.path().join("studies");
    std::fs::create_dir(sub).unwrap();
    std::fs::write(sub.join("road.csv"), SHORT_CSV).unwrap();
    write_study(sub, STUDY, &quarter_on("[road]\nu = 10.0\nprofile = \"road.csv\"\n[time]\nduration = 1.5\n"));
    let out = ridestudy(tmp.path()).args(["check", "studies/t.toml"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// `[output] history` writes `history/` with the chosen points only, one row per sample from
/// 0 to the duration (`point`, `t`, the signals), and draws a `history` plot per point.
#[test]
fn histories_are_written_for_the_chosen_points() {
    use polars::prelude::{ParquetReader, SerReader};
    let text =
        [QUARTER, "[axes]\nc = [1000.0, 2000.0]\n", BUMP_ROAD, "[output]\nhistory = { points = [1], dt = 0.01 }\n"]
            .concat();
    let (tmp, _) = run_complete(&text, &[], "qt");
    let root = tmp.path().join("out").join("qt");
    let files: Vec<PathBuf> = std::fs::read_dir(root.join("history")).unwrap().flatten().map(|e| e.path()).collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let df = ParquetReader::new(std::fs::File::open(&files[0]).unwrap()).finish().unwrap();
    // 2 s every 10 ms, both ends included, point 1 only
    assert_eq!(df.height(), 201);
    let points = df.column("point").unwrap().u64().unwrap().clone();
    assert!(points.into_no_null_iter().all(|p| p == 1));
    for name in ["t", "road", "body_acc", "body_acc_wk", "travel", "tyre_load", "damper_force"] {
        assert!(df.column(name).is_ok(), "no column {name}");
    }
    let plots: Vec<String> = std::fs::read_dir(root.join("plots"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(plots.iter().any(|p| p == "history-1.png") && plots.iter().any(|p| p == "history-1.svg"), "{plots:?}");
    assert!(!plots.iter().any(|p| p == "history-0.png"), "{plots:?}");
}

/// A time-domain study sampled by Sobol' (the damper's two coefficients), with a
/// `[sensitivity]` of the VDV, gives the same rows on one thread, on two, and from two
/// shards: the engine takes the time domain as it takes the frequency domain.
#[test]
fn time_rows_are_the_same_on_any_thread_count_or_shard() {
    let text = [
        QUARTER,
        "bump_stop_gap = 0.04\nk_bump_stop = 250000.0\n",
        "[axes]\nc_bump = { log_uniform = [500.0, 3000.0] }\nc_rebound = { log_uniform = [800.0, 6000.0] }\n",
        "[sample]\nmethod = \"sobol\"\nn = 8\n[sensitivity]\noutputs = [\"vdv_body_acc_wk\"]\nbootstrap = 50\n",
        BUMP_ROAD,
    ]
    .concat();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let path = write_study(dir, STUDY, &text);
    for (out, threads) in [("one", "1"), ("two", "2")] {
        let o = ridestudy(dir).arg("run").arg(&path).args(["--out", out, "--threads", threads]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for shard in ["0/2", "1/2"] {
        let o = ridestudy(dir).arg("run").arg(&path).args(["--out", "sharded", "--shard", shard]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let one = read_table(&dir.join("one/qt/results"));
    assert_eq!(one.height(), 8 * 4, "the Saltelli rows A, B and one per input");
    assert!(one.column("status").unwrap().str().unwrap().iter().all(|s| s == Some("ok")));
    assert_tables_identical(&one, &read_table(&dir.join("two/qt/results")));
    assert_tables_identical(&one, &read_table(&dir.join("sharded/qt/results")));
    assert!(dir.join("one/qt/sensitivity/indices.parquet").is_file());
}

/// The linear car's modes on request: a time-domain quarter car with a linear damper has the
/// frequency domain's damped frequencies and ratios, and a bilinear damper those of its mean.
#[test]
fn the_linear_cars_modes_are_the_frequency_domains() {
    let modes = "[output]\ncolumns = [\"f_d1\", \"f_d2\", \"zeta_1\", \"zeta_2\"]\nsummary = [\"f_d1\", \"f_d2\", \"zeta_1\", \"zeta_2\"]\n";
    let freq = [QUARTER, "c = 1500.0\n", modes].concat();
    let time = [QUARTER, "c = 1500.0\n", BUMP_ROAD, modes].concat();
    let bilinear = [QUARTER, "c_bump = 1000.0\nc_rebound = 2000.0\n", BUMP_ROAD, modes].concat();
    let (_t1, a) = run_complete(&freq, &[], "qt");
    let (_t2, b) = run_complete(&time, &[], "qt");
    let (_t3, c) = run_complete(&bilinear, &[], "qt");
    for column in ["f_d1", "f_d2", "zeta_1", "zeta_2"] {
        let want = summary_column(&a, column);
        assert!(!want.is_empty() && want[0] != "NaN", "{a}");
        assert_eq!(summary_column(&b, column), want, "{column}: {b}");
        assert_eq!(summary_column(&c, column), want, "{column}: {c}");
    }
}

/// An event on one track stays there: a full car over a left-only pothole on a flat road, or
/// on a synthesised road with identical tracks, rolls; both-track events do not roll it. A
/// one-track profile file cannot carry a one-sided event under the full car.
#[test]
fn a_one_sided_event_rolls_the_full_car() {
    let roll = |road: &str| -> f64 {
        let (_tmp, stdout) = run_complete(&[FULL, road].concat(), &[], "ft");
        assert!(stdout.contains("status  ok: 1"), "{stdout}");
        summary_column(&stdout, "rms_roll_acc")[0].parse().unwrap()
    };
    let flat = |track: &str| {
        format!(
            "[road]\nu = 10.0\nevents = [ {{ pothole = {{ depth = 0.04, length = 0.5, at = 5.0, track = \"{track}\" }} }} ]\n[time]\nduration = 2.0\n"
        )
    };
    assert!(roll(&flat("left")) > 1e-3);
    assert!(roll(&flat("both")) < 1e-9);
    let synth = "[road]\nclass = \"A\"\nu = 10.0\ncoherence = \"identical\"\nprofile = { synth = { seed = 2 } }\nevents = [ { bump = { height = 0.03, length = 0.5, at = 5.0, track = \"right\" } } ]\n[time]\nduration = 2.0\n";
    assert!(roll(synth) > 1e-3, "an identical two-track road keeps a right-only bump on the right");
    let file = [FULL, "[road]\nu = 10.0\nprofile = \"road.csv\"\nevents = [ { bump = { height = 0.03, length = 0.5, at = 5.0, track = \"left\" } } ]\n[time]\nduration = 1.0\n"].concat();
    assert_refused(&file, &[("road.csv", b"x,z\n0,0\n100,0\n")], "profile =", "road.profile", &["two tracks"]);
}

/// A PSD without a synthesised profile would leave the car on a flat road (or the file) where
/// a random road was meant, and a flat road without events moves nothing: both are refused.
#[test]
fn a_psd_needs_a_synthesised_profile_and_a_flat_road_needs_events() {
    let text = quarter_on(
        "[road]\nu = 20.0\nclass = \"C\"\nevents = [ { bump = { height = 0.05, length = 1.0, at = 5.0 } } ]\n[time]\nduration = 2.0\n",
    );
    assert_refused(&text, &[], "[road]", "road.class", &["only a synthesised profile uses", "synth"]);
    let text = quarter_on("[road]\nu = 20.0\n[time]\nduration = 2.0\n");
    assert_refused(&text, &[], "[road]", "road.events", &["nothing moves the car"]);
}
