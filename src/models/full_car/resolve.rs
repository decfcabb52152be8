//! Full car: the half car's rules for the body and the axles (geometry, J_y/ρ, two of k1, k2,
//! η, dampers c1, c2 or β, the wheels m_n1, m_n2 or m_n/m_s, the tyres p1, p2 or p/k), each
//! per wheel: m_n/m_s is the total unsprung mass of the four wheels over the sprung mass,
//! split between the axles as the sprung mass is (10.9) and equally between an axle's two
//! wheels. Roll needs J_x or the roll gyradius r_x (J_x = m_s r_x²), the tracks t1, t2, the
//! seat (x_seat, y_seat) and, with a road, the tracks' `coherence`; inerters b1, b2 and the
//! anti-roll bars k_arb1, k_arb2 default to 0.

use super::spec::{In, ROAD};

use crate::models::Values;
use crate::models::two_axle::{self, axle_stiffness, dampers};
use crate::table::{Mode, ResolveError, given};

pub(super) fn resolve(v: &mut Values, mode: Mode) -> Result<(), ResolveError> {
    let has = |slot: In| given(v[slot]).is_some();
    let coherence = has(In::coherence);
    let body = [In::m_s, In::a1, In::a2, In::l, In::chi, In::J_y, In::rho].map(|slot| v[slot]);
    let [m_s, a1, a2, j_y] = two_axle::body(mode, body)?;
    let l = a1 + a2;
    mode.need(has(In::J_x) || has(In::r_x), &["J_x", "r_x"], "give the roll inertia `J_x` or the roll gyradius `r_x`")?;
    let j_x =
        mode.one_of("J_x", v[In::J_x], given(v[In::r_x]).map(|r| m_s * r * r), "`m_s`·`r_x`²", &["J_x", "r_x"])?;
    mode.need(has(In::t1) && has(In::t2), &["t1", "t2"], "give the track widths `t1` and `t2` [m]")?;
    let (k1, k2) = axle_stiffness(mode, v[In::k1], v[In::k2], v[In::eta], a1, a2)?;
    let (c1, c2) = dampers(mode, v[In::c1], v[In::c2], v[In::beta], k1, k2)?;
    mode.need(
        (has(In::m_n1) && has(In::m_n2)) || has(In::mn_ms),
        &["m_n1", "m_n2", "mn_ms"],
        "give `m_n1` and `m_n2` (each wheel), or `mn_ms`",
    )?;
    mode.need((has(In::p1) && has(In::p2)) || has(In::p_k), &["p1", "p2", "p_k"], "give `p1` and `p2`, or `p_k`")?;
    mode.need(
        has(In::x_seat) && has(In::y_seat),
        &["x_seat", "y_seat"],
        "give the seat position `x_seat` [m from G_s, positive rearward] and `y_seat` [m, positive to the left]",
    )?;
    let ratio = given(v[In::mn_ms]);
    let share = |a: f64| ratio.map(|r| r * m_s * a / (2.0 * l));
    let m_n1 = mode.one_of("m_n1", v[In::m_n1], share(a2), "`mn_ms`·`m_s`·a2/(2l)", &["m_n1", "mn_ms"])?;
    let m_n2 = mode.one_of("m_n2", v[In::m_n2], share(a1), "`mn_ms`·`m_s`·a1/(2l)", &["m_n2", "mn_ms"])?;
    let pk = given(v[In::p_k]);
    let p1 = mode.one_of("p1", v[In::p1], pk.map(|r| r * k1), "`p_k`·`k1`", &["p1", "p_k"])?;
    let p2 = mode.one_of("p2", v[In::p2], pk.map(|r| r * k2), "`p_k`·`k2`", &["p2", "p_k"])?;
    [v[In::J_x], v[In::J_y], v[In::a1], v[In::a2], v[In::m_n1], v[In::m_n2]] = [j_x, j_y, a1, a2, m_n1, m_n2];
    [v[In::k1], v[In::k2], v[In::c1], v[In::c2], v[In::p1], v[In::p2]] = [k1, k2, c1, c2, p1, p2];
    for slot in [In::b1, In::b2, In::k_arb1, In::k_arb2] {
        v[slot] = given(v[slot]).unwrap_or(0.0);
    }
    v[In::rho] = j_y / (m_s * a1 * a2);
    v[In::eta] = k1 * a1 / (k2 * a2);
    v[In::l] = l;
    v[In::chi] = a2 / l;
    v[In::beta] = two_axle::beta_of(c1, c2, k1, k2);
    v[In::mn_ms] = 2.0 * (m_n1 + m_n2) / m_s;
    v[In::p_k] = two_axle::beta_of(p1, p2, k1, k2);
    v[In::r_x] = (j_x / m_s).sqrt();
    if let Mode::Structure { road: true } = mode {
        mode.need(
            coherence,
            &["coherence"],
            "give the tracks' `coherence` in [road]: \"identical\", \"independent\" or \"isotropic\" (or as an axis)",
        )?;
    }
    ROAD.resolve(v, mode)
}
