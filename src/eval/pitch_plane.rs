//! The pitch plane as a [`PointModel`]: undamped frequencies and nodes, damped modes with
//! their moving nodes, proportionality and principal coordinates.

use super::{MAX_OUTPUTS, PointModel, Status};
use crate::models::ModelError;
use crate::models::pitch_plane::PitchPlane;
use crate::numeric::eig::EigenWorkspace;
use crate::params::{self, Values};
use crate::schema::ModelKind;
use crate::study::Study;
use std::borrow::Cow;
use std::f64::consts::TAU;

// Inputs: the positions defined with their resolution in `params::pitch_plane`.
use crate::params::pitch_plane::{A1, A2, C1, C2, C3, J_Y, K1, K2, K3, M_S};

// Outputs, as in `schema` (checked by a test).
const F_1: usize = 0;
const D_1: usize = 2;
const D_REAR: usize = 4;
const BOUNCE_MODE: usize = 6;
const ZETA_1: usize = 7;
const F_D1: usize = 9;
const PROPORTIONAL: usize = 11;
const MODAL_M1: usize = 12;
const NODE_IN_WHEELBASE_1: usize = 18;

/// The pitch plane of one study.
pub struct PitchPlanePoints {
    want: u64,
}

/// Builds the car of a resolved point.
pub(super) fn car(v: &Values) -> Result<PitchPlane, ModelError> {
    PitchPlane::new(v[M_S], v[J_Y], v[A1], v[A2], v[K1], v[K2], v[C1], v[C2])?.with_interconnection(v[K3], v[C3])
}

impl PitchPlanePoints {
    /// The adapter for a pitch-plane study.
    pub fn new(study: &Study) -> Self {
        Self { want: study.output.columns.iter().fold(0u64, |m, &c| m | 1 << c) }
    }

    fn wants(&self, lo: usize, hi: usize) -> bool {
        (lo..=hi).any(|c| self.want & (1 << c) != 0)
    }
}

impl PointModel for PitchPlanePoints {
    type Workspace = EigenWorkspace;

    fn workspace(&self) -> EigenWorkspace {
        PitchPlane::eigen_workspace()
    }

    fn evaluate(&self, v: &mut Values, ws: &mut EigenWorkspace, out: &mut [f64; MAX_OUTPUTS]) -> Status {
        params::resolve(ModelKind::PitchPlane, v).map_err(|e| Cow::Owned(e.status))?;
        let car = car(v).map_err(|e| Cow::Owned(e.status()))?;
        let mut status: Status = Ok(());
        let undamped = car.undamped_modes();
        let [f1, f2] = undamped.f();
        out[F_1] = f1;
        out[F_1 + 1] = f2;
        out[D_1] = undamped.d[0];
        out[D_1 + 1] = undamped.d[1];
        out[D_REAR] = undamped.d_rear();
        out[D_REAR + 1] = undamped.d_front();
        if undamped.degenerate() {
            status = Err(Cow::Borrowed(
                "degenerate: eta = rho = 1 makes every point a node (A = -M^-1 K is a multiple of I)",
            ));
        } else if let Some(mode) = undamped.bounce_mode {
            out[BOUNCE_MODE] = f64::from(mode);
        }
        out[PROPORTIONAL] = if car.proportional() { 1.0 } else { 0.0 };
        if self.wants(MODAL_M1, MODAL_M1 + 5) && !undamped.degenerate() {
            let pc = car.principal_coordinates();
            out[MODAL_M1..MODAL_M1 + 6].copy_from_slice(&[pc.m[0], pc.m[1], pc.k[0], pc.k[1], pc.c[0], pc.c[1]]);
        }
        if self.wants(ZETA_1, F_D1 + 1) || self.wants(NODE_IN_WHEELBASE_1, NODE_IN_WHEELBASE_1 + 1) {
            match car.damped_modes(ws) {
                Ok([m1, m2]) => {
                    out[ZETA_1] = m1.mode.zeta;
                    out[ZETA_1 + 1] = m2.mode.zeta;
                    out[F_D1] = m1.mode.omega_d / TAU;
                    out[F_D1 + 1] = m2.mode.omega_d / TAU;
                    out[NODE_IN_WHEELBASE_1] = m1.node.fraction_in_wheelbase;
                    out[NODE_IN_WHEELBASE_1 + 1] = m2.node.fraction_in_wheelbase;
                }
                Err(e) if status.is_ok() => status = Err(Cow::Owned(e.status())),
                Err(_) => {}
            }
        }
        status
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_indices_match_schema() {
        let m = ModelKind::PitchPlane;
        for (i, name) in [
            (F_1, "f_1"),
            (D_1, "d_1"),
            (D_REAR, "d_rear"),
            (D_REAR + 1, "d_front"),
            (BOUNCE_MODE, "bounce_mode"),
            (ZETA_1, "zeta_1"),
            (F_D1 + 1, "f_d2"),
            (PROPORTIONAL, "proportional"),
            (MODAL_M1, "modal_m1"),
            (MODAL_M1 + 5, "modal_c2"),
            (NODE_IN_WHEELBASE_1 + 1, "node_in_wheelbase_2"),
        ] {
            assert_eq!(m.outputs()[i].name, name);
        }
    }
}
