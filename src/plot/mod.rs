//! Plots drawn with plotters from the Parquet tables alone.

/// The plots a study can ask for in `[output] plots`.
pub const PLOT_KINDS: &[&str] = &["frf_body_acc", "frf_tyre_load", "heatmap", "nodes", "pareto", "free_oscillation"];

/// Redraws the plots of an output folder from its Parquet files.
pub fn redraw(dir: &std::path::Path) -> Result<Vec<std::path::PathBuf>, crate::sink::SinkError> {
    Err(crate::sink::SinkError::Manifest(format!("plots are not drawn yet ({})", dir.display())))
}
