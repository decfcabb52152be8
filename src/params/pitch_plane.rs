//! Pitch plane: geometry, J_y/ρ, the axle springs (two of k1, k2, η, or the general
//! stiffness matrix k_zz, k_zθ, k_θθ of 10.111 solved with 10.112 for k1, k2 and the
//! interconnection k3), dampers (c1, c2 or β); k3 and c3 default to 0.

use super::two_axle::{self, axle_stiffness, dampers, geometry, inertia};
use super::{ResolveError, Values, given, need, one_of};

pub(crate) const M_S: usize = 0;
pub(crate) const J_Y: usize = 1;
pub(crate) const A1: usize = 2;
pub(crate) const A2: usize = 3;
pub(crate) const K1: usize = 4;
pub(crate) const K2: usize = 5;
pub(crate) const C1: usize = 6;
pub(crate) const C2: usize = 7;
pub(crate) const K3: usize = 8;
pub(crate) const C3: usize = 9;
pub(crate) const RHO: usize = 10;
pub(crate) const ETA: usize = 11;
pub(crate) const L: usize = 12;
pub(crate) const CHI: usize = 13;
pub(crate) const BETA: usize = 14;
pub(crate) const K_ZZ: usize = 15;
pub(crate) const K_ZT: usize = 16;
pub(crate) const K_TT: usize = 17;

const MATRIX: [&str; 3] = ["k_zz", "k_ztheta", "k_thetatheta"];

pub(super) fn check(has: &dyn Fn(&str) -> bool) -> Result<(), ResolveError> {
    need(has("m_s"), &["m_s"], "give the sprung mass `m_s`")?;
    two_axle::check_geometry(has)?;
    let matrix = MATRIX.iter().filter(|k| has(k)).count();
    if matrix > 0 {
        need(matrix == 3, &MATRIX, "the general stiffness matrix needs all of `k_zz`, `k_ztheta`, `k_thetatheta`")?;
    } else {
        two_axle::check_axle_stiffness(has)?;
    }
    two_axle::check_damping(has)
}

pub(super) fn resolve(v: &mut Values) -> Result<(), ResolveError> {
    let m_s = v[M_S];
    let (a1, a2) = geometry(v[A1], v[A2], v[L], v[CHI])?;
    let l = a1 + a2;
    let j_y = inertia(v[J_Y], v[RHO], m_s, a1, a2)?;
    let (k1, k2, k3) = if let Some(kzz) = given(v[K_ZZ]) {
        // 10.112 with the bounce-only k3: k_zz = k1 + k2 + k3, k_zθ = k1a1 − k2a2, k_θθ = k1a1² + k2a2²
        let (kzt, ktt) = (v[K_ZT], v[K_TT]);
        let k1 = (ktt + a2 * kzt) / (a1 * l);
        let k2 = (ktt - a1 * kzt) / (a2 * l);
        let keys = &["k1", "k2", "k3", "k_zz", "k_ztheta", "k_thetatheta"];
        one_of("k1", v[K1], Some(k1), "the stiffness matrix", keys)?;
        one_of("k2", v[K2], Some(k2), "the stiffness matrix", keys)?;
        let k3 = one_of("k3", v[K3], Some(kzz - k1 - k2), "`k_zz` − k1 − k2", keys)?;
        (k1, k2, k3)
    } else {
        let (k1, k2) = axle_stiffness(v[K1], v[K2], v[ETA], a1, a2)?;
        (k1, k2, given(v[K3]).unwrap_or(0.0))
    };
    let (c1, c2) = dampers(v[C1], v[C2], v[BETA], k1, k2)?;
    let c3 = given(v[C3]).unwrap_or(0.0);
    [v[J_Y], v[A1], v[A2], v[K1], v[K2], v[C1], v[C2], v[K3], v[C3]] = [j_y, a1, a2, k1, k2, c1, c2, k3, c3];
    v[RHO] = j_y / (m_s * a1 * a2);
    v[ETA] = k1 * a1 / (k2 * a2);
    v[L] = l;
    v[CHI] = a2 / l;
    v[BETA] = two_axle::beta_of(c1, c2, k1, k2);
    v[K_ZZ] = k1 + k2 + k3;
    v[K_ZT] = k1 * a1 - k2 * a2;
    v[K_TT] = k1 * a1 * a1 + k2 * a2 * a2;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::ModelKind;
    use approx::assert_relative_eq;

    #[test]
    fn indices_match_schema() {
        let names = ModelKind::PitchPlane.inputs();
        for (i, name) in [
            (M_S, "m_s"),
            (J_Y, "J_y"),
            (A1, "a1"),
            (A2, "a2"),
            (K1, "k1"),
            (K2, "k2"),
            (C1, "c1"),
            (C2, "c2"),
            (K3, "k3"),
            (C3, "c3"),
            (RHO, "rho"),
            (ETA, "eta"),
            (L, "l"),
            (CHI, "chi"),
            (BETA, "beta"),
            (K_ZZ, "k_zz"),
            (K_ZT, "k_ztheta"),
            (K_TT, "k_thetatheta"),
        ] {
            assert_eq!(names[i].name, name);
        }
    }

    /// Section 10.7.2 through its ratios: ρ = 0.9, η = 0.9 with l = 2.7, χ = 1.5/2.7, k2 = 28000.
    #[test]
    fn example_10_7_2_from_ratios() {
        let mut v = [f64::NAN; super::super::MAX_INPUTS];
        v[M_S] = 1000.0;
        v[L] = 2.7;
        v[CHI] = 1.5 / 2.7;
        v[RHO] = 0.9;
        v[ETA] = 0.9;
        v[K2] = 28000.0;
        v[BETA] = 0.0936;
        resolve(&mut v).unwrap();
        assert_relative_eq!(v[A1], 1.2, max_relative = 1e-12);
        assert_relative_eq!(v[J_Y], 1620.0, max_relative = 1e-12);
        assert_relative_eq!(v[K1], 31500.0, max_relative = 1e-12);
        assert_relative_eq!(v[C2], 0.0936 * 28000.0, max_relative = 1e-12);
        // and back through the general stiffness matrix
        let mut m = [f64::NAN; super::super::MAX_INPUTS];
        for i in [M_S, A1, A2, J_Y, K_ZZ, K_ZT, K_TT, C1, C2] {
            m[i] = v[i];
        }
        resolve(&mut m).unwrap();
        assert_relative_eq!(m[K1], 31500.0, max_relative = 1e-12);
        assert_relative_eq!(m[K3], 0.0, epsilon = 1e-9);
    }
}
