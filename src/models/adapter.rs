//! The adapter to the engine that every car shares, in the frequency domain and in time: a
//! [`PointModel`] that resolves a point by the model's rules (and what they leave to the
//! adapter), builds its car, writes the outputs the study asked for, and appends the rows of
//! its second table (by default its frequency-response rows; a time-domain car's history).
//! A model's `point.rs` says only what differs ([`Car`]): its car, its workspace, its outputs
//! and its gains, or its own second table.

use crate::models::{FrfGrid, ModelConfig, ModelError, ModelSpec, PointModel, Solved};

use crate::models::Values;
use crate::numeric::eig::DampedMode;
use crate::road::RoadSetup;
use crate::table::{FrfRows, MAX_OUTPUTS, Mode, Outputs, Slot, Status, Wanted};
use nalgebra::Complex;
use std::borrow::Cow;
use std::f64::consts::TAU;

/// What a study asks of every car's adapter: the outputs, the road's variances and the
/// frequency-response grid.
pub struct Setup {
    /// The requested outputs.
    pub want: Wanted,
    /// The road's variance service, with a `[road]`.
    pub road: Option<RoadSetup>,
    /// The frequency-response grid, when asked for.
    pub frf: Option<FrfGrid>,
}

impl Setup {
    /// The setup of a study, its road's variance service made by `road` (the full car
    /// tabulates its coherence) when the car takes `variances` from it.
    fn new(config: &ModelConfig, variances: bool, road: impl FnOnce(RoadSetup) -> RoadSetup) -> Self {
        Self {
            want: Wanted(config.wanted()),
            road: config.road.filter(|_| variances).map(|r| road(RoadSetup::new(r, &config.w_values))),
            frf: config.frf.map(|(lo, hi, n)| FrfGrid::new(lo, hi, n)),
        }
    }
}

/// What differs between the cars' adapters.
pub trait Car: Sync + Sized {
    /// The model's specification, whose rules resolve a point.
    const SPEC: &'static ModelSpec;
    /// Whether the car's road statistics come from the road's variance service
    /// ([`Setup::road`]): a time-domain car drives a profile instead.
    const VARIANCES: bool = true;
    /// The car of a resolved point (it may borrow the model's: the quarter car's network).
    type Built<'a>
    where
        Self: 'a;
    /// Per-thread storage.
    type Workspace: Send;
    /// One frequency's gains: a pair of frequency-response columns (modulus, argument) each.
    type Gains: IntoIterator<Item = Complex<f64>>;

    /// The model's own part of the adapter for a study.
    fn new(config: &ModelConfig) -> Self;

    /// The road's variance service of a study with a `[road]`.
    fn road(road: RoadSetup, _config: &ModelConfig) -> RoadSetup {
        road
    }

    /// What the model's rules leave to the adapter of a resolved point (the time domain's
    /// linear damping of a damper curve, which only the study's curves give).
    fn complete(&self, _v: &mut Values) {}

    /// The car of a resolved point.
    fn build(&self, v: &Values) -> Result<Self::Built<'_>, ModelError>;

    /// A fresh workspace.
    fn workspace(&self) -> Self::Workspace;

    /// The outputs `setup.want` asks of a point's car, into `out`.
    fn outputs(
        &self,
        setup: &Setup,
        car: &Self::Built<'_>,
        v: &Values,
        ws: &mut Self::Workspace,
        out: &mut Outputs,
    ) -> Status;

    /// The car's gains at each angular frequency ω [rad/s] (what the model computes once
    /// per point, the function holds).
    fn response<'a>(&'a self, car: &'a Self::Built<'_>, v: &Values) -> impl Fn(f64) -> Self::Gains + 'a;

    /// Appends the rows of a resolved point's second table: its frequency-response rows
    /// (`adapter::frf_rows`), or a model's own (a time-domain car's history).
    fn rows(&self, setup: &Setup, point: u64, v: &Values, _ws: &mut Self::Workspace, rows: &mut FrfRows) {
        frf_rows(self, setup, point, v, rows);
    }
}

/// A car's [`PointModel`]: the skeleton, and the model's [`Car`].
pub struct Adapter<C> {
    setup: Setup,
    car: C,
}

impl<C: Car> Adapter<C> {
    /// The adapter for a study.
    pub fn new(config: &ModelConfig) -> Self {
        Self { setup: Setup::new(config, C::VARIANCES, |road| C::road(road, config)), car: C::new(config) }
    }
}

impl<C: Car> PointModel for Adapter<C> {
    type Workspace = C::Workspace;

    fn workspace(&self) -> C::Workspace {
        self.car.workspace()
    }

    fn evaluate(&self, v: &mut Values, ws: &mut C::Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        (C::SPEC.resolve)(v, Mode::Point).map_err(|e| Cow::Owned(e.status))?;
        self.car.complete(v);
        let car = self.car.build(v).map_err(|e| Cow::Owned(e.status()))?;
        self.car.outputs(&self.setup, &car, v, ws, out)
    }

    fn frf(&self, point: u64, v: &Values, ws: &mut C::Workspace, rows: &mut FrfRows) {
        self.car.rows(&self.setup, point, v, ws, rows);
    }
}

/// The frequency-response rows of a resolved point, one per frequency of the study's grid:
/// the modulus and the argument of each of the car's gains ([`Car::response`]).
pub(crate) fn frf_rows<C: Car>(model: &C, setup: &Setup, point: u64, v: &Values, rows: &mut FrfRows) {
    let (Some(grid), Ok(car)) = (&setup.frf, model.build(v)) else { return };
    let gains = model.response(&car, v);
    for &f in &grid.f {
        rows.points.push(point);
        rows.f.push(f);
        for (pair, gain) in rows.columns.chunks_exact_mut(2).zip(gains(TAU * f)) {
            pair[0].push(gain.norm());
            pair[1].push(gain.arg());
        }
    }
}

/// The damped modes' frequencies and damping ratios into their slots, when the study asks
/// for either (`solve` decomposes the car): whether the workspace now holds the modes. A
/// failure is the status, unless it holds one already.
pub(crate) fn damped_modes<S: Slot, const N: usize>(
    want: Wanted,
    [f_d, zeta]: [&[S; N]; 2],
    solve: impl FnOnce() -> Result<[DampedMode; N], ModelError>,
    out: &mut Outputs,
    status: &mut Status,
) -> Solved
where
    Outputs: std::ops::IndexMut<S, Output = f64>,
{
    if !(want.any(f_d) || want.any(zeta)) {
        return Solved::No;
    }
    match solve() {
        Ok(modes) => {
            for (j, m) in modes.iter().enumerate() {
                out[f_d[j]] = m.f_d();
                out[zeta[j]] = m.zeta;
            }
            Solved::Yes
        }
        Err(e) => {
            if status.is_ok() {
                *status = Err(Cow::Owned(e.status()));
            }
            Solved::No
        }
    }
}
