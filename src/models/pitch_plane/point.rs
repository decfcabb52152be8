//! The pitch plane as a [`crate::models::PointModel`] ([`Adapter`]): undamped frequencies and nodes, damped modes with
//! their moving nodes, proportionality and principal coordinates.

use super::spec::{In, Out};

use crate::models::Values;
use crate::models::adapter::{Adapter, Car, Setup};
use crate::models::pitch_plane::PitchPlane;
use crate::models::{ModelConfig, ModelError, ModelSpec};
use crate::numeric::eig::EigenWorkspace;
use crate::table::{Outputs, Status};
use nalgebra::Complex;
use std::borrow::Cow;
use std::f64::consts::TAU;

/// The principal masses, stiffnesses and dampings.
const MODAL: [Out; 6] = [Out::modal_m1, Out::modal_m2, Out::modal_k1, Out::modal_k2, Out::modal_c1, Out::modal_c2];
/// The damped modes and their moving nodes.
const DAMPED: [Out; 6] =
    [Out::zeta_1, Out::zeta_2, Out::f_d1, Out::f_d2, Out::node_in_wheelbase_1, Out::node_in_wheelbase_2];

/// The pitch plane of one study: the adapter's skeleton ([`Adapter`]) over [`Pitch`].
pub type PitchPlanePoints = Adapter<Pitch>;

/// What the pitch plane's adapter does of its own.
pub struct Pitch;

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<PitchPlane, ModelError> {
    PitchPlane::new(v[In::m_s], v[In::J_y], v[In::a1], v[In::a2], v[In::k1], v[In::k2], v[In::c1], v[In::c2])?
        .with_interconnection(v[In::k3], v[In::c3])
}

impl Car for Pitch {
    const SPEC: &'static ModelSpec = &super::SPEC;
    type Built<'a> = PitchPlane;
    type Workspace = EigenWorkspace;
    /// The pitch plane has no frequency-response table.
    type Gains = [Complex<f64>; 0];

    fn new(_config: &ModelConfig) -> Self {
        Pitch
    }

    fn build(&self, v: &Values) -> Result<PitchPlane, ModelError> {
        car(v)
    }

    fn workspace(&self) -> EigenWorkspace {
        PitchPlane::eigen_workspace()
    }

    fn response<'a>(&'a self, _car: &'a Self::Built<'_>, _v: &Values) -> impl Fn(f64) -> Self::Gains + 'a {
        |_| []
    }

    fn outputs(
        &self,
        setup: &Setup,
        car: &PitchPlane,
        _v: &Values,
        ws: &mut EigenWorkspace,
        out: &mut Outputs,
    ) -> Status {
        let mut status: Status = Ok(());
        let undamped = car.undamped_modes();
        let [f1, f2] = undamped.f();
        out[Out::f_1] = f1;
        out[Out::f_2] = f2;
        out[Out::d_1] = undamped.d[0];
        out[Out::d_2] = undamped.d[1];
        out[Out::d_rear] = undamped.d_rear();
        out[Out::d_front] = undamped.d_front();
        if undamped.degenerate() {
            status = Err(Cow::Borrowed(
                "degenerate: eta = rho = 1 makes every point a node (A = -M^-1 K is a multiple of I)",
            ));
        } else if let Some(mode) = undamped.bounce_mode {
            out[Out::bounce_mode] = f64::from(mode);
        }
        out[Out::proportional] = if car.proportional() { 1.0 } else { 0.0 };
        if setup.want.any(&MODAL) && !undamped.degenerate() {
            let pc = car.principal_coordinates();
            for (slot, value) in MODAL.into_iter().zip([pc.m[0], pc.m[1], pc.k[0], pc.k[1], pc.c[0], pc.c[1]]) {
                out[slot] = value;
            }
        }
        if setup.want.any(&DAMPED) {
            match car.damped_modes(ws) {
                Ok([m1, m2]) => {
                    out[Out::zeta_1] = m1.mode.zeta;
                    out[Out::zeta_2] = m2.mode.zeta;
                    out[Out::f_d1] = m1.mode.omega_d / TAU;
                    out[Out::f_d2] = m2.mode.omega_d / TAU;
                    out[Out::node_in_wheelbase_1] = m1.node.fraction_in_wheelbase;
                    out[Out::node_in_wheelbase_2] = m2.node.fraction_in_wheelbase;
                }
                Err(e) if status.is_ok() => status = Err(Cow::Owned(e.status())),
                Err(_) => {}
            }
        }
        status
    }
}
