//! Frequency response of the half car to its two road inputs.
//!
//! With h_i(t) = H_i e^{iΩt} the steady state w = W e^{iΩt} solves
//! (K − Ω²M + iΩC) W = (0, 0, p_1 H_1, p_2 H_2) (10.5), one 4×4 complex LU per frequency for
//! both inputs at once (fixed-size, on the stack). For one road profile the rear axle sees
//! the front profile τ = l/u later, h_2(t) = h_1(t − τ), so each output is
//! H = H_1 + H_2 e^{−iΩτ}, where H_1, H_2 are its gains per unit h_1 and per unit h_2.
//! Accelerations are −Ω² times the displacement gains.

use super::HalfCar;
use nalgebra::{Complex, Matrix4, Matrix4x2, Vector4};

/// Gains of the outputs per unit road input, at one Ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    /// Body bounce at G_s, Z_s/H [m/m].
    pub z_s: Complex<f64>,
    /// Pitch, Θ/H [rad/m].
    pub theta: Complex<f64>,
    /// Seat displacement (z_s − x_seat θ)/H [m/m].
    pub z_seat: Complex<f64>,
    /// Suspension travel (z_i − y_i)/H, front and rear [m/m].
    pub travel: [Complex<f64>; 2],
    /// Dynamic tyre load N_i/H = p_i (h_i − y_i)/H, front and rear [N/m].
    pub tyre_load: [Complex<f64>; 2],
}

impl Outputs {
    /// `self + factor · other`, output by output.
    fn plus_scaled(&self, other: &Outputs, factor: Complex<f64>) -> Outputs {
        let pair = |a: [Complex<f64>; 2], b: [Complex<f64>; 2]| [a[0] + b[0] * factor, a[1] + b[1] * factor];
        Outputs {
            z_s: self.z_s + other.z_s * factor,
            theta: self.theta + other.theta * factor,
            z_seat: self.z_seat + other.z_seat * factor,
            travel: pair(self.travel, other.travel),
            tyre_load: pair(self.tyre_load, other.tyre_load),
        }
    }
}

/// The gains H_1 (per unit front input h_1, rear still) and H_2 (per unit rear input h_2)
/// at one angular frequency Ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxleResponses {
    /// Ω [rad/s].
    pub omega: f64,
    /// Per unit h_1.
    pub front: Outputs,
    /// Per unit h_2.
    pub rear: Outputs,
}

impl AxleResponses {
    /// One road profile, the rear input delayed by τ \[s\]: H_1 + H_2 e^{−iΩτ}.
    pub fn delayed(&self, tau: f64) -> Outputs {
        self.front.plus_scaled(&self.rear, Complex::from_polar(1.0, -self.omega * tau))
    }
}

/// A half car prepared for frequency sweeps: M, C, K assembled once; each frequency costs
/// one 4×4 complex factorisation and allocates nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfCarFrf {
    pub(super) m: Matrix4<f64>,
    pub(super) c: Matrix4<f64>,
    pub(super) k: Matrix4<f64>,
    pub(super) p: [f64; 2],
    pub(super) a: [f64; 2],
    pub(super) x_seat: f64,
}

impl HalfCar {
    /// The frequency-response evaluator of this car.
    pub fn frf(&self) -> HalfCarFrf {
        HalfCarFrf {
            m: self.mass_matrix(),
            c: self.damping_matrix(),
            k: self.stiffness_matrix(),
            p: [self.p1, self.p2],
            a: [self.a1, self.a2],
            x_seat: self.x_seat,
        }
    }
}

impl HalfCarFrf {
    /// Wheelbase l \[m\].
    pub fn l(&self) -> f64 {
        self.a[0] + self.a[1]
    }

    /// Gains to the front and the rear input at Ω [rad/s]. NaN where K − Ω²M + iΩC is
    /// singular (an undamped car exactly at resonance).
    ///
    /// The wheels couple only to the body, so the dynamic stiffness D = K − Ω²M + iΩC has
    /// the block form [[D_bb, D_bw], [D_wb, diag(d_1, d_2)]] in w = (z_s, θ | y1, y2): each
    /// wheel is eliminated by its scalar equation and the body solves the 2×2 Schur complement
    /// S = D_bb − D_bw diag(d)⁻¹ D_wb, for both inputs at once. About a fifth of the cost of
    /// a pivoted 4×4 LU ([`Self::axle_inputs_lu`], its cross-check in the tests).
    pub fn axle_inputs(&self, omega: f64) -> AxleResponses {
        let x = omega * omega;
        let d = |i: usize, j: usize| Complex::new(self.k[(i, j)] - x * self.m[(i, j)], omega * self.c[(i, j)]);
        let (d1, d2) = (d(2, 2), d(3, 3));
        let (inv1, inv2) = (d1.inv(), d2.inv());
        // Schur complement of the wheel block
        let s00 = d(0, 0) - d(0, 2) * inv1 * d(2, 0) - d(0, 3) * inv2 * d(3, 0);
        let s01 = d(0, 1) - d(0, 2) * inv1 * d(2, 1) - d(0, 3) * inv2 * d(3, 1);
        let s10 = d(1, 0) - d(1, 2) * inv1 * d(2, 0) - d(1, 3) * inv2 * d(3, 0);
        let s11 = d(1, 1) - d(1, 2) * inv1 * d(2, 1) - d(1, 3) * inv2 * d(3, 1);
        let det = s00 * s11 - s01 * s10;
        let solve = |axle: usize| {
            // right-hand side p_i at wheel i; the body sees −D_bw d_i⁻¹ p_i
            let (wheel, inv) = if axle == 0 { (2, inv1) } else { (3, inv2) };
            let f = inv * self.p[axle];
            let (r0, r1) = (-d(0, wheel) * f, -d(1, wheel) * f);
            let zs = (r0 * s11 - s01 * r1) / det;
            let th = (s00 * r1 - s10 * r0) / det;
            let mut y = [-(d(2, 0) * zs + d(2, 1) * th) * inv1, -(d(3, 0) * zs + d(3, 1) * th) * inv2];
            y[axle] += f;
            Vector4::new(zs, th, y[0], y[1])
        };
        AxleResponses { omega, front: self.outputs(solve(0), [1.0, 0.0]), rear: self.outputs(solve(1), [0.0, 1.0]) }
    }

    /// [`Self::axle_inputs`] by a pivoted 4×4 complex LU of the whole dynamic stiffness (the
    /// reference path).
    pub fn axle_inputs_lu(&self, omega: f64) -> AxleResponses {
        let x = omega * omega;
        let dynamic =
            Matrix4::from_fn(|i, j| Complex::new(self.k[(i, j)] - x * self.m[(i, j)], omega * self.c[(i, j)]));
        let mut rhs = Matrix4x2::zeros();
        rhs[(2, 0)] = Complex::new(self.p[0], 0.0);
        rhs[(3, 1)] = Complex::new(self.p[1], 0.0);
        let w = dynamic.lu().solve(&rhs).unwrap_or(Matrix4x2::from_element(Complex::new(f64::NAN, f64::NAN)));
        AxleResponses {
            omega,
            front: self.outputs(w.column(0).into_owned(), [1.0, 0.0]),
            rear: self.outputs(w.column(1).into_owned(), [0.0, 1.0]),
        }
    }

    /// Gains for one road profile at speed u [m/s] (rear delay l/u) at Ω [rad/s].
    pub fn road(&self, omega: f64, u: f64) -> Outputs {
        self.axle_inputs(omega).delayed(self.l() / u)
    }

    /// The outputs of a response W to the road inputs `h` = (h_1, h_2).
    fn outputs(&self, w: Vector4<Complex<f64>>, h: [f64; 2]) -> Outputs {
        let [a1, a2] = self.a;
        Outputs {
            z_s: w[0],
            theta: w[1],
            z_seat: w[0] - w[1] * self.x_seat,
            travel: [w[0] + w[1] * a1 - w[2], w[0] - w[1] * a2 - w[3]],
            tyre_load: [(Complex::new(h[0], 0.0) - w[2]) * self.p[0], (Complex::new(h[1], 0.0) - w[3]) * self.p[1]],
        }
    }
}
