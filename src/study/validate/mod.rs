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
use crate::models::ModelKind;
use crate::models::network::{DEFAULT_LAYOUT, ELEMENTS, Network, used_elements};
use crate::table::Kind;

/// What a layout looks like, for errors.
const LAYOUT_HINT: &str = "a layout such as \"k | c | b\" or \"k | (c_s - b_s)\": `|` parallel, `-` series (tighter), parentheses; elements k, c, b, k_s, c_s, b_s, k_n, c_n, b_n (first letter: k spring, c damper, b inerter)";
use std::path::Path;
use toml::Spanned;

/// Largest axis length (a longer list or linspace is surely a mistake).
const MAX_AXIS: u64 = 1 << 40;
/// Largest number of quadrature or response frequencies.
const MAX_FREQUENCIES: i64 = 1 << 20;
/// Default quadrature frequencies of `[road] points` (see the README for its accuracy).
pub const DEFAULT_ROAD_POINTS: usize = 512;
/// Default band of the road statistics: ISO 2631-1's whole-body range [Hz].
pub const DEFAULT_BAND: (f64, f64) = (0.5, 80.0);
/// Default band of the peak search [Hz] (conventions).
pub const DEFAULT_PEAK_BAND: (f64, f64) = (0.1, 100.0);

/// Whether `name` is a valid study name: 1–64 of lower-case letters, digits, '-' and '_',
/// starting with a letter or digit (so it can never be a path like `../x` or `/etc`).
pub fn is_valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_')
        && name.bytes().next().is_some_and(|b| b.is_ascii_alphanumeric())
}

/// Validates the text of a study file read from `path`.
pub fn from_text(path: &Path, text: &str) -> Result<Study, StudyError> {
    let raw = raw::parse(text).map_err(|e| StudyError::Syntax {
        path: path.to_path_buf(),
        message: echo::lines(&with_suggestion(&e.to_string())),
    })?;
    let validator = Validator {
        path,
        text,
        layouts: Default::default(),
        curves: Default::default(),
        notes: Default::default(),
        errors: Default::default(),
    };
    let result = validator.study(raw);
    let mut errors = validator.errors.into_inner();
    match result {
        Ok(study) if errors.is_empty() => return Ok(study),
        Ok(_) => {}
        Err(e) => errors.push(e),
    }
    Err(in_file_order(errors))
}

/// One error as it is, several as [`StudyError::Many`] sorted by line (stably; an error not
/// located last).
fn in_file_order(mut errors: Vec<StudyError>) -> StudyError {
    let line = |e: &StudyError| match e {
        StudyError::Invalid { line, .. } if *line > 0 => *line,
        _ => usize::MAX,
    };
    errors.sort_by_key(line);
    if errors.len() == 1 { errors.pop().expect("one error") } else { StudyError::Many(errors) }
}

struct Validator<'a> {
    path: &'a Path,
    text: &'a str,
    /// The layout expressions met so far (the `layout` input's values index this list).
    layouts: std::cell::RefCell<Vec<String>>,
    /// The names of the `[dampers]` curves (the `damper` inputs' values index this list).
    curves: std::cell::RefCell<Vec<String>>,
    /// Notes for `check` and `run`.
    notes: std::cell::RefCell<Vec<String>>,
    /// The errors met so far by checks after which the others still run (so that a
    /// negative mass is reported beside a plot error, not hidden behind it).
    errors: std::cell::RefCell<Vec<StudyError>>,
}

impl Validator<'_> {
    /// Keeps the error of `result` for the end and says whether there was none.
    fn keep(&self, result: Result<(), StudyError>) -> bool {
        let ok = result.is_ok();
        if let Err(e) = result {
            self.errors.borrow_mut().push(e);
        }
        ok
    }

    fn line(&self, span: std::ops::Range<usize>) -> usize {
        self.text[..span.start.min(self.text.len())].bytes().filter(|&b| b == b'\n').count() + 1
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

    /// The study's `name` (a folder name) and its `model`.
    fn name_and_model(&self, raw: &RawStudy) -> Result<(String, ModelKind), StudyError> {
        let name = raw.name.get_ref().clone();
        if !is_valid_name(&name) {
            return self.err(raw.name.span(), "name", format!("{} is not a valid study name", echo::quoted(&name)), "use 1-64 lower-case letters, digits, '-' and '_', starting with a letter or digit (it names the output folder)");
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

    fn study(&self, raw: RawStudy) -> Result<Study, StudyError> {
        let (name, model) = self.name_and_model(&raw)?;
        let model = match (&raw.time, model.in_time()) {
            (None, _) => {
                self.refuse_time_keys(&raw)?;
                model
            }
            (Some(_), Some(time)) => time,
            (Some(t), None) => {
                return self.err(
                    t.span(),
                    "time",
                    format!("{model} has no tyres and cannot be driven over a road in time"),
                    "use model = \"half_car\" (the pitch plane on tyres) for a [time] study",
                );
            }
        };
        let curves = self.dampers(&raw)?;
        *self.curves.borrow_mut() = curves.iter().map(|c| c.name.clone()).collect();
        let mut inputs: Vec<Option<Source>> = vec![None; model.inputs().len()];
        let mut spans: Vec<std::ops::Range<usize>> = vec![0..0; model.inputs().len()];
        let mut axes = Vec::new();
        let mut sampled = sample::SampledAxes::default();
        if let Some(fixed) = &raw.fixed {
            for (key, value) in fixed.get_ref() {
                let i = self.input_key(model, key, "fixed", false)?;
                self.claim(&mut inputs, &mut spans, i, key, "fixed")?;
                let at = format!("fixed.{}", echo::short(key.get_ref()));
                inputs[i] = Some(Source::Fixed(self.scalar(model, i, value, &at)?));
            }
        }
        if let Some(table) = &raw.axes {
            for (key, value) in table.get_ref() {
                let i = self.input_key(model, key, "axes", true)?;
                self.claim(&mut inputs, &mut spans, i, key, "axes")?;
                if let Some(distribution) = self.distribution(model, i, value)? {
                    if sampled.inputs.is_empty() {
                        sampled.after_axes = axes.len();
                    }
                    inputs[i] = Some(Source::Sampled(sampled.inputs.len()));
                    sampled.inputs.push(crate::study::Sampled { input: i, name: model.inputs()[i].name, distribution });
                    sampled.spans.push(key.span());
                    continue;
                }
                inputs[i] = Some(Source::Axis(axes.len()));
                axes.push(Axis { input: i, name: model.inputs()[i].name, values: self.axis(model, i, value)? });
            }
        }
        let road = match &raw.road {
            Some(road) => Some(self.road(model, road, &mut inputs, &mut spans)?),
            None => None,
        };
        let time = match raw.time {
            Some(_) => {
                self.refuse_layouts(model, &inputs, &spans)?;
                Some(std::sync::Arc::new(self.time(model, &raw, &inputs, &axes, curves)?))
            }
            None => None,
        };
        let optimize = match &raw.optimize {
            Some(o) => Some(self.optimize(model, o, &inputs, &mut spans, road.is_some())?),
            None => None,
        };
        let sampled_names: Vec<&str> = sampled.inputs.iter().map(|s| s.name).collect();
        let dims = self.dims(&raw, &axes, &sampled_names)?;
        let sample = self.sample(model, &raw, sampled, &dims, road.is_some())?;
        let points = self.count_points(&axes, &dims, &raw, sample.as_ref(), optimize.as_ref())?;
        let layouts: Vec<String> = self.layouts.borrow().clone();
        let general = layouts.iter().any(|l| !Network::parse(l).is_ok_and(|n| n.is_default()));
        if let (Some(spec), Some(table)) = (sample.as_ref().and_then(|s| s.sensitivity.as_ref()), &raw.sensitivity)
            && general
            && let Some(&c) = spec.outputs.iter().find(|&&c| model.spec().plain_only.contains(&model.outputs()[c].name))
        {
            return self.err(
                table.get_ref().outputs.span(),
                "sensitivity.outputs",
                format!(
                    "`{}` exists only for the layout k | c | b and the study uses another",
                    model.outputs()[c].name
                ),
                "name outputs every layout has (the RMS columns, dlc, the modes)",
            );
        }
        // a key given nowhere belongs in [road] (a road input of a study with a road) or in
        // [fixed]: errors about it point there
        let table_span = |t: &Option<Spanned<raw::RawTable>>| t.as_ref().map(|t| t.span());
        let home = table_span(&raw.fixed).or_else(|| table_span(&raw.axes)).unwrap_or(0..0);
        let road_home = raw.road.as_ref().map(|r| r.span()).unwrap_or_else(|| home.clone());
        let missing = |key: &str| {
            let is_road = model.input_index(key).is_some_and(|i| model.inputs()[i].road);
            let span = if is_road { road_home.clone() } else { home.clone() };
            span.start..span.start
        };
        let varied = |i: usize| optimize.as_ref().is_some_and(|o| o.vary.iter().any(|v| v.input == i));
        let given: Vec<bool> = inputs.iter().enumerate().map(|(i, s)| s.is_some() || varied(i)).collect();
        self.check_layout_elements(model, &layouts, &given, &spans, &missing)?;
        // the optimisation's objective and constrained outputs are computed whatever [output] asks
        let mut required = optimize.as_ref().map(|o| o.searched_outputs(model)).unwrap_or_default();
        required.extend(sample.iter().flat_map(|s| s.sensitivity.iter()).flat_map(|s| s.outputs.iter().copied()));
        let context = output::OutputContext {
            road: road.is_some(),
            points,
            general_layout: general,
            required: &required,
            axes: &axes,
            optimizing: optimize.is_some(),
        };
        // an error of [output] is kept, and the study checked on with the default outputs
        let (output, output_ok) = match self.output(model, raw.output.as_ref(), context) {
            Ok(output) => (output, true),
            Err(e) => {
                self.errors.borrow_mut().push(e);
                (self.output(model, None, context)?, false)
            }
        };
        let structure = model.check(&given, road.is_some()).map_err(|e| {
            let key = e.keys.first().copied().unwrap_or("");
            let span = match model.input_index(key).map(|i| spans[i].clone()) {
                Some(span) if given[model.input_index(key).unwrap()] => span,
                _ => missing(key),
            };
            let hint = format!("{} accepts: {}", model, input_names(model));
            self.err::<()>(span, key, e.message, hint).unwrap_err()
        });
        let inputs_ok = self.keep(structure);
        let plot_spans: Vec<(bool, std::ops::Range<usize>)> = raw
            .output
            .as_ref()
            .and_then(|o| o.get_ref().plots.as_ref())
            .map(|l| {
                // the heatmap tables (a scatter table is checked where it is read)
                let heatmap = |p: &toml::Value| p.as_table().is_some_and(|t| !t.contains_key("scatter"));
                l.get_ref().iter().map(|p| (heatmap(p.get_ref()), p.span())).collect()
            })
            .unwrap_or_default();
        let history_span = raw.output.as_ref().and_then(|o| o.get_ref().history.as_ref()).map_or(0..0, |h| h.span());
        let mut study = Study {
            path: self.path.to_path_buf(),
            text: self.text.to_string(),
            name,
            model,
            description: raw.description.map(|d| d.into_inner()).unwrap_or_default(),
            manual: raw.manual.map(|m| m.into_inner()).unwrap_or(false),
            inputs,
            axes,
            dims,
            road,
            output,
            optimize,
            sample,
            // leaked once per study read: a few strings, kept for the process's life so that
            // the layout column can be a label column like the others
            layouts: Box::leak(
                layouts
                    .into_iter()
                    .map(|l| &*Box::leak(l.into_boxed_str()))
                    .collect::<Vec<&'static str>>()
                    .into_boxed_slice(),
            ),
            time,
            dampers: Box::leak(
                self.curves
                    .borrow()
                    .iter()
                    .map(|l| &*Box::leak(l.clone().into_boxed_str()))
                    .collect::<Vec<&'static str>>()
                    .into_boxed_slice(),
            ),
            notes: self.notes.borrow().clone(),
        };
        if output_ok {
            self.keep(self.check_history(&study, history_span));
            self.keep(self.check_plots(&study, &plot_spans));
        }
        // the indices are drawn whenever they are computed
        let sensitivity = study.sample.as_ref().is_some_and(|s| s.sensitivity.is_some());
        if sensitivity && !study.output.plots.contains(&PlotKind::Sensitivity) {
            study.output.plots.push(PlotKind::Sensitivity);
        }
        // and the histories whenever they are written
        let history = study.time.as_ref().is_some_and(|t| !t.history.is_empty());
        if history && !study.output.plots.contains(&PlotKind::History) {
            study.output.plots.push(PlotKind::History);
        }
        if inputs_ok {
            self.keep(self.check_vary_bounds(&study, &spans));
            self.keep(self.check_sample_bounds(&study, &spans));
            self.keep(self.check_fixed_resolution(&study, &spans));
        }
        Ok(study)
    }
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
    if !matches!(kind, Kind::Label(_) | Kind::Layout | Kind::Curve) {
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
