//! Why a plot could not be drawn: each message says what is missing and what to do.

use crate::study::StudyError;
use std::path::PathBuf;

/// Why the plots of an output folder could not be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The folder has no results table.
    #[error("{dir} has no results/ table: run the study first (ridestudy run STUDY.toml)")]
    NoResults {
        /// The output folder.
        dir: PathBuf,
    },
    /// A frequency-response plot was asked of a folder without the frequency-response table.
    #[error("{dir} has no frf/ table: the study needs `[output] frf = true` for {plot} plots")]
    NoFrf {
        /// The output folder.
        dir: PathBuf,
        /// The plot asked for.
        plot: &'static str,
    },
    /// The results do not carry the study that wrote them.
    #[error(
        "{path} has no study text in its metadata (key `ridestudy.study`): it was not written by ridestudy; \
         run the study again to plot it"
    )]
    NoStudy {
        /// The Parquet file.
        path: PathBuf,
    },
    /// The study stored in the results no longer validates (a newer ridestudy changed a rule).
    #[error("the study stored in {path} does not validate: {source}")]
    Study {
        /// The Parquet file.
        path: PathBuf,
        /// The validation error (boxed: it is large).
        source: Box<StudyError>,
    },
    /// Not every point of the study is in the folder yet.
    #[error(
        "{dir} holds {rows} of the study's {points} points: finish the run (see `ridestudy status {dir}`) \
         before plotting"
    )]
    Incomplete {
        /// The output folder.
        dir: PathBuf,
        /// Points present.
        rows: u64,
        /// Points in the study.
        points: u64,
    },
    /// A plot needs a column the table does not have.
    #[error("`{plot}` needs the column {column}, which {dir} does not have: {hint}")]
    MissingColumn {
        /// The plot.
        plot: &'static str,
        /// The column (or the alternatives), quoted.
        column: String,
        /// The table folder.
        dir: PathBuf,
        /// How to get it.
        hint: &'static str,
    },
    /// The study cannot give this plot (wrong model, too few swept axes).
    #[error("cannot draw `{plot}` for {study}: {reason}")]
    Unsuitable {
        /// The plot.
        plot: &'static str,
        /// The study name.
        study: String,
        /// Why, and what would do.
        reason: String,
    },
    /// The folder is not a complete, sound dataset (its manifest does not vouch for it).
    #[error("{0}")]
    Dataset(crate::sink::SinkError),
    /// A Parquet file could not be read.
    #[error("reading {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The reader's message.
        message: String,
    },
    /// The plots folder could not be created.
    #[error("cannot create {path}: {source}")]
    Io {
        /// The folder.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A plot file could not be written or renamed into place.
    #[error("{action} {path} (temporary file {tmp}): {source}")]
    Write {
        /// What failed (`cannot write`, `cannot rename into place`).
        action: &'static str,
        /// The plot file.
        path: PathBuf,
        /// Its temporary file.
        tmp: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `.ridestudy` or its `tmp` is a symbolic link (or a file), which is never followed.
    #[error(
        "{path} is a symbolic link or not a folder: ridestudy writes its temporary files only into a folder of \
         the output folder's own; remove {path} (it is created again) and draw again"
    )]
    NotAFolder {
        /// The link or file.
        path: PathBuf,
    },
    /// The embedded font could not be registered (a broken build).
    #[error("the embedded font assets/fonts/DejaVuSans.ttf does not parse: rebuild ridestudy from a clean checkout")]
    Font,
    /// plotters failed while drawing or writing a file.
    #[error("drawing {path}: {message}")]
    Draw {
        /// The image file.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
}
