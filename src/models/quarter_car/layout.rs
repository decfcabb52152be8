//! The quarter car with a general suspension layout ([`crate::models::network`]): the
//! chapter's equations 10.19–10.28 with the suspension term k − bΩ² + icΩ replaced by the
//! network's dynamic stiffness S(iΩ) = iΩ·Y(iΩ).
//!
//! With S(s) = N(s)/D(s) (polynomials), det(s²M + …) of 10.32 becomes
//! P(s) = D(s)(m_s m_n s⁴ + m_s p s²) + N(s)(M s² + p), M = m_s + m_n, whose roots are the
//! modes (the network's internal states add roots to the car's two modes), and with road
//! velocity as input the responses are B(s)/P(s) with B = p s N (body acceleration),
//! p s (m_s m_n s² D + M N) (tyre load) and −p m_s s D (travel). Their controllable canonical
//! realisation, in the time scale of the wheel-hop frequency ω₀ = √(p/m_n) so that its
//! coefficients are of order one, gives the modes (faer) and, with the Wk cascade appended,
//! the exact w = 2 variances (Lyapunov).

use super::{Gains, Peak, PeakWorkspace, Response};
use crate::models::ModelError;
use crate::models::network::{ELEMENTS, Network};
use crate::numeric::eig::{DampedMode, EigenWorkspace, damped_modes};
use crate::numeric::poly::{POLY_CAP, Poly};
use crate::numeric::state_space::{CovarianceWorkspace, MAX_STATES, StateSpace};
use nalgebra::Complex;
use std::f64::consts::TAU;

/// A quarter car whose suspension is a network.
#[derive(Clone, Debug)]
pub struct LayoutCar<'a> {
    /// Sprung mass \[kg\].
    pub m_s: f64,
    /// Unsprung mass \[kg\].
    pub m_n: f64,
    /// Tyre stiffness [N/m].
    pub p: f64,
    /// The suspension layout.
    pub network: &'a Network,
    /// Element values, indexed like [`ELEMENTS`].
    pub values: [f64; ELEMENTS.len()],
}

/// The roots of a layout car's characteristic polynomial P = lead·∏(s − λ_k).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CharacteristicRoots {
    /// The roots (complex ones in exact conjugate pairs) [1/s].
    pub roots: [Complex<f64>; POLY_CAP],
    /// Bounds on their relative errors.
    pub accuracy: [f64; POLY_CAP],
    /// Number of roots (the degree of P).
    pub n: usize,
    /// Leading coefficient of P.
    pub lead: f64,
}

/// Variances of the responses to white road velocity of two-sided intensity q.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutVariances {
    /// Body acceleration [m²/s⁴].
    pub body_acc: f64,
    /// Wk-weighted body acceleration [m²/s⁴] (NaN when not asked for).
    pub body_acc_wk: f64,
    /// Tyre load \[N²\].
    pub tyre_load: f64,
    /// Travel \[m²\].
    pub travel: f64,
}

impl<'a> LayoutCar<'a> {
    /// Validates and builds the car.
    pub fn new(
        m_s: f64,
        m_n: f64,
        p: f64,
        network: &'a Network,
        values: [f64; ELEMENTS.len()],
    ) -> Result<Self, ModelError> {
        use crate::models::positive;
        network.check_values(&values)?;
        Ok(Self { m_s: positive("m_s", m_s)?, m_n: positive("m_n", m_n)?, p: positive("p", p)?, network, values })
    }

    fn total_mass(&self) -> f64 {
        self.m_s + self.m_n
    }

    /// The complex gains at Ω [rad/s], as [`super::QuarterCar::gains`].
    pub fn gains(&self, omega: f64) -> Gains {
        let x = omega * omega;
        let s = self.network.dynamic_stiffness(&self.values, omega);
        let det = (s - self.m_s * x) * (s + self.p - self.m_n * x) - s * s;
        let z = s * self.p / det;
        let y = (s - self.m_s * x) * self.p / det;
        Gains { z, y, tyre_load: Complex::new(1.0, 0.0) - y, travel: z - y, body_acc: -z * x }
    }

    /// Modulus of a response at f \[Hz\].
    pub fn response(&self, response: Response, f: f64) -> f64 {
        let g = self.gains(TAU * f);
        match response {
            Response::BodyAcc => g.body_acc.norm(),
            Response::TyreLoad => g.tyre_load.norm(),
        }
    }

    /// The continuous maximum of a response over the workspace's band, searched near each
    /// of the car's modes `roots` (from [`Self::characteristic_roots`]) as well as by the scan.
    pub fn peak(&self, response: Response, roots: &CharacteristicRoots, ws: &mut PeakWorkspace) -> Peak {
        // an undamped mode (put on the imaginary axis) in the band: an infinite peak
        let (lo, hi) = ws.band();
        let in_band = |p: &&Complex<f64>| p.re == 0.0 && p.im > 0.0 && (lo..=hi).contains(&(p.im / TAU));
        if let Some(p) = roots.roots[..roots.n].iter().find(in_band) {
            return Peak { value: f64::INFINITY, f: p.im / TAU };
        }
        let mut modes = [(0.0, 1.0); POLY_CAP];
        let mut n = 0;
        for p in roots.roots[..roots.n].iter().filter(|p| p.im > 0.0) {
            modes[n] = (p.im / TAU, -p.re / p.norm());
            n += 1;
        }
        ws.continuous_max_near(|f| self.response(response, f), &modes[..n])
    }

    /// Wheel-hop angular frequency ω₀ = √(p/m_n), the realisation's time scale [rad/s].
    fn omega0(&self) -> f64 {
        (self.p / self.m_n).sqrt()
    }

    /// P(s) and the numerators of body acceleration, tyre load and travel (ascending
    /// coefficients in s).
    pub fn polynomials(&self) -> (Poly, [Poly; 3]) {
        let (n, d) = self.network.stiffness_polynomials(&self.values);
        let (ms, mn, p, mt) = (self.m_s, self.m_n, self.p, self.total_mass());
        let car = Poly::new(&[0.0, 0.0, ms * p, 0.0, ms * mn]);
        let big_p = d.mul(&car).add(&n.mul(&Poly::new(&[p, 0.0, mt])));
        let ps = Poly::new(&[0.0, p]);
        let acc = n.mul(&ps);
        let tyre = d.mul(&Poly::new(&[0.0, 0.0, ms * mn])).add(&n.mul(&Poly::new(&[mt]))).mul(&ps);
        let travel = d.mul(&Poly::new(&[0.0, -p * ms]));
        (big_p, [acc, tyre, travel])
    }

    /// The squared moduli of the responses to road displacement as real polynomials in
    /// X = Ω², for quadrature: body acceleration, tyre load [N/m] and travel, each
    /// Ω²|B(iΩ)|²/|P(iΩ)|² (the responses to road velocity, times Ω²). One division per
    /// frequency and no complex arithmetic, where [`gains`](Self::gains) walks the network.
    pub fn spectrum(&self) -> LayoutSpectrum {
        let (big_p, [acc, tyre, travel]) = self.polynomials();
        LayoutSpectrum { p: Split::of(&big_p), responses: [&acc, &tyre, &travel].map(Split::of) }
    }

    /// The controllable canonical realisation of 1/P in the scaled time τ = ω₀t (so that
    /// ds = ω₀ dσ), with the output rows of the three responses; `None` when P has degree
    /// above the state capacity or a vanishing leading coefficient.
    fn realisation(&self) -> Option<(StateSpace, [[f64; MAX_STATES]; 3])> {
        let (big_p, outputs) = self.polynomials();
        let w0 = self.omega0();
        let n = big_p.coeffs().len() - 1;
        if n == 0 || n + 8 > MAX_STATES {
            return None;
        }
        let scale = |p: &Poly| {
            let mut c = [0.0; POLY_CAP];
            for (j, (out, v)) in c.iter_mut().zip(p.coeffs()).enumerate() {
                *out = v * w0.powi(j as i32);
            }
            c
        };
        let a = scale(&big_p);
        let lead = a[n];
        if !(lead.is_finite() && lead != 0.0) {
            return None;
        }
        let mut sys = StateSpace::new(n);
        for i in 0..n - 1 {
            sys.a[i][i + 1] = 1.0;
        }
        for (j, aj) in a.iter().enumerate().take(n) {
            sys.a[n - 1][j] = -aj / lead;
        }
        sys.b[n - 1] = 1.0;
        let mut rows = [[0.0; MAX_STATES]; 3];
        for (row, numerator) in rows.iter_mut().zip(&outputs) {
            for (j, v) in scale(numerator).iter().enumerate().take(n) {
                row[j] = v / lead;
            }
        }
        Some((sys, rows))
    }

    /// Loads the realisation's state matrix (in real time: A·ω₀) into `ws`, resized when
    /// needed, and solves its eigenproblem; returns the number of states.
    fn solve(&self, ws: &mut EigenWorkspace) -> Result<usize, ModelError> {
        let (sys, _) = self.realisation().ok_or(ModelError::Numerical("the layout's realisation is too large"))?;
        let n = sys.n;
        if ws.dim() != n {
            *ws = EigenWorkspace::new(n);
        }
        let w0 = self.omega0();
        for i in 0..n {
            for j in 0..n {
                ws.set(i, j, sys.a[i][j] * w0);
            }
        }
        ws.solve().map_err(|_| ModelError::Numerical("eigensolver did not converge"))?;
        Ok(n)
    }

    /// The modes of the car with its network, ordered by ω (the network's internal states
    /// add modes to the car's two; the first two are reported as the car's).
    pub fn damped_modes(&self, ws: &mut EigenWorkspace, out: &mut [DampedMode]) -> Result<usize, ModelError> {
        self.solve(ws)?;
        Ok(damped_modes(ws, out))
    }

    /// Every root of the characteristic polynomial P (the car's two modes and the network's
    /// internal ones), from the realisation's eigenvalues, with bounds on their relative
    /// errors ([`crate::numeric::roots::bound`] on P scaled to ω₀). A root with ζ below
    /// 1e-12 is put on the imaginary axis: an undamped mode. `ws` keeps the solved
    /// eigenproblem, so [`damped_modes`] can read the same modes from it without a second
    /// solve.
    pub fn characteristic_roots(&self, ws: &mut EigenWorkspace) -> Result<CharacteristicRoots, ModelError> {
        let (big_p, _) = self.polynomials();
        let n = self.solve(ws)?;
        let w0 = self.omega0();
        let mut scaled = [0.0; POLY_CAP];
        for (j, (out, v)) in scaled.iter_mut().zip(big_p.coeffs()).enumerate() {
            *out = v * w0.powi(j as i32);
        }
        let mut out = CharacteristicRoots {
            roots: [Complex::new(0.0, 0.0); POLY_CAP],
            accuracy: [0.0; POLY_CAP],
            n,
            lead: big_p.coeffs()[n],
        };
        for i in 0..n {
            let mut p = ws.value(i);
            if -p.re <= 1e-12 * p.norm() {
                p.re = 0.0;
            }
            out.roots[i] = p;
            out.accuracy[i] = crate::numeric::roots::bound(&scaled[..=n], p / w0).max(4.0 * f64::EPSILON);
        }
        Ok(out)
    }

    /// |Z/Y| of a mode μ: from the body's equation, Z/Y = S(μ)/(m_s μ² + S(μ)).
    pub fn shape(&self, mu: Complex<f64>) -> f64 {
        let s = mu * self.network.admittance(&self.values, mu);
        (s / (mu * mu * self.m_s + s)).norm()
    }

    /// Exact variances for white road velocity of two-sided intensity `q` (= 2π²Bu for
    /// w = 2), the Wk-weighted one when `with_wk`.
    pub fn variances(
        &self,
        q: f64,
        with_wk: bool,
        ws: &mut CovarianceWorkspace,
    ) -> Result<LayoutVariances, ModelError> {
        let (mut sys, [acc, tyre, travel]) =
            self.realisation().ok_or(ModelError::Numerical("the layout's realisation is too large"))?;
        let w0 = self.omega0();
        let wk = with_wk.then(|| crate::road::iso2631::append_wk(&mut sys, &acc, w0));
        ws.solve(&sys, q).map_err(super::exact::unstable)?;
        let n = sys.n;
        // σ² = ω₀ · (variance in the scaled time), since ∫|H(iω)|²dω = ω₀ ∫|H̃(iν)|²dν
        let v = |row: &[f64; MAX_STATES]| w0 * ws.variance(row, n);
        Ok(LayoutVariances {
            body_acc: v(&acc),
            body_acc_wk: wk.as_ref().map_or(f64::NAN, v),
            tyre_load: v(&tyre),
            travel: v(&travel),
        })
    }
}

/// A real polynomial a(s) split for evaluation on the imaginary axis:
/// a(iΩ) = E(X) + iΩ O(X) with X = Ω², so |a(iΩ)|² = E² + X O².
#[derive(Clone, Copy, Debug, PartialEq)]
struct Split {
    even: Poly,
    odd: Poly,
}

impl Split {
    fn of(a: &Poly) -> Self {
        // a_j (iΩ)^j: the even powers give (−X)^(j/2), the odd ones iΩ (−X)^((j−1)/2)
        let a = a.coeffs();
        let half = |first: usize| {
            let mut c = [0.0; POLY_CAP / 2];
            let mut len = 0;
            for (k, v) in a.iter().skip(first).step_by(2).enumerate() {
                c[k] = if k.is_multiple_of(2) { *v } else { -v };
                len = k + 1;
            }
            Poly::new(&c[..len.max(1)])
        };
        Self { even: half(0), odd: half(1) }
    }

    fn norm_sqr(&self, x: f64) -> f64 {
        let e = crate::numeric::poly::eval(self.even.coeffs(), x);
        let o = crate::numeric::poly::eval(self.odd.coeffs(), x);
        e * e + x * o * o
    }
}

/// The responses of a [`LayoutCar`] as ratios of real polynomials ([`LayoutCar::spectrum`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutSpectrum {
    p: Split,
    responses: [Split; 3],
}

impl LayoutSpectrum {
    /// |body acceleration/H|² [1/s⁴], |tyre load/H|² [N²/m²] and |travel/H|² at Ω [rad/s].
    pub fn squared_gains(&self, omega: f64) -> [f64; 3] {
        let x = omega * omega;
        let scale = x / self.p.norm_sqr(x);
        self.responses.each_ref().map(|b| b.norm_sqr(x) * scale)
    }
}

#[cfg(test)]
mod tests;
