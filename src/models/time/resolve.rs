//! The time-domain cars' resolution rules and car checks: each nonlinear element given with
//! its partners (a bilinear damper's two rates, a stop's gap and stiffness), a nonlinear
//! damper in place of its axle's linear one, then the frequency-domain car's own rules and
//! checks, followed by the nonlinear elements'.

use super::cars;
use super::point::Body;
use crate::models::{ModelError, Values};
use crate::table::{Mode, ResolveError, given};

/// The names of the nonlinear inputs of one axle, in the order of [`super::spec::Nl`], for
/// errors: the spec's own.
fn names(body: Body, axle: usize) -> [&'static str; 8] {
    let inputs = match body {
        Body::Quarter => cars::QUARTER.inputs,
        Body::Half => cars::HALF.inputs,
        Body::Full => cars::FULL.inputs,
    };
    std::array::from_fn(|k| inputs[body.nl(axle, k)].name)
}

/// The resolution of a time-domain car: each nonlinear damper gives its axle's linear-car
/// damping (the mean of c_bump and c_rebound; a curve's is set by the adapter, which knows
/// the curves), the stops come in pairs, then the car's own rules run. The road's PSD and
/// the full car's coherence are needed only by a synthesised profile, which the study's
/// validator checks: placeholders stand in for them while the car's rules run.
pub(crate) fn resolve(body: Body, v: &mut Values, mode: Mode) -> Result<(), ResolveError> {
    let (c_slots, ratio, c_names) = body.damping();
    let mut nonlinear = false;
    for axle in 0..body.axles() {
        let n = names(body, axle);
        let nl: [f64; 8] = std::array::from_fn(|k| v[body.nl(axle, k)]);
        let at = |k: usize| nl[k];
        let (bump, rebound, curve) = (given(at(0)), given(at(1)), given(at(2)));
        if bump.is_some() != rebound.is_some() {
            // the key given first, so that the error points at it
            let (given_key, missing) = if bump.is_none() { (n[1], n[0]) } else { (n[0], n[1]) };
            return Err(ResolveError::new(
                &[given_key, missing],
                format!("under-determined: a bilinear damper needs both `{}` and `{}`: give `{missing}`", n[0], n[1]),
            ));
        }
        if bump.is_some() && curve.is_some() {
            return Err(ResolveError::new(
                &[n[0], n[1], n[2]],
                format!("over-determined: give `{}` and `{}`, or `{}`, not both", n[0], n[1], n[2]),
            ));
        }
        if curve.is_none() && given(at(3)).is_some() {
            return Err(ResolveError::new(&[n[3]], format!("`{}` scales a damper curve: give `{}` too", n[3], n[2])));
        }
        for (gap, k) in [(4, 5), (6, 7)] {
            if given(at(gap)).is_some() != given(at(k)).is_some() {
                let (given_key, missing) = if given(at(gap)).is_some() { (n[gap], n[k]) } else { (n[k], n[gap]) };
                return Err(ResolveError::new(
                    &[given_key, missing],
                    format!(
                        "under-determined: a stop needs its gap `{}` and its stiffness `{}`: give `{missing}`",
                        n[gap], n[k]
                    ),
                ));
            }
        }
        if bump.is_none() && curve.is_none() {
            continue;
        }
        nonlinear = true;
        let c = c_slots[axle];
        if given(v[c]).is_some() {
            return Err(ResolveError::new(
                &[c_names[axle], if bump.is_some() { n[0] } else { n[2] }],
                format!("over-determined: a nonlinear damper replaces `{}`: remove it", c_names[axle]),
            ));
        }
        v[c] = match (bump, rebound) {
            (Some(b), Some(r)) => 0.5 * (b + r),
            _ => 1.0,
        };
        if curve.is_some() {
            v[body.nl(axle, 3)] = given(at(3)).unwrap_or(1.0);
        }
    }
    if nonlinear && given(v[ratio]).is_some() {
        let ratio_name = c_names[c_names.len() - 1];
        return Err(ResolveError::new(
            &[ratio_name],
            format!("over-determined: `{ratio_name}` gives the damping that a nonlinear damper replaces: remove it"),
        ));
    }
    let road = body.road();
    let no_psd = v[road.b].is_nan() && v[road.class].is_nan();
    if no_psd {
        v[road.b] = 1.0;
    }
    let no_coherence = body.coherence().filter(|&i| v[i].is_nan());
    if let Some(i) = no_coherence {
        v[i] = 0.0;
    }
    (body.base().resolve)(v, mode)?;
    // a curve's linear damping is the adapter's to set: until then it is unknown
    for axle in 0..body.axles() {
        if mode == Mode::Point && given(v[body.nl(axle, 2)]).is_some() {
            v[c_slots[axle]] = f64::NAN;
            v[ratio] = f64::NAN;
        }
    }
    if no_psd {
        v[road.b] = f64::NAN;
        v[road.w] = f64::NAN;
    }
    if let Some(i) = no_coherence {
        v[i] = f64::NAN;
    }
    Ok(())
}

/// Checks the car of a resolved point: the frequency-domain model's checks (an axle whose
/// damper is a curve, whose linear damping only the adapter knows, with a stand-in), then
/// the nonlinear elements'.
pub(crate) fn check_car(body: Body, v: &Values) -> Result<(), ModelError> {
    let mut w = *v;
    for axle in 0..body.axles() {
        let c = body.damping().0[axle];
        if given(w[body.nl(axle, 2)]).is_some() && w[c].is_nan() {
            w[c] = 0.0;
        }
    }
    (body.base().check_car)(&w)?;
    check_nonlinear(body, &w)
}

/// Checks the nonlinear elements' values.
pub(super) fn check_nonlinear(body: Body, v: &Values) -> Result<(), ModelError> {
    for axle in 0..body.axles() {
        let n = names(body, axle);
        let c = v[body.damping().0[axle]];
        if !c.is_finite() {
            let name = body.damping().2[axle];
            return Err(ModelError::InvalidParameter {
                name,
                value: c,
                requirement: "must be finite in the time domain",
            });
        }
        for k in [0, 1, 3, 4, 5, 6, 7] {
            let x = v[body.nl(axle, k)];
            if given(x).is_some() && !(x.is_finite() && x >= 0.0) {
                return Err(ModelError::InvalidParameter {
                    name: n[k],
                    value: x,
                    requirement: "must be finite and >= 0",
                });
            }
        }
    }
    Ok(())
}
