//! Resolution of a row's inputs: every point gives some inputs directly and some through
//! ratios (m_n/m_s, p/k, c/c_opt, ρ, η, l, χ, β, an ISO road class); a model's resolution
//! turns them into the complete set, absolute and ratio alike, that its physics takes and its
//! table reports.
//!
//! A parameter given two ways must agree (to 1e-9 relative), otherwise the point is
//! over-determined; a parameter given no way is under-determined. A model writes these rules
//! once, with [`Mode::one_of`] and [`Mode::need`]: the same rules resolve a point and check a
//! study's structure.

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
    /// An error whose message is also its status.
    pub fn new(keys: &[&'static str], message: String) -> Self {
        Self { keys: keys.to_vec(), status: message.clone(), message }
    }
}

/// Relative tolerance within which two ways of giving a parameter agree.
const AGREE: f64 = 1e-9;

/// `Some(v)` unless v is NaN (not given).
pub fn given(v: f64) -> Option<f64> {
    (!v.is_nan()).then_some(v)
}

/// How a model's rules run. A model writes its resolution once; run on a point's values it
/// resolves the point, run on placeholder values for the keys a study gives it checks the
/// study's structure (is every parameter determined?) before any point exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Resolving a point: two ways of giving a parameter that disagree are an error.
    Point,
    /// Checking a study's structure on placeholders: only a parameter given no way (or keys
    /// that exclude each other) is an error. `road`: whether the study has a `[road]`.
    Structure {
        /// The study has a `[road]` table.
        road: bool,
    },
}

impl Mode {
    /// The value of a parameter given directly (`direct`, NaN when not) and/or derived from
    /// other keys (`derived`, described by `how`); they must agree when both are present
    /// (on a point).
    pub fn one_of(
        self,
        name: &'static str,
        direct: f64,
        derived: Option<f64>,
        how: &str,
        keys: &[&'static str],
    ) -> Result<f64, ResolveError> {
        match (given(direct), derived) {
            (Some(a), Some(b)) => {
                let scale = a.abs().max(b.abs());
                if self != Mode::Point || (a - b).abs() <= AGREE * scale || a.total_cmp(&b).is_eq() {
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

    /// Requires `ok` (a way to determine the parameters `keys`), or says what to give.
    pub fn need(self, ok: bool, keys: &[&'static str], message: &str) -> Result<(), ResolveError> {
        if ok { Ok(()) } else { Err(ResolveError::new(keys, format!("under-determined: {message}"))) }
    }
}
