//! Peaks of the comfort curve Ω²|G_z| and the road-holding curve N/(pH) over a band, and the
//! damper that minimises the road-holding peak (section 10.3.2).
//!
//! A peak is the continuous maximum, found however sharp: Brent's method refines, in ln f,
//! the maximum within ±4ζ of every lightly damped mode (the roots of 10.32, whose peaks are
//! about 2ζ wide and can fall between any scan's points), and a log-spaced scan brackets the
//! broad maxima of the others; the frequency is located to about 1e-9 relative. An undamped
//! (c = 0) or stuck (c = ∞) car has an infinite peak at its resonance, reported as +∞ at that
//! frequency.

use super::QuarterCar;
use crate::numeric::minimize::{brent_max, minimize_log_scan};
use std::f64::consts::TAU;

/// Which frequency response a peak is taken of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Response {
    /// Ω²|G_z|, body acceleration per unit road amplitude [1/s²].
    BodyAcc,
    /// N/(pH), dynamic tyre load over the static tyre-spring force [-].
    TyreLoad,
}

/// The maximum of a response over a band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// The maximum value (unit of the response).
    pub value: f64,
    /// Where it occurs \[Hz\].
    pub f: f64,
}

/// The scan grid of a peak search, built once per study.
#[derive(Clone, Debug)]
pub struct PeakWorkspace {
    f_lo: f64,
    f_hi: f64,
    /// ln f of the scan points.
    u: Vec<f64>,
    values: Vec<f64>,
}

impl PeakWorkspace {
    /// A scan of `n` log-spaced points over `[f_lo, f_hi]` Hz (the conventions' default band
    /// is 0.1–100 Hz; 241 points resolve peaks down to ζ ≈ 0.01).
    ///
    /// # Panics
    /// If the band is not 0 < f_lo < f_hi or n < 3.
    pub fn new(f_lo: f64, f_hi: f64, n: usize) -> Self {
        assert!(f_lo > 0.0 && f_hi > f_lo && n >= 3, "invalid peak band");
        let (a, b) = (f_lo.ln(), f_hi.ln());
        let u = (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect();
        Self { f_lo, f_hi, u, values: vec![0.0; n] }
    }

    /// The band \[Hz\].
    pub fn band(&self) -> (f64, f64) {
        (self.f_lo, self.f_hi)
    }

    /// The continuous maximum over the band of a function of frequency \[Hz\], searched also
    /// within ±4ζ (in ln f) of each mode `(f_d [Hz], ζ)` of `modes` with ζ < 0.3.
    pub fn continuous_max_near(&mut self, value: impl Fn(f64) -> f64, modes: &[(f64, f64)]) -> Peak {
        let mut best = self.continuous_max(&value);
        let (a, b) = (self.f_lo.ln(), self.f_hi.ln());
        for &(f, zeta) in modes {
            if !(f > 0.0 && zeta < 0.3 && (self.f_lo..=self.f_hi).contains(&f)) {
                continue;
            }
            let width = (4.0 * zeta).max(1e-12);
            let (lo, hi) = ((f.ln() - width).max(a), (f.ln() + width).min(b));
            let m = brent_max(|u| value(u.exp()), lo, hi, (1e-6 * width).min(1e-10));
            if m.value > best.value {
                best = Peak { value: m.value, f: m.x.exp() };
            }
        }
        best
    }

    /// The continuous maximum over the band of a function of frequency \[Hz\]: the scan
    /// brackets every local maximum and Brent refines, in ln f, those that could be the
    /// global one.
    pub fn continuous_max(&mut self, value: impl Fn(f64) -> f64) -> Peak {
        let n = self.u.len();
        for i in 0..n {
            self.values[i] = value(self.u[i].exp());
        }
        let top = self.values.iter().copied().fold(0.0f64, f64::max);
        let mut best = Peak { value: self.values[0], f: self.f_lo };
        if self.values[n - 1] > best.value {
            best = Peak { value: self.values[n - 1], f: self.f_hi };
        }
        for i in 1..n - 1 {
            let v = self.values[i];
            if v >= self.values[i - 1] && v >= self.values[i + 1] && v >= 0.5 * top {
                let m = brent_max(|u| value(u.exp()), self.u[i - 1], self.u[i + 1], 1e-10);
                if m.value > best.value {
                    best = Peak { value: m.value, f: m.x.exp() };
                }
            }
        }
        best
    }
}

impl QuarterCar {
    /// Modulus of a response at frequency f \[Hz\].
    pub fn response(&self, response: Response, f: f64) -> f64 {
        let omega = TAU * f;
        if self.stuck() || self.c == 0.0 {
            let g = self.gains(omega);
            return match response {
                Response::BodyAcc => g.body_acc.norm(),
                Response::TyreLoad => g.tyre_load.norm(),
            };
        }
        let sq = self.squared_gains(omega * omega);
        match response {
            Response::BodyAcc => sq.body_acc.sqrt(),
            Response::TyreLoad => sq.tyre_load.sqrt() / self.p,
        }
    }

    /// The continuous maximum of a response over the workspace's band, searched near the
    /// damped modes as well as by the scan.
    pub fn peak(&self, response: Response, ws: &mut PeakWorkspace) -> Peak {
        if let Some(peak) = self.resonant_peak(ws.band()) {
            return peak;
        }
        let mut modes = [(0.0, 1.0); 2];
        if let Some(r) = crate::numeric::roots::quartic(super::characteristic_polynomial(self)) {
            for (m, p) in modes.iter_mut().zip(r.roots.iter().filter(|p| p.im > 0.0)) {
                *m = (p.im / TAU, -p.re / p.norm());
            }
        }
        ws.continuous_max_near(|f| self.response(response, f), &modes)
    }

    /// With c = 0 or c = ∞ a resonance in the band makes the peak infinite.
    fn resonant_peak(&self, (f_lo, f_hi): (f64, f64)) -> Option<Peak> {
        let candidates = if self.stuck() {
            [self.stuck_omega(), f64::NAN]
        } else if self.c == 0.0 {
            self.undamped_omegas()
        } else {
            return None;
        };
        candidates
            .into_iter()
            .map(|w| w / TAU)
            .find(|f| (f_lo..=f_hi).contains(f))
            .map(|f| Peak { value: f64::INFINITY, f })
    }

    /// The damping that minimises the peak of N/(pH) over the workspace's band (the
    /// road-holding tuning of section 10.3.2), searched over [c_opt/100, 100 c_opt], with
    /// the peak it achieves. For the Fig. 10.10 car this is 18074.7 N s/m with a peak of
    /// 1.15859 on the fixed point B̂ (errata).
    pub fn c_road_holding(&self, ws: &mut PeakWorkspace) -> (f64, Peak) {
        let c_opt = self.c_opt();
        let best = minimize_log_scan(
            |c| self.with_c(c).peak(Response::TyreLoad, ws).value,
            c_opt / 100.0,
            c_opt * 100.0,
            41,
            1e-9,
        );
        (best.x, self.with_c(best.x).peak(Response::TyreLoad, ws))
    }
}
