//! Parameter resolution: every grid point gives some inputs directly and some through ratios
//! (m_n/m_s, p/k, c/c_opt, ρ, η, l, χ, β, an ISO road class); this stage turns them into the
//! complete set, absolute and ratio alike, that the models take and the tables report.
//!
//! A parameter given two ways must agree (to 1e-9 relative), otherwise the point is
//! over-determined; a parameter given no way is under-determined. The structure (which keys
//! are given) is checked once per study by [`check`]; values per point by [`resolve`].

pub(crate) mod half_car;
pub(crate) mod pitch_plane;
pub(crate) mod quarter_car;
mod road;
mod two_axle;

use crate::schema::ModelKind;

pub use road::{ISO_N0, iso_class_roughness};

/// Capacity of a point's input vector (the largest model has 26 inputs).
pub const MAX_INPUTS: usize = 32;

/// The inputs of one point, indexed like the model's input list; NaN where not given.
pub type Values = [f64; MAX_INPUTS];

/// Why a point's inputs do not determine a car.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ResolveError {
    /// The keys involved.
    pub keys: Vec<&'static str>,
    /// What is wrong and what to do, with the values.
    pub message: String,
    /// The same without values, for the `status` column (so that statuses group).
    pub status: String,
}

impl ResolveError {
    fn new(keys: &[&'static str], message: String) -> Self {
        Self { keys: keys.to_vec(), status: message.clone(), message }
    }
}

/// Checks that the given keys determine every parameter (a study-level error otherwise).
pub fn check(model: ModelKind, given: &[bool], road: bool) -> Result<(), ResolveError> {
    let names: Vec<&'static str> = model.inputs().iter().map(|i| i.name).collect();
    let has = |key: &str| names.iter().position(|n| *n == key).is_some_and(|i| given[i]);
    match model {
        ModelKind::QuarterCar => quarter_car::check(&has)?,
        ModelKind::PitchPlane => pitch_plane::check(&has)?,
        ModelKind::HalfCar => half_car::check(&has)?,
    }
    if model != ModelKind::PitchPlane {
        road::check(&has, road)?;
    }
    Ok(())
}

/// Resolves one point: `values` holds the given inputs (NaN elsewhere) and receives every
/// input, absolute and ratio.
pub fn resolve(model: ModelKind, values: &mut Values) -> Result<(), ResolveError> {
    match model {
        ModelKind::QuarterCar => quarter_car::resolve(values),
        ModelKind::PitchPlane => pitch_plane::resolve(values),
        ModelKind::HalfCar => half_car::resolve(values),
    }
}

/// Relative tolerance within which two ways of giving a parameter agree.
const AGREE: f64 = 1e-9;

fn given(v: f64) -> Option<f64> {
    (!v.is_nan()).then_some(v)
}

/// The value of a parameter given directly (`direct`) and/or derived from other keys
/// (`derived`, described by `how`); they must agree when both are present.
fn one_of(
    name: &'static str,
    direct: f64,
    derived: Option<f64>,
    how: &str,
    keys: &[&'static str],
) -> Result<f64, ResolveError> {
    match (given(direct), derived) {
        (Some(a), Some(b)) => {
            let scale = a.abs().max(b.abs());
            if (a - b).abs() <= AGREE * scale || a.total_cmp(&b).is_eq() {
                Ok(a)
            } else {
                Err(ResolveError {
                    keys: keys.to_vec(),
                    message: format!("over-determined: `{name}` = {a} but {how} gives {b}; give only one of them"),
                    status: format!("over-determined: `{name}` disagrees with {how}"),
                })
            }
        }
        (Some(a), None) => Ok(a),
        (None, Some(b)) => Ok(b),
        (None, None) => Err(ResolveError::new(keys, format!("under-determined: give `{name}` or {how}"))),
    }
}

/// The structural counterpart of [`one_of`]: exactly the check that at least one way exists.
fn need(ok: bool, keys: &[&'static str], message: &str) -> Result<(), ResolveError> {
    if ok { Ok(()) } else { Err(ResolveError::new(keys, format!("under-determined: {message}"))) }
}
