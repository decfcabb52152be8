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

// ---------------------------------------------------------------------------------------
// The study-file keys: the validator's, `ridestudy keys` and the manual's.

use ridestudy::study::keys::{self, TABLES, Table};
use ridestudy::study::raw;
use serde::de::{self, Deserializer, Visitor};
use std::cell::Cell;

/// A deserializer that records the field names serde's derive passes to `deserialize_struct`
/// (the keys a `deny_unknown_fields` struct accepts) and reads nothing.
struct Fields<'a>(&'a Cell<&'static [&'static str]>);

impl<'de> Deserializer<'de> for Fields<'_> {
    type Error = de::value::Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("only a struct's fields are read"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.set(fields);
        Err(de::Error::custom("fields recorded"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
        unit_struct newtype_struct seq tuple tuple_struct map enum identifier ignored_any
    }
}

/// The keys the validator's serde stage accepts in `T`'s table.
fn accepted<T: for<'de> serde::Deserialize<'de>>() -> Vec<&'static str> {
    let cell = Cell::new(&[][..]);
    let _ = T::deserialize(Fields(&cell));
    assert!(!cell.get().is_empty(), "no fields recorded");
    cell.get().to_vec()
}

fn table(name: &str) -> &'static Table {
    keys::table(name).unwrap_or_else(|| panic!("no table {name} in study::keys::TABLES"))
}

#[test]
fn the_key_table_holds_every_key_the_validator_accepts() {
    let cases: [(&str, Vec<&str>); 11] = [
        ("top level", accepted::<raw::RawStudy>()),
        ("[grid]", accepted::<raw::RawGrid>()),
        ("[road]", accepted::<raw::RawRoad>()),
        ("[output]", accepted::<raw::RawOutput>()),
        ("[output] pareto", accepted::<raw::RawParetoColumn>()),
        ("[optimize]", accepted::<raw::RawOptimize>()),
        ("[optimize] pareto", accepted::<raw::RawPareto>()),
        ("[sample]", accepted::<raw::RawSample>()),
        ("[sensitivity]", accepted::<raw::RawSensitivity>()),
        ("[time]", accepted::<raw::RawTime>()),
        ("[dampers]", accepted::<raw::RawCurve>()),
    ];
    for (name, mut serde_keys) in cases {
        let mut listed = keys::key_names(table(name).keys);
        serde_keys.sort_unstable();
        listed.sort_unstable();
        assert_eq!(listed, serde_keys, "{name}: study::keys against the validator's");
    }
    // the tables read by hand take their keys from the same list: a key it lists is accepted
    let base =
        "name = \"k\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\nk = 7e4\np_k = 8.0\nc_copt = 1.0\n";
    let heatmap = keys::key_names(table("heatmap table").keys).join(" = \"x\", ");
    let text = format!("{base}[axes]\nb = [0.0, 20.0]\nc = [1e3, 2e3]\n[output]\nplots = [{{ {heatmap} = \"x\" }}]\n");
    let err = ridestudy::study::from_text(std::path::Path::new("k.toml"), &text).unwrap_err().to_string();
    assert!(!err.contains("unknown key"), "{err}");
}

#[test]
fn keys_lists_every_table_and_key_with_type_default_and_unit() {
    let text = run(&["keys"]);
    for t in TABLES {
        let start = text
            .lines()
            .position(|l| l.starts_with(t.name) && l[t.name.len()..].starts_with(':'))
            .unwrap_or_else(|| panic!("no table `{}` in ridestudy keys:\n{text}", t.name));
        let body: Vec<&str> = text.lines().skip(start + 1).take_while(|l| l.starts_with("  ")).collect();
        assert_eq!(body.len(), t.keys.len(), "{}: {body:?}", t.name);
        for k in t.keys {
            let line = body
                .iter()
                .find(|l| l.split_whitespace().next() == Some(k.key))
                .unwrap_or_else(|| panic!("{}: no key {}", t.name, k.key));
            for part in [k.kind, k.default, k.unit, k.doc, k.example] {
                assert!(line.contains(part), "{} {}: `{part}` not in {line}", t.name, k.key);
            }
        }
    }
}

/// The section of the manual whose heading names `name` (in backquotes), to the next heading
/// of the same or a higher level.
fn section<'a>(manual: &'a str, name: &str) -> &'a str {
    let quoted = format!("`{name}`");
    let lines: Vec<&str> = manual.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with('#') && l.contains(&quoted))
        .unwrap_or_else(|| panic!("docs/manual.md has no heading with {quoted}"));
    let level = lines[start].chars().take_while(|c| *c == '#').count();
    let end = lines[start + 1..]
        .iter()
        .position(|l| l.starts_with('#') && l.chars().take_while(|c| *c == '#').count() <= level)
        .map_or(lines.len(), |e| start + 1 + e);
    let from = manual.find(lines[start]).unwrap();
    let to = if end < lines.len() { manual[from..].find(lines[end]).unwrap() + from } else { manual.len() };
    &manual[from..to]
}

fn manual() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/manual.md")).unwrap()
}

#[test]
fn the_manual_documents_every_key_the_validator_accepts() {
    let manual = manual();
    let mut missing = Vec::new();
    for t in TABLES {
        let text = section(&manual, t.name);
        for k in t.keys {
            // the key's row: `key` first, then its type, default, unit and example
            let row = text.lines().find(|l| l.starts_with(&format!("| `{}` |", k.key))).map(|l| l.replace("\\|", "|"));
            let Some(row) = row else {
                missing.push(format!("{} {}: no row `| `{}` |`", t.name, k.key, k.key));
                continue;
            };
            for part in [k.kind, k.default, k.unit, k.example] {
                if !row.contains(part) {
                    missing.push(format!("{} {}: `{part}` not in its row", t.name, k.key));
                }
            }
        }
        if !text.contains("```toml") {
            missing.push(format!("{}: no example", t.name));
        }
    }
    assert!(missing.is_empty(), "docs/manual.md's study-file reference lacks:\n{}", missing.join("\n"));
}

#[test]
fn the_manual_names_every_plot_and_the_defaults_are_the_validators() {
    let manual = manual();
    let plots = section(&manual, "plots");
    for p in ridestudy::study::PlotKind::ALL {
        assert!(plots.contains(&format!("| `{}` |", p.name())), "the plots section lacks a row for {}", p.name());
    }
    let default = |t: &str, k: &str| table(t).keys.iter().find(|x| x.key == k).unwrap().default;
    let number = |t: &str, k: &str| default(t, k).parse::<f64>().unwrap();
    use ridestudy::study::{optimize, sample};
    assert_eq!(number("[optimize]", "starts"), optimize::DEFAULT_STARTS as f64);
    assert_eq!(number("[optimize]", "max_evaluations"), optimize::DEFAULT_MAX_EVALUATIONS as f64);
    assert_eq!(number("[sensitivity]", "bootstrap"), sample::DEFAULT_BOOTSTRAP as f64);
    assert_eq!(number("[road]", "rtol"), ridestudy::road::DEFAULT_RTOL);
    assert_eq!(number("[time]", "rtol"), ridestudy::models::time::config::DEFAULT_RTOL);
    assert_eq!(number("[output] history", "dt"), ridestudy::models::time::config::DEFAULT_HISTORY_DT);
}

// ---------------------------------------------------------------------------------------
// Units readable from every reader: the footer's `ridestudy.units`.

/// The footer's key-value metadata of a Parquet file.
fn footer_keys(path: &std::path::Path) -> std::collections::BTreeMap<String, String> {
    let mut file = std::fs::File::open(path).unwrap();
    let meta = polars_parquet::read::read_metadata(&mut file).unwrap();
    meta.key_value_metadata()
        .iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect()
}

#[test]
fn every_parquet_file_carries_its_columns_units_in_its_footer() {
    let dir = tempfile::tempdir().unwrap();
    let study = "name = \"units\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nm_n = 100.0\nk = 7e4\np = 5.6e5\n\
                 [axes]\nc_copt = [0.5, 1.0]\n[road]\nB = 1e-6\nu = 20.0\n[output]\nfrf = true\nfrf_points = 20\n";
    common::write_study(dir.path(), "units.toml", study);
    let out = common::ridestudy(dir.path()).args(["run", "units.toml", "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for (table, expect) in
        [("results", [("rms_body_acc", "m/s^2"), ("c", "N s/m")]), ("frf", [("f", "Hz"), ("point", "")])]
    {
        let folder = dir.path().join("outputs/units").join(table);
        let part = std::fs::read_dir(&folder).unwrap().flatten().map(|e| e.path()).next().unwrap();
        let keys = footer_keys(&part);
        let units: std::collections::BTreeMap<String, String> = serde_json::from_str(
            keys.get("ridestudy.units")
                .unwrap_or_else(|| panic!("{table}: no ridestudy.units among {:?}", keys.keys())),
        )
        .unwrap();
        let df = common::read_table(&folder);
        let columns: Vec<String> = df.get_column_names().iter().map(|c| c.to_string()).collect();
        assert_eq!(
            units.keys().cloned().collect::<std::collections::BTreeSet<_>>(),
            columns.iter().cloned().collect(),
            "{table}"
        );
        for (column, unit) in expect {
            assert_eq!(units[column], unit, "{table}: {column}");
        }
        // the keys the manifest checks read are kept
        assert_eq!(keys["ridestudy.part"], "0", "{table}");
        assert!(keys.contains_key("ridestudy.study_hash") && keys.contains_key("ridestudy.study"), "{table}");
    }
}

// ---------------------------------------------------------------------------------------
// The README's quick start.

#[test]
fn the_quick_start_says_what_the_first_build_costs_and_that_nothing_else_is_needed() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let start = &readme[..readme.find("\n## ").expect("a first section")];
    // its first two commands, the ones tests/studies.rs and CI run
    let block = start.split("```sh\n").nth(1).and_then(|b| b.split("```").next()).expect("a shell block");
    assert_eq!(block.lines().collect::<Vec<_>>(), ["cargo run --release -- run studies/", "cargo test --release"]);
    assert!(start.contains("Nothing else is needed"), "the quick start does not say that nothing else is needed");
    assert!(start.contains("Rust toolchain"), "the quick start does not say what is needed");
    assert!(
        start.contains("What the first build costs") && start.contains(" min "),
        "no measured cost of the first build"
    );
}

/// The quarter car's section of the output columns names each of its columns in backquotes,
/// or a family of them as `prefix<element>` on a line that names the element.
#[test]
fn the_manual_documents_every_column_of_the_quarter_car() {
    let manual = manual();
    let outputs = &manual[manual.find("## 4. Output columns").unwrap()..manual.find("## 5. Commands").unwrap()];
    let text = section(outputs, "quarter_car");
    let covered = |name: &str| {
        text.contains(&format!("`{name}`"))
            || text.lines().any(|l| {
                l.match_indices("<element>`").any(|(at, _)| {
                    let prefix = &l[l[..at].rfind('`').unwrap() + 1..at];
                    name.strip_prefix(prefix).is_some_and(|element| l.contains(&format!("`{element}`")))
                })
            })
    };
    let missing: Vec<&str> =
        ridestudy::models::ModelKind::QuarterCar.outputs().iter().map(|c| c.name).filter(|n| !covered(n)).collect();
    assert!(missing.is_empty(), "docs/manual.md's quarter_car columns lack: {missing:?}");
}
