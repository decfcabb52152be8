//! The reference a user reads against what the program does: `ridestudy model` shows each
//! input's default and whether it is required, taken from the model's own rules.

mod common;

use std::process::Output;

fn run(args: &[&str]) -> String {
    let out: Output = std::process::Command::new(common::bin()).args(args).output().unwrap();
    assert!(out.status.success(), "ridestudy {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// The line of `ridestudy model NAME` that lists the input `input`.
fn input_line<'a>(text: &'a str, input: &str) -> &'a str {
    text.lines()
        .find(|l| l.split_whitespace().next() == Some(input))
        .unwrap_or_else(|| panic!("no line for `{input}` in:\n{text}"))
}

#[test]
fn model_shows_each_inputs_default_and_whether_it_is_required() {
    let text = run(&["model", "quarter_car"]);
    assert!(input_line(&text, "m_s").contains("required"), "{text}");
    assert!(input_line(&text, "k").contains("required"), "{text}");
    assert!(input_line(&text, "b").contains("default 0"), "{text}");
    assert!(input_line(&text, "layout").contains("default k | c | b"), "{text}");
    assert!(input_line(&text, "k_s").contains("optional"), "{text}");
    // the mass of the wheel is given one of two ways: the rule names both
    assert!(input_line(&text, "m_n").contains("one of m_n, mn_ms"), "{text}");
    assert!(input_line(&text, "mn_ms").contains("one of m_n, mn_ms"), "{text}");
    // the road's inputs are needed with a [road] only
    assert!(input_line(&text, "u").contains("required with a [road]"), "{text}");
    assert!(input_line(&text, "w").contains("default 2"), "{text}");

    let text = run(&["model", "full_car"]);
    for (input, need) in [("m_s", "required"), ("k_arb1", "default 0"), ("b2", "default 0")] {
        assert!(input_line(&text, input).contains(need), "{input}: {need}\n{text}");
    }
    assert!(input_line(&text, "coherence").contains("with a [road]"), "{text}");
    // the time domain's nonlinear elements are optional
    assert!(input_line(&text, "k_bump_stop1").contains("optional"), "{text}");

    // every input of every model says one of these
    let text = run(&["model"]);
    let mut inputs = false;
    for line in text.lines() {
        if line.starts_with("inputs") || line.starts_with("in the time domain") {
            inputs = true;
        } else if line.is_empty() || line.starts_with("outputs") || line.starts_with("and instead") {
            inputs = false;
        } else if inputs && line.starts_with("  ") {
            assert!(
                ["required", "one of", "a rule of", "default", "optional"].iter().any(|w| line.contains(w)),
                "an input line without its need: {line}"
            );
        }
    }
}
