//! Constrained minimisation without derivatives over a box: COBYLA (Powell 1994, the
//! `cobyla` crate's translation of NLopt's) from a deterministic set of starts, in
//! coordinates scaled to the unit cube (logarithmic where a bound spans a decade or more),
//! so that the answer does not depend on luck or on the units.
//!
//! The problem is a function that writes its constraint values into a slice and returns
//! the objective; a constraint holds when its value is ≥ 0 (scale them, e.g. relative to
//! their bound, so that [`Settings::ctol`] means the same for each). Every evaluation is
//! seen here, so the answer is the best *feasible evaluation* over all starts (never a
//! merit-function compromise), or, when none is feasible, the evaluation whose largest
//! violation is least.

use std::cell::RefCell;

/// One design variable: its bounds, and whether it is searched in log scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound (> lo).
    pub hi: f64,
    /// Searched in log scale (needs lo > 0).
    pub log: bool,
}

impl Variable {
    /// Bounds `[lo, hi]`, in log scale when they span a decade or more (and lo > 0).
    pub fn new(lo: f64, hi: f64) -> Self {
        Self { lo, hi, log: lo > 0.0 && hi >= 10.0 * lo }
    }

    /// The value at unit coordinate `t` ∈ [0, 1] (the bounds exactly at 0 and 1).
    pub fn at(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, 1.0);
        match t {
            0.0 => self.lo,
            1.0 => self.hi,
            _ if self.log => (self.lo.ln() + t * (self.hi.ln() - self.lo.ln())).exp(),
            _ => self.lo + t * (self.hi - self.lo),
        }
    }

    /// The unit coordinate of value `x`.
    pub fn unit(&self, x: f64) -> f64 {
        let t = if self.log {
            (x.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (x - self.lo) / (self.hi - self.lo)
        };
        t.clamp(0.0, 1.0)
    }
}

/// How hard to search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Starts of the generated sequence (the centre of the box first), besides any given.
    pub starts: usize,
    /// Evaluations allowed per start.
    pub max_evals: usize,
    /// Final trust-region radius in unit coordinates (COBYLA's ρ_end).
    pub xtol: f64,
    /// A constraint holds when its value is ≥ −ctol.
    pub ctol: f64,
    /// When no start has converged, COBYLA runs again from the best design so far (the best
    /// feasible one, or the least violating), up to this many times, each with `max_evals`
    /// evaluations and a trust region of [`RESTART_RADIUS`] to begin with; the search has
    /// converged when a restart converges or (with `max_evals` at least [`STATIONARY_RUN`])
    /// lowers the best feasible objective by no more than [`STATIONARY`].
    pub restarts: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self { starts: 4, max_evals: 1000, xtol: 1e-7, ctol: 1e-6, restarts: 3 }
    }
}

/// COBYLA's initial trust-region radius (ρ_beg) in unit coordinates: a quarter of the box
/// from a start, a twentieth from a restart at the best design so far.
pub const START_RADIUS: f64 = 0.25;
/// See [`START_RADIUS`].
pub const RESTART_RADIUS: f64 = 0.05;
/// A restart from the best feasible design that lowers its objective by no more than this
/// (relative) makes it converged: stationary to well within the model's accuracy, where
/// COBYLA may wander on a flat valley or a constraint met only at a point.
pub const STATIONARY: f64 = 1e-7;
/// The least `max_evals` for which a restart without improvement counts as stationary (a
/// shorter run proves little).
pub const STATIONARY_RUN: usize = 200;

/// The answer of [`minimize`].
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The design (in the variables' own units).
    pub x: Vec<f64>,
    /// Its objective.
    pub value: f64,
    /// Its largest constraint violation (0 when feasible).
    pub violation: f64,
    /// Whether every constraint holds to `ctol`.
    pub feasible: bool,
    /// Whether some start converged (to `xtol`) rather than running out of evaluations.
    pub converged: bool,
    /// Evaluations of the problem, over all starts.
    pub evaluations: u64,
}

/// The starts in the unit cube: the centre, then the R_d low-discrepancy sequence of
/// Roberts (2018) (x_i = frac(½ + i·α), α_k = φ_d^−k with φ_d^(d+1) = φ_d + 1), which
/// fills the cube evenly for any count and dimension, deterministically.
pub fn starts(d: usize, n: usize) -> impl Iterator<Item = Vec<f64>> {
    // φ_d: the positive root of x^(d+1) = x + 1, by fixed-point iteration
    let mut phi = 2.0f64;
    for _ in 0..64 {
        phi = (1.0 + phi).powf(1.0 / (d as f64 + 1.0));
    }
    (0..n).map(move |i| (0..d).map(|k| (0.5 + i as f64 * phi.powi(-(k as i32 + 1))).fract()).collect())
}

/// What every evaluation leaves behind: the best designs so far, and the scratch values
/// (allocated once per minimisation, none per evaluation).
struct Tracker<'s, F> {
    f: F,
    /// Asked before each evaluation whether to give up.
    stop: &'s dyn Fn() -> bool,
    /// `stop` said so: no evaluation is made any more, and COBYLA sees a constant problem.
    stopped: bool,
    vars: Vec<Variable>,
    /// The design of the last point, in its own units, and its constraint values.
    x: Vec<f64>,
    g: Vec<f64>,
    /// The unit coordinates and objective of the last point.
    last: Vec<f64>,
    value: f64,
    evaluations: u64,
    /// The best feasible design and its value.
    best: Vec<f64>,
    best_value: f64,
    /// The least violating design: its largest violation and value.
    least: Vec<f64>,
    least_violation: f64,
    least_value: f64,
    ctol: f64,
    /// Magnitude of the first finite objective: COBYLA sees the objective divided by it.
    scale: f64,
}

impl<'s, F: FnMut(&[f64], &mut [f64]) -> f64> Tracker<'s, F> {
    fn new(f: F, stop: &'s dyn Fn() -> bool, vars: &[Variable], m: usize, ctol: f64) -> Self {
        let d = vars.len();
        Self {
            f,
            stop,
            stopped: false,
            vars: vars.to_vec(),
            x: vec![f64::NAN; d],
            g: vec![f64::NAN; m],
            last: vec![f64::NAN; d],
            value: f64::NAN,
            evaluations: 0,
            best: vec![f64::NAN; d],
            best_value: f64::INFINITY,
            least: vec![f64::NAN; d],
            least_violation: f64::INFINITY,
            least_value: f64::INFINITY,
            ctol,
            scale: f64::NAN,
        }
    }

    /// Moves to unit coordinates `t`, evaluating there unless it is the last point.
    fn at(&mut self, t: &[f64]) {
        if self.stopped || (self.evaluations > 0 && self.last.as_slice() == t) {
            return;
        }
        if (self.stop)() {
            // COBYLA cannot be told to end: it is left to run out on a constant problem (no
            // descent, so its trust region shrinks to nothing in some twenty cheap steps)
            self.stopped = true;
            self.value = f64::NAN;
            self.g.fill(f64::NAN);
            return;
        }
        self.last.copy_from_slice(t);
        for ((x, v), &t) in self.x.iter_mut().zip(&self.vars).zip(t) {
            *x = v.at(t);
        }
        self.g.fill(f64::NAN);
        self.value = (self.f)(&self.x, &mut self.g);
        self.evaluations += 1;
        if self.scale.is_nan() && self.value.is_finite() {
            self.scale = if self.value == 0.0 { 1.0 } else { self.value.abs() };
        }
        let violation = self.g.iter().fold(0.0f64, |m, &g| if g.is_nan() { f64::INFINITY } else { m.max(-g) });
        if self.value.is_nan() {
            return;
        }
        if violation <= self.ctol && self.value < self.best_value {
            self.best_value = self.value;
            self.best.copy_from_slice(&self.x);
        }
        let order = violation.total_cmp(&self.least_violation).then(self.value.total_cmp(&self.least_value));
        if order.is_lt() {
            (self.least_violation, self.least_value) = (violation, self.value);
            self.least.copy_from_slice(&self.x);
        }
    }

    /// The objective at `t` as COBYLA sees it: scaled and finite.
    fn objective(&mut self, t: &[f64]) -> f64 {
        self.at(t);
        let scale = if self.scale.is_nan() { 1.0 } else { self.scale };
        if self.value.is_finite() { self.value / scale } else { 1e30 }
    }

    /// Constraint `k` at `t` (NaN, from a failed evaluation, as a large violation).
    fn constraint(&mut self, k: usize, t: &[f64]) -> f64 {
        self.at(t);
        let g = self.g[k];
        if g.is_nan() { -1e30 } else { g.max(-1e30) }
    }
}

/// Minimises `f` over the box of `vars` subject to its `m` constraints (`f(x, g)` writes
/// g[0..m], each ≥ 0 where it holds, and returns the objective; NaN where the design cannot
/// be evaluated). COBYLA runs from each given start (in the variables' units) and then from
/// [`starts`]`(d, settings.starts)`, and again from the best design so far while no start has
/// converged ([`Settings::restarts`]); the answer is the best feasible evaluation seen.
pub fn minimize<F: FnMut(&[f64], &mut [f64]) -> f64>(
    f: F,
    vars: &[Variable],
    m: usize,
    given: &[&[f64]],
    settings: &Settings,
) -> Outcome {
    minimize_until(f, vars, m, given, settings, &|| false).expect("never stopped")
}

/// [`minimize`], giving up (`None`) as soon as `stop` says so, which it is asked before
/// each evaluation of `f` (so a search is abandoned within one evaluation's time). While
/// `stop` says no, the search and its answer are exactly [`minimize`]'s.
pub fn minimize_until<F: FnMut(&[f64], &mut [f64]) -> f64>(
    f: F,
    vars: &[Variable],
    m: usize,
    given: &[&[f64]],
    settings: &Settings,
    stop: &dyn Fn() -> bool,
) -> Option<Outcome> {
    type Shared<'a, 's, F> = &'a RefCell<Tracker<'s, F>>;
    let d = vars.len();
    let tracker = RefCell::new(Tracker::new(f, stop, vars, m, settings.ctol));
    let objective = |t: &[f64], s: &mut Shared<F>| s.borrow_mut().objective(t);
    let constraints: Vec<_> =
        (0..m).map(|k| move |t: &[f64], s: &mut Shared<F>| s.borrow_mut().constraint(k, t)).collect();
    let cons: Vec<&dyn cobyla::Func<Shared<F>>> =
        constraints.iter().map(|c| c as &dyn cobyla::Func<Shared<F>>).collect();
    let bounds = vec![(0.0, 1.0); d];
    let unit = |x: &&[f64]| -> Vec<f64> { x.iter().zip(vars).map(|(&x, v)| v.unit(x)).collect() };
    let mut converged = false;
    let run = |t0: &[f64], radius: f64| -> bool {
        let stop = cobyla::StopTols { xtol_abs: vec![settings.xtol; d], ..cobyla::StopTols::default() };
        let result = cobyla::minimize(
            objective,
            t0,
            &bounds,
            &cons,
            &tracker,
            settings.max_evals,
            cobyla::RhoBeg::All(radius),
            Some(stop),
        );
        matches!(
            result,
            Ok((
                cobyla::SuccessStatus::Success
                    | cobyla::SuccessStatus::XtolReached
                    | cobyla::SuccessStatus::FtolReached,
                _,
                _
            ))
        )
    };
    for t0 in given.iter().map(unit).chain(starts(d, settings.starts)) {
        if tracker.borrow().stopped {
            return None;
        }
        converged |= run(&t0, START_RADIUS);
    }
    // every start ran out of evaluations: go on from the best design so far, which is
    // stationary (converged, to the objective's accuracy) once a restart cannot improve it
    for _ in 0..settings.restarts {
        if converged || tracker.borrow().stopped {
            break;
        }
        let (t0, before) = {
            let t = tracker.borrow();
            let x = if t.best_value < f64::INFINITY { &t.best } else { &t.least };
            if x.iter().any(|x| x.is_nan()) {
                break;
            }
            (unit(&x.as_slice()), t.best_value)
        };
        converged |= run(&t0, RESTART_RADIUS);
        let after = tracker.borrow().best_value;
        let long = settings.max_evals >= STATIONARY_RUN;
        converged |= long && before < f64::INFINITY && before - after <= STATIONARY * before.abs();
    }
    let t = tracker.into_inner();
    if t.stopped {
        return None;
    }
    let feasible = t.best_value < f64::INFINITY;
    Some(if feasible {
        Outcome { x: t.best, value: t.best_value, violation: 0.0, feasible, converged, evaluations: t.evaluations }
    } else {
        Outcome {
            x: t.least,
            value: t.least_value,
            violation: t.least_violation,
            feasible,
            converged,
            evaluations: t.evaluations,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn variables_map_the_unit_interval_onto_their_bounds() {
        let v = Variable::new(300.0, 30000.0);
        assert!(v.log);
        assert_eq!((v.at(0.0), v.at(1.0)), (300.0, 30000.0));
        assert_relative_eq!(v.at(0.5), 3000.0, max_relative = 1e-14);
        assert_relative_eq!(v.unit(3000.0), 0.5, max_relative = 1e-14);
        let v = Variable::new(-1.0, 3.0);
        assert!(!v.log);
        assert_eq!(v.at(0.25).to_bits(), 0.0f64.to_bits());
        assert_eq!(v.unit(3.0).to_bits(), 1.0f64.to_bits());
    }

    #[test]
    fn starts_fill_the_cube() {
        let s: Vec<Vec<f64>> = starts(2, 64).collect();
        assert_eq!(s[0], [0.5, 0.5]);
        // every quarter of each axis gets 16 ± 2 of 64 starts
        for k in 0..2 {
            for q in 0..4 {
                let n = s.iter().filter(|p| (p[k] * 4.0).floor() as usize == q).count();
                assert!((14..=18).contains(&n), "axis {k}, quarter {q}: {n}");
            }
        }
    }

    /// (x − 2)² + 4(y − 1)² under x + y ≤ 2: the Lagrange conditions give (1.2, 0.8) with
    /// the constraint active; the bowl (x − 1)² + (y − 1)² in the disc x² + y² ≤ 0.5 has
    /// its optimum on the circle at (0.5, 0.5).
    #[test]
    fn finds_active_and_inactive_optima() {
        let vars = [Variable::new(-1.5, 3.0), Variable::new(-0.5, 2.5)];
        let ellipse = |x: &[f64], g: &mut [f64]| {
            g[0] = 2.0 - x[0] - x[1];
            (x[0] - 2.0).powi(2) + 4.0 * (x[1] - 1.0).powi(2)
        };
        let out = minimize(ellipse, &vars, 1, &[], &Settings::default());
        assert!(out.feasible && out.converged, "{out:?}");
        assert_relative_eq!(out.x[0], 1.2, epsilon = 1e-5);
        assert_relative_eq!(out.x[1], 0.8, epsilon = 1e-5);
        // without the constraint (always met), the bowl's centre
        let free = |x: &[f64], g: &mut [f64]| {
            g[0] = 10.0 - x[0] - x[1];
            (x[0] - 2.0).powi(2) + 4.0 * (x[1] - 1.0).powi(2)
        };
        let out = minimize(free, &vars, 1, &[], &Settings::default());
        assert!(out.feasible && out.converged, "{out:?}");
        assert_relative_eq!(out.x[0], 2.0, epsilon = 1e-6);
        assert_relative_eq!(out.x[1], 1.0, epsilon = 1e-6);
        // the same bowl with the disc x² + y² ≤ 0.5: the optimum on the circle toward (1, 1)
        let tight = |x: &[f64], g: &mut [f64]| {
            g[0] = 0.5 - x[0] * x[0] - x[1] * x[1];
            (x[0] - 1.0).powi(2) + (x[1] - 1.0).powi(2)
        };
        let out = minimize(tight, &vars, 1, &[], &Settings::default());
        assert!(out.feasible && out.converged, "{out:?}");
        assert_relative_eq!(out.x[0], 0.5, epsilon = 1e-6);
        assert_relative_eq!(out.x[1], 0.5, epsilon = 1e-6);
        assert!(out.evaluations > 10 && out.evaluations < 4000, "{}", out.evaluations);
    }

    #[test]
    fn infeasible_problems_return_the_least_violation() {
        // x ≥ 2 cannot hold in [0, 1]: the least violating design is x = 1
        let vars = [Variable::new(0.0, 1.0)];
        let out = minimize(
            |x: &[f64], g: &mut [f64]| {
                g[0] = x[0] - 2.0;
                x[0]
            },
            &vars,
            1,
            &[],
            &Settings::default(),
        );
        assert!(!out.feasible);
        assert_relative_eq!(out.x[0], 1.0, epsilon = 1e-9);
        assert_relative_eq!(out.violation, 1.0, epsilon = 1e-9);
    }

    #[test]
    fn a_stop_abandons_the_search_at_the_next_evaluation() {
        use std::cell::Cell;
        let vars = [Variable::new(-1.5, 3.0), Variable::new(-0.5, 2.5)];
        let calls = Cell::new(0u64);
        let ellipse = |x: &[f64], g: &mut [f64]| {
            calls.set(calls.get() + 1);
            g[0] = 2.0 - x[0] - x[1];
            (x[0] - 2.0).powi(2) + 4.0 * (x[1] - 1.0).powi(2)
        };
        // never stopped: the answer of `minimize`, bit for bit
        let whole = minimize(ellipse, &vars, 1, &[], &Settings::default());
        let until = minimize_until(ellipse, &vars, 1, &[], &Settings::default(), &|| false);
        assert_eq!(until.as_ref(), Some(&whole));
        // stopped after 25 evaluations (inside the first start) or 200 (a later one; 291 in all), with
        // an evaluation budget a constant problem could spend for long: nothing more is
        // evaluated, and it ends at once
        let settings = Settings { max_evals: 1_000_000, ..Settings::default() };
        for after in [25, 200] {
            calls.set(0);
            let started = std::time::Instant::now();
            let stop = || calls.get() >= after;
            assert_eq!(minimize_until(ellipse, &vars, 1, &[], &settings, &stop), None);
            assert_eq!(calls.get(), after);
            assert!(started.elapsed().as_secs_f64() < 0.5, "{:?} after the stop", started.elapsed());
        }
    }

    #[test]
    fn the_same_problem_gives_the_same_answer() {
        let vars = [Variable::new(1.0, 100.0), Variable::new(0.1, 10.0)];
        let f = |x: &[f64], g: &mut [f64]| {
            g[0] = 1.0 - x[0] * x[1] / 50.0;
            (x[0] - 30.0).powi(2) / 100.0 + (x[1] - 3.0).powi(2)
        };
        let a = minimize(f, &vars, 1, &[], &Settings::default());
        let b = minimize(f, &vars, 1, &[], &Settings::default());
        assert_eq!(a, b);
        assert!(a.feasible && a.x[0] * a.x[1] <= 50.0 * (1.0 + 1e-6), "{a:?}");
    }
}
