//! `[optimize]`: the design inputs (each an input of the model given nowhere else, with
//! finite bounds lo < hi that make a valid car), one objective, the constraint expressions
//! and the trade-off curve, each refused at its line with what would be valid.

use super::*;
use crate::study::expr::Constraint;
use crate::study::optimize::{DEFAULT_MAX_EVALUATIONS, DEFAULT_STARTS, Optimize, Pareto, Vary};
use raw::RawOptimize;

/// Largest number of points of a trade-off curve.
const MAX_PARETO_POINTS: i64 = 10_000;

impl Validator<'_> {
    /// `[optimize]`: each entry checked, every error kept; `None` when it has no design
    /// input or no objective left (the study's inputs are then incomplete).
    pub(super) fn optimize(
        &self,
        model: ModelKind,
        raw: &Spanned<RawOptimize>,
        inputs: &[Option<Source>],
        spans: &mut [std::ops::Range<usize>],
        road: bool,
    ) -> Option<Optimize> {
        let r = raw.get_ref();
        let vary = self.vary(model, raw, inputs, spans);
        let objective = self.kept(self.objective(model, raw, road));
        let subject_to = self.subject_to(model, r.subject_to.as_ref(), road);
        let pareto = self.kept(self.trade_off(model, r.pareto.as_ref(), objective.map(|o| o.0), road)).flatten();
        let count = |v: &Option<Spanned<i64>>, key: &str, range: std::ops::RangeInclusive<i64>, default: usize| match v
        {
            None => Ok(default),
            Some(n) if range.contains(n.get_ref()) => Ok(*n.get_ref() as usize),
            Some(n) => self.err(
                n.span(),
                key,
                format!("{}", n.get_ref()),
                format!("an integer from {} to {} (default {default})", range.start(), range.end()),
            ),
        };
        let starts = self.kept(count(&r.starts, "optimize.starts", 1..=256, DEFAULT_STARTS)).unwrap_or(DEFAULT_STARTS);
        let max_evaluations = self
            .kept(count(&r.max_evaluations, "optimize.max_evaluations", 20..=1_000_000, DEFAULT_MAX_EVALUATIONS))
            .unwrap_or(DEFAULT_MAX_EVALUATIONS);
        let (Some(vary), Some((objective, maximize))) = (vary, objective) else {
            self.incomplete.set(true);
            return None;
        };
        Some(Optimize {
            vary,
            objective,
            objective_name: model.outputs()[objective].name,
            maximize,
            subject_to,
            pareto,
            starts,
            max_evaluations,
        })
    }

    /// `[optimize] vary`: the design inputs, each an input of the model given nowhere else
    /// with finite bounds lo < hi (each refused at its line, the others read on); `None` when
    /// none is left.
    fn vary(
        &self,
        model: ModelKind,
        raw: &Spanned<RawOptimize>,
        inputs: &[Option<Source>],
        spans: &mut [std::ops::Range<usize>],
    ) -> Option<Vec<Vary>> {
        let Some(table) = raw.get_ref().vary.as_ref().filter(|t| !t.get_ref().is_empty()) else {
            if !self.refused("optimize.vary") {
                self.keep(self.err(
                    raw.span(),
                    "optimize.vary",
                    "[optimize] varies nothing",
                    "give the design inputs and their bounds, e.g. vary = { k = [10000.0, 100000.0], c = [300.0, 10000.0] }",
                ));
            }
            return None;
        };
        let mut vary = Vec::new();
        for (key, value) in table.get_ref() {
            if let Some(v) = self.kept_input(self.design_input(model, key, value, inputs)) {
                spans[v.input] = key.span();
                vary.push(v);
            }
        }
        (!vary.is_empty()).then_some(vary)
    }

    /// One design input of `[optimize] vary` and its bounds.
    fn design_input(
        &self,
        model: ModelKind,
        key: &Spanned<String>,
        value: &Spanned<toml::Value>,
        inputs: &[Option<Source>],
    ) -> Result<Vary, StudyError> {
        let name = format!("optimize.vary.{}", echo::short(key.get_ref()));
        let i = self.input_key(model, key, "optimize.vary", true)?;
        let input = &model.inputs()[i];
        if input.kind != Kind::F64 {
            return self.err(
                key.span(),
                &name,
                format!("`{}` is not a continuous input", input.name),
                "vary numbers (stiffnesses, dampings, ratios); sweep labels and layouts as [axes]",
            );
        }
        if let Some(source) = inputs[i] {
            let place = match source {
                Source::Axis(_) => "an axis",
                Source::Sampled(_) => "a distribution axis",
                Source::Fixed(_) if input.road => "given in [road]",
                Source::Fixed(_) => "fixed",
            };
            return self.err(
                key.span(),
                &name,
                format!("`{}` is varied by [optimize] and also {place}", input.name),
                "an input is either a design input of the optimisation or given: remove one of the two",
            );
        }
        let bounds = match value.get_ref() {
            toml::Value::Array(a) if a.len() == 2 => a.iter().map(number).collect::<Option<Vec<f64>>>(),
            _ => None,
        };
        let Some([lo, hi]) = bounds.as_deref().map(|b| [b[0], b[1]]) else {
            return self.err(
                value.span(),
                &name,
                format!("expected [lo, hi], found {}", type_name(value.get_ref())),
                format!("two numbers in {}, e.g. {} = [{}, {}]", input.unit, input.name, 1.0, 10.0),
            );
        };
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return self.err(
                value.span(),
                &name,
                format!("bounds [{lo}, {hi}]: the lower bound must be below the upper, both finite"),
                "write [lo, hi] with lo < hi",
            );
        }
        for end in [lo, hi] {
            self.in_range(model, i, end, value.span(), &name)?;
        }
        Ok(Vary { input: i, name: input.name, lo, hi })
    }

    /// The objective: (output, whether maximised).
    fn objective(&self, model: ModelKind, raw: &Spanned<RawOptimize>, road: bool) -> Result<(usize, bool), StudyError> {
        let r = raw.get_ref();
        let (objective_key, maximize) = match (&r.minimize, &r.maximize) {
            (Some(m), None) => (m, false),
            (None, Some(m)) => (m, true),
            (Some(_), Some(m)) => {
                return self.err(
                    m.span(),
                    "optimize.maximize",
                    "both minimize and maximize given",
                    "keep one objective",
                );
            }
            (None, None) if self.refused("optimize.minimize") || self.refused("optimize.maximize") => {
                return Err(already_reported());
            }
            (None, None) => {
                return self.err(
                    raw.span(),
                    "optimize.minimize",
                    "[optimize] has no objective",
                    "add minimize = \"column\" (or maximize), e.g. minimize = \"rms_body_acc_wk\"",
                );
            }
        };
        let key = if maximize { "optimize.maximize" } else { "optimize.minimize" };
        Ok((self.optimized_output(model, objective_key, key, road)?, maximize))
    }

    /// `[optimize] pareto`: the curve against a second output (`None` when not asked for).
    fn trade_off(
        &self,
        model: ModelKind,
        raw: Option<&Spanned<raw::RawPareto>>,
        objective: Option<usize>,
        road: bool,
    ) -> Result<Option<Pareto>, StudyError> {
        let Some(p) = raw.map(|p| p.get_ref()) else { return Ok(None) };
        let against = self.optimized_output(model, &p.against, "optimize.pareto.against", road)?;
        if objective == Some(against) {
            return self.err(
                p.against.span(),
                "optimize.pareto.against",
                format!("the curve trades `{}` against itself", echo::short(p.against.get_ref())),
                "name another output (e.g. the objective rms_body_acc_wk against dlc)",
            );
        }
        let points = *p.points.get_ref();
        if !(2..=MAX_PARETO_POINTS).contains(&points) {
            return self.err(
                p.points.span(),
                "optimize.pareto.points",
                format!("{points} points"),
                format!("an integer from 2 to {MAX_PARETO_POINTS}"),
            );
        }
        Ok(Some(Pareto { against, name: model.outputs()[against].name, points: points as u64 }))
    }

    /// `[optimize] subject_to`: bounds `column <= number` or `column >= number` on inputs or
    /// on outputs an optimisation can use, never on a label (each refused at its line).
    fn subject_to(
        &self,
        model: ModelKind,
        list: Option<&Spanned<Vec<Spanned<String>>>>,
        road: bool,
    ) -> Vec<Constraint> {
        let entries = list.map(|l| l.get_ref().as_slice()).unwrap_or_default();
        entries.iter().filter_map(|entry| self.kept(self.constraint(model, entry, road))).collect()
    }

    /// One constraint of `[optimize] subject_to`.
    fn constraint(&self, model: ModelKind, entry: &Spanned<String>, road: bool) -> Result<Constraint, StudyError> {
        let (text, span) = (entry.get_ref(), entry.span());
        let c = Constraint::parse(text).or_else(|e| {
            self.err(
                span.clone(),
                "optimize.subject_to",
                format!("expression {}: {e}", echo::quoted(text)),
                "write `column <= number` or `column >= number`, e.g. \"rms_travel <= 0.01\"",
            )
        })?;
        if let Some((problem, hint)) = label_refusal(model, &c.column) {
            return self.err(
                span,
                "optimize.subject_to",
                format!("expression {}: {problem}", echo::quoted(text)),
                hint,
            );
        }
        if model.input_index(&c.column).is_none() {
            let named = Spanned::new(span.clone(), c.column.clone());
            self.optimized_output(model, &named, "optimize.subject_to", road).map_err(|e| match e {
                StudyError::Invalid { path, line, key, problem, hint } => StudyError::Invalid {
                    path,
                    line,
                    key,
                    problem: format!("expression {}: {problem}", echo::quoted(text)),
                    hint,
                },
                other => other,
            })?;
        }
        Ok(c)
    }

    /// An output an optimisation can use: a number the study can compute.
    fn optimized_output(
        &self,
        model: ModelKind,
        name: &Spanned<String>,
        key: &str,
        road: bool,
    ) -> Result<usize, StudyError> {
        let Some(c) = model.output_index(name.get_ref()) else {
            let names: Vec<&str> = model.outputs().iter().map(|c| c.name).collect();
            let hint = match did_you_mean(name.get_ref(), &names) {
                Some(close) => format!("did you mean `{close}`? (an output of {model})"),
                None => format!("one of {}", names.join(", ")),
            };
            return self.err(
                name.span(),
                key,
                format!("`{}` is not an output of {model}", echo::short(name.get_ref())),
                hint,
            );
        };
        let column = &model.outputs()[c];
        if let Some((problem, hint)) = label_refusal(model, column.name) {
            return self.err(name.span(), key, problem, hint);
        }
        if column.kind != Kind::F64 {
            return self.err(name.span(), key, format!("`{}` is not a number", column.name), "name a numeric output");
        }
        if column.needs_road && !road {
            return self.err(
                name.span(),
                key,
                format!("`{}` needs a random road", column.name),
                "add a [road] table (class or B, and u)",
            );
        }
        Ok(c)
    }

    /// Each design input's bounds make a valid car at the study's first point (a bound ≤ 0
    /// where the input must be positive is refused here, at its line).
    pub(super) fn check_vary_bounds(&self, study: &Study, spans: &[std::ops::Range<usize>]) -> Result<(), StudyError> {
        let Some(opt) = &study.optimize else { return Ok(()) };
        for v in &opt.vary {
            let base = study.first_point();
            self.check_bounds(
                study,
                spans,
                &base,
                (v.input, v.name),
                [v.lo, v.hi],
                &format!("optimize.vary.{}", v.name),
            )?;
        }
        Ok(())
    }

    /// Each of `bounds` of input `input` (its position and name) makes a valid car, with the
    /// study's other inputs at `base`.
    pub(super) fn check_bounds(
        &self,
        study: &Study,
        spans: &[std::ops::Range<usize>],
        base: &crate::models::Values,
        (input, name): (usize, &str),
        bounds: [f64; 2],
        key: &str,
    ) -> Result<(), StudyError> {
        for bound in bounds {
            let mut values = *base;
            values[input] = bound;
            if study.model.resolve(&mut values).is_err() {
                continue; // a conflict of the given keys is reported elsewhere
            }
            // the bound itself, or a parameter derived from it, is invalid (a given one is
            // checked with the point it belongs to)
            if let Err(crate::models::ModelError::InvalidParameter { name: bad, value, requirement }) =
                study.model.check_car(&values, &study.labels)
                && (bad == name || study.model.input_index(bad).is_none_or(|i| !study.given(i) || i == input))
            {
                return self.err(
                    spans[input].clone(),
                    key,
                    format!("the bound {bound} makes {bad} = {value}, which is invalid: {requirement}"),
                    "keep both bounds where the car is valid",
                );
            }
        }
        Ok(())
    }
}

/// A TOML number as f64 (integers too).
fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(x) => Some(*x as f64),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    const BASE: &str = "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\np = 560000.0\n[axes]\nu = [10.0, 20.0]\n[road]\nclass = \"C\"\n";

    fn refusal(optimize: &str) -> Result<crate::study::Study, String> {
        crate::study::from_text(Path::new("s.toml"), &format!("{BASE}[optimize]\n{optimize}"))
            .map_err(|e| e.to_string())
    }

    /// Each mistake is refused at check time, at its line, naming the key and the fix.
    #[test]
    fn mistakes_are_refused_at_their_line() {
        let ok = "vary = { k = [1e4, 1e5], c = [300.0, 1e4] }\nminimize = \"rms_body_acc_wk\"\n";
        let study = refusal(&format!(
            "{ok}subject_to = [\"rms_travel <= 0.01\", \"dlc <= 0.3\"]\npareto = {{ against = \"dlc\", points = 5 }}\n"
        ))
        .unwrap();
        let opt = study.optimize.as_ref().unwrap();
        assert_eq!((opt.vary.len(), opt.subject_to.len(), study.points()), (2, 2, 10));
        // the objective and constrained columns are computed even when [output] does not list them
        for name in ["rms_body_acc_wk", "rms_travel", "dlc"] {
            assert!(study.output.columns.contains(&study.model.output_index(name).unwrap()), "{name}");
        }
        let cases = [
            ("vary = { u = [5.0, 30.0] }\nminimize = \"dlc\"\n", "optimize.vary.u", "also an axis", 12),
            ("vary = { m_s = [500.0, 2000.0] }\nminimize = \"dlc\"\n", "optimize.vary.m_s", "also fixed", 12),
            ("vary = { k = [1e5, 1e4] }\nminimize = \"dlc\"\n", "optimize.vary.k", "lower bound must be below", 12),
            ("vary = { k = [1e4] }\nminimize = \"dlc\"\n", "optimize.vary.k", "expected [lo, hi]", 12),
            ("vary = { k = [-1e4, 1e4], c = [300.0, 1e4] }\nminimize = \"dlc\"\n", "optimize.vary.k", "invalid", 12),
            (
                "vary = { class = [1.0, 2.0] }\nminimize = \"dlc\"\n",
                "optimize.vary.class",
                "not a continuous input",
                12,
            ),
            ("vary = { kk = [1.0, 2.0] }\nminimize = \"dlc\"\n", "optimize.vary.kk", "did you mean `k`", 12),
            ("vary = { k = [1e4, 1e5] }\n", "optimize.minimize", "no objective", 11),
            ("vary = { k = [1e4, 1e5] }\nminimize = \"dlc\"\nmaximize = \"dlc\"\n", "optimize.maximize", "both", 14),
            (
                "vary = { k = [1e4, 1e5], c = [300.0, 1e4] }\nminimize = \"comfort\"\n",
                "optimize.minimize",
                "not a number",
                13,
            ),
            (
                "vary = { k = [1e4, 1e5], c = [300.0, 1e4] }\nminimize = \"rms_body_ac\"\n",
                "optimize.minimize",
                "did you mean `rms_body_acc`",
                13,
            ),
            (&format!("{ok}subject_to = [\"rms_travel < 0.01\"]\n"), "optimize.subject_to", "at character", 14),
            (
                &format!("{ok}subject_to = [\"rms_trvel <= 0.01\"]\n"),
                "optimize.subject_to",
                "did you mean `rms_travel`",
                14,
            ),
            (
                &format!("{ok}pareto = {{ against = \"rms_body_acc_wk\", points = 5 }}\n"),
                "optimize.pareto.against",
                "against itself",
                14,
            ),
            (&format!("{ok}pareto = {{ against = \"dlc\", points = 1 }}\n"), "optimize.pareto.points", "from 2", 14),
            ("", "optimize.vary", "varies nothing", 11),
        ];
        for (text, key, problem, line) in cases {
            let e = refusal(text).err().unwrap_or_else(|| panic!("accepted:\n{text}"));
            assert!(e.contains(&format!("s.toml:{line}: `{key}`")) && e.contains(problem), "{e}\nfor\n{text}");
        }
    }

    /// Without a road, a road output cannot be the objective.
    #[test]
    fn road_outputs_need_a_road() {
        let text = "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\np = 560000.0\n[optimize]\nvary = { k = [1e4, 1e5] }\nminimize = \"dlc\"\n";
        let e = crate::study::from_text(Path::new("s.toml"), text).unwrap_err().to_string();
        assert!(e.contains("needs a random road"), "{e}");
    }

    /// `[output] pareto` names two computed outputs and axes, and is refused in an
    /// optimisation study.
    #[test]
    fn pareto_columns_are_checked() {
        let grid = "name = \"s\"\nmodel = \"quarter_car\"\n[fixed]\nm_s = 1000.0\nmn_ms = 0.1\np = 560000.0\n[axes]\nk = [2e4, 4e4]\nc = [500.0, 1000.0]\n[road]\nclass = \"C\"\nu = 20.0\n[output]\ncolumns = [\"rms_body_acc_wk\", \"dlc\"]\n";
        let check = |entry: &str| {
            crate::study::from_text(Path::new("s.toml"), &format!("{grid}pareto = {entry}\n"))
                .map_err(|e| e.to_string())
        };
        let study = check("{ columns = [\"rms_body_acc_wk\", \"dlc\"], by = [\"k\"] }").unwrap();
        assert_eq!(study.output.pareto.as_ref().unwrap().by, [study.model.input_index("k").unwrap()]);
        assert!(study.table().pareto && study.table().fields.last().unwrap().name == "pareto");
        let cases = [
            ("{ columns = [\"dlc\"] }", "1 column named, two needed"),
            ("{ columns = [\"dlc\", \"dlc\"] }", "the same column twice"),
            ("{ columns = [\"dlc\", \"rms_travel\"] }", "add \"rms_travel\" to [output] columns"),
            ("{ columns = [\"dlc\", \"rms_trave\"] }", "did you mean `rms_travel`"),
            ("{ columns = [\"dlc\", \"rms_body_acc_wk\"], by = [\"mn_ms\"] }", "not an axis"),
        ];
        for (entry, needle) in cases {
            let e = check(entry).err().unwrap_or_else(|| panic!("accepted {entry}"));
            assert!(e.contains("s.toml:15:") && e.contains("output.pareto") && e.contains(needle), "{e}");
        }
        let e = refusal("vary = { k = [1e4, 1e5], c = [300.0, 1e4] }\nminimize = \"dlc\"\n[output]\npareto = { columns = [\"rms_body_acc_wk\", \"dlc\"] }\n").unwrap_err();
        assert!(e.contains("has no grid to filter"), "{e}");
        // a cloud only behind the trade-off curves of an optimisation
        let e = check("{ columns = [\"rms_body_acc_wk\", \"dlc\"] }\ncloud = \"damper-map\"").unwrap_err();
        assert!(e.contains("output.cloud") && e.contains("only the trade-off plot"), "{e}");
        let curve = "vary = { k = [1e4, 1e5], c = [300.0, 1e4] }\nminimize = \"rms_body_acc_wk\"\npareto = { against = \"dlc\", points = 5 }\n[output]\nplots = [\"pareto\"]\n";
        assert_eq!(
            refusal(&format!("{curve}cloud = \"damper-map\"\n")).unwrap().output.cloud.as_deref(),
            Some("damper-map")
        );
        let e = refusal(&format!("{curve}cloud = \"../x\"\n")).unwrap_err();
        assert!(e.contains("not a study name"), "{e}");
    }
}
