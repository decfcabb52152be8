//! `[sample]` and `[sensitivity]`: the distribution axes (`{ uniform = [lo, hi] }`,
//! `{ log_uniform = [lo, hi] }`), the method, the count and the seed, and the Saltelli
//! design's outputs, each refused at its line with what would be valid.

use super::*;
use crate::numeric::sample::Method as SampleMethod;
use crate::study::sample::{BLOCKS, DEFAULT_BOOTSTRAP, Distribution, Sample, Sampled, Sensitivity};

/// The methods of `[sample] method`.
const METHODS: [&str; 3] = ["sobol", "lhs", "random"];
/// Most samples a group may have: the Sobol' construction's 2³², and one fewer for the
/// others (a Latin hypercube permutes strata numbered in 32 bits).
const MAX_SAMPLES: i64 = 1 << 32;
/// Fewest samples of a Saltelli design.
const MIN_SENSITIVITY_SAMPLES: i64 = 8;
/// Most bootstrap resamples.
const MAX_BOOTSTRAP: i64 = 100_000;

/// The distribution axes met in `[axes]`, with where they sit.
#[derive(Default)]
pub(super) struct SampledAxes {
    /// The sampled inputs, in file order.
    pub inputs: Vec<Sampled>,
    /// The line of each.
    pub spans: Vec<std::ops::Range<usize>>,
    /// How many list axes come before the first of them.
    pub after_axes: usize,
}

impl Validator<'_> {
    /// The distribution of an `[axes]` value, `None` when it is a list or a spaced axis.
    pub(super) fn distribution(
        &self,
        model: ModelKind,
        i: usize,
        value: &Spanned<toml::Value>,
    ) -> Result<Option<Distribution>, StudyError> {
        let Some(table) = value.get_ref().as_table() else { return Ok(None) };
        let Some((kind, spec)) = table.iter().next().filter(|(k, _)| matches!(k.as_str(), "uniform" | "log_uniform"))
        else {
            return Ok(None);
        };
        let input = &model.inputs()[i];
        let key = format!("axes.{}", input.name);
        let span = value.span();
        let hint = "{ uniform = [lo, hi] } or { log_uniform = [lo, hi] } with lo < hi (log_uniform: lo > 0)";
        if table.len() != 1 {
            return self.err(span, &key, format!("a `{kind}` axis has exactly one key"), hint);
        }
        if input.kind != Kind::F64 {
            return self.err(
                span,
                &key,
                format!("`{}` is not a continuous input and cannot be sampled", input.name),
                "list its values as an axis: labels and layouts are swept, not drawn",
            );
        }
        if input.name == "w" {
            return self.err(
                span,
                &key,
                "the road's waviness w cannot be sampled (the road's weights are computed once per value of w)",
                "list the values of w as an axis, e.g. w = [1.5, 2.0, 2.5]",
            );
        }
        let bounds: Option<Vec<f64>> = spec.as_array().filter(|a| a.len() == 2).and_then(|a| {
            a.iter().map(|v| v.as_float().or(v.as_integer().map(|x| x as f64))).collect::<Option<Vec<f64>>>()
        });
        let Some([lo, hi]) = bounds.as_deref().map(|b| [b[0], b[1]]) else {
            return self.err(span, &key, format!("`{kind}` needs [lo, hi], two numbers"), hint);
        };
        if !lo.is_finite() || !hi.is_finite() {
            return self.err(span, &key, format!("{kind} [{lo}, {hi}] has an end that is not finite"), hint);
        }
        if lo >= hi {
            return self.err(span, &key, format!("{kind} [{lo}, {hi}]: lo is not below hi"), hint);
        }
        if kind == "log_uniform" && lo <= 0.0 {
            return self.err(
                span,
                &key,
                format!("log_uniform [{lo}, {hi}] needs lo > 0 (it is uniform in the logarithm)"),
                "use { uniform = [lo, hi] } for a range that reaches 0, or a positive lo",
            );
        }
        for end in [lo, hi] {
            self.scalar(model, i, &Spanned::new(span.clone(), toml::Value::Float(end)), &key)?;
        }
        Ok(Some(match kind.as_str() {
            "uniform" => Distribution::Uniform { lo, hi },
            _ => Distribution::LogUniform { lo, hi },
        }))
    }

    /// The sample group: `[sample]` with the distribution axes, and `[sensitivity]`, every
    /// error kept; `None` without a group (or when it is refused: the study's inputs are then
    /// incomplete).
    pub(super) fn sample(
        &self,
        model: ModelKind,
        raw: &RawStudy,
        sampled: SampledAxes,
        dims: &[Vec<usize>],
        road: bool,
    ) -> Option<Sample> {
        let SampledAxes { inputs, spans, after_axes } = sampled;
        let Some(table) = &raw.sample else {
            self.keep(self.no_sample(raw, &inputs, &spans));
            return None;
        };
        let s = table.get_ref();
        let refuse = |result: Result<(), StudyError>| {
            self.kept_input(result);
            None
        };
        if inputs.is_empty() {
            // distribution axes refused already leave the group empty
            if !self.incomplete.get() {
                return refuse(self.err(
                    table.span(),
                    "sample",
                    "[sample] is given but no axis is a distribution",
                    "make the inputs to sample distributions in [axes], e.g. k = { uniform = [2e4, 6e4] }, c = { log_uniform = [500.0, 5000.0] }",
                ));
            }
            return None;
        }
        if raw.optimize.is_some() {
            return refuse(self.err(
                table.span(),
                "sample",
                "a study cannot both sample designs and optimise them",
                "sample in one study and optimise in another (an optimisation runs at each point of list axes)",
            ));
        }
        let method = self.kept_input(self.sample_method(s));
        let n = method.and_then(|method| self.kept_input(self.sample_count(s, method)));
        let seed = self.kept(self.sample_seed(s)).unwrap_or(1);
        let (Some(method), Some(n)) = (method, n) else { return None };
        let sensitivity = match &raw.sensitivity {
            None => None,
            Some(_) if method != SampleMethod::Sobol => {
                let span = s.method.as_ref().map(|m| m.span()).unwrap_or_else(|| table.span());
                self.keep(self.err(
                    span,
                    "sample.method",
                    "[sensitivity] estimates Sobol' indices from a Sobol' sample (the Saltelli design)",
                    "set method = \"sobol\" with n a power of two, or remove [sensitivity]",
                ));
                None
            }
            Some(table) => self.sensitivity(model, table, road, n),
        };
        self.kept_input(self.check_group(&inputs, &spans, sensitivity.is_some()))?;
        let place = dims.iter().filter(|d| d[0] < after_axes).count();
        let blocks = BLOCKS.iter().copied().chain(inputs.iter().map(|s| s.name)).map(String::from).collect();
        Some(Sample { method, n: n as u64, seed, inputs, place, sensitivity, blocks })
    }

    /// The error of a study without `[sample]` that needs one (none when `[sample]` was
    /// refused: it was reported).
    fn no_sample(
        &self,
        raw: &RawStudy,
        inputs: &[Sampled],
        spans: &[std::ops::Range<usize>],
    ) -> Result<(), StudyError> {
        if self.refused("sample") {
            self.incomplete.set(true);
            return Ok(());
        }
        if let Some(sensitivity) = &raw.sensitivity {
            return self.err(
                sensitivity.span(),
                "sensitivity",
                "[sensitivity] needs a Sobol' sample of the inputs and the study has no [sample]",
                "make the inputs distributions, k = { uniform = [2e4, 6e4] }, and add [sample] with method = \"sobol\" and n = 1024",
            );
        }
        if let (Some(first), Some(span)) = (inputs.first(), spans.first()) {
            return self.err(
                span.clone(),
                &format!("axes.{}", first.name),
                "a distribution axis needs [sample], which says how many samples to draw and how",
                "add [sample] with method = \"sobol\", n = 1024 (a power of two) and seed = 1",
            );
        }
        Ok(())
    }

    /// `[sample] method`.
    fn sample_method(&self, s: &raw::RawSample) -> Result<SampleMethod, StudyError> {
        match s.method.as_ref().map(|m| m.get_ref().as_str()) {
            None | Some("sobol") => Ok(SampleMethod::Sobol),
            Some("lhs") => Ok(SampleMethod::Lhs),
            Some("random") => Ok(SampleMethod::Random),
            Some(other) => {
                let close = did_you_mean(other, &METHODS).map(|c| format!("did you mean `{c}`? ")).unwrap_or_default();
                let span = s.method.as_ref().expect("a method").span();
                self.err(
                    span,
                    "sample.method",
                    format!("unknown sampling method {}", echo::quoted(other)),
                    format!("{close}one of \"sobol\" (scrambled Sobol', n a power of two), \"lhs\" (Latin hypercube), \"random\""),
                )
            }
        }
    }

    /// `[sample] n`, for `method`.
    fn sample_count(&self, s: &raw::RawSample, method: SampleMethod) -> Result<i64, StudyError> {
        let n = *s.n.get_ref();
        let most = if method == SampleMethod::Sobol { MAX_SAMPLES } else { MAX_SAMPLES - 1 };
        if !(1..=most).contains(&n) {
            return self.err(s.n.span(), "sample.n", format!("n = {n} samples"), format!("1 to {most}"));
        }
        if method == SampleMethod::Sobol && !(n as u64).is_power_of_two() {
            let below = 1u64 << (63 - (n as u64).leading_zeros());
            return self.err(
                s.n.span(),
                "sample.n",
                format!("n = {n} is not a power of two, which a Sobol' sample needs to keep its balance"),
                format!("use n = {below} or {}, or method = \"lhs\" for any n", below * 2),
            );
        }
        Ok(n)
    }

    /// `[sample] seed`.
    fn sample_seed(&self, s: &raw::RawSample) -> Result<u64, StudyError> {
        match &s.seed {
            None => Ok(1),
            Some(seed) if *seed.get_ref() >= 0 => Ok(*seed.get_ref() as u64),
            Some(seed) => self.err(seed.span(), "sample.seed", format!("seed = {}", seed.get_ref()), "a seed >= 0"),
        }
    }

    /// The sampled inputs fit the sequence (the Saltelli design draws A and B from one
    /// sequence of 2d dimensions) and, with `[sensitivity]`, none is a block's name.
    fn check_group(
        &self,
        inputs: &[Sampled],
        spans: &[std::ops::Range<usize>],
        sensitivity: bool,
    ) -> Result<(), StudyError> {
        let needed = inputs.len() * if sensitivity { 2 } else { 1 };
        if needed > crate::numeric::sample::MAX_DIMS {
            return self.err(
                spans[0].clone(),
                &format!("axes.{}", inputs[0].name),
                format!("{} sampled inputs need {needed} dimensions of the sequence", inputs.len()),
                format!(
                    "sample at most {} inputs ({} with [sensitivity])",
                    crate::numeric::sample::MAX_DIMS,
                    crate::numeric::sample::MAX_DIMS / 2
                ),
            );
        }
        if sensitivity && let Some(k) = inputs.iter().position(|s| BLOCKS.contains(&s.name)) {
            return self.err(
                spans[k].clone(),
                &format!("axes.{}", inputs[k].name),
                format!("`{}` cannot be an input of the Saltelli design: its rows would share the label of the {} matrix in the `block` column", inputs[k].name, inputs[k].name),
                "sample the road's roughness through `class` as a list axis, or drop [sensitivity]",
            );
        }
        Ok(())
    }

    /// `[sensitivity]`: its outputs (each refused at its line, the others read on) and the
    /// bootstrap; `None` when it is refused.
    fn sensitivity(
        &self,
        model: ModelKind,
        table: &Spanned<raw::RawSensitivity>,
        road: bool,
        n: i64,
    ) -> Option<Sensitivity> {
        let t = table.get_ref();
        if t.outputs.get_ref().is_empty() {
            self.keep(self.err(
                t.outputs.span(),
                "sensitivity.outputs",
                "no outputs",
                "name the outputs whose indices to estimate, e.g. outputs = [\"rms_body_acc_wk\", \"dlc\"]",
            ));
            return None;
        }
        if n < MIN_SENSITIVITY_SAMPLES {
            self.keep(self.err(
                table.span(),
                "sensitivity",
                format!("n = {n} samples are too few for indices and their bootstrap"),
                format!("at least n = {MIN_SENSITIVITY_SAMPLES} in [sample] (better 1024 or more)"),
            ));
        }
        let mut outputs = Vec::new();
        for name in t.outputs.get_ref() {
            if let Some(c) = self.kept(self.sensitivity_output(model, name, road, &outputs)) {
                outputs.push(c);
            }
        }
        let bootstrap = match &t.bootstrap {
            None => Some(DEFAULT_BOOTSTRAP),
            Some(b) if (2..=MAX_BOOTSTRAP).contains(b.get_ref()) => Some(*b.get_ref() as u64),
            Some(b) => self.kept(self.err(
                b.span(),
                "sensitivity.bootstrap",
                format!("bootstrap = {}", b.get_ref()),
                format!("2 to {MAX_BOOTSTRAP} resamples (default {DEFAULT_BOOTSTRAP}): a spread needs two"),
            )),
        };
        let valid = n >= MIN_SENSITIVITY_SAMPLES && outputs.len() == t.outputs.get_ref().len();
        valid.then_some(Sensitivity { outputs, bootstrap: bootstrap? })
    }

    /// One output of `[sensitivity] outputs` (`chosen`: those before it).
    fn sensitivity_output(
        &self,
        model: ModelKind,
        name: &Spanned<String>,
        road: bool,
        chosen: &[usize],
    ) -> Result<usize, StudyError> {
        let names: Vec<&str> = model.outputs().iter().map(|o| o.name).collect();
        let Some(c) = model.output_index(name.get_ref()) else {
            let close =
                did_you_mean(name.get_ref(), &names).map(|c| format!("did you mean `{c}`? ")).unwrap_or_default();
            return self.err(
                name.span(),
                "sensitivity.outputs",
                format!("`{}` is not an output of {model}", echo::short(name.get_ref())),
                format!("{close}name one of {}", names.join(", ")),
            );
        };
        let output = &model.outputs()[c];
        if output.kind != Kind::F64 {
            return self.err(
                name.span(),
                "sensitivity.outputs",
                format!("`{}` is not a number", output.name),
                "name numeric outputs (for comfort, rms_body_acc_wk)",
            );
        }
        if output.needs_road && !road {
            return self.err(
                name.span(),
                "sensitivity.outputs",
                format!("`{}` is a road statistic and the study has no road", output.name),
                "add a [road] table",
            );
        }
        if chosen.contains(&c) {
            return self.err(name.span(), "sensitivity.outputs", format!("`{}` twice", output.name), "name each once");
        }
        Ok(c)
    }

    /// Both ends of every sampled input make a valid car, with the study's list axes at their
    /// first value and the other sampled inputs at the middle of their distributions (not
    /// at a sample, so that the answer does not depend on the seed).
    pub(super) fn check_sample_bounds(
        &self,
        study: &Study,
        spans: &[std::ops::Range<usize>],
    ) -> Result<(), StudyError> {
        let Some(sample) = &study.sample else { return Ok(()) };
        let mut base = study.first_point();
        for s in &sample.inputs {
            base[s.input] = s.distribution.at(0.5);
        }
        for s in &sample.inputs {
            let (lo, hi) = s.distribution.bounds();
            self.check_bounds(study, spans, &base, (s.input, s.name), [lo, hi], &format!("axes.{}", s.name))?;
        }
        Ok(())
    }
}
