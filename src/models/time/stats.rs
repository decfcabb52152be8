//! The statistics of one simulation over [settle, duration], from the integrator's accepted
//! steps. Each step is sampled at its five Gauss–Lobatto nodes ([`LOBATTO`], the first the
//! previous step's last), where the car's signals follow from the dense output:
//! - the seat acceleration's quartic through the five drives the Wk cascade, propagated
//!   exactly ([`WkFilter`]), whose output a_w is a polynomial on each piece of the step: ∫a_w²
//!   and ∫a_w⁴ by Gauss quadrature on it, exact to round-off;
//! - the other integrals (∫a², ∫θ̈², ∫φ̈², per wheel ∫ΔN², ∫δ²) by the Lobatto rule on the
//!   nodes, exact for degree 7 (the integrands are smooth within a step: steps end on the
//!   road's kinks and the forces' switches);
//! - the extremes from the samples at each step's middle and end, a sample larger than its two neighbours refined by the
//!   parabola through the three when no kink lies between them; the times on a stop or off
//!   the ground from the indicator of a positive margin between samples, the crossings
//!   located linearly (they lie on step ends); MTVV (ISO 2631-1, 6.3.1) the largest 1 s
//!   running RMS of a_w, from the exact ∫a_w² on a grid of [`MTVV_DT`], refined the same way.
//!
//! So the integrator controls the car's states only, and every statistic's error follows
//! from theirs: it falls with the step as theirs does, which is what the two runs'
//! comparison relies on.

use super::car::{Drive, MAX_WHEELS, Signals};
use super::wk::{LOBATTO, LOBATTO_WEIGHTS, Piece, WkFilter, abs_max_above, quartic_through};
use crate::numeric::ode::{MAX_STATES, Step};

/// Spacing of the running RMS's grid \[s\].
pub const MTVV_DT: f64 = 1e-3;
/// The running RMS's window (ISO 2631-1) \[s\].
const MTVV_WINDOW: usize = 1000;
/// The nodes of a step whose samples the extremes and times take (the middle and the end: at
/// most 2 ms apart, the steps being at most 4 ms).
const SAMPLED: [usize; 2] = [2, 4];
/// Tracked maxima, per wheel: −N, δ, −δ, F_d, −F_d (|a| and |a_w| come from their
/// polynomials).
const PEAKS: usize = 5 * MAX_WHEELS;

/// One wheel's statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelSummary {
    /// RMS dynamic tyre load \[N\].
    pub rms_tyre_load: f64,
    /// Least total tyre load \[N\].
    pub min_tyre_load: f64,
    /// Time with the total load ≤ 0 \[s\].
    pub lift_off_time: f64,
    /// RMS travel \[m\].
    pub rms_travel: f64,
    /// Largest extension \[m\].
    pub max_travel: f64,
    /// Largest compression (negative) \[m\].
    pub min_travel: f64,
    /// Time on either stop \[s\].
    pub stop_time: f64,
    /// Largest |damper force| \[N\].
    pub max_damper_force: f64,
}

/// The statistics of one simulation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    /// RMS seat (body) acceleration [m/s²].
    pub rms_acc: f64,
    /// RMS Wk-weighted acceleration [m/s²].
    pub rms_acc_wk: f64,
    /// VDV of a_w [m/s^1.75].
    pub vdv_wk: f64,
    /// MTVV of a_w [m/s²] (NaN when the window is shorter than 1 s).
    pub mtvv_wk: f64,
    /// Crest factor of a_w [-].
    pub crest_wk: f64,
    /// Largest |a| [m/s²].
    pub max_acc: f64,
    /// RMS pitch acceleration [rad/s²] (NaN without pitch).
    pub rms_pitch_acc: f64,
    /// RMS roll acceleration [rad/s²] (NaN without roll).
    pub rms_roll_acc: f64,
    /// Per wheel.
    pub wheels: [WheelSummary; MAX_WHEELS],
}

/// The running extremes, refined inside a step.
#[derive(Clone, Debug)]
struct Peaks {
    best: [f64; PEAKS],
    prev: [[f64; PEAKS]; 2],
    times: [f64; 2],
    /// Samples of the current step so far (the step's start included).
    in_step: usize,
}

impl Peaks {
    fn new() -> Self {
        Self { best: [f64::NEG_INFINITY; PEAKS], prev: [[0.0; PEAKS]; 2], times: [0.0; 2], in_step: 0 }
    }

    /// A new step starts at the last sample.
    /// A new step starts; after a kink only its first sample (the kink) is kept, otherwise
    /// the last two, so that a peak at a step's end is refined across it.
    fn new_step(&mut self, after_kink: bool) {
        if after_kink {
            self.in_step = self.in_step.min(1);
        }
    }

    /// The samples of the first `used` extremes at t.
    fn push(&mut self, t: f64, g: &[f64; PEAKS], used: usize) {
        for (k, (&gk, best)) in g.iter().zip(self.best.iter_mut()).enumerate().take(used) {
            *best = best.max(gk);
            if self.in_step >= 2 {
                let vertex = parabola_max([self.times[0], self.times[1], t], [self.prev[0][k], self.prev[1][k], gk]);
                *best = best.max(vertex);
            }
        }
        let [older, old] = &mut self.prev;
        older[..used].copy_from_slice(&old[..used]);
        old[..used].copy_from_slice(&g[..used]);
        self.times = [self.times[1], t];
        self.in_step += 1;
    }
}

/// The vertex of the parabola through three samples when the middle one is a local maximum
/// and the vertex lies between the outer two; −∞ otherwise.
fn parabola_max(t: [f64; 3], g: [f64; 3]) -> f64 {
    if !(g[1] >= g[0] && g[1] >= g[2]) {
        return f64::NEG_INFINITY;
    }
    let (h1, h2) = (t[1] - t[0], t[2] - t[1]);
    let (d1, d2) = ((g[1] - g[0]) / h1, (g[2] - g[1]) / h2);
    let a = (d2 - d1) / (h1 + h2);
    if a.is_nan() || a >= 0.0 {
        return f64::NEG_INFINITY;
    }
    let slope = d1 + a * h1;
    let offset = -slope / (2.0 * a);
    if offset < -h1 || offset > h2 { f64::NEG_INFINITY } else { g[1] - slope * slope / (4.0 * a) }
}

/// The car's signals at a step's Lobatto nodes and the Wk filter that follows them: what the
/// statistics and a history both sample.
pub struct Weighted {
    /// The signals at the nodes of the last step (a_w is the pieces').
    pub nodes: [Signals; 5],
    /// The seat acceleration's quartic on the last step (in the step's fraction θ).
    pub input: [f64; 5],
    filter: WkFilter,
    started: bool,
    y: [f64; MAX_STATES],
}

impl Default for Weighted {
    fn default() -> Self {
        Self::new()
    }
}

impl Weighted {
    /// At rest, before any step.
    pub fn new() -> Self {
        Self {
            nodes: [Signals::default(); 5],
            input: [0.0; 5],
            filter: WkFilter::new(),
            started: false,
            y: [0.0; MAX_STATES],
        }
    }

    /// Ready for a new integration from rest.
    pub fn reset(&mut self) {
        self.filter.reset();
        self.started = false;
    }

    /// Samples the step at its nodes and advances the filter over it, handing `visit` a_w on
    /// each piece of the step.
    pub fn step(&mut self, drive: &Drive, step: &Step, visit: impl FnMut(&Piece)) {
        let (t0, h) = (step.t0(), step.t1() - step.t0());
        let n = drive.states();
        if self.started {
            self.nodes[0] = self.nodes[4];
        } else {
            drive.signals(t0, &step.y0()[..n], &mut self.nodes[0]);
            self.started = true;
        }
        for (j, &theta) in LOBATTO.iter().enumerate().skip(1) {
            if j == 4 {
                self.y[..n].copy_from_slice(&step.y1()[..n]);
            } else {
                step.at(theta, &mut self.y[..n]);
            }
            let t = if j == 4 { step.t1() } else { t0 + theta * h };
            drive.signals(t, &self.y[..n], &mut self.nodes[j]);
        }
        self.input = quartic_through(&std::array::from_fn(|j| self.nodes[j].seat_acc));
        self.filter.advance(h, &self.input, visit);
    }
}

/// The integrals over [settle, t]: ∫a², ∫a_w², ∫a_w⁴, ∫θ̈², ∫φ̈², per wheel ∫ΔN² and ∫δ².
#[derive(Clone, Copy, Debug, Default)]
struct Integrals {
    acc: f64,
    acc_wk: f64,
    acc_wk4: f64,
    pitch: f64,
    roll: f64,
    load: [f64; MAX_WHEELS],
    travel: [f64; MAX_WHEELS],
}

/// The statistics being gathered over one integration.
pub struct Stats {
    weighted: Weighted,
    integrals: Integrals,
    peaks: Peaks,
    /// The last sample's time and margins (lift-off, stop) per wheel.
    last: Option<(f64, [f64; MAX_WHEELS], [f64; MAX_WHEELS])>,
    lift_time: [f64; MAX_WHEELS],
    stop_time: [f64; MAX_WHEELS],
    mtvv: RunningRms,
    /// Whether the last step ended on a kink.
    after_kink: bool,
    /// Largest |a| and |a_w| so far.
    max_acc: f64,
    max_acc_wk: f64,
}

impl Stats {
    /// Empty statistics (allocated once per worker, reset per simulation).
    pub fn new() -> Self {
        Self {
            weighted: Weighted::new(),
            integrals: Integrals::default(),
            peaks: Peaks::new(),
            last: None,
            lift_time: [0.0; MAX_WHEELS],
            stop_time: [0.0; MAX_WHEELS],
            mtvv: RunningRms::new(),
            after_kink: true,
            max_acc: 0.0,
            max_acc_wk: 0.0,
        }
    }

    /// Ready for a new simulation.
    pub fn reset(&mut self) {
        self.weighted.reset();
        self.integrals = Integrals::default();
        self.peaks = Peaks::new();
        self.mtvv.reset();
        self.last = None;
        self.lift_time = [0.0; MAX_WHEELS];
        self.stop_time = [0.0; MAX_WHEELS];
        self.after_kink = true;
        self.max_acc = 0.0;
        self.max_acc_wk = 0.0;
    }

    /// Takes one accepted step: before `settle` only the filter follows it.
    pub fn observe(&mut self, drive: &Drive, step: &Step) {
        let (t0, h) = (step.t0(), step.t1() - step.t0());
        let collect = t0 >= drive.settle;
        let (integrals, mtvv) = (&mut self.integrals, &mut self.mtvv);
        let max_acc_wk = &mut self.max_acc_wk;
        self.weighted.step(drive, step, |piece| {
            if collect {
                let start = integrals.acc_wk;
                mtvv.observe(drive.settle, t0 + piece.from * h, h * (piece.to - piece.from), piece, start);
                let (two, four, max) = piece.scan(*max_acc_wk);
                let span = h * (piece.to - piece.from);
                integrals.acc_wk += two * span;
                integrals.acc_wk4 += four * span;
                *max_acc_wk = max;
            }
        });
        if !collect {
            return;
        }
        let nodes = &self.weighted.nodes;
        let samples: [(f64, f64); 5] = std::array::from_fn(|j| (LOBATTO[j], nodes[j].seat_acc));
        self.max_acc = abs_max_above(&self.weighted.input, &samples, self.max_acc);
        self.lobatto(drive, h);
        if self.last.is_none() {
            let s = self.weighted.nodes[0];
            self.sample(drive, t0, &s);
        }
        self.peaks.new_step(self.after_kink);
        self.after_kink = step.ends_on_kink();
        for j in SAMPLED {
            let s = self.weighted.nodes[j];
            self.sample(drive, t0 + LOBATTO[j] * h, &s);
        }
    }

    /// The integrals' Lobatto sums over the step.
    fn lobatto(&mut self, drive: &Drive, h: f64) {
        let (nb, nw) = (drive.car.nb, drive.car.nw);
        let i = &mut self.integrals;
        for (s, &w) in self.weighted.nodes.iter().zip(&LOBATTO_WEIGHTS) {
            let w = w * h;
            i.acc += w * s.seat_acc * s.seat_acc;
            if nb >= 2 {
                i.pitch += w * s.qdd[1] * s.qdd[1];
            }
            if nb >= 3 {
                i.roll += w * s.qdd[2] * s.qdd[2];
            }
            for k in 0..nw {
                let dn = s.tyre_load[k] - drive.car.corners[k].n0;
                i.load[k] += w * dn * dn;
                i.travel[k] += w * s.travel[k] * s.travel[k];
            }
        }
    }

    fn sample(&mut self, drive: &Drive, t: f64, s: &Signals) {
        let mut g = [f64::NEG_INFINITY; PEAKS];
        for i in 0..drive.car.nw {
            let w = &mut g[5 * i..5 * i + 5];
            w.copy_from_slice(&[-s.tyre_load[i], s.travel[i], -s.travel[i], s.damper[i], -s.damper[i]]);
        }
        self.peaks.push(t, &g, 5 * drive.car.nw);
        if let Some((ta, lift, stop)) = self.last {
            for i in 0..drive.car.nw {
                self.lift_time[i] += positive_time(ta, t, lift[i], s.lift[i]);
                self.stop_time[i] += positive_time(ta, t, stop[i], s.stop[i]);
            }
        }
        self.last = Some((t, s.lift, s.stop));
    }

    /// The summary of an integration over [settle, end].
    pub fn finish(&self, drive: &Drive, end: f64) -> Summary {
        let span = end - drive.settle;
        let i = &self.integrals;
        let rms = |v: f64| (v.max(0.0) / span).sqrt();
        let (nb, nw) = (drive.car.nb, drive.car.nw);
        let p = &self.peaks.best;
        let mut s = Summary {
            rms_acc: rms(i.acc),
            rms_acc_wk: rms(i.acc_wk),
            vdv_wk: i.acc_wk4.max(0.0).powf(0.25),
            mtvv_wk: self.mtvv.value(),
            crest_wk: 0.0,
            max_acc: self.max_acc,
            rms_pitch_acc: if nb >= 2 { rms(i.pitch) } else { f64::NAN },
            rms_roll_acc: if nb >= 3 { rms(i.roll) } else { f64::NAN },
            wheels: [WheelSummary::default(); MAX_WHEELS],
        };
        s.crest_wk = self.max_acc_wk / s.rms_acc_wk;
        for w in 0..nw {
            let q = &p[5 * w..5 * w + 5];
            s.wheels[w] = WheelSummary {
                rms_tyre_load: rms(i.load[w]),
                // the clipped load cannot be below 0: a refined sample near lift-off can
                min_tyre_load: if drive.car.lift_off { (-q[0]).max(0.0) } else { -q[0] },
                lift_off_time: self.lift_time[w],
                rms_travel: rms(i.travel[w]),
                max_travel: q[1],
                min_travel: -q[2],
                stop_time: self.stop_time[w],
                max_damper_force: q[3].max(q[4]),
            };
        }
        s
    }
}

/// The 1 s running mean square of a_w on a grid of [`MTVV_DT`] from `settle`, and its
/// largest value (refined as a peak).
struct RunningRms {
    /// ∫a_w² at the grid's last window, as a ring.
    ring: Box<[f64; MTVV_WINDOW + 1]>,
    /// Grid samples taken.
    grid: usize,
    peak: Peaks,
}

impl RunningRms {
    fn new() -> Self {
        Self { ring: Box::new([0.0; MTVV_WINDOW + 1]), grid: 0, peak: Peaks::new() }
    }

    fn reset(&mut self) {
        self.grid = 0;
        self.peak = Peaks::new();
    }

    /// The grid's points inside a piece of a_w starting at time `from` and lasting `span`,
    /// with ∫a_w² = `start` at its start.
    fn observe(&mut self, settle: f64, from: f64, span: f64, piece: &Piece, start: f64) {
        loop {
            let tg = settle + self.grid as f64 * MTVV_DT;
            if tg > (from + span) * (1.0 + 1e-15) {
                break;
            }
            let sigma = if span > 0.0 { ((tg - from) / span).clamp(0.0, 1.0) } else { 0.0 };
            let value = start + span * piece.square(sigma);
            self.ring[self.grid % (MTVV_WINDOW + 1)] = value;
            if self.grid >= MTVV_WINDOW {
                let old = self.ring[(self.grid - MTVV_WINDOW) % (MTVV_WINDOW + 1)];
                let mut g = [f64::NEG_INFINITY; PEAKS];
                g[0] = (value - old) / (MTVV_WINDOW as f64 * MTVV_DT);
                self.peak.push(tg, &g, 1);
            }
            self.grid += 1;
        }
    }

    /// MTVV: the largest 1 s RMS (NaN when the window is shorter than 1 s).
    fn value(&self) -> f64 {
        if self.grid > MTVV_WINDOW { self.peak.best[0].max(0.0).sqrt() } else { f64::NAN }
    }
}

impl Default for Stats {
    fn default() -> Self {
        Self::new()
    }
}

/// The time in [ta, tb] where a margin linear between ma and mb is > 0.
fn positive_time(ta: f64, tb: f64, ma: f64, mb: f64) -> f64 {
    match (ma > 0.0, mb > 0.0) {
        (true, true) => tb - ta,
        (false, false) => 0.0,
        (true, false) => (tb - ta) * ma / (ma - mb),
        (false, true) => (tb - ta) * mb / (mb - ma),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The parabola's vertex is exact for a parabola, with unequal spacing.
    #[test]
    fn parabola_vertex() {
        let g = |t: f64| 3.0 - 2.0 * (t - 0.37) * (t - 0.37);
        let t = [0.1, 0.3, 0.8];
        assert_relative_eq!(parabola_max(t, t.map(g)), 3.0, max_relative = 1e-14);
        // not a local maximum: nothing
        assert!(parabola_max([0.0, 1.0, 2.0], [0.0, 1.0, 2.0]).is_infinite());
    }

    /// Crossings are located linearly, both ways.
    #[test]
    fn positive_times() {
        assert_relative_eq!(positive_time(0.0, 1.0, -1.0, 3.0), 0.75, max_relative = 1e-14);
        assert_relative_eq!(positive_time(0.0, 1.0, 1.0, -3.0), 0.25, max_relative = 1e-14);
        assert_relative_eq!(positive_time(2.0, 3.0, 1.0, 1.0), 1.0, max_relative = 1e-14);
        assert_eq!(positive_time(2.0, 3.0, -1.0, 0.0).to_bits(), 0f64.to_bits());
    }
}
