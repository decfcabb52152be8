//! Quarter car: m_s, k required; m_n or m_n/m_s; p or p/k; c or c/c_opt (c_opt of 10.43,
//! from m_s, k and p); b defaults to 0.

use super::spec::{In, ROAD};

use crate::models::Values;
use crate::table::{Mode, ResolveError, given};

pub(super) fn resolve(v: &mut Values, mode: Mode) -> Result<(), ResolveError> {
    let has = |slot: In| given(v[slot]).is_some();
    mode.need(has(In::m_s), &["m_s"], "give the sprung mass `m_s`")?;
    mode.need(has(In::k), &["k"], "give the suspension stiffness `k`")?;
    mode.need(has(In::m_n) || has(In::mn_ms), &["m_n", "mn_ms"], "give `m_n` or `mn_ms`")?;
    mode.need(has(In::p) || has(In::p_k), &["p", "p_k"], "give `p` or `p_k`")?;
    // with layouts, whether the damper `c` is needed is checked against the layouts
    mode.need(
        has(In::c) || has(In::c_copt) || has(In::layout),
        &["c", "c_copt"],
        "give `c` or `c_copt` (c = inf is a stuck damper)",
    )?;
    let (m_s, k) = (v[In::m_s], v[In::k]);
    let m_n =
        mode.one_of("m_n", v[In::m_n], given(v[In::mn_ms]).map(|r| r * m_s), "`mn_ms`·`m_s`", &["m_n", "mn_ms"])?;
    let p = mode.one_of("p", v[In::p], given(v[In::p_k]).map(|r| r * k), "`p_k`·`k`", &["p", "p_k"])?;
    let c_opt = crate::models::quarter_car::c_opt(m_s, k, p);
    // a layout without the damper `c` leaves it undetermined (NaN), which is fine
    let c = if v[In::c].is_nan() && v[In::c_copt].is_nan() {
        f64::NAN
    } else {
        mode.one_of("c", v[In::c], given(v[In::c_copt]).map(|r| r * c_opt), "`c_copt`·c_opt", &["c", "c_copt"])?
    };
    v[In::m_n] = m_n;
    v[In::p] = p;
    v[In::c] = c;
    v[In::b] = given(v[In::b]).unwrap_or(0.0);
    v[In::mn_ms] = m_n / m_s;
    v[In::p_k] = p / k;
    v[In::c_copt] = c / c_opt;
    ROAD.resolve(v, mode)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_resolve_and_disagreement_is_reported() {
        let mut v = [f64::NAN; crate::models::MAX_INPUTS];
        v[In::m_s] = 1000.0;
        v[In::k] = 70e3;
        v[In::mn_ms] = 0.1;
        v[In::p_k] = 8.0;
        v[In::c_copt] = 1.0;
        resolve(&mut v, Mode::Point).unwrap();
        assert!((v[In::m_n] - 100.0).abs() < 1e-12 && (v[In::p] - 560e3).abs() < 1e-9);
        assert!((v[In::c] - 6614.378).abs() < 1e-3);
        let mut w = v;
        w[In::m_n] = 120.0;
        w[In::c] = f64::NAN;
        let err = resolve(&mut w, Mode::Point).unwrap_err();
        assert!(err.message.contains("over-determined") && err.keys.contains(&"mn_ms"), "{err}");
    }
}
