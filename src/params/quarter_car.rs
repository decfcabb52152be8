//! Quarter car: m_s, k required; m_n or m_n/m_s; p or p/k; c or c/c_opt (c_opt of 10.43,
//! from m_s, k and p); b defaults to 0.

use super::{ResolveError, Values, given, need, one_of, road};

pub(crate) const M_S: usize = 0;
pub(crate) const M_N: usize = 1;
pub(crate) const K: usize = 2;
pub(crate) const C: usize = 3;
pub(crate) const B: usize = 4;
pub(crate) const P: usize = 5;
pub(crate) const MN_MS: usize = 6;
pub(crate) const P_K: usize = 7;
pub(crate) const C_COPT: usize = 8;
pub(crate) const U: usize = 9;
pub(crate) const ROAD_B: usize = 10;
pub(crate) const ROAD_W: usize = 11;
pub(crate) const ROAD_CLASS: usize = 12;
pub(crate) const LAYOUT: usize = 13;
/// The first of the layout elements k_s, c_s, b_s, k_n, c_n, b_n.
pub(crate) const K_S: usize = 14;

pub(super) fn check(has: &dyn Fn(&str) -> bool) -> Result<(), ResolveError> {
    need(has("m_s"), &["m_s"], "give the sprung mass `m_s`")?;
    need(has("k"), &["k"], "give the suspension stiffness `k`")?;
    need(has("m_n") || has("mn_ms"), &["m_n", "mn_ms"], "give `m_n` or `mn_ms`")?;
    need(has("p") || has("p_k"), &["p", "p_k"], "give `p` or `p_k`")?;
    // with layouts, whether the damper `c` is needed is checked against the layouts
    need(
        has("c") || has("c_copt") || has("layout"),
        &["c", "c_copt"],
        "give `c` or `c_copt` (c = inf is a stuck damper)",
    )
}

pub(super) fn resolve(v: &mut Values) -> Result<(), ResolveError> {
    let (m_s, k) = (v[M_S], v[K]);
    let m_n = one_of("m_n", v[M_N], given(v[MN_MS]).map(|r| r * m_s), "`mn_ms`·`m_s`", &["m_n", "mn_ms"])?;
    let p = one_of("p", v[P], given(v[P_K]).map(|r| r * k), "`p_k`·`k`", &["p", "p_k"])?;
    let c_opt = crate::models::quarter_car::c_opt(m_s, k, p);
    // a layout without the damper `c` leaves it undetermined (NaN), which is fine
    let c = if v[C].is_nan() && v[C_COPT].is_nan() {
        f64::NAN
    } else {
        one_of("c", v[C], given(v[C_COPT]).map(|r| r * c_opt), "`c_copt`·c_opt", &["c", "c_copt"])?
    };
    v[M_N] = m_n;
    v[P] = p;
    v[C] = c;
    v[B] = given(v[B]).unwrap_or(0.0);
    v[MN_MS] = m_n / m_s;
    v[P_K] = p / k;
    v[C_COPT] = c / c_opt;
    road::resolve(v, ROAD_B, ROAD_W, ROAD_CLASS);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::ModelKind;

    #[test]
    fn indices_match_schema() {
        let m = ModelKind::QuarterCar;
        for (i, name) in [
            (M_S, "m_s"),
            (M_N, "m_n"),
            (K, "k"),
            (C, "c"),
            (B, "b"),
            (P, "p"),
            (MN_MS, "mn_ms"),
            (P_K, "p_k"),
            (C_COPT, "c_copt"),
            (ROAD_B, "B"),
            (ROAD_W, "w"),
            (ROAD_CLASS, "class"),
            (U, "u"),
            (LAYOUT, "layout"),
            (K_S, "k_s"),
            (K_S + 5, "b_n"),
        ] {
            assert_eq!(m.inputs()[i].name, name);
        }
    }

    #[test]
    fn ratios_resolve_and_disagreement_is_reported() {
        let mut v = [f64::NAN; super::super::MAX_INPUTS];
        v[M_S] = 1000.0;
        v[K] = 70e3;
        v[MN_MS] = 0.1;
        v[P_K] = 8.0;
        v[C_COPT] = 1.0;
        resolve(&mut v).unwrap();
        assert!((v[M_N] - 100.0).abs() < 1e-12 && (v[P] - 560e3).abs() < 1e-9);
        assert!((v[C] - 6614.378).abs() < 1e-3);
        let mut w = v;
        w[M_N] = 120.0;
        w[C] = f64::NAN;
        let err = resolve(&mut w).unwrap_err();
        assert!(err.message.contains("over-determined") && err.keys.contains(&"mn_ms"), "{err}");
    }
}
