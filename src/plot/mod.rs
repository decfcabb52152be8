//! Plots, the last stage of a study: drawn with plotters from the Parquet tables alone (the
//! inputs of every point are columns of the results; model curves such as free oscillations
//! and fixed points are recomputed from them), each as a 1200×800 PNG and an SVG in
//! `plots/`, with the text in the embedded DejaVu Sans. Each file is written under a
//! temporary name in `.ridestudy/tmp/` and renamed into place once whole (`output`), so a
//! crash or a full disk never leaves a partial plot under its name.
//!
//! What each plot needs of a study is `study::PlotKind::needs`; what it needs of a model,
//! the model's `geometry` (no plot names a model).
//!
//! | plot | needs | files |
//! | --- | --- | --- |
//! | `frf_body_acc`, `frf_tyre_load` | `frf = true`, the model's frf curves | `frf_body_acc.*`, `frf_tyre_load.*` |
//! | `heatmap` | two swept axes | `heatmap-<column>[-<axis>-<value>…].*` |
//! | `{ heatmap = "column", x, y, levels, feasible, best }` | two swept axes | `heatmap-<column>-<x>-<y>[-<axis>-<value>…].*` |
//! | `{ line = "column", x, by, panels }` | a swept axis for x and one for each of `by`, `panels` | `line-<column>-<x>[-by-<by>][-panels-<panels>].*` |
//! | `nodes` | two axles on rigid tyres | `nodes.*` |
//! | `pareto` | a road and the model's comfort and road-holding columns, or an `[optimize]` curve | `pareto.*` |
//! | `free_oscillation` | two axles on rigid tyres | `free_oscillation-<point>.*` |
//! | `layouts` | a `layout` axis | `layouts.*` |
//! | `modes` | the model's modes as bars (half, full car), or rigid axles (side view) | `modes.*` |
//! | `sensitivity` | a `[sensitivity]` study (drawn whatever `plots` says) | `sensitivity[-<axis>-<value>…].*` |
//! | `scatter` | a sampled study | `scatter.*` |
//!
//! The choices, plot by plot:
//! - frequency responses: up to 10 curves (evenly chosen points), legend naming the swept
//!   inputs that differ; y clipped at 2.5 times the highest damped curve (c = 0 and c = ∞ go
//!   to infinity; they are dashed); the fixed points marked when the points differ only in c
//!   (O at the left end of the log axis, where the curves start from 0).
//! - heatmaps: x and y are the two longest swept dimensions (x the later in file order); one
//!   image per headline column (quarter car: `rms_body_acc_wk`, `dlc`, `peak_tyre_load`;
//!   pitch plane: `d_front`, `d_rear`; half car: `rms_seat_acc_wk`, `f_d1`, `f_d2`; full car:
//!   `rms_seat_acc_wk`, `rms_roll_acc`, `dlc_fl`, `dlc_rl`: the first two present that vary) and per value of the other swept dimensions (at most 4, evenly
//!   chosen); viridis, logarithmic when the values are positive and span more than ×10; node
//!   positions coloured within ±5 m and their 2–98 % quantiles; Wk accelerations with the
//!   ISO 2631-1 Annex C limits (0.315, 0.63, 1, 1.6, 2.5 m/s²) as labelled contours; the road
//!   class and irregular lists at equal spacing.
//! - chosen heatmaps: the same, for the column and axes named, with labelled contours at
//!   `levels`, each `feasible` bound drawn in red over a white halo and the cells outside
//!   any bound shaded, and the least (or greatest) feasible cell circled and named in the
//!   subtitle.
//! - nodes: versus η (or ρ when it takes more values), one curve per value of the other (at
//!   most 5), other axes at their first value; y within ±8 m; the exercise tables' d_rear,
//!   d_front with markers for a few points, the modes' d_1, d_2 as curves otherwise.
//! - Pareto: every point grey, the non-dominated points (minimising both) joined, one front
//!   per group of `[output] pareto`'s `by` (else per m_n/m_s when it is swept); road holding
//!   the worst of the model's family (an axle's or a wheel's).
//! - modes: up to 4 points, one panel each: the body at rest and displaced in each mode, its
//!   line through the node (marked, or an arrow with its value beyond ±6 m), with f and
//!   whether the mode is bounce or pitch.
//! - sensitivity: one panel per output, S1 and ST bars per sampled input with their 95 %
//!   bootstrap half-widths, one scale for all panels; one image per point of the other axes
//!   (at most 6).
//! - scatter: the sampled inputs (columns; log axes for log-uniform inputs) against the
//!   `[sensitivity]` outputs or the headline columns (rows, at most 4), at most 3000 dots a
//!   panel, coloured by the first list axis; a Saltelli design's A and B rows only.
//! - modes of the full car: the seven undamped modes of the first ok point, a panel each, the
//!   body's bounce, front lift and left lift and the four wheel hops as bars, the mode
//!   named after its dominant motion.
//! - free oscillations: the first 4 points, 3 s from rest with the body lifted 0.05 m at the
//!   front axle (the rear at rest), each mode's z_s(t) and θ(t), and its node within ±6 m.

mod axis;
mod colour;
mod contour;
mod error;
mod figure;
mod font;
mod free;
mod frf;
mod full_modes;
mod heatmap;
mod history;
mod label;
mod layouts;
mod line;
mod lines;
mod modes;
mod nodes;
mod optimum;
mod output;
mod pareto;
mod place;
mod read;
mod scatter;
mod sensitivity;
mod sweep;

pub use error::PlotError;

use crate::sink::OutputDir;
use crate::study::{PlotKind, Study};
use read::Table;
use std::path::{Path, PathBuf};

/// What a plot needs: the study and its output folder; and what the plots have to say
/// beside their files.
pub(crate) struct Plots<'a> {
    study: &'a Study,
    dir: &'a OutputDir,
    notes: std::cell::RefCell<Vec<String>>,
}

impl Plots<'_> {
    /// Something a plot could not show as asked (levels outside the data), for the run's
    /// output; the plot says it too.
    fn note(&self, note: String) {
        self.notes.borrow_mut().push(note);
    }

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

    fn unsuitable(&self, plot: &'static str, reason: String) -> PlotError {
        PlotError::Unsuitable { plot, study: self.study.name.clone(), reason }
    }

    /// `plots/` and the folder of the plots' temporary files, created.
    fn plots_dir(&self) -> Result<output::Folder, PlotError> {
        output::Folder::of(self.dir)
    }

    /// The index along each list dimension of a point (the last dimension fastest; a sample
    /// group among them is stepped over).
    fn dim_indices(&self, point: u64) -> Vec<usize> {
        let mut lens: Vec<u64> = self.study.dims.iter().map(|d| self.study.axes[d[0]].values.len()).collect();
        let sample = self.study.sample.as_ref().map(|s| (s.place, s.rows()));
        if let Some((place, rows)) = sample {
            lens.insert(place, rows);
        }
        let mut rest = point;
        let mut idx = vec![0; lens.len()];
        for d in (0..lens.len()).rev() {
            idx[d] = (rest % lens[d]) as usize;
            rest /= lens[d];
        }
        if let Some((place, _)) = sample {
            idx.remove(place);
        }
        idx
    }
}

/// Draws every plot `study` asks for (`[output] plots`) from the Parquet files in `dir`
/// (results/ and frf/) into `dir.plots()`; returns the files written.
pub fn draw(study: &Study, dir: &OutputDir) -> Result<Vec<PathBuf>, PlotError> {
    draw_noted(study, dir).map(|(files, _)| files)
}

/// [`draw`], with the notes of what a plot could not show as asked (a contour level outside
/// the values, `heatmap-rms_travel-c-k: Level 0.5 m lies outside …`), each also in its plot.
pub fn draw_noted(study: &Study, dir: &OutputDir) -> Result<(Vec<PathBuf>, Vec<String>), PlotError> {
    font::register()?;
    if !dir.manifest().exists() {
        return Err(PlotError::NoResults { dir: dir.root().to_path_buf() });
    }
    // every part recorded, each the file written, nothing else in the tables
    crate::sink::verify::complete_dataset(dir).map_err(PlotError::Dataset)?;
    output::remove_leftovers(dir)?;
    let p = Plots { study, dir, notes: Default::default() };
    let mut written = Vec::new();
    for plot in &study.output.plots {
        // what `check` refused, refused here too (a folder's study read back, say)
        plot.suits(study).map_err(|(why, _)| p.unsuitable(plot.name(), why))?;
        written.extend(match plot {
            PlotKind::FrfBodyAcc => frf::draw(&p, "frf_body_acc")?,
            PlotKind::FrfTyreLoad => frf::draw(&p, "frf_tyre_load")?,
            PlotKind::Heatmap => heatmap::draw(&p)?,
            PlotKind::Nodes => nodes::draw(&p)?,
            PlotKind::Pareto if study.optimize.is_some() => optimum::draw_curves(&p)?,
            PlotKind::Pareto => pareto::draw(&p)?,
            PlotKind::Optimum => optimum::draw(&p)?,
            PlotKind::FreeOscillation => free::draw(&p)?,
            PlotKind::Layouts => layouts::draw(&p)?,
            PlotKind::Modes if study.model.geometry().modes.is_some() => full_modes::draw(&p)?,
            PlotKind::Modes => modes::draw(&p)?,
            PlotKind::Sensitivity => sensitivity::draw(&p)?,
            PlotKind::Scatter => scatter::draw(&p)?,
            PlotKind::Lines => lines::draw(&p)?,
            PlotKind::History => history::draw(&p)?,
        });
    }
    for spec in &study.output.heatmaps {
        written.extend(heatmap::draw_chosen(&p, spec)?);
    }
    for spec in &study.output.line_plots {
        spec.suits(study).map_err(|(why, _)| p.unsuitable("line", why))?;
        written.extend(line::draw(&p, spec)?);
    }
    Ok((written, p.notes.into_inner()))
}

/// Redraws the plots of an output folder (`ridestudy plot DIR`): reads the study text the
/// manifest records (as the last run read it), validates it, and [`draw`]s.
pub fn redraw(root: &Path) -> Result<Vec<PathBuf>, PlotError> {
    draw(&study_of(root)?, &OutputDir::existing(root))
}

/// The study an output folder holds: the text its manifest records, validated where its
/// file was (so that its relative paths resolve), or, for a folder written before the
/// manifest kept it, the text in the metadata of its first results file.
pub fn study_of(root: &Path) -> Result<Study, PlotError> {
    let dir = OutputDir::existing(root);
    let manifest = crate::sink::Manifest::read(&dir).map_err(PlotError::Dataset)?;
    let manifest = manifest.ok_or_else(|| PlotError::NoResults { dir: root.to_path_buf() })?;
    let (path, text) = if manifest.study_text.is_empty() {
        let first = read::part_files(&dir.results()).into_iter().next();
        let path = first.ok_or_else(|| PlotError::NoResults { dir: root.to_path_buf() })?;
        let text = read::study_text(&path)?;
        (path, text)
    } else {
        (PathBuf::from(&manifest.study_file), manifest.study_text)
    };
    crate::study::from_text(&path, &text).map_err(|source| PlotError::Study { path, source: Box::new(source) })
}
