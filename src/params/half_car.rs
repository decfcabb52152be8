//! Half car: geometry, J_y/ρ, axle springs (two of k1, k2, η), dampers (c1, c2 or β), the
//! wheels m_n1, m_n2 or m_n/m_s (total unsprung over sprung, split between the axles as the
//! sprung mass is, eq. 10.9, so each axle's quarter car has the same ratio), the tyres p1, p2
//! or p/k (per axle), the seat x_seat; inerters b1, b2 default to 0.

use super::two_axle::{self, axle_stiffness, dampers, geometry, inertia};
use super::{ResolveError, Values, given, need, one_of, road};

pub(crate) const M_S: usize = 0;
pub(crate) const J_Y: usize = 1;
pub(crate) const A1: usize = 2;
pub(crate) const A2: usize = 3;
pub(crate) const M_N1: usize = 4;
pub(crate) const M_N2: usize = 5;
pub(crate) const K1: usize = 6;
pub(crate) const K2: usize = 7;
pub(crate) const C1: usize = 8;
pub(crate) const C2: usize = 9;
pub(crate) const B1: usize = 10;
pub(crate) const B2: usize = 11;
pub(crate) const P1: usize = 12;
pub(crate) const P2: usize = 13;
pub(crate) const X_SEAT: usize = 14;
pub(crate) const RHO: usize = 15;
pub(crate) const ETA: usize = 16;
pub(crate) const L: usize = 17;
pub(crate) const CHI: usize = 18;
pub(crate) const BETA: usize = 19;
pub(crate) const MN_MS: usize = 20;
pub(crate) const P_K: usize = 21;
pub(crate) const U: usize = 22;
pub(crate) const ROAD_B: usize = 23;
pub(crate) const ROAD_W: usize = 24;
pub(crate) const ROAD_CLASS: usize = 25;

pub(super) fn check(has: &dyn Fn(&str) -> bool) -> Result<(), ResolveError> {
    need(has("m_s"), &["m_s"], "give the sprung mass `m_s`")?;
    two_axle::check_geometry(has)?;
    two_axle::check_axle_stiffness(has)?;
    two_axle::check_damping(has)?;
    need(
        (has("m_n1") && has("m_n2")) || has("mn_ms"),
        &["m_n1", "m_n2", "mn_ms"],
        "give `m_n1` and `m_n2`, or `mn_ms`",
    )?;
    need((has("p1") && has("p2")) || has("p_k"), &["p1", "p2", "p_k"], "give `p1` and `p2`, or `p_k`")?;
    need(has("x_seat"), &["x_seat"], "give the seat position `x_seat` [m from G_s, positive rearward]")
}

pub(super) fn resolve(v: &mut Values) -> Result<(), ResolveError> {
    let m_s = v[M_S];
    let (a1, a2) = geometry(v[A1], v[A2], v[L], v[CHI])?;
    let l = a1 + a2;
    let j_y = inertia(v[J_Y], v[RHO], m_s, a1, a2)?;
    let (k1, k2) = axle_stiffness(v[K1], v[K2], v[ETA], a1, a2)?;
    let (c1, c2) = dampers(v[C1], v[C2], v[BETA], k1, k2)?;
    let ratio = given(v[MN_MS]);
    let m_n1 = one_of("m_n1", v[M_N1], ratio.map(|r| r * m_s * a2 / l), "`mn_ms`·`m_s`·a2/l", &["m_n1", "mn_ms"])?;
    let m_n2 = one_of("m_n2", v[M_N2], ratio.map(|r| r * m_s * a1 / l), "`mn_ms`·`m_s`·a1/l", &["m_n2", "mn_ms"])?;
    let pk = given(v[P_K]);
    let p1 = one_of("p1", v[P1], pk.map(|r| r * k1), "`p_k`·`k1`", &["p1", "p_k"])?;
    let p2 = one_of("p2", v[P2], pk.map(|r| r * k2), "`p_k`·`k2`", &["p2", "p_k"])?;
    [v[J_Y], v[A1], v[A2], v[M_N1], v[M_N2], v[K1], v[K2], v[C1], v[C2], v[P1], v[P2]] =
        [j_y, a1, a2, m_n1, m_n2, k1, k2, c1, c2, p1, p2];
    v[B1] = given(v[B1]).unwrap_or(0.0);
    v[B2] = given(v[B2]).unwrap_or(0.0);
    v[RHO] = j_y / (m_s * a1 * a2);
    v[ETA] = k1 * a1 / (k2 * a2);
    v[L] = l;
    v[CHI] = a2 / l;
    v[BETA] = two_axle::beta_of(c1, c2, k1, k2);
    v[MN_MS] = (m_n1 + m_n2) / m_s;
    v[P_K] = two_axle::beta_of(p1, p2, k1, k2);
    road::resolve(v, ROAD_B, ROAD_W, ROAD_CLASS);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::ModelKind;

    #[test]
    fn indices_match_schema() {
        let names = ModelKind::HalfCar.inputs();
        for (i, name) in [
            (M_S, "m_s"),
            (J_Y, "J_y"),
            (A1, "a1"),
            (A2, "a2"),
            (M_N1, "m_n1"),
            (M_N2, "m_n2"),
            (K1, "k1"),
            (K2, "k2"),
            (C1, "c1"),
            (C2, "c2"),
            (B1, "b1"),
            (B2, "b2"),
            (P1, "p1"),
            (P2, "p2"),
            (RHO, "rho"),
            (ETA, "eta"),
            (L, "l"),
            (CHI, "chi"),
            (BETA, "beta"),
            (MN_MS, "mn_ms"),
            (P_K, "p_k"),
            (ROAD_B, "B"),
            (ROAD_W, "w"),
            (ROAD_CLASS, "class"),
            (X_SEAT, "x_seat"),
            (U, "u"),
        ] {
            assert_eq!(names[i].name, name);
        }
    }
}
