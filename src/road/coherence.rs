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

    /// γ at spatial frequency n [cycles/m] between tracks `b` \[m\] apart on a road of
    /// waviness `w` (> 0 for the isotropic model).
    pub fn gamma(self, n: f64, b: f64, w: f64) -> f64 {
        self.kernel(w).gamma(n, b)
    }

    /// The model on a road of waviness `w`, with what does not depend on the frequency
    /// computed once: what a spectrum evaluated at many frequencies holds.
    pub fn kernel(self, w: f64) -> CoherenceKernel<'static> {
        CoherenceKernel {
            model: self,
            isotropic: (self == Self::Isotropic).then(|| Isotropic::new(0.5 * w)),
            table: None,
        }
    }

    /// [`Self::kernel`] reading the isotropic coherence from `table` when it is of the
    /// road's order (a study's tables are built once, [`IsotropicTable`]).
    pub fn kernel_with<'a>(self, w: f64, tables: &'a [IsotropicTable]) -> CoherenceKernel<'a> {
        let table = tables.iter().find(|t| t.nu.to_bits() == (0.5 * w).to_bits());
        CoherenceKernel { table: if self == Self::Isotropic { table } else { None }, ..self.kernel(w) }
    }
}

/// A [`Coherence`] on one road ([`Coherence::kernel`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoherenceKernel<'a> {
    model: Coherence,
    isotropic: Option<Isotropic>,
    table: Option<&'a IsotropicTable>,
}

impl CoherenceKernel<'_> {
    /// γ at spatial frequency n [cycles/m] between tracks `b` \[m\] apart.
    pub fn gamma(&self, n: f64, b: f64) -> f64 {
        match (self.model, &self.isotropic) {
            (Coherence::Identical, _) => 1.0,
            (Coherence::Independent, _) => 0.0,
            (Coherence::Isotropic, Some(k)) => {
                let x = TAU * n * b;
                self.table.and_then(|t| t.eval(x)).unwrap_or_else(|| k.eval(x))
            }
            (Coherence::Isotropic, None) => unreachable!("an isotropic kernel holds its order"),
        }
    }
}

/// Chebyshev nodes per segment of an [`IsotropicTable`] (its interpolants' degree + 1).
const NODES: usize = 24;
/// The table's first segment starts at 2^FIRST and each spans one octave up to 2^LAST.
const FIRST: i32 = -8;
const LAST: i32 = 6;
/// The largest difference from the direct sum a table may have at its checks (γ ≤ 1): the
/// direct sum's own accuracy (its tests hold it to 1e-14 against tabulated Bessel values;
/// the two differ by its rounding noise, up to 4.4e-15 measured for ν = 1).
const TABLE_ATOL: f64 = 1e-14;

/// 2^e exactly, from its exponent bits (for the normal range |e| ≤ 1022), without the
/// multiplications of `powi`: the table reads it at every frequency.
const fn power_of_two(e: i32) -> f64 {
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The isotropic coherence of one order ν tabulated once per study: a Chebyshev interpolant
/// of degree 23 on each octave of x from 2^-8 to 2^6 (γ is analytic there, its nearest
/// singularity at x = 0 three half-widths from an octave's centre, so the interpolants
/// converge as 5.8^-n, to the direct sum's rounding noise here), at a few multiplications
/// per value where the direct sum costs tens of exponentials. Outside the octaves, and when
/// the checks at build time (every segment at points between its nodes, against the direct
/// sum) find a difference above `TABLE_ATOL`, the direct sum answers.
#[derive(Clone, Debug, PartialEq)]
pub struct IsotropicTable {
    nu: f64,
    /// Chebyshev coefficients per octave, c_0 halved.
    coeffs: Vec<[f64; NODES]>,
}

impl IsotropicTable {
    /// The table of order ν > 0; `None` when its checks fail.
    pub fn new(nu: f64) -> Option<Self> {
        let direct = Isotropic::new(nu);
        let mut coeffs = Vec::with_capacity((LAST - FIRST) as usize);
        for octave in FIRST..LAST {
            let (a, b) = (2f64.powi(octave), 2f64.powi(octave + 1));
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            let theta = |j: usize| std::f64::consts::PI * (j as f64 + 0.5) / NODES as f64;
            let values: Vec<f64> = (0..NODES).map(|j| direct.eval(mid + half * theta(j).cos())).collect();
            let mut c = [0.0; NODES];
            for (k, ck) in c.iter_mut().enumerate() {
                let sum: f64 = values.iter().enumerate().map(|(j, v)| v * (k as f64 * theta(j)).cos()).sum();
                *ck = 2.0 / NODES as f64 * sum;
            }
            c[0] *= 0.5;
            coeffs.push(c);
        }
        let table = Self { nu, coeffs };
        // between the nodes, where an interpolant is worst, and at the octaves' ends
        let checks_ok = (FIRST..LAST).all(|octave| {
            (0..=16).all(|i| {
                let x = 2f64.powi(octave) * (1.0 + i as f64 / 16.0);
                table.eval(x).is_some_and(|t| (t - direct.eval(x)).abs() <= TABLE_ATOL)
            })
        });
        checks_ok.then_some(table)
    }

    /// The order ν.
    pub fn order(&self) -> f64 {
        self.nu
    }

    /// γ at x from the octave's interpolant; `None` outside the tabulated octaves.
    pub fn eval(&self, x: f64) -> Option<f64> {
        if !(x >= power_of_two(FIRST) && x <= power_of_two(LAST)) {
            return None;
        }
        // the octave from the exponent bits: x = m 2^e, 1 ≤ m < 2
        let e = ((x.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        let octave = e.min(LAST - 1);
        let a = power_of_two(octave);
        let t = (x - 1.5 * a) / (0.5 * a);
        let c = &self.coeffs[(octave - FIRST) as usize];
        // Clenshaw
        let (mut b1, mut b2) = (0.0, 0.0);
        for &ck in c[1..].iter().rev() {
            let b0 = 2.0 * t * b1 - b2 + ck;
            b2 = b1;
            b1 = b0;
        }
        Some((t * b1 - b2 + c[0]).min(1.0))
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

    /// The exponent-bit power of two is `powi`'s.
    #[test]
    fn powers_of_two_from_the_bits() {
        for e in FIRST - 2..=LAST + 2 {
            assert_eq!(power_of_two(e).to_bits(), 2f64.powi(e).to_bits(), "2^{e}");
        }
    }

    /// The table against the direct sum over its whole range, at 20 000 points spread in
    /// log x, to the direct sum's accuracy (absolute, so 1 − γ, which weights the
    /// antisymmetric and roll terms, too), and the direct sum outside it.
    #[test]
    fn the_table_is_the_direct_sum() {
        for nu in [0.5, 1.0, 1.2, 1.5, 2.0] {
            let table = IsotropicTable::new(nu).expect("the table's checks pass");
            let direct = Isotropic::new(nu);
            for i in 0..20_000 {
                let x = 2f64.powf(FIRST as f64 + (LAST - FIRST) as f64 * i as f64 / 19_999.0);
                let (t, d) = (table.eval(x).unwrap(), direct.eval(x));
                assert!((t - d).abs() <= TABLE_ATOL, "nu {nu}, x {x}: {t} vs {d}");
            }
            assert_eq!(table.eval(1e-3), None);
            assert_eq!(table.eval(65.0), None);
            let kernel = Coherence::Isotropic.kernel_with(2.0 * nu, std::slice::from_ref(&table));
            let (below, inside) = (1e-3 / TAU, 0.3 / TAU);
            let (x_below, x_inside) = (TAU * below, TAU * inside);
            assert_eq!(kernel.gamma(below, 1.0).to_bits(), direct.eval(x_below).to_bits(), "below: the direct sum");
            assert_eq!(
                kernel.gamma(inside, 1.0).to_bits(),
                table.eval(x_inside).unwrap().to_bits(),
                "inside: the table"
            );
        }
    }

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
