//! Plots, the last stage of a study: drawn with plotters from the Parquet tables alone (the
//! inputs of every point are columns of the results; model curves such as free oscillations
//! and fixed points are recomputed from them), each as a 1200×800 PNG and an SVG in
//! `plots/`, with the text in the embedded DejaVu Sans.
//!
//! | plot | model | files |
//! | --- | --- | --- |
//! | `frf_body_acc`, `frf_tyre_load` | quarter car, `frf = true` | `frf_body_acc.*`, `frf_tyre_load.*` |
//! | `heatmap` | any, two swept axes | `heatmap-<column>[-<axis>-<value>…].*` |
//! | `nodes` | pitch plane | `nodes.*` |
//! | `pareto` | quarter car with a road | `pareto.*` |
//! | `free_oscillation` | pitch plane | `free_oscillation-<point>.*` |

mod axis;
mod colour;
mod contour;
mod error;
mod figure;
mod font;
mod free;
mod frf;
mod heatmap;
mod label;
mod nodes;
mod pareto;
mod read;
mod sweep;

pub use error::PlotError;

use crate::schema::ModelKind;
use crate::sink::OutputDir;
use crate::study::Study;
use read::Table;
use std::path::{Path, PathBuf};

/// The plots a study can ask for in `[output] plots`.
pub const PLOT_KINDS: &[&str] = &["frf_body_acc", "frf_tyre_load", "heatmap", "nodes", "pareto", "free_oscillation"];

/// What a plot needs: the study and its output folder.
pub(crate) struct Plots<'a> {
    study: &'a Study,
    dir: &'a OutputDir,
}

impl Plots<'_> {
    /// Columns of the results table (those it has among `wanted`, and `point`).
    fn results(&self, wanted: &[&str]) -> Result<Table, PlotError> {
        Table::read(&self.dir.results(), wanted)
    }

    /// Columns of the frequency-response table.
    fn frf(&self, plot: &'static str, wanted: &[&str]) -> Result<Table, PlotError> {
        if read::part_files(&self.dir.frf()).is_empty() {
            return Err(PlotError::NoFrf { dir: self.dir.root().to_path_buf(), plot });
        }
        Table::read(&self.dir.frf(), wanted)
    }

    /// Refuses a plot drawn for another model.
    fn require_model(&self, plot: &'static str, model: ModelKind) -> Result<(), PlotError> {
        if self.study.model == model {
            return Ok(());
        }
        Err(self.unsuitable(plot, format!("it is a {model} plot and the study's model is {}", self.study.model)))
    }

    fn unsuitable(&self, plot: &'static str, reason: String) -> PlotError {
        PlotError::Unsuitable { plot, study: self.study.name.clone(), reason }
    }

    /// `plots/`, created.
    fn plots_dir(&self) -> Result<PathBuf, PlotError> {
        let path = self.dir.plots();
        std::fs::create_dir_all(&path).map_err(|source| PlotError::Io { path: path.clone(), source })?;
        Ok(path)
    }

    /// The index along each grid dimension of a point (the last dimension fastest).
    fn dim_indices(&self, point: u64) -> Vec<usize> {
        let lens: Vec<u64> = self.study.dims.iter().map(|d| self.study.axes[d[0]].values.len()).collect();
        let mut rest = point;
        let mut idx = vec![0; lens.len()];
        for d in (0..lens.len()).rev() {
            idx[d] = (rest % lens[d]) as usize;
            rest /= lens[d];
        }
        idx
    }
}

/// Draws every plot `study` asks for (`[output] plots`) from the Parquet files in `dir`
/// (results/ and frf/) into `dir.plots()`; returns the files written.
pub fn draw(study: &Study, dir: &OutputDir) -> Result<Vec<PathBuf>, PlotError> {
    font::register()?;
    if read::part_files(&dir.results()).is_empty() {
        return Err(PlotError::NoResults { dir: dir.root().to_path_buf() });
    }
    let mut points = Table::read(&dir.results(), &[])?.points();
    points.sort_unstable();
    points.dedup();
    if (points.len() as u64) < study.points() {
        let (rows, points) = (points.len() as u64, study.points());
        return Err(PlotError::Incomplete { dir: dir.root().to_path_buf(), rows, points });
    }
    let p = Plots { study, dir };
    let mut written = Vec::new();
    for plot in &study.output.plots {
        written.extend(match plot.as_str() {
            "frf_body_acc" => frf::draw(&p, "frf_body_acc")?,
            "frf_tyre_load" => frf::draw(&p, "frf_tyre_load")?,
            "heatmap" => heatmap::draw(&p)?,
            "nodes" => nodes::draw(&p)?,
            "pareto" => pareto::draw(&p)?,
            "free_oscillation" => free::draw(&p)?,
            other => {
                return Err(p.unsuitable("plots", format!("unknown plot {other:?}; known: {}", PLOT_KINDS.join(", "))));
            }
        });
    }
    Ok(written)
}

/// Redraws the plots of an output folder (`ridestudy plot DIR`): reads the study text from
/// the metadata of a results file (key `ridestudy.study`), validates it, and [`draw`]s.
pub fn redraw(root: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let dir = OutputDir::existing(root);
    let first = read::part_files(&dir.results()).into_iter().next();
    let path = first.ok_or_else(|| PlotError::NoResults { dir: root.to_path_buf() })?;
    let text = read::study_text(&path)?;
    let study =
        crate::study::from_text(&path, &text).map_err(|source| PlotError::Study { path, source: Box::new(source) })?;
    draw(&study, &dir)
}
