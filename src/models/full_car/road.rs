//! The full car on a two-track road. Wheel j sees its track delayed by τ_j (0 at the front,
//! l/u at the rear); the input cross-spectral matrix is S_jk = S_h γ_jk e^{−iΩ(τ_j − τ_k)}
//! with γ = 1 on one track and the road's coherence γ(n) (n = f/u, tracks t1 apart) across,
//! and a response with gains h_j has the PSD h S hᴴ.
//!
//! The transform h_l = s + a, h_r = s − a diagonalises that 4×4 matrix for a real γ: the
//! common part s = (h_l + h_r)/2 of the tracks has the PSD S_h(1 + γ)/2, the half-difference
//! a = (h_l − h_r)/2 the PSD S_h(1 − γ)/2, and the two are uncorrelated; each is one profile
//! under both axles, the rear l/u later. So a response's PSD is
//! (|H_s|²(1 + γ)/2 + |H_a|²(1 − γ)/2) S_h with H_s from the symmetric motion and H_a from
//! the roll motion (`response.rs`); on identical tracks roll is exactly zero. The left
//! and right wheels of an axle have the same squared gains (±H_a). As for the half car the
//! delay makes the responses irrational: the certified service integrates them adaptively
//! around the seven damped modes. `dense_tests.rs` checks all this against the literal
//! h S hᴴ of a dense 7-DOF model.

use super::modal::{FullCarModal, ROLL_PER_INPUT};
use super::response::{RollGains, TrackGains};
use super::{FullCar, FullCarFrf};
use crate::models::half_car::MODAL_TOLERANCE;
use crate::models::half_car::{Outputs, PER_INPUT};
use crate::models::{ModelError, Solved};
use crate::numeric::eig::EigenWorkspace;
use crate::road::certified::{Poles, Request, RoadWorkspace, Spectrum};
use crate::road::coherence::{Coherence, CoherenceKernel};
use crate::road::{RoadPoint, RoadSetup};
use nalgebra::Complex;
use std::f64::consts::TAU;

/// Responses integrated together.
const N: usize = 12;

/// RMS values of the full car's responses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FullCarRms {
    /// Vertical acceleration at the seat [m/s²].
    pub seat_acc: f64,
    /// Wk-weighted seat acceleration [m/s²].
    pub seat_acc_wk: f64,
    /// Pitch acceleration [rad/s²].
    pub pitch_acc: f64,
    /// Roll acceleration [rad/s²].
    pub roll_acc: f64,
    /// Dynamic tyre load of each wheel (fl, fr, rl, rr) \[N\].
    pub tyre_load: [f64; 4],
    /// Suspension travel of each wheel \[m\].
    pub travel: [f64; 4],
    /// Estimated relative error of the least accurate of them.
    pub error: f64,
}

/// The full car as a [`Spectrum`] of [seat acceleration, the same Wk-weighted, pitch and
/// roll acceleration, tyre load fl, fr, rl, rr, travel fl, fr, rl, rr].
struct FullCarSpectrum<'a> {
    frf: FullCarFrf,
    /// The rear inputs' delay l/u \[s\].
    tau: f64,
    /// Speed [m/s], for the spatial frequency n = f/u of the coherence.
    u: f64,
    /// Distance between the tracks, the front track t1 \[m\].
    track: f64,
    /// The tracks' coherence on this road (the isotropic model's order from its waviness).
    coherence: CoherenceKernel<'a>,
    poles: [Complex<f64>; 14],
    /// The gains as sums over each plane's modes, where they agree with the direct solves.
    modal: Option<FullCarModal>,
}

impl Spectrum<N> for FullCarSpectrum<'_> {
    fn poles(&self, out: &mut Poles) -> Result<(), ModelError> {
        out.reset(1.0);
        for p in self.poles {
            out.push(p, 0.0);
        }
        Ok(())
    }

    fn rational(&self) -> bool {
        false
    }

    fn velocity_products(&self, _s: Complex<f64>) -> Option<[Complex<f64>; N]> {
        None
    }

    fn delay(&self) -> f64 {
        self.tau
    }

    fn squared_gains(&self, omega: f64) -> [f64; N] {
        let gamma = self.coherence.gamma(omega / (TAU * self.u), self.track);
        let (ws, wa) = (0.5 * (1.0 + gamma), 0.5 * (1.0 - gamma));
        let g = match &self.modal {
            Some(sums) => modal_gains(sums, omega, self.tau),
            None => self.frf.delayed(omega, self.tau),
        };
        let both = |s: Complex<f64>, a: Complex<f64>| s.norm_sqr() * ws + a.norm_sqr() * wa;
        let x2 = omega.powi(4);
        let (seat_s, seat_a) = g.seat(self.frf.y_seat);
        let seat = both(seat_s, seat_a) * x2;
        // a left wheel responds with s + a, a right one with s − a; the half car's tyre load
        // is both wheels'
        let tyre = |i: usize, side: f64| both(0.5 * g.s.tyre_load[i], g.a.tyre_load[i] * side);
        let travel = |i: usize, side: f64| both(g.s.travel[i], g.a.travel[i] * side);
        [
            seat,
            seat,
            g.s.theta.norm_sqr() * ws * x2,
            g.a.phi.norm_sqr() * wa * x2,
            tyre(0, 1.0),
            tyre(0, -1.0),
            tyre(1, 1.0),
            tyre(1, -1.0),
            travel(0, 1.0),
            travel(0, -1.0),
            travel(1, 1.0),
            travel(1, -1.0),
        ]
    }
}

/// The planes' gains from their modal sums, the rear inputs τ behind the front (as
/// [`FullCarFrf::delayed`]; z_s, which no response here uses, left zero).
fn modal_gains(sums: &FullCarModal, omega: f64, tau: f64) -> TrackGains {
    let (s, a) = (sums.symmetric.eval(omega), sums.roll.eval(omega));
    let shift = Complex::from_polar(1.0, -omega * tau);
    let hs = |o: usize| s[o] + s[PER_INPUT + o] * shift;
    let ha = |o: usize| a[o] + a[ROLL_PER_INPUT + o] * shift;
    TrackGains {
        s: Outputs {
            z_s: Complex::new(0.0, 0.0),
            theta: hs(1),
            z_seat: hs(0),
            tyre_load: [hs(2), hs(3)],
            travel: [hs(4), hs(5)],
        },
        a: RollGains { phi: ha(0), tyre_load: [ha(1), ha(2)], travel: [ha(3), ha(4)] },
    }
}

impl RoadSetup {
    /// RMS responses of a full car on the two-track road of one point with the tracks'
    /// `coherence`, each certified to the study's `rtol` by adaptive quadrature around its
    /// modes: those in `eig` when `modes` is [`Solved::Yes`] ([`FullCar::damped_modes`]),
    /// else decomposed here.
    pub fn full_car(
        &self,
        car: &FullCar,
        road: RoadPoint,
        coherence: Coherence,
        modes: Solved,
        eig: &mut EigenWorkspace,
        ws: &mut RoadWorkspace,
    ) -> Result<FullCarRms, ModelError> {
        self.full_car_with(car, road, coherence, modes, eig, ws, true)
    }

    /// [`Self::full_car`], with the modal sums allowed (`modal`) or the direct solves at
    /// every node (the reference of the tests).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn full_car_with(
        &self,
        car: &FullCar,
        road: RoadPoint,
        coherence: Coherence,
        modes: Solved,
        eig: &mut EigenWorkspace,
        ws: &mut RoadWorkspace,
        modal: bool,
    ) -> Result<FullCarRms, ModelError> {
        if coherence == Coherence::Isotropic && (road.w <= 0.0 || road.w.is_nan()) {
            return Err(ModelError::Undefined("the isotropic coherence needs w > 0"));
        }
        if modes == Solved::No {
            car.damped_modes(eig)?;
        }
        let mut poles = [Complex::new(0.0, 0.0); 14];
        for (i, p) in poles.iter_mut().enumerate() {
            *p = eig.value(i);
            // an undamped mode (c = 0) sits on the imaginary axis
            if -p.re <= 1e-12 * p.norm() {
                p.re = 0.0;
            }
        }
        let frf = car.frf();
        let modal = if modal { frf.modal(eig, MODAL_TOLERANCE * self.rtol()) } else { None };
        let deviation = modal.map_or(0.0, |m| m.deviation);
        let spectrum = FullCarSpectrum {
            frf,
            modal,
            tau: car.l() / road.u,
            u: road.u,
            track: car.t1,
            coherence: coherence.kernel_with(road.w, &self.isotropic),
            poles,
        };
        let mut weighted = [false; N];
        weighted[1] = true;
        let mut v = self.variances(&spectrum, road, Request { wanted: [true; N], weighted }, ws)?;
        // |H|² off by at most 2δ relative where the gains are off by δ (none on the direct
        // solve, whose infinite variances keep their errors)
        if deviation > 0.0 {
            for (e, value) in v.error.iter_mut().zip(v.value) {
                *e += 2.0 * deviation * value.abs();
            }
        }
        let r = v.rms();
        Ok(FullCarRms {
            seat_acc: r[0],
            seat_acc_wk: r[1],
            pitch_acc: r[2],
            roll_acc: r[3],
            tyre_load: [r[4], r[5], r[6], r[7]],
            travel: [r[8], r[9], r[10], r[11]],
            error: v.rms_error(),
        })
    }
}
