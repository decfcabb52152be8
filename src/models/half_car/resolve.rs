//! Half car: geometry, J_y/ρ, axle springs (two of k1, k2, η), dampers (c1, c2 or β), the
//! wheels m_n1, m_n2 or m_n/m_s (total unsprung over sprung, split between the axles as the
//! sprung mass is, eq. 10.9, so each axle's quarter car has the same ratio), the tyres p1, p2
//! or p/k (per axle), the seat x_seat; inerters b1, b2 default to 0.

use super::spec::{In, ROAD};

use crate::models::Values;
use crate::models::two_axle::{self, axle_stiffness, dampers};
use crate::table::{Mode, ResolveError, given};

pub(super) fn resolve(v: &mut Values, mode: Mode) -> Result<(), ResolveError> {
    let has = |slot: In| given(v[slot]).is_some();
    let body = [In::m_s, In::a1, In::a2, In::l, In::chi, In::J_y, In::rho].map(|slot| v[slot]);
    let [m_s, a1, a2, j_y] = two_axle::body(mode, body)?;
    let l = a1 + a2;
    let (k1, k2) = axle_stiffness(mode, v[In::k1], v[In::k2], v[In::eta], a1, a2)?;
    let (c1, c2) = dampers(mode, v[In::c1], v[In::c2], v[In::beta], k1, k2)?;
    mode.need(
        (has(In::m_n1) && has(In::m_n2)) || has(In::mn_ms),
        &["m_n1", "m_n2", "mn_ms"],
        "give `m_n1` and `m_n2`, or `mn_ms`",
    )?;
    mode.need((has(In::p1) && has(In::p2)) || has(In::p_k), &["p1", "p2", "p_k"], "give `p1` and `p2`, or `p_k`")?;
    mode.need(has(In::x_seat), &["x_seat"], "give the seat position `x_seat` [m from G_s, positive rearward]")?;
    let ratio = given(v[In::mn_ms]);
    let m_n1 =
        mode.one_of("m_n1", v[In::m_n1], ratio.map(|r| r * m_s * a2 / l), "`mn_ms`·`m_s`·a2/l", &["m_n1", "mn_ms"])?;
    let m_n2 =
        mode.one_of("m_n2", v[In::m_n2], ratio.map(|r| r * m_s * a1 / l), "`mn_ms`·`m_s`·a1/l", &["m_n2", "mn_ms"])?;
    let pk = given(v[In::p_k]);
    let p1 = mode.one_of("p1", v[In::p1], pk.map(|r| r * k1), "`p_k`·`k1`", &["p1", "p_k"])?;
    let p2 = mode.one_of("p2", v[In::p2], pk.map(|r| r * k2), "`p_k`·`k2`", &["p2", "p_k"])?;
    [
        v[In::J_y],
        v[In::a1],
        v[In::a2],
        v[In::m_n1],
        v[In::m_n2],
        v[In::k1],
        v[In::k2],
        v[In::c1],
        v[In::c2],
        v[In::p1],
        v[In::p2],
    ] = [j_y, a1, a2, m_n1, m_n2, k1, k2, c1, c2, p1, p2];
    v[In::b1] = given(v[In::b1]).unwrap_or(0.0);
    v[In::b2] = given(v[In::b2]).unwrap_or(0.0);
    v[In::rho] = j_y / (m_s * a1 * a2);
    v[In::eta] = k1 * a1 / (k2 * a2);
    v[In::l] = l;
    v[In::chi] = a2 / l;
    v[In::beta] = two_axle::beta_of(c1, c2, k1, k2);
    v[In::mn_ms] = (m_n1 + m_n2) / m_s;
    v[In::p_k] = two_axle::beta_of(p1, p2, k1, k2);
    ROAD.resolve(v, mode)
}
