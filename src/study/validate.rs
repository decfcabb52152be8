//! Stage two of reading a study: from the raw mirror to a validated [`Study`]. Each check
//! names the key, its line and what would be valid.

use super::raw::{self, RawOutput, RawRoad, RawStudy};
use super::{Axis, AxisValues, Band, Method, Output, PlotKind, Road, Source, Study, StudyError};
use crate::models::ModelKind;
use crate::models::network::{DEFAULT_LAYOUT, ELEMENTS, Network};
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
    let raw = raw::parse(text).map_err(|e| StudyError::Syntax { path: path.to_path_buf(), message: e.to_string() })?;
    Validator { path, text, layouts: Default::default() }.study(raw)
}

struct Validator<'a> {
    path: &'a Path,
    text: &'a str,
    /// The layout expressions met so far (the `layout` input's values index this list).
    layouts: std::cell::RefCell<Vec<String>>,
}

impl Validator<'_> {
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
            key: key.to_string(),
            problem: problem.into(),
            hint: hint.into(),
        })
    }

    fn study(&self, raw: RawStudy) -> Result<Study, StudyError> {
        let name = raw.name.get_ref().clone();
        if !is_valid_name(&name) {
            return self.err(raw.name.span(), "name", format!("{name:?} is not a valid study name"), "use 1-64 lower-case letters, digits, '-' and '_', starting with a letter or digit (it names the output folder)");
        }
        let Some(model) = ModelKind::parse(raw.model.get_ref()) else {
            let valid: Vec<&str> = ModelKind::ALL.iter().map(|m| m.name()).collect();
            return self.err(
                raw.model.span(),
                "model",
                format!("unknown model {:?}", raw.model.get_ref()),
                format!("one of {}", valid.join(", ")),
            );
        };
        let mut inputs: Vec<Option<Source>> = vec![None; model.inputs().len()];
        let mut spans: Vec<std::ops::Range<usize>> = vec![0..0; model.inputs().len()];
        let mut axes = Vec::new();
        if let Some(fixed) = &raw.fixed {
            for (key, value) in fixed.get_ref() {
                let i = self.input_key(model, key, "fixed", false)?;
                self.claim(&mut inputs, &mut spans, i, key, "fixed")?;
                inputs[i] = Some(Source::Fixed(self.scalar(model, i, value, &format!("fixed.{}", key.get_ref()))?));
            }
        }
        if let Some(table) = &raw.axes {
            for (key, value) in table.get_ref() {
                let i = self.input_key(model, key, "axes", true)?;
                self.claim(&mut inputs, &mut spans, i, key, "axes")?;
                inputs[i] = Some(Source::Axis(axes.len()));
                axes.push(Axis { input: i, name: model.inputs()[i].name, values: self.axis(model, i, value)? });
            }
        }
        let road = match &raw.road {
            Some(road) => Some(self.road(model, road, &mut inputs, &mut spans)?),
            None => None,
        };
        let dims = self.dims(&raw, &axes)?;
        let points = self.count_points(&axes, &dims, &raw)?;
        let layouts: Vec<String> = self.layouts.borrow().clone();
        let general = layouts.iter().any(|l| !Network::parse(l).is_ok_and(|n| n.is_default()));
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
        self.check_layout_elements(model, &layouts, &inputs, &spans, &missing)?;
        let output = self.output(model, raw.output.as_ref(), road.is_some(), points, general)?;
        let given: Vec<bool> = inputs.iter().map(Option::is_some).collect();
        if let Err(e) = model.check(&given, road.is_some()) {
            let key = e.keys.first().copied().unwrap_or("");
            let span = match model.input_index(key).map(|i| spans[i].clone()) {
                Some(span) if given[model.input_index(key).unwrap()] => span,
                _ => missing(key),
            };
            let hint = format!("{} accepts: {}", model, input_names(model));
            return self.err(span, key, e.message, hint);
        }
        let plot_spans: Vec<std::ops::Range<usize>> = raw
            .output
            .as_ref()
            .and_then(|o| o.get_ref().plots.as_ref())
            .map(|l| l.get_ref().iter().map(|p| p.span()).collect())
            .unwrap_or_default();
        let study = Study {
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
            // leaked once per study read: a few strings, kept for the process's life so that
            // the layout column can be a label column like the others
            layouts: Box::leak(
                layouts
                    .into_iter()
                    .map(|l| &*Box::leak(l.into_boxed_str()))
                    .collect::<Vec<&'static str>>()
                    .into_boxed_slice(),
            ),
        };
        self.check_plots(&study, &plot_spans)?;
        self.check_fixed_resolution(&study, &spans)?;
        Ok(study)
    }

    /// Every plot asked for suits the study (its model, its axes, its columns, its tables).
    fn check_plots(&self, study: &Study, spans: &[std::ops::Range<usize>]) -> Result<(), StudyError> {
        for (i, plot) in study.output.plots.iter().enumerate() {
            if let Err((why, fix)) = plot.suits(study) {
                let span = spans.get(i).cloned().unwrap_or(0..0);
                return self.err(span, "output.plots", format!("`{plot}` cannot be drawn: {why}"), fix);
            }
        }
        Ok(())
    }

    /// A point's inputs that conflict, or make an invalid car, using fixed values only are a
    /// study-level error (the grid cannot change them).
    fn check_fixed_resolution(&self, study: &Study, spans: &[std::ops::Range<usize>]) -> Result<(), StudyError> {
        let mut values = study.first_point();
        let is_fixed =
            |k: &str| study.model.input_index(k).is_some_and(|i| matches!(study.inputs[i], Some(Source::Fixed(_))));
        let span_of = |k: &str| study.model.input_index(k).map(|i| spans[i].clone()).unwrap_or(0..0);
        match study.model.resolve(&mut values) {
            Err(e) => {
                let all_fixed = e
                    .keys
                    .iter()
                    .filter(|k| study.model.input_index(k).is_some_and(|i| study.given(i)))
                    .all(|k| is_fixed(k));
                if all_fixed {
                    let key = e
                        .keys
                        .iter()
                        .copied()
                        .find(|k| study.model.input_index(k).is_some_and(|i| study.given(i)))
                        .unwrap_or("");
                    return self.err(
                        span_of(key),
                        key,
                        e.message,
                        "every point has these values: correct or remove one of the keys",
                    );
                }
            }
            Ok(()) => {
                if let Err(crate::models::ModelError::InvalidParameter { name, value, requirement }) =
                    study.model.check_car(&values, study.layouts)
                    && (is_fixed(name) || study.axes.is_empty())
                {
                    return self.err(
                        span_of(name),
                        name,
                        format!("{value} is invalid: {requirement}"),
                        "every point has this value: correct it",
                    );
                }
            }
        }
        Ok(())
    }

    /// Parses a layout value; returns its index in the study's list of layouts.
    fn layout(&self, text: &str, span: std::ops::Range<usize>, key: &str) -> Result<f64, StudyError> {
        let net = match Network::parse(text) {
            Ok(net) => net,
            Err(e) => return self.err(span, key, e.problem, LAYOUT_HINT),
        };
        if !net.elements().contains(&0) {
            return self.err(
                span,
                key,
                format!("layout {text:?} has no main spring `k`"),
                "every layout keeps the main spring k (it sets c_opt and p/k); add `k |`",
            );
        }
        let mut layouts = self.layouts.borrow_mut();
        let index = layouts.iter().position(|l| l == text).unwrap_or_else(|| {
            layouts.push(text.to_string());
            layouts.len() - 1
        });
        Ok(index as f64)
    }

    /// Every element the layouts use is given, and every element given is used.
    fn check_layout_elements(
        &self,
        model: ModelKind,
        layouts: &[String],
        inputs: &[Option<Source>],
        spans: &[std::ops::Range<usize>],
        missing: &dyn Fn(&str) -> std::ops::Range<usize>,
    ) -> Result<(), StudyError> {
        if !model.spec().layouts {
            return Ok(());
        }
        let default = [DEFAULT_LAYOUT.to_string()];
        let layouts = if layouts.is_empty() { &default[..] } else { layouts };
        let mut used = [false; ELEMENTS.len()];
        for l in layouts {
            for e in Network::parse(l).expect("validated").elements() {
                used[e] = true;
            }
        }
        let given = |name: &str| model.input_index(name).is_some_and(|i| inputs[i].is_some());
        let span = |name: &str| model.input_index(name).map(|i| spans[i].clone()).unwrap_or(0..0);
        for (e, name) in ELEMENTS.iter().enumerate() {
            let is_given = match *name {
                "c" => given("c") || given("c_copt"),
                "b" => true, // defaults to 0
                _ => given(name),
            };
            if used[e] && !is_given {
                let at = if given("layout") { span("layout") } else { missing(name) };
                return self.err(
                    at,
                    name,
                    format!("the layout uses element `{name}` but no value is given"),
                    format!("give `{name}` in [fixed] or [axes]"),
                );
            }
            let explicitly = if *name == "c" { given("c") || given("c_copt") } else { given(name) };
            if !used[e] && explicitly {
                let key = if *name == "c" && !given("c") { "c_copt" } else { name };
                return self.err(
                    span(key),
                    key,
                    format!("`{name}` is not in any of the study's layouts"),
                    format!("remove it, or use it in the layout (layouts: {})", layouts.join("; ")),
                );
            }
        }
        Ok(())
    }

    fn input_key(
        &self,
        model: ModelKind,
        key: &Spanned<String>,
        table: &str,
        road_ok: bool,
    ) -> Result<usize, StudyError> {
        let name = key.get_ref();
        match model.input_index(name) {
            Some(i) if model.inputs()[i].road && !road_ok => self.err(
                key.span(),
                &format!("{table}.{name}"),
                "road inputs belong in [road] (or [axes] to sweep them)",
                "move it to [road]",
            ),
            Some(i) => Ok(i),
            None => {
                let hint = format!("{model} accepts: {}", input_names(model));
                self.err(key.span(), &format!("{table}.{name}"), format!("`{name}` is not an input of {model}"), hint)
            }
        }
    }

    fn claim(
        &self,
        inputs: &mut [Option<Source>],
        spans: &mut [std::ops::Range<usize>],
        i: usize,
        key: &Spanned<String>,
        table: &str,
    ) -> Result<(), StudyError> {
        if inputs[i].is_some() {
            return self.err(
                key.span(),
                &format!("{table}.{}", key.get_ref()),
                "given twice",
                "give each parameter once: in [fixed], [axes] or [road]",
            );
        }
        spans[i] = key.span();
        Ok(())
    }

    /// A single number (or, for a label input such as `class`, one of its labels).
    fn scalar(&self, model: ModelKind, i: usize, value: &Spanned<toml::Value>, key: &str) -> Result<f64, StudyError> {
        let input = &model.inputs()[i];
        match (input.kind, value.get_ref()) {
            (Kind::Label(labels), toml::Value::String(s)) => match labels.iter().position(|l| l == s) {
                Some(p) => Ok(p as f64),
                None => self.err(
                    value.span(),
                    key,
                    format!("unknown {} {s:?}", input.name),
                    format!("one of {}", labels.join(", ")),
                ),
            },
            (Kind::Label(labels), _) => {
                self.err(value.span(), key, "expected a string", format!("one of {}", labels.join(", ")))
            }
            (Kind::Layout, toml::Value::String(s)) => self.layout(s, value.span(), key),
            (Kind::Layout, _) => self.err(value.span(), key, "expected a layout string", LAYOUT_HINT),
            (_, toml::Value::Float(x)) if x.is_nan() => {
                self.err(value.span(), key, "nan is not a value", format!("a number in {}", input.unit))
            }
            (_, toml::Value::Float(x)) => Ok(*x),
            (_, toml::Value::Integer(x)) => Ok(*x as f64),
            (_, toml::Value::String(s)) if s == "inf" => Ok(f64::INFINITY),
            _ => self.err(
                value.span(),
                key,
                format!("expected a number, found {}", type_name(value.get_ref())),
                format!("a number in {} (for example `{} = 1.0`)", input.unit, input.name),
            ),
        }
    }

    fn axis(&self, model: ModelKind, i: usize, value: &Spanned<toml::Value>) -> Result<AxisValues, StudyError> {
        let key = format!("axes.{}", model.inputs()[i].name);
        let span = value.span();
        let values = match value.get_ref() {
            toml::Value::Array(items) => {
                if items.is_empty() {
                    return self.err(
                        span,
                        &key,
                        "an axis needs at least one value",
                        "a list such as [1.0, 2.0], or { linspace = [a, b, n] }",
                    );
                }
                let mut out = Vec::with_capacity(items.len());
                for item in items {
                    out.push(self.scalar(model, i, &Spanned::new(span.clone(), item.clone()), &key)?);
                }
                AxisValues::List(out)
            }
            toml::Value::Table(t) => self.spaced(model, i, t, span.clone(), &key)?,
            _ => AxisValues::List(vec![self.scalar(model, i, value, &key)?]),
        };
        if values.len() > MAX_AXIS {
            return self.err(
                span,
                &key,
                format!("{} values is more than an axis can have", values.len()),
                format!("at most {MAX_AXIS}"),
            );
        }
        Ok(values)
    }

    fn spaced(
        &self,
        model: ModelKind,
        i: usize,
        t: &toml::Table,
        span: std::ops::Range<usize>,
        key: &str,
    ) -> Result<AxisValues, StudyError> {
        let hint = "{ linspace = [a, b, n] } or { logspace = [a, b, n] } with n >= 1 (logspace: a, b > 0)";
        if t.len() != 1 || matches!(model.inputs()[i].kind, Kind::Label(_)) {
            return self.err(span, key, "an axis table has exactly one key, linspace or logspace", hint);
        }
        let (kind, spec) = t.iter().next().expect("one entry");
        let nums: Option<Vec<f64>> = spec
            .as_array()
            .map(|a| a.iter().map(|v| v.as_float().or(v.as_integer().map(|x| x as f64))).collect())
            .unwrap_or(None);
        let n_ok = spec.as_array().and_then(|a| a.get(2)).and_then(toml::Value::as_integer);
        let (Some(nums), Some(n)) = (nums, n_ok) else {
            return self.err(span, key, format!("`{kind}` needs [a, b, n] with numbers a, b and an integer n"), hint);
        };
        if nums.len() != 3 || n < 1 || !nums[0].is_finite() || !nums[1].is_finite() {
            return self.err(span, key, format!("invalid {kind} {nums:?}"), hint);
        }
        let (a, b, n) = (nums[0], nums[1], n as u64);
        match kind.as_str() {
            "linspace" => Ok(AxisValues::Linspace { a, b, n }),
            "logspace" if a > 0.0 && b > 0.0 => Ok(AxisValues::Logspace { a, b, n }),
            "logspace" => self.err(span, key, "logspace endpoints must be > 0 (they are values, not exponents)", hint),
            other => self.err(span, key, format!("unknown axis form `{other}`"), hint),
        }
    }

    fn road(
        &self,
        model: ModelKind,
        road: &Spanned<RawRoad>,
        inputs: &mut [Option<Source>],
        spans: &mut [std::ops::Range<usize>],
    ) -> Result<Road, StudyError> {
        if let Err((why, fix)) = model.spec().road {
            return self.err(road.span(), "road", why, fix);
        }
        let r = road.get_ref();
        for (name, value) in [("class", &r.class), ("B", &r.B), ("w", &r.w), ("u", &r.u)] {
            if let Some(value) = value {
                let i = model.input_index(name).expect("road inputs are in every road model");
                let key = Spanned::new(value.span(), name.to_string());
                self.claim(inputs, spans, i, &key, "road")?;
                inputs[i] = Some(Source::Fixed(self.scalar(model, i, value, &format!("road.{name}"))?));
            }
        }
        self.check_road_values(model, inputs, spans)?;
        let band = match &r.band {
            None => Band::Hz(DEFAULT_BAND.0, DEFAULT_BAND.1),
            Some(b) => self.band(b)?,
        };
        let points = match &r.points {
            None => DEFAULT_ROAD_POINTS,
            Some(p) if (8..=MAX_FREQUENCIES).contains(p.get_ref()) => *p.get_ref() as usize,
            Some(p) => {
                return self.err(
                    p.span(),
                    "road.points",
                    format!("{} quadrature frequencies", p.get_ref()),
                    format!("an integer from 8 to {MAX_FREQUENCIES} (default {DEFAULT_ROAD_POINTS})"),
                );
            }
        };
        let method = match r.method.as_ref().map(|m| (m.get_ref().as_str(), m.span())) {
            None | Some(("auto", _)) => Method::Auto,
            Some(("exact", _)) => Method::Exact,
            Some(("quadrature", _)) => Method::Quadrature,
            Some((other, span)) => {
                return self.err(
                    span,
                    "road.method",
                    format!("unknown method {other:?}"),
                    "\"auto\" (certified: exact where it applies, adaptive quadrature elsewhere), \"exact\" or \"quadrature\" (the fixed grid of `points`)",
                );
            }
        };
        let rtol = match &r.rtol {
            None => crate::road::DEFAULT_RTOL,
            Some(t) if (crate::road::MIN_RTOL..=0.1).contains(t.get_ref()) => *t.get_ref(),
            Some(t) => {
                return self.err(
                    t.span(),
                    "road.rtol",
                    format!("a relative tolerance of {}", t.get_ref()),
                    format!(
                        "a number from {:e} to 0.1 (default {:e}): the accuracy every variance is certified to",
                        crate::road::MIN_RTOL,
                        crate::road::DEFAULT_RTOL
                    ),
                );
            }
        };
        let road = Road { band, points, method, rtol };
        self.check_method(model, road, inputs, road_span(r))?;
        Ok(road)
    }

    fn check_road_values(
        &self,
        model: ModelKind,
        inputs: &[Option<Source>],
        spans: &[std::ops::Range<usize>],
    ) -> Result<(), StudyError> {
        for (name, ok, hint) in [
            ("u", 0.0, "a speed > 0 in m/s"),
            ("B", 0.0, "a roughness > 0"),
            ("w", f64::NAN, "a waviness exponent, typically 2 (ISO 8608); 1 < w < 5 for a full band"),
        ] {
            let i = model.input_index(name).expect("road input");
            if let Some(Source::Fixed(v)) = inputs[i] {
                let bad = !v.is_finite() || (!ok.is_nan() && v <= ok);
                if bad {
                    return self.err(spans[i].clone(), &format!("road.{name}"), format!("{v} is not valid"), hint);
                }
            }
        }
        Ok(())
    }

    fn band(&self, b: &Spanned<toml::Value>) -> Result<Band, StudyError> {
        let hint = "[f_lo, f_hi] in Hz with 0 < f_lo < f_hi, or \"full\" (default [0.5, 80])";
        match b.get_ref() {
            toml::Value::String(s) if s == "full" => Ok(Band::Full),
            toml::Value::Array(a) if a.len() == 2 => {
                let lo = a[0].as_float().or(a[0].as_integer().map(|x| x as f64));
                let hi = a[1].as_float().or(a[1].as_integer().map(|x| x as f64));
                match (lo, hi) {
                    (Some(lo), Some(hi)) if lo > 0.0 && hi > lo && hi.is_finite() => Ok(Band::Hz(lo, hi)),
                    _ => self.err(b.span(), "road.band", "invalid band", hint),
                }
            }
            _ => self.err(b.span(), "road.band", "invalid band", hint),
        }
    }

    /// The exact (Lyapunov) path needs w = 2 and a full band, and does not apply to the half
    /// car's wheelbase delay; a full band needs 1 < w < 5 for the integrals to converge.
    fn check_method(
        &self,
        model: ModelKind,
        road: Road,
        inputs: &[Option<Source>],
        span: std::ops::Range<usize>,
    ) -> Result<(), StudyError> {
        let w_values = self.w_values(model, inputs);
        if road.band == Band::Full
            && let Some(w) = w_values.iter().find(|w| !(**w > 1.0 && **w < 5.0))
        {
            return self.err(
                span,
                "road.band",
                format!("the full-band integrals diverge for w = {w}"),
                "use a band [f_lo, f_hi], or 1 < w < 5",
            );
        }
        if road.method == Method::Exact {
            if let Err(why) = model.spec().exact {
                return self.err(
                    span,
                    "road.method",
                    why,
                    "use method = \"auto\" (certified adaptive quadrature) or \"quadrature\"",
                );
            }
            if let Some(w) = w_values.iter().find(|w| !crate::road::is_white_velocity(**w)) {
                return self.err(
                    span,
                    "road.method",
                    format!("the exact path needs white road velocity, w = 2, not {w}"),
                    "use w = 2 (or an ISO class), or method = \"auto\"",
                );
            }
        }
        Ok(())
    }

    /// Every value w takes in the study (2 for an ISO class or by default).
    fn w_values(&self, model: ModelKind, inputs: &[Option<Source>]) -> Vec<f64> {
        match inputs[model.input_index("w").expect("road input")] {
            Some(Source::Fixed(w)) => vec![w],
            _ => vec![2.0], // an axis of w is checked per point
        }
    }

    fn dims(&self, raw: &RawStudy, axes: &[Axis]) -> Result<Vec<Vec<usize>>, StudyError> {
        let mut group_of: Vec<Option<usize>> = vec![None; axes.len()];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        if let Some(zip) = raw.grid.as_ref().and_then(|g| g.get_ref().zip.as_ref()) {
            for group in zip.get_ref() {
                let mut members = Vec::new();
                for name in group {
                    let Some(a) = axes.iter().position(|a| a.name == name.get_ref()) else {
                        return self.err(
                            name.span(),
                            "grid.zip",
                            format!("`{}` is not an axis", name.get_ref()),
                            "zip groups list names from [axes]",
                        );
                    };
                    if group_of[a].is_some() {
                        return self.err(
                            name.span(),
                            "grid.zip",
                            format!("`{}` is in two zip groups", name.get_ref()),
                            "put each axis in at most one group",
                        );
                    }
                    group_of[a] = Some(groups.len());
                    members.push(a);
                }
                if let Some(&first) = members.first() {
                    let n = axes[first].values.len();
                    if let Some(&bad) = members.iter().find(|&&m| axes[m].values.len() != n) {
                        return self.err(
                            zip.span(),
                            "grid.zip",
                            format!(
                                "`{}` has {} values but `{}` has {n}",
                                axes[bad].name,
                                axes[bad].values.len(),
                                axes[first].name
                            ),
                            "axes zipped together need equal lengths",
                        );
                    }
                }
                members.sort_unstable();
                groups.push(members);
            }
        }
        // Each dimension sits at the place of its first member, in file order.
        let mut dims = Vec::new();
        for (a, group) in group_of.iter().enumerate() {
            match group {
                None => dims.push(vec![a]),
                Some(g) if groups[*g].first() == Some(&a) => dims.push(groups[*g].clone()),
                Some(_) => {}
            }
        }
        Ok(dims)
    }

    fn count_points(&self, axes: &[Axis], dims: &[Vec<usize>], raw: &RawStudy) -> Result<u64, StudyError> {
        let mut total: u64 = 1;
        for d in dims {
            total = match total.checked_mul(axes[d[0]].values.len()) {
                Some(t) => t,
                None => {
                    let span = raw.axes.as_ref().map(|a| a.span()).unwrap_or(0..0);
                    return self.err(
                        span,
                        "axes",
                        "the grid has more than 2^64 points",
                        "use fewer or shorter axes, or zip some of them",
                    );
                }
            };
        }
        Ok(total)
    }

    fn output(
        &self,
        model: ModelKind,
        raw: Option<&Spanned<RawOutput>>,
        road: bool,
        points: u64,
        general_layout: bool,
    ) -> Result<Output, StudyError> {
        let plain_only = |c: usize| general_layout && model.spec().plain_only.contains(&model.outputs()[c].name);
        let default_columns = || -> Vec<usize> {
            (0..model.outputs().len())
                .filter(|&c| {
                    !model.outputs()[c].on_request && (road || !model.outputs()[c].needs_road) && !plain_only(c)
                })
                .collect()
        };
        let Some(raw) = raw else {
            return Ok(Output {
                columns: default_columns(),
                plots: Vec::new(),
                frf: None,
                peak_band: DEFAULT_PEAK_BAND,
                summary: Vec::new(),
                reference: Vec::new(),
            });
        };
        let r = raw.get_ref();
        let columns = match &r.columns {
            None => default_columns(),
            Some(list) => {
                let mut cols = Vec::new();
                for name in list.get_ref() {
                    let Some(c) = model.output_index(name.get_ref()) else {
                        let names: Vec<&str> = model.outputs().iter().map(|c| c.name).collect();
                        return self.err(
                            name.span(),
                            "output.columns",
                            format!("`{}` is not an output of {model}", name.get_ref()),
                            format!("one of {}", names.join(", ")),
                        );
                    };
                    if model.outputs()[c].needs_road && !road {
                        return self.err(
                            name.span(),
                            "output.columns",
                            format!("`{}` needs a random road", name.get_ref()),
                            "add a [road] table (class or B, and u)",
                        );
                    }
                    if plain_only(c) {
                        return self.err(
                            name.span(),
                            "output.columns",
                            format!("`{}` is defined for the chapter's k | c | b layout only", name.get_ref()),
                            "remove it, or run the other layouts in a study of their own",
                        );
                    }
                    if !cols.contains(&c) {
                        cols.push(c);
                    }
                }
                cols.sort_unstable();
                cols
            }
        };
        let plots = match &r.plots {
            None => Vec::new(),
            Some(list) => {
                let mut out = Vec::new();
                for p in list.get_ref() {
                    let Some(kind) = PlotKind::parse(p.get_ref()) else {
                        let names: Vec<&str> = PlotKind::ALL.iter().map(|k| k.name()).collect();
                        return self.err(
                            p.span(),
                            "output.plots",
                            format!("unknown plot {:?}", p.get_ref()),
                            format!("one of {}", names.join(", ")),
                        );
                    };
                    out.push(kind);
                }
                out
            }
        };
        let frf = match r.frf.as_ref().map(|f| *f.get_ref()) {
            Some(true) => {
                let band = self.pair(r.frf_band.as_ref(), "output.frf_band", DEFAULT_PEAK_BAND)?;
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
                Some((band.0, band.1, n))
            }
            _ => None,
        };
        let peak_band = self.pair(r.peak_band.as_ref(), "output.peak_band", DEFAULT_PEAK_BAND)?;
        let summary = match &r.summary {
            None => Vec::new(),
            Some(list) => {
                let mut out = Vec::new();
                for s in list.get_ref() {
                    if model.input_index(s.get_ref()).is_none() && model.output_index(s.get_ref()).is_none() {
                        return self.err(
                            s.span(),
                            "output.summary",
                            format!("`{}` is not a column of {model}", s.get_ref()),
                            "name inputs or outputs of the model",
                        );
                    }
                    out.push(s.get_ref().clone());
                }
                out
            }
        };
        let mut reference = Vec::new();
        if let Some(table) = &r.reference {
            for (key, values) in table.get_ref() {
                if !summary.contains(key.get_ref()) {
                    return self.err(
                        key.span(),
                        "output.reference",
                        format!("`{}` is not in output.summary", key.get_ref()),
                        "reference values are printed beside summary columns: list the column in summary",
                    );
                }
                if values.get_ref().len() as u64 != points {
                    return self.err(
                        values.span(),
                        &format!("output.reference.{}", key.get_ref()),
                        format!("{} values for {points} points", values.get_ref().len()),
                        "give one published value per grid point",
                    );
                }
                reference.push((key.get_ref().clone(), values.get_ref().clone()));
            }
        }
        Ok(Output { columns, plots, frf, peak_band, summary, reference })
    }

    fn pair(
        &self,
        value: Option<&Spanned<Vec<f64>>>,
        key: &str,
        default: (f64, f64),
    ) -> Result<(f64, f64), StudyError> {
        match value {
            None => Ok(default),
            Some(v) => match v.get_ref().as_slice() {
                &[lo, hi] if lo > 0.0 && hi > lo && hi.is_finite() => Ok((lo, hi)),
                _ => self.err(
                    v.span(),
                    key,
                    format!("invalid band {:?}", v.get_ref()),
                    format!("[f_lo, f_hi] in Hz with 0 < f_lo < f_hi (default {default:?})"),
                ),
            },
        }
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
