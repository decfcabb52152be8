//! A row of a study's table while it is computed: its
//! outputs ([`Outputs`]), its [`Status`], and the blocks of rows ([`Chunk`], [`FrfRows`]) that
//! flow from the evaluation to a sink.

use std::borrow::Cow;

/// Capacity of a point's output vector: a model's outputs and the columns an optimisation
/// or a sample adds after them, at most 64, the bits of the set of requested outputs
/// (`Wanted`). (The inputs' capacity is the registered models', `models::MAX_INPUTS`.)
pub const MAX_OUTPUTS: usize = 64;

/// The outputs of one point, indexed like the model's output table; NaN where not computed.
pub type Outputs = [f64; MAX_OUTPUTS];

/// Outcome of one point: `Ok` or a short reason for the `status` column.
pub type Status = Result<(), Cow<'static, str>>;

/// The status text written for a good point.
pub const OK: &str = "ok";

/// Rows of the frequency-response table for the points of a chunk.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrfRows {
    /// Point index of each row.
    pub points: Vec<u64>,
    /// Frequency of each row \[Hz\].
    pub f: Vec<f64>,
    /// One vector per frequency-response column.
    pub columns: Vec<Vec<f64>>,
}

/// A block of consecutive points of one part, evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    /// The part the points belong to.
    pub part: u64,
    /// Whether this is the part's last chunk.
    pub last_in_part: bool,
    /// Point indices.
    pub points: Vec<u64>,
    /// Status of each point.
    pub status: Vec<Cow<'static, str>>,
    /// One vector per column of the schema after `point` and `status`: every input, then the
    /// requested outputs (labels and booleans encoded as numbers, see [`super::TableSchema`]).
    pub columns: Vec<Vec<f64>>,
    /// Frequency-response rows, when the study asks for them.
    pub frf: Option<FrfRows>,
}
