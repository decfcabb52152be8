//! The statistics of one simulation over [settle, duration], from the integrator's accepted
//! steps: RMS and VDV from the integrals carried as states (so the step control bounds
//! their error), and the extremes, the times on a stop or off the ground and the MTVV from
//! the dense output sampled inside each step.
//!
//! Extremes: every step is sampled at least every [`SAMPLE_DT`] (at its end when short), and
//! a sample larger than its two neighbours is refined by the parabola through the three, when
//! no kink lies between them (steps end on the road's kinks and the forces' switches, where a
//! sample always lies; the solution is smooth between them). Times: the indicator of a positive margin (tyre load below zero, travel past a
//! stop's gap) integrated between samples with the crossings located linearly. MTVV (ISO
//! 2631-1, 6.3.1): the largest 1 s running RMS of a_w, from ∫a_w² on a grid of
//! [`MTVV_DT`], refined the same way.

use super::car::{Drive, MAX_WHEELS, Signals, body_integrals};
use crate::numeric::ode::Step;

/// Longest interval between two samples of the dense output [s]: a step longer than
/// [`SHORT_STEP`] is sampled at least at its middle too, and refined there.
pub const SAMPLE_DT: f64 = 2e-3;
/// A step this short is sampled at its end only: the raw maximum of samples this close is
/// within 10⁻³ of the true one for content up to 28 Hz (faster content takes shorter steps:
/// 50 Hz takes about 0.1 ms at the default tolerance), and the two runs' comparison flags
/// it otherwise.
pub const SHORT_STEP: f64 = 5e-4;
/// Spacing of the running RMS's grid [s].
pub const MTVV_DT: f64 = 1e-3;
/// The running RMS's window (ISO 2631-1) [s].
const MTVV_WINDOW: usize = 1000;
/// Tracked maxima: a, −a, a_w, −a_w, then per wheel −N, δ, −δ, F_d, −F_d.
const PEAKS: usize = 4 + 5 * MAX_WHEELS;

/// One wheel's statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelSummary {
    /// RMS dynamic tyre load [N].
    pub rms_tyre_load: f64,
    /// Least total tyre load [N].
    pub min_tyre_load: f64,
    /// Time with the total load ≤ 0 [s].
    pub lift_off_time: f64,
    /// RMS travel [m].
    pub rms_travel: f64,
    /// Largest extension [m].
    pub max_travel: f64,
    /// Largest compression (negative) [m].
    pub min_travel: f64,
    /// Time on either stop [s].
    pub stop_time: f64,
    /// Largest |damper force| [N].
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
        self.prev[0] = self.prev[1];
        self.prev[1] = *g;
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

/// The statistics being gathered over one integration.
pub struct Stats {
    peaks: Peaks,
    /// The last sample's time and margins (lift-off, stop) per wheel.
    last: Option<(f64, [f64; MAX_WHEELS], [f64; MAX_WHEELS])>,
    lift_time: [f64; MAX_WHEELS],
    stop_time: [f64; MAX_WHEELS],
    /// ∫a_w² at the MTVV grid's last window, as a ring.
    ring: Box<[f64; MTVV_WINDOW + 1]>,
    /// Grid samples taken.
    grid: usize,
    mtvv: Peaks,
    /// Whether the last step ended on a kink.
    after_kink: bool,
    y: [f64; crate::numeric::ode::MAX_STATES],
}

impl Stats {
    /// Empty statistics (allocated once per worker, reset per simulation).
    pub fn new() -> Self {
        Self {
            peaks: Peaks::new(),
            last: None,
            lift_time: [0.0; MAX_WHEELS],
            stop_time: [0.0; MAX_WHEELS],
            ring: Box::new([0.0; MTVV_WINDOW + 1]),
            grid: 0,
            mtvv: Peaks::new(),
            after_kink: true,
            y: [0.0; crate::numeric::ode::MAX_STATES],
        }
    }

    /// Ready for a new simulation.
    pub fn reset(&mut self) {
        self.peaks = Peaks::new();
        self.mtvv = Peaks::new();
        self.last = None;
        self.lift_time = [0.0; MAX_WHEELS];
        self.stop_time = [0.0; MAX_WHEELS];
        self.grid = 0;
        self.after_kink = true;
    }

    /// Takes one accepted step.
    pub fn observe(&mut self, drive: &Drive, step: &Step) {
        let (t0, t1) = (step.t0(), step.t1());
        if t0 < drive.settle {
            return;
        }
        let n = drive.states();
        let mut s = Signals::default();
        if self.last.is_none() {
            self.y[..n].copy_from_slice(&step.y0()[..n]);
            drive.signals(t0, &self.y[..n], &mut s);
            self.sample(drive, t0, &s);
        }
        self.peaks.new_step(self.after_kink);
        self.after_kink = step.ends_on_kink();
        let parts = if t1 - t0 <= SHORT_STEP { 1 } else { ((t1 - t0) / SAMPLE_DT).ceil().max(2.0) as usize };
        for k in 1..=parts {
            let theta = k as f64 / parts as f64;
            let t = if k == parts { t1 } else { t0 + theta * (t1 - t0) };
            if k == parts {
                self.y[..n].copy_from_slice(&step.y1()[..n]);
            } else {
                step.at(theta, &mut self.y[..n]);
            }
            drive.signals(t, &self.y[..n], &mut s);
            self.sample(drive, t, &s);
        }
        self.running_rms(drive, step);
    }

    fn sample(&mut self, drive: &Drive, t: f64, s: &Signals) {
        let mut g = [f64::NEG_INFINITY; PEAKS];
        g[..4].copy_from_slice(&[s.seat_acc, -s.seat_acc, s.seat_acc_wk, -s.seat_acc_wk]);
        for i in 0..drive.car.nw {
            let w = &mut g[4 + 5 * i..9 + 5 * i];
            w.copy_from_slice(&[-s.tyre_load[i], s.travel[i], -s.travel[i], s.damper[i], -s.damper[i]]);
        }
        self.peaks.push(t, &g, 4 + 5 * drive.car.nw);
        if let Some((ta, lift, stop)) = self.last {
            for i in 0..drive.car.nw {
                self.lift_time[i] += positive_time(ta, t, lift[i], s.lift[i]);
                self.stop_time[i] += positive_time(ta, t, stop[i], s.stop[i]);
            }
        }
        self.last = Some((t, s.lift, s.stop));
    }

    /// The MTVV grid's points inside the step.
    fn running_rms(&mut self, drive: &Drive, step: &Step) {
        let (t0, t1) = (step.t0(), step.t1());
        let i_aw2 = drive.integral_start() + 1;
        loop {
            let tg = drive.settle + self.grid as f64 * MTVV_DT;
            if tg > t1 * (1.0 + 1e-15) {
                break;
            }
            let theta = ((tg - t0) / (t1 - t0)).clamp(0.0, 1.0);
            let value = step.component(i_aw2, theta);
            self.ring[self.grid % (MTVV_WINDOW + 1)] = value;
            if self.grid >= MTVV_WINDOW {
                let old = self.ring[(self.grid - MTVV_WINDOW) % (MTVV_WINDOW + 1)];
                let mut g = [f64::NEG_INFINITY; PEAKS];
                g[0] = (value - old) / (MTVV_WINDOW as f64 * MTVV_DT);
                self.mtvv.push(tg, &g, 1);
            }
            self.grid += 1;
        }
    }

    /// The summary, from the final state `y` of an integration over [settle, end].
    pub fn finish(&self, drive: &Drive, y: &[f64], end: f64) -> Summary {
        let span = end - drive.settle;
        let i = &y[drive.integral_start()..];
        let rms = |v: f64| (v.max(0.0) / span).sqrt();
        let (nb, nw) = (drive.car.nb, drive.car.nw);
        let b = body_integrals(nb);
        let p = &self.peaks.best;
        let mut s = Summary {
            rms_acc: rms(i[0]),
            rms_acc_wk: rms(i[1]),
            vdv_wk: i[2].max(0.0).powf(0.25),
            mtvv_wk: if self.grid > MTVV_WINDOW { self.mtvv.best[0].max(0.0).sqrt() } else { f64::NAN },
            crest_wk: 0.0,
            max_acc: p[0].max(p[1]),
            rms_pitch_acc: if nb >= 2 { rms(i[3]) } else { f64::NAN },
            rms_roll_acc: if nb >= 3 { rms(i[4]) } else { f64::NAN },
            wheels: [WheelSummary::default(); MAX_WHEELS],
        };
        s.crest_wk = p[2].max(p[3]) / s.rms_acc_wk;
        for w in 0..nw {
            let q = &p[4 + 5 * w..9 + 5 * w];
            s.wheels[w] = WheelSummary {
                rms_tyre_load: rms(i[b + w]),
                // the clipped load cannot be below 0: a refined sample near lift-off can
                min_tyre_load: if drive.car.lift_off { (-q[0]).max(0.0) } else { -q[0] },
                lift_off_time: self.lift_time[w],
                rms_travel: rms(i[b + nw + w]),
                max_travel: q[1],
                min_travel: -q[2],
                stop_time: self.stop_time[w],
                max_damper_force: q[3].max(q[4]),
            };
        }
        s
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
