//! Stage one of reading a study: a serde mirror of the TOML file, with unknown keys rejected
//! and every value kept with its position so that stage two (`super::validate`) can name
//! the line of whatever it refuses. The file is read entry by entry ([`read()`]), so that
//! every structural mistake is reported, not only the first.

mod read;

use indexmap::IndexMap;
use serde::Deserialize;
use toml::Spanned;

/// A table of parameter keys to values, in file order.
pub type RawTable = IndexMap<Spanned<String>, Spanned<toml::Value>>;

/// Published values per column.
pub type RawReference = IndexMap<Spanned<String>, Spanned<Vec<f64>>>;

/// The study file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    /// Output folder name.
    pub name: Spanned<String>,
    /// Model name.
    pub model: Spanned<String>,
    /// One line for `ridestudy list`.
    #[serde(default)]
    pub description: Option<Spanned<String>>,
    /// Skipped by folder runs when true.
    #[serde(default)]
    pub manual: Option<Spanned<bool>>,
    /// Parameters held constant.
    #[serde(default)]
    pub fixed: Option<Spanned<RawTable>>,
    /// Swept parameters, in nesting order (last fastest).
    #[serde(default)]
    pub axes: Option<Spanned<RawTable>>,
    /// How the axes combine.
    #[serde(default)]
    pub grid: Option<Spanned<RawGrid>>,
    /// Random road excitation.
    #[serde(default)]
    pub road: Option<Spanned<RawRoad>>,
    /// What to compute and draw.
    #[serde(default)]
    pub output: Option<Spanned<RawOutput>>,
    /// A design optimisation per point of the axes.
    #[serde(default)]
    pub optimize: Option<Spanned<RawOptimize>>,
    /// How the distribution axes are sampled.
    #[serde(default)]
    pub sample: Option<Spanned<RawSample>>,
    /// Sobol' indices from a Saltelli design.
    #[serde(default)]
    pub sensitivity: Option<Spanned<RawSensitivity>>,
    /// Integration in time.
    #[serde(default)]
    pub time: Option<Spanned<RawTime>>,
    /// Damper force–velocity curves, by name.
    #[serde(default)]
    pub dampers: Option<Spanned<IndexMap<Spanned<String>, Spanned<RawCurve>>>>,
    /// The entries of the file left out because they could not be read (each reported), as
    /// dotted paths (`road`, `output.plots`), and the tables an unknown top-level key may
    /// have meant (`road` for `[raod]`): what is missing there is not missing a second time.
    #[serde(skip)]
    pub refused: Vec<String>,
}

impl RawStudy {
    /// Whether the entry `path` (or the table holding it) was left out for a mistake.
    pub fn refused(&self, path: &str) -> bool {
        self.refused
            .iter()
            .any(|r| path == r || path.strip_prefix(r.as_str()).is_some_and(|rest| rest.starts_with('.')))
    }
}

/// `[time]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTime {
    /// Simulated time \[s\].
    #[serde(default)]
    pub duration: Option<Spanned<toml::Value>>,
    /// Time left out of the statistics \[s\].
    #[serde(default)]
    pub settle: Option<Spanned<toml::Value>>,
    /// Relative tolerance of the integration.
    #[serde(default)]
    pub rtol: Option<Spanned<f64>>,
    /// The tyre cannot pull.
    #[serde(default)]
    pub tyre_lift_off: Option<Spanned<bool>>,
}

/// A curve of `[dampers]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCurve {
    /// Compression velocities [m/s].
    pub v: Spanned<Vec<f64>>,
    /// Forces \[N\].
    pub f: Spanned<Vec<f64>>,
}

/// `[sample]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSample {
    /// "sobol", "lhs" or "random".
    #[serde(default)]
    pub method: Option<Spanned<String>>,
    /// Samples.
    pub n: Spanned<i64>,
    /// Seed (default 1).
    #[serde(default)]
    pub seed: Option<Spanned<i64>>,
}

/// `[sensitivity]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSensitivity {
    /// Outputs whose indices are estimated.
    pub outputs: Spanned<Vec<Spanned<String>>>,
    /// Bootstrap resamples (default 1000).
    #[serde(default)]
    pub bootstrap: Option<Spanned<i64>>,
}

/// `[optimize]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOptimize {
    /// Design inputs and their bounds (`k = [lo, hi]`), checked by hand.
    #[serde(default)]
    pub vary: Option<Spanned<RawTable>>,
    /// The output to minimise.
    #[serde(default)]
    pub minimize: Option<Spanned<String>>,
    /// The output to maximise.
    #[serde(default)]
    pub maximize: Option<Spanned<String>>,
    /// Constraint expressions.
    #[serde(default)]
    pub subject_to: Option<Spanned<Vec<Spanned<String>>>>,
    /// The ε-constraint trade-off curve.
    #[serde(default)]
    pub pareto: Option<Spanned<RawPareto>>,
    /// COBYLA starts (the centre of the box the first).
    #[serde(default)]
    pub starts: Option<Spanned<i64>>,
    /// Evaluations allowed per start.
    #[serde(default)]
    pub max_evaluations: Option<Spanned<i64>>,
}

/// `[optimize] pareto`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPareto {
    /// The column traded against the objective.
    pub against: Spanned<String>,
    /// Points of the curve.
    pub points: Spanned<i64>,
}

/// `[grid]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGrid {
    /// Groups of axes that advance together.
    #[serde(default)]
    pub zip: Option<Spanned<Vec<Vec<Spanned<String>>>>>,
}

/// `[road]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)] // `B` is the chapter's symbol (10.50)
pub struct RawRoad {
    /// ISO 8608 class letter.
    #[serde(default)]
    pub class: Option<Spanned<toml::Value>>,
    /// Roughness B.
    #[serde(default)]
    pub B: Option<Spanned<toml::Value>>,
    /// Waviness exponent.
    #[serde(default)]
    pub w: Option<Spanned<toml::Value>>,
    /// Speed [m/s].
    #[serde(default)]
    pub u: Option<Spanned<toml::Value>>,
    /// The full car's two-track coherence: a label, or a table `{ model = "…" }`.
    #[serde(default)]
    pub coherence: Option<Spanned<toml::Value>>,
    /// `[f_lo, f_hi]` Hz or "full".
    #[serde(default)]
    pub band: Option<Spanned<toml::Value>>,
    /// Quadrature frequencies.
    #[serde(default)]
    pub points: Option<Spanned<i64>>,
    /// "auto", "exact" or "quadrature".
    #[serde(default)]
    pub method: Option<Spanned<String>>,
    /// Relative tolerance of every variance.
    #[serde(default)]
    pub rtol: Option<Spanned<f64>>,
    /// The time domain's road: a CSV file or `{ synth = { seed, length } }`.
    #[serde(default)]
    pub profile: Option<Spanned<toml::Value>>,
    /// Bumps, potholes and steps on the road (time domain).
    #[serde(default)]
    pub events: Option<Spanned<Vec<Spanned<toml::Value>>>>,
}

/// `[output]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    /// Columns to compute (default: every column that is not on request).
    #[serde(default)]
    pub columns: Option<Spanned<Vec<Spanned<String>>>>,
    /// Plots to draw: names, or tables (`{ heatmap = "column", ... }`), checked by hand for
    /// errors that name the key.
    #[serde(default)]
    pub plots: Option<Spanned<Vec<Spanned<toml::Value>>>>,
    /// Write the frequency-response table.
    #[serde(default)]
    pub frf: Option<Spanned<bool>>,
    /// Band of the frequency-response table \[Hz\].
    #[serde(default)]
    pub frf_band: Option<Spanned<Vec<f64>>>,
    /// Frequencies of the frequency-response table.
    #[serde(default)]
    pub frf_points: Option<Spanned<i64>>,
    /// Band of the peak search \[Hz\].
    #[serde(default)]
    pub peak_band: Option<Spanned<Vec<f64>>>,
    /// Columns of the terminal summary table.
    #[serde(default)]
    pub summary: Option<Spanned<Vec<Spanned<String>>>>,
    /// The column the terminal summary sorts by.
    #[serde(default)]
    pub summary_sort: Option<Spanned<String>>,
    /// Bounds whose conjunction is the `feasible` column.
    #[serde(default)]
    pub feasible: Option<Spanned<Vec<Spanned<String>>>>,
    /// A grid study's output folder beside this one, drawn behind the trade-off curves.
    #[serde(default)]
    pub cloud: Option<Spanned<String>>,
    /// The `pareto` column: the two columns minimised, and the axes that make the groups.
    #[serde(default)]
    pub pareto: Option<Spanned<RawParetoColumn>>,
    /// Published values to print beside the summary: column → one value per point.
    #[serde(default)]
    pub reference: Option<Spanned<RawReference>>,
    /// Time histories of chosen points (time domain).
    #[serde(default)]
    pub history: Option<Spanned<toml::Value>>,
}

/// `[output] pareto`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParetoColumn {
    /// The two output columns, both minimised.
    pub columns: Spanned<Vec<Spanned<String>>>,
    /// Axes whose values make the groups (default: none, one group).
    #[serde(default)]
    pub by: Option<Spanned<Vec<Spanned<String>>>>,
}

/// Parses the text of a study file (stage one): the study without the entries that could
/// not be read, and every structural mistake in the order found; no study when its model
/// could not be read (or the file is not TOML).
pub fn read(text: &str) -> (Option<RawStudy>, Vec<toml::de::Error>) {
    read::read(text)
}

/// [`read`], refusing the file at its first structural mistake.
pub fn parse(text: &str) -> Result<RawStudy, toml::de::Error> {
    match read(text) {
        (Some(study), errors) if errors.is_empty() => Ok(study),
        (_, mut errors) => Err(errors.remove(0)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_order_and_spans() {
        let text = "name = \"x\"\nmodel = \"quarter_car\"\n[axes]\nzeta = [1, 2]\nalpha = 3.0\n";
        let raw = parse(text).unwrap();
        let axes = raw.axes.unwrap();
        let keys: Vec<&str> = axes.get_ref().keys().map(|k| k.get_ref().as_str()).collect();
        assert_eq!(keys, ["zeta", "alpha"]);
        let first = axes.get_ref().keys().next().unwrap();
        assert_eq!(&text[first.span()], "zeta");
    }

    #[test]
    fn unknown_keys_are_rejected() {
        let err = parse("name = \"x\"\nmodel = \"q\"\nspeed = 3\n").unwrap_err();
        assert!(err.to_string().contains("speed"), "{err}");
        let err = parse("name = \"x\"\nmodel = \"q\"\n[road]\nspeed = 3\n").unwrap_err();
        assert!(err.to_string().contains("speed"), "{err}");
    }
}
