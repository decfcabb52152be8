//! The tables of a report that are read from the Parquet files: the Pareto front (the rows
//! the `pareto` step flagged, or an optimisation's trade-off curve) and the Sobol' indices of
//! `sensitivity/indices.parquet`. Each reads only the columns it shows, one part at a time,
//! and keeps at most [`MAX_ROWS`] rows.

use crate::run::{SummaryTable, format_number};
use crate::sink::{Manifest, OutputDir, SinkError, read_error};
use crate::study::Study;
use polars::prelude::*;
use std::fs::File;
use std::path::Path;

/// Rows a table of the page shows at most.
pub const MAX_ROWS: usize = 500;

/// A table of the page with what it is.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Rows {
    /// What the rows are, one sentence.
    pub what: String,
    /// The rows shown.
    pub table: SummaryTable,
    /// Rows there are in all (more than shown when over [`MAX_ROWS`]).
    pub total: u64,
}

/// The Pareto front of a study, if it has one: the rows its `[output] pareto` step flagged
/// (the non-dominated rows of each group, ordered by group and first column), or the rows of
/// its `[optimize] pareto` curve, in point order.
pub fn front(study: &Study, dir: &OutputDir, manifest: &Manifest) -> Result<Option<Rows>, SinkError> {
    let axes = study.axes.iter().map(|a| a.name);
    if let Some(p) = &study.output.pareto {
        let [a, b] = p.columns.map(|c| study.model.outputs()[c].name);
        let by: Vec<&str> = p.by.iter().map(|&i| study.model.inputs()[i].name).collect();
        let mut wanted: Vec<&str> = vec!["point"];
        wanted.extend(by.iter().copied().chain(axes).chain([a, b, "status"]));
        let (mut table, total) = read(study, dir, manifest, &wanted, Some("pareto"))?;
        // by group, then along the front
        let key: Vec<usize> = by.iter().chain([&a]).filter_map(|n| table.headers.iter().position(|h| h == n)).collect();
        table.rows.sort_by(|x, y| {
            key.iter()
                .map(|&k| number(&x[k]).total_cmp(&number(&y[k])).then_with(|| x[k].cmp(&y[k])))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let groups = if by.is_empty() { String::new() } else { format!(" of each {}", by.join(", ")) };
        let what = format!(
            "The rows no other row{groups} beats in both {a} and {b} (both minimised), the `pareto` column of `[output] pareto`."
        );
        return Ok(Some(Rows { what, table, total }));
    }
    let Some(opt) = &study.optimize else { return Ok(None) };
    let Some(curve) = &opt.pareto else { return Ok(None) };
    let mut wanted: Vec<&str> = vec!["point"];
    wanted.extend(axes);
    wanted.extend(opt.vary.iter().map(|v| v.name));
    wanted.extend([opt.objective_name, curve.name, "pareto_index", "pareto_epsilon", "status"]);
    let (table, total) = read(study, dir, manifest, &wanted, None)?;
    let sense = if opt.maximize { "greatest" } else { "least" };
    let what = format!(
        "The trade-off curve of `[optimize] pareto`: {} points per point of the axes, each the {sense} {} with {} bounded by its epsilon.",
        curve.points, opt.objective_name, curve.name
    );
    Ok(Some(Rows { what, table, total }))
}

/// A cell as a number for sorting (text after every number).
fn number(cell: &str) -> f64 {
    cell.parse().unwrap_or(f64::INFINITY)
}

/// The `wanted` columns the table has (each once), over every part the manifest records,
/// the rows where the boolean column `flag` is true (every row without one): the first
/// [`MAX_ROWS`] of them in part order, and how many there are.
fn read(
    study: &Study,
    dir: &OutputDir,
    manifest: &Manifest,
    wanted: &[&str],
    flag: Option<&str>,
) -> Result<(SummaryTable, u64), SinkError> {
    let schema = study.table();
    let written = |name: &str| name == "point" || name == "status" || schema.fields.iter().any(|f| f.name == name);
    let mut columns: Vec<String> = Vec::new();
    for &name in wanted.iter().chain(flag.as_slice()) {
        if written(name) && !columns.iter().any(|c| c == name) {
            columns.push(name.to_string());
        }
    }
    let shown: Vec<String> = columns.iter().filter(|c| Some(c.as_str()) != flag).cloned().collect();
    let mut table = SummaryTable { headers: shown.clone(), rows: Vec::new() };
    let mut total = 0u64;
    for &j in manifest.parts_done.keys() {
        let path = OutputDir::part_file(&dir.results(), j);
        let df = read_columns(&path, &columns)?;
        let keep: Vec<bool> = match flag {
            Some(flag) => {
                let c = df.column(flag).and_then(|c| c.bool().cloned()).map_err(|e| read_error(&path, e))?;
                c.iter().map(|v| v == Some(true)).collect()
            }
            None => vec![true; df.height()],
        };
        for (r, _) in keep.iter().enumerate().filter(|(_, k)| **k) {
            total += 1;
            if table.rows.len() < MAX_ROWS {
                table.rows.push(shown.iter().map(|c| df.column(c).map(|c| cell(c, r)).unwrap_or_default()).collect());
            }
        }
    }
    Ok((table, total))
}

/// The columns `columns` of a Parquet file.
fn read_columns(path: &Path, columns: &[String]) -> Result<DataFrame, SinkError> {
    let file = File::open(path).map_err(SinkError::io("cannot open", path))?;
    ParquetReader::new(file).with_columns(Some(columns.to_vec())).finish().map_err(|e| read_error(path, e))
}

/// A cell as the terminal's summary writes it: numbers to 6 significant digits.
fn cell(column: &Column, row: usize) -> String {
    match column.get(row) {
        Ok(AnyValue::Float64(v)) => format_number(v),
        Ok(AnyValue::Float32(v)) => format_number(v.into()),
        Ok(AnyValue::Null) => "null".into(),
        Ok(AnyValue::String(s)) => s.to_string(),
        Ok(AnyValue::StringOwned(s)) => s.to_string(),
        Ok(v) => v.to_string(),
        Err(_) => String::new(),
    }
}

/// The Sobol' indices of a `[sensitivity]` study, every row of `sensitivity/indices.parquet`
/// (up to [`MAX_ROWS`]) with its columns as written: output, input, the other axes, S1,
/// S1_conf, ST, ST_conf, samples. `None` without the file.
pub fn indices(study: &Study, dir: &OutputDir) -> Result<Option<Rows>, SinkError> {
    let path = dir.sensitivity().join(crate::run::analyze::sensitivity::INDICES);
    if study.sample.as_ref().and_then(|s| s.sensitivity.as_ref()).is_none() || !path.exists() {
        return Ok(None);
    }
    let file = File::open(&path).map_err(SinkError::io("cannot open", &path))?;
    let df = ParquetReader::new(file).finish().map_err(|e| read_error(&path, e))?;
    let headers: Vec<String> = df.get_column_names().iter().map(|n| n.to_string()).collect();
    let rows = (0..df.height().min(MAX_ROWS)).map(|r| df.columns().iter().map(|c| cell(c, r)).collect()).collect();
    let what = "First-order (S1) and total (ST) Sobol' indices of each output for each sampled input, per point of the other axes; S1_conf and ST_conf are their 95 % bootstrap half-widths, samples the samples whose every row is ok.".to_string();
    Ok(Some(Rows { what, table: SummaryTable { headers, rows }, total: df.height() as u64 }))
}
