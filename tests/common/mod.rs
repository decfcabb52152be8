//! Helpers shared by the end-to-end tests: write a study, drive the binary, read a results
//! folder back and compare tables exactly.
#![allow(dead_code)]

use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The ridestudy binary built for these tests.
pub fn bin() -> PathBuf {
    assert_cmd::cargo::cargo_bin("ridestudy")
}

/// A command running the binary in `dir`.
pub fn ridestudy(dir: &Path) -> Command {
    let mut c = Command::new(bin());
    c.current_dir(dir).env_remove("SLURM_ARRAY_TASK_ID").env_remove("SLURM_ARRAY_TASK_COUNT");
    c
}

/// Writes a study file and returns its path.
pub fn write_study(dir: &Path, file: &str, text: &str) -> PathBuf {
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path
}

/// Reads every part of a table folder, sorted by point.
pub fn read_table(folder: &Path) -> DataFrame {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    let mut frames = files.iter().map(|f| ParquetReader::new(std::fs::File::open(f).unwrap()).finish().unwrap());
    let mut df = frames.next().expect("at least one part");
    for other in frames {
        df.vstack_mut(&other).unwrap();
    }
    df.sort(["point"], SortMultipleOptions::default()).unwrap()
}

/// Asserts two tables are equal cell by cell, floats bit for bit (NaN included).
pub fn assert_tables_identical(a: &DataFrame, b: &DataFrame) {
    assert_eq!(a.shape(), b.shape(), "shapes differ");
    assert_eq!(a.get_column_names(), b.get_column_names(), "columns differ");
    for (ca, cb) in a.columns().iter().zip(b.columns()) {
        match ca.dtype() {
            DataType::Float64 => {
                let (x, y) = (ca.f64().unwrap(), cb.f64().unwrap());
                for (i, (u, v)) in x.iter().zip(y.iter()).enumerate() {
                    assert_eq!(
                        u.map(f64::to_bits),
                        v.map(f64::to_bits),
                        "column {} row {i}: {u:?} vs {v:?}",
                        ca.name()
                    );
                }
            }
            _ => assert!(
                ca.as_materialized_series().equals_missing(cb.as_materialized_series()),
                "column {} differs",
                ca.name()
            ),
        }
    }
}

/// A numeric column as a vector of floats.
pub fn floats(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name).unwrap().cast(&DataType::Float64).unwrap().f64().unwrap().into_no_null_iter().collect()
}

/// 90 000 points in 44 parts with a `pareto` column: a pareto pass of a few tenths of a
/// second (the steps' fault tests).
pub const PARETO: &str = r#"
name = "front"
model = "quarter_car"
[fixed]
m_s = 1000.0
k = 70000.0
[axes]
mn_ms = { linspace = [0.05, 0.2, 10] }
p_k = { linspace = [4.0, 12.0, 10] }
c_copt = { linspace = [0.2, 3.0, 30] }
b = { linspace = [0.0, 100.0, 30] }
[road]
B = 1e-6
u = 25.0
band = [0.5, 50.0]
[output]
columns = ["rms_body_acc_wk", "dlc", "rms_travel"]
pareto = { columns = ["rms_body_acc_wk", "dlc"], by = ["mn_ms"] }
"#;

/// A Sobol' study: 512 samples of three inputs, 2560 rows (the steps' fault tests).
pub const SOBOL: &str = r#"
name = "sob"
model = "quarter_car"
[fixed]
m_s = 400.0
p_k = 8.0
mn_ms = 0.1
[axes]
k = { uniform = [15000.0, 45000.0] }
c = { log_uniform = [500.0, 5000.0] }
b = { uniform = [0.0, 60.0] }
[sample]
method = "sobol"
n = 512
seed = 1
[sensitivity]
outputs = ["rms_body_acc_wk"]
bootstrap = 50
[road]
class = "C"
u = 20.0
band = [0.5, 80.0]
[output]
columns = ["rms_body_acc_wk", "dlc", "rms_travel"]
"#;
