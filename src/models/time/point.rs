//! The time-domain cars' part of their adapters to the engine (the skeleton is
//! [`crate::models::adapter::Adapter`], shared with the frequency-domain cars): the inputs
//! resolved by the car's own frequency-domain rules (the nonlinear elements first replaced
//! by their linear car), a damper curve's linear damping completed from the study's curves,
//! the car built, its road made (synthesised per point when the profile is), simulated and
//! certified ([`super::simulate`]), the statistics written under their columns, and the
//! history of a chosen point as the second table.

use super::car::{Car, Corner, DamperLaw, Drive, MAX_WHEELS, Signals, Stops};

use super::cars;
use super::config::{ProfileSource, TimeConfig};
use super::resolve::check_nonlinear;
use super::simulate::Simulation;
use super::spec::{Layout, SEAT_COLUMNS, WHEEL_COLUMNS, axle_slots};
use super::stats::Summary;
use crate::models::Values;
use crate::models::adapter::{self, Adapter, Setup};
use crate::models::{G, ModelConfig, ModelError, ModelSpec, full_car, half_car, quarter_car};
use crate::numeric::eig::{DampedMode, EigenWorkspace, damped_modes};
use crate::road::coherence::Coherence;
use crate::road::inputs::RoadInputs;
use crate::road::iso2631::comfort_label;
use crate::road::profile::Profile;
use crate::table::{FrfRows, MAX_OUTPUTS, Outputs, Status, given};
use nalgebra::Complex;
use std::borrow::Cow;
use std::marker::PhantomData;
use std::sync::Arc;

/// Which car.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    /// The quarter car (one wheel, bounce).
    Quarter,
    /// The half car (two axles, bounce and pitch).
    Half,
    /// The full car (four wheels, bounce, pitch and roll).
    Full,
}

impl Body {
    /// The frequency-domain model whose inputs and resolution the car shares.
    pub fn base(self) -> &'static ModelSpec {
        match self {
            Body::Quarter => &quarter_car::SPEC,
            Body::Half => &half_car::SPEC,
            Body::Full => &full_car::SPEC,
        }
    }

    /// Where its output table holds each block.
    pub(crate) fn layout(self) -> Layout {
        match self {
            Body::Quarter => Layout { angular: 0, wheels: 1, modes: 2 },
            Body::Half => Layout { angular: 1, wheels: 2, modes: 4 },
            Body::Full => Layout { angular: 2, wheels: 4, modes: 7 },
        }
    }

    /// Axles with their own nonlinear elements.
    pub(super) fn axles(self) -> usize {
        if self == Body::Quarter { 1 } else { 2 }
    }

    /// The damping inputs per axle, and the ratio that also gives them.
    pub(super) fn damping(self) -> ([usize; 2], usize, &'static [&'static str]) {
        match self {
            Body::Quarter => {
                use quarter_car::spec::In;
                ([In::c.index(), In::c.index()], In::c_copt.index(), &["c", "c_copt"])
            }
            Body::Half => {
                use half_car::spec::In;
                ([In::c1.index(), In::c2.index()], In::beta.index(), &["c1", "c2", "beta"])
            }
            Body::Full => {
                use full_car::spec::In;
                ([In::c1.index(), In::c2.index()], In::beta.index(), &["c1", "c2", "beta"])
            }
        }
    }

    pub(super) fn road(self) -> RoadInputs {
        match self {
            Body::Quarter => quarter_car::spec::ROAD,
            Body::Half => half_car::spec::ROAD,
            Body::Full => full_car::spec::ROAD,
        }
    }

    /// The `coherence` input, which only the full car has.
    pub(super) fn coherence(self) -> Option<usize> {
        (self == Body::Full).then_some(full_car::spec::In::coherence.index())
    }

    /// Position of the nonlinear element `k` (in the order of [`super::spec::Nl`]) of `axle`.
    pub(super) fn nl(self, axle: usize, k: usize) -> usize {
        self.base().inputs.len() + axle_slots(axle)[k]
    }
}

/// The stops of an axle from its resolved inputs.
fn stops(body: Body, v: &Values, axle: usize) -> Stops {
    let at = |k: usize| v[body.nl(axle, k)];
    let (bg, kb, rg, kr) = (at(4), at(5), at(6), at(7));
    Stops {
        bump_gap: given(bg).unwrap_or(f64::INFINITY),
        k_bump: given(kb).unwrap_or(0.0),
        rebound_gap: given(rg).unwrap_or(f64::INFINITY),
        k_rebound: given(kr).unwrap_or(0.0),
    }
}

/// The damper of an axle from its resolved inputs.
fn damper(body: Body, v: &Values, axle: usize) -> DamperLaw {
    let at = |k: usize| v[body.nl(axle, k)];
    if let (Some(bump), Some(rebound)) = (given(at(0)), given(at(1))) {
        DamperLaw::Bilinear { bump, rebound }
    } else if let Some(curve) = given(at(2)) {
        DamperLaw::Curve { curve: curve as usize, scale: at(3) }
    } else {
        DamperLaw::Linear(v[body.damping().0[axle]])
    }
}

/// A corner of a frequency-domain axle.
fn corner(a: half_car::Axle, x: f64, y: f64, track: usize, n0: f64, damper: DamperLaw, stops: Stops) -> Corner {
    Corner { x, y, track, m_n: a.m_n, k: a.k, b: a.b, p: a.p, damper, stops, n0 }
}

/// Builds the time-domain car of a resolved point.
pub(crate) fn build<'a>(body: Body, v: &Values, config: &'a TimeConfig) -> Result<Car<'a>, ModelError> {
    check_nonlinear(body, v)?;
    let laws = [damper(body, v, 0), damper(body, v, body.axles() - 1)];
    let st = [stops(body, v, 0), stops(body, v, body.axles() - 1)];
    let blank = corner(half_car::Axle { m_n: 1.0, k: 0.0, c: 0.0, b: 0.0, p: 0.0 }, 0.0, 0.0, 0, 0.0, laws[0], st[0]);
    let mut car = Car {
        nb: 1,
        body: [0.0; 3],
        corners: [blank; MAX_WHEELS],
        nw: 1,
        bars: [(0, 0, 0.0); 2],
        seat: [1.0, 0.0, 0.0],
        a1: 0.0,
        lift_off: config.lift_off,
        curves: &config.curves,
    };
    match body {
        Body::Quarter => {
            use quarter_car::spec::In;
            let q = quarter_car::QuarterCar::new(v[In::m_s], v[In::m_n], v[In::k], v[In::c], v[In::b], v[In::p])?;
            let a = half_car::Axle { m_n: q.m_n, k: q.k, c: q.c, b: q.b, p: q.p };
            car.body[0] = q.m_s;
            car.corners[0] = corner(a, 0.0, 0.0, 0, (q.m_s + q.m_n) * G, laws[0], st[0]);
        }
        Body::Half => {
            use half_car::spec::In;
            let axle = |m_n, k, c, b, p| half_car::Axle { m_n: v[m_n], k: v[k], c: v[c], b: v[b], p: v[p] };
            let front = axle(In::m_n1, In::k1, In::c1, In::b1, In::p1);
            let rear = axle(In::m_n2, In::k2, In::c2, In::b2, In::p2);
            let h = half_car::HalfCar::new(v[In::m_s], v[In::J_y], v[In::a1], v[In::a2], front, rear, v[In::x_seat])?;
            let l = h.a1 + h.a2;
            let n0 = [(h.m_s * h.a2 / l + h.m_n1) * G, (h.m_s * h.a1 / l + h.m_n2) * G];
            (car.nb, car.nw, car.body, car.seat, car.a1) = (2, 2, [h.m_s, h.j_y, 0.0], [1.0, -h.x_seat, 0.0], h.a1);
            car.corners[0] = corner(front, h.a1, 0.0, 0, n0[0], laws[0], st[0]);
            car.corners[1] = corner(rear, -h.a2, 0.0, 0, n0[1], laws[1], st[1]);
        }
        Body::Full => {
            let f = full_car::FullCar::from_values(v)?;
            (car.nb, car.nw, car.body) = (3, 4, [f.m_s, f.j_y, f.j_x]);
            (car.seat, car.a1) = ([1.0, -f.x_seat, f.y_seat], f.a1);
            for j in 0..4 {
                let (a, x, y) = f.wheel(j);
                let axle = j / 2;
                car.corners[j] = corner(a, x, y, j % 2, f.static_load(axle), laws[axle], st[axle]);
            }
            car.bars = [(0, 1, f.k_arb[0]), (2, 3, f.k_arb[1])];
        }
    }
    Ok(car)
}

/// A car's body as a type, which its adapter ([`Time`]) is generic in: the body and the
/// specification whose rules resolve its points.
pub trait TimeBody: Send + Sync + 'static {
    /// The body.
    const BODY: Body;
    /// The time-domain model's specification.
    const SPEC: &'static ModelSpec;
}

/// The quarter car's body ([`TimeBody`]).
pub struct QuarterBody;
/// The half car's body ([`TimeBody`]).
pub struct HalfBody;
/// The full car's body ([`TimeBody`]).
pub struct FullBody;

impl TimeBody for QuarterBody {
    const BODY: Body = Body::Quarter;
    const SPEC: &'static ModelSpec = &cars::QUARTER;
}

impl TimeBody for HalfBody {
    const BODY: Body = Body::Half;
    const SPEC: &'static ModelSpec = &cars::HALF;
}

impl TimeBody for FullBody {
    const BODY: Body = Body::Full;
    const SPEC: &'static ModelSpec = &cars::FULL;
}

/// A time-domain car of one study: the adapter's skeleton ([`Adapter`]) over [`Time`].
pub type TimePoints<B> = Adapter<Time<B>>;

/// What a time-domain car's adapter does of its own.
pub struct Time<B> {
    body: Body,
    config: Arc<TimeConfig>,
    of: PhantomData<B>,
}

/// Per-thread storage: the integrator's, and a synthesised profile with what it was made for.
pub struct Workspace {
    sim: Simulation,
    synth: Option<(Profile, [u64; 5])>,
    eig: EigenWorkspace,
    /// The resolved inputs of the last row simulated and the tolerance of the run it was
    /// written from: the history of that point, asked for next, is integrated at it without
    /// certifying the point again.
    row: Option<(Values, f64)>,
}

impl<B> Time<B> {
    /// The profile of a resolved point: the study's, or one synthesised from the point's PSD
    /// (kept while the next point has the same road).
    fn profile<'w>(&'w self, v: &Values, cache: &'w mut Option<(Profile, [u64; 5])>) -> &'w Profile {
        match &self.config.profile {
            ProfileSource::Given { profile, .. } => profile,
            ProfileSource::Synth { synth, events, .. } => {
                let road = self.body.road();
                let coherence = self.body.coherence().map_or(0.0, |i| v[i]);
                let t1 = if self.body == Body::Full { v[full_car::spec::In::t1] } else { 0.0 };
                // the isotropic coherence depends on the track width too
                let key = [v[road.b], v[road.w], v[road.u], coherence, t1].map(f64::to_bits);
                // the full car always on two tracks, so that an event on one side stays there
                let tracks = if self.body == Body::Full { 2 } else { 1 };
                if cache.as_ref().is_none_or(|(_, k)| *k != key) {
                    let mut profile = cache.take().map(|(p, _)| p).unwrap_or_else(|| (**events).clone());
                    let (b, w, u) = (v[road.b], v[road.w], v[road.u]);
                    let model = Coherence::from_index(coherence).unwrap_or(Coherence::Identical);
                    let gamma = move |s: f64| model.gamma(s, t1, w);
                    profile.synthesize(synth, tracks, b, w, self.config.band, u, &gamma);
                    *cache = Some((profile, key));
                }
                &cache.as_ref().expect("synthesised above").0
            }
        }
    }

    /// The linear-car damping of the axles whose damper is a curve (the resolution, which
    /// does not know the curves, leaves it NaN), and the ratio that reports it.
    fn curve_damping(&self, v: &mut Values) {
        let (c_slots, ratio, _) = self.body.damping();
        let mut any = false;
        for axle in 0..self.body.axles() {
            if let DamperLaw::Curve { curve, scale } = damper(self.body, v, axle) {
                v[c_slots[axle]] = scale * self.config.curves[curve].equivalent_c();
                any = true;
            }
        }
        if !any {
            return;
        }
        v[ratio] = match self.body {
            Body::Quarter => {
                use quarter_car::spec::In;
                v[In::c] / quarter_car::c_opt(v[In::m_s], v[In::k], v[In::p])
            }
            Body::Half => {
                use half_car::spec::In;
                crate::models::two_axle::beta_of(v[In::c1], v[In::c2], v[In::k1], v[In::k2])
            }
            Body::Full => {
                use full_car::spec::In;
                crate::models::two_axle::beta_of(v[In::c1], v[In::c2], v[In::k1], v[In::k2])
            }
        };
    }

    /// Writes the statistics under their columns.
    fn write(&self, s: &Summary, car: &Car, out: &mut [f64; MAX_OUTPUTS]) {
        let layout = self.body.layout();
        let seat = [s.rms_acc, s.rms_acc_wk, s.vdv_wk, s.mtvv_wk, s.crest_wk, s.max_acc, 0.0];
        out[..SEAT_COLUMNS].copy_from_slice(&seat);
        out[SEAT_COLUMNS - 1] = comfort_label(s.rms_acc_wk) as f64;
        let angular = [s.rms_pitch_acc, s.rms_roll_acc];
        out[SEAT_COLUMNS..SEAT_COLUMNS + layout.angular].copy_from_slice(&angular[..layout.angular]);
        for (w, ws) in s.wheels.iter().enumerate().take(layout.wheels) {
            let n0 = car.corners[w].n0;
            let values = [
                ws.rms_tyre_load,
                ws.min_tyre_load,
                ws.rms_tyre_load / n0,
                ws.lift_off_time,
                ws.rms_travel,
                ws.max_travel,
                ws.min_travel,
                ws.stop_time,
                ws.max_damper_force,
            ];
            out[layout.wheel(w)..layout.wheel(w) + WHEEL_COLUMNS].copy_from_slice(&values);
        }
    }

    /// The linear car's damped modes (each damper at its linear equivalent).
    fn modes(&self, car: &Car, ws: &mut Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        let layout = self.body.layout();
        let n = car.dof();
        let Some(minv) = car.mass_matrix().try_inverse() else {
            return Err(Cow::Borrowed("numerical: singular mass matrix"));
        };
        let mut k = car.spring_matrix();
        for i in 0..car.nw {
            k[(car.nb + i, car.nb + i)] += car.corners[i].p;
        }
        let (minv_k, minv_c) = (minv * k, minv * car.damping_matrix());
        ws.eig.set_state_space(|i, j| minv_k[(i, j)], |i, j| minv_c[(i, j)]);
        if ws.eig.solve().is_err() {
            return Err(Cow::Borrowed("numerical: eigensolver did not converge"));
        }
        let blank = DampedMode { mu: Complex::new(0.0, 0.0), omega: 0.0, zeta: 0.0, omega_d: 0.0, index: 0 };
        let mut modes = [blank; 7];
        if damped_modes(&ws.eig, &mut modes[..n]) != n {
            return Err(Cow::Borrowed("numerical: unexpected spectrum: an odd number of real roots"));
        }
        for (j, m) in modes.iter().take(n).enumerate() {
            out[layout.modes() + j] = m.f_d();
            out[layout.modes() + layout.modes + j] = m.zeta;
        }
        Ok(())
    }
}

impl<B: TimeBody> adapter::Car for Time<B> {
    const SPEC: &'static ModelSpec = B::SPEC;
    const VARIANCES: bool = false;
    type Built<'a> = Car<'a>;
    type Workspace = Workspace;
    /// A time-domain car has no frequency-response table: its second table is a history.
    type Gains = [Complex<f64>; 0];

    fn new(config: &ModelConfig) -> Self {
        let time = config.time.clone().expect("a time-domain study has [time]");
        Self { body: B::BODY, config: time, of: PhantomData }
    }

    fn complete(&self, v: &mut Values) {
        self.curve_damping(v);
    }

    fn build(&self, v: &Values) -> Result<Car<'_>, ModelError> {
        build(self.body, v, &self.config)
    }

    fn workspace(&self) -> Workspace {
        let dof = self.body.layout().wheels + self.body.layout().angular + 1;
        Workspace { sim: Simulation::new(), synth: None, eig: EigenWorkspace::new(2 * dof), row: None }
    }

    fn outputs(&self, setup: &Setup, car: &Car<'_>, v: &Values, ws: &mut Workspace, out: &mut Outputs) -> Status {
        let layout = self.body.layout();
        let mut status: Status = Ok(());
        if setup.want.any_in(layout.modes()..layout.error()) {
            status = self.modes(car, ws, out);
        }
        if setup.want.any_in(0..layout.modes()) || setup.want.any_in(layout.error()..layout.len()) {
            let road = self.body.road();
            let u = v[road.u];
            if !(u.is_finite() && u > 0.0) {
                return Err(Cow::Borrowed("invalid u: must be finite and > 0"));
            }
            let (settle, duration, rtol) = (self.config.settle, self.config.duration, self.config.rtol);
            let profile = self.profile(v, &mut ws.synth);
            let outcome = Drive::new(car, profile, u, profile.x0(), settle).map(|d| ws.sim.run(&d, duration, rtol));
            let Some(outcome) = outcome else { return Err(Cow::Borrowed("numerical: singular mass matrix")) };
            ws.row = Some((*v, outcome.tolerance));
            self.write(&outcome.summary, car, out);
            out[layout.error()] = outcome.error;
            if status.is_ok() {
                status = outcome.status;
            }
        }
        status
    }

    fn response<'a>(&'a self, _car: &'a Self::Built<'_>, _v: &Values) -> impl Fn(f64) -> Self::Gains + 'a {
        |_| []
    }

    /// The history of a chosen point: the car's signals every `[output] history` dt.
    fn rows(&self, _setup: &Setup, point: u64, v: &Values, ws: &mut Workspace, rows: &mut FrfRows) {
        if self.config.history.binary_search(&point).is_err() {
            return;
        }
        let Ok(car) = build(self.body, v, &self.config) else { return };
        let u = v[self.body.road().u];
        let (nb, nw) = (car.nb, car.nw);
        let profile = self.profile(v, &mut ws.synth);
        let Some(drive) = Drive::new(&car, profile, u, profile.x0(), self.config.settle) else { return };
        let mut emit = |t: f64, s: &Signals| {
            rows.points.push(point);
            rows.f.push(t);
            let values = s.road[..nw]
                .iter()
                .chain([&s.seat_acc, &s.seat_acc_wk])
                .chain(&s.qdd[1..nb])
                .chain(&s.travel[..nw])
                .chain(&s.tyre_load[..nw])
                .chain(&s.damper[..nw]);
            for (column, &x) in rows.columns.iter_mut().zip(values) {
                column.push(x);
            }
        };
        // the tolerance of this point's row when it was the last simulated (bit for bit the same
        // inputs), else found by certifying it again; a point whose simulation fails has its
        // status in the results, and its history stops
        let (duration, rtol, dt) = (self.config.duration, self.config.rtol, self.config.history_dt);
        let same = |w: &Values| w.iter().zip(v).all(|(a, b)| a.to_bits() == b.to_bits());
        let _ = match ws.row {
            Some((w, tol)) if same(&w) && tol.is_finite() => ws.sim.history_at(&drive, duration, tol, dt, &mut emit),
            _ => ws.sim.history(&drive, duration, rtol, dt, &mut emit),
        };
    }
}

#[cfg(test)]
mod tests {
    use crate::models::{MAX_OUTPUTS, PointModel};
    use crate::table::FrfRows;
    use std::path::Path;

    /// The history of a point evaluated just before comes from the tolerance its row kept
    /// (no second certification), and is the history of a workspace that never evaluated
    /// it (which certifies the point to learn that tolerance): the same samples to the bit.
    #[test]
    fn a_history_after_its_row_is_the_history_certified_afresh() {
        let text = r#"name = "h"
model = "quarter_car"
[fixed]
m_s = 320.0
m_n = 42.0
k = 24000.0
p = 210000.0
c_bump = 900.0
c_rebound = 2600.0
[road]
u = 10.0
events = [ { bump = { height = 0.05, length = 1.0, at = 5.0 } } ]
[time]
duration = 2.0
[output]
history = { points = [0], dt = 0.01 }
"#;
        let study = crate::study::from_text(Path::new("h.toml"), text).expect("a valid study");
        let model = super::TimePoints::<super::QuarterBody>::new(&study.model_config());
        let columns = study.table().frf.map_or(0, |f| f.len());
        // the resolved inputs, as the engine hands them to the history after the row
        let (mut v, mut out) = (study.first_point(), [f64::NAN; MAX_OUTPUTS]);
        let mut evaluated = model.workspace();
        model.evaluate(&mut v, &mut evaluated, &mut out).expect("certified");
        assert!(evaluated.row.is_some_and(|(_, tol)| tol.is_finite()), "the row's tolerance is kept");
        let history = |ws: &mut super::Workspace| {
            let mut rows = FrfRows { columns: vec![Vec::new(); columns], ..FrfRows::default() };
            model.frf(0, &v, ws, &mut rows);
            rows
        };
        let (kept, afresh) = (history(&mut evaluated), history(&mut model.workspace()));
        assert_eq!(kept.f.len(), 201);
        assert!(kept == afresh, "the kept tolerance's history is not the certified one's");
    }
}
