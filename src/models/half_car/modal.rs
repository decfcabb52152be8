//! The half car's gains by modal superposition ([`crate::numeric::modal`]) from the 8×8
//! state space already decomposed for its modes (10.32): ẋ = Ax + Bh with x = (w, ẇ),
//! B = (0, M⁻¹P), P = diag(0, 0, p_1, p_2) on the inputs, and the outputs linear in w (the
//! tyre loads with the feedthrough p_i h_i). Each quadrature node then costs four pairs'
//! worth of real multiplications instead of [`HalfCarFrf::axle_inputs`]' complex solve.
//!
//! M, C and K are symmetric, so the pencil Q(s) = s²M + sC + K has Q(s)⁻¹ =
//! Σ_k φ_kφ_kᵀ/(φ_kᵀQ′(λ_k)φ_k (s − λ_k)) over its 2n eigenpairs (Tisseur and Meerbergen,
//! *The quadratic eigenvalue problem*, SIAM Review 43, 2001, section 3.5): the residues need
//! no inverse of the 8×8 eigenvector matrix, only each mode's displacement part φ_k, refined
//! in the 4×4 pencil ([`refined_mode`]; faer's vectors of the unbalanced state space are good
//! to about 10⁻¹¹ only).
//!
//! The sum is used only where it agrees with the direct solve: no mode may amplify rounding
//! beyond the tolerance (‖φ_k‖²‖Q′(λ_k)‖ after the normalisation φ_kᵀQ′φ_k = 1, unbounded as
//! two modes coalesce), and at every mode's natural and damped frequency and across the band
//! the sum must match [`HalfCarFrf::axle_inputs`] to it ([`ModalSum::deviation`]).
//! Coalescing modes (a near-defective pencil) fail one or the other, and the car keeps the
//! direct solve.

use super::HalfCarFrf;
use crate::numeric::eig::EigenWorkspace;
use crate::numeric::modal::ModalSum;
use nalgebra::{Complex, Const, DimMin, SMatrix, SVector, Vector4};

type C = Complex<f64>;

/// Gains of one input: seat displacement, pitch, tyre loads 1, 2, travels 1, 2.
pub const PER_INPUT: usize = 6;

/// The gains per unit front input (the first six) and per unit rear input (the last six),
/// each in the order of [`PER_INPUT`].
pub type PlaneGains = [C; 2 * PER_INPUT];

/// Most check frequencies of [`check_frequencies`]: two per mode of an 8×8 state space and
/// the log-spaced ones.
pub const MAX_CHECKS: usize = 2 * 8 + 12;

/// The frequencies [rad/s] at which a modal sum of these eigenvalues is checked, and how
/// many: each mode's natural and damped frequency and 12 log-spaced ones from a fifth of the
/// slowest to five times the fastest.
pub fn check_frequencies(values: impl Iterator<Item = C>) -> ([f64; MAX_CHECKS], usize) {
    let mut out = [0.0; MAX_CHECKS];
    let mut n = 0;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for l in values.filter(|l| l.im >= 0.0).take(8) {
        let w = l.norm();
        if w > 0.0 && w.is_finite() {
            out[n] = w;
            n += 1;
            if l.im > 0.0 {
                out[n] = l.im;
                n += 1;
            }
            lo = lo.min(w);
            hi = hi.max(w);
        }
    }
    if hi > 0.0 {
        let (a, b) = ((0.2 * lo).ln(), (5.0 * hi).ln());
        for i in 0..12 {
            out[n] = (a + (b - a) * i as f64 / 11.0).exp();
            n += 1;
        }
    }
    (out, n)
}

impl HalfCarFrf {
    /// The gains of [`PlaneGains`] by the direct solve.
    pub fn plane_gains(&self, omega: f64) -> PlaneGains {
        let r = self.axle_inputs(omega);
        let row = |o: &super::Outputs| [o.z_seat, o.theta, o.tyre_load[0], o.tyre_load[1], o.travel[0], o.travel[1]];
        let (f, b) = (row(&r.front), row(&r.rear));
        std::array::from_fn(|e| if e < PER_INPUT { f[e] } else { b[e - PER_INPUT] })
    }

    /// The modal sum of [`PlaneGains`] from `eig`, which holds this car's decomposed 8×8
    /// state space ([`super::HalfCar::damped_modes`]), with its largest relative deviation
    /// from the direct solve at the check frequencies; `None` when it could be off by more
    /// than `tolerance` (see the module).
    pub fn modal(&self, eig: &EigenWorkspace, tolerance: f64) -> Option<(ModalSum<{ 2 * PER_INPUT }>, f64)> {
        let modes = (0..8)
            .filter(|&k| eig.value(k).im >= 0.0)
            .map(|k| (eig.value(k), Vector4::from_fn(|j, _| eig.vector(k, j))));
        self.modal_of(modes, tolerance)
    }

    /// [`Self::modal`] from approximate eigenpairs (λ, φ) of the pencil, one per mode (Im λ ≥ 0,
    /// φ in w = (z_s, θ, y_1, y_2)); `None` beyond four pairs or eight real ones.
    pub fn modal_of(
        &self,
        modes: impl Iterator<Item = (C, Vector4<C>)>,
        tolerance: f64,
    ) -> Option<(ModalSum<{ 2 * PER_INPUT }>, f64)> {
        let [a1, a2] = self.a;
        let mut feed = [0.0; 2 * PER_INPUT];
        feed[2] = self.p[0];
        feed[PER_INPUT + 3] = self.p[1];
        let mut sum = ModalSum::new(feed);
        let mut lambdas = [C::new(0.0, 0.0); 8];
        for (t, start) in modes.enumerate() {
            let (lambda, phi) = usable(refined_mode(&self.m, &self.c, &self.k, start), tolerance)?;
            *lambdas.get_mut(t)? = lambda;
            // Q(s)⁻¹ = Σ φφᵀ/(s − λ) over all 2n modes; input i is p_i e_{2+i}
            let w = phi;
            let vb: [C; 2] = std::array::from_fn(|i| phi[2 + i] * self.p[i]);
            let out = [
                w[0] - w[1] * self.x_seat,
                w[1],
                -w[2] * self.p[0],
                -w[3] * self.p[1],
                w[0] + w[1] * a1 - w[2],
                w[0] - w[1] * a2 - w[3],
            ];
            let residue: PlaneGains = std::array::from_fn(|e| out[e % PER_INPUT] * vb[e / PER_INPUT]);
            sum.push(lambda, &residue);
        }
        let (omegas, n) = check_frequencies(lambdas.into_iter());
        let deviation = sum.deviation(|om| self.plane_gains(om), &omegas[..n], 2);
        (deviation <= tolerance).then_some((sum, deviation))
    }
}

/// A refined mode ([`refined_mode`]) whose residues amplify rounding by no more than
/// `tolerance`/ε (a NaN amplification fails too).
pub fn usable<const D: usize>(mode: Option<(C, SVector<C, D>, f64)>, tolerance: f64) -> Option<(C, SVector<C, D>)> {
    let (lambda, phi, scale) = mode?;
    (scale * f64::EPSILON <= tolerance).then_some((lambda, phi))
}

/// An eigenpair (λ, φ) of the symmetric quadratic pencil Q(s) = s²M + sC + K refined from
/// the state space's by two steps of inverse iteration (φ ← Q(λ)⁻¹Q′(λ)φ) each followed by
/// the Newton step λ ← λ − φᵀQ(λ)φ/φᵀQ′(λ)φ, and φ scaled so that φᵀQ′(λ)φ = 1 (then
/// Q(s)⁻¹ = Σ φφᵀ/(s − λ)); with ‖φ‖²‖Q′(λ)‖_F after the scaling, the factor by which the
/// mode's residues amplify rounding (unbounded as two modes coalesce). `None` if a solve
/// fails.
pub fn refined_mode<const D: usize>(
    m: &SMatrix<f64, D, D>,
    c: &SMatrix<f64, D, D>,
    k: &SMatrix<f64, D, D>,
    (mut lambda, mut phi): (C, SVector<C, D>),
) -> Option<(C, SVector<C, D>, f64)>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    let q = |s: C| SMatrix::<C, D, D>::from_fn(|i, j| s * s * m[(i, j)] + s * c[(i, j)] + k[(i, j)]);
    let dq = |s: C| SMatrix::<C, D, D>::from_fn(|i, j| s * 2.0 * m[(i, j)] + c[(i, j)]);
    let quad = |a: &SMatrix<C, D, D>, x: &SVector<C, D>| (x.transpose() * a * x)[(0, 0)];
    for _ in 0..2 {
        let y = q(lambda).lu().solve(&(dq(lambda) * phi))?;
        let norm = y.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        phi = y / C::new(norm, 0.0);
        lambda -= quad(&q(lambda), &phi) / quad(&dq(lambda), &phi);
    }
    if lambda.im.abs() <= 1e-14 * lambda.norm() {
        // a real mode: its vector real too, for the real residues of ModalSum::push
        lambda.im = 0.0;
        phi = phi
            .map(|z| z * (phi.iter().fold(C::new(0.0, 0.0), |a, z| if z.norm() > a.norm() { *z } else { a })).conj());
    }
    let a = quad(&dq(lambda), &phi);
    if !(a.norm() > 0.0 && a.is_finite()) {
        return None;
    }
    // φ/√a, so that φᵀQ′φ = 1; √ of a complex a with the principal branch
    phi /= a.sqrt();
    let scale = phi.norm_squared() * dq(lambda).norm();
    scale.is_finite().then_some((lambda, phi, scale))
}
