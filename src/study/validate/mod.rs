//! Stage two of reading a study: from the raw mirror to a validated [`Study`]. Each check
//! names the key, its line and what would be valid. One file per concern: [`inputs`] (keys,
//! values, layouts, the point every grid shares), [`road`], [`grid`] (dimensions and the
//! count of points) and [`output`]; this file holds the order in which they run.

mod grid;
mod inputs;
mod optimize;
mod output;
mod road;
mod sample;
mod time;

use super::echo;
use super::raw::{self, RawOutput, RawRoad, RawStudy};
use super::{Axis, AxisValues, Band, Method, Output, PlotKind, Road, Source, Study, StudyError};
use crate::models::{LabelInput, ModelKind, NamedInput};
use crate::table::Kind;

use std::path::Path;
use toml::Spanned;

/// Largest axis length (a longer list or linspace is surely a mistake).
const MAX_AXIS: u64 = 1 << 40;
/// Largest number of quadrature or response frequencies.
const MAX_FREQUENCIES: i64 = 1 << 20;
/// Default quadrature frequencies of `[road] points` (see the README for its accuracy).
pub const DEFAULT_ROAD_POINTS: usize = 512;
/// Default band of the road statistics: ISO 2631-1's whole-body range \[Hz\].
pub const DEFAULT_BAND: (f64, f64) = (0.5, 80.0);
/// Default band of the peak search \[Hz\] (conventions).
pub const DEFAULT_PEAK_BAND: (f64, f64) = (0.1, 100.0);

/// Whether `name` is a valid study name: 1–64 of lower-case letters, digits, '-' and '_',
/// starting with a letter or digit (so it can never be a path like `../x` or `/etc`).
pub fn is_valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_')
        && name.bytes().next().is_some_and(|b| b.is_ascii_alphanumeric())
}

/// Validates the text of a study file read from `path`: every error of the file, in file
/// order (the structural ones found while reading it, then those of its values; a check
/// that needs a value that was refused is skipped, not reported a second time).
pub fn from_text(path: &Path, text: &str) -> Result<Study, StudyError> {
    let (raw, structural) = raw::read(text);
    let mut errors: Vec<StudyError> = structural.iter().map(|e| syntax_error(path, text, e)).collect();
    if let Some(raw) = raw {
        let validator = Validator {
            path,
            text,
            refused: raw.refused.clone(),
            notes: Default::default(),
            errors: Default::default(),
            incomplete: Default::default(),
        };
        let study = validator.study(raw);
        errors.extend(validator.errors.into_inner());
        if let Some(study) = study
            && errors.is_empty()
        {
            return Ok(study);
        }
    }
    Err(in_file_order(errors))
}

/// The error of a check whose cause was reported already (a key left out because it could
/// not be read): [`Validator::kept`] drops it.
fn already_reported() -> StudyError {
    StudyError::Many(Vec::new())
}

/// A mistake found while reading the file (toml's message, with its line and a snippet).
fn syntax_error(path: &Path, text: &str, e: &toml::de::Error) -> StudyError {
    StudyError::Syntax {
        path: path.to_path_buf(),
        line: e.span().map_or(0, |s| line_of(text, s.start)),
        message: echo::lines(with_suggestion(&e.to_string()).trim_end()),
    }
}

/// The 1-based line of byte `at` of `text`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// One error as it is, several as [`StudyError::Many`] sorted by line (stably; an error not
/// located last).
fn in_file_order(mut errors: Vec<StudyError>) -> StudyError {
    let line = |e: &StudyError| match e {
        StudyError::Invalid { line, .. } | StudyError::Syntax { line, .. } if *line > 0 => *line,
        _ => usize::MAX,
    };
    errors.sort_by_key(line);
    if errors.len() == 1 { errors.pop().expect("one error") } else { StudyError::Many(errors) }
}

struct Validator<'a> {
    path: &'a Path,
    text: &'a str,
    /// The entries of the file that could not be read ([`RawStudy::refused`]).
    refused: Vec<String>,
    /// Notes for `check` and `run`, which the checks of several sections add to, in the
    /// order they are met (collected like the errors).
    notes: std::cell::RefCell<Vec<String>>,
    /// The errors met so far by checks after which the others still run (so that a
    /// negative mass is reported beside a plot error, not hidden behind it). A collector
    /// every check of every section reports to: a cell, so that the checks take `&self`
    /// and return their typed parts rather than thread it through each of them.
    errors: std::cell::RefCell<Vec<StudyError>>,
    /// An input's key or value was refused, or a table of inputs could not be read: the
    /// checks of which inputs are given (and of the values they resolve to together) would
    /// report it again as missing, and are skipped.
    incomplete: std::cell::Cell<bool>,
}

/// The inputs as `[fixed]`, `[axes]`, `[road]` and `[optimize]` give them.
struct Given {
    /// The source of each input of the model (`None`: not given).
    inputs: Vec<Option<Source>>,
    /// Where each is given.
    spans: Vec<std::ops::Range<usize>>,
    /// The list axes, in file order.
    axes: Vec<Axis>,
    /// The distribution axes.
    sampled: sample::SampledAxes,
    /// The texts the label inputs' values index.
    texts: inputs::Texts,
    /// The axes whose values were refused (the zip groups naming them are not checked).
    broken_axes: Vec<&'static str>,
}

impl Validator<'_> {
    /// Keeps the error of `result` for the end and says whether there was none.
    fn keep(&self, result: Result<(), StudyError>) -> bool {
        self.kept(result).is_some()
    }

    /// The value of `result`, its error kept for the end (but an [`already_reported`] one).
    fn kept<T>(&self, result: Result<T, StudyError>) -> Option<T> {
        result
            .map_err(|e| {
                if !matches!(&e, StudyError::Many(v) if v.is_empty()) {
                    self.errors.borrow_mut().push(e)
                }
            })
            .ok()
    }

    /// [`Self::kept`], marking the study's inputs incomplete on an error.
    fn kept_input<T>(&self, result: Result<T, StudyError>) -> Option<T> {
        let value = self.kept(result);
        if value.is_none() {
            self.incomplete.set(true);
        }
        value
    }

    /// Whether the entry `path` of the file (or the table holding it) could not be read.
    fn refused(&self, path: &str) -> bool {
        self.refused
            .iter()
            .any(|r| path == r || path.strip_prefix(r.as_str()).is_some_and(|rest| rest.starts_with('.')))
    }

    fn line(&self, span: std::ops::Range<usize>) -> usize {
        line_of(self.text, span.start)
    }

    fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        key: &str,
        problem: impl Into<String>,
        hint: impl Into<String>,
    ) -> Result<T, StudyError> {
        Err(StudyError::Invalid {
            path: self.path.to_path_buf(),
            line: self.line(span),
            key: echo::bounded(key.to_string()),
            problem: echo::bounded(problem.into()),
            hint: echo::bounded(hint.into()),
        })
    }

    /// The study's `name` (a folder name, its error kept) and its `model` (the model the
    /// rest of the file is checked against: without it nothing else is).
    fn name_and_model(&self, raw: &RawStudy) -> Result<(String, ModelKind), StudyError> {
        let name = raw.name.get_ref().clone();
        if !is_valid_name(&name) {
            self.keep(self.err(raw.name.span(), "name", format!("{} is not a valid study name", echo::quoted(&name)), "use 1-64 lower-case letters, digits, '-' and '_', starting with a letter or digit (it names the output folder)"));
        }
        let Some(model) = ModelKind::parse(raw.model.get_ref()) else {
            let valid: Vec<&str> = ModelKind::ALL.iter().map(|m| m.name()).collect();
            let given = raw.model.get_ref();
            let hint = match did_you_mean(given, &valid) {
                Some(close) => format!("did you mean `{close}`? (one of {})", valid.join(", ")),
                None => format!("one of {}", valid.join(", ")),
            };
            return self.err(raw.model.span(), "model", format!("unknown model {}", echo::quoted(given)), hint);
        };
        Ok((name, model))
    }

    /// The model in its domain: in time with `[time]`, whose keys a frequency-domain study
    /// refuses. A `[time]` that could not be read leaves the domain unknown: nothing that
    /// depends on the model is checked.
    fn domain(&self, raw: &RawStudy, model: ModelKind) -> Result<Option<ModelKind>, StudyError> {
        if self.refused("time") {
            return Ok(None);
        }
        match (&raw.time, model.in_time()) {
            (None, _) => {
                self.refuse_time_keys(raw);
                Ok(Some(model))
            }
            (Some(_), Some(time)) => Ok(Some(time)),
            (Some(t), None) => self.err(
                t.span(),
                "time",
                format!("{model} has no tyres and cannot be driven over a road in time"),
                "use model = \"half_car\" (the pitch plane on tyres) for a [time] study",
            ),
        }
    }

    /// The study, every error kept (`None`: its model, or its domain, is unknown).
    fn study(&self, raw: RawStudy) -> Option<Study> {
        let (name, model) = self.kept(self.name_and_model(&raw))?;
        let model = self.kept(self.domain(&raw, model))??;
        let (curves, names) = self.dampers(&raw);
        let mut given = self.given(model, &raw, names);
        let road = raw.road.as_ref().and_then(|road| self.road(model, road, &mut given.inputs, &mut given.spans));
        let time = raw.time.as_ref().and_then(|_| {
            self.kept_input(self.refuse_labels(model, &given.inputs, &given.spans))?;
            self.kept(self.time(model, &raw, &given.inputs, &given.axes, curves)).map(std::sync::Arc::new)
        });
        // a road that could not be read is not missing where a column needs one
        let has_road = road.is_some() || self.refused("road");
        let optimize =
            raw.optimize.as_ref().and_then(|o| self.optimize(model, o, &given.inputs, &mut given.spans, has_road));
        let Given { mut inputs, spans, axes, sampled, texts, broken_axes } = given;
        let sampled_names: Vec<&str> = sampled.inputs.iter().map(|s| s.name).collect();
        let dims = self.dims(&raw, &axes, &sampled_names, &broken_axes);
        let drawn: Vec<usize> = sampled.inputs.iter().map(|s| s.input).collect();
        let sample = self.sample(model, &raw, sampled, &dims, has_road);
        if sample.is_none() && !drawn.is_empty() {
            // a sample group refused: its inputs have no values (and are not missing)
            self.incomplete.set(true);
            for i in drawn {
                inputs[i] = None;
            }
        }
        let points = self.kept(self.count_points(&axes, &dims, &raw, sample.as_ref(), optimize.as_ref())).unwrap_or(0);
        let general = model.spec().labels.as_ref().is_some_and(|l| !(l.plain)(&texts.own));
        self.keep(self.check_sensitivity_plain(model, &raw, sample.as_ref(), general));
        let varied = |i: usize| optimize.as_ref().is_some_and(|o| o.vary.iter().any(|v| v.input == i));
        let given: Vec<bool> = inputs.iter().enumerate().map(|(i, s)| s.is_some() || varied(i)).collect();
        let complete =
            !self.incomplete.get() && !["fixed", "axes", "road", "optimize.vary"].iter().any(|t| self.refused(t));
        let missing = |key: &str| missing_span(&raw, model, key);
        if complete {
            self.keep(self.check_labels(model, &texts.own, &given, &spans, &missing));
        }
        // the optimisation's objective and constrained outputs are computed whatever [output] asks
        let mut required = optimize.as_ref().map(|o| o.searched_outputs(model)).unwrap_or_default();
        required.extend(sample.iter().flat_map(|s| s.sensitivity.iter()).flat_map(|s| s.outputs.iter().copied()));
        let context = output::OutputContext {
            road: has_road,
            points,
            general_layout: general,
            required: &required,
            axes: &axes,
            optimizing: raw.optimize.is_some(),
        };
        let (output, plot_spans) = self.output(model, raw.output.as_ref(), context);
        let structure_ok =
            !complete || self.keep(self.check_structure(model, &given, &spans, road.is_some(), &missing));
        let history_span = raw.output.as_ref().and_then(|o| o.get_ref().history.as_ref()).map_or(0..0, |h| h.span());
        let parts = Parts { name, model, inputs, axes, dims, road, output, optimize, sample, texts, time };
        let study = self.assemble(&raw, parts);
        // with [time], [optimize] or [sample] refused, what needs them is not checked
        let refused = |table: bool, read: bool| table && !read;
        let partial = refused(study.model.is_time(), study.time.is_some())
            || refused(raw.optimize.is_some() || self.refused("optimize"), study.optimize.is_some())
            || refused(raw.sample.is_some() || self.refused("sample"), study.sample.is_some());
        if !partial {
            self.keep(self.check_history(&study, history_span));
            self.check_plots(&study, &plot_spans);
        }
        // a [time] study whose time domain is refused may hold inputs it refuses (layouts)
        if structure_ok && (!study.model.is_time() || study.time.is_some()) {
            self.keep(self.check_vary_bounds(&study, &spans));
            self.keep(self.check_sample_bounds(&study, &spans));
            self.keep(if complete {
                self.check_fixed_resolution(&study, &spans)
            } else {
                self.check_fixed_values(&study, &spans)
            });
        }
        Some(study)
    }

    /// `[fixed]` and `[axes]`: each key an input given once, each value valid; a key or value
    /// refused leaves the input out (and the study's inputs incomplete) and the others are
    /// read on.
    fn given(&self, model: ModelKind, raw: &RawStudy, names: inputs::Names) -> Given {
        let n = model.inputs().len();
        let mut given = Given {
            inputs: vec![None; n],
            spans: vec![0..0; n],
            axes: Vec::new(),
            sampled: Default::default(),
            texts: inputs::Texts { own: Vec::new(), names },
            broken_axes: Vec::new(),
        };
        for (key, value) in raw.fixed.as_ref().map(|t| t.get_ref().iter()).into_iter().flatten() {
            let Some(i) = self.kept(self.input_key(model, key, "fixed", false)) else { continue };
            if !self.keep(self.claim(&mut given.inputs, &mut given.spans, i, key, "fixed")) {
                continue;
            }
            let at = format!("fixed.{}", echo::short(key.get_ref()));
            given.inputs[i] =
                self.kept_input(self.given_value(model, i, value, &at, &mut given.texts)).map(Source::Fixed);
        }
        for (key, value) in raw.axes.as_ref().map(|t| t.get_ref().iter()).into_iter().flatten() {
            let Some(i) = self.kept(self.input_key(model, key, "axes", true)) else { continue };
            if !self.keep(self.claim(&mut given.inputs, &mut given.spans, i, key, "axes")) {
                continue;
            }
            self.axis_entry(model, i, key, value, &mut given);
        }
        given
    }

    /// One entry of `[axes]`: a distribution (a sampled input) or a list axis.
    fn axis_entry(
        &self,
        model: ModelKind,
        i: usize,
        key: &Spanned<String>,
        value: &Spanned<toml::Value>,
        given: &mut Given,
    ) {
        let name = model.inputs()[i].name;
        let Some(distribution) = self.kept_input(self.distribution(model, i, value)) else {
            return given.broken_axes.push(name);
        };
        if let Some(distribution) = distribution {
            let sampled = &mut given.sampled;
            if sampled.inputs.is_empty() {
                sampled.after_axes = given.axes.len();
            }
            given.inputs[i] = Some(Source::Sampled(sampled.inputs.len()));
            sampled.inputs.push(crate::study::Sampled { input: i, name, distribution });
            sampled.spans.push(key.span());
            return;
        }
        let Some(values) = self.kept_input(self.axis(model, i, value, &mut given.texts)) else {
            return given.broken_axes.push(name);
        };
        given.inputs[i] = Some(Source::Axis(given.axes.len()));
        given.axes.push(Axis { input: i, name, values });
    }

    /// A sensitivity output that exists only for the model's plain form, in a study whose
    /// label texts are not all of it (`general`).
    fn check_sensitivity_plain(
        &self,
        model: ModelKind,
        raw: &RawStudy,
        sample: Option<&crate::study::Sample>,
        general: bool,
    ) -> Result<(), StudyError> {
        if let (Some(spec), Some(table)) = (sample.and_then(|s| s.sensitivity.as_ref()), &raw.sensitivity)
            && let Some(labels) = model.spec().labels.as_ref().filter(|_| general)
            && let Some(&c) = spec.outputs.iter().find(|&&c| labels.plain_only.contains(&model.outputs()[c].name))
        {
            return self.err(
                table.get_ref().outputs.span(),
                "sensitivity.outputs",
                format!(
                    "`{}` exists only for {} and the study uses another",
                    model.outputs()[c].name,
                    labels.plain_form
                ),
                labels.every_form_hint,
            );
        }
        Ok(())
    }

    /// The given inputs determine a car (none missing, none over-determined).
    fn check_structure(
        &self,
        model: ModelKind,
        given: &[bool],
        spans: &[std::ops::Range<usize>],
        road: bool,
        missing: &dyn Fn(&str) -> std::ops::Range<usize>,
    ) -> Result<(), StudyError> {
        model.check(given, road).map_err(|e| {
            let key = e.keys.first().copied().unwrap_or("");
            let span = match model.input_index(key) {
                Some(i) if given[i] => spans[i].clone(),
                _ => missing(key),
            };
            let hint = format!("{} accepts: {}", model, input_names(model));
            self.err::<()>(span, key, e.message, hint).unwrap_err()
        })
    }

    /// The validated study, from its parts and the file's own keys.
    fn assemble(&self, raw: &RawStudy, parts: Parts) -> Study {
        let Parts { name, model, inputs, axes, dims, road, output, optimize, sample, texts, time } = parts;
        let mut study = Study {
            path: self.path.to_path_buf(),
            text: self.text.to_string(),
            name,
            model,
            description: raw.description.as_ref().map(|d| d.get_ref().clone()).unwrap_or_default(),
            manual: raw.manual.as_ref().is_some_and(|m| *m.get_ref()),
            inputs,
            axes,
            dims,
            road,
            output,
            optimize,
            sample,
            labels: texts.own.into(),
            time,
            named: texts.names.read.into(),
            notes: self.notes.borrow().clone(),
        };
        // the indices are drawn whenever they are computed, and the histories whenever they
        // are written
        let sensitivity = study.sample.as_ref().is_some_and(|s| s.sensitivity.is_some());
        let history = study.time.as_ref().is_some_and(|t| !t.history.is_empty());
        for (drawn, plot) in [(sensitivity, PlotKind::Sensitivity), (history, PlotKind::History)] {
            if drawn && !study.output.plots.contains(&plot) {
                study.output.plots.push(plot);
            }
        }
        study
    }
}

/// What a study is made of, before it is assembled.
struct Parts {
    name: String,
    model: ModelKind,
    inputs: Vec<Option<Source>>,
    axes: Vec<Axis>,
    dims: Vec<Vec<usize>>,
    road: Option<Road>,
    output: Output,
    optimize: Option<crate::study::Optimize>,
    sample: Option<crate::study::Sample>,
    /// The texts of the model's label inputs.
    texts: inputs::Texts,
    time: Option<std::sync::Arc<crate::models::time::TimeConfig>>,
}

/// Where an error about `key`, given nowhere, points: the table where it belongs (`[road]`
/// for a road input of a study with a road, else `[fixed]`, else `[axes]`).
fn missing_span(raw: &RawStudy, model: ModelKind, key: &str) -> std::ops::Range<usize> {
    let table_span = |t: &Option<Spanned<raw::RawTable>>| t.as_ref().map(|t| t.span());
    let home = table_span(&raw.fixed).or_else(|| table_span(&raw.axes)).unwrap_or(0..0);
    let is_road = model.input_index(key).is_some_and(|i| model.inputs()[i].road);
    let span = match (&raw.road, is_road) {
        (Some(road), true) => road.span(),
        _ => home,
    };
    span.start..span.start
}

fn road_span(r: &RawRoad) -> std::ops::Range<usize> {
    r.method.as_ref().map(|m| m.span()).or(r.band.as_ref().map(|b| b.span())).unwrap_or(0..0)
}

fn input_names(model: ModelKind) -> String {
    model.inputs().iter().map(|i| i.name).collect::<Vec<_>>().join(", ")
}

fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// What is wrong with a band [lo, hi] Hz, saying which end is which; `None` when it is valid.
pub(crate) fn band_problem(lo: f64, hi: f64) -> Option<String> {
    if !(lo > 0.0 && lo.is_finite()) {
        Some(format!("the band's lower end f_lo = {lo} Hz must be a finite frequency > 0"))
    } else if !hi.is_finite() {
        Some(format!("the band's upper end f_hi = {hi} Hz must be finite"))
    } else if hi <= lo {
        Some(format!("the band's lower end f_lo = {lo} Hz is not below its upper end f_hi = {hi} Hz: swap them"))
    } else {
        None
    }
}

/// Why column `name` of `model` cannot be bounded, optimised or coloured, when it is a label
/// (the comfort band, the road class, a layout, a damper curve, the coherence): a label is
/// stored as its position in its list of texts, and a bound on it would compare that
/// position. The problem, and what to use instead (the number behind it, when it has one).
pub(crate) fn label_refusal(model: ModelKind, name: &str) -> Option<(String, String)> {
    let input = model.input_index(name).map(|i| model.inputs()[i].kind);
    let output = model.output_index(name).map(|c| model.outputs()[c].kind);
    let kind = input.or(output)?;
    if !matches!(kind, Kind::Label(_) | Kind::OwnLabel | Kind::Named) {
        return None;
    }
    let problem = format!(
        "`{name}` is a label, not a number: a bound, an objective or a colour scale on it would see only its position in its list of texts"
    );
    let wk = model
        .outputs()
        .iter()
        .find(|c| c.kind == Kind::F64 && c.name.starts_with("rms_") && c.name.ends_with("_acc_wk"));
    let hint = match (name, wk) {
        ("comfort", Some(wk)) => format!(
            "use `{}`, the number it labels (ISO 2631-1 Annex C: below 0.315, 0.63, 1.0, 1.6 and 2.5 m/s^2), e.g. \"{} <= 0.63\" for at most a little uncomfortable",
            wk.name, wk.name
        ),
        ("class", _) => "use `B`, the roughness the class sets (B = Gd(n0)·n0^2: 1.6e-7 for class A to 2.6e-3 for H), or sweep `class` as an axis".into(),
        _ => format!("sweep `{name}` as an axis and compare its values, or filter the rows by it after the run"),
    };
    Some((problem, hint))
}

/// The valid name closest to `word` by edit distance, when it is close enough to be a typo
/// (at most one edit in four characters, and at least one).
pub(crate) fn did_you_mean<'a>(word: &str, valid: &[&'a str]) -> Option<&'a str> {
    let chars = word.chars().count();
    let limit = (chars / 4).max(1);
    valid
        .iter()
        // a name whose length is farther than the limit is farther in edits too (and a
        // 10 MB word is compared with nothing)
        .filter(|v| v.chars().count().abs_diff(chars) <= limit)
        .map(|v| (edit_distance(word, v), *v))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

/// Edit distance with adjacent transpositions (optimal string alignment), by characters:
/// `raod` is one edit from `road`.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

/// A TOML error about an unknown field or table (`unknown field `raod`, expected one of
/// `name`, …`) with the closest valid name appended.
fn with_suggestion(message: &str) -> String {
    let Some(rest) = message.split("unknown field `").nth(1) else { return message.to_string() };
    let Some((word, rest)) = rest.split_once('`') else { return message.to_string() };
    let valid: Vec<&str> = rest.split('`').skip(1).step_by(2).collect();
    let suggestion = did_you_mean(word, &valid);
    // the unknown name shortened where the parser echoes it, so that its list of the valid
    // names survives the cut of long lines
    let message =
        message.replacen(&format!("unknown field `{word}`"), &format!("unknown field `{}`", echo::short(word)), 1);
    match suggestion {
        Some(close) => format!("{}\ndid you mean `{close}`?", message.trim_end()),
        None => message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_get_the_closest_name() {
        assert_eq!(edit_distance("raod", "road"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("quater_car", "quarter_car"), 1);
        assert_eq!(did_you_mean("quater_car", &["quarter_car", "pitch_plane", "half_car"]), Some("quarter_car"));
        assert_eq!(did_you_mean("raod", &["road", "fixed", "axes"]), Some("road"));
        assert_eq!(did_you_mean("zzz", &["road", "fixed"]), None);
        let message = "TOML parse error at line 5\nunknown field `raod`, expected one of `name`, `road`, `fixed`\n";
        assert!(with_suggestion(message).ends_with("did you mean `road`?"), "{}", with_suggestion(message));
        assert_eq!(with_suggestion("unknown field `zzzzzz`, expected `a`"), "unknown field `zzzzzz`, expected `a`");
    }
}
