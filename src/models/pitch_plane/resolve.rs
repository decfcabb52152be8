//! Pitch plane: geometry, J_y/ρ, the axle springs (two of k1, k2, η, or the general
//! stiffness matrix k_zz, k_zθ, k_θθ of 10.111 solved with 10.112 for k1, k2 and the
//! interconnection k3), dampers (c1, c2 or β); k3 and c3 default to 0.

use super::spec::In;

use crate::models::Values;
use crate::models::two_axle::{self, axle_stiffness, dampers};
use crate::table::{Mode, ResolveError, given};

const MATRIX: [&str; 3] = ["k_zz", "k_ztheta", "k_thetatheta"];

pub(super) fn resolve(v: &mut Values, mode: Mode) -> Result<(), ResolveError> {
    let has = |slot: In| given(v[slot]).is_some();
    let body = [In::m_s, In::a1, In::a2, In::l, In::chi, In::J_y, In::rho].map(|slot| v[slot]);
    let [m_s, a1, a2, j_y] = two_axle::body(mode, body)?;
    let l = a1 + a2;
    let matrix = [In::k_zz, In::k_ztheta, In::k_thetatheta].into_iter().filter(|s| has(*s)).count();
    if matrix > 0 {
        mode.need(
            matrix == 3,
            &MATRIX,
            "the general stiffness matrix needs all of `k_zz`, `k_ztheta`, `k_thetatheta`",
        )?;
    }
    let (k1, k2, k3) = if let Some(kzz) = given(v[In::k_zz]) {
        // 10.112 with the bounce-only k3: k_zz = k1 + k2 + k3, k_zθ = k1a1 − k2a2, k_θθ = k1a1² + k2a2²
        let (kzt, ktt) = (v[In::k_ztheta], v[In::k_thetatheta]);
        let k1 = (ktt + a2 * kzt) / (a1 * l);
        let k2 = (ktt - a1 * kzt) / (a2 * l);
        let keys = &["k1", "k2", "k3", "k_zz", "k_ztheta", "k_thetatheta"];
        mode.one_of("k1", v[In::k1], Some(k1), "the stiffness matrix", keys)?;
        mode.one_of("k2", v[In::k2], Some(k2), "the stiffness matrix", keys)?;
        let k3 = mode.one_of("k3", v[In::k3], Some(kzz - k1 - k2), "`k_zz` − k1 − k2", keys)?;
        (k1, k2, k3)
    } else {
        let (k1, k2) = axle_stiffness(mode, v[In::k1], v[In::k2], v[In::eta], a1, a2)?;
        (k1, k2, given(v[In::k3]).unwrap_or(0.0))
    };
    let (c1, c2) = dampers(mode, v[In::c1], v[In::c2], v[In::beta], k1, k2)?;
    let c3 = given(v[In::c3]).unwrap_or(0.0);
    [v[In::J_y], v[In::a1], v[In::a2], v[In::k1], v[In::k2], v[In::c1], v[In::c2], v[In::k3], v[In::c3]] =
        [j_y, a1, a2, k1, k2, c1, c2, k3, c3];
    v[In::rho] = j_y / (m_s * a1 * a2);
    v[In::eta] = k1 * a1 / (k2 * a2);
    v[In::l] = l;
    v[In::chi] = a2 / l;
    v[In::beta] = two_axle::beta_of(c1, c2, k1, k2);
    v[In::k_zz] = k1 + k2 + k3;
    v[In::k_ztheta] = k1 * a1 - k2 * a2;
    v[In::k_thetatheta] = k1 * a1 * a1 + k2 * a2 * a2;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Section 10.7.2 through its ratios: ρ = 0.9, η = 0.9 with l = 2.7, χ = 1.5/2.7, k2 = 28000.
    #[test]
    fn example_10_7_2_from_ratios() {
        let mut v = [f64::NAN; crate::models::MAX_INPUTS];
        v[In::m_s] = 1000.0;
        v[In::l] = 2.7;
        v[In::chi] = 1.5 / 2.7;
        v[In::rho] = 0.9;
        v[In::eta] = 0.9;
        v[In::k2] = 28000.0;
        v[In::beta] = 0.0936;
        resolve(&mut v, Mode::Point).unwrap();
        assert_relative_eq!(v[In::a1], 1.2, max_relative = 1e-12);
        assert_relative_eq!(v[In::J_y], 1620.0, max_relative = 1e-12);
        assert_relative_eq!(v[In::k1], 31500.0, max_relative = 1e-12);
        assert_relative_eq!(v[In::c2], 0.0936 * 28000.0, max_relative = 1e-12);
        // and back through the general stiffness matrix
        let mut m = [f64::NAN; crate::models::MAX_INPUTS];
        for i in [In::m_s, In::a1, In::a2, In::J_y, In::k_zz, In::k_ztheta, In::k_thetatheta, In::c1, In::c2] {
            m[i] = v[i];
        }
        resolve(&mut m, Mode::Point).unwrap();
        assert_relative_eq!(m[In::k1], 31500.0, max_relative = 1e-12);
        assert_relative_eq!(m[In::k3], 0.0, epsilon = 1e-9);
    }
}
