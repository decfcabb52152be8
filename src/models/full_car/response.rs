//! Frequency response of the full car to its four wheel inputs, through the split of the
//! symmetric car into its symmetric and antisymmetric motions.
//!
//! With the left and right inputs of axle i written h_l = s_i + a_i, h_r = s_i − a_i, the
//! common parts s_i drive only the symmetric motion (z_s, θ, ȳ_i = (y_l + y_r)/2): the half
//! car with doubled per-axle elements (its [`HalfCarFrf`]). The half-differences a_i drive
//! only the antisymmetric motion q = (φ, ỹ_1, ỹ_2), ỹ_i = (y_l − y_r)/2: the left travel of
//! axle i is τ_iᵀq with τ_i = (t_i/2, −e_i) and the right one its opposite, so summing both
//! wheels' energies gives M_a = diag(J_x, 2m_n1, 2m_n2) + Σ 2b_i τ_iτ_iᵀ,
//! C_a = Σ 2c_i τ_iτ_iᵀ, K_a = Σ (2k_i + 4k_arb,i) τ_iτ_iᵀ + diag(0, 2p_1, 2p_2) (the bar sees
//! δ_l − δ_r = 2τ_iᵀq), and the force 2p_i a_i on ỹ_i. The wheels couple only to φ, so each
//! frequency costs a scalar Schur complement.

use super::FullCar;
use crate::models::half_car::{AxleResponses, HalfCarFrf};
use nalgebra::Complex;

type C = Complex<f64>;

/// The antisymmetric (roll) motion of a full car: M_a, C_a, K_a over (φ, ỹ_1, ỹ_2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollPlane {
    /// Mass matrix [kg m², kg m, kg].
    pub m: [[f64; 3]; 3],
    /// Damping matrix.
    pub c: [[f64; 3]; 3],
    /// Stiffness matrix.
    pub k: [[f64; 3]; 3],
    /// Tyre stiffness of each wheel (front, rear) [N/m].
    pub p: [f64; 2],
    /// Half tracks t_i/2 \[m\].
    pub half_track: [f64; 2],
}

/// The roll motion's gains per unit antisymmetric input of one axle (h_l = 1, h_r = −1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollGains {
    /// Roll Φ [rad/m].
    pub phi: C,
    /// Left tyre loads p_i(h_l − y_l), front and rear [N/m].
    pub tyre_load: [C; 2],
    /// Left travels (t_i/2)φ − ỹ_i, front and rear [m/m].
    pub travel: [C; 2],
}

impl RollGains {
    fn plus_scaled(&self, other: &RollGains, factor: C) -> RollGains {
        let pair = |a: [C; 2], b: [C; 2]| [a[0] + b[0] * factor, a[1] + b[1] * factor];
        RollGains {
            phi: self.phi + other.phi * factor,
            tyre_load: pair(self.tyre_load, other.tyre_load),
            travel: pair(self.travel, other.travel),
        }
    }
}

impl RollPlane {
    /// The roll motion of `car`.
    pub fn of(car: &FullCar) -> Self {
        let half_track = [0.5 * car.t1, 0.5 * car.t2];
        let axles = [car.front, car.rear];
        let mut m = [[0.0; 3]; 3];
        let mut c = [[0.0; 3]; 3];
        let mut k = [[0.0; 3]; 3];
        m[0][0] = car.j_x;
        for i in 0..2 {
            let tau = {
                let mut t = [0.0; 3];
                t[0] = half_track[i];
                t[1 + i] = -1.0;
                t
            };
            let a = axles[i];
            for r in 0..3 {
                for s in 0..3 {
                    let tt = tau[r] * tau[s];
                    m[r][s] += 2.0 * a.b * tt;
                    c[r][s] += 2.0 * a.c * tt;
                    k[r][s] += (2.0 * a.k + 4.0 * car.k_arb[i]) * tt;
                }
            }
            m[1 + i][1 + i] += 2.0 * a.m_n;
            k[1 + i][1 + i] += 2.0 * a.p;
        }
        Self { m, c, k, p: [car.front.p, car.rear.p], half_track }
    }

    /// Gains per unit antisymmetric input at the front (0) and the rear (1) axle, at Ω
    /// [rad/s]: the wheels eliminated by their scalar equations, φ by the Schur complement.
    pub fn axle_inputs(&self, omega: f64) -> [RollGains; 2] {
        let x = omega * omega;
        let d = |i: usize, j: usize| C::new(self.k[i][j] - x * self.m[i][j], omega * self.c[i][j]);
        let inv = [d(1, 1).inv(), d(2, 2).inv()];
        let schur = d(0, 0) - d(0, 1) * inv[0] * d(1, 0) - d(0, 2) * inv[1] * d(2, 0);
        std::array::from_fn(|axle| {
            // force 2p on ỹ_axle; the body sees −D_φw D_ww⁻¹ f
            let f = inv[axle] * (2.0 * self.p[axle]);
            let phi = -d(0, 1 + axle) * f / schur;
            let mut y = [-d(1, 0) * phi * inv[0], -d(2, 0) * phi * inv[1]];
            y[axle] += f;
            let h = |i: usize| if i == axle { 1.0 } else { 0.0 };
            RollGains {
                phi,
                tyre_load: std::array::from_fn(|i| (C::new(h(i), 0.0) - y[i]) * self.p[i]),
                travel: std::array::from_fn(|i| phi * self.half_track[i] - y[i]),
            }
        })
    }
}

/// The gains of the full car's outputs per unit of the tracks' common part (`s`) and
/// half-difference (`a`), the rear axle delayed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackGains {
    /// The symmetric motion per unit common input (the half car's outputs: its tyre loads
    /// are those of both wheels of an axle).
    pub s: crate::models::half_car::Outputs,
    /// The roll motion per unit antisymmetric input (left wheels).
    pub a: RollGains,
}

/// A full car prepared for frequency sweeps; allocates nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullCarFrf {
    /// The symmetric motion.
    pub symmetric: HalfCarFrf,
    /// The antisymmetric motion.
    pub roll: RollPlane,
    /// Lateral seat position y_seat \[m\].
    pub y_seat: f64,
}

impl FullCar {
    /// The frequency-response evaluator of this car.
    pub fn frf(&self) -> FullCarFrf {
        FullCarFrf { symmetric: self.symmetric().frf(), roll: RollPlane::of(self), y_seat: self.y_seat }
    }
}

impl FullCarFrf {
    /// The gains per axle input at Ω [rad/s]: (symmetric, antisymmetric).
    pub fn axle_inputs(&self, omega: f64) -> (AxleResponses, [RollGains; 2]) {
        (self.symmetric.axle_inputs(omega), self.roll.axle_inputs(omega))
    }

    /// The gains at Ω [rad/s] with the rear axle τ \[s\] behind the front.
    pub fn delayed(&self, omega: f64, tau: f64) -> TrackGains {
        let (s, a) = self.axle_inputs(omega);
        let shift = C::from_polar(1.0, -omega * tau);
        TrackGains { s: s.delayed(tau), a: a[0].plus_scaled(&a[1], shift) }
    }
}

impl TrackGains {
    /// Seat displacement per unit common and antisymmetric input [m/m].
    pub fn seat(&self, y_seat: f64) -> (C, C) {
        (self.s.z_seat, self.a.phi * y_seat)
    }
}
