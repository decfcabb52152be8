//! Plots drawn with plotters from the Parquet tables alone.

/// The plots a study can ask for in `[output] plots`.
pub const PLOT_KINDS: &[&str] = &["frf_body_acc", "frf_tyre_load", "heatmap", "nodes", "pareto", "free_oscillation"];
