//! Road inputs (section 10.5): speed u, roughness B and waviness w of S_g(s) = B s^−w, or an
//! ISO 8608 class (w = 2, B = Gd(n0) n0² with the class's geometric-mean Gd(n0)).

use super::{ResolveError, need};

/// ISO 8608 reference spatial frequency n0 [cycles/m].
pub const ISO_N0: f64 = 0.1;

/// Geometric-mean Gd(n0) of ISO 8608 classes A–H [m³]: 16e-6 · 4^index.
fn class_gd(index: usize) -> f64 {
    16e-6 * 4f64.powi(index as i32)
}

/// B of an ISO 8608 class (w = 2): Gd(n0) n0², so that S_g(n0) = Gd(n0) [m].
pub fn iso_class_roughness(index: usize) -> f64 {
    class_gd(index) * ISO_N0 * ISO_N0
}

pub(super) fn check(has: &dyn Fn(&str) -> bool, road: bool) -> Result<(), ResolveError> {
    let any = ["u", "B", "w", "class"].iter().any(|k| has(k));
    if !road {
        return need(!any, &["road"], "road inputs (u, B, w, class) need a [road] table");
    }
    need(has("u"), &["u"], "give the speed `u` [m/s] in [road] or as an axis")?;
    if has("class") && (has("B") || has("w")) {
        return Err(ResolveError::new(
            &["class", "B", "w"],
            "over-determined: an ISO class fixes B and w = 2; give `class` or `B` (with `w`), not both".into(),
        ));
    }
    need(has("class") || has("B"), &["class", "B"], "give an ISO 8608 `class` or the roughness `B`")
}

/// Fills B and w (indices `ib`, `iw`) from the class (index `ic`) when given; w defaults to 2.
pub(super) fn resolve(values: &mut super::Values, ib: usize, iw: usize, ic: usize) {
    let class = values[ic];
    if !class.is_nan() {
        values[ib] = iso_class_roughness(class as usize);
        values[iw] = 2.0;
    } else if values[iw].is_nan() && !values[ib].is_nan() {
        values[iw] = 2.0;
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
