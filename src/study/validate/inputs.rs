//! The inputs of a study: each key placed (`[fixed]`, `[axes]`, `[road]`) once, its values
//! checked (scalars, lists, linspace/logspace, the model's own labels), the given keys
//! against those labels, and the values every point shares against the model.

use super::road::road_range;
use super::*;

/// The texts a study's label inputs index: those of the model's own label input
/// ([`LabelInput`]), met in `[fixed]` and `[axes]` in file order, and the names a table of
/// the study gives its named inputs ([`NamedInput`]); the part of `[fixed]` and `[axes]`
/// that the study keeps as `Study::labels` and `Study::named`.
pub(super) struct Texts {
    /// The own label input's texts, each once.
    pub own: Vec<String>,
    /// The names the named inputs' values index.
    pub names: Names,
}

/// The names of a study table's entries that the model's named inputs name (the `[dampers]`
/// curves), as the table's section returns them.
#[derive(Default)]
pub(super) struct Names {
    /// The entries read, in file order: the values index them.
    pub read: Vec<String>,
    /// The entries refused at their own line (a value naming one is not reported again).
    pub refused: Vec<String>,
}

impl Validator<'_> {
    /// A point's inputs that conflict using fixed values only are a study-level error (the
    /// grid cannot change them), and so is a fixed value out of its range.
    pub(super) fn check_fixed_resolution(
        &self,
        study: &Study,
        spans: &[std::ops::Range<usize>],
    ) -> Result<(), StudyError> {
        let mut values = study.first_point();
        let is_fixed =
            |k: &str| study.model.input_index(k).is_some_and(|i| matches!(study.inputs[i], Some(Source::Fixed(_))));
        let span_of = |k: &str| study.model.input_index(k).map(|i| spans[i].clone()).unwrap_or(0..0);
        let Err(e) = study.model.resolve(&mut values) else { return self.check_fixed_values(study, spans) };
        let given = |k: &str| study.model.input_index(k).is_some_and(|i| study.given(i));
        if e.keys.iter().filter(|k| given(k)).all(|k| is_fixed(k)) {
            let key = e.keys.iter().copied().find(|k| given(k)).unwrap_or("");
            return self.err(
                span_of(key),
                key,
                e.message,
                "every point has these values: correct or remove one of the keys",
            );
        }
        Ok(())
    }

    /// A fixed value out of its range (a stiffness of 0, a negative mass ratio) is refused at
    /// its line, with the range, whatever the axes: the rule that refuses a bound of a
    /// distribution or a design input ([`Self::check_bounds`]), applied to the fixed values
    /// on a few points of the axes, so that an axis value invalid in itself does not hide
    /// them. A fixed value is refused when no such point makes a valid car and one of them
    /// finds the value itself, or a parameter it alone gives (m_n from `mn_ms`), invalid.
    pub(super) fn check_fixed_values(&self, study: &Study, spans: &[std::ops::Range<usize>]) -> Result<(), StudyError> {
        let uniform = study.axes.is_empty() && study.sample.is_none() && study.optimize.is_none();
        let mut blamed = None;
        for base in probe_points(study) {
            let mut values = base;
            if study.model.resolve(&mut values).is_err() {
                continue; // a disagreement of the axes' values: a status of those points
            }
            match study.model.check_car(&values, &study.labels) {
                Ok(()) => return Ok(()),
                Err(crate::models::ModelError::InvalidParameter { name, value, requirement }) if blamed.is_none() => {
                    blamed = match fixed_source(study, &base, name, value) {
                        Some(i) => Some((Some(i), name, value, requirement)),
                        // every point is this one: the parameter, wherever it comes from
                        None if uniform => Some((None, name, value, requirement)),
                        None => None,
                    };
                }
                Err(_) => {}
            }
        }
        let Some((source, name, value, requirement)) = blamed else { return Ok(()) };
        let Some(i) = source else {
            return self.err(
                0..0,
                name,
                format!("{value} is invalid: {requirement}"),
                "every point has this value: correct it",
            );
        };
        let key = study.model.inputs()[i].name;
        let problem = if key == name {
            format!("{value} is invalid: {requirement}")
        } else {
            let Some(Source::Fixed(given)) = study.inputs[i] else { unreachable!("a fixed source") };
            format!("{given} makes {name} = {value}, which is invalid: {name} {requirement}")
        };
        self.err(spans[i].clone(), key, problem, "every point has this value: correct it")
    }

    /// A value of `[fixed]` or `[axes]`: a text of one of the model's label inputs (its
    /// index in `texts`), else a [`Self::scalar`].
    pub(super) fn given_value(
        &self,
        model: ModelKind,
        i: usize,
        value: &Spanned<toml::Value>,
        key: &str,
        texts: &mut Texts,
    ) -> Result<f64, StudyError> {
        let span = value.span();
        match (model.inputs()[i].kind, value.get_ref()) {
            (Kind::OwnLabel, text) => {
                let labels = model.spec().labels.as_ref().expect("a model with a label input has its hook");
                match text {
                    toml::Value::String(s) => self.own_label(labels, s, span, key, &mut texts.own),
                    _ => self.err(span, key, labels.not_a_string, labels.hint),
                }
            }
            (Kind::Named, text) => {
                let named = model.spec().named.as_ref().expect("a model with named inputs has its hook");
                match text {
                    toml::Value::String(s) => self.named_label(named, s, span, key, &texts.names),
                    _ => self.err(span, key, named.not_a_string.0, named.not_a_string.1),
                }
            }
            _ => self.scalar(model, i, value, key),
        }
    }

    /// Checks a value of the model's own label input (a layout) through the model; returns
    /// its index in the study's list of them, `texts`, where it is added when new.
    fn own_label(
        &self,
        labels: &LabelInput,
        text: &str,
        span: std::ops::Range<usize>,
        key: &str,
        texts: &mut Vec<String>,
    ) -> Result<f64, StudyError> {
        if let Err((problem, hint)) = (labels.parse)(text, &echo::quoted(text)) {
            return self.err(span, key, problem, hint);
        }
        let index = texts.iter().position(|l| l == text).unwrap_or_else(|| {
            texts.push(text.to_string());
            texts.len() - 1
        });
        Ok(index as f64)
    }

    /// A value of the model's named label inputs ([`NamedInput`]): its index among the names
    /// the study's table gives.
    fn named_label(
        &self,
        named: &NamedInput,
        name: &str,
        span: std::ops::Range<usize>,
        key: &str,
        names: &Names,
    ) -> Result<f64, StudyError> {
        match names.read.iter().position(|c| c == name) {
            Some(p) => Ok(p as f64),
            // a name refused: reported at its own line
            None if names.refused.iter().any(|c| c == name) => Err(already_reported()),
            None => {
                let (problem, hint) = (named.unknown)(&echo::quoted(name));
                self.err(span, key, problem, hint)
            }
        }
    }

    /// The model's label input, where the model does not take it ([`LabelInput::taken`]):
    /// refused at the first of its keys given.
    pub(super) fn refuse_labels(
        &self,
        model: ModelKind,
        inputs: &[Option<Source>],
        spans: &[std::ops::Range<usize>],
    ) -> Result<(), StudyError> {
        let Some(Err(refusal)) = model.spec().labels.as_ref().map(|l| &l.taken) else { return Ok(()) };
        for &name in refusal.keys {
            if let Some(i) = model.input_index(name).filter(|&i| inputs[i].is_some()) {
                return self.err(spans[i].clone(), name, refusal.problem, refusal.hint);
            }
        }
        Ok(())
    }

    /// The given inputs against the study's labels, as the model checks them (each error
    /// kept).
    pub(super) fn check_labels(
        &self,
        model: ModelKind,
        labels: &[String],
        given: &[bool],
        spans: &[std::ops::Range<usize>],
        missing: &dyn Fn(&str) -> std::ops::Range<usize>,
    ) -> Result<(), StudyError> {
        let Some(hook) = &model.spec().labels else { return Ok(()) };
        let given = |name: &str| model.input_index(name).is_some_and(|i| given[i]);
        let span = |name: &str| model.input_index(name).map(|i| spans[i].clone()).unwrap_or(0..0);
        let label_input = model.inputs().iter().find(|i| matches!(i.kind, Kind::OwnLabel)).map_or("", |i| i.name);
        for problem in (hook.check_given)(labels, &given) {
            let at = match problem.at_labels {
                true if given(label_input) => span(label_input),
                true => missing(problem.key),
                false => span(problem.key),
            };
            self.keep(self.err(at, problem.key, problem.message, problem.hint));
        }
        Ok(())
    }

    pub(super) fn input_key(
        &self,
        model: ModelKind,
        key: &Spanned<String>,
        table: &str,
        road_ok: bool,
    ) -> Result<usize, StudyError> {
        let name = key.get_ref();
        match model.input_index(name) {
            Some(i) if model.inputs()[i].road && !road_ok => {
                // the road lacks it: not reported again as missing
                self.incomplete.set(true);
                self.err(
                    key.span(),
                    &format!("{table}.{}", echo::short(name)),
                    "road inputs belong in [road] (or [axes] to sweep them)",
                    "move it to [road]",
                )
            }
            Some(i) => Ok(i),
            None => {
                self.nonlinear_key(model, key, table)?;
                let names: Vec<&str> = model.inputs().iter().map(|i| i.name).collect();
                let hint = match did_you_mean(name, &names) {
                    Some(close) => {
                        // a misspelt input: not reported again as missing
                        self.incomplete.set(true);
                        format!("did you mean `{close}`? ({model} accepts: {})", input_names(model))
                    }
                    None => format!("{model} accepts: {}", input_names(model)),
                };
                let name = echo::short(name);
                self.err(key.span(), &format!("{table}.{name}"), format!("`{name}` is not an input of {model}"), hint)
            }
        }
    }

    pub(super) fn claim(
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
                &format!("{table}.{}", echo::short(key.get_ref())),
                "given twice",
                "give each parameter once: in [fixed], [axes] or [road]",
            );
        }
        spans[i] = key.span();
        Ok(())
    }

    /// A single number (or, for a label input such as `class`, one of its labels), within
    /// its input's range where it has one ([`road_range`]).
    pub(super) fn scalar(
        &self,
        model: ModelKind,
        i: usize,
        value: &Spanned<toml::Value>,
        key: &str,
    ) -> Result<f64, StudyError> {
        let x = self.scalar_value(model, i, value, key)?;
        self.in_range(model, i, x, value.span(), key)?;
        Ok(x)
    }

    /// Refuses `x` for input `i` when it is out of the input's range ([`road_range`]).
    pub(super) fn in_range(
        &self,
        model: ModelKind,
        i: usize,
        x: f64,
        span: std::ops::Range<usize>,
        key: &str,
    ) -> Result<(), StudyError> {
        let input = &model.inputs()[i];
        match road_range(input.name).filter(|_| input.road) {
            Some((within, range)) if !within(x) => self.err(span, key, format!("{x:?} is out of range"), range),
            _ => Ok(()),
        }
    }

    fn scalar_value(
        &self,
        model: ModelKind,
        i: usize,
        value: &Spanned<toml::Value>,
        key: &str,
    ) -> Result<f64, StudyError> {
        let input = &model.inputs()[i];
        match (input.kind, value.get_ref()) {
            (Kind::Label(labels), toml::Value::String(s)) => match labels.iter().position(|l| l == s) {
                Some(p) => Ok(p as f64),
                None => self.err(
                    value.span(),
                    key,
                    format!("unknown {} {}", input.name, echo::quoted(s)),
                    format!("one of {}", labels.join(", ")),
                ),
            },
            (Kind::Label(labels), _) => {
                self.err(value.span(), key, "expected a string", format!("one of {}", labels.join(", ")))
            }
            // read with their texts by [`Self::given_value`]: `[road]` and `[sample]` have none
            (Kind::OwnLabel | Kind::Named, _) => self.err(
                value.span(),
                key,
                format!("`{}` is a label input: its texts are given in [fixed] or [axes]", input.name),
                format!("give `{}` in [fixed], or sweep it in [axes]", input.name),
            ),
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

    pub(super) fn axis(
        &self,
        model: ModelKind,
        i: usize,
        value: &Spanned<toml::Value>,
        texts: &mut Texts,
    ) -> Result<AxisValues, StudyError> {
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
                    out.push(self.given_value(model, i, &Spanned::new(span.clone(), item.clone()), &key, texts)?);
                }
                AxisValues::List(out)
            }
            toml::Value::Table(t) => self.spaced(model, i, t, span.clone(), &key)?,
            _ => AxisValues::List(vec![self.given_value(model, i, value, &key, texts)?]),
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

    pub(super) fn spaced(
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
        if !matches!(kind.as_str(), "linspace" | "logspace") {
            let forms = ["linspace", "logspace", "uniform", "log_uniform"];
            let close = did_you_mean(kind, &forms).map(|c| format!("did you mean `{c}`? ")).unwrap_or_default();
            return self.err(
                span,
                key,
                format!("`{}` is not a distribution nor a spacing of an axis", echo::short(kind)),
                format!(
                    "{close}an axis is a list, {{ linspace = [a, b, n] }} or {{ logspace = [a, b, n] }}; a sampled axis (with [sample]) is {{ uniform = [lo, hi] }} or {{ log_uniform = [lo, hi] }}, the only distributions there are"
                ),
            );
        }
        let nums: Option<Vec<f64>> = spec
            .as_array()
            .map(|a| a.iter().map(|v| v.as_float().or(v.as_integer().map(|x| x as f64))).collect())
            .unwrap_or(None);
        let n_ok = spec.as_array().and_then(|a| a.get(2)).and_then(toml::Value::as_integer);
        let (Some(nums), Some(n)) = (nums, n_ok) else {
            return self.err(
                span,
                key,
                format!("`{}` needs [a, b, n] with numbers a, b and an integer n", echo::short(kind)),
                hint,
            );
        };
        if nums.len() != 3 || n < 1 || !nums[0].is_finite() || !nums[1].is_finite() {
            return self.err(
                span,
                key,
                format!("invalid {} {}", echo::short(kind), echo::short(format_args!("{nums:?}"))),
                hint,
            );
        }
        let (a, b, n) = (nums[0], nums[1], n as u64);
        for end in [a, b] {
            self.in_range(model, i, end, span.clone(), key)?;
        }
        match kind.as_str() {
            "linspace" => Ok(AxisValues::Linspace { a, b, n }),
            "logspace" if a > 0.0 && b > 0.0 => Ok(AxisValues::Logspace { a, b, n }),
            "logspace" => self.err(span, key, "logspace endpoints must be > 0 (they are values, not exponents)", hint),
            other => self.err(span, key, format!("unknown axis form `{}`", echo::short(other)), hint),
        }
    }
}

/// The points a study's fixed values are tried at: every axis at its first, middle and last
/// value (a zip group's axes together, their lengths being equal), the sampled inputs at the
/// middle of their ranges and the design inputs at the centre of their box.
fn probe_points(study: &Study) -> Vec<crate::models::Values> {
    let mut base = study.first_point();
    for s in study.sample.iter().flat_map(|s| &s.inputs) {
        base[s.input] = s.distribution.at(0.5);
    }
    let at: [fn(u64) -> u64; 3] = [|_| 0, |n| (n - 1) / 2, |n| n - 1];
    at.iter()
        .map(|index| {
            let mut values = base;
            for axis in &study.axes {
                values[axis.input] = axis.values.value(index(axis.values.len()));
            }
            values
        })
        .collect()
}

/// The fixed input to blame for the invalid parameter `name` (of value `value`) at the point
/// `base`: the parameter itself when it is fixed; when it is derived (not given), the fixed
/// key that gives it, one without which it is undetermined (`mn_ms` for m_n), and of those
/// the one whose replacement by a valid `name` makes a valid car (`eta`, not `k2`, for a
/// negative k1 = η k2 a2/a1); `None` when it is an axis's or a design input's.
fn fixed_source(study: &Study, base: &crate::models::Values, name: &str, value: f64) -> Option<usize> {
    let fixed = |i: usize| matches!(study.inputs[i], Some(Source::Fixed(_)));
    let slot = study.model.input_index(name);
    if let Some(i) = slot.filter(|&i| study.given(i)) {
        return fixed(i).then_some(i);
    }
    let sources: Vec<usize> = (0..study.inputs.len())
        .filter(|&g| fixed(g) && study.model.inputs()[g].kind == Kind::F64)
        .filter(|&g| {
            let mut values = *base;
            values[g] = f64::NAN;
            study.model.resolve(&mut values).is_err_and(|e| e.keys.contains(&name))
        })
        .collect();
    let repairs = |g: usize| {
        let Some(slot) = slot else { return false };
        let mut values = *base;
        values[g] = f64::NAN;
        values[slot] = if value.is_finite() && value != 0.0 { value.abs() } else { 1.0 };
        study.model.resolve(&mut values).is_ok() && study.model.check_car(&values, &study.labels).is_ok()
    };
    sources.iter().copied().find(|&g| repairs(g)).or(sources.first().copied())
}
