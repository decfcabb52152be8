//! The quarter (full) car with inerter, Guiggiani sections 10.2–10.3 (Fig. 10.4).
//!
//! Coordinates: body z and wheel hop y \[m\], positive up, from static equilibrium; road input
//! h(t) = H e^{iΩt}. The whole car's sprung mass m_s \[kg\] rides on the suspension stiffness k
//! [N/m], damping c [N s/m] and inertance b \[kg\] of all its corners together, over the wheel
//! mass m_n \[kg\] and the tyre stiffness p [N/m] (tyre damping neglected):
//!
//! ```text
//! M = [m_s + b   −b    ]   C = [ c  −c]   K = [ k   −k  ]        (10.13–10.15)
//!     [ −b     m_n + b ]       [−c   c]       [−k  k + p]
//! ```
//!
//! With k_b = k − bΩ² (the inerter as a frequency-dependent spring softener, 10.2.1):
//! G_z = Z/H = p(k_b + icΩ)/(d + icΩe) (10.20), G_y = Y/H = p(k_b − m_sΩ² + icΩ)/(d + icΩe)
//! (10.21), d and e of 10.22, the tyre-load gain N/(pH) = 1 − G_y (10.28), the travel gain
//! (Z − Y)/H = p m_s Ω²/(d + icΩe) and the body acceleration z̈/H = −Ω² G_z (the book plots
//! its amplitude Ω²|G_z|). c = +∞ is the stuck damper of section 10.2.2.2.

#[cfg(test)]
mod dense_tests;
mod exact;
pub mod kernel;
pub(crate) mod labels;
mod layout;
mod modes;
mod peaks;
mod point;
mod resolve;
mod road;
mod road_layout;
#[cfg(test)]
mod road_tests;
pub mod spec;

pub use exact::{
    QuarterCarVariances, quarter_car_system, quarter_car_variances, quarter_car_variances_closed,
    quarter_car_variances_lyapunov,
};
pub use layout::{CharacteristicRoots, LayoutCar, LayoutSpectrum, LayoutVariances};
pub use modes::{QuarterCarModes, characteristic_polynomial};
pub use peaks::{Peak, PeakWorkspace, Response};
pub use point::{Quarter, QuarterCarPoints};
pub use road::QuarterCarRms;
pub use road_layout::{AGREE, ALL_CORNERS, LayoutOptimum, SEARCH, box_starts};

/// The quarter car as the engine, the validator and the listing see it.
pub const SPEC: super::ModelSpec = super::ModelSpec {
    name: "quarter_car",
    doc: "the whole car as a quarter car with inerter (Fig. 10.4), any layout (10.4)",
    inputs: spec::INPUTS,
    outputs: spec::OUTPUTS,
    frf: spec::FRF,
    road: Ok(()),
    exact: Ok(()),
    labels: Some(labels::LAYOUTS),
    named: None,
    part_points: 1 << 20,
    headline: &["rms_body_acc_wk", "dlc", "peak_tyre_load"],
    resolve: resolve::resolve,
    check_car: |v| point::car(v).map(|_| ()),
};

use super::{ModelError, damping, non_negative, positive};
use crate::numeric::poly::{eval_with_derivative, quadratic_roots};
use nalgebra::{Complex, Matrix2};

/// A quarter (full) car. Build it with [`QuarterCar::new`], which validates the parameters;
/// every method assumes valid parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarterCar {
    /// Sprung mass m_s \[kg\] (the whole car's, section 10.2).
    pub m_s: f64,
    /// Unsprung mass m_n \[kg\].
    pub m_n: f64,
    /// Suspension stiffness k [N/m].
    pub k: f64,
    /// Damping coefficient c [N s/m]; `f64::INFINITY` is the stuck damper.
    pub c: f64,
    /// Inertance b \[kg\] of the inerter (eq. 10.1), 0 without one.
    pub b: f64,
    /// Tyre vertical stiffness p [N/m].
    pub p: f64,
}

/// Complex gains at one angular frequency Ω, all per unit road amplitude H.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// G_z = Z/H, body displacement (10.20) [-].
    pub z: Complex<f64>,
    /// G_y = Y/H, wheel hop (10.21) [-].
    pub y: Complex<f64>,
    /// N/(pH), dynamic tyre load over the static tyre-spring force (10.28) [-].
    pub tyre_load: Complex<f64>,
    /// (Z − Y)/H, suspension travel [-].
    pub travel: Complex<f64>,
    /// z̈/H = −Ω² G_z, body acceleration; its modulus is the book's Ω² Z/H [1/s²].
    pub body_acc: Complex<f64>,
}

/// Squared gain moduli at one Ω, the integrands of the road statistics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SquaredGains {
    /// |z̈/H|² [1/s⁴].
    pub body_acc: f64,
    /// |N/H|² = p²|N/(pH)|² [N²/m²].
    pub tyre_load: f64,
    /// |(Z − Y)/H|² [-].
    pub travel: f64,
}

/// A point where every comfort (or road-holding) curve passes whatever c is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedPoint {
    /// Angular frequency Ω [rad/s].
    pub omega: f64,
    /// The gain there, Ω²|G_z| [1/s²] or N/(pH) [-].
    pub gain: f64,
}

/// The fixed points O, A, B, C of the comfort curves Ω²|G_z| (Fig. 10.7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComfortFixedPoints {
    /// O: Ω = 0, gain 0.
    pub o: FixedPoint,
    /// A: smaller root of (m_s m_n + 2Mb)X² − (p m_s + 2Mk + 2pb)X + 2pk = 0, X = Ω².
    pub a: FixedPoint,
    /// B: Ω² = p/m_n (the wheel on its tyre alone), whatever b.
    pub b: FixedPoint,
    /// C: larger root of the quadratic of A.
    pub c: FixedPoint,
}

/// The fixed points O, Â, B̂ of the road-holding curves N/(pH) (Fig. 10.10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadHoldingFixedPoints {
    /// O: Ω = 0, gain 0.
    pub o: FixedPoint,
    /// Â: smaller root of the road-holding fixed-point quadratic.
    pub a: FixedPoint,
    /// B̂: larger root.
    pub b: FixedPoint,
}

impl QuarterCar {
    /// Validates and builds a quarter car: m_s, m_n, k, p finite and > 0; b finite and ≥ 0;
    /// c ≥ 0 or +∞.
    pub fn new(m_s: f64, m_n: f64, k: f64, c: f64, b: f64, p: f64) -> Result<Self, ModelError> {
        Ok(Self {
            m_s: positive("m_s", m_s)?,
            m_n: positive("m_n", m_n)?,
            k: positive("k", k)?,
            c: damping("c", c)?,
            b: non_negative("b", b)?,
            p: positive("p", p)?,
        })
    }

    /// The same car with another damping coefficient.
    pub fn with_c(self, c: f64) -> Self {
        Self { c, ..self }
    }

    /// Total mass m_s + m_n \[kg\].
    pub fn total_mass(&self) -> f64 {
        self.m_s + self.m_n
    }

    /// Whether the damper is stuck (c = ∞).
    pub fn stuck(&self) -> bool {
        self.c == f64::INFINITY
    }

    /// Mass matrix M = M_m + M_b (10.13) \[kg\].
    pub fn mass_matrix(&self) -> Matrix2<f64> {
        Matrix2::new(self.m_s + self.b, -self.b, -self.b, self.m_n + self.b)
    }

    /// Damping matrix C (10.14) [N s/m].
    pub fn damping_matrix(&self) -> Matrix2<f64> {
        Matrix2::new(self.c, -self.c, -self.c, self.c)
    }

    /// Stiffness matrix K = K_k + K_p (10.15) [N/m].
    pub fn stiffness_matrix(&self) -> Matrix2<f64> {
        Matrix2::new(self.k, -self.k, -self.k, self.k + self.p)
    }

    /// d(Ω²) of 10.22 with the inerter: m_s m_n X² − ((p + k_b) m_s + k_b m_n) X + p k_b, X = Ω².
    fn d(&self, x: f64) -> f64 {
        let kb = self.k - self.b * x;
        self.m_s * self.m_n * x * x - ((self.p + kb) * self.m_s + kb * self.m_n) * x + self.p * kb
    }

    /// e(Ω²) of 10.22: p − (m_s + m_n) X.
    fn e(&self, x: f64) -> f64 {
        self.p - self.total_mass() * x
    }

    /// The complex gains at angular frequency Ω [rad/s] (10.20, 10.21, 10.28).
    pub fn gains(&self, omega: f64) -> Gains {
        let x = omega * omega;
        let mt = self.total_mass();
        if self.stuck() {
            // m_s and m_n move together on the tyre spring (Fig. 10.6).
            let g = Complex::new(self.p / (self.p - mt * x), 0.0);
            return Gains {
                z: g,
                y: g,
                tyre_load: Complex::new(1.0, 0.0) - g,
                travel: Complex::new(0.0, 0.0),
                body_acc: -g * x,
            };
        }
        let kb = self.k - self.b * x;
        let den = Complex::new(self.d(x), self.c * omega * self.e(x));
        let susp = Complex::new(kb, self.c * omega);
        let z = susp * self.p / den;
        let y = Complex::new(kb - self.m_s * x, self.c * omega) * self.p / den;
        let tyre_load = (Complex::new(self.m_s * self.m_n * x * x, 0.0) - susp * (mt * x)) / den;
        let travel = Complex::new(self.p * self.m_s * x, 0.0) / den;
        Gains { z, y, tyre_load, travel, body_acc: -z * x }
    }

    /// |z̈/H|², |N/H|² and |(Z − Y)/H|² at Ω² = `x` as ratios of real polynomials (10.24,
    /// 10.28), the form the quadrature kernels use. Finite c only.
    pub fn squared_gains(&self, x: f64) -> SquaredGains {
        let kb = self.k - self.b * x;
        let mt = self.total_mass();
        let c2x = self.c * self.c * x;
        let (d, e) = (self.d(x), self.e(x));
        let inv = 1.0 / (d * d + c2x * e * e);
        let p2x2 = self.p * self.p * x * x;
        let t = self.m_s * self.m_n * x - kb * mt;
        SquaredGains {
            body_acc: p2x2 * (kb * kb + c2x) * inv,
            tyre_load: p2x2 * (t * t + c2x * mt * mt) * inv,
            travel: p2x2 * self.m_s * self.m_s * inv,
        }
    }

    /// Undamped natural angular frequencies ω_u1 < ω_u2 [rad/s], exact (10.37; the roots of
    /// 10.36 with its last term corrected to p(k − bω²), see the errata).
    pub fn undamped_omegas(&self) -> [f64; 2] {
        let (ms, mn, k, b, p) = (self.m_s, self.m_n, self.k, self.b, self.p);
        let mt = ms + mn;
        let a = ms * mn + b * mt;
        let (x1, x2) = quadratic_roots(a, -(k * mt + (b + ms) * p), k * p)
            .expect("a symmetric positive-definite pair has real eigenvalues");
        [x1.sqrt(), x2.sqrt()]
    }

    /// Approximate undamped angular frequencies (10.39): ω_u1² ≈ kp/((p + k) m_s) and
    /// ω_u2² ≈ (p + k)/(m_n + b) (the inerter adds to the wheel's mass when the body is
    /// still; with b = 0 this is the book's formula) [rad/s].
    pub fn undamped_omegas_approx(&self) -> [f64; 2] {
        let (k, p) = (self.k, self.p);
        [(k * p / ((p + k) * self.m_s)).sqrt(), ((p + k) / (self.m_n + self.b)).sqrt()]
    }

    /// Undamped mode shapes: Z/Y of mode 1 and Y/Z of mode 2 (the book's z = 8.9 y and
    /// z = −y/89 for the Fig. 10.7 car) [-].
    pub fn undamped_shapes(&self) -> [f64; 2] {
        let [w1, w2] = self.undamped_omegas();
        // first row of (K − ω²M) x = 0: (k − ω²(m_s + b)) Z + (bω² − k) Y = 0
        let ratio = |w: f64| (self.k - self.b * w * w) / (self.k - w * w * (self.m_s + self.b));
        [ratio(w1), 1.0 / ratio(w2)]
    }

    /// Stuck-damper angular frequency ω_c = √(p/(m_s + m_n)) (10.41) [rad/s].
    pub fn stuck_omega(&self) -> f64 {
        (self.p / self.total_mass()).sqrt()
    }

    /// Optimal damping for comfort c_opt = √(m_s k/2) √((p + 2k)/p) (10.43) [N s/m]: the
    /// m_n → 0 limit of the horizontal tangent at A.
    pub fn c_opt(&self) -> f64 {
        c_opt(self.m_s, self.k, self.p)
    }

    /// Fixed points of the comfort curves Ω²|G_z| (Fig. 10.7).
    pub fn comfort_fixed_points(&self) -> ComfortFixedPoints {
        let (ms, mn, k, b, p) = (self.m_s, self.m_n, self.k, self.b, self.p);
        let mt = ms + mn;
        let roots = quadratic_roots(ms * mn + 2.0 * mt * b, -(p * ms + 2.0 * mt * k + 2.0 * p * b), 2.0 * p * k);
        let (xa, xc) = roots.unwrap_or((f64::NAN, f64::NAN));
        let point = |x: f64| FixedPoint { omega: x.sqrt(), gain: self.undamped_comfort_gain(x) };
        ComfortFixedPoints { o: FixedPoint { omega: 0.0, gain: 0.0 }, a: point(xa), b: point(p / mn), c: point(xc) }
    }

    /// Fixed points of the road-holding curves N/(pH) (Fig. 10.10).
    pub fn road_holding_fixed_points(&self) -> RoadHoldingFixedPoints {
        let (ms, mn, k, b, p) = (self.m_s, self.m_n, self.k, self.b, self.p);
        let mt = ms + mn;
        let a2 = -2.0 * mt * ms * mn - 2.0 * b * mt * mt;
        let a1 = ms * mn * p + mt * p * ms + 2.0 * k * mt * mt + 2.0 * mt * p * b;
        let (xa, xb) = quadratic_roots(a2, a1, -2.0 * mt * p * k).unwrap_or((f64::NAN, f64::NAN));
        let point = |x: f64| FixedPoint { omega: x.sqrt(), gain: self.with_c(0.0).gains(x.sqrt()).tyre_load.norm() };
        RoadHoldingFixedPoints { o: FixedPoint { omega: 0.0, gain: 0.0 }, a: point(xa), b: point(xb) }
    }

    fn undamped_comfort_gain(&self, x: f64) -> f64 {
        x * self.p * (self.k - self.b * x).abs() / self.d(x).abs()
    }

    /// The damping that makes the tangent of Ω²|G_z| at the fixed point A exactly
    /// horizontal: eq. 10.42 solved without the m_n → 0 limit that gives 10.43 [N s/m].
    ///
    /// Writing Ω⁴|G_z|² = (N_A + c² N_B)/(D_C + c² D_E) in X = Ω², and using that the ratio
    /// is c-independent at A (g₀ = N_A/D_C = N_B/D_E), the condition ∂/∂X = 0 factors as
    /// (D_C + c² D_E)(α + c² β) = 0 with α = N_A' − g₀D_C', β = N_B' − g₀D_E', so
    /// c² = −α/β. `Undefined` when no positive c achieves it.
    pub fn c_tangent(&self) -> Result<f64, ModelError> {
        let x = self.comfort_fixed_points().a.omega.powi(2);
        self.horizontal_tangent_damping(x, ComfortTerms)
            .ok_or(ModelError::Undefined("no damping gives a horizontal tangent at A"))
    }

    /// The damping that makes the road-holding curve N/(pH) horizontal at B̂ [N s/m]: where
    /// the minimax road-holding damper sits when its peak lies on B̂ (errata).
    pub fn c_tangent_road_holding(&self) -> Option<f64> {
        let x = self.road_holding_fixed_points().b.omega.powi(2);
        self.horizontal_tangent_damping(x, RoadTerms)
    }

    fn horizontal_tangent_damping(&self, x: f64, terms: impl GainTerms) -> Option<f64> {
        let [na, nb, dc, de] = terms.polys(self);
        let (na, na1) = eval_with_derivative(&na, x);
        let (_, nb1) = eval_with_derivative(&nb, x);
        let (dc, dc1) = eval_with_derivative(&dc, x);
        let (_, de1) = eval_with_derivative(&de, x);
        let g0 = na / dc;
        let (alpha, beta) = (na1 - g0 * dc1, nb1 - g0 * de1);
        let c2 = -alpha / beta;
        (c2.is_finite() && c2 > 0.0).then(|| c2.sqrt())
    }
}

/// c_opt = √(m_s k/2) √((p + 2k)/p) (10.43) [N s/m], for resolving c/c_opt before a car exists.
pub fn c_opt(m_s: f64, k: f64, p: f64) -> f64 {
    (m_s * k / 2.0).sqrt() * ((p + 2.0 * k) / p).sqrt()
}

/// Coefficients (ascending in X = Ω²) of the four polynomials of a squared gain written as
/// (N_A + c² N_B)/(D_C + c² D_E).
trait GainTerms {
    fn polys(&self, car: &QuarterCar) -> [[f64; 9]; 4];
}

/// d(X) and e(X) as coefficient arrays.
fn d_e_polys(car: &QuarterCar) -> ([f64; 3], [f64; 2]) {
    let (ms, mn, k, b, p) = (car.m_s, car.m_n, car.k, car.b, car.p);
    let mt = ms + mn;
    // d = ms mn X² − (p ms + (k − bX) M) X + p (k − bX)
    let d = [p * k, -(p * ms + k * mt) - p * b, ms * mn + b * mt];
    let e = [p, -mt];
    (d, e)
}

fn square_into(src: &[f64], out: &mut [f64]) {
    crate::numeric::poly::mul_into(src, src, &mut out[..2 * src.len() - 1]);
}

struct ComfortTerms;

impl GainTerms for ComfortTerms {
    /// Ω⁴|G_z|² = p²X²(k_b² + c²X)/(d² + c²X e²).
    fn polys(&self, car: &QuarterCar) -> [[f64; 9]; 4] {
        let (d, e) = d_e_polys(car);
        let p2 = car.p * car.p;
        let mut out = [[0.0; 9]; 4];
        let kb = [car.k, -car.b];
        let mut kb2 = [0.0; 3];
        square_into(&kb, &mut kb2);
        for (i, v) in kb2.iter().enumerate() {
            out[0][i + 2] = p2 * v;
        }
        out[1][3] = p2;
        square_into(&d, &mut out[2]);
        let mut e2 = [0.0; 3];
        square_into(&e, &mut e2);
        out[3][1..4].copy_from_slice(&e2);
        out
    }
}

struct RoadTerms;

impl GainTerms for RoadTerms {
    /// |N/(pH)|² = X²[(m_s m_n X − k_b M)² + c²X M²]/(d² + c²X e²).
    fn polys(&self, car: &QuarterCar) -> [[f64; 9]; 4] {
        let (d, e) = d_e_polys(car);
        let mt = car.total_mass();
        let mut out = [[0.0; 9]; 4];
        let t = [-car.k * mt, car.m_s * car.m_n + car.b * mt];
        let mut t2 = [0.0; 3];
        square_into(&t, &mut t2);
        out[0][2..5].copy_from_slice(&t2);
        out[1][3] = mt * mt;
        square_into(&d, &mut out[2]);
        let mut e2 = [0.0; 3];
        square_into(&e, &mut e2);
        out[3][1..4].copy_from_slice(&e2);
        out
    }
}

#[cfg(test)]
mod tests;
