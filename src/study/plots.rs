//! The plots a study can ask for (`[output] plots`) and the studies each suits, so that a
//! study is refused at check time, not after its run, for a plot it cannot draw.

use super::Study;
use super::expr::Constraint;
use crate::models::geometry::Body;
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

    /// What the plot needs of a study, in the order they are checked: the first one the
    /// study lacks is the reason it is refused. The plot's module in `src/plot/` draws
    /// what these promise; neither names a model (a model's body, families of columns and
    /// curves are its [`Geometry`](crate::models::geometry::Geometry)).
    pub fn needs(self, study: &Study) -> Vec<Need> {
        use Need::*;
        match self {
            PlotKind::FrfBodyAcc | PlotKind::FrfTyreLoad => vec![FrfCurves(self.name()), FrfTable],
            PlotKind::Heatmap => vec![Grid, Swept(2), Headline],
            PlotKind::Lines if study.output.lines.is_empty() => vec![Grid, Swept(1), Headline],
            PlotKind::Lines => vec![Grid, Swept(1)],
            PlotKind::Nodes => vec![Curves, Car(Body::RigidAxles), Swept(1)],
            // an optimisation's trade-off curve, or comfort against road holding of the rows
            PlotKind::Pareto if study.optimize.is_some() => vec![TradeOff],
            PlotKind::Pareto => vec![Road, Comfort, RoadHolding],
            PlotKind::FreeOscillation => vec![Car(Body::RigidAxles)],
            PlotKind::Layouts => {
                vec![Curves, Axis("layout"), AnyColumn(&["best_rms_body_acc_wk"]), AnyColumn(&["best_rms_tyre_load"])]
            }
            // the bars of the model's undamped modes, or the rigid axles' side view from
            // their columns
            PlotKind::Modes if study.model.geometry().modes.is_some() => vec![],
            PlotKind::Modes => vec![ModeShapes, AnyColumn(&["d_1"]), AnyColumn(&["f_1"])],
            PlotKind::Optimum => vec![Optimize, Swept(1)],
            PlotKind::Sensitivity => vec![Sensitivity],
            PlotKind::Scatter => vec![Sample],
            PlotKind::History => vec![Histories],
        }
    }

    /// Whether `study` can draw the plot: `Err((why not, what to do))` when it cannot. What
    /// only the results can tell (a column that does not vary) is left to drawing.
    pub fn suits(self, study: &Study) -> Result<(), (String, String)> {
        self.needs(study).into_iter().try_for_each(|need| need.met(study))
    }

    /// Every plot `study` can draw (`check` lists those it does not ask for).
    pub fn suited(study: &Study) -> Vec<PlotKind> {
        Self::ALL.into_iter().filter(|p| p.suits(study).is_ok()).collect()
    }
}

/// What a plot kind can need of a study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    /// A grid: list axes, no sampled inputs.
    Grid,
    /// Curves along list axes: no sampled inputs.
    Curves,
    /// Sampled inputs (`[sample]`).
    Sample,
    /// `[sensitivity]`.
    Sensitivity,
    /// `[optimize]`.
    Optimize,
    /// `[optimize] pareto`, the trade-off curve.
    TradeOff,
    /// This many swept axes (of two or more values each).
    Swept(usize),
    /// The frequency-response table (`[output] frf = true`).
    FrfTable,
    /// The model's curves of the named frequency-response plot.
    FrfCurves(&'static str),
    /// A `[road]`.
    Road,
    /// One of these columns, computed.
    AnyColumn(&'static [&'static str]),
    /// One of the model's headline columns, computed.
    Headline,
    /// One of the model's comfort columns, computed.
    Comfort,
    /// Every column of one of the model's road-holding families, computed.
    RoadHolding,
    /// The model's body.
    Car(Body),
    /// Mode shapes: the model's undamped modes as bars, or two rigid axles.
    ModeShapes,
    /// An axis of that name.
    Axis(&'static str),
    /// Time histories (`[output] history` of a `[time]` study).
    Histories,
}

impl Need {
    /// `Err((why not, what to do))` when `study` lacks it.
    pub fn met(self, study: &Study) -> Result<(), (String, String)> {
        let geometry = study.model.geometry();
        match self {
            Need::AnyColumn(names) => computes_one(study, names),
            Need::Headline => computes_one(study, study.model.spec().headline),
            Need::Comfort => computes_one(study, geometry.comfort),
            Need::RoadHolding => computes_road_holding(study),
            Need::FrfCurves(_) | Need::Car(_) | Need::ModeShapes => self.met_by_model(study),
            _ => self.met_by_study(study),
        }
    }

    /// The needs of the study file's tables: `Err((why not, what to do))` when it lacks one.
    fn met_by_study(self, study: &Study) -> Result<(), (String, String)> {
        let swept = (0..study.dims.len()).filter(|&d| study.axes[study.dims[d][0]].values.len() > 1).count();
        let fail = |why: &str, fix: &str| Err((why.to_string(), fix.to_string()));
        match self {
            Need::Grid if study.sample.is_some() => Err(not_a_grid()),
            Need::Curves if study.sample.is_some() => Err((
                format!("it draws curves along list axes and the study's {} are sampled", sampled_names(study)),
                "draw `scatter` (the sampled inputs against the outputs) or `pareto` instead".into(),
            )),
            Need::Sample if study.sample.is_none() => fail(
                "it draws sampled inputs against outputs and the study samples nothing",
                "make inputs distributions in [axes] with a [sample] table, or draw a `heatmap` of the grid",
            ),
            Need::Sensitivity if study.sample.as_ref().is_none_or(|s| s.sensitivity.is_none()) => fail(
                "it draws Sobol' indices and the study has no [sensitivity]",
                "add [sensitivity] with outputs = [...] to a Sobol'-sampled study",
            ),
            Need::Optimize if study.optimize.is_none() => {
                fail("it draws the optima of an [optimize] study", "add an [optimize] table, or remove `optimum`")
            }
            Need::TradeOff if study.optimize.as_ref().is_none_or(|o| o.pareto.is_none()) => fail(
                "in an [optimize] study it draws the trade-off curve, which the study does not ask for",
                "add pareto = { against = \"dlc\", points = 20 } to [optimize]",
            ),
            Need::Swept(n) if swept < n => Err(match n {
                1 => (
                    "it draws columns against a swept axis and the study sweeps none".into(),
                    "sweep an input in [axes]".into(),
                ),
                _ => ("it needs two swept axes of two or more values each".into(), "sweep two inputs in [axes]".into()),
            }),
            Need::FrfTable if study.output.frf.is_none() => fail(
                "it draws the frequency-response table, which the study does not write",
                "set `frf = true` in [output]",
            ),
            Need::Road if study.road.is_none() => {
                fail("it draws road statistics and the study has no road", "add a [road] table")
            }
            Need::Axis(name) if !study.axes.iter().any(|a| a.name == name) => {
                Err((format!("it compares {name}s and `{name}` is not an axis"), format!("sweep `{name}` in [axes]")))
            }
            Need::Histories if study.time.as_ref().is_none_or(|t| t.history.is_empty()) => fail(
                "it draws the histories of a time-domain study, which this study does not write",
                "add [output] history = { points = [0] } to a [time] study",
            ),
            _ => Ok(()),
        }
    }

    /// The needs of the model's geometry: `Err((why not, what to do))` when it lacks one.
    fn met_by_model(self, study: &Study) -> Result<(), (String, String)> {
        let geometry = study.model.geometry();
        match self {
            Need::FrfCurves(plot) if geometry.frf(plot).is_none() || study.model.spec().frf.is_empty() => Err((
                format!("the study's model ({}) writes no frequency-response table to draw it from", study.model),
                format!("remove `{plot}` from [output] plots"),
            )),
            Need::Car(body) if geometry.body != body => Err((
                format!(
                    "it draws {} and the study's model ({}) is {}",
                    body.describe(),
                    study.model,
                    geometry.body.describe()
                ),
                "remove it from [output] plots".into(),
            )),
            Need::ModeShapes if geometry.modes.is_none() && geometry.body != Body::RigidAxles => Err((
                format!("it draws mode shapes and the study's model ({}) has none to draw", study.model),
                "remove `modes` from [output] plots".into(),
            )),
            _ => Ok(()),
        }
    }
}

/// Whether the study computes a column of that name (`[output] columns`).
fn computes(study: &Study, name: &str) -> bool {
    study.output.columns.iter().any(|&c| study.model.outputs()[c].name == name)
}

/// `Err((why not, what to do))` unless the study computes one of `names` (an empty list: the
/// model has none of the columns the plot draws).
fn computes_one(study: &Study, names: &[&str]) -> Result<(), (String, String)> {
    match names.first() {
        _ if names.iter().any(|n| computes(study, n)) => Ok(()),
        Some(first) => Err((
            format!("it draws {} and the study computes none of them", names.join(" or ")),
            format!("add {first} to [output] columns"),
        )),
        None => Err((
            format!("it draws columns the study's model ({}) does not have", study.model),
            "remove it from [output] plots".into(),
        )),
    }
}

/// `Err((why not, what to do))` unless the study computes every column of one of the model's
/// road-holding families.
fn computes_road_holding(study: &Study) -> Result<(), (String, String)> {
    let geometry = study.model.geometry();
    match geometry.road_holding.iter().find(|f| f.iter().all(|n| computes(study, n))) {
        Some(_) => Ok(()),
        None if geometry.road_holding.is_empty() => computes_one(study, &[]),
        None => {
            let families: Vec<String> = geometry.road_holding.iter().map(|f| f.join(" and ")).collect();
            Err((
                format!("it draws road holding ({}) and the study computes it not", families.join(", or ")),
                format!("add {} to [output] columns", geometry.road_holding[0].join(", ")),
            ))
        }
    }
}

/// How a message names a body.
trait Describe {
    fn describe(self) -> &'static str;
}

impl Describe for Body {
    fn describe(self) -> &'static str {
        match self {
            Body::Corner => "one corner",
            Body::RigidAxles => "two axles on rigid tyres",
            Body::TwoAxles => "two axles on tyres",
            Body::FourCorners => "four corners",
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

impl Study {
    /// The plots the study asks for, named as `check` lists them: the kinds, then each
    /// chosen heatmap (`heatmap of rms_travel`). Empty when it asks for none.
    pub fn plot_names(&self) -> Vec<String> {
        let kinds = self.output.plots.iter().map(|p| p.name().to_string());
        kinds.chain(self.output.heatmaps.iter().map(|h| format!("heatmap of {}", h.column))).collect()
    }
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
            (format!("{QC}k = 7e4\nc_copt = 1.0\n[output]\nplots = [\"nodes\"]\n"), Some("two axles on rigid tyres")),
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
