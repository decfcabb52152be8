//! `[output]`: the columns, the plots (each suiting the study), the frequency-response table,
//! the peak band and the terminal summary.

use super::*;
use crate::study::expr::Constraint;
use crate::study::{Best, HeatmapSpec, LineSpec};

/// The entries of `[output] plots`.
#[derive(Default)]
struct Plots {
    /// The plots named.
    kinds: Vec<PlotKind>,
    /// The chosen heatmaps.
    heatmaps: Vec<HeatmapSpec>,
    /// The chosen line plots.
    line_plots: Vec<LineSpec>,
    /// The outputs of the scatter matrix.
    scatter: Vec<usize>,
    /// The outputs of the lines plot.
    lines: Vec<usize>,
}

/// What `[output]` is checked against: the rest of the study.
#[derive(Clone, Copy)]
pub(super) struct OutputContext<'a> {
    /// The study has a road.
    pub road: bool,
    /// Its points.
    pub points: u64,
    /// It uses a layout other than the chapter's.
    pub general_layout: bool,
    /// Outputs computed whatever `[output]` asks (an optimisation's).
    pub required: &'a [usize],
    /// Its axes.
    pub axes: &'a [Axis],
    /// It is an optimisation.
    pub optimizing: bool,
}

/// Where each plot of `[output] plots` that was accepted is written: the named plots (with
/// the scatter and lines tables, in the order of [`Output::plots`]) and the heatmap tables.
#[derive(Default)]
pub(super) struct PlotSpans {
    pub named: Vec<std::ops::Range<usize>>,
    pub heatmaps: Vec<std::ops::Range<usize>>,
    pub line_plots: Vec<std::ops::Range<usize>>,
}

impl Validator<'_> {
    /// `[output]`, each key and each entry of its lists checked on its own: what is refused
    /// is left out (or its default), its error kept.
    pub(super) fn output(
        &self,
        model: ModelKind,
        raw: Option<&Spanned<RawOutput>>,
        cx: OutputContext<'_>,
    ) -> (Output, PlotSpans) {
        let mut columns = match raw.and_then(|r| r.get_ref().columns.as_ref()) {
            None => self.default_columns(model, cx),
            Some(list) => list.get_ref().iter().filter_map(|name| self.kept(self.column(model, name, cx))).collect(),
        };
        columns.extend(cx.required);
        columns.sort_unstable();
        columns.dedup();
        let mut output = Output {
            columns,
            plots: Vec::new(),
            heatmaps: Vec::new(),
            line_plots: Vec::new(),
            scatter: Vec::new(),
            lines: Vec::new(),
            summary_sort: None,
            feasible: Vec::new(),
            pareto: None,
            cloud: None,
            frf: None,
            peak_band: DEFAULT_PEAK_BAND,
            summary: Vec::new(),
            reference: Vec::new(),
        };
        let Some(raw) = raw else { return (output, PlotSpans::default()) };
        let r = raw.get_ref();
        let columns = &output.columns;
        let (plots, spans) = self.plots(model, r.plots.as_ref(), columns);
        output.frf = self.kept(self.frf(r)).flatten();
        output.peak_band = self
            .kept(self.pair(r.peak_band.as_ref(), "output.peak_band", DEFAULT_PEAK_BAND))
            .unwrap_or(DEFAULT_PEAK_BAND);
        let summary = r.summary.as_ref().map(|l| l.get_ref().as_slice()).unwrap_or_default();
        output.summary = summary.iter().filter_map(|s| self.kept(self.summary_column(model, s))).collect();
        output.reference = self.reference(r, &output.summary, cx.points);
        output.summary_sort = self.kept(self.summary_sort(model, r, columns)).flatten();
        output.feasible = self.feasible(model, r.feasible.as_ref(), columns);
        output.pareto =
            r.pareto.as_ref().and_then(|p| self.kept(self.pareto_column(model, p, columns, cx.axes, cx.optimizing)));
        output.cloud = self.kept(self.cloud(r, cx.optimizing && plots.kinds.contains(&PlotKind::Pareto))).flatten();
        (output.plots, output.heatmaps, output.line_plots) = (plots.kinds, plots.heatmaps, plots.line_plots);
        (output.scatter, output.lines) = (plots.scatter, plots.lines);
        (output, spans)
    }

    /// The columns of a study that names none: every one that is not on request (and that
    /// the study can compute).
    fn default_columns(&self, model: ModelKind, cx: OutputContext<'_>) -> Vec<usize> {
        let plain_only = |c: usize| cx.general_layout && model.plain_only().contains(&model.outputs()[c].name);
        (0..model.outputs().len())
            .filter(|&c| {
                !model.outputs()[c].on_request && (cx.road || !model.outputs()[c].needs_road) && !plain_only(c)
            })
            .collect()
    }

    /// One name of `[output] columns`.
    fn column(&self, model: ModelKind, name: &Spanned<String>, cx: OutputContext<'_>) -> Result<usize, StudyError> {
        let Some(c) = model.output_index(name.get_ref()) else {
            let names: Vec<&str> = model.outputs().iter().map(|c| c.name).collect();
            let close = close_name(name.get_ref(), &names).map(|c| format!("did you mean `{c}`? ")).unwrap_or_default();
            return self.err(
                name.span(),
                "output.columns",
                format!("`{}` is not an output of {model}", echo::short(name.get_ref())),
                format!("{close}one of {}", names.join(", ")),
            );
        };
        if model.outputs()[c].needs_road && !cx.road {
            return self.err(
                name.span(),
                "output.columns",
                format!("`{}` needs a random road", echo::short(name.get_ref())),
                "add a [road] table (class or B, and u)",
            );
        }
        if cx.general_layout && model.plain_only().contains(&model.outputs()[c].name) {
            return self.err(
                name.span(),
                "output.columns",
                format!("`{}` is defined for the chapter's k | c | b layout only", name.get_ref()),
                "remove it, or run the other layouts in a study of their own",
            );
        }
        Ok(c)
    }

    /// `[output] frf`, `frf_band` and `frf_points`: the table's band and frequencies.
    fn frf(&self, r: &RawOutput) -> Result<Option<(f64, f64, usize)>, StudyError> {
        if r.frf.as_ref().is_none_or(|f| !*f.get_ref()) {
            return Ok(None);
        }
        let band = self.kept(self.pair(r.frf_band.as_ref(), "output.frf_band", DEFAULT_PEAK_BAND));
        let n = match &r.frf_points {
            None => 400,
            Some(p) if (2..=MAX_FREQUENCIES).contains(p.get_ref()) => *p.get_ref() as usize,
            Some(p) => {
                return self.err(
                    p.span(),
                    "output.frf_points",
                    format!("{} frequencies", p.get_ref()),
                    format!("an integer from 2 to {MAX_FREQUENCIES} (default 400)"),
                );
            }
        };
        Ok(band.map(|band| (band.0, band.1, n)))
    }

    /// One name of `[output] summary`.
    fn summary_column(&self, model: ModelKind, s: &Spanned<String>) -> Result<String, StudyError> {
        if model.input_index(s.get_ref()).is_none() && model.output_index(s.get_ref()).is_none() {
            return self.err(
                s.span(),
                "output.summary",
                format!("`{}` is not a column of {model}", echo::short(s.get_ref())),
                column_hint(model, s.get_ref()),
            );
        }
        Ok(s.get_ref().clone())
    }

    /// `[output.reference]`: one published value per point of each summary column (`points`
    /// 0: the count is unknown, not checked).
    fn reference(&self, r: &RawOutput, summary: &[String], points: u64) -> Vec<(String, Vec<f64>)> {
        let mut reference = Vec::new();
        for (key, values) in r.reference.as_ref().map(|t| t.get_ref().iter()).into_iter().flatten() {
            if !summary.contains(key.get_ref()) {
                if !self.refused("output.summary") {
                    self.keep(self.err(
                        key.span(),
                        "output.reference",
                        format!("`{}` is not in output.summary", echo::short(key.get_ref())),
                        "reference values are printed beside summary columns: list the column in summary",
                    ));
                }
                continue;
            }
            if points > 0 && values.get_ref().len() as u64 != points {
                self.keep(self.err(
                    values.span(),
                    &format!("output.reference.{}", echo::short(key.get_ref())),
                    format!("{} values for {points} points", values.get_ref().len()),
                    "give one published value per grid point",
                ));
                continue;
            }
            reference.push((key.get_ref().clone(), values.get_ref().clone()));
        }
        reference
    }

    /// `[output] summary_sort`: an input, or an output the study computes.
    fn summary_sort(&self, model: ModelKind, r: &RawOutput, columns: &[usize]) -> Result<Option<String>, StudyError> {
        match &r.summary_sort {
            None => Ok(None),
            Some(s) if model.input_index(s.get_ref()).is_some() => Ok(Some(s.get_ref().clone())),
            Some(s) if model.output_index(s.get_ref()).is_some_and(|c| columns.contains(&c)) => {
                Ok(Some(s.get_ref().clone()))
            }
            Some(s) if model.output_index(s.get_ref()).is_some() => {
                let name = s.get_ref();
                self.err(
                    s.span(),
                    "output.summary_sort",
                    format!("the study does not compute `{name}`"),
                    format!("add \"{name}\" to [output] columns"),
                )
            }
            Some(s) => self.err(
                s.span(),
                "output.summary_sort",
                format!("`{}` is not a column of {model}", echo::short(s.get_ref())),
                column_hint(model, s.get_ref()),
            ),
        }
    }

    /// `[output] cloud`, which only the trade-off plot of an optimisation draws.
    fn cloud(&self, r: &RawOutput, trade_off: bool) -> Result<Option<String>, StudyError> {
        match &r.cloud {
            None => Ok(None),
            Some(c) if !is_valid_name(c.get_ref()) => self.err(
                c.span(),
                "output.cloud",
                format!("{} is not a study name", echo::quoted(c.get_ref())),
                "name a grid study whose output folder sits beside this one's, e.g. cloud = \"damper-map\"",
            ),
            Some(c) if !trade_off => self.err(
                c.span(),
                "output.cloud",
                "only the trade-off plot of an [optimize] study draws a cloud",
                "add pareto = { ... } to [optimize] and \"pareto\" to [output] plots, or remove `cloud`",
            ),
            Some(c) => Ok(Some(c.get_ref().clone())),
        }
    }

    /// `[output] feasible`: bounds `column <= number` or `column >= number` on inputs or on
    /// outputs the study computes (`columns`), never on a label (each refused at its line).
    fn feasible(
        &self,
        model: ModelKind,
        list: Option<&Spanned<Vec<Spanned<String>>>>,
        columns: &[usize],
    ) -> Vec<Constraint> {
        let entries = list.map(|l| l.get_ref().as_slice()).unwrap_or_default();
        entries.iter().filter_map(|entry| self.kept(self.feasible_bound(model, entry, columns))).collect()
    }

    /// One bound of `[output] feasible`.
    fn feasible_bound(
        &self,
        model: ModelKind,
        entry: &Spanned<String>,
        columns: &[usize],
    ) -> Result<Constraint, StudyError> {
        let (text, span) = (entry.get_ref(), entry.span());
        let c = match Constraint::parse(text) {
            Ok(c) => c,
            Err(e) => {
                return self.err(
                    span,
                    "output.feasible",
                    format!("expression {}: {e}", echo::quoted(text)),
                    "write `column <= number` or `column >= number`, e.g. \"rms_travel <= 0.01\"",
                );
            }
        };
        if let Some((problem, hint)) = label_refusal(model, &c.column) {
            return self.err(span, "output.feasible", format!("expression {}: {problem}", echo::quoted(text)), hint);
        }
        match (model.input_index(&c.column), model.output_index(&c.column)) {
            (Some(_), _) => {}
            (None, Some(o)) if columns.contains(&o) => {}
            (None, Some(_)) => {
                return self.err(
                    span,
                    "output.feasible",
                    format!("expression {}: the study does not compute `{}`", echo::quoted(text), c.column),
                    format!("add \"{}\" to [output] columns", c.column),
                );
            }
            (None, None) => {
                let hint = column_hint(model, &c.column);
                return self.err(
                    span,
                    "output.feasible",
                    format!(
                        "expression {}: `{}` is not a column of {model}",
                        echo::quoted(text),
                        echo::short(&c.column)
                    ),
                    hint,
                );
            }
        }
        Ok(c)
    }

    /// `[output] pareto = { columns = [two outputs], by = [axes] }`.
    fn pareto_column(
        &self,
        model: ModelKind,
        raw: &Spanned<raw::RawParetoColumn>,
        computed: &[usize],
        axes: &[Axis],
        optimizing: bool,
    ) -> Result<crate::study::ParetoColumn, StudyError> {
        if optimizing {
            return self.err(
                raw.span(),
                "output.pareto",
                "an [optimize] study has no grid to filter",
                "for its exact front, use pareto = { against = \"...\", points = N } in [optimize]",
            );
        }
        let r = raw.get_ref();
        let names = r.columns.get_ref();
        if names.len() != 2 {
            return self.err(
                r.columns.span(),
                "output.pareto.columns",
                format!("{} column{} named, two needed", names.len(), if names.len() == 1 { "" } else { "s" }),
                "name two outputs, both minimised, e.g. columns = [\"rms_body_acc_wk\", \"dlc\"]",
            );
        }
        let columns =
            [self.pareto_output(model, &names[0], computed)?, self.pareto_output(model, &names[1], computed)?];
        if columns[0] == columns[1] {
            return self.err(
                r.columns.span(),
                "output.pareto.columns",
                "the same column twice",
                "name two different outputs",
            );
        }
        let by = r.by.as_ref().map(|b| b.get_ref().as_slice()).unwrap_or_default();
        let by = by.iter().map(|name| self.pareto_group(name, axes)).collect::<Result<_, _>>()?;
        Ok(crate::study::ParetoColumn { columns, by })
    }

    /// One of `[output] pareto`'s two columns: a numeric output the study computes.
    fn pareto_output(&self, model: ModelKind, name: &Spanned<String>, computed: &[usize]) -> Result<usize, StudyError> {
        let (text, key) = (name.get_ref(), "output.pareto.columns");
        match model.output_index(text) {
            Some(c) if computed.contains(&c) && model.outputs()[c].kind == Kind::F64 => Ok(c),
            Some(c) if computed.contains(&c) => {
                self.err(name.span(), key, format!("`{}` is not a number", echo::short(text)), "name numeric outputs")
            }
            Some(_) => self.err(
                name.span(),
                key,
                format!("the study does not compute `{text}`"),
                format!("add \"{text}\" to [output] columns"),
            ),
            None => self.err(
                name.span(),
                key,
                format!("`{}` is not an output of {model}", echo::short(text)),
                column_hint(model, text),
            ),
        }
    }

    /// One axis of `[output] pareto`'s `by`, as its input's position.
    fn pareto_group(&self, name: &Spanned<String>, axes: &[Axis]) -> Result<usize, StudyError> {
        match axes.iter().find(|a| a.name == name.get_ref()) {
            Some(a) => Ok(a.input),
            None => {
                let names: Vec<&str> = axes.iter().map(|a| a.name).collect();
                self.err(
                    name.span(),
                    "output.pareto.by",
                    format!("`{}` is not an axis of the study", echo::short(name.get_ref())),
                    format!("name axes whose values make the groups (axes: {})", names.join(", ")),
                )
            }
        }
    }

    pub(super) fn pair(
        &self,
        value: Option<&Spanned<Vec<f64>>>,
        key: &str,
        default: (f64, f64),
    ) -> Result<(f64, f64), StudyError> {
        match value {
            None => Ok(default),
            Some(v) => {
                let problem = match v.get_ref().as_slice() {
                    &[lo, hi] => match band_problem(lo, hi) {
                        None => return Ok((lo, hi)),
                        Some(problem) => problem,
                    },
                    other => format!("a band is two frequencies [f_lo, f_hi], not {} values", other.len()),
                };
                self.err(
                    v.span(),
                    key,
                    problem,
                    format!("[f_lo, f_hi] in Hz with 0 < f_lo < f_hi (default {default:?})"),
                )
            }
        }
    }

    /// The entries of `[output] plots`: names of plots, and tables of chosen heatmaps, line
    /// plots, scatter matrices and lines plots (each refused at its line, the others read
    /// on), with where each accepted one is written.
    fn plots(
        &self,
        model: ModelKind,
        raw: Option<&Spanned<Vec<Spanned<toml::Value>>>>,
        columns: &[usize],
    ) -> (Plots, PlotSpans) {
        let mut plots = Plots::default();
        let mut spans = PlotSpans::default();
        for entry in raw.map(|l| l.get_ref().as_slice()).unwrap_or_default() {
            let span = entry.span();
            let plot = match entry.get_ref() {
                toml::Value::String(name) => self.plot_name(name, span.clone()),
                toml::Value::Table(table) if table.contains_key("scatter") => self
                    .chosen_outputs(model, span.clone(), table, columns, "scatter", 4)
                    .map(|c| (PlotKind::Scatter, Some(c))),
                toml::Value::Table(table) if table.contains_key("lines") => self
                    .chosen_outputs(model, span.clone(), table, columns, "lines", 6)
                    .map(|c| (PlotKind::Lines, Some(c))),
                toml::Value::Table(table) if table.contains_key("line") => {
                    if let Some(line) = self.kept(self.line_plot(span.clone(), table)) {
                        plots.line_plots.push(line);
                        spans.line_plots.push(span);
                    }
                    continue;
                }
                toml::Value::Table(table) => {
                    if let Some(heatmap) = self.kept(self.heatmap(span.clone(), table)) {
                        plots.heatmaps.push(heatmap);
                        spans.heatmaps.push(span);
                    }
                    continue;
                }
                other => self.err(
                    span.clone(),
                    "output.plots",
                    format!("a {} among the plots", other.type_str()),
                    "name a plot (\"heatmap\", \"pareto\", ...) or give a table { heatmap = \"column\", x = \"axis\", y = \"axis\" }",
                ),
            };
            let Some((kind, chosen)) = self.kept(plot) else { continue };
            match (kind, chosen) {
                (PlotKind::Scatter, Some(c)) => plots.scatter = c,
                (PlotKind::Lines, Some(c)) => plots.lines = c,
                _ => {}
            }
            plots.kinds.push(kind);
            spans.named.push(span);
        }
        (plots, spans)
    }

    /// A plot named in `[output] plots`.
    fn plot_name(
        &self,
        name: &str,
        span: std::ops::Range<usize>,
    ) -> Result<(PlotKind, Option<Vec<usize>>), StudyError> {
        let Some(kind) = PlotKind::parse(name) else {
            let names: Vec<&str> = PlotKind::ALL.iter().map(|k| k.name()).collect();
            let hint = match did_you_mean(name, &names) {
                Some(close) => {
                    format!(
                        "did you mean `{close}`? (one of {}, or a table {{ heatmap = \"column\" }})",
                        names.join(", ")
                    )
                }
                None => format!(
                    "one of {}, or a table {{ heatmap = \"column\", x = \"axis\", y = \"axis\" }}",
                    names.join(", ")
                ),
            };
            return self.err(span, "output.plots", format!("unknown plot {}", echo::quoted(name)), hint);
        };
        Ok((kind, None))
    }

    /// `{ scatter = ["output", ...] }` or `{ lines = [...] }`: the outputs a scatter matrix or
    /// the lines plot draws (one to `most`, numeric, computed by the study).
    fn chosen_outputs(
        &self,
        model: ModelKind,
        span: std::ops::Range<usize>,
        table: &toml::Table,
        columns: &[usize],
        plot: &str,
        most: usize,
    ) -> Result<Vec<usize>, StudyError> {
        let key = "output.plots";
        let hint = format!("{{ {plot} = [\"rms_body_acc_wk\", \"dlc\"] }}: one to {most} computed numeric outputs");
        if table.len() != 1 {
            return self.err(span, key, format!("a {plot} table has one key, `{plot}`"), hint);
        }
        let Some(names) = table[plot].as_array().filter(|a| (1..=most).contains(&a.len())) else {
            return self.err(span, key, format!("`{plot}` is not a list of one to {most} outputs"), hint);
        };
        let mut chosen = Vec::new();
        for name in names {
            let Some(name) = name.as_str() else {
                return self.err(span, key, format!("`{plot}` holds a non-string"), hint);
            };
            let Some(c) = model.output_index(name) else {
                let valid: Vec<&str> = model.outputs().iter().map(|o| o.name).collect();
                let close = close_name(name, &valid).map(|c| format!("did you mean `{c}`? ")).unwrap_or_default();
                return self.err(
                    span,
                    key,
                    format!("`{}` is not an output of {model}", echo::short(name)),
                    format!("{close}{hint}"),
                );
            };
            if model.outputs()[c].kind != Kind::F64 {
                return self.err(span, key, format!("`{name}` is not a number"), hint);
            }
            if !columns.contains(&c) {
                return self.err(
                    span,
                    key,
                    format!("the study does not compute `{name}`"),
                    format!("add \"{name}\" to [output] columns"),
                );
            }
            chosen.push(c);
        }
        Ok(chosen)
    }

    /// The keys of a chosen plot's table (`what`: "heatmap", "line plot"), each one it takes.
    fn plot_keys(
        &self,
        span: std::ops::Range<usize>,
        table: &toml::Table,
        what: &str,
        keys: &[&str],
    ) -> Result<(), StudyError> {
        let Some(k) = table.keys().find(|k| !keys.contains(&k.as_str())) else { return Ok(()) };
        let takes = format!("a {what} takes {}", keys.join(", "));
        let hint = match did_you_mean(k, keys) {
            Some(close) => format!("did you mean `{close}`? ({takes})"),
            None => takes,
        };
        self.err(span, "output.plots", format!("unknown key `{}` in a {what}", echo::short(k)), hint)
    }

    /// The name a chosen plot's key gives (a column or an axis), if given.
    fn plot_text(
        &self,
        span: std::ops::Range<usize>,
        table: &toml::Table,
        what: &str,
        name: &str,
    ) -> Result<Option<String>, StudyError> {
        match table.get(name) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => self.err(
                span,
                "output.plots",
                format!("{what} `{name}` is a {}", v.type_str()),
                "give a column or axis name as a string",
            ),
        }
    }

    /// `{ line = "column", x = "axis", by = "axis", panels = "axis" }`.
    fn line_plot(&self, span: std::ops::Range<usize>, table: &toml::Table) -> Result<LineSpec, StudyError> {
        self.plot_keys(span.clone(), table, "line plot", &LineSpec::KEYS)?;
        let text = |name: &str| self.plot_text(span.clone(), table, "line plot", name);
        let column = text("line")?.unwrap_or_default();
        Ok(LineSpec { column, x: text("x")?, by: text("by")?, panels: text("panels")? })
    }

    /// `{ heatmap = "column", x = "axis", y = "axis", levels = [...], feasible = [...], best = "min" }`.
    fn heatmap(&self, span: std::ops::Range<usize>, table: &toml::Table) -> Result<HeatmapSpec, StudyError> {
        let key = "output.plots";
        self.plot_keys(span.clone(), table, "heatmap", &HeatmapSpec::KEYS)?;
        let text = |name: &str| self.plot_text(span.clone(), table, "heatmap", name);
        let Some(column) = text("heatmap")? else {
            return self.err(
                span,
                key,
                "a table among the plots without `heatmap`",
                "give the column to colour: { heatmap = \"rms_travel\", x = \"c\", y = \"k\" }, or to draw: { line = \"rms_travel\", x = \"u\" }",
            );
        };
        let numbers =
            |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).filter(|x| x.is_finite());
        let levels = match table.get("levels") {
            None => Vec::new(),
            Some(toml::Value::Array(a)) if a.iter().all(|v| numbers(v).is_some()) => {
                a.iter().filter_map(numbers).collect()
            }
            Some(_) => {
                return self.err(
                    span,
                    key,
                    "heatmap `levels` is not a list of numbers",
                    "give the contour levels, e.g. levels = [0.005, 0.01]",
                );
            }
        };
        let feasible = self.heatmap_feasible(span.clone(), table.get("feasible"))?;
        let best = match text("best")?.as_deref() {
            None | Some("min") => Best::Min,
            Some("max") => Best::Max,
            Some("none") => Best::None,
            Some(other) => {
                return self.err(
                    span,
                    key,
                    format!("heatmap best = {}", echo::quoted(other)),
                    "\"min\" (default), \"max\" or \"none\"",
                );
            }
        };
        Ok(HeatmapSpec { column, x: text("x")?, y: text("y")?, levels, feasible, best })
    }

    /// A heatmap's `feasible`: the bounds it draws.
    fn heatmap_feasible(
        &self,
        span: std::ops::Range<usize>,
        value: Option<&toml::Value>,
    ) -> Result<Vec<Constraint>, StudyError> {
        let key = "output.plots";
        let hint = "give constraints as strings, e.g. feasible = [\"dlc <= 0.3\"]";
        let list = match value {
            None => return Ok(Vec::new()),
            Some(toml::Value::Array(a)) => a,
            Some(_) => return self.err(span, key, "heatmap `feasible` is not a list", hint),
        };
        let mut out = Vec::new();
        for v in list {
            let Some(s) = v.as_str() else {
                return self.err(span, key, "heatmap `feasible` holds a non-string", hint);
            };
            match Constraint::parse(s) {
                Ok(c) => out.push(c),
                Err(e) => {
                    return self.err(
                        span,
                        key,
                        format!("feasible expression {}: {e}", echo::quoted(s)),
                        "write `column <= number` or `column >= number`",
                    );
                }
            }
        }
        Ok(out)
    }

    /// Every plot asked for suits the study (its model, its axes, its columns, its tables),
    /// each refused at its line.
    pub(super) fn check_plots(&self, study: &Study, spans: &PlotSpans) {
        for (plot, span) in study.output.plots.iter().zip(&spans.named) {
            if let Err((why, fix)) = plot.suits(study) {
                self.keep(self.err(span.clone(), "output.plots", format!("`{plot}` cannot be drawn: {why}"), fix));
            }
        }
        for (heatmap, span) in study.output.heatmaps.iter().zip(&spans.heatmaps) {
            if let Err((why, fix)) = heatmap.suits(study) {
                self.keep(self.err(
                    span.clone(),
                    "output.plots",
                    format!("the heatmap of `{}` cannot be drawn: {why}", echo::short(&heatmap.column)),
                    fix,
                ));
            }
        }
        self.check_line_plots(study, &spans.line_plots);
    }

    /// Every line plot asked for suits the study and is asked for once (two alike would
    /// write one file), each refused at its line.
    fn check_line_plots(&self, study: &Study, spans: &[std::ops::Range<usize>]) {
        let mut stems = Vec::new();
        for (line, span) in study.output.line_plots.iter().zip(spans) {
            let column = echo::short(&line.column);
            if let Err((why, fix)) = line.suits(study) {
                let problem = format!("the line plot of `{column}` cannot be drawn: {why}");
                self.keep(self.err(span.clone(), "output.plots", problem, fix));
                continue;
            }
            let stem = line.stem(study);
            if stems.contains(&stem) {
                let x = line.axes(study).map_or("", |a| study.axes[a.x].name);
                self.keep(self.err(
                    span.clone(),
                    "output.plots",
                    format!("the line plot of `{column}` against `{x}` is asked for twice"),
                    "remove one, or give it another `by` or `panels`",
                ));
            }
            stems.push(stem);
        }
    }
}

/// The hint for a name that is neither an input nor an output of `model`: the closest name.
fn column_hint(model: ModelKind, name: &str) -> String {
    let names: Vec<&str> =
        model.inputs().iter().map(|i| i.name).chain(model.outputs().iter().map(|c| c.name)).collect();
    match close_name(name, &names) {
        Some(close) => format!("did you mean `{close}`? (an input or output of {model})"),
        None => format!("name an input or output of {model}"),
    }
}

/// The column closest to `name`: a typo ([`did_you_mean`]), or the same quantity where the
/// model measures it (`rms_seat_acc_wk` of the two-axle cars is `rms_body_acc_wk` of the
/// quarter car, and the other way round).
pub(super) fn close_name<'a>(name: &str, valid: &[&'a str]) -> Option<&'a str> {
    did_you_mean(name, valid).or_else(|| {
        let other = if name.contains("seat") { name.replace("seat", "body") } else { name.replace("body", "seat") };
        valid.iter().copied().find(|v| *v == other).or_else(|| did_you_mean(&other, valid))
    })
}
