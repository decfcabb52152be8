//! The plots a study can ask for (`[output] plots`) and the studies each suits, so that a
//! study is refused at check time, not after its run, for a plot it cannot draw.

use super::Study;
use crate::models::geometry::Body;
use std::fmt;

mod heatmap;
mod line;

pub use heatmap::{Best, HeatmapSpec};
pub use line::{LineAxes, LineSpec};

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
    pub fn needs(self, study: &Study) -> Vec<Need<'static>> {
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

/// What a plot kind, or a chosen plot of `[output] plots` (a heatmap, a line plot), can need
/// of a study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need<'a> {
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
    /// A numeric column of the study's table: an input, or an output the study computes.
    Number(&'a str),
    /// The axis a plot's key names (`x = "c"`), swept over two or more values.
    SweptAxis(&'static str, &'a str),
    /// The axes two keys name, advancing independently: not one axis, not one zip group.
    Independent((&'static str, &'a str), (&'static str, &'a str)),
    /// At most this many values along the axis a key names, and what they are drawn as:
    /// (key, axis, most, `"curves"`).
    AtMost(&'static str, &'a str, usize, &'static str),
}

impl Need<'_> {
    /// `Err((why not, what to do))` when `study` lacks it.
    pub fn met(self, study: &Study) -> Result<(), (String, String)> {
        let geometry = study.model.geometry();
        match self {
            Need::Number(name) => numeric(study, name),
            Need::SweptAxis(..) | Need::Independent(..) | Need::AtMost(..) => self.met_by_axes(study),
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
        let swept = study.swept_dims().len();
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
                _ => {
                    let n = ["two", "three"].get(n - 2).map_or(n.to_string(), |w| w.to_string());
                    (
                        format!("it needs {n} swept axes of two or more values each"),
                        format!("sweep {n} inputs in [axes]"),
                    )
                }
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

impl Need<'_> {
    /// The needs of the axes a chosen plot names: `Err((why not, what to do))` when it lacks
    /// one.
    fn met_by_axes(self, study: &Study) -> Result<(), (String, String)> {
        let swept: Vec<&str> =
            study.swept_dims().into_iter().flat_map(|d| study.dims[d].iter().map(|&a| study.axes[a].name)).collect();
        match self {
            Need::SweptAxis(key, axis) if !swept.contains(&axis) => Err((
                format!("{key}: `{}` is not a swept axis", crate::study::echo::short(axis)),
                format!("name one of {}", swept.join(", ")),
            )),
            Need::Independent((k, a), (l, b)) if a == b => {
                Err((format!("{k} and {l} both name `{a}`"), "name two different swept axes".into()))
            }
            Need::Independent((k, a), (l, b)) if study.dim_of(a) == study.dim_of(b) => Err((
                format!("`{a}` and `{b}` advance together (one zip group)"),
                format!("put two independent axes on {k} and {l}"),
            )),
            Need::AtMost(key, axis, most, what) => match study.axes.iter().find(|a| a.name == axis) {
                Some(a) if a.values.len() > most as u64 => Err((
                    format!("{key}: `{axis}` has {} values and it draws at most {most} {what}", a.values.len()),
                    format!("put `{axis}` on x, or sweep it over at most {most} values"),
                )),
                _ => Ok(()),
            },
            _ => Ok(()),
        }
    }
}

/// `Err((why not, what to do))` unless `name` is a numeric column of the study's table (an
/// input, or an output it computes).
fn numeric(study: &Study, name: &str) -> Result<(), (String, String)> {
    use crate::table::Kind;
    let schema = study.table();
    match schema.fields.iter().find(|f| f.name == name) {
        Some(f) if matches!(f.kind, Kind::F64 | Kind::U32 | Kind::Bool) => Ok(()),
        Some(_) => Err(crate::study::validate::label_refusal(study.model, name)
            .unwrap_or_else(|| (format!("`{name}` is a label column"), "draw a numeric column".into()))),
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

/// Why a heatmap cannot draw a sampled study, and what to draw instead.
fn not_a_grid() -> (String, String) {
    (
        "it needs a grid and the study's sampled inputs are scattered points".into(),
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
    /// chosen heatmap (`heatmap of rms_travel`) and line plot (`line of dlc against u, by
    /// c`). Empty when it asks for none.
    pub fn plot_names(&self) -> Vec<String> {
        let kinds = self.output.plots.iter().map(|p| p.name().to_string());
        let heatmaps = self.output.heatmaps.iter().map(|h| format!("heatmap of {}", h.column));
        kinds.chain(heatmaps).chain(self.output.line_plots.iter().map(|l| l.describe(self))).collect()
    }

    /// The dimensions swept over two or more values, in file order.
    pub fn swept_dims(&self) -> Vec<usize> {
        (0..self.dims.len()).filter(|&d| self.axes[self.dims[d][0]].values.len() > 1).collect()
    }

    /// The dimension of the axis at position `axis` of [`Study::axes`].
    ///
    /// # Panics
    /// When `axis` is not a position of `axes`.
    pub fn dim_of_axis(&self, axis: usize) -> usize {
        self.dims.iter().position(|d| d.contains(&axis)).expect("every axis is in a dimension")
    }

    /// The dimension of the axis named `name`, if it is one.
    pub fn dim_of(&self, name: &str) -> Option<usize> {
        self.axes.iter().position(|a| a.name == name).map(|a| self.dim_of_axis(a))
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

    /// Each entry of `cases`, written into a study by `plot`, is accepted (None) or refused
    /// at `output.plots`' line 16 with its reason.
    fn refused_at_line_16(cases: &[(&str, Option<&str>)], plot: impl Fn(&str) -> String) {
        for &(entry, refused) in cases {
            let text = plot(entry);
            match (refusal(&text), refused) {
                (None, None) => {}
                (Some(e), Some(why)) => {
                    assert!(e.contains(why) && e.contains("output.plots") && e.contains("s.toml:16:"), "{e}\n{text}")
                }
                (got, want) => panic!("{got:?} instead of {want:?}\n{text}"),
            }
        }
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
            (r#"{ heatmap = "rms_travel", x = "c", y = "c" }"#, Some("x and y both name `c`")),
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
        refused_at_line_16(&cases, plot);
        let sorted = format!("{base}summary_sort = \"rms_travle\"\n");
        assert!(refusal(&sorted).is_some_and(|e| e.contains("did you mean `rms_travel`?")));
        let sorted = format!("{base}columns = [\"dlc\"]\nsummary_sort = \"rms_travel\"\n");
        assert!(refusal(&sorted).is_some_and(|e| e.contains("add \"rms_travel\" to [output] columns")));
    }

    /// A chosen line plot is refused at check time, at its line, for each key that would stop
    /// it from being drawn, with what to write instead.
    #[test]
    fn chosen_line_plots_are_checked() {
        let base = format!(
            "{QC}[axes]\nk = [2e4, 4e4]\nc = {{ linspace = [500.0, 4500.0, 9] }}\nu = [10.0, 20.0]\n[road]\nclass = \"C\"\n[output]\n"
        );
        let plot = |entry: &str| format!("{base}plots = [\n  \"pareto\",\n  {entry},\n]\n");
        let cases = [
            (r#"{ line = "rms_travel", x = "c", by = "k", panels = "u" }"#, None),
            (r#"{ line = "rms_travel" }"#, None),
            (r#"{ line = "k", x = "u" }"#, None),
            (r#"{ line = "rms_travle" }"#, Some("did you mean `rms_travel`?")),
            (r#"{ line = "comfort" }"#, Some("`comfort` is a label, not a number")),
            (r#"{ line = "rms_travel", x = "b" }"#, Some("x: `b` is not a swept axis")),
            (r#"{ line = "rms_travel", by = "m_s" }"#, Some("by: `m_s` is not a swept axis")),
            (r#"{ line = "rms_travel", x = "c", by = "c" }"#, Some("x and by both name `c`")),
            (r#"{ line = "rms_travel", by = "k", panels = "k" }"#, Some("by and panels both name `k`")),
            (r#"{ line = "rms_travel", by = "c" }"#, Some("by: `c` has 9 values and it draws at most 8 curves")),
            (
                r#"{ line = "rms_travel", panels = "c" }"#,
                Some("panels: `c` has 9 values and it draws at most 6 panels"),
            ),
            (
                r#"{ line = "rms_travel", bye = "k" }"#,
                Some("did you mean `by`? (a line plot takes line, x, by, panels)"),
            ),
            (r#"{ line = "rms_travel", colour = "k" }"#, Some("unknown key `colour` in a line plot")),
            (r#"{ line = 3 }"#, Some("line plot `line` is a integer")),
            (r#"{ line = "rms_travel", x = ["c"] }"#, Some("line plot `x` is a array")),
        ];
        refused_at_line_16(&cases, plot);
        // two axes of one zip group, three swept axes asked of two, one plot asked twice
        let zipped = format!(
            "{QC}[axes]\nk = [2e4, 4e4]\nc = [500.0, 1000.0]\n[grid]\nzip = [[\"k\", \"c\"]]\n[road]\nclass = \"C\"\nu = 20.0\n[output]\n"
        );
        let e =
            refusal(&format!("{zipped}plots = [{{ line = \"dlc\", x = \"k\", by = \"c\" }}]\n")).unwrap_or_default();
        assert!(e.contains("`k` and `c` advance together (one zip group)"), "{e}");
        let e = refusal(&format!("{zipped}plots = [{{ line = \"dlc\", by = \"c\" }}]\n")).unwrap_or_default();
        assert!(e.contains("it needs two swept axes"), "{e}");
        let twice = format!("{base}plots = [{{ line = \"dlc\", x = \"c\" }}, {{ line = \"dlc\", x = \"c\" }}]\n");
        assert!(refusal(&twice).is_some_and(|e| e.contains("the line plot of `dlc` against `c` is asked for twice")));
        let sampled = format!(
            "{QC}k = 3e4\n[axes]\nc = {{ uniform = [500.0, 1000.0] }}\n[sample]\nn = 8\n[road]\nclass = \"C\"\nu = 20.0\n[output]\nplots = [{{ line = \"dlc\" }}]\n"
        );
        assert!(refusal(&sampled).is_some_and(|e| e.contains("needs a grid")), "{:?}", refusal(&sampled));
    }
}
