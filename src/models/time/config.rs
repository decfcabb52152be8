//! What a time-domain study gives every point besides its inputs: the `[time]` table, the
//! road's profile and events, and the force–velocity curves of `[dampers]`.

use crate::road::profile::{Profile, Synth};
use std::fmt;
use std::sync::Arc;

/// A tabulated damper, `name = { v = [...], f = [...] }`: the force F \[N\] (compression
/// positive) at the compression velocities v [m/s], linear between the points and
/// extrapolated linearly beyond the ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// The name in `[dampers]`, the value of the `damper` input.
    pub name: String,
    /// Compression velocities v = ẏ − ż [m/s], strictly increasing, at least two.
    pub v: Vec<f64>,
    /// Forces \[N\] at v, increasing, F(0) = 0 through the sign rule (F ≥ 0 for v ≥ 0).
    pub f: Vec<f64>,
}

impl Curve {
    /// The force at compression velocity `v` \[N\].
    pub fn force(&self, v: f64) -> f64 {
        let (x, f) = (&self.v, &self.f);
        let n = x.len();
        // the segment holding v, the first or last one beyond the ends
        let i = match x.partition_point(|&xi| xi <= v) {
            0 => 0,
            j if j >= n => n - 2,
            j => j - 1,
        };
        f[i] + (f[i + 1] - f[i]) * (v - x[i]) / (x[i + 1] - x[i])
    }

    /// The linear damper of the linear car (its modes): the mean of the slopes on each side
    /// of v = 0, as a bilinear damper's c is the mean of c_bump and c_rebound [N s/m].
    pub fn equivalent_c(&self) -> f64 {
        let h = 1e-9 * self.v.iter().fold(1e-3f64, |m, v| m.max(v.abs()));
        0.5 * ((self.force(h) - self.force(0.0)) / h + (self.force(0.0) - self.force(-h)) / h)
    }
}

/// Where a time-domain study's road comes from.
#[derive(Clone)]
pub enum ProfileSource {
    /// A flat road (z = 0) or a profile file, with the events on top: the same for every point.
    Given {
        /// The profile, events included.
        profile: Arc<Profile>,
        /// What identifies it in the study's hash (the file's contents, the events).
        digest: String,
    },
    /// Synthesised from each point's PSD (`synth = { seed, length }`), with the events.
    Synth {
        /// Seed and period; `length` already defaulted.
        synth: Synth,
        /// The events on top of it.
        events: Arc<Profile>,
        /// What identifies the events in the study's hash.
        digest: String,
    },
}

impl fmt::Debug for ProfileSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProfileSource::Given { digest, .. } => write!(f, "Given({digest})"),
            ProfileSource::Synth { synth, digest, .. } => {
                write!(f, "Synth(seed {}, length {:?}, {digest})", synth.seed, synth.length)
            }
        }
    }
}

impl PartialEq for ProfileSource {
    fn eq(&self, other: &Self) -> bool {
        format!("{self:?}") == format!("{other:?}")
    }
}

/// `[time]`, validated, with the road it drives on.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeConfig {
    /// Simulated time \[s\] (after defaulting).
    pub duration: f64,
    /// Time at the start left out of every statistic \[s\].
    pub settle: f64,
    /// Relative tolerance of the RMS and VDV columns.
    pub rtol: f64,
    /// The tyre cannot pull (its total load is clipped at 0).
    pub lift_off: bool,
    /// The road profile.
    pub profile: ProfileSource,
    /// The band of a synthesised profile's lines \[Hz\] (`[road] band`).
    pub band: (f64, f64),
    /// The curves the `damper` inputs name, in `[dampers]` order.
    pub curves: Vec<Curve>,
    /// Points whose histories are written (`[output] history`), sorted.
    pub history: Vec<u64>,
    /// Time between the samples of a history \[s\].
    pub history_dt: f64,
}

/// Default `[time] rtol`.
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default time between history samples \[s\].
pub const DEFAULT_HISTORY_DT: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Linear between the points, extrapolated with the end segments' slopes.
    #[test]
    fn curves_interpolate_and_extrapolate() {
        let c = Curve { name: "d".into(), v: vec![-1.0, 0.0, 0.5, 1.0], f: vec![-3000.0, 0.0, 500.0, 800.0] };
        assert_relative_eq!(c.force(0.25), 250.0, max_relative = 1e-14);
        assert_relative_eq!(c.force(-0.5), -1500.0, max_relative = 1e-14);
        assert_relative_eq!(c.force(2.0), 1400.0, max_relative = 1e-14);
        assert_relative_eq!(c.force(-2.0), -6000.0, max_relative = 1e-14);
        assert_relative_eq!(c.equivalent_c(), 0.5 * (3000.0 + 1000.0), max_relative = 1e-6);
    }
}
