//! The optimisation service: a study's `[optimize]` as a [`PointModel`] whose point is a
//! point of the axes (or, with a trade-off curve, one point of its curve), so that parts,
//! shards, resume, Slurm and the executor run optimisations exactly as they run grid
//! points. Each row is found by [`crate::numeric::constrained::minimize`] over the design inputs,
//! with the objective and every constraint from the model's own (certified) evaluation; the
//! search computes only the columns it needs, and the row at the optimum is evaluated once
//! more with every requested column.
//!
//! The row is a pure function of the point's inputs and index (fixed starts, no warm start
//! from a neighbour), so it is the same bit for bit whatever the thread, part or shard. A
//! trade-off curve's two end optimisations are cached per worker for the rows that share
//! them, which changes the time taken, never the result.
//!
//! A stop request ([`super::stop`]) is heard between two evaluations of the model: the
//! search is abandoned and the row ends with [`INTERRUPTED`], which the executor never
//! writes (it drops the chunk, as it drops every chunk a stop request reaches).

use super::{FrfRows, MAX_OUTPUTS, PointModel, Status};

use crate::models::Values;
use crate::numeric::constrained::{self, Outcome, Settings, Variable};
use crate::study::optimize::Optimize as Spec;
use crate::table::{Bounded, ColumnRef};
use std::borrow::Cow;

/// Status of a row whose constraints cannot all be met within the bounds (it holds the
/// design with the least largest relative violation).
pub const INFEASIBLE: &str = "infeasible";
/// Status of a row whose search ran out of evaluations from every start.
pub const NOT_CONVERGED: &str = "not converged";
/// Status of a row whose search a stop request abandoned (never written: its chunk is
/// dropped).
pub const INTERRUPTED: &str = "interrupted";

/// A study's optimisation over one of its models.
pub struct Optimizing<'a, M> {
    /// The adapter the search evaluates (objective and constrained columns only).
    search: &'a M,
    /// The adapter of the rows (every requested column).
    full: &'a M,
    vary: Vec<(usize, Variable)>,
    objective: usize,
    maximize: bool,
    bounds: Vec<Bounded>,
    /// The column of the curve and its points.
    curve: Option<(usize, u64)>,
    settings: Settings,
    /// Output slots of `evaluations`, `pareto_index`, `pareto_epsilon`.
    extra: [usize; 3],
}

/// A worker's scratch: the two adapters' workspaces and the last curve's ends.
pub struct Workspace<W> {
    search: W,
    full: W,
    curve: Option<(u64, Ends)>,
}

/// The two ends of a trade-off curve: the least value of the curve's column that the
/// constraints allow, and the optimum without the curve's bound.
#[derive(Clone, Debug)]
struct Ends {
    least: Outcome,
    optimum: Outcome,
    /// The curve's column at the optimum.
    at_optimum: f64,
}

impl<'a, M: PointModel> Optimizing<'a, M> {
    /// The optimisation `spec` of a study of `model`, searching with `search` (an adapter
    /// computing the objective and the constrained columns) and writing rows with `full`.
    pub fn new(spec: &Spec, model: crate::models::ModelKind, search: &'a M, full: &'a M) -> Self {
        let slot = |k| Spec::extra_slot(model, k);
        Self {
            search,
            full,
            vary: spec.vary.iter().map(|v| (v.input, Variable::new(v.lo, v.hi))).collect(),
            objective: spec.objective,
            maximize: spec.maximize,
            bounds: spec.bounds(model),
            curve: spec.pareto.as_ref().map(|p| (p.against, p.points)),
            settings: Settings { starts: spec.starts, max_evals: spec.max_evaluations, ..Settings::default() },
            extra: [slot(0), slot(1), slot(2)],
        }
    }

    /// Minimises `target` (the objective, or the curve's column) at the point of the axes
    /// `base`, under the constraints and, with `cap`, `column <= cap` on output `cap.0`;
    /// `None` when a stop request abandoned the search.
    fn solve(
        &self,
        base: &Values,
        ws: &mut M::Workspace,
        target: (usize, bool),
        cap: Option<(usize, f64)>,
        given: &[&[f64]],
    ) -> Option<Outcome> {
        let mut out = [f64::NAN; MAX_OUTPUTS];
        let problem = |x: &[f64], g: &mut [f64]| -> f64 {
            let mut values = self.at(base, x);
            out.fill(f64::NAN);
            if self.search.evaluate(&mut values, ws, &mut out).is_err() {
                return f64::NAN;
            }
            for (g, b) in g.iter_mut().zip(&self.bounds) {
                *g = margin(b, &values, &out);
            }
            if let Some((c, cap)) = cap {
                g[self.bounds.len()] =
                    margin(&Bounded { column: ColumnRef::Output(c), at_most: true, value: cap }, &values, &out);
            }
            let v = out[target.0];
            if target.1 { -v } else { v }
        };
        let vars: Vec<Variable> = self.vary.iter().map(|v| v.1).collect();
        let m = self.bounds.len() + usize::from(cap.is_some());
        let stop = || super::stop::requested().is_some();
        constrained::minimize_until(problem, &vars, m, given, &self.settings, &stop)
    }

    /// The ends of the curve at `base` (the least `column` the constraints allow, and the
    /// optimum without the curve's bound); `None` when a stop request abandoned them.
    fn ends(&self, base: &Values, ws: &mut M::Workspace, column: usize) -> Option<Ends> {
        let optimum = self.solve(base, ws, (self.objective, self.maximize), None, &[])?;
        let least = self.solve(base, ws, (column, false), None, &[&optimum.x])?;
        let mut values = self.at(base, &optimum.x);
        let mut out = [f64::NAN; MAX_OUTPUTS];
        let at_optimum = match self.search.evaluate(&mut values, ws, &mut out) {
            Ok(()) => out[column],
            Err(_) => f64::NAN,
        };
        Some(Ends { least, optimum, at_optimum })
    }

    fn at(&self, base: &Values, x: &[f64]) -> Values {
        let mut values = *base;
        for (&(i, _), &x) in self.vary.iter().zip(x) {
            values[i] = x;
        }
        values
    }
}

/// How far `b` is met, relative to its bound (≥ 0 where it holds; NaN where the value is).
fn margin(b: &Bounded, values: &Values, out: &[f64; MAX_OUTPUTS]) -> f64 {
    let v = match b.column {
        ColumnRef::Input(i) => values[i],
        ColumnRef::Output(c) => out[c],
    };
    let scale = if b.value == 0.0 { 1.0 } else { b.value.abs() };
    if b.at_most { (b.value - v) / scale } else { (v - b.value) / scale }
}

impl<M: PointModel> PointModel for Optimizing<'_, M> {
    type Workspace = Workspace<M::Workspace>;

    fn workspace(&self) -> Self::Workspace {
        Workspace { search: self.search.workspace(), full: self.full.workspace(), curve: None }
    }

    /// The optimum at a point of the axes (the last point of a trade-off curve).
    fn evaluate(&self, values: &mut Values, ws: &mut Self::Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        let last = self.curve.map_or(0, |(_, n)| n - 1);
        self.evaluate_at(last, values, ws, out)
    }

    fn evaluate_at(
        &self,
        point: u64,
        values: &mut Values,
        ws: &mut Self::Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Status {
        let base = *values;
        let abandoned = || Err(Cow::Borrowed(INTERRUPTED));
        let (outcome, evaluations, curve) = match self.curve {
            None => {
                let Some(o) = self.solve(&base, &mut ws.search, (self.objective, self.maximize), None, &[]) else {
                    return abandoned();
                };
                let n = o.evaluations;
                (o, n, None)
            }
            Some((column, n)) => {
                let (outer, j) = (point / n, point % n);
                let Workspace { search, curve, .. } = ws;
                if curve.as_ref().is_none_or(|(p, _)| *p != outer) {
                    // abandoned ends are never cached: the cache holds finished searches only
                    let Some(ends) = self.ends(&base, search, column) else {
                        return abandoned();
                    };
                    *curve = Some((outer, ends));
                }
                let ends = &curve.as_ref().expect("just set").1;
                let (lo, hi) = (ends.least.value, ends.at_optimum.max(ends.least.value));
                let epsilon = if j + 1 == n { hi } else { lo + (hi - lo) * (j as f64 / (n - 1) as f64) };
                let given = [ends.least.x.as_slice(), ends.optimum.x.as_slice()];
                let before = ends.least.evaluations + ends.optimum.evaluations + 1;
                let feasible_ends = ends.least.feasible && ends.optimum.feasible;
                let Some(o) =
                    self.solve(&base, search, (self.objective, self.maximize), Some((column, epsilon)), &given)
                else {
                    return abandoned();
                };
                let evaluations = before + o.evaluations;
                let o = Outcome { feasible: o.feasible && feasible_ends, ..o };
                (o, evaluations, Some((j, epsilon)))
            }
        };
        *values = self.at(&base, &outcome.x);
        let status = self.full.evaluate(values, &mut ws.full, out);
        out[self.extra[0]] = evaluations as f64;
        if let Some((j, epsilon)) = curve {
            out[self.extra[1]] = j as f64;
            out[self.extra[2]] = epsilon;
        }
        status?;
        if !outcome.feasible {
            Err(Cow::Borrowed(INFEASIBLE))
        } else if !outcome.converged {
            Err(Cow::Borrowed(NOT_CONVERGED))
        } else {
            Ok(())
        }
    }

    fn frf(&self, point: u64, values: &Values, ws: &mut Self::Workspace, rows: &mut FrfRows) {
        self.full.frf(point, values, &mut ws.full, rows);
    }
}
