//! The road inputs every model with a road shares (section 10.5): speed u, roughness B and
//! waviness w of S_g(s) = B s^−w, or an ISO 8608 class (w = 2, B = Gd(n0) n0² with the
//! class's geometric-mean Gd(n0)); their column descriptions and their resolution.

use super::RoadPoint;
use crate::table::{InputSpec, Kind, Mode, ResolveError, Written, given};

/// ISO 8608 road classes, A (very good) to H (very poor).
pub const ROAD_CLASSES: &[&str] = &["A", "B", "C", "D", "E", "F", "G", "H"];

/// Vehicle speed u [m/s] (10.47).
pub const U: InputSpec = InputSpec::road("m/s", "vehicle speed (10.47)");
/// Roughness B of S_g(s) = B s^−w (10.50).
pub const B: InputSpec = InputSpec::road("m^(3-w)", "road roughness B of S_g(s) = B s^-w (10.50), s in cycles/m");
/// Waviness w (the book's k in 10.50).
pub const W: InputSpec = InputSpec::road("1", "waviness exponent of S_g (the book's k in 10.50)");
/// ISO 8608 class.
pub const CLASS: InputSpec = InputSpec::road("", "ISO 8608 road class (w = 2, geometric-mean Gd(n0))")
    .kind(Kind::Label(ROAD_CLASSES))
    .written(Written::WithRoadWhenGiven);

/// The coherence of a two-track road's wheel paths (the full car), a label of
/// [`super::coherence::COHERENCE_LABELS`].
pub const COHERENCE: InputSpec = InputSpec::road(
    "",
    "coherence of the left and right wheel tracks: identical, independent or isotropic (Dodds & Robson 1973)",
)
.kind(Kind::Label(super::coherence::COHERENCE_LABELS));

/// ISO 8608 reference spatial frequency n0 [cycles/m].
pub const ISO_N0: f64 = 0.1;

/// Geometric-mean Gd(n0) of ISO 8608 classes A–H [m³]: 16e-6 · 4^index.
fn class_gd(index: usize) -> f64 {
    16e-6 * 4f64.powi(index as i32)
}

/// B of an ISO 8608 class (w = 2): Gd(n0) n0², so that S_g(n0) = Gd(n0) \[m\].
pub fn iso_class_roughness(index: usize) -> f64 {
    class_gd(index) * ISO_N0 * ISO_N0
}

/// Where a model's table holds the road inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RoadInputs {
    /// Position of u.
    pub u: usize,
    /// Position of B.
    pub b: usize,
    /// Position of w.
    pub w: usize,
    /// Position of the class.
    pub class: usize,
}

impl RoadInputs {
    /// The road of a resolved point.
    pub fn point(&self, v: &[f64]) -> RoadPoint {
        RoadPoint { b: v[self.b], w: v[self.w], u: v[self.u] }
    }

    /// Resolves the road inputs: B and w from the class when given (w defaults to 2 with
    /// `B`). The structure: a speed and a class or a roughness, all only with a `[road]`.
    pub fn resolve(&self, values: &mut [f64], mode: Mode) -> Result<(), ResolveError> {
        if let Mode::Structure { road } = mode {
            let has = |i: usize| given(values[i]).is_some();
            let any = [self.u, self.b, self.w, self.class].into_iter().any(has);
            if !road {
                return mode.need(!any, &["road"], "road inputs (u, B, w, class) need a [road] table");
            }
            mode.need(has(self.u), &["u"], "give the speed `u` [m/s] in [road] or as an axis")?;
            if has(self.class) && (has(self.b) || has(self.w)) {
                return Err(ResolveError::new(
                    &["class", "B", "w"],
                    "over-determined: an ISO class fixes B and w = 2; give `class` or `B` (with `w`), not both".into(),
                ));
            }
            mode.need(
                has(self.class) || has(self.b),
                &["class", "B"],
                "give an ISO 8608 `class` or the roughness `B`",
            )?;
        }
        let class = values[self.class];
        if !class.is_nan() {
            values[self.b] = iso_class_roughness(class as usize);
            values[self.w] = 2.0;
        } else if values[self.w].is_nan() && !values[self.b].is_nan() {
            values[self.w] = 2.0;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// ISO 8608 geometric means: A 16e-6, …, H 262144e-6 m³ (conventions).
    #[test]
    fn iso_classes() {
        let gd = [16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6];
        for (i, g) in gd.iter().enumerate() {
            assert_relative_eq!(class_gd(i), *g, max_relative = 1e-15);
            assert_relative_eq!(iso_class_roughness(i), g * 0.01, max_relative = 1e-15);
        }
    }
}
