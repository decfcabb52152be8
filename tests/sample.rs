//! Sampled studies end to end: the sample group's values (stratified, seeded, the same for
//! every value of the other axes), the Saltelli rows, determinism over threads and shards
//! (the indices too, through `analyze`), the indices of a ride study as n doubles, and every
//! check-time refusal at its line.

mod common;

use common::{assert_tables_identical, floats, read_table, ridestudy, write_study};
use polars::prelude::*;
use std::path::Path;

const CAR: &str = "name = \"qs\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 400.0\n";
const ROAD: &str = "[road]\nclass = \"C\"\nu = 20.0\n";

fn run(dir: &Path, name: &str, text: &str, extra: &[&str]) -> DataFrame {
    let path = write_study(dir, &format!("{name}.toml"), text);
    let out = ridestudy(dir).arg("run").arg(&path).args(["--out", "out", "--force"]).args(extra).output().unwrap();
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    read_table(&dir.join("out").join(name).join("results"))
}

fn texts(df: &DataFrame, name: &str) -> Vec<String> {
    df.column(name).unwrap().str().unwrap().iter().map(|s| s.unwrap_or("").to_string()).collect()
}

fn indices(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap()).finish().unwrap()
}

/// How many of n equal strata of [lo, hi] (in log when `log`) hold each value.
fn strata(values: &[f64], lo: f64, hi: f64, log: bool) -> Vec<usize> {
    let n = values.len();
    let mut counts = vec![0; n];
    for &v in values {
        let t = if log { (v / lo).ln() / (hi / lo).ln() } else { (v - lo) / (hi - lo) };
        assert!((0.0..1.0).contains(&t), "{v} outside [{lo}, {hi}]");
        counts[((t * n as f64) as usize).min(n - 1)] += 1;
    }
    counts
}

/// Latin hypercube and Sobol' samples put exactly one value in each of the n strata of
/// every input, in linear space for `uniform` and in log space for `log_uniform`; random
/// ones do not; the same seed gives the same values bit for bit and another seed others.
#[test]
fn samples_are_stratified_and_seeded() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let study = |method: &str, n: u64, seed: u64| {
        format!(
            "{CAR}mn_ms = 0.1\n[axes]\nk = {{ uniform = [15000.0, 40000.0] }}\nc = {{ log_uniform = [300.0, 6000.0] }}\np_k = {{ uniform = [6.0, 12.0] }}\n[sample]\nmethod = \"{method}\"\nn = {n}\nseed = {seed}\n[output]\ncolumns = [\"f_u1\"]\n"
        )
    };
    for (method, n) in [("lhs", 100), ("sobol", 128)] {
        let df = run(dir, "qs", &study(method, n, 4), &[]);
        assert_eq!(df.height() as u64, n);
        assert_eq!(floats(&df, "sample"), (0..n).map(|i| i as f64).collect::<Vec<_>>());
        for (input, lo, hi, log) in
            [("k", 15000.0, 40000.0, false), ("c", 300.0, 6000.0, true), ("p_k", 6.0, 12.0, false)]
        {
            let counts = strata(&floats(&df, input), lo, hi, log);
            assert!(counts.iter().all(|&c| c == 1), "{method} {input}: {counts:?}");
        }
    }
    let random = run(dir, "qs", &study("random", 128, 4), &[]);
    let counts = strata(&floats(&random, "k"), 15000.0, 40000.0, false);
    assert!(counts.iter().any(|&c| c != 1), "random points are not stratified: {counts:?}");
    let again = run(dir, "qs", &study("sobol", 128, 4), &[]);
    let first = run(dir, "qs", &study("sobol", 128, 4), &[]);
    assert_tables_identical(&first, &again);
    let other = run(dir, "qs", &study("sobol", 128, 5), &[]);
    assert_ne!(floats(&first, "k"), floats(&other, "k"));
}

/// A Saltelli study: per sample the rows A, B and AB_j, the AB_j row equal to A but for
/// input j, which it takes from B; the same samples for every value of the other axis.
#[test]
fn the_saltelli_design_and_common_samples() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = format!(
        "{CAR}[axes]\nmn_ms = [0.1, 0.15]\nk = {{ uniform = [15000.0, 40000.0] }}\nc = {{ log_uniform = [500.0, 4000.0] }}\np_k = {{ uniform = [6.0, 12.0] }}\n[sample]\nn = 8\n[sensitivity]\noutputs = [\"dlc\"]\nbootstrap = 20\n{ROAD}"
    );
    let df = run(dir, "qs", &text, &[]);
    assert_eq!(df.height(), 2 * 8 * 5);
    let (blocks, sample) = (texts(&df, "block"), floats(&df, "sample"));
    let inputs = ["k", "c", "p_k"];
    let values: Vec<Vec<f64>> = inputs.iter().map(|n| floats(&df, n)).collect();
    for s in 0..16 {
        let at = |b: usize| s * 5 + b;
        assert_eq!(blocks[at(0)..at(5)], ["A", "B", "k", "c", "p_k"].map(String::from));
        assert!((at(0)..at(5)).all(|r| sample[r] == (s % 8) as f64));
        for (j, v) in values.iter().enumerate() {
            for b in 0..3 {
                let want = if b == j { v[at(1)] } else { v[at(0)] };
                assert_eq!(v[at(2 + b)].to_bits(), want.to_bits(), "sample {s}, AB_{}, {}", inputs[b], inputs[j]);
            }
            assert_ne!(v[at(0)], v[at(1)]);
            // common random numbers: the second value of m_n/m_s meets the same designs
            if s < 8 {
                assert_eq!(v[at(0)].to_bits(), v[at(0) + 40].to_bits());
            }
        }
    }
    let table = indices(&dir.join("out/qs/sensitivity/indices.parquet"));
    assert_eq!(table.height(), 2 * 3);
    assert_eq!(floats(&table, "mn_ms"), [0.1, 0.1, 0.1, 0.15, 0.15, 0.15]);
}

/// An output that one sampled input does not enter has a total index of exactly 0 for it,
/// and one that depends on one input alone a first-order index of 1: c_opt (10.43) of k and
/// c, with a list axis after the sample group (so that the group's rows are strided).
#[test]
fn indices_of_a_known_dependence_through_the_engine() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let text = format!(
        "{CAR}p_k = 8.0\n[axes]\nk = {{ uniform = [15000.0, 40000.0] }}\nc = {{ log_uniform = [500.0, 4000.0] }}\nmn_ms = [0.1, 0.15]\n[sample]\nn = 512\nseed = 2\n[sensitivity]\noutputs = [\"c_opt\"]\nbootstrap = 200\n"
    );
    let df = run(dir, "qs", &text, &[]);
    assert_eq!(df.height(), 512 * 4 * 2);
    // the sample group comes first: its row advances every second point
    let (blocks, sample, mn) = (texts(&df, "block"), floats(&df, "sample"), floats(&df, "mn_ms"));
    for p in 0..16 {
        assert_eq!(mn[p], [0.1, 0.15][p % 2]);
        assert_eq!(blocks[p], ["A", "B", "k", "c"][(p / 2) % 4], "point {p}");
        assert_eq!(sample[p], (p / 8) as f64);
    }
    let t = indices(&dir.join("out/qs/sensitivity/indices.parquet"));
    let (inputs, mn, s1, st) = (texts(&t, "input"), floats(&t, "mn_ms"), floats(&t, "S1"), floats(&t, "ST"));
    assert_eq!(inputs, ["k", "c", "k", "c"]);
    assert_eq!(mn, [0.1, 0.1, 0.15, 0.15]);
    let (conf1, conft) = (floats(&t, "S1_conf"), floats(&t, "ST_conf"));
    for g in 0..2 {
        let (k, c) = (2 * g, 2 * g + 1);
        // exact: the AB_c rows repeat the A rows' c_opt
        assert_eq!(st[c], 0.0, "c does not enter c_opt");
        assert!(s1[c].abs() < 1e-12, "{}", s1[c]);
        // estimates: within their half-widths of 1, which are small
        assert!((s1[k] - 1.0).abs() < 3.0 * conf1[k] && conf1[k] < 0.2, "S1_k = {} ± {}", s1[k], conf1[k]);
        assert!((st[k] - 1.0).abs() < 3.0 * conft[k] && conft[k] < 0.2, "ST_k = {} ± {}", st[k], conft[k]);
    }
}

/// The rows and the indices are the same whatever the thread count, and from two shards
/// completed by `analyze`.
#[test]
fn samples_and_indices_are_the_same_on_any_thread_count_or_shard() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // rms_error asks for parts of 4096 rows: 12 288 rows are three parts
    let text = format!(
        "{CAR}[axes]\nmn_ms = [0.1, 0.15]\nk = {{ uniform = [15000.0, 40000.0] }}\nc = {{ log_uniform = [500.0, 4000.0] }}\nb = {{ uniform = [0.0, 40.0] }}\np_k = {{ uniform = [6.0, 12.0] }}\n[sample]\nn = 1024\nseed = 3\n[sensitivity]\noutputs = [\"rms_body_acc_wk\", \"dlc\"]\nbootstrap = 200\n{ROAD}[output]\ncolumns = [\"rms_error\"]\n"
    );
    let one = run(dir, "qs", &text, &["--threads", "1"]);
    assert_eq!(one.height(), 2 * 1024 * 6);
    let one_indices = indices(&dir.join("out/qs/sensitivity/indices.parquet"));
    let two = run(dir, "qs", &text, &["--threads", "2"]);
    assert_tables_identical(&one, &two);
    assert!(one_indices.equals_missing(&indices(&dir.join("out/qs/sensitivity/indices.parquet"))));
    let path = write_study(dir, "qs.toml", &text);
    for shard in ["0/2", "1/2"] {
        let out = ridestudy(dir).arg("run").arg(&path).args(["--out", "sharded", "--shard", shard]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    assert_tables_identical(&one, &read_table(&dir.join("sharded/qs/results")));
    let out = ridestudy(dir).args(["analyze", "sharded/qs"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("rms_body_acc_wk"));
    assert!(one_indices.equals_missing(&indices(&dir.join("sharded/qs/sensitivity/indices.parquet"))));
    assert!(dir.join("sharded/qs/plots/sensitivity-mn_ms-0.1.png").exists());
}

/// The indices of a ride study settle as n doubles: each moves by less than the
/// half-widths say, which narrow; and the orders of the inputs by ST agree where the
/// gaps exceed the half-widths.
#[test]
fn ride_indices_are_stable_as_n_doubles() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let study = |n: u64| {
        format!(
            "{CAR}mn_ms = 0.12\np_k = 8.0\n[axes]\nk = {{ uniform = [15000.0, 40000.0] }}\nc = {{ log_uniform = [500.0, 4000.0] }}\nb = {{ uniform = [0.0, 40.0] }}\n[sample]\nn = {n}\nseed = 9\n[sensitivity]\noutputs = [\"rms_body_acc_wk\", \"dlc\", \"rms_travel\"]\nbootstrap = 300\n{ROAD}"
        )
    };
    let mut tables = Vec::new();
    for n in [2048, 4096] {
        run(dir, "qs", &study(n), &[]);
        tables.push(indices(&dir.join("out/qs/sensitivity/indices.parquet")));
    }
    let (small, large) = (&tables[0], &tables[1]);
    for (name, conf) in [("S1", "S1_conf"), ("ST", "ST_conf")] {
        let (a, b) = (floats(small, name), floats(large, name));
        let (ha, hb) = (floats(small, conf), floats(large, conf));
        for i in 0..a.len() {
            assert!((a[i] - b[i]).abs() < 2.0 * ha[i].max(hb[i]), "{name} row {i}: {} then {}", a[i], b[i]);
            assert!(hb[i] < ha[i], "{conf} row {i}: {} then {}", ha[i], hb[i]);
        }
    }
    // travel is the damper's: c has the largest total index there, at both n
    for t in [small, large] {
        let (outputs, inputs, st) = (texts(t, "output"), texts(t, "input"), floats(t, "ST"));
        let travel: Vec<usize> = (0..t.height()).filter(|&i| outputs[i] == "rms_travel").collect();
        let top = travel.iter().copied().max_by(|&i, &j| st[i].total_cmp(&st[j])).unwrap();
        assert_eq!(inputs[top], "c", "{t}");
    }
}

/// Every refusal of a sampled study, at its line, with the key and what to do.
#[test]
fn sampled_studies_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let base = format!("{CAR}mn_ms = 0.1\np_k = 8.0\n");
    let sample = "[sample]\nmethod = \"sobol\"\nn = 64\n";
    let cases = [
        (format!("{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n"), "axes.k", "needs [sample]"),
        (format!("{base}[axes]\nk = [2e4, 4e4]\nc = 1000.0\n{sample}"), "sample", "no axis is a distribution"),
        (
            format!("{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n[sample]\nn = 100\n"),
            "sample.n",
            "use n = 64 or 128",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n[sample]\nmethod = \"lhs\"\nn = 100\n[sensitivity]\noutputs = [\"f_u1\"]\n"
            ),
            "sample.method",
            "from a Sobol' sample",
        ),
        (
            format!("{base}[axes]\nk = [2e4, 4e4]\nc = 1000.0\n[sensitivity]\noutputs = [\"f_u1\"]\n"),
            "sensitivity",
            "has no [sample]",
        ),
        (format!("{base}[axes]\nk = {{ uniform = [4e4, 2e4] }}\nc = 1000.0\n{sample}"), "axes.k", "lo is not below hi"),
        (format!("{base}[axes]\nk = 2e4\nc = {{ log_uniform = [0.0, 2000.0] }}\n{sample}"), "axes.c", "needs lo > 0"),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n{sample}[sensitivity]\noutputs = [\"f_u\"]\n"
            ),
            "sensitivity.outputs",
            "did you mean `f_u1`?",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n{sample}[sensitivity]\noutputs = [\"dlc\"]\n"
            ),
            "sensitivity.outputs",
            "has no road",
        ),
        (
            format!("{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n[sample]\nmethod = \"sobel\"\nn = 64\n"),
            "sample.method",
            "did you mean `sobol`?",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = [1000.0, 2000.0]\nb = {{ uniform = [0.0, 9.0] }}\n[grid]\nzip = [[\"c\", \"b\"]]\n{sample}"
            ),
            "grid.zip",
            "is a distribution axis",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n{sample}[output]\nplots = [\"heatmap\"]\n"
            ),
            "output.plots",
            "it needs a grid",
        ),
        (
            format!(
                "{base}k = 2e4\nc = 1000.0\n[axes]\nw = {{ uniform = [1.5, 2.5] }}\n{sample}[road]\nB = 1e-6\nu = 20.0\n"
            ),
            "axes.w",
            "cannot be sampled",
        ),
        (
            format!(
                "{base}k = 2e4\nc = 1000.0\n[axes]\nclass = {{ uniform = [1.0, 2.0] }}\n{sample}[road]\nu = 20.0\n"
            ),
            "axes.class",
            "not a continuous input",
        ),
        (format!("{base}[axes]\nk = {{ uniform = [-2e4, 4e4] }}\nc = 1000.0\n{sample}"), "axes.k", "invalid"),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\n{sample}[optimize]\nvary = {{ c = [300.0, 5000.0] }}\nminimize = \"f_u1\"\n"
            ),
            "sample",
            "both sample designs and optimise",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n{sample}[output]\nplots = [\"sensitivity\"]\n"
            ),
            "output.plots",
            "has no [sensitivity]",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n{sample}[output]\nplots = [{{ scatter = [\"f_u\"] }}]\n"
            ),
            "output.plots",
            "did you mean `f_u1`?",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n[sample]\nmethod = \"lhs\"\nn = 4294967296\n"
            ),
            "sample.n",
            "1 to 4294967295",
        ),
        (
            format!(
                "{base}k = 2e4\nc = 1000.0\n[axes]\nB = {{ log_uniform = [1e-6, 1e-5] }}\n{sample}[sensitivity]\noutputs = [\"dlc\"]\n[road]\nu = 20.0\n"
            ),
            "axes.B",
            "share the label",
        ),
        (
            format!(
                "{base}k = 2e4\nlayout = \"k | (c_s - b_s)\"\nb_s = 5.0\n[axes]\nc_s = {{ uniform = [500.0, 3000.0] }}\n{sample}[sensitivity]\noutputs = [\"f_u1\"]\n"
            ),
            "sensitivity.outputs",
            "exists only for the layout",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n[sample]\nn = 4\n[sensitivity]\noutputs = [\"f_u1\"]\n"
            ),
            "sensitivity",
            "too few",
        ),
        (
            format!(
                "{base}[axes]\nk = {{ uniform = [2e4, 4e4] }}\nc = 1000.0\n{sample}[sensitivity]\noutputs = [\"f_u1\"]\nbootstrap = 1\n"
            ),
            "sensitivity.bootstrap",
            "a spread needs two",
        ),
        (
            format!("{base}[axes]\nk = [2e4, 4e4]\nc = 1000.0\n[output]\nplots = [\"scatter\"]\n"),
            "output.plots",
            "samples nothing",
        ),
    ];
    for (text, key, why) in cases {
        let path = write_study(dir, "s.toml", &text);
        let out = ridestudy(dir).arg("check").arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "accepted:\n{text}");
        assert!(err.contains(&format!("`{key}`")) && err.contains(why), "{err}\n{text}");
        assert!(err.contains("s.toml:") && err.contains("hint:"), "{err}");
    }
}
