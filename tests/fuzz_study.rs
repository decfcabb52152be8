//! Hostile input for the study parser and the grid: arbitrary bytes and arbitrary TOML built
//! from the study format's own keys and from wrong ones, with hostile values (nan, ±inf,
//! 1e±300, empty and huge axes, wrong types). Parsing never panics, hangs or allocates without
//! bound; every rejection names a key (or a line); every accepted study can be expanded.
//!
//! CI runs a short seeded pass. The long run (README, "Development"):
//! `PROPTEST_CASES=200000 RIDESTUDY_FUZZ_SEED=$RANDOM cargo test --release --test fuzz_study`.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use ridestudy::models::MAX_INPUTS;
use ridestudy::models::ModelKind;
use ridestudy::points::{Grid, Parts};
use ridestudy::study::{StudyError, from_text};
use std::path::Path;

fn config() -> Config {
    let seed = std::env::var("RIDESTUDY_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(2026);
    Config { rng_seed: RngSeed::Fixed(seed), failure_persistence: None, ..Config::default() }
}

/// Checks what parsing `text` gives: an error that locates itself, or a study whose grid can
/// be walked at its ends.
fn check(text: &str) {
    match from_text(Path::new("fuzz.toml"), text) {
        // several errors: each locates itself, in file order (an error not located last)
        Err(StudyError::Many(errors)) => {
            assert!(errors.len() >= 2, "a list of {} errors", errors.len());
            let lines: Vec<usize> = errors.iter().map(|e| located(e).unwrap_or(usize::MAX)).collect();
            assert!(lines.is_sorted(), "not in file order: {lines:?}");
        }
        Err(e) => {
            located(&e);
        }
        Ok(study) => {
            let grid = Grid::new(&study);
            let mut v = [f64::NAN; MAX_INPUTS];
            grid.fill(0, &mut v);
            grid.fill(grid.len() - 1, &mut v);
            let parts = Parts::new(study.points(), ridestudy::run::max_part_points(&study));
            assert!(parts.count() >= 1);
            let _ = study.model.resolve(&mut v);
        }
    }
}

/// Asserts that `e` is an error that says what is wrong (a TOML message, or a key's problem
/// and hint), and gives its line (`None`: not located).
fn located(e: &StudyError) -> Option<usize> {
    let line = match e {
        StudyError::Syntax { message, line, .. } => {
            assert!(!message.is_empty());
            *line
        }
        StudyError::Invalid { key, problem, hint, line, .. } => {
            assert!(!problem.is_empty() && !hint.is_empty(), "an empty message for `{key}`");
            *line
        }
        e => panic!("unexpected error kind: {e}"),
    };
    (line > 0).then_some(line)
}

/// Every key of every model, read from the models' specifications (so that a new input is
/// fuzzed without being listed here), and some wrong ones.
fn keys() -> Vec<&'static str> {
    let mut keys: Vec<&'static str> = ModelKind::ALL.iter().flat_map(|m| m.inputs().iter().map(|i| i.name)).collect();
    keys.sort_unstable();
    keys.dedup();
    keys.extend(["bogus", "", "a b", "é"]);
    keys
}

/// Layout expressions: valid, malformed, and hostile (deep nesting, repeated elements).
fn layout() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "k | c | b",
            "k | (c_s - b_s)",
            "k | (c_s - b_s) | (c_n - b_n)",
            "(k - k_s) | c",
            "c | b",
            "k | k",
            "k |",
            "((k)",
            "k | x_s",
            "",
        ])
        .prop_map(|l| format!("\"{l}\"")),
        (1usize..40).prop_map(|n| format!("\"{}k{} | c\"", "(".repeat(n), ")".repeat(n))),
        Just(format!("\"{}k\"", "(".repeat(100_000))),
        Just("[\"k | c\", \"k | (c_s - b_s)\"]".to_string()),
    ]
}

fn scalar() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e6..1e6f64).prop_map(|x| format!("{x:?}")),
        (0u32..1_000_000).prop_map(|x| x.to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e300".to_string()),
        Just("1e-300".to_string()),
        Just("-0.0".to_string()),
        Just("\"C\"".to_string()),
        Just("\"Z\"".to_string()),
        Just("\"inf\"".to_string()),
        Just("true".to_string()),
        Just("1979-05-27".to_string()),
        layout(),
    ]
}

fn axis() -> impl Strategy<Value = String> {
    prop_oneof![
        scalar(),
        prop::collection::vec(scalar(), 0..6).prop_map(|v| format!("[{}]", v.join(", "))),
        (
            scalar(),
            scalar(),
            prop_oneof![
                Just("0".to_string()),
                Just("1".to_string()),
                Just("7".to_string()),
                Just("1000000000000000".to_string()),
                Just("-3".to_string()),
                Just("2.5".to_string())
            ]
        )
            .prop_map(|(a, b, n)| format!("{{ linspace = [{a}, {b}, {n}] }}")),
        (scalar(), scalar(), prop_oneof![Just("3".to_string()), Just("9999999999".to_string())])
            .prop_map(|(a, b, n)| format!("{{ logspace = [{a}, {b}, {n}] }}")),
        Just("{ linspace = [1, 2] }".to_string()),
        Just("{ other = 1 }".to_string()),
        Just("{}".to_string()),
    ]
}

fn entries(values: impl Strategy<Value = String>) -> impl Strategy<Value = String> {
    prop::collection::vec((prop::sample::select(keys()), values), 0..8).prop_map(|kv| {
        kv.into_iter()
            .map(|(k, v)| {
                format!(
                    "{} = {v}\n",
                    if k.is_empty() || k.contains(' ') || !k.is_ascii() { format!("\"{k}\"") } else { k.to_string() }
                )
            })
            .collect()
    })
}

fn study_text() -> impl Strategy<Value = String> {
    let model = prop::sample::select(vec!["quarter_car", "pitch_plane", "half_car", "quarter car", ""]);
    let name = prop::sample::select(vec!["s", "a-b_1", "../x", "/etc", "UPPER", "", "x".repeat(80).leak() as &str]);
    let road = prop::option::of(entries(scalar()).prop_map(|e| format!("[road]\n{e}band = [0.5, 80.0]\n")));
    let output = prop::option::of(prop::sample::select(vec![
        "[output]\ncolumns = [\"rms_body_acc\", \"f_1\"]\n",
        "[output]\nplots = [\"heatmap\", \"nope\"]\n",
        "[output]\nfrf = true\nfrf_points = 100000000\n",
        "[output]\nsummary = [\"eta\"]\n[output.reference]\neta = [1.0]\n",
        "[output]\npeak_band = [100.0, 1.0]\n",
    ]));
    let zip = prop::option::of(prop::sample::select(vec![
        "[grid]\nzip = [[\"eta\", \"rho\"]]\n",
        "[grid]\nzip = [[\"nope\"]]\n",
        "[grid]\nzip = [[\"k\", \"k\"]]\n",
    ]));
    (name, model, entries(scalar()), entries(axis()), road, output, zip).prop_map(
        |(name, model, fixed, axes, road, output, zip)| {
            format!(
                "name = \"{name}\"\nmodel = \"{model}\"\n[fixed]\n{fixed}[axes]\n{axes}{}{}{}",
                road.unwrap_or_default(),
                output.unwrap_or_default(),
                zip.unwrap_or_default()
            )
        },
    )
}

/// Valid studies of each model with one key given a hostile value (fixed or swept).
fn mutated_valid_study() -> impl Strategy<Value = String> {
    let bases = vec![
        "name = \"q\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\nk = 70000.0\np_k = 8.0\nc_copt = 1.0\n[road]\nclass = \"B\"\nu = 20.0\n",
        "name = \"pp\"\nmodel = \"pitch_plane\"\n[fixed]\nl = 2.6\nchi = 0.5\nm_s = 1000.0\nk2 = 28000.0\nbeta = 0.09\neta = 0.95\nrho = 0.95\n",
        "name = \"hc\"\nmodel = \"half_car\"\n[fixed]\nm_s = 1000.0\nJ_y = 1620.0\na1 = 1.2\na2 = 1.5\nk1 = 31500.0\nk2 = 28000.0\nbeta = 0.09\nmn_ms = 0.1\np_k = 8.0\nx_seat = -0.3\n[road]\nclass = \"C\"\nu = 20.0\n",
    ];
    (prop::sample::select(bases), prop::sample::select(keys()), axis(), any::<bool>()).prop_map(
        |(base, key, value, swept)| {
            // replace the key's line if the base has it, then add it fixed or as an axis
            let mut text: String =
                base.lines().filter(|l| !l.starts_with(&format!("{key} ="))).map(|l| format!("{l}\n")).collect();
            let key = if key.is_empty() || key.contains(' ') || !key.is_ascii() {
                format!("\"{key}\"")
            } else {
                key.to_string()
            };
            if swept {
                text.push_str(&format!("[axes]\n{key} = {value}\n"));
            } else {
                text = text.replacen("[fixed]\n", &format!("[fixed]\n{key} = {value}\n"), 1);
            }
            text
        },
    )
}

/// Quarter cars with a layout (fixed or swept) and its elements k_s … b_n given hostile
/// values: the layout parser and the element checks see every shape of input.
fn layout_study() -> impl Strategy<Value = String> {
    let elements = prop::collection::vec(
        (prop::sample::select(vec!["k_s", "c_s", "b_s", "k_n", "c_n", "b_n", "c", "b"]), scalar()),
        0..5,
    );
    (layout(), any::<bool>(), elements).prop_map(|(layout, swept, elements)| {
        let base =
            "name = \"l\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\nk = 70000.0\np_k = 8.0\n";
        let mut text = base.to_string();
        for (k, v) in &elements {
            text.push_str(&format!("{k} = {v}\n"));
        }
        if swept {
            let list = if layout.starts_with('[') { layout } else { format!("[{layout}]") };
            text.push_str(&format!("[axes]\nlayout = {list}\n"));
        } else {
            text.push_str(&format!("layout = {layout}\n"));
        }
        text + "[road]\nclass = \"B\"\nu = 20.0\n"
    })
}

/// Sampled studies with hostile distributions (bounds reversed, equal, negative for a log,
/// not finite, of the wrong shape), `[sample]` and `[sensitivity]` values, on any key.
fn sampled_study() -> impl Strategy<Value = String> {
    let bound = prop_oneof![
        Just("0.0".to_string()),
        Just("-1.0".to_string()),
        Just("1e300".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("\"a\"".to_string()),
        (1.0f64..1e5).prop_map(|x| format!("{x:?}")),
    ];
    let distribution = (prop::sample::select(vec!["uniform", "log_uniform", "normal", ""]), bound.clone(), bound)
        .prop_map(|(kind, lo, hi)| format!("{{ {} = [{lo}, {hi}] }}", if kind.is_empty() { "\"\"" } else { kind }));
    let axes = prop::collection::vec((prop::sample::select(keys()), distribution), 0..5);
    let sample = prop::option::of((
        prop::sample::select(vec!["sobol", "lhs", "random", "sobel", ""]),
        prop::sample::select(vec![0i64, 1, 2, 3, 64, 100, 1 << 32, (1 << 32) + 1, -5, i64::MAX]),
        prop::sample::select(vec![0i64, 1, -1, i64::MAX]),
    ));
    let sensitivity = prop::option::of((
        prop::sample::select(vec!["\"f_u1\"", "\"dlc\"", "\"comfort\"", "\"nope\"", ""]),
        prop::sample::select(vec![0i64, 1, 1000, -3, 1 << 40]),
    ));
    let list = prop::option::of(prop::sample::select(vec!["mn_ms = [0.1, 0.2]\n", "u = [10.0, 20.0]\n"]));
    (axes, sample, sensitivity, list).prop_map(|(axes, sample, sensitivity, list)| {
        let mut text = "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\n[axes]\n".to_string();
        text.push_str(list.unwrap_or_default());
        for (k, d) in axes {
            let k = if k.is_empty() || k.contains(' ') || !k.is_ascii() { format!("\"{k}\"") } else { k.to_string() };
            text.push_str(&format!("{k} = {d}\n"));
        }
        if let Some((method, n, seed)) = sample {
            text.push_str(&format!("[sample]\nmethod = \"{method}\"\nn = {n}\nseed = {seed}\n"));
        }
        if let Some((output, bootstrap)) = sensitivity {
            text.push_str(&format!("[sensitivity]\noutputs = [{output}]\nbootstrap = {bootstrap}\n"));
        }
        text + "[road]\nclass = \"B\"\n"
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn sampled_studies_never_panic(text in sampled_study()) {
        check(&text);
    }

    #[test]
    fn layout_studies_never_panic(text in layout_study()) {
        check(&text);
    }

    #[test]
    fn mutated_valid_studies_never_panic(text in mutated_valid_study()) {
        check(&text);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn arbitrary_studies_never_panic(text in study_text()) {
        check(&text);
    }
}

/// Regression: an axis of 10¹⁵ values is refused before anything is allocated, and a grid of
/// more than 2⁶⁴ points is an error, not an overflow.
#[test]
fn huge_axes_are_refused_without_allocating() {
    let base = "name = \"h\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1.0\nm_n = 0.1\np = 8.0\nc = 0.5\n[axes]\n";
    let err = from_text(Path::new("h.toml"), &format!("{base}k = {{ linspace = [1.0, 2.0, 1000000000000000] }}\n"))
        .unwrap_err();
    assert!(err.to_string().contains("axes.k"), "{err}");
    let text = format!(
        "{base}k = {{ linspace = [1.0, 2.0, 1000000000] }}\nb = {{ linspace = [0.0, 1.0, 1000000000] }}\nm_s = {{ linspace = [1.0, 2.0, 100000] }}\n"
    );
    let err = from_text(Path::new("h.toml"), &text.replace("m_s = 1.0\n", "")).unwrap_err();
    assert!(err.to_string().contains("2^64"), "{err}");
}
