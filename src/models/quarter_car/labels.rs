//! The quarter car's `layout` input (section 10.4): its texts parsed, its elements checked
//! against a study's given keys, and the inputs none of its layouts uses, for the validator
//! and the table schema ([`crate::models::LabelInput`]).

use crate::models::network::{DEFAULT_LAYOUT, ELEMENTS, Network, used_elements};
use crate::models::{LabelInput, LabelProblem, Refusal};

/// What a layout looks like, for errors.
const HINT: &str = "a layout such as \"k | c | b\" or \"k | (c_s - b_s)\": `|` parallel, `-` series (tighter), parentheses; elements k, c, b, k_s, c_s, b_s, k_n, c_n, b_n (first letter: k spring, c damper, b inerter)";

/// The quarter car's label input.
pub(crate) const LAYOUTS: LabelInput = LabelInput {
    plain_only: &[
        "f_u1",
        "f_u2",
        "f_u1_approx",
        "f_u2_approx",
        "f_c",
        "c_tangent",
        "c_road_holding",
        "peak_tyre_load_min",
        "c_min_rms_body_acc",
        "c_min_rms_body_acc_wk",
        "c_min_rms_tyre_load",
        "rms_body_acc_min",
        "rms_body_acc_wk_min",
        "rms_tyre_load_min",
    ],
    plain_form: "the layout k | c | b",
    every_form_hint: "name outputs every layout has (the RMS columns, dlc, the modes)",
    not_a_string: "expected a layout string",
    hint: HINT,
    parse,
    plain,
    unused,
    check_given,
    check_car: super::point::check,
    taken: Ok(()),
};

/// The layout input and the elements only a layout uses (not those of `k | c | b`).
const KEYS: [&str; 7] = ["layout", "k_s", "c_s", "b_s", "k_n", "c_n", "b_n"];

/// A model that takes the quarter car's inputs but only its plain form `k | c | b` (the
/// time domain's): its texts parsed as the frequency domain's but refused at the first key
/// of a layout given, nothing checked or left out against them; `check_car` checks its car.
pub(crate) const fn plain_form_only(
    check_car: fn(&crate::models::Values, &[String]) -> Result<(), crate::models::ModelError>,
) -> LabelInput {
    LabelInput {
        plain_only: &[],
        unused: |_| Vec::new(),
        check_given: |_, _| Vec::new(),
        check_car,
        taken: Err(Refusal {
            keys: &KEYS,
            problem: "suspension layouts are studied in the frequency domain; a [time] quarter car is k | c | b",
            hint: "remove the layout and its elements, or the [time] table",
        }),
        ..LAYOUTS
    }
}

/// A layout that parses and keeps the main spring `k`.
fn parse(text: &str, echoed: &str) -> Result<(), (String, String)> {
    let net = Network::parse(text).map_err(|e| (e.problem, HINT.to_string()))?;
    if !net.elements().contains(&0) {
        return Err((
            format!("layout {echoed} has no main spring `k`"),
            "every layout keeps the main spring k (it sets c_opt and p/k); add `k |`".to_string(),
        ));
    }
    Ok(())
}

/// Every layout is the chapter's `k | c | b`.
fn plain(layouts: &[String]) -> bool {
    layouts.iter().all(|l| Network::parse(l).is_ok_and(|n| n.is_default()))
}

/// The suspension elements (and their ratios: `c_copt` for `c`) that none of the layouts
/// uses, so that they are not written as columns of NaN or of a default.
fn unused(layouts: &[String]) -> Vec<&'static str> {
    let used = used_elements(layouts);
    let mut unused: Vec<&'static str> = ELEMENTS.iter().zip(used).filter(|(_, u)| !u).map(|(n, _)| *n).collect();
    if unused.contains(&"c") {
        unused.push("c_copt");
    }
    unused
}

/// Every element the layouts use is given, and every element given is used.
fn check_given(layouts: &[String], given: &dyn Fn(&str) -> bool) -> Vec<LabelProblem> {
    let used = used_elements(layouts);
    let default = [DEFAULT_LAYOUT.to_string()];
    let layouts = if layouts.is_empty() { &default[..] } else { layouts };
    let mut problems = Vec::new();
    for (e, name) in ELEMENTS.iter().enumerate() {
        let is_given = match *name {
            "c" => given("c") || given("c_copt"),
            "b" => true, // defaults to 0
            _ => given(name),
        };
        if used[e] && !is_given {
            problems.push(LabelProblem {
                key: name,
                at_labels: true,
                message: format!("the layout uses element `{name}` but no value is given"),
                hint: format!("give `{name}` in [fixed] or [axes]"),
            });
        }
        let explicitly = if *name == "c" { given("c") || given("c_copt") } else { given(name) };
        if !used[e] && explicitly {
            let key = if *name == "c" && !given("c") { "c_copt" } else { name };
            problems.push(LabelProblem {
                key,
                at_labels: false,
                message: format!("`{name}` is not in any of the study's layouts"),
                hint: format!("remove it, or use it in the layout (layouts: {})", layouts.join("; ")),
            });
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A layout without `k` and one that does not parse are refused, with the layout's hint
    /// for the second; the plain form is `k | c | b` alone.
    #[test]
    fn layouts_parse_and_check() {
        assert!(parse("k | c | (c_s - b_s)", "").is_ok());
        let (problem, hint) = parse("k_s | c", "\"k_s | c\"").unwrap_err();
        assert_eq!(problem, "layout \"k_s | c\" has no main spring `k`");
        assert!(hint.contains("add `k |`"));
        assert_eq!(parse("k | q", "").unwrap_err().1, HINT);
        assert!(plain(&[]) && plain(&["k | c | b".to_string()]));
        assert!(!plain(&["k | c | b".to_string(), "k | c".to_string()]));
        assert_eq!(unused(&["k | c_s".to_string()]), ["c", "b", "k_s", "b_s", "k_n", "c_n", "b_n", "c_copt"]);
        let given = |n: &str| ["k", "c", "k_n"].contains(&n);
        let problems = check_given(&["k | c | b_s".to_string()], &given);
        let keys: Vec<(&str, bool)> = problems.iter().map(|p| (p.key, p.at_labels)).collect();
        assert_eq!(keys, [("b_s", true), ("k_n", false)]);
        // the keys refused where only k | c | b is taken: the input and its own elements
        let own: Vec<&str> = ELEMENTS.iter().copied().filter(|e| !DEFAULT_LAYOUT.contains(e)).collect();
        assert_eq!(KEYS[1..], own[..]);
    }
}
