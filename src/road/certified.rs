//! The one integration service of the road statistics: every model's response variances
//! σ_r² = ∫ |H_r(2πf)|² S_h(f) df over the study's band come from here, each with an
//! estimated error, so that a variance is either within `[road] rtol` of the exact integral
//! or says it is not.
//!
//! A model describes its responses through [`Spectrum`]: its poles (the damped modes, with
//! their accuracy), the numerators of its responses to road velocity when they are rational,
//! and their squared gains. The service then takes, per response:
//!
//! 1. **exact, w = 2** (white road velocity, a rational response): the closed form of the
//!    partial fractions ([`crate::numeric::rational`]) over the band, the ISO 2631-1 Wk poles
//!    joining the model's for a weighted response; over the full band the model's own exact
//!    value (the Lyapunov equation) when it has one. Accepted when its error estimate is
//!    within `rtol` (it is not when poles nearly coincide);
//! 2. **adaptive quadrature** otherwise (w ≠ 2, the wheelbase delay, or an ill-conditioned
//!    closed form): Gauss–Kronrod in ln f with the first panels cut around each resonance at
//!    offsets of ±ζ, ±3ζ, ±10ζ, ±30ζ (the peak of a mode with damping ζ is about 2ζ wide in
//!    ln f), refined until every variance meets `rtol`; over the full band the range grows by
//!    decades until its power-law tails are negligible;
//! 3. with `method = "quadrature"`, the fixed log grid of `[road] points` (Simpson in ln f)
//!    with the error estimated from the same sum on every other node and from the grid's
//!    resolution of the sharpest mode (Simpson's error for a pole at distance d from the axis
//!    in ln f falls as e^(−πd/h)).
//!
//! An undamped resonance inside the band gives an infinite variance, reported as such.

use super::iso2631::SECTIONS;
use super::quadrature::FrequencyGrid;
use super::{Band, Method};
use super::{RoadPoint, RoadSetup, WeightsOfW};
use crate::numeric::integrate::{AdaptiveWorkspace, relative};
use crate::numeric::rational::{Filter, MAX_POLES, band_integrals_filtered};
use crate::numeric::state_space::CovarianceWorkspace;
use crate::table::ModelError;
use nalgebra::Complex;
use std::f64::consts::{PI, TAU};

type C = Complex<f64>;

/// The fixed grid's weights for one w, as a model's own kernel takes them.
pub type GridWeights = WeightsOfW;

/// Largest number of responses of one model.
pub const MAX_RESPONSES: usize = crate::numeric::integrate::MAX_RESPONSES;

/// Panels an adaptive integral may use before it gives up (15 evaluations each).
pub const MAX_PANELS: usize = 4096;

/// The poles of a model's responses: D(s) = lead·∏(s − λ_k).
#[derive(Clone, Debug)]
pub struct Poles {
    /// The poles, complex ones in exact conjugate pairs.
    pub values: [C; MAX_POLES],
    /// Relative accuracy of each pole.
    pub accuracy: [f64; MAX_POLES],
    /// Number of poles.
    pub n: usize,
    /// Leading coefficient of D.
    pub lead: f64,
}

impl Default for Poles {
    fn default() -> Self {
        Self { values: [C::new(0.0, 0.0); MAX_POLES], accuracy: [0.0; MAX_POLES], n: 0, lead: 1.0 }
    }
}

impl Poles {
    /// Empties the list and sets the leading coefficient.
    pub fn reset(&mut self, lead: f64) {
        self.n = 0;
        self.lead = lead;
    }

    /// Appends a pole.
    ///
    /// # Panics
    /// Beyond [`MAX_POLES`] poles.
    pub fn push(&mut self, pole: C, accuracy: f64) {
        assert!(self.n < MAX_POLES, "more than {MAX_POLES} poles");
        self.values[self.n] = pole;
        self.accuracy[self.n] = accuracy;
        self.n += 1;
    }

    /// The poles.
    pub fn as_slice(&self) -> &[C] {
        &self.values[..self.n]
    }
}

/// A model's responses as the service sees them.
pub trait Spectrum<const N: usize> {
    /// Writes the poles of the responses (the model's modes) into `out`.
    fn poles(&self, out: &mut Poles) -> Result<(), ModelError>;

    /// Whether the responses are rational (then [`Self::velocity_products`] gives them).
    fn rational(&self) -> bool;

    /// N_r(s)N_r(−s) for the numerators N_r of the responses to road velocity, H_r = N_r/D
    /// with D of [`Self::poles`], when every response is rational (`None` otherwise, e.g.
    /// with a delay).
    fn velocity_products(&self, s: C) -> Option<[C; N]>;

    /// |H_r(iΩ)|² per unit road displacement at Ω [rad/s].
    fn squared_gains(&self, omega: f64) -> [f64; N];

    /// A delay τ \[s\] between the model's inputs, whose e^(−iΩτ) makes the integrands
    /// oscillate with period 1/τ in f (the adaptive panels start no wider than half of it).
    fn delay(&self) -> f64 {
        0.0
    }

    /// Exact full-band variances for w = 2 per unit of the road's B u (σ²/(Bu)), with their
    /// relative error estimates, when the model has an exact path of its own (a closed form
    /// or a Lyapunov equation); `None` to use the partial fractions. Only the `wanted` ones
    /// need a value. Asked before [`Self::poles`], which it may not need.
    fn full_band_exact(&self, _wanted: [bool; N], _ws: &mut CovarianceWorkspace) -> Option<([f64; N], [f64; N])> {
        None
    }

    /// The fixed-grid sums Σ q_i f_i^−w |H_r|² of the fine and the every-other-node rule,
    /// when the model has a faster kernel than sampling [`Self::squared_gains`].
    fn grid_sums(
        &self,
        _grid: &FrequencyGrid,
        _weights: &GridWeights,
        _weighted: [bool; N],
    ) -> Option<([f64; N], [f64; N])> {
        None
    }
}

/// Which responses are asked for, and which of them are Wk-weighted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Request<const N: usize> {
    /// Responses computed (the others are NaN).
    pub wanted: [bool; N],
    /// Responses weighted by ISO 2631-1 Wk.
    pub weighted: [bool; N],
}

/// Variances with their estimated absolute errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variances<const N: usize> {
    /// σ² per response (NaN where not asked for, +∞ with an undamped resonance in the band).
    pub value: [f64; N],
    /// Estimated absolute error of each.
    pub error: [f64; N],
}

impl<const N: usize> Variances<N> {
    /// The RMS values.
    pub fn rms(&self) -> [f64; N] {
        self.value.map(f64::sqrt)
    }

    /// The estimated relative error of the least accurate RMS (half that of its variance);
    /// 0 for the infinite and the unrequested ones.
    pub fn rms_error(&self) -> f64 {
        self.value
            .iter()
            .zip(&self.error)
            .filter(|(v, _)| v.is_finite())
            .map(|(v, e)| 0.5 * relative(*e, *v))
            .fold(0.0, f64::max)
    }

    /// Whether a response is infinite (an undamped resonance in the band).
    pub fn any_infinite(&self) -> bool {
        self.value.contains(&f64::INFINITY)
    }
}

/// Per-thread storage of the service.
#[derive(Clone, Debug)]
pub struct RoadWorkspace {
    /// The adaptive integrator's panels.
    pub adaptive: AdaptiveWorkspace,
    /// The model's poles.
    pub poles: Poles,
    /// Lyapunov solves.
    pub exact: CovarianceWorkspace,
    /// The adaptive integrals' first breakpoints.
    breaks: Vec<f64>,
}

impl Default for RoadWorkspace {
    fn default() -> Self {
        Self {
            adaptive: AdaptiveWorkspace::new(MAX_PANELS),
            poles: Poles::default(),
            exact: CovarianceWorkspace::default(),
            breaks: Vec::with_capacity(MAX_PANELS),
        }
    }
}

/// The adaptive integrator's storage, borrowed from the [`RoadWorkspace`].
struct Adaptive<'a> {
    workspace: &'a mut AdaptiveWorkspace,
    breaks: &'a mut Vec<f64>,
}

/// The ISO 2631-1 Wk weighting as a filter of the partial fractions over a band (its four
/// sections' poles, well separated and damped, prepared once per study).
pub(super) fn wk_filter(band: (f64, f64)) -> Filter {
    let sections: Vec<([f64; 3], [f64; 2])> = SECTIONS.iter().map(|sec| (sec.b, sec.a)).collect();
    Filter::new(&sections, band)
}

impl RoadSetup {
    /// The variances of a model's responses on the road of one point (see the module).
    pub fn variances<const N: usize>(
        &self,
        model: &impl Spectrum<N>,
        road: RoadPoint,
        request: Request<N>,
        ws: &mut RoadWorkspace,
    ) -> Result<Variances<N>, ModelError> {
        if self.band == Band::Full && !(road.w > 1.0 && road.w < 5.0) {
            return Err(ModelError::Undefined("the full-band integrals diverge unless 1 < w < 5"));
        }
        let RoadWorkspace { adaptive, poles, exact, breaks } = ws;
        let mut out = Variances { value: [f64::NAN; N], error: [0.0; N] };
        let mut todo = request.wanted;
        let white = super::is_white_velocity(road.w);
        if self.band == Band::Full && white && self.method != Method::Quadrature && model.rational() {
            self.full_band_exact(model, road.psd_scale(), &mut todo, &mut out, exact);
            if !todo.iter().any(|&t| t) {
                return Ok(out);
            }
        }
        model.poles(poles)?;
        if self.undamped_in_band(model, poles, &mut out, &mut todo) {
            return Ok(out);
        }
        if self.method == Method::Quadrature {
            self.fixed_grid(model, road, request.weighted, poles, &todo, &mut out)?;
            return Ok(out);
        }
        let stable = poles.as_slice().iter().all(|p| p.re < 0.0);
        if white && stable {
            self.exact(model, road.psd_scale(), request.weighted, poles, &mut todo, &mut out);
        }
        if todo.iter().any(|&t| t) {
            if self.method == Method::Exact {
                return Err(ModelError::Undefined("the exact path needs w = 2 and a rational model"));
            }
            let integrator = Adaptive { workspace: adaptive, breaks };
            self.adaptive(model, road, request.weighted, poles, &todo, &mut out, integrator);
        }
        Ok(out)
    }

    /// The model's own exact full-band values, where within `rtol`.
    fn full_band_exact<const N: usize>(
        &self,
        model: &impl Spectrum<N>,
        scale: f64,
        todo: &mut [bool; N],
        out: &mut Variances<N>,
        ws: &mut CovarianceWorkspace,
    ) {
        let Some((value, rel)) = model.full_band_exact(*todo, ws) else { return };
        for r in 0..N {
            if todo[r] && value[r].is_finite() && rel[r] <= self.rtol {
                out.value[r] = value[r] * scale;
                out.error[r] = rel[r] * out.value[r].abs();
                todo[r] = false;
            }
        }
    }

    /// Marks the responses that an undamped mode inside the band makes infinite (those that
    /// see it: not identically zero near it); true when nothing is left to integrate.
    fn undamped_in_band<const N: usize>(
        &self,
        model: &impl Spectrum<N>,
        poles: &Poles,
        out: &mut Variances<N>,
        todo: &mut [bool; N],
    ) -> bool {
        let (lo, hi) = self.band_hz();
        for p in poles.as_slice().iter().filter(|p| p.re >= 0.0 && p.im >= 0.0) {
            let w = p.norm();
            if !(lo..=hi).contains(&(w / TAU)) {
                continue;
            }
            let (below, above) = (model.squared_gains(w * (1.0 - 1e-3)), model.squared_gains(w * (1.0 + 1e-3)));
            for r in 0..N {
                if todo[r] && (below[r] != 0.0 || above[r] != 0.0) {
                    out.value[r] = f64::INFINITY;
                    todo[r] = false;
                }
            }
        }
        !todo.iter().any(|&t| t)
    }

    /// The band in Hz ([0, ∞) for the full band).
    fn band_hz(&self) -> (f64, f64) {
        match self.band {
            Band::Hz(lo, hi) => (lo, hi),
            Band::Full => (0.0, f64::INFINITY),
        }
    }

    /// Step 1: the partial fractions for w = 2, accepted where within `rtol`.
    fn exact<const N: usize>(
        &self,
        model: &impl Spectrum<N>,
        scale: f64,
        weighted: [bool; N],
        poles: &Poles,
        todo: &mut [bool; N],
        out: &mut Variances<N>,
    ) {
        // σ² = ∫ |H_v(2πf)|² (2πf)² S_h df = 2π B u ∫ |H_v(iω)|² dω for S_h = B u f⁻²
        let factor = TAU * scale;
        if !todo.iter().any(|&t| t) || !model.rational() {
            return;
        }
        // the weighting's filter carries the band
        let (p, acc) = (poles.as_slice(), &poles.accuracy[..poles.n]);
        let products = |s| model.velocity_products(s).expect("rational");
        let filter = &self.wk_filter;
        if let Ok(est) = band_integrals_filtered(p, acc, poles.lead, filter, todo, &weighted, products) {
            let wanted = *todo;
            self.accept(&wanted, &est, factor, todo, out);
        }
    }

    fn accept<const N: usize>(
        &self,
        which: &[bool; N],
        est: &[crate::numeric::rational::Estimate; N],
        factor: f64,
        todo: &mut [bool; N],
        out: &mut Variances<N>,
    ) {
        for r in 0..N {
            let e = est[r];
            let ok = e.value.is_finite() && e.value > 0.0 && e.error <= self.rtol * e.value;
            // the exact method keeps its value whatever the estimate (reported, not hidden)
            if which[r] && (ok || (self.method == Method::Exact && e.value.is_finite())) {
                out.value[r] = e.value * factor;
                out.error[r] = e.error * factor;
                todo[r] = false;
            }
        }
    }

    /// Step 2: adaptive Gauss–Kronrod in ln f for the responses still to do.
    #[allow(clippy::too_many_arguments)]
    fn adaptive<const N: usize>(
        &self,
        model: &impl Spectrum<N>,
        road: RoadPoint,
        weighted: [bool; N],
        poles: &Poles,
        todo: &[bool; N],
        out: &mut Variances<N>,
        ws: Adaptive<'_>,
    ) {
        let w = road.w;
        let white = super::is_white_velocity(w);
        let integrand = |u: f64| -> [f64; N] {
            let f = u.exp();
            let g = model.squared_gains(TAU * f);
            // S_h f ∝ f^(1−w), in u = ln f
            let shape = if white { 1.0 / f } else { ((1.0 - w) * u).exp() };
            let wk2 = if (0..N).any(|r| weighted[r] && todo[r]) { super::iso2631::wk_squared(f) } else { 1.0 };
            std::array::from_fn(|r| if todo[r] { g[r] * shape * if weighted[r] { wk2 } else { 1.0 } } else { 0.0 })
        };
        let (value, error) = match self.band {
            Band::Hz(lo, hi) => {
                let (a, b) = (lo.ln(), hi.ln());
                breakpoints(poles, model.delay(), a, b, ws.breaks);
                let r = ws.workspace.integrate(integrand, a, b, ws.breaks, self.rtol);
                (r.value, r.error.map(|e| if r.converged { e } else { e.max(f64::MIN_POSITIVE) }))
            }
            Band::Full => self.full_band_adaptive(poles, model.delay(), integrand, ws),
        };
        let scale = road.psd_scale();
        for r in 0..N {
            if todo[r] {
                out.value[r] = value[r] * scale;
                out.error[r] = error[r] * scale;
            }
        }
    }

    /// The full band [0, ∞) in ln f: panels from three decades below the slowest mode to
    /// three above the fastest (and the weighting's 0.4–100 Hz), extended by three decades
    /// at a time until the power-law tails beyond are within a tenth of `rtol`.
    fn full_band_adaptive<const N: usize>(
        &self,
        poles: &Poles,
        delay: f64,
        mut integrand: impl FnMut(f64) -> [f64; N],
        ws: Adaptive<'_>,
    ) -> ([f64; N], [f64; N]) {
        let (mut f_min, mut f_max) = (0.4f64, 100.0f64);
        for p in poles.as_slice() {
            let f = p.norm() / TAU;
            if f > 0.0 && f.is_finite() {
                f_min = f_min.min(f);
                f_max = f_max.max(f);
            }
        }
        let decade = 10f64.ln();
        let (mut a, mut b) = (f_min.ln() - 3.0 * decade, f_max.ln() + 3.0 * decade);
        loop {
            breakpoints(poles, delay, a, b, ws.breaks);
            let r = ws.workspace.integrate(&mut integrand, a, b, ws.breaks, 0.5 * self.rtol);
            let (low, low_err) = tail(&mut integrand, a, -1.0);
            let (high, high_err) = tail(&mut integrand, b, 1.0);
            let value: [f64; N] = std::array::from_fn(|i| r.value[i] + low[i] + high[i]);
            let error: [f64; N] = std::array::from_fn(|i| r.error[i] + low_err[i] + high_err[i]);
            let done = (0..N).all(|i| error[i] <= self.rtol * value[i].abs());
            let widest = b - a > 40.0 * decade;
            if (done && r.converged) || widest {
                let error = if done && r.converged { error } else { error.map(|e| e.max(f64::MIN_POSITIVE)) };
                return (value, error);
            }
            a -= 3.0 * decade;
            b += 3.0 * decade;
        }
    }

    /// Step 3: the fixed grid with its error estimate.
    fn fixed_grid<const N: usize>(
        &self,
        model: &impl Spectrum<N>,
        road: RoadPoint,
        weighted: [bool; N],
        poles: &Poles,
        todo: &[bool; N],
        out: &mut Variances<N>,
    ) -> Result<(), ModelError> {
        let grid = self.grid.as_ref().ok_or(ModelError::Undefined("internal: no quadrature grid"))?;
        let (fine, coarse) = match model.grid_sums(grid, self.entry(road.w)?, weighted) {
            Some(sums) => sums,
            None => {
                let f_w = self.f_w(road.w)?;
                grid.integrate_pair(|i| {
                    let g = model.squared_gains(TAU * grid.f[i]);
                    std::array::from_fn(|r| g[r] * f_w[i] * if weighted[r] { grid.wk2[i] } else { 1.0 })
                })
            }
        };
        let resolution = grid_resolution(grid, poles);
        let scale = road.psd_scale();
        for r in 0..N {
            if todo[r] {
                let v = fine[r] * scale;
                out.value[r] = v;
                out.error[r] = ((fine[r] - coarse[r]).abs() * scale).max(resolution * v.abs());
                if !v.is_finite() {
                    out.error[r] = f64::INFINITY;
                }
            }
        }
        Ok(())
    }
}

/// Breakpoints in ln f: every half unit across [a, b], around each lightly damped mode
/// (ζ < 0.5) at ±ζ, ±3ζ, ±10ζ, ±30ζ where finer than that, and for a delay τ every two
/// periods 2/τ in f (at most about a thousand).
fn breakpoints(poles: &Poles, delay: f64, a: f64, b: f64, out: &mut Vec<f64>) {
    out.clear();
    let mut push = |x: f64| {
        if x > a && x < b && out.len() < MAX_PANELS / 2 {
            out.push(x);
        }
    };
    let steps = ((b - a) / 0.5).ceil().max(1.0) as usize;
    for i in 1..steps {
        push(a + (b - a) * i as f64 / steps as f64);
    }
    for p in poles.as_slice().iter().filter(|p| p.im > 0.0) {
        let zeta = (-p.re / p.norm()).max(0.0);
        if zeta >= 0.5 {
            continue;
        }
        let centre = (p.im / TAU).ln();
        let width = zeta.max(1e-15);
        push(centre);
        // finer than the uniform half unit only
        for k in [1.0, 3.0, 10.0, 30.0].into_iter().filter(|k| k * width < 0.5) {
            push(centre - k * width);
            push(centre + k * width);
        }
    }
    if delay > 0.0 {
        // two periods of e^(−iωτ) per panel: 7 Kronrod nodes a period
        let (lo, hi) = (a.exp(), b.exp());
        let step = 2.0 / delay;
        let count = ((hi - lo) / step).min(1024.0) as usize;
        for k in 1..=count {
            push((lo + step * k as f64).ln());
        }
    }
}

/// The integral beyond an end x_e of ln f (`direction` −1 below, +1 above) of an integrand
/// that decays there as e^(−α|x − x_e|): g(x_e)/α with α from the slope over the last
/// tenth of a decade, and as its error the difference with the slope a decade further in.
fn tail<const N: usize>(integrand: &mut impl FnMut(f64) -> [f64; N], x: f64, direction: f64) -> ([f64; N], [f64; N]) {
    let step = 0.1 * 10f64.ln();
    let (g0, g1, g2) = (integrand(x), integrand(x - direction * step), integrand(x - direction * 10.0 * step));
    let mut value = [0.0; N];
    let mut error = [0.0; N];
    for r in 0..N {
        if g0[r] == 0.0 {
            continue;
        }
        let alpha_near = (g1[r] / g0[r]).ln() / step;
        let alpha_far = (g2[r] / g1[r]).ln() / (9.0 * step);
        if alpha_near.is_nan() || alpha_near <= 0.0 {
            value[r] = f64::INFINITY;
            error[r] = f64::INFINITY;
            continue;
        }
        value[r] = g0[r] / alpha_near;
        let alt = if alpha_far > 0.0 { g0[r] / alpha_far } else { f64::INFINITY };
        error[r] = (alt - value[r]).abs();
    }
    (value, error)
}

/// The relative error Simpson's rule on the grid's spacing h in ln f makes for the sharpest
/// pole near the band: (2/3)e^(−πd/h), d = atan2(−Re λ, Im λ) the pole's distance from the
/// real axis in ln ω (≈ ζ for a lightly damped mode).
fn grid_resolution(grid: &FrequencyGrid, poles: &Poles) -> f64 {
    let (lo, hi) = (grid.f[0] / 4.0, grid.f[grid.len() - 1] * 4.0);
    poles
        .as_slice()
        .iter()
        .filter(|p| p.im > 0.0 && (lo..=hi).contains(&(p.norm() / TAU)))
        .map(|p| (2.0 / 3.0) * (-PI * (-p.re).atan2(p.im) / grid.h).exp())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The prepared filter is the weighting: F(s)F(−s) = |Wk(iω)|² on the axis.
    #[test]
    fn wk_filter_is_the_weighting() {
        let f = wk_filter((TAU * 0.5, TAU * 80.0));
        for hz in [0.5, 2.0, 6.3, 31.5] {
            let g = super::super::iso2631::wk_squared(hz);
            let s = f.spectral(C::new(0.0, TAU * hz));
            assert!((s.re - g).abs() < 1e-12 * g && s.im.abs() < 1e-12 * g, "{hz} Hz: {s} vs {g}");
        }
    }
}
