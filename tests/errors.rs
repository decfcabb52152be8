//! Every error of a study file at once, in file order (issue 28): a mistake in one table does
//! not hide the mistakes of the others, two mistakes in one table are both reported, and a
//! structural mistake (an unknown table or key, a value of the wrong type) stops only the
//! checks that depend on it. Each error keeps its key, its line and its hint.

use ridestudy::study::from_text;
use std::path::Path;

/// The errors of `text`, as `check` prints them.
fn errors(text: &str) -> String {
    match from_text(Path::new("s.toml"), text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Asserts that each needle is in `text`, once, and in the order given.
#[track_caller]
fn in_order(text: &str, needles: &[&str]) {
    let mut last = 0;
    for needle in needles {
        let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}` is not reported:\n{text}"));
        assert_eq!(text.matches(needle).count(), 1, "`{needle}` reported more than once:\n{text}");
        assert!(at >= last, "`{needle}` is out of file order:\n{text}");
        last = at;
    }
}

/// Mistakes in [fixed] (two unknown keys and a negative mass), in [road] and two in
/// [output]: every one, by line.
#[test]
fn every_mistake_of_every_table_is_reported_in_file_order() {
    let text = "name = \"x\"
model = \"quarter_car\"
description = \"d\"
[fixed]
m_s = -400.0
m_n = 40.0
p_k = 8.0
c_copt = 1.0
k = 20000.0
spring = 3.0
damper = 2.0
[road]
class = \"C\"
u = 20.0
points = 3
method = \"exakt\"
[output]
columns = [\"f_u3\"]
plots = [\"nodes\"]
";
    let e = errors(text);
    in_order(
        &e,
        &[
            "s.toml:5: `m_s`",
            "s.toml:10: `fixed.spring`",
            "s.toml:11: `fixed.damper`",
            "s.toml:15: `road.points`",
            "s.toml:16: `road.method`",
            "s.toml:18: `output.columns`",
            "s.toml:19: `output.plots`",
        ],
    );
    assert!(e.starts_with("7 errors, in file order"), "{e}");
    // each keeps its hint
    assert!(e.contains("did you mean `f_u1`?") && e.contains("\"auto\"") && e.contains("from 8 to"), "{e}");
}

/// An unknown table, an unknown key and a value of the wrong type (structural mistakes, found
/// while reading the file) beside mistakes of values: all of them, in file order.
#[test]
fn structural_mistakes_do_not_hide_the_others() {
    let text = "name = \"x\"
model = \"quarter_car\"
description = \"d\"
[fixed]
m_s = 400.0
m_n = 40.0
p_k = 8.0
c_copt = 1.0
k = 20000.0
spring = 3.0
[road]
class = \"C\"
u = 20.0
speed = 3
points = \"many\"
[output]
plots = \"heatmap\"
summary_sort = \"rms_seat_acc_wk\"
[plot]
x = 1
";
    let e = errors(text);
    in_order(
        &e,
        &[
            "s.toml:10: `fixed.spring`",
            "line 14",
            "unknown field `speed`",
            "line 15",
            "line 17",
            "s.toml:18: `output.summary_sort`",
            "line 19",
            "unknown field `plot`",
        ],
    );
    assert!(e.starts_with("6 errors, in file order"), "{e}");
    assert!(e.contains("did you mean `rms_body_acc_wk`?"), "{e}");
}

/// An axis that cannot be read skips the checks that need its values (the zip group it is
/// in), not the rest of the file; a misspelt input is not also reported as missing.
#[test]
fn a_broken_axis_skips_only_what_depends_on_it() {
    let text = "name = \"x\"
model = \"quarter_car\"
description = \"d\"
[fixed]
m_s = 400.0
ms = 40.0
p_k = 8.0
[axes]
k = { linspace = [15000.0, 25000.0] }
c = [1000.0, 2000.0, 3000.0]
[grid]
zip = [[\"k\", \"c\"]]
[output]
columns = [\"f_u3\"]
";
    let e = errors(text);
    in_order(&e, &["s.toml:6: `fixed.ms`", "s.toml:9: `axes.k`", "s.toml:14: `output.columns`"]);
    assert!(e.starts_with("3 errors, in file order"), "{e}");
    assert!(!e.contains("grid.zip"), "the zip group needs k's values: {e}");
    assert!(!e.contains("under-determined"), "m_n was given, misspelt: {e}");
}

/// One mistake is reported as before: alone, without a count.
#[test]
fn a_single_mistake_is_reported_alone() {
    let text = "name = \"x\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\nm_n = 40.0\np_k = 8.0\nc_copt = 1.0\nk = 20000.0\n[road]\nclass = \"C\"\nu = 20.0\npoints = \"many\"\n";
    let e = errors(text);
    assert!(e.contains("line 12") && e.contains("points") && !e.contains("errors, in file order"), "{e}");
}

/// A misspelt table holds what the study lacks: the checks that need it (the road of the road
/// columns, the speed) are skipped, the others run.
#[test]
fn a_misspelt_table_is_not_also_missing() {
    let text = "name = \"x\"
model = \"quarter_car\"
[fixed]
m_s = 1000.0
k = 70000.0
p_k = 8.0
mn_ms = 0.1
c_copt = 1.0
[raod]
B = 1e-6
u = 20.0
[output]
columns = [\"rms_body_acc_wk\", \"f_u3\"]
";
    let e = errors(text);
    in_order(&e, &["line 9", "did you mean `road`?", "s.toml:13: `output.columns`"]);
    assert!(e.starts_with("2 errors, in file order"), "{e}");
    assert!(!e.contains("needs a random road") && !e.contains("`u`"), "{e}");
}
