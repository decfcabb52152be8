//! One point in the time domain, certified: the car is integrated twice, with local
//! tolerances a decade apart, and the finer run is reported. A column is `ok` only when the
//! two runs agree within its tolerance (`[time] rtol` for the RMS and VDV columns, 10⁻³ for
//! the extremes, MTVV and crest factors, 1 ms for the times): if tightening the tolerance
//! tenfold at least halves the error, as it does for a method of order five away from
//! round-off, the finer run's error is below the difference of the two. When they disagree,
//! a third run a decade finer still is compared with the second ([`MAX_RUNS`]): a lightly
//! damped car, whose errors add up over its long memory, is certified at the cost of one more
//! run instead of every point paying for it.
//!
//! The integrator controls the car's states only (q, q̇): the Wk filter and every statistic
//! follow the accepted steps exactly ([`super::stats`], [`super::wk`]), so their errors are
//! those of the states' and fall with them.

use super::car::{Drive, Signals};
use super::stats::{Stats, Summary, Weighted};
use crate::numeric::ode::{Dopri5, MAX_STATES, OdeError, Settings};
use crate::table::Status;
use std::borrow::Cow;
use std::ops::ControlFlow;

/// The coarse run's local tolerance, as a fraction of `rtol`.
pub const COARSE: f64 = 1.0;
/// The fine run's local tolerance, a decade below the coarse one's.
pub const FINE: f64 = COARSE / 10.0;
/// Most integrations of a point: when two disagree, a third a decade finer is compared with
/// the finer of them, and so on; a point whose last two disagree is uncertified.
pub const MAX_RUNS: usize = 3;
/// Tolerance of the extremes, MTVV and crest factors (relative).
pub const EXTREME_RTOL: f64 = 1e-3;
/// Tolerance of the times on a stop or off the ground \[s\].
pub const TIME_ATOL: f64 = 1e-3;

/// A simulation's storage, reused from point to point by a worker.
pub struct Simulation {
    ode: Dopri5,
    stats: Stats,
    weighted: Weighted,
    floor: [f64; MAX_STATES],
    y0: [f64; MAX_STATES],
}

/// A certified simulation.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The finer run's statistics.
    pub summary: Summary,
    /// `ok`, or why not.
    pub status: Status,
    /// The largest difference of the two runs' RMS and VDV columns, relative.
    pub error: f64,
    /// The local tolerance of the run `summary` comes from (rtol·[`FINE`], or a decade
    /// below it after a third run; NaN when the integration failed).
    pub tolerance: f64,
}

impl Default for Simulation {
    fn default() -> Self {
        Self::new()
    }
}

impl Simulation {
    /// Storage for any car.
    pub fn new() -> Self {
        Self {
            ode: Dopri5::new(),
            stats: Stats::new(),
            weighted: Weighted::new(),
            floor: [0.0; MAX_STATES],
            y0: [0.0; MAX_STATES],
        }
    }

    /// Simulates `drive` over [0, duration] at `rtol`, twice (up to [`MAX_RUNS`] times while
    /// the last two disagree), and certifies the result.
    pub fn run(&mut self, drive: &Drive, duration: f64, rtol: f64) -> Outcome {
        let failed = |why: String| Outcome {
            summary: Summary::default(),
            status: Err(Cow::Owned(why)),
            error: f64::NAN,
            tolerance: f64::NAN,
        };
        let fail = |e: OdeError| failed(format!("the integration failed: {e}"));
        if !drive.initial(&mut self.y0[..drive.states()]) {
            return failed("numerical: the car has no static equilibrium (its stiffness matrix is singular)".into());
        }
        self.floors(drive);
        let n0 = drive.car.corners[..drive.car.nw].iter().fold(0f64, |m, c| m.max(c.n0));
        let mut tol = rtol * COARSE;
        let mut coarse = match self.once(drive, duration, tol) {
            Ok(s) => s,
            Err(e) => return fail(e),
        };
        let mut runs = 1;
        loop {
            runs += 1;
            tol /= 10.0;
            let fine = match self.once(drive, duration, tol) {
                Ok(s) => s,
                Err(e) => return fail(e),
            };
            let (status, error) = certify(&fine, &coarse, drive.car.nw, n0, rtol);
            if status.is_ok() || runs >= MAX_RUNS {
                return Outcome { summary: fine, status, error, tolerance: tol };
            }
            coarse = fine;
        }
    }

    /// The history of the run the point's row is written from: [`Self::run`] again, to learn
    /// at which tolerance that run was (the second's, or a third's), then [`Self::history_at`]
    /// that tolerance, so that a history and its row never come from two different
    /// integrations (the point model passes the tolerance its row kept to [`Self::history_at`]
    /// instead, when it has it).
    pub fn history(
        &mut self,
        drive: &Drive,
        duration: f64,
        rtol: f64,
        dt: f64,
        emit: impl FnMut(f64, &Signals),
    ) -> Result<(), OdeError> {
        let tolerance = self.run(drive, duration, rtol).tolerance;
        self.history_at(drive, duration, if tolerance.is_nan() { rtol * FINE } else { tolerance }, dt, emit)
    }

    /// Integrates `drive` at local tolerance `tol` and hands `emit` the car's signals every
    /// `dt` from 0 to `duration`, from the dense output, a_w from the Wk filter's pieces.
    pub fn history_at(
        &mut self,
        drive: &Drive,
        duration: f64,
        tol: f64,
        dt: f64,
        mut emit: impl FnMut(f64, &Signals),
    ) -> Result<(), OdeError> {
        let n = drive.states();
        if !drive.initial(&mut self.y0[..n]) {
            return Err(OdeError::NotFinite { t: 0.0 });
        }
        self.floors(drive);
        let settings = settings(tol, duration);
        let mut k = 0u64;
        let mut y = [0.0; MAX_STATES];
        let weighted = &mut self.weighted;
        weighted.reset();
        self.ode.integrate(
            drive,
            0.0,
            &self.y0[..n],
            duration,
            &self.floor[..n],
            &settings,
            |t| drive.next_break(t),
            |step| {
                let (t0, t1) = (step.t0(), step.t1());
                // the signals at the history's times in each piece of a_w, a_w from the piece
                weighted.step(drive, step, |piece| {
                    let end = (t0 + piece.to * (t1 - t0)).min(duration);
                    while (k as f64) * dt <= end * (1.0 + 1e-15) {
                        let t = k as f64 * dt;
                        let theta = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                        step.at(theta, &mut y[..n]);
                        let mut s = Signals::default();
                        drive.signals(t, &y[..n], &mut s);
                        s.seat_acc_wk = piece.at(theta.clamp(piece.from, piece.to));
                        emit(t, &s);
                        k += 1;
                    }
                });
                ControlFlow::Continue(())
            },
        )?;
        Ok(())
    }

    /// The states' absolute scales, below which their error is measured against the scale
    /// rather than their own running maximum: a thousandth of the road's largest height h
    /// for the displacements (per metre for the angles), h·10/s for the rates.
    fn floors(&mut self, drive: &Drive) {
        let n = drive.car.dof();
        let h = 1e-3 * drive.profile.max_abs().max(1e-3);
        let f = &mut self.floor[..drive.states()];
        f[..n].fill(h);
        f[n..2 * n].fill(10.0 * h);
    }

    fn once(&mut self, drive: &Drive, duration: f64, tol: f64) -> Result<Summary, OdeError> {
        let n = drive.states();
        let mut settings = settings(tol, duration);
        self.stats.reset();
        let settle = drive.settle;
        let mut y = self.y0;
        // before settle only the Wk filter follows the steps; after it the statistics do too,
        // from a fresh start of the integrator at the state reached, so that a step ends there
        for (from, to) in [(0.0, settle), (settle, duration)] {
            if to <= from {
                continue;
            }
            let stats = &mut self.stats;
            self.ode.integrate(
                drive,
                from,
                &y[..n],
                to,
                &self.floor[..n],
                &settings,
                |t| drive.next_break(t),
                |step| {
                    stats.observe(drive, step);
                    ControlFlow::Continue(())
                },
            )?;
            y[..n].copy_from_slice(self.ode.y());
            // the statistics' start is no kink of the car's motion: its step size carries on
            settings.h_start = self.ode.step_size();
        }
        Ok(self.stats.finish(drive, duration))
    }
}

/// The integrator's settings at local tolerance `tol` for `duration` seconds: steps of at
/// most 4 ms, so that a quiet stretch is still sampled (the Lobatto nodes of a step lie at
/// most 1.3 ms apart).
fn settings(tol: f64, duration: f64) -> Settings {
    Settings { rtol: tol, h_max: 4e-3, h_min: 1e-12 * duration.max(1.0), max_steps: 50_000_000, h_start: 0.0 }
}

/// Whether the two runs agree within every column's tolerance, and the largest relative
/// difference of the RMS and VDV columns. Each column is compared relative to itself; one
/// near zero (below a millionth of its family's scale: the seat's accelerations, the tyre
/// loads, the travels) against that floor instead, so that a symmetric car's 10⁻¹⁷ of roll is
/// not uncertified by its rounding. The times are compared absolutely.
fn certify(fine: &Summary, coarse: &Summary, nw: usize, n0: f64, rtol: f64) -> (Status, f64) {
    let wheels = &fine.wheels[..nw];
    // the RMS columns near zero against a millionth of their family's scale, the extremes
    // against the family's scale itself (a least tyre load near lift-off against the static
    // load: 10⁻³ of it is the contract's 10⁻³ for a load)
    let floor = |scale: f64| 1e-6 * scale.max(1e-300);
    let acc_scale = fine.rms_acc.max(fine.max_acc).max(1e-300);
    let load_scale = n0.max(1e-300);
    let travel_scale = wheels.iter().fold(1e-300f64, |m, w| m.max(w.max_travel.abs()).max(w.min_travel.abs()));
    let force = wheels.iter().fold(1e-300f64, |m, w| m.max(w.max_damper_force));
    let (acc, load, travel) = (floor(acc_scale), floor(load_scale), floor(travel_scale));
    let mut error = 0.0f64;
    let mut worst: Option<&'static str> = None;
    let mut check = |name: &'static str, f: f64, c: f64, tol: f64, floor: f64, rms: bool| {
        if f.is_nan() && c.is_nan() {
            return;
        }
        let d = (f - c).abs() / f.abs().max(floor);
        if rms {
            error = error.max(d);
        }
        if (d.is_nan() || d > tol) && worst.is_none() {
            worst = Some(name);
        }
    };
    let (f, c) = (fine, coarse);
    check("rms_acc", f.rms_acc, c.rms_acc, rtol, acc, true);
    check("rms_acc_wk", f.rms_acc_wk, c.rms_acc_wk, rtol, acc, true);
    check("vdv_wk", f.vdv_wk, c.vdv_wk, rtol, acc, true);
    check("rms_pitch_acc", f.rms_pitch_acc, c.rms_pitch_acc, rtol, acc, true);
    check("rms_roll_acc", f.rms_roll_acc, c.rms_roll_acc, rtol, acc, true);
    check("mtvv_wk", f.mtvv_wk, c.mtvv_wk, EXTREME_RTOL, acc_scale, false);
    check("max_acc", f.max_acc, c.max_acc, EXTREME_RTOL, acc_scale, false);
    check("crest_wk", f.crest_wk, c.crest_wk, EXTREME_RTOL, 1e-300, false);
    let mut times = Vec::new();
    for (fw, cw) in f.wheels.iter().zip(&c.wheels).take(nw) {
        check("rms_tyre_load", fw.rms_tyre_load, cw.rms_tyre_load, rtol, load, true);
        check("rms_travel", fw.rms_travel, cw.rms_travel, rtol, travel, true);
        check("min_tyre_load", fw.min_tyre_load, cw.min_tyre_load, EXTREME_RTOL, load_scale, false);
        check("max_travel", fw.max_travel, cw.max_travel, EXTREME_RTOL, travel_scale, false);
        check("min_travel", fw.min_travel, cw.min_travel, EXTREME_RTOL, travel_scale, false);
        check("max_damper_force", fw.max_damper_force, cw.max_damper_force, EXTREME_RTOL, force, false);
        times.extend([
            ("lift_off_time", fw.lift_off_time, cw.lift_off_time),
            ("bump_stop_time", fw.stop_time, cw.stop_time),
        ]);
    }
    if let Some((name, ..)) = times.iter().find(|(_, a, b)| (a - b).abs().is_nan() || (a - b).abs() > TIME_ATOL)
        && worst.is_none()
    {
        worst = Some(name);
    }
    let status = match worst {
        None => Ok(()),
        Some(name) => Err(Cow::Owned(format!(
            "uncertified: two integrations a decade of tolerance apart disagree on {name}; tighten [time] rtol"
        ))),
    };
    (status, error)
}
