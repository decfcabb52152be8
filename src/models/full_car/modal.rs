//! The full car's gains by modal superposition, plane by plane: the symmetric motion is a
//! half car (`HalfCarFrf::modal_of`) and the roll motion a 3-DOF symmetric pencil of its
//! own, each mode's vector taken from the 14×14 decomposition the modes already need (its
//! symmetric part (z_s, θ, ȳ_1, ȳ_2) or its antisymmetric part (φ, ỹ_1, ỹ_2)) and refined
//! in its plane's pencil (`half_car::refined_mode`). A mode that is not clearly of one plane
//! (a symmetric and a roll mode at the same eigenvalue, mixed by the eigensolver) keeps the
//! whole car on the direct solve; so does either plane's sum failing its checks against
//! [`RollPlane::axle_inputs`] or the half car's solve.

use super::{FullCarFrf, RollPlane};
use crate::models::half_car::{PER_INPUT, check_frequencies, refined_mode, usable};
use crate::numeric::eig::EigenWorkspace;
use crate::numeric::modal::ModalSum;
use nalgebra::{Complex, Matrix3, Vector3, Vector4};

type C = Complex<f64>;

/// Roll gains of one antisymmetric input: roll, left tyre loads 1, 2, left travels 1, 2.
pub const ROLL_PER_INPUT: usize = 5;

/// The roll gains per unit antisymmetric input at the front (the first five) and at the rear.
pub type RollPlaneGains = [C; 2 * ROLL_PER_INPUT];

/// The two planes' modal sums.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullCarModal {
    /// The symmetric motion ([`crate::models::half_car::PlaneGains`]).
    pub symmetric: ModalSum<{ 2 * PER_INPUT }>,
    /// The roll motion ([`RollPlaneGains`]).
    pub roll: ModalSum<{ 2 * ROLL_PER_INPUT }>,
    /// The larger of their deviations from the direct solves at the check frequencies.
    pub deviation: f64,
}

impl RollPlane {
    /// The gains of `RollPlaneGains` by the direct solve.
    pub fn plane_gains(&self, omega: f64) -> RollPlaneGains {
        let g = self.axle_inputs(omega);
        let row = |r: &super::response::RollGains| [r.phi, r.tyre_load[0], r.tyre_load[1], r.travel[0], r.travel[1]];
        let (f, b) = (row(&g[0]), row(&g[1]));
        std::array::from_fn(|e| if e < ROLL_PER_INPUT { f[e] } else { b[e - ROLL_PER_INPUT] })
    }

    /// The modal sum of `RollPlaneGains` from approximate eigenpairs (λ, φ) of the roll
    /// pencil (Im λ ≥ 0, φ in (φ, ỹ_1, ỹ_2)), with its deviation from the direct solve;
    /// `None` when it could be off by more than `tolerance`.
    pub fn modal_of(
        &self,
        modes: impl Iterator<Item = (C, Vector3<C>)>,
        tolerance: f64,
    ) -> Option<(ModalSum<{ 2 * ROLL_PER_INPUT }>, f64)> {
        let matrix = |a: &[[f64; 3]; 3]| Matrix3::from_fn(|i, j| a[i][j]);
        let (m, c, k) = (matrix(&self.m), matrix(&self.c), matrix(&self.k));
        let mut feed = [0.0; 2 * ROLL_PER_INPUT];
        feed[1] = self.p[0];
        feed[ROLL_PER_INPUT + 2] = self.p[1];
        let mut sum = ModalSum::new(feed);
        let mut lambdas = [C::new(0.0, 0.0); 6];
        for (t, start) in modes.enumerate() {
            let (lambda, phi) = usable(refined_mode(&m, &c, &k, start), tolerance)?;
            *lambdas.get_mut(t)? = lambda;
            // the antisymmetric input of axle i is the force 2p_i on ỹ_i
            let vb: [C; 2] = std::array::from_fn(|i| phi[1 + i] * (2.0 * self.p[i]));
            let out = [
                phi[0],
                -phi[1] * self.p[0],
                -phi[2] * self.p[1],
                phi[0] * self.half_track[0] - phi[1],
                phi[0] * self.half_track[1] - phi[2],
            ];
            let residue: RollPlaneGains = std::array::from_fn(|e| out[e % ROLL_PER_INPUT] * vb[e / ROLL_PER_INPUT]);
            sum.push(lambda, &residue);
        }
        let (omegas, n) = check_frequencies(lambdas.into_iter());
        let deviation = sum.deviation(|om| self.plane_gains(om), &omegas[..n], 2);
        (deviation <= tolerance).then_some((sum, deviation))
    }
}

impl FullCarFrf {
    /// Both planes' modal sums from `eig`, which holds this car's decomposed 14×14 state space
    /// ([`super::FullCar::damped_modes`]); `None` when a mode is of neither plane or either
    /// sum could be off by more than `tolerance` (see the module).
    pub fn modal(&self, eig: &EigenWorkspace, tolerance: f64) -> Option<FullCarModal> {
        let mut symmetric = [(C::new(0.0, 0.0), Vector4::zeros()); 8];
        let mut roll = [(C::new(0.0, 0.0), Vector3::zeros()); 6];
        let (mut ns, mut na) = (0, 0);
        for k in (0..14).filter(|&k| eig.value(k).im >= 0.0) {
            let x: [C; 7] = std::array::from_fn(|j| eig.vector(k, j));
            let s = Vector4::new(x[0], x[1], (x[3] + x[4]) * 0.5, (x[5] + x[6]) * 0.5);
            let a = Vector3::new(x[2], (x[3] - x[4]) * 0.5, (x[5] - x[6]) * 0.5);
            let (s_norm, a_norm) = (s.norm(), a.norm());
            if s_norm > 1e6 * a_norm {
                *symmetric.get_mut(ns)? = (eig.value(k), s);
                ns += 1;
            } else if a_norm > 1e6 * s_norm {
                *roll.get_mut(na)? = (eig.value(k), a);
                na += 1;
            } else {
                return None;
            }
        }
        let (sym, dev_s) = self.symmetric.modal_of(symmetric[..ns].iter().copied(), tolerance)?;
        let (rol, dev_a) = self.roll.modal_of(roll[..na].iter().copied(), tolerance)?;
        Some(FullCarModal { symmetric: sym, roll: rol, deviation: dev_s.max(dev_a) })
    }
}
