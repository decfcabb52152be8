//! The coherence γ(n) between the left and right wheel tracks of a two-track road (the full
//! car's `[road] coherence`): the cross-spectrum of the two profiles is S_LR(n) = γ(n) S_g(n)
//! at spatial frequency n [cycles/m], each track having the road's own S_g.
//!
//! - `identical`: γ = 1, one profile under both tracks (the half car's road);
//! - `independent`: γ = 0;
//! - `isotropic`: the road surface as a homogeneous, isotropic two-dimensional Gaussian field
//!   (C. J. Dodds and J. D. Robson, "The description of road surface roughness", *Journal of
//!   Sound and Vibration* 31(2), 175–183, 1973; the two-track consequences in K. M. A. Kamash
//!   and J. D. Robson, "The application of isotropy in road surface modelling", *J. Sound
//!   Vib.* 57(1), 89–100, 1978). A track PSD S_g(n) = B n^−w is then the section of the 2-D
//!   spectrum Φ(κ) ∝ κ^−(w+1), and two parallel tracks a distance b apart have the real
//!   coherence γ(n) = ∫Φ(√(k² + k_y²)) e^{i k_y b} dk_y / ∫Φ(√(k² + k_y²)) dk_y with k = 2πn,
//!   which is γ = 2^(1−ν) x^ν K_ν(x)/Γ(ν), ν = w/2, x = 2πnb (K_ν the modified Bessel
//!   function of the second kind): x K_1(x) for the ISO 8608 roads (w = 2), e^−x for w = 1,
//!   (1 + x)e^−x for w = 3. Its only parameter is the road's own waviness w; the source gives
//!   no presets per ISO class (every class has w = 2).
//!
//! The full car takes b = t1, its front track, for the distance between the two wheel paths.

use std::f64::consts::{PI, TAU};

/// The labels of `[road] coherence`, in the order of [`Coherence`].
pub const COHERENCE_LABELS: &[&str] = &["identical", "independent", "isotropic"];

/// A two-track coherence model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coherence {
    /// γ = 1.
    Identical,
    /// γ = 0.
    Independent,
    /// The isotropic road of Dodds and Robson (1973), γ = 2^(1−ν) x^ν K_ν(x)/Γ(ν).
    Isotropic,
}

impl Coherence {
    /// The model of a label index (the value of the `coherence` input); `None` when out of
    /// range.
    pub fn from_index(index: f64) -> Option<Self> {
        match index {
            0.0 => Some(Self::Identical),
            1.0 => Some(Self::Independent),
            2.0 => Some(Self::Isotropic),
            _ => None,
        }
    }

    /// γ at spatial frequency n [cycles/m] between tracks `b` [m] apart on a road of
    /// waviness `w` (> 0 for the isotropic model).
    pub fn gamma(self, n: f64, b: f64, w: f64) -> f64 {
        self.kernel(w).gamma(n, b)
    }

    /// The model on a road of waviness `w`, with what does not depend on the frequency
    /// computed once: what a spectrum evaluated at many frequencies holds.
    pub fn kernel(self, w: f64) -> CoherenceKernel {
        CoherenceKernel { model: self, isotropic: (self == Self::Isotropic).then(|| Isotropic::new(0.5 * w)) }
    }
}

/// A [`Coherence`] on one road ([`Coherence::kernel`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoherenceKernel {
    model: Coherence,
    isotropic: Option<Isotropic>,
}

impl CoherenceKernel {
    /// γ at spatial frequency n [cycles/m] between tracks `b` [m] apart.
    pub fn gamma(&self, n: f64, b: f64) -> f64 {
        match (self.model, &self.isotropic) {
            (Coherence::Identical, _) => 1.0,
            (Coherence::Independent, _) => 0.0,
            (Coherence::Isotropic, Some(k)) => k.eval(TAU * n * b),
            (Coherence::Isotropic, None) => unreachable!("an isotropic kernel holds its order"),
        }
    }
}

/// Step of the trapezoidal rule in t for K_ν(x) = ∫₀^∞ e^(−x cosh t) cosh(νt) dt: the
/// integrand is analytic and bounded by the same integral at x cos d in the strip |Im t| < d,
/// so the rule's relative error is about 2·2^ν e^(−2πd/h) with d = π/3, below 1e-16 here.
const STEP: f64 = 1.0 / 6.0;

/// 2^(1−ν) x^ν K_ν(x)/Γ(ν) for x ≥ 0, ν > 0 (1 at x = 0, decreasing to 0).
pub fn isotropic(x: f64, nu: f64) -> f64 {
    Isotropic::new(nu).eval(x)
}

/// [`isotropic`] of one order ν, with the constants of the order computed once (the
/// normalisation 2^(1−ν) h/Γ(ν) and the recurrence's steps e^h and e^(νh)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isotropic {
    nu: f64,
    scale: f64,
    step_t: f64,
    step_nu: f64,
}

impl Isotropic {
    /// The kernel of order ν > 0.
    pub fn new(nu: f64) -> Self {
        Self { nu, scale: 2f64.powf(1.0 - nu) * STEP / gamma(nu), step_t: STEP.exp(), step_nu: (nu * STEP).exp() }
    }

    /// 2^(1−ν) x^ν K_ν(x)/Γ(ν) at x ≥ 0.
    pub fn eval(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return 1.0;
        }
        if x > 700.0 {
            return 0.0;
        }
        // x^ν K_ν(x) = Σ h e^(−x cosh t) x^ν cosh(νt), with the terms past the integrand's
        // peak (x sinh t = ν) summed until negligible; e^t and x^ν e^(±νt) by recurrence, so
        // that each node costs one exponential (and its sinh t, for the peak, none)
        let nu = self.nu;
        #[allow(clippy::float_cmp)] // exactly 1, the ISO roads' w = 2, needs no power
        let x_nu = if nu == 1.0 { x } else { x.powf(nu) };
        let (mut e_t, mut up, mut down) = (1.0f64, x_nu, x_nu);
        let mut sum = 0.5 * (-x).exp() * up;
        loop {
            e_t *= self.step_t;
            up *= self.step_nu;
            down /= self.step_nu;
            let inv = 1.0 / e_t;
            let g = (-x * 0.5 * (e_t + inv)).exp() * 0.5 * (up + down);
            sum += g;
            if x * 0.5 * (e_t - inv) > nu && g <= 1e-18 * sum {
                break;
            }
        }
        (self.scale * sum).min(1.0)
    }
}

/// Γ(ν) for ν > 0 by Lanczos' approximation (g = 7, nine coefficients; relative error about
/// 1e-15), with the reflection formula below ½.
fn gamma(nu: f64) -> f64 {
    const G: f64 = 7.0;
    #[allow(clippy::excessive_precision)] // the published digits
    const C: [f64; 9] = [
        0.999_999_999_999_809_93,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_13,
        -176.615_029_162_140_59,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_571_6e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if nu < 0.5 {
        return PI / ((PI * nu).sin() * gamma(1.0 - nu));
    }
    let z = nu - 1.0;
    let mut a = C[0];
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (z + i as f64);
    }
    let t = z + G + 0.5;
    (TAU).sqrt() * t.powf(z + 0.5) * (-t).exp() * a
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The closed forms of the half-integer orders: K_½ gives e^−x (w = 1), K_3/2 gives
    /// (1 + x)e^−x (w = 3).
    #[test]
    fn half_integer_orders_are_closed_forms() {
        for x in [1e-6, 0.01, 0.3, 1.0, 2.5, 10.0, 40.0] {
            assert_relative_eq!(isotropic(x, 0.5), (-x).exp(), max_relative = 1e-13);
            assert_relative_eq!(isotropic(x, 1.5), (1.0 + x) * (-x).exp(), max_relative = 1e-13);
        }
    }

    /// w = 2: x K_1(x), against K_1(1) = 0.601907230197234575 and K_1(2) =
    /// 0.139865881816522427 (Abramowitz and Stegun, table 9.8), and the limit 1 at x → 0.
    #[test]
    fn iso_roads_are_x_k1() {
        assert_relative_eq!(isotropic(1.0, 1.0), 0.601_907_230_197_234_6, max_relative = 1e-14);
        assert_relative_eq!(isotropic(2.0, 1.0), 2.0 * 0.139_865_881_816_522_43, max_relative = 1e-14);
        assert_relative_eq!(isotropic(1e-9, 1.0), 1.0, max_relative = 1e-12);
        assert_relative_eq!(gamma(0.5), PI.sqrt(), max_relative = 1e-14);
        assert_relative_eq!(gamma(2.5), 0.75 * PI.sqrt(), max_relative = 1e-14);
    }

    /// The definition: the ratio of the two sections of Φ(κ) = κ^−(w+1), integrated
    /// numerically in k_y, for a non-integer w.
    #[test]
    fn isotropic_is_the_ratio_of_the_sections() {
        let (w, k, b) = (2.4f64, 2.0, 0.7);
        let phi = |ky: f64| (k * k + ky * ky).powf(-(w + 1.0) / 2.0);
        let (mut cross, mut direct) = (0.0, 0.0);
        // Simpson on ky = k sinh s, s in [0, 10] (at least four nodes per period of the
        // cosine), the direct section's tail beyond in closed form
        let (n, s_max) = (400_000, 10.0f64);
        let h = s_max / n as f64;
        for i in 0..=n {
            let s = i as f64 * h;
            let ky = k * s.sinh();
            let weight = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let g = phi(ky) * k * s.cosh() * weight;
            cross += g * (ky * b).cos();
            direct += g;
        }
        let end = k * s_max.sinh();
        let (cross, direct) = (cross * h / 3.0, direct * h / 3.0 + end.powf(-w) / w);
        assert_relative_eq!(isotropic(k * b, w / 2.0), cross / direct, max_relative = 1e-8);
        assert_relative_eq!(Coherence::Isotropic.gamma(k / TAU, b, w), isotropic(k * b, w / 2.0), max_relative = 1e-15);
    }
}
