//! The plots a study can ask for (`[output] plots`) and the studies each suits, so that a
//! study is refused at check time, not after its run, for a plot it cannot draw.

use super::Study;
use super::expr::Constraint;
use crate::models::ModelKind;
use std::fmt;

/// A plot of `[output] plots`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlotKind {
    /// `frf_body_acc`: Ω²|G_z| against frequency with the fixed points (Figs. 10.7–10.13).
    FrfBodyAcc,
    /// `frf_tyre_load`: N/(pH) against frequency.
    FrfTyreLoad,
    /// `heatmap`: the model's headline columns over the two longest swept axes.
    Heatmap,
    /// `nodes`: node positions against η or ρ (Fig. 10.16, 10.22).
    Nodes,
    /// `pareto`: comfort against road holding, with the front.
    Pareto,
    /// `free_oscillation`: the free motion of each point (section 10.8).
    FreeOscillation,
    /// `layouts`: the best comfort and road holding of each suspension layout.
    Layouts,
    /// `modes`: the two mode shapes with their nodes on the car's side view (section 10.7).
    Modes,
    /// `optimum`: an optimisation's design, objective and constrained columns against the
    /// swept axis.
    Optimum,
    /// `sensitivity`: the Sobol' indices of a `[sensitivity]` study as bars with their
    /// confidence half-widths (drawn whenever the study has `[sensitivity]`).
    Sensitivity,
    /// `scatter`: a scatter matrix of the sampled inputs against chosen outputs.
    Scatter,
    /// `lines`: chosen columns (`{ lines = [...] }`, or the headline columns) against the
    /// first swept axis, a line per value of the second.
    Lines,
    /// `history`: the time history of each point of `[output] history` (drawn whenever the
    /// study writes histories).
    History,
}

impl PlotKind {
    /// Every plot, in the order the documentation lists them.
    pub const ALL: [PlotKind; 13] = [
        PlotKind::FrfBodyAcc,
        PlotKind::FrfTyreLoad,
        PlotKind::Heatmap,
        PlotKind::Nodes,
        PlotKind::Pareto,
        PlotKind::FreeOscillation,
        PlotKind::Layouts,
        PlotKind::Modes,
        PlotKind::Optimum,
        PlotKind::Sensitivity,
        PlotKind::Scatter,
        PlotKind::Lines,
        PlotKind::History,
    ];

    /// The name in `[output] plots`.
    pub fn name(self) -> &'static str {
        match self {
            PlotKind::FrfBodyAcc => "frf_body_acc",
            PlotKind::FrfTyreLoad => "frf_tyre_load",
            PlotKind::Heatmap => "heatmap",
            PlotKind::Nodes => "nodes",
            PlotKind::Pareto => "pareto",
            PlotKind::FreeOscillation => "free_oscillation",
            PlotKind::Layouts => "layouts",
            PlotKind::Modes => "modes",
            PlotKind::Optimum => "optimum",
            PlotKind::Sensitivity => "sensitivity",
            PlotKind::Scatter => "scatter",
            PlotKind::Lines => "lines",
            PlotKind::History => "history",
        }
    }

    /// Parses a name of `[output] plots`.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The model the plot draws, when it draws one model's geometry or responses.
    pub fn model(self) -> Option<ModelKind> {
        match self {
            PlotKind::FrfBodyAcc | PlotKind::FrfTyreLoad | PlotKind::Pareto | PlotKind::Layouts => {
                Some(ModelKind::QuarterCar)
            }
            PlotKind::Nodes | PlotKind::FreeOscillation => Some(ModelKind::PitchPlane),
            // the pitch plane's or the full car's: checked in `suits`
            PlotKind::Modes => None,
            PlotKind::Heatmap
            | PlotKind::Optimum
            | PlotKind::Sensitivity
            | PlotKind::Scatter
            | PlotKind::Lines
            | PlotKind::History => None,
        }
    }

    /// Whether `study` can draw the plot: `Err((why not, what to do))` when it cannot. What
    /// only the results can tell (a column that does not vary) is left to drawing.
    pub fn suits(self, study: &Study) -> Result<(), (String, String)> {
        if let Some(model) = self.model().filter(|m| *m != study.model) {
            return Err((
                format!("it is a {model} plot and the study's model is {}", study.model),
                format!("remove `{}` from [output] plots", self.name()),
            ));
        }
        let requested = |name: &str| study.output.columns.iter().any(|&c| study.model.outputs()[c].name == name);
        let swept = (0..study.dims.len()).filter(|&d| study.axes[study.dims[d][0]].values.len() > 1).count();
        let missing = |names: &[&str]| -> Result<(), (String, String)> {
            if names.iter().any(|n| requested(n)) {
                Ok(())
            } else {
                Err((
                    format!("it draws {} and the study computes none of them", names.join(" or ")),
                    format!("add {} to [output] columns", names[0]),
                ))
            }
        };
        match (self, &study.sample) {
            (PlotKind::Heatmap | PlotKind::Lines, Some(_)) => return Err(not_a_grid()),
            (PlotKind::Nodes | PlotKind::Layouts, Some(_)) => {
                return Err((
                    format!("it draws curves along list axes and the study's {} are sampled", sampled_names(study)),
                    "draw `scatter` (the sampled inputs against the outputs) or `pareto` instead".into(),
                ));
            }
            (PlotKind::Sensitivity, s) if s.as_ref().is_none_or(|s| s.sensitivity.is_none()) => {
                return Err((
                    "it draws Sobol' indices and the study has no [sensitivity]".into(),
                    "add [sensitivity] with outputs = [...] to a Sobol'-sampled study".into(),
                ));
            }
            (PlotKind::Scatter, None) => {
                return Err((
                    "it draws sampled inputs against outputs and the study samples nothing".into(),
                    "make inputs distributions in [axes] with a [sample] table, or draw a `heatmap` of the grid".into(),
                ));
            }
            (PlotKind::Sensitivity | PlotKind::Scatter, Some(_)) => return Ok(()),
            _ => {}
        }
        match (self, &study.optimize) {
            (PlotKind::Optimum, None) => {
                return Err((
                    "it draws the optima of an [optimize] study".into(),
                    "add an [optimize] table, or remove `optimum`".into(),
                ));
            }
            (PlotKind::Optimum, Some(_)) if swept == 0 => {
                return Err((
                    "it draws the optimum against a swept axis and the study sweeps none".into(),
                    "sweep an input in [axes] (the optimisation runs at each of its values)".into(),
                ));
            }
            (PlotKind::Optimum, Some(_)) => return Ok(()),
            (PlotKind::Pareto, Some(o)) if o.pareto.is_none() => {
                return Err((
                    "in an [optimize] study it draws the trade-off curve, which the study does not ask for".into(),
                    "add pareto = { against = \"dlc\", points = 20 } to [optimize]".into(),
                ));
            }
            (PlotKind::Pareto, Some(_)) => return Ok(()),
            _ => {}
        }
        match self {
            PlotKind::FrfBodyAcc | PlotKind::FrfTyreLoad if study.output.frf.is_none() => Err((
                "it draws the frequency-response table, which the study does not write".into(),
                "set `frf = true` in [output]".into(),
            )),
            PlotKind::Heatmap if swept < 2 => {
                Err(("it needs two swept axes of two or more values each".into(), "sweep two inputs in [axes]".into()))
            }
            PlotKind::Heatmap => missing(study.model.spec().headline),
            PlotKind::Lines if swept == 0 => Err((
                "it draws columns against a swept axis and the study sweeps none".into(),
                "sweep an input in [axes]".into(),
            )),
            PlotKind::Lines if study.output.lines.is_empty() => missing(study.model.spec().headline),
            PlotKind::History if study.time.as_ref().is_none_or(|t| t.history.is_empty()) => Err((
                "it draws the histories of a time-domain study, which this study does not write".into(),
                "add [output] history = { points = [0] } to a [time] study".into(),
            )),
            PlotKind::Modes if study.model == ModelKind::FullCar => Ok(()),
            PlotKind::Modes if study.model != ModelKind::PitchPlane => Err((
                format!(
                    "it draws the modes of the pitch plane or the full car and the study's model is {}",
                    study.model
                ),
                "remove `modes` from [output] plots".into(),
            )),
            PlotKind::Modes => {
                missing(&["d_1"])?;
                missing(&["f_1"])
            }
            PlotKind::Nodes if swept == 0 => {
                Err(("it needs a swept axis".into(), "sweep `eta` or `rho` (best) in [axes]".into()))
            }
            PlotKind::Pareto if study.road.is_none() => {
                Err(("it draws road statistics and the study has no road".into(), "add a [road] table".into()))
            }
            PlotKind::Pareto => {
                missing(&["rms_body_acc_wk", "rms_body_acc"])?;
                missing(&["dlc", "rms_tyre_load"])
            }
            PlotKind::Layouts => {
                let layout_axis = study.axes.iter().any(|a| a.name == "layout");
                if !layout_axis {
                    return Err((
                        "it compares layouts and `layout` is not an axis".into(),
                        "sweep `layout` in [axes]".into(),
                    ));
                }
                for column in ["best_rms_body_acc_wk", "best_rms_tyre_load"] {
                    missing(&[column])?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// A heatmap of a chosen column, `{ heatmap = "rms_travel", x = "c", y = "k", levels = [0.01],
/// feasible = ["dlc <= 0.3"], best = "min" }` in `[output] plots`.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapSpec {
    /// The column coloured (an input or a computed output).
    pub column: String,
    /// The axis along x (default: the longer of the two longest swept, the later in file order).
    pub x: Option<String>,
    /// The axis along y.
    pub y: Option<String>,
    /// Contour levels of the column, labelled.
    pub levels: Vec<f64>,
    /// Constraints: the boundary of each drawn, the cells outside any of them shaded.
    pub feasible: Vec<Constraint>,
    /// Which point to mark as the best (within the feasible cells).
    pub best: Best,
}

/// The point a heatmap marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Best {
    /// The least value (the default).
    Min,
    /// The greatest value.
    Max,
    /// None.
    None,
}

impl HeatmapSpec {
    /// The keys of the table form, for the did-you-mean of an unknown key.
    pub const KEYS: [&'static str; 6] = super::keys::names(super::keys::HEATMAP);

    /// The file stem of its images (before any slice suffix).
    pub fn stem(&self) -> String {
        let mut stem = format!("heatmap-{}", self.column);
        for axis in [&self.x, &self.y].into_iter().flatten() {
            stem = format!("{stem}-{axis}");
        }
        stem
    }

    /// Whether `study` can draw it: `Err((why not, what to do))` when it cannot.
    pub fn suits(&self, study: &Study) -> Result<(), (String, String)> {
        if study.sample.is_some() {
            return Err(not_a_grid());
        }
        let schema = study.table();
        let numeric = |name: &str| -> Result<(), (String, String)> {
            let field = schema.fields.iter().find(|f| f.name == name);
            match field {
                Some(f)
                    if matches!(
                        f.kind,
                        crate::table::Kind::F64 | crate::table::Kind::U32 | crate::table::Kind::Bool
                    ) =>
                {
                    Ok(())
                }
                Some(_) => Err(crate::study::validate::label_refusal(study.model, name)
                    .unwrap_or_else(|| (format!("`{name}` is a label column"), "colour a numeric column".into()))),
                None if study.model.output_index(name).is_some() => {
                    Err((format!("the study does not compute `{name}`"), format!("add \"{name}\" to [output] columns")))
                }
                None => {
                    let names: Vec<&str> = schema.fields.iter().map(|f| f.name).collect();
                    let close = crate::study::validate::did_you_mean(name, &names)
                        .map(|c| format!("did you mean `{c}`? "))
                        .unwrap_or_default();
                    Err((
                        format!("`{}` is not a column of the study", crate::study::echo::short(name)),
                        format!("{close}name one of {}", names.join(", ")),
                    ))
                }
            }
        };
        numeric(&self.column)?;
        for c in &self.feasible {
            numeric(&c.column)?;
        }
        let swept: Vec<&str> = (0..study.dims.len())
            .filter(|&d| study.axes[study.dims[d][0]].values.len() > 1)
            .flat_map(|d| study.dims[d].iter().map(|&a| study.axes[a].name))
            .collect();
        if swept.len() < 2 {
            return Err((
                "it needs two swept axes of two or more values each".into(),
                "sweep two inputs in [axes]".into(),
            ));
        }
        let dim_of =
            |name: &str| (0..study.dims.len()).find(|&d| study.dims[d].iter().any(|&a| study.axes[a].name == name));
        for axis in [&self.x, &self.y].into_iter().flatten() {
            if !swept.contains(&axis.as_str()) {
                let axis = crate::study::echo::short(axis);
                return Err((format!("`{axis}` is not a swept axis"), format!("name one of {}", swept.join(", "))));
            }
        }
        if let (Some(x), Some(y)) = (&self.x, &self.y)
            && dim_of(x) == dim_of(y)
        {
            return Err((
                format!("`{x}` and `{y}` advance together (one zip group)"),
                "put two independent axes on x and y".into(),
            ));
        }
        Ok(())
    }
}

/// Why a heatmap cannot draw a sampled study, and what to draw instead.
fn not_a_grid() -> (String, String) {
    (
        "a heatmap needs a grid and the study's sampled inputs are scattered points".into(),
        "draw `scatter` (each sampled input against the outputs) or `pareto` instead, or sweep the inputs as list axes"
            .into(),
    )
}

/// The names of a study's sampled inputs, for messages.
fn sampled_names(study: &Study) -> String {
    study.sample.iter().flat_map(|s| &s.inputs).map(|s| s.name).collect::<Vec<_>>().join(", ")
}

impl fmt::Display for PlotKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    const QC: &str = "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\np_k = 8.0\n";

    fn refusal(text: &str) -> Option<String> {
        crate::study::from_text(Path::new("s.toml"), text).err().map(|e| e.to_string())
    }

    /// Each plot is refused for each study it cannot draw, with the reason, and accepted
    /// for one it can.
    #[test]
    fn plots_suit_their_studies() {
        let road = "[road]\nclass = \"C\"\nu = 20.0\n";
        let two_axes = "[axes]\nk = [2e4, 4e4]\nc_copt = [0.5, 1.0]\n";
        let cases = [
            (format!("{QC}k = 7e4\nc_copt = 1.0\n[output]\nplots = [\"nodes\"]\n"), Some("pitch_plane plot")),
            (
                format!("{QC}c_copt = 1.0\n[axes]\nk = [2e4, 4e4]\n[output]\nplots = [\"heatmap\"]\n"),
                Some("two swept axes"),
            ),
            (format!("{QC}{two_axes}{road}[output]\nplots = [\"heatmap\"]\n"), None),
            (format!("{QC}{two_axes}[output]\nplots = [\"heatmap\"]\n"), None),
            (
                format!("{QC}{two_axes}[output]\ncolumns = [\"c_opt\"]\nplots = [\"heatmap\"]\n"),
                Some("computes none of them"),
            ),
            (format!("{QC}{two_axes}[output]\nplots = [\"frf_body_acc\"]\n"), Some("frequency-response table")),
            (format!("{QC}{two_axes}[output]\nplots = [\"frf_body_acc\"]\nfrf = true\n"), None),
            (format!("{QC}{two_axes}{road}[output]\nplots = [\"pareto\"]\n"), None),
            (format!("{QC}{two_axes}{road}[output]\nplots = [\"layouts\"]\n"), Some("`layout` is not an axis")),
        ];
        for (text, refused) in cases {
            match (refusal(&text), refused) {
                (None, None) => {}
                (Some(e), Some(why)) => assert!(e.contains(why) && e.contains("output.plots"), "{e}\n{text}"),
                (got, want) => panic!("{got:?} instead of {want:?}\n{text}"),
            }
        }
    }

    /// A heatmap of a chosen column is refused at check time, at its line, for each thing that
    /// would stop it from being drawn.
    #[test]
    fn chosen_heatmaps_are_checked() {
        let base =
            format!("{QC}[axes]\nk = [2e4, 4e4]\nc = [500.0, 1000.0]\n[road]\nclass = \"C\"\nu = 20.0\n[output]\n");
        let plot = |entry: &str| format!("{base}plots = [\n  \"pareto\",\n  {entry},\n]\n");
        let cases = [
            (r#"{ heatmap = "rms_travel", x = "c", y = "k", levels = [0.01], feasible = ["dlc <= 0.3"] }"#, None),
            (r#"{ heatmap = "rms_travel" }"#, None),
            (r#"{ heatmap = "rms_travle" }"#, Some("did you mean `rms_travel`?")),
            (r#"{ heatmap = "comfort" }"#, Some("`comfort` is a label, not a number")),
            (r#"{ heatmap = "rms_travel", x = "b" }"#, Some("`b` is not a swept axis")),
            (r#"{ heatmap = "rms_travel", x = "c", y = "c" }"#, Some("advance together")),
            (r#"{ heatmap = "rms_travel", xaxis = "c" }"#, Some("unknown key `xaxis` in a heatmap")),
            (
                r#"{ heatmap = "rms_travel", feasible = ["dlc < 0.3"] }"#,
                Some("feasible expression \"dlc < 0.3\": expected `<=` or `>=`"),
            ),
            (r#"{ heatmap = "rms_travel", feasible = ["dlc <= 0.3 m"] }"#, Some("at character 12")),
            (
                r#"{ heatmap = "rms_travel", feasible = ["c_road_holding <= 3"] }"#,
                Some("does not compute `c_road_holding`"),
            ),
            (r#"{ heatmap = "rms_travel", levels = ["a"] }"#, Some("not a list of numbers")),
            (r#"{ heatmap = "rms_travel", best = "least" }"#, Some("\"min\" (default), \"max\" or \"none\"")),
            (r#"{ x = "c" }"#, Some("without `heatmap`")),
            ("3", Some("a integer among the plots")),
        ];
        for (entry, refused) in cases {
            let text = plot(entry);
            match (refusal(&text), refused) {
                (None, None) => {}
                (Some(e), Some(why)) => {
                    assert!(e.contains(why) && e.contains("output.plots") && e.contains("s.toml:16:"), "{e}\n{text}")
                }
                (got, want) => panic!("{got:?} instead of {want:?}\n{text}"),
            }
        }
        let sorted = format!("{base}summary_sort = \"rms_travle\"\n");
        assert!(refusal(&sorted).is_some_and(|e| e.contains("did you mean `rms_travel`?")));
        let sorted = format!("{base}columns = [\"dlc\"]\nsummary_sort = \"rms_travel\"\n");
        assert!(refusal(&sorted).is_some_and(|e| e.contains("add \"rms_travel\" to [output] columns")));
    }
}
