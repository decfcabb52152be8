//! The small table printed at the end of a run: the first rows of the results, with the
//! columns a study names in `[output] summary` (by default the swept inputs and the first
//! outputs) and, where the study gives published values (`[output.reference]`), those values
//! beside the computed ones, so an exercise study reads like the book's solution.

use crate::sink::{OutputDir, SinkError};
use crate::study::Study;
use polars::prelude::*;
use std::fs::File;

/// Rows shown by default.
pub const SUMMARY_ROWS: usize = 12;

/// A table of text cells.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SummaryTable {
    /// Column headers.
    pub headers: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl SummaryTable {
    /// The table as aligned text.
    pub fn render(&self) -> String {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|c| self.rows.iter().map(|r| r[c].len()).chain([self.headers[c].len()]).max().unwrap_or(0))
            .collect();
        let line = |cells: &[String]| {
            cells.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect::<Vec<_>>().join("  ")
        };
        let mut out = line(&self.headers);
        out.push('\n');
        for row in &self.rows {
            out.push_str(&line(row));
            out.push('\n');
        }
        out
    }
}

/// The summary columns of a study: `[output] summary`, or the swept inputs (and an
/// optimisation's design inputs) and the first few outputs (an optimisation's objective
/// and constrained columns first, then its status columns).
fn columns(study: &Study) -> Vec<String> {
    if !study.output.summary.is_empty() {
        return study.output.summary.clone();
    }
    let mut cols: Vec<String> = study.axes.iter().map(|a| a.name.to_string()).take(4).collect();
    cols.extend(study.sample.iter().flat_map(|s| &s.inputs).map(|s| s.name.to_string()).take(6));
    let schema = study.table();
    let mut outputs: Vec<&str> = schema.output_names().into_iter().filter(|n| *n != "comfort").collect();
    if let Some(opt) = &study.optimize {
        cols.extend(opt.vary.iter().map(|v| v.name.to_string()));
        let mut first = vec![opt.objective_name];
        first.extend(opt.subject_to.iter().filter_map(|c| outputs.iter().copied().find(|n| *n == c.column)));
        first.extend(opt.pareto.as_ref().map(|p| p.name));
        first.extend(outputs.iter().copied().filter(|n| n.starts_with("pareto_") || *n == "evaluations"));
        first.dedup();
        outputs.retain(|n| !first.contains(n));
        outputs.splice(0..0, first);
        cols.extend(outputs.into_iter().take(10usize.saturating_sub(cols.len())).map(String::from));
        return cols;
    }
    cols.extend(outputs.into_iter().take(8 - cols.len().min(4)).map(String::from));
    cols
}

/// Formats a number for the table: 6 significant digits.
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        let s = format!("{v:.5e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exponent}", trim_zeros(mantissa))
    } else {
        let digits = if a == 0.0 { 0 } else { (5 - a.log10().floor() as i32).clamp(0, 9) as usize };
        trim_zeros(&format!("{v:.digits$}")).to_string()
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { s }
}

/// The first `rows` rows of a study's results, read back from the Parquet files.
pub fn summary_table(study: &Study, dir: &OutputDir, rows: usize) -> Result<SummaryTable, SinkError> {
    let Some(&first) = recorded_parts(dir)?.first() else {
        return Ok(SummaryTable::default());
    };
    let path = OutputDir::part_file(&dir.results(), first);
    let err = |e: PolarsError| SinkError::Parquet { action: "reading", path: path.clone(), message: e.to_string() };
    let cols = columns(study);
    let df = match &study.output.summary_sort {
        Some(by) => best_rows(study, dir, &cols, by, rows)?,
        None => {
            let file = File::open(&path).map_err(SinkError::io("cannot open", &path))?;
            ParquetReader::new(file).with_slice(Some((0, rows))).finish().map_err(err)?
        }
    };
    let mut table = SummaryTable { headers: vec!["point".into()], rows: Vec::new() };
    for c in &cols {
        table.headers.push(c.clone());
        if study.output.reference.iter().any(|(name, _)| name == c) {
            table.headers.push(format!("{c} (book)"));
        }
    }
    table.headers.push("status".into());
    let points = df.column("point").and_then(|c| c.u64().cloned()).map_err(err)?;
    for r in 0..df.height() {
        let point = points.get(r).unwrap_or(0);
        let mut cells = vec![point.to_string()];
        for c in &cols {
            cells.push(cell(&df, c, r));
            if let Some((_, values)) = study.output.reference.iter().find(|(name, _)| name == c) {
                cells.push(values.get(point as usize).map_or(String::new(), |v| v.to_string()));
            }
        }
        cells.push(cell(&df, "status", r));
        table.rows.push(cells);
    }
    Ok(table)
}

/// The parts the manifest records (the only ones a result is read from).
fn recorded_parts(dir: &OutputDir) -> Result<Vec<u64>, SinkError> {
    Ok(crate::sink::Manifest::read(dir)?.map(|m| m.parts_done.into_keys().collect()).unwrap_or_default())
}

/// The `rows` rows with status `ok` and the least finite `by`, over every part (one part in
/// memory at a time), least first; ties in point order.
fn best_rows(study: &Study, dir: &OutputDir, cols: &[String], by: &str, rows: usize) -> Result<DataFrame, SinkError> {
    // the columns wanted that the table has (every part has the study's schema)
    let written: Vec<&str> = study.table().fields.iter().map(|f| f.name).collect();
    let mut wanted: Vec<String> = vec!["point".into(), "status".into()];
    for c in std::iter::once(by).chain(cols.iter().map(String::as_str)) {
        if written.contains(&c) && !wanted.iter().any(|w| w == c) {
            wanted.push(c.to_string());
        }
    }
    let mut best: Option<DataFrame> = None;
    for j in recorded_parts(dir)? {
        let path = OutputDir::part_file(&dir.results(), j);
        let err = |e: PolarsError| SinkError::Parquet { action: "reading", path: path.clone(), message: e.to_string() };
        let file = File::open(&path).map_err(SinkError::io("cannot open", &path))?;
        let part = ParquetReader::new(file).with_columns(Some(wanted.clone())).finish().map_err(err)?;
        let part = match best.take() {
            Some(b) => b.vstack(&part).map_err(err)?,
            None => part,
        };
        best = Some(least(&part, by, rows).map_err(err)?);
    }
    Ok(best.unwrap_or_default())
}

/// The `rows` ok rows of `df` with the least finite `by`, least first (ties by point).
fn least(df: &DataFrame, by: &str, rows: usize) -> PolarsResult<DataFrame> {
    let values = df.column(by)?.cast(&DataType::Float64)?;
    let values = values.f64()?;
    let status = df.column("status")?.str()?.clone();
    let points = df.column("point")?.u64()?.clone();
    let mut order: Vec<IdxSize> = (0..df.height() as IdxSize)
        .filter(|&i| status.get(i as usize) == Some("ok") && values.get(i as usize).is_some_and(f64::is_finite))
        .collect();
    order.sort_by(|&a, &b| {
        let (va, vb) = (values.get(a as usize).unwrap_or(f64::NAN), values.get(b as usize).unwrap_or(f64::NAN));
        va.total_cmp(&vb).then(points.get(a as usize).cmp(&points.get(b as usize)))
    });
    order.truncate(rows);
    df.take(&IdxCa::from_vec("idx".into(), order))
}

fn cell(df: &DataFrame, name: &str, row: usize) -> String {
    let Ok(column) = df.column(name) else { return String::new() };
    match column.get(row) {
        Ok(AnyValue::Float64(v)) => format_number(v),
        Ok(AnyValue::Null) => "null".into(),
        Ok(AnyValue::String(s)) => s.to_string(),
        Ok(AnyValue::StringOwned(s)) => s.to_string(),
        Ok(v) => v.to_string(),
        Err(_) => String::new(),
    }
}

/// Rows of the indices table shown on the terminal.
const INDEX_ROWS: usize = 24;

/// The Sobol' indices as a terminal table (the first point of the other axes when there
/// are several: the file has them all): output, input, S1 ± half-width, ST ± half-width,
/// inputs by decreasing ST within each output.
pub fn indices_table(study: &Study, rows: &[super::analyze::sensitivity::IndexRow]) -> SummaryTable {
    let Some(sample) = &study.sample else { return SummaryTable::default() };
    let mut first: Vec<&super::analyze::sensitivity::IndexRow> = rows.iter().filter(|r| r.group == 0).collect();
    first.sort_by(|a, b| a.output.cmp(&b.output).then(b.index.st.total_cmp(&a.index.st)));
    let pm = |v: f64, h: f64| format!("{} ± {}", format_fixed(v), format_fixed(h));
    SummaryTable {
        headers: ["output", "input", "S1", "ST", "samples"].map(String::from).to_vec(),
        rows: first
            .iter()
            .take(INDEX_ROWS)
            .map(|r| {
                vec![
                    study.model.outputs()[r.output].name.to_string(),
                    sample.inputs[r.input].name.to_string(),
                    pm(r.index.s1, r.index.s1_conf),
                    pm(r.index.st, r.index.st_conf),
                    r.samples.to_string(),
                ]
            })
            .collect(),
    }
}

/// An index to three decimals (they are fractions of a variance).
fn format_fixed(v: f64) -> String {
    if v.is_nan() { "NaN".into() } else { format!("{v:.3}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_six_digits() {
        assert_eq!(format_number(3.0597234), "3.05972");
        assert_eq!(format_number(-0.5247214), "-0.524721");
        assert_eq!(format_number(6614.378), "6614.38");
        assert_eq!(format_number(0.5), "0.5");
        assert_eq!(format_number(40.0), "40");
        assert_eq!(format_number(1.2e-7), "1.2e-7");
        assert_eq!(format_number(f64::INFINITY), "inf");
    }
}
