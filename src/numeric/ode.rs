//! The time integrator of the vehicle models: the explicit embedded Runge–Kutta pair of Dormand
//! and Prince, DOPRI5 (order 5 propagated, order 4 embedded for the error estimate, FSAL), with
//! Hairer's initial step heuristic, the PI step-size control and the 4th-order continuous
//! extension of `dopri5.f` (`CONTD5`), after Hairer, Nørsett and Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., Springer 1993, sections II.4–II.6. Two departures from
//! `dopri5.f`: the error norm (of the initial step heuristic too) is the maximum over the states
//! of |errᵢ|/wᵢ rather than the RMS, so that every state is controlled, not their average, with
//! the weight wᵢ = rtol·max(mᵢ, floorᵢ), mᵢ the largest |yᵢ| seen so far in the integration, so
//! that a state passing through zero is held to the accuracy of its own amplitude; and steps land
//! exactly on caller-given breakpoints (known kinks of the right-hand side) and on the zeros of
//! the system's switching functions (kinks that depend on the state), located on the dense
//! output and the step redone to end there. Every accepted step is handed to an observer with
//! its dense output. All storage is
//! fixed-size and reused: `integrate` does not allocate, since it runs for each of millions of
//! designs.

use std::fmt;
use std::ops::ControlFlow;

/// Largest number of states.
pub const MAX_STATES: usize = 48;

/// Nodes of the Dormand–Prince tableau (HNW I, table II.5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Stage coefficients; row 6 holds the 5th-order weights, so stage 7 is evaluated at the new
/// state (FSAL).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];

/// 5th- minus 4th-order weights (`dopri5.f` E1..E7). E[1] is zero, but multiplying k2 by it
/// still turns a non-finite k2 into a NaN error, so no stage escapes the finiteness test.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Coefficients of the continuous extension (`dopri5.f` D1..D7).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Step-size control of `dopri5.f`: safety factor, bounds of h_new/h, PI exponent β.
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;
const EXPO: f64 = 0.2 - 0.75 * BETA;

/// A step ending within this fraction of itself before a breakpoint is stretched onto it.
const SLIVER: f64 = 1e-12;

/// A system dy/dt = f(t, y) of `len()` states.
pub trait System {
    /// Number of states, at most [`MAX_STATES`].
    fn len(&self) -> usize;
    /// Whether the system has no state.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Writes f(t, y) into `dy`; `y.len() == dy.len() == len()`. Must be continuous in t across
    /// the breakpoints (only its derivatives may jump there): the last stage of a step ending on
    /// a breakpoint is reused as the first of the next (FSAL).
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);

    /// Switching functions: writes up to [`MAX_SWITCHES`] values g_j(t, y) whose zeros are
    /// kinks of the right-hand side (a bilinear damper's v = 0, a stop's contact), and returns
    /// how many. A step across a zero is redone to end on it, so that no step straddles a
    /// kink and the error estimate stays that of a smooth problem. None by default.
    fn switches(&self, _t: f64, _y: &[f64], _g: &mut [f64]) -> usize {
        0
    }
}

/// Most switching functions of a system.
pub const MAX_SWITCHES: usize = 64;

/// A zero of a switching function closer than this fraction of a step to the step's start is
/// not landed on (the kink was just landed on, or costs nothing there).
const SWITCH_MIN: f64 = 1e-6;

/// Settings of one integration.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Relative tolerance (> 0), applied to each state's weight (see [`Dopri5::integrate`]).
    pub rtol: f64,
    /// Largest step.
    pub h_max: f64,
    /// A step below this is a failure ([`OdeError::StepTooSmall`]).
    pub h_min: f64,
    /// Accepted plus rejected steps allowed ([`OdeError::TooManySteps`]).
    pub max_steps: u64,
    /// The first step's size; 0 for Hairer's estimate (a continuation passes the step size
    /// it had, [`Dopri5::step_size`]).
    pub h_start: f64,
}

/// One accepted step, borrowed from the integrator, with its dense output.
pub struct Step<'a> {
    t0: f64,
    t1: f64,
    y0: &'a [f64],
    y1: &'a [f64],
    dense: &'a [[f64; MAX_STATES]; 4],
    landed: bool,
}

impl Step<'_> {
    /// Whether the step ends on a breakpoint or a switching function's zero (a kink of the
    /// right-hand side: the solution is smooth up to its end, not across it).
    pub fn ends_on_kink(&self) -> bool {
        self.landed
    }

    /// Start time.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// End time.
    pub fn t1(&self) -> f64 {
        self.t1
    }
    /// State at the start.
    pub fn y0(&self) -> &[f64] {
        self.y0
    }
    /// State at the end.
    pub fn y1(&self) -> &[f64] {
        self.y1
    }
    /// The dense output at t0 + theta (t1 - t0), theta in [0, 1], into `out[..len]` (`out` may
    /// be longer, not shorter).
    pub fn at(&self, theta: f64, out: &mut [f64]) {
        for (i, o) in out[..self.y0.len()].iter_mut().enumerate() {
            *o = self.component(i, theta);
        }
    }
    /// Component `i` of the dense output at t0 + theta (t1 - t0).
    pub fn component(&self, i: usize, theta: f64) -> f64 {
        dense_component(self.y0, self.dense, i, theta)
    }
}

/// Work done by one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (error too large, or a non-finite stage).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub evaluations: u64,
}

/// Why an integration failed; `Dopri5::y` then holds the last accepted state.
#[derive(Debug, Clone, PartialEq)]
pub enum OdeError {
    /// The step size the error control asked for fell below `h_min`, or below the rounding of t.
    StepTooSmall {
        /// Time reached.
        t: f64,
        /// The step size asked for.
        h: f64,
    },
    /// `max_steps` steps were spent before the end.
    TooManySteps {
        /// Time reached.
        t: f64,
    },
    /// The right-hand side or the state stayed non-finite after the step was cut twice by 10.
    NotFinite {
        /// Time reached.
        t: f64,
    },
}

impl fmt::Display for OdeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::StepTooSmall { t, h } => write!(f, "ODE step size {h:e} too small at t = {t}"),
            Self::TooManySteps { t } => write!(f, "ODE step budget spent at t = {t}"),
            Self::NotFinite { t } => write!(f, "ODE solution not finite after t = {t}"),
        }
    }
}

impl std::error::Error for OdeError {}

/// Memory of the step-size controller between steps.
///
/// PI control (Gustafsson 1991; Hairer and Wanner, *Solving ODEs II*, section IV.2) with the
/// defaults of `dopri5.f`, rather than plain I control: ride models have fast wheel-hop modes that
/// often make the step stability-bound, where I control alternates accepted and rejected steps;
/// the small β damps that oscillation and otherwise behaves as I control.
struct Control {
    /// The previous accepted error norm, floored as in `dopri5.f`.
    err_old: f64,
    /// The last attempt was rejected: the next step may not grow.
    rejected: bool,
    /// Non-finite attempts since the integration last got past the end of one, the earliest of
    /// which ended at `bad_t`: a right-hand side that is NaN beyond some time is not outrun by
    /// ever shorter steps creeping up to it.
    non_finite: u32,
    bad_t: f64,
}

impl Control {
    fn new() -> Self {
        Self { err_old: 1e-4, rejected: false, non_finite: 0, bad_t: f64::INFINITY }
    }

    /// The next step size after accepting a step of size h, ending at t1, with error norm err.
    fn accepted(&mut self, h: f64, t1: f64, err: f64) -> f64 {
        if t1 >= self.bad_t {
            (self.non_finite, self.bad_t) = (0, f64::INFINITY);
        }
        let fac = (err.powf(EXPO) / self.err_old.powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        self.err_old = err.max(1e-4);
        let h_new = h / fac;
        if std::mem::take(&mut self.rejected) { h_new.min(h) } else { h_new }
    }

    /// The step size to retry with after rejecting a step of size h with error norm err > 1.
    fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.rejected = true;
        h / (err.powf(EXPO) / SAFE).min(1.0 / FAC_MIN)
    }

    /// Whether a non-finite attempt ending at t1 is the third one short of the same point.
    fn non_finite(&mut self, t1: f64) -> bool {
        self.rejected = true;
        self.non_finite += 1;
        self.bad_t = self.bad_t.min(t1);
        self.non_finite > 2
    }
}

/// The integrator and its storage, reused across integrations (no allocation per call).
pub struct Dopri5 {
    n: usize,
    y: [f64; MAX_STATES],
    y_new: [f64; MAX_STATES],
    y_stage: [f64; MAX_STATES],
    /// The step size the last accepted step proposed for the next.
    h_last: f64,
    /// The 7 stage derivatives; k[6] = f(t1, y1) becomes the next step's k[0].
    k: [[f64; MAX_STATES]; 7],
    /// Coefficients of the continuous extension beyond y0 (`dopri5.f` RCONT2..RCONT5).
    dense: [[f64; MAX_STATES]; 4],
    /// Largest |yᵢ| at the step ends so far.
    y_max: [f64; MAX_STATES],
    /// The switching functions at the current state and at the attempted step's end, and how
    /// many there are.
    g: [f64; MAX_SWITCHES],
    g_new: [f64; MAX_SWITCHES],
    switches: usize,
}

impl Default for Dopri5 {
    fn default() -> Self {
        Self::new()
    }
}

impl Dopri5 {
    /// An integrator with zeroed storage.
    pub fn new() -> Self {
        let z = [0.0; MAX_STATES];
        let g = [0.0; MAX_SWITCHES];
        Self {
            n: 0,
            y: z,
            y_new: z,
            y_stage: z,
            h_last: 0.0,
            k: [z; 7],
            dense: [z; 4],
            y_max: z,
            g,
            g_new: g,
            switches: 0,
        }
    }

    /// The state reached: the end of the integration, of the step where the observer stopped it,
    /// or of the last accepted step before an error.
    pub fn y(&self) -> &[f64] {
        &self.y[..self.n]
    }

    /// The step size the integration would have taken next (for a continuation).
    pub fn step_size(&self) -> f64 {
        self.h_last
    }

    /// Integrates `sys` from (t0, y0) to t_end (≥ t0; equal does nothing).
    ///
    /// The error weight of state i is rtol·max(mᵢ, floorᵢ), mᵢ the largest |yᵢ| seen so far (the
    /// start value, the accepted steps and the candidate step's end) and `floor[i]` > 0 the
    /// caller's scale below which the state is held to an absolute accuracy; a step is accepted
    /// when the maximum over the states of |errᵢ|/weightᵢ is at most 1.
    ///
    /// `next_break(t)` returns the first breakpoint strictly after t (`f64::INFINITY` for none);
    /// t_end is one too. No step crosses a breakpoint: one that would, or that would end within a
    /// relative 1e-12 of itself before it, ends exactly on it, and the step size in use before
    /// that shortening carries on past it. `observe` is called after every accepted step;
    /// `ControlFlow::Break(())` stops the integration (Ok, with the stats so far).
    ///
    /// # Panics
    /// If `sys.len()` exceeds [`MAX_STATES`], `y0` or `floor` are not of that length, or
    /// t_end < t0.
    #[allow(clippy::too_many_arguments)] // each a distinct input; a struct would only move them
    pub fn integrate(
        &mut self,
        sys: &impl System,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        floor: &[f64],
        settings: &Settings,
        mut next_break: impl FnMut(f64) -> f64,
        mut observe: impl FnMut(&Step) -> ControlFlow<()>,
    ) -> Result<Stats, OdeError> {
        assert!(t_end >= t0, "ODE integration backwards or to NaN: from {t0} to {t_end}");
        debug_assert!(settings.rtol > 0.0 && floor.iter().all(|&f| f > 0.0), "weights must be positive");
        self.start(sys, t0, y0, floor)?;
        if t_end <= t0 {
            return Ok(Stats { evaluations: 1, ..Stats::default() });
        }
        let mut t = t0;
        let mut brk = next_stop(&mut next_break, t, t_end);
        let mut h = if settings.h_start > 0.0 {
            settings.h_start.min(settings.h_max)
        } else {
            self.initial_step(sys, t, floor, settings, brk - t)
        };
        let mut stats = Stats { evaluations: 2, ..Stats::default() };
        let mut ctl = Control::new();
        loop {
            if stats.accepted + stats.rejected >= settings.max_steps {
                return Err(OdeError::TooManySteps { t });
            }
            if h < settings.h_min || t + 0.1 * h <= t {
                return Err(OdeError::StepTooSmall { t, h });
            }
            let (mut hs, mut t1, mut landed) = land(t, h, brk);
            let mut err = self.attempt(sys, t, hs, t1, floor, settings.rtol);
            stats.evaluations += 6;
            if err <= 1.0
                && let Some(theta) = self.switch_inside(sys, t, hs, t1)
            {
                // redo the step to end on the kink; the step size in use carries on past it
                (hs, t1, landed) = (theta * hs, t + theta * hs, true);
                err = self.attempt(sys, t, hs, t1, floor, settings.rtol);
                stats.evaluations += 6;
                self.switches = sys.switches(t1, &self.y_new[..self.n], &mut self.g_new);
            }
            if err <= 1.0 {
                stats.accepted += 1;
                let next = ctl.accepted(hs, t1, err);
                // A step shortened to land was shortened for the breakpoint, not for accuracy: the
                // step size in use carries on (the RHS is continuous there) instead of regrowing
                // from the possibly tiny landing step.
                h = if landed && hs < h { next.max(h) } else { next };
                let flow = self.commit(t, t1, hs, landed, &mut observe);
                t = t1;
                self.h_last = h;
                // a step may reach the stop by rounding without having been cut to it
                if landed || t >= brk {
                    if t >= t_end {
                        return Ok(stats);
                    }
                    brk = next_stop(&mut next_break, t, t_end);
                }
                if flow.is_break() {
                    return Ok(stats);
                }
            } else {
                stats.rejected += 1;
                h = if err.is_finite() { ctl.rejected(hs, err) } else { 0.1 * hs };
                if !err.is_finite() && ctl.non_finite(t1) {
                    return Err(OdeError::NotFinite { t });
                }
            }
            h = h.min(settings.h_max);
        }
    }

    /// Loads the start state and its derivative.
    fn start(&mut self, sys: &impl System, t0: f64, y0: &[f64], floor: &[f64]) -> Result<(), OdeError> {
        let n = sys.len();
        assert!(n <= MAX_STATES, "{n} states, at most {MAX_STATES} supported");
        assert!(y0.len() == n && floor.len() == n, "y0 and floor must have the system's {n} states");
        self.n = n;
        self.y[..n].copy_from_slice(y0);
        for (m, v) in self.y_max.iter_mut().zip(y0) {
            *m = v.abs();
        }
        sys.rhs(t0, &self.y[..n], &mut self.k[0][..n]);
        self.switches = sys.switches(t0, &self.y[..n], &mut self.g);
        let finite = y0.iter().chain(&self.k[0][..n]).all(|v| v.is_finite());
        if finite { Ok(()) } else { Err(OdeError::NotFinite { t: t0 }) }
    }

    /// Hairer's `hinit` (HNW I, section II.4), in the max norm of the error control: a step with
    /// 0.01 of the state's weighted size, corrected by an explicit Euler probe's estimate of the
    /// second derivative so that the 5th-order local error is about 0.01 of the tolerance. Kept
    /// within `gap`, the distance to the first breakpoint, so the probe sees no kink.
    fn initial_step(&mut self, sys: &impl System, t: f64, floor: &[f64], s: &Settings, gap: f64) -> f64 {
        let n = self.n;
        let weight = |i: usize| s.rtol * self.y_max[i].max(floor[i]);
        let (mut dnf, mut dny) = (0.0f64, 0.0f64);
        for i in 0..n {
            dnf = dnf.max((self.k[0][i] / weight(i)).abs());
            dny = dny.max((self.y[i] / weight(i)).abs());
        }
        let h0 = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { 0.01 * dny / dnf };
        let h0 = h0.min(s.h_max).min(gap);
        for i in 0..n {
            self.y_stage[i] = self.y[i] + h0 * self.k[0][i];
        }
        sys.rhs(t + h0, &self.y_stage[..n], &mut self.k[1][..n]);
        let der2 = (0..n).map(|i| ((self.k[1][i] - self.k[0][i]) / weight(i)).abs()).fold(0.0, f64::max) / h0;
        let der12 = der2.max(dnf);
        let h1 = if der12 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / der12).powf(0.2) };
        (100.0 * h0).min(h1).min(s.h_max).min(gap)
    }

    /// Computes the stages of a step of size h from t to t1 (= t + h, or a breakpoint) into
    /// `k[1..]` and the new state into `y_new`; returns the error norm, NaN if not finite.
    fn attempt(&mut self, sys: &impl System, t: f64, h: f64, t1: f64, floor: &[f64], rtol: f64) -> f64 {
        let n = self.n;
        for j in 1..6 {
            combine(&mut self.y_stage[..n], &self.y[..n], &self.k, &A[j][..j], h);
            sys.rhs(t + C[j] * h, &self.y_stage[..n], &mut self.k[j][..n]);
        }
        combine(&mut self.y_new[..n], &self.y[..n], &self.k, &A[6], h);
        sys.rhs(t1, &self.y_new[..n], &mut self.k[6][..n]);
        let (mut worst, mut finite) = (0.0f64, true);
        for i in 0..n {
            let err = h * E.iter().zip(&self.k).map(|(e, k)| e * k[i]).sum::<f64>();
            let y = self.y_new[i];
            let ratio = err.abs() / (rtol * self.y_max[i].max(y.abs()).max(floor[i]));
            finite &= ratio.is_finite() & y.is_finite();
            worst = worst.max(ratio);
        }
        if finite { worst } else { f64::NAN }
    }

    /// The continuous extension of the attempted step of size h (`dopri5.f` CONTD5).
    fn build_dense(&mut self, h: f64) {
        for i in 0..self.n {
            let (y0, y1) = (self.y[i], self.y_new[i]);
            let dy = y1 - y0;
            let bspl = h * self.k[0][i] - dy;
            self.dense[0][i] = dy;
            self.dense[1][i] = bspl;
            self.dense[2][i] = dy - h * self.k[6][i] - bspl;
            self.dense[3][i] = h * D.iter().zip(&self.k).map(|(d, k)| d * k[i]).sum::<f64>();
        }
    }

    /// The earliest zero of a switching function inside the attempted step, as a fraction of
    /// it (located on the dense output by the Illinois method), when one changes sign there
    /// away from the step's start. Leaves the functions' values at the step's end in `g_new`.
    fn switch_inside(&mut self, sys: &impl System, t: f64, h: f64, t1: f64) -> Option<f64> {
        let (n, m) = (self.n, self.switches);
        if m == 0 {
            return None;
        }
        sys.switches(t1, &self.y_new[..n], &mut self.g_new);
        if !(0..m).any(|j| self.g[j] * self.g_new[j] < 0.0) {
            return None;
        }
        self.build_dense(h);
        let mut first = 1.0f64;
        for j in 0..m {
            if self.g[j] * self.g_new[j] < 0.0 {
                first = first.min(self.zero(sys, t, h, j, first));
            }
        }
        (first > SWITCH_MIN && first < 1.0).then_some(first)
    }

    /// The zero of switching function j on the dense output in (0, hi], Illinois method;
    /// `hi` when the function does not change sign before it.
    fn zero(&mut self, sys: &impl System, t: f64, h: f64, j: usize, hi: f64) -> f64 {
        let n = self.n;
        let mut g = [0.0; MAX_SWITCHES];
        let mut value = |s: &mut Self, theta: f64| {
            for i in 0..n {
                s.y_stage[i] = dense_component(&s.y, &s.dense, i, theta);
            }
            sys.switches(t + theta * h, &s.y_stage[..n], &mut g);
            g[j]
        };
        let (mut a, mut ga) = (0.0, self.g[j]);
        let (mut b, mut gb) = (hi, if hi < 1.0 { value(self, hi) } else { self.g_new[j] });
        if ga * gb > 0.0 {
            return hi;
        }
        let mut side = 0i8;
        for _ in 0..80 {
            if (b - a).abs() <= 1e-13 || gb == 0.0 {
                break;
            }
            let c = (a * gb - b * ga) / (gb - ga);
            let c = if c > a.min(b) && c < a.max(b) { c } else { 0.5 * (a + b) };
            let gc = value(self, c);
            if gc * gb < 0.0 {
                (a, ga) = (b, gb);
                side = 0;
            } else {
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            }
            (b, gb) = (c, gc);
        }
        b
    }

    /// Accepts the attempted step: builds its dense output, shows it to the observer, then moves
    /// the state and the FSAL stage on.
    fn commit(
        &mut self,
        t0: f64,
        t1: f64,
        h: f64,
        landed: bool,
        observe: &mut impl FnMut(&Step) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let n = self.n;
        self.build_dense(h);
        for i in 0..n {
            self.y_max[i] = self.y_max[i].max(self.y_new[i].abs());
        }
        let step = Step { t0, t1, y0: &self.y[..n], y1: &self.y_new[..n], dense: &self.dense, landed };
        let flow = observe(&step);
        self.y[..n].copy_from_slice(&self.y_new[..n]);
        self.g[..self.switches].copy_from_slice(&self.g_new[..self.switches]);
        let (first, rest) = self.k.split_at_mut(6);
        first[0][..n].copy_from_slice(&rest[0][..n]);
        flow
    }
}

/// Component i of the continuous extension from y0 with coefficients `dense` at θ.
fn dense_component(y0: &[f64], dense: &[[f64; MAX_STATES]; 4], i: usize, theta: f64) -> f64 {
    let s = 1.0 - theta;
    let [d1, d2, d3, d4] = dense;
    y0[i] + theta * (d1[i] + s * (d2[i] + theta * (d3[i] + s * d4[i])))
}

/// out = y + h Σ a_m k_m over the stages that `a` covers (at least one).
fn combine(out: &mut [f64], y: &[f64], k: &[[f64; MAX_STATES]; 7], a: &[f64], h: f64) {
    let c = h * a[0];
    for ((o, &yv), &kv) in out.iter_mut().zip(y).zip(&k[0]) {
        *o = yv + c * kv;
    }
    for (km, &am) in k[1..].iter().zip(&a[1..]) {
        let c = h * am;
        for (o, &kv) in out.iter_mut().zip(km) {
            *o += c * kv;
        }
    }
}

/// The next point a step must land on after t: the caller's next breakpoint or t_end.
fn next_stop(next_break: &mut impl FnMut(f64) -> f64, t: f64, t_end: f64) -> f64 {
    let b = next_break(t);
    // A breakpoint not after t (a caller's slip, or NaN) would stall the integration: skip it.
    if b > t { b.min(t_end) } else { t_end }
}

/// The step to take from t with proposed size h before the stop `brk`: (size, end, lands on brk).
fn land(t: f64, h: f64, brk: f64) -> (f64, f64, bool) {
    let gap = brk - t;
    // The few ulps of brk keep the rounding of t + h from leaving a sliver when h ≪ |t|.
    if gap <= h * (1.0 + SLIVER) + 4.0 * f64::EPSILON * brk.abs() { (gap, brk, true) } else { (h, t + h, false) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// y' = M y for two states.
    struct Linear([[f64; 2]; 2]);
    impl System for Linear {
        fn len(&self) -> usize {
            2
        }
        fn rhs(&self, _: f64, y: &[f64], dy: &mut [f64]) {
            let m = self.0;
            (dy[0], dy[1]) = (m[0][0] * y[0] + m[0][1] * y[1], m[1][0] * y[0] + m[1][1] * y[1]);
        }
    }

    /// y' = f(t, y) for one state.
    struct Scalar<F: Fn(f64, f64) -> f64>(F);
    impl<F: Fn(f64, f64) -> f64> System for Scalar<F> {
        fn len(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = (self.0)(t, y[0]);
        }
    }

    /// Angular frequency of the oscillator x'' = -W² x: period 1, x(0) = 1, x'(0) = 0.
    const W: f64 = std::f64::consts::TAU;
    const OSCILLATOR: Linear = Linear([[0.0, 1.0], [-W * W, 0.0]]);
    const SCALE: [f64; 2] = [1.0, W];

    fn settings(rtol: f64) -> Settings {
        Settings { rtol, h_max: f64::INFINITY, h_min: 0.0, max_steps: 1_000_000, h_start: 0.0 }
    }
    fn breaks(points: &[f64]) -> impl FnMut(f64) -> f64 + '_ {
        |t| points.iter().copied().find(|&b| b > t).unwrap_or(f64::INFINITY)
    }
    fn all(_: &Step) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// The oscillator's error at t relative to its amplitudes.
    fn oscillator_error(t: f64, y: &[f64]) -> f64 {
        (y[0] - (W * t).cos()).abs().max((y[1] + W * (W * t).sin()).abs() / W)
    }
    fn oscillate(ode: &mut Dopri5, rtol: f64, t_end: f64, observe: impl FnMut(&Step) -> ControlFlow<()>) -> Stats {
        ode.integrate(&OSCILLATOR, 0.0, &[1.0, 0.0], t_end, &SCALE, &settings(rtol), breaks(&[]), observe).unwrap()
    }

    #[test]
    fn oscillator_meets_tolerance_and_error_is_proportional() {
        let mut ode = Dopri5::new();
        let mut error = |rtol| {
            oscillate(&mut ode, rtol, 20.0, all);
            oscillator_error(20.0, ode.y())
        };
        let (coarse, fine) = (error(1e-6), error(1e-8));
        assert!(fine < 1e-6, "error {fine:e} at rtol 1e-8 over 20 periods");
        assert!(coarse / fine > 10.0, "errors {coarse:e} at 1e-6 and {fine:e} at 1e-8");
    }

    #[test]
    fn dense_output_follows_the_solution_and_matches_the_step_ends() {
        let (mut ode, mut out) = (Dopri5::new(), [0.0; 2]);
        let (mut inside, mut ends) = (0.0f64, 0.0f64);
        oscillate(&mut ode, 1e-9, 2.0, |s: &Step| {
            for theta in (1..10).map(|j| f64::from(j) / 10.0) {
                s.at(theta, &mut out);
                inside = inside.max(oscillator_error(s.t0() + theta * (s.t1() - s.t0()), &out));
            }
            ends = ends.max(oscillator_error(s.t1(), s.y1()));
            s.at(0.0, &mut out);
            assert_eq!(out.map(f64::to_bits), [s.y0()[0].to_bits(), s.y0()[1].to_bits()]);
            for (i, scale) in SCALE.iter().enumerate() {
                assert_relative_eq!(s.component(i, 1.0), s.y1()[i], epsilon = 1e-15 * scale);
            }
            ControlFlow::Continue(())
        });
        // No worse inside than at the ends: the interpolation adds nothing to the global error
        // (a cubic Hermite interpolant would, about 10 times as much).
        assert!(inside < 1e-7 && inside < 1.5 * ends, "dense error {inside:e}, at the step ends {ends:e}");
    }

    /// Errors of y' = y with n fixed steps: at t = 1, and at the middle of the first step.
    fn fixed_step_errors(n: u32) -> (f64, f64) {
        let h = 1.0 / f64::from(n);
        let s = Settings { rtol: 1e6, h_max: h, h_min: 0.0, max_steps: 10_000, h_start: 0.0 };
        let (mut ode, mut mid) = (Dopri5::new(), f64::NAN);
        let observe = |st: &Step| {
            mid = if mid.is_nan() { (st.component(0, 0.5) - (0.5 * h).exp()).abs() } else { mid };
            ControlFlow::Continue(())
        };
        let stats = ode.integrate(&Scalar(|_, y| y), 0.0, &[1.0], 1.0, &[1.0], &s, breaks(&[]), observe).unwrap();
        assert_eq!((stats.accepted, stats.rejected), (u64::from(n), 0), "the step is h_max");
        ((ode.y()[0] - 1f64.exp()).abs(), mid)
    }

    #[test]
    fn fifth_order_convergence_and_fourth_order_dense_output() {
        let errors = [8, 16, 32].map(fixed_step_errors);
        for pair in errors.windows(2) {
            let ratio = pair[0].0 / pair[1].0;
            assert!((20.0..45.0).contains(&ratio), "global error ratio {ratio} on halving h");
            // The continuous extension's local error is O(h^5); a cubic Hermite's would be O(h^4).
            let ratio = pair[0].1 / pair[1].1;
            assert!((24.0..45.0).contains(&ratio), "dense local error ratio {ratio} on halving h");
        }
    }

    #[test]
    fn steps_land_exactly_on_breakpoints_and_the_end() {
        let points = [0.1, 0.25, 0.3333];
        let (mut ode, mut ends, mut crossed) = (Dopri5::new(), Vec::new(), false);
        let observe = |s: &Step| {
            crossed |= points.iter().any(|&b| s.t0() < b && b < s.t1());
            ends.push(s.t1().to_bits());
            ControlFlow::Continue(())
        };
        ode.integrate(&OSCILLATOR, 0.0, &[1.0, 0.0], 1.0, &SCALE, &settings(1e-8), breaks(&points), observe).unwrap();
        assert!(!crossed, "a step crossed a breakpoint");
        assert!(points.iter().all(|b| ends.contains(&b.to_bits())), "missed a breakpoint: {ends:?}");
        assert_eq!(ends.last(), Some(&1f64.to_bits()));
        assert!(oscillator_error(1.0, ode.y()) < 1e-7);
    }

    #[test]
    fn the_step_size_carries_on_past_a_tiny_landing_step() {
        let mut ode = Dopri5::new();
        let mut steps = |points: &[f64]| {
            let s = settings(1e-8);
            ode.integrate(&OSCILLATOR, 0.0, &[1.0, 0.0], 1.0, &SCALE, &s, breaks(points), all).unwrap().accepted
        };
        let (plain, split) = (steps(&[]), steps(&[0.5, 0.5 + 1e-9]));
        // Extra: the steps onto 0.5 and the 1e-9 one, and one for the shifted step sequence;
        // regrowing from the 1e-9 step would take about as many again.
        assert!(split <= plain + 3, "{split} steps with a 1e-9 landing step, {plain} without");
    }

    #[test]
    fn a_breakpoint_at_a_kink_is_exact_and_cheaper() {
        let sys = Scalar(|t: f64, _| (t - 0.5).max(0.0));
        let mut ode = Dopri5::new();
        let mut run = |points: &[f64]| {
            let stats = ode.integrate(&sys, 0.0, &[0.0], 1.0, &[0.1], &settings(1e-8), breaks(points), all).unwrap();
            ((ode.y()[0] - 0.125).abs(), stats.accepted + stats.rejected)
        };
        let ((with, with_steps), (without, without_steps)) = (run(&[0.5]), run(&[]));
        assert!(with < 1e-10 && without < 1e-6, "errors {with:e} with the breakpoint, {without:e} without");
        assert!(with_steps < without_steps, "{with_steps} steps with the breakpoint, {without_steps} without");
    }

    #[test]
    fn mixed_time_scales_stay_stable_and_accurate() {
        let (mut ode, sys) = (Dopri5::new(), Linear([[-1.0, 0.0], [0.0, -1000.0]]));
        let s = settings(1e-6);
        let stats = ode.integrate(&sys, 0.0, &[1.0, 1.0], 10.0, &[1e-3; 2], &s, breaks(&[]), all).unwrap();
        assert_relative_eq!(ode.y()[0], (-10f64).exp(), epsilon = 1e-6);
        assert!(ode.y()[1].abs() < 1e-6, "fast state {} should have decayed", ode.y()[1]);
        // Stability bounds the step near 3.3/1000: some thousands of steps, few of them rejected.
        assert!(stats.accepted < 6000 && stats.rejected < stats.accepted / 4, "{stats:?}");
    }

    #[test]
    fn the_observer_can_stop_the_integration() {
        let (mut ode, mut seen, mut last) = (Dopri5::new(), 0, [0.0; 2]);
        let stats = oscillate(&mut ode, 1e-8, 20.0, |s: &Step| {
            (seen, last) = (seen + 1, [s.y1()[0], s.y1()[1]]);
            if seen == 5 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        });
        assert_eq!(stats.accepted, 5);
        assert_eq!([ode.y()[0].to_bits(), ode.y()[1].to_bits()], last.map(f64::to_bits));
    }

    #[test]
    fn failures_are_reported() {
        let mut ode = Dopri5::new();
        let mut run = |f: &dyn Fn(f64, f64) -> f64, s: Settings| {
            ode.integrate(&Scalar(f), 0.0, &[1.0], 10.0, &[1.0], &s, breaks(&[]), all).unwrap_err()
        };
        let few = Settings { max_steps: 3, ..settings(1e-8) };
        assert!(matches!(run(&|_, y| -y, few), OdeError::TooManySteps { .. }));
        let coarse = Settings { h_min: 1.0, ..settings(1e-8) };
        assert!(matches!(run(&|t, y| (10.0 * t).sin() * y, coarse), OdeError::StepTooSmall { t: 0.0, .. }));
        // NaN beyond t = 0.5: the steps creeping up to it must not end as StepTooSmall.
        match run(&|t, y| if t > 0.5 { f64::NAN } else { y }, settings(1e-8)) {
            OdeError::NotFinite { t } => assert!(t > 0.0 && t <= 0.5, "stopped at {t}"),
            e => panic!("{e}"),
        }
    }

    #[test]
    fn no_growth_after_a_rejection_and_no_slivers() {
        let mut ctl = Control::new();
        assert!(ctl.accepted(1.0, 1.0, 1e-6) > 5.0);
        ctl.rejected(1.0, 2.0);
        assert!(ctl.accepted(1.0, 2.0, 1e-6) <= 1.0, "grew right after a rejection");
        assert!(land(0.0, 0.1, 0.1 + 1e-14).2 && !land(0.0, 0.1, 0.1 + 1e-12).2);
        assert_eq!(land(1e6, 1e-9, 1e6 + 1e-9).1.to_bits(), (1e6 + 1e-9f64).to_bits());
    }

    #[test]
    fn reuse_gives_identical_results() {
        let mut ode = Dopri5::new();
        let mut run = |rtol| (oscillate(&mut ode, rtol, 3.0, all), [ode.y()[0].to_bits(), ode.y()[1].to_bits()]);
        let first = run(1e-7);
        run(1e-3);
        assert_eq!(run(1e-7), first);
    }
}
