//! Reading a table folder (results/ or frf/) back: the named columns of every part file,
//! rows in point order, with the units from the Arrow field metadata (key `unit`) and the
//! study text from the file metadata (key `ridestudy.study`).

use super::PlotError;
use crate::sink::OutputDir;
use polars::prelude::*;
use std::collections::HashMap;
use std::fs::File;
use std::path::{Path, PathBuf};

/// The file metadata key holding the study text.
pub(crate) const STUDY_KEY: &str = "ridestudy.study";

/// One column: numbers (inputs, outputs, booleans, mode numbers as f64; null as NaN) or text.
#[derive(Clone, Debug, PartialEq)]
enum Col {
    Num(Vec<f64>),
    Text(Vec<String>),
}

/// Some columns of a table, rows sorted by point (and by frequency within a point).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Table {
    /// The table folder.
    pub dir: PathBuf,
    /// Number of rows.
    pub rows: usize,
    columns: HashMap<String, Col>,
    units: HashMap<String, String>,
}

/// The part files of a table folder that the folder's manifest records, in part order: a
/// file the manifest does not vouch for is never drawn.
pub(crate) fn part_files(table: &Path) -> Vec<PathBuf> {
    let Some(root) = table.parent() else { return Vec::new() };
    let Ok(Some(m)) = crate::sink::Manifest::read(&OutputDir::existing(root)) else { return Vec::new() };
    let second = table.file_name().is_some_and(|n| n.to_string_lossy() == m.second);
    m.parts_done
        .iter()
        .filter(|(_, r)| if second { r.second.is_some() } else { r.file.is_some() })
        .map(|(&j, _)| OutputDir::part_file(table, j))
        .collect()
}

fn read_error(path: &Path) -> impl Fn(PolarsError) -> PlotError + '_ {
    move |e| PlotError::Read { path: path.to_path_buf(), message: e.to_string() }
}

/// The study text stored in a part file.
pub(crate) fn study_text(path: &Path) -> Result<String, PlotError> {
    let file = File::open(path).map_err(|e| PlotError::Read { path: path.into(), message: e.to_string() })?;
    let mut reader = ParquetReader::new(file);
    let meta = reader.get_metadata().map_err(read_error(path))?;
    meta.key_value_metadata()
        .iter()
        .flatten()
        .find(|kv| kv.key == STUDY_KEY)
        .and_then(|kv| kv.value.clone())
        .ok_or_else(|| PlotError::NoStudy { path: path.into() })
}

impl Table {
    /// Reads the columns named in `wanted` that the table has (and always `point`).
    pub fn read(dir: &Path, wanted: &[&str]) -> Result<Table, PlotError> {
        let mut table = Table { dir: dir.to_path_buf(), ..Table::default() };
        for path in part_files(dir) {
            table.append(&path, wanted)?;
        }
        table.sort();
        Ok(table)
    }

    /// Reads the columns named in `wanted` of the rows `slice` (offset, length) of one part
    /// file: a table too long to hold whole, read a stretch at a time.
    pub fn read_rows(path: &Path, wanted: &[&str], slice: (usize, usize)) -> Result<Table, PlotError> {
        let mut table = Table { dir: path.parent().unwrap_or(Path::new(".")).to_path_buf(), ..Table::default() };
        table.append_slice(path, wanted, Some(slice))?;
        Ok(table)
    }

    fn append(&mut self, path: &Path, wanted: &[&str]) -> Result<(), PlotError> {
        self.append_slice(path, wanted, None)
    }

    fn append_slice(&mut self, path: &Path, wanted: &[&str], slice: Option<(usize, usize)>) -> Result<(), PlotError> {
        let file = File::open(path).map_err(|e| PlotError::Read { path: path.into(), message: e.to_string() })?;
        let mut reader = ParquetReader::new(file).with_slice(slice);
        let schema = reader.schema().map_err(read_error(path))?;
        let mut names: Vec<String> = vec!["point".into()];
        for field in schema.iter_values() {
            let name = field.name.to_string();
            if wanted.contains(&name.as_str()) && name != "point" {
                let unit = field.metadata.as_ref().and_then(|m| m.get("unit")).map(|u| u.to_string());
                self.units.insert(name.clone(), unit.unwrap_or_default());
                names.push(name);
            }
        }
        let df = reader.with_columns(Some(names.clone())).finish().map_err(read_error(path))?;
        for name in &names {
            let col = df.column(name).and_then(to_col).map_err(read_error(path))?;
            match (self.columns.get_mut(name), col) {
                (Some(Col::Num(a)), Col::Num(b)) => a.extend(b),
                (Some(Col::Text(a)), Col::Text(b)) => a.extend(b),
                (Some(_), _) => {
                    let message = format!("column `{name}` changes type between part files");
                    return Err(PlotError::Read { path: path.into(), message });
                }
                (None, col) => {
                    self.columns.insert(name.clone(), col);
                }
            }
        }
        self.rows += df.height();
        Ok(())
    }

    /// Sorts the rows by point, stably (part files are already in order; shards may not be).
    fn sort(&mut self) {
        let Some(Col::Num(points)) = self.columns.get("point") else { return };
        let mut order: Vec<usize> = (0..self.rows).collect();
        order.sort_by(|&i, &j| points[i].total_cmp(&points[j]));
        if order.iter().enumerate().all(|(k, &i)| k == i) {
            return;
        }
        for col in self.columns.values_mut() {
            match col {
                Col::Num(v) => *v = order.iter().map(|&i| v[i]).collect(),
                Col::Text(v) => *v = order.iter().map(|&i| v[i].clone()).collect(),
            }
        }
    }

    /// Whether the table has a column.
    pub fn has(&self, name: &str) -> bool {
        self.columns.contains_key(name)
    }

    /// A numeric column.
    pub fn num(&self, name: &str) -> Option<&[f64]> {
        match self.columns.get(name) {
            Some(Col::Num(v)) => Some(v),
            _ => None,
        }
    }

    /// A text column (`status`, the road `class`, the `comfort` label).
    pub fn text(&self, name: &str) -> Option<&[String]> {
        match self.columns.get(name) {
            Some(Col::Text(v)) => Some(v),
            _ => None,
        }
    }

    /// The unit of a column as stored (empty when unknown).
    pub fn unit(&self, name: &str) -> &str {
        self.units.get(name).map(String::as_str).unwrap_or("")
    }

    /// A numeric column the plot cannot do without.
    pub fn require(&self, plot: &'static str, name: &str, hint: &'static str) -> Result<&[f64], PlotError> {
        self.num(name).ok_or_else(|| PlotError::MissingColumn {
            plot,
            column: format!("`{name}`"),
            dir: self.dir.clone(),
            hint,
        })
    }

    /// The point index of every row.
    pub fn points(&self) -> Vec<u64> {
        self.num("point").map(|p| p.iter().map(|&x| x as u64).collect()).unwrap_or_default()
    }

    /// Whether row `i` evaluated cleanly (`status` = "ok"; true when the column was not read).
    pub fn ok(&self, i: usize) -> bool {
        self.text("status").is_none_or(|s| s[i] == crate::eval::OK)
    }
}

fn to_col(c: &Column) -> PolarsResult<Col> {
    if c.dtype() == &DataType::String {
        return Ok(Col::Text(c.str()?.iter().map(|s| s.unwrap_or("").to_string()).collect()));
    }
    let f = c.cast(&DataType::Float64)?;
    Ok(Col::Num(f.f64()?.iter().map(|v| v.unwrap_or(f64::NAN)).collect()))
}
