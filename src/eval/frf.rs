//! The frequency-response table: for every point, the modulus and phase of its gains at
//! log-spaced frequencies (the curves of Figs. 10.7–10.13).

use super::Field;
use crate::schema::{Kind, ModelKind};

/// The frequencies of a study's frequency-response table.
#[derive(Clone, Debug, PartialEq)]
pub struct FrfGrid {
    /// Frequencies [Hz].
    pub f: Vec<f64>,
}

impl FrfGrid {
    /// `n` log-spaced frequencies over `[lo, hi]` Hz, endpoints exact.
    pub fn new(lo: f64, hi: f64, n: usize) -> Self {
        let (a, b) = (lo.ln(), hi.ln());
        let f = (0..n)
            .map(|i| match i {
                0 => lo,
                _ if i + 1 == n => hi,
                _ => (a + (b - a) * i as f64 / (n - 1) as f64).exp(),
            })
            .collect();
        Self { f }
    }
}

const fn field(name: &'static str, unit: &'static str) -> Field {
    Field { name, unit, kind: Kind::F64 }
}

const QUARTER_CAR: &[Field] = &[
    field("body_acc", "1/s^2"),
    field("body_acc_phase", "rad"),
    field("tyre_load", "1"),
    field("tyre_load_phase", "rad"),
    field("travel", "1"),
    field("travel_phase", "rad"),
    field("z", "1"),
    field("z_phase", "rad"),
    field("y", "1"),
    field("y_phase", "rad"),
];

const HALF_CAR: &[Field] = &[
    field("seat_acc", "1/s^2"),
    field("seat_acc_phase", "rad"),
    field("pitch_acc", "rad/(m s^2)"),
    field("pitch_acc_phase", "rad"),
    field("tyre_load_1", "N/m"),
    field("tyre_load_1_phase", "rad"),
    field("tyre_load_2", "N/m"),
    field("tyre_load_2_phase", "rad"),
    field("travel_1", "1"),
    field("travel_1_phase", "rad"),
    field("travel_2", "1"),
    field("travel_2_phase", "rad"),
];

/// The frequency-response columns of a model (after `point` and `f`): gains per unit road
/// amplitude H, modulus then phase. The quarter car's `body_acc` is Ω²|G_z| [1/s²] and
/// `tyre_load` is N/(pH) (10.28); the half car's are per unit front-wheel road amplitude, the
/// rear wheel seeing it delayed by l/u.
pub fn fields(model: ModelKind) -> Vec<Field> {
    match model {
        ModelKind::QuarterCar => QUARTER_CAR.to_vec(),
        ModelKind::HalfCar => HALF_CAR.to_vec(),
        ModelKind::PitchPlane => Vec::new(),
    }
}
