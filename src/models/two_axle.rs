//! Resolution shared by the two-axle models: geometry from any two of a1, a2, l, χ = a2/l;
//! J_y or ρ = J_y/(m_s a1 a2) (10.80); axle stiffnesses from two of k1, k2, η = k1a1/(k2a2)
//! (10.81); dampers c1, c2 or β = c1/k1 = c2/k2 (10.70).

use crate::table::{Mode, ResolveError, given};

/// The inputs every two-axle model shares (the pitch plane, the half car, the full car), one
/// definition each so that their units and descriptions cannot drift apart.
pub mod inputs {
    use crate::table::InputSpec;

    /// Sprung mass m_s \[kg\].
    pub const M_S: InputSpec = InputSpec::new("kg", "sprung mass");
    /// Pitch moment of inertia J_y about G_s [kg m²].
    pub const J_Y: InputSpec = InputSpec::new("kg m^2", "pitch moment of inertia about G_s");
    /// Front axle's distance a1 ahead of G_s \[m\].
    pub const A1: InputSpec = InputSpec::new("m", "distance of the front axle ahead of G_s");
    /// Rear axle's distance a2 behind G_s \[m\].
    pub const A2: InputSpec = InputSpec::new("m", "distance of the rear axle behind G_s");
    /// Dynamic index ρ = J_y/(m_s a1 a2) (10.80).
    pub const RHO: InputSpec = InputSpec::new("1", "dynamic index J_y/(m_s a1 a2) (10.80)");
    /// Stiffness ratio η = k1 a1/(k2 a2) (10.81).
    pub const ETA: InputSpec = InputSpec::new("1", "stiffness ratio k1 a1/(k2 a2) (10.81)");
    /// Wheelbase l = a1 + a2 \[m\].
    pub const L: InputSpec = InputSpec::new("m", "wheelbase a1 + a2");
    /// χ = a2/l.
    pub const CHI: InputSpec = InputSpec::new("1", "a2 / l");
    /// Proportional damping β = c1/k1 = c2/k2 \[s\] (10.70).
    pub const BETA: InputSpec = InputSpec::new("s", "proportional damping c1/k1 = c2/k2 (10.70)");
}

/// The body of a two-axle car from its given values (NaN when not), in the order m_s, a1,
/// a2, l, χ, J_y, ρ: the sprung mass, required, then the axles' distances ([`geometry`])
/// and the pitch inertia ([`inertia`]); (m_s, a1, a2, J_y).
pub(super) fn body(mode: Mode, [m_s, a1, a2, l, chi, j_y, rho]: [f64; 7]) -> Result<[f64; 4], ResolveError> {
    mode.need(given(m_s).is_some(), &["m_s"], "give the sprung mass `m_s`")?;
    let (a1, a2) = geometry(mode, a1, a2, l, chi)?;
    let j_y = inertia(mode, j_y, rho, m_s, a1, a2)?;
    Ok([m_s, a1, a2, j_y])
}

/// (a1, a2) from whichever of a1, a2, l, χ are given (NaN when not), checked for agreement.
fn geometry(mode: Mode, a1: f64, a2: f64, l: f64, chi: f64) -> Result<(f64, f64), ResolveError> {
    let keys = &["a1", "a2", "l", "chi"];
    let (ga1, ga2, gl, gchi) = (given(a1), given(a2), given(l), given(chi));
    let n = [ga1, ga2, gl, gchi].iter().filter(|x| x.is_some()).count();
    mode.need(n >= 2, keys, "give two of `a1`, `a2`, `l`, `chi` (for example `l` and `chi`)")?;
    let (r1, r2) = match (ga1, ga2, gl, gchi) {
        (Some(a1), Some(a2), _, _) => (a1, a2),
        (_, _, Some(l), Some(chi)) => (l * (1.0 - chi), l * chi),
        (Some(a1), _, Some(l), _) => (a1, l - a1),
        (_, Some(a2), Some(l), _) => (l - a2, a2),
        (Some(a1), _, _, Some(chi)) => (a1, a1 * chi / (1.0 - chi)),
        (_, Some(a2), _, Some(chi)) => (a2 * (1.0 - chi) / chi, a2),
        _ => return Err(ResolveError::new(keys, "under-determined: give two of `a1`, `a2`, `l`, `chi`".into())),
    };
    mode.one_of("a1", a1, Some(r1), "the other geometry keys", keys)?;
    mode.one_of("a2", a2, Some(r2), "the other geometry keys", keys)?;
    mode.one_of("l", l, Some(r1 + r2), "`a1` + `a2`", keys)?;
    mode.one_of("chi", chi, Some(r2 / (r1 + r2)), "`a2`/(`a1` + `a2`)", keys)?;
    Ok((r1, r2))
}

/// J_y from J_y or ρ.
fn inertia(mode: Mode, j_y: f64, rho: f64, m_s: f64, a1: f64, a2: f64) -> Result<f64, ResolveError> {
    mode.need(given(j_y).is_some() || given(rho).is_some(), &["J_y", "rho"], "give `J_y` or `rho`")?;
    mode.one_of("J_y", j_y, given(rho).map(|r| r * m_s * a1 * a2), "`rho`·`m_s`·`a1`·`a2`", &["J_y", "rho"])
}

/// (k1, k2) from two of k1, k2, η.
pub(super) fn axle_stiffness(
    mode: Mode,
    k1: f64,
    k2: f64,
    eta: f64,
    a1: f64,
    a2: f64,
) -> Result<(f64, f64), ResolveError> {
    let keys = &["k1", "k2", "eta"];
    let n = [k1, k2, eta].iter().filter(|x| given(**x).is_some()).count();
    mode.need(n >= 2, keys, "give two of `k1`, `k2`, `eta`")?;
    let (r1, r2) = match (given(k1), given(k2), given(eta)) {
        (Some(k1), Some(k2), _) => (k1, k2),
        (Some(k1), None, Some(eta)) => (k1, k1 * a1 / (eta * a2)),
        (None, Some(k2), Some(eta)) => (eta * k2 * a2 / a1, k2),
        _ => return Err(ResolveError::new(keys, "under-determined: give two of `k1`, `k2`, `eta`".into())),
    };
    mode.one_of("eta", eta, Some(r1 * a1 / (r2 * a2)), "`k1`·`a1`/(`k2`·`a2`)", keys)?;
    Ok((r1, r2))
}

/// (c1, c2) from c1, c2 or β.
pub(super) fn dampers(mode: Mode, c1: f64, c2: f64, beta: f64, k1: f64, k2: f64) -> Result<(f64, f64), ResolveError> {
    let b = given(beta);
    mode.need(
        (given(c1).is_some() && given(c2).is_some()) || b.is_some(),
        &["c1", "c2", "beta"],
        "give `c1` and `c2`, or `beta` (beta = 0 for an undamped car)",
    )?;
    let c1 = mode.one_of("c1", c1, b.map(|b| b * k1), "`beta`·`k1`", &["c1", "beta"])?;
    let c2 = mode.one_of("c2", c2, b.map(|b| b * k2), "`beta`·`k2`", &["c2", "beta"])?;
    Ok((c1, c2))
}

/// β reported for a point: c1/k1 when it equals c2/k2, NaN (not proportional) otherwise.
pub(super) fn beta_of(c1: f64, c2: f64, k1: f64, k2: f64) -> f64 {
    let (b1, b2) = (c1 / k1, c2 / k2);
    if (b1 - b2).abs() <= 1e-9 * b1.abs().max(b2.abs()) { b1 } else { f64::NAN }
}
