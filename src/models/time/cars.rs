//! The three time-domain cars as the engine, the validator and the listing see them: each
//! a [`ModelSpec`] named like its frequency-domain model, whose inputs are that model's
//! followed by the nonlinear elements, and whose outputs are the time-domain statistics.

use super::point::Body;
use super::resolve::{check_car, resolve};
use super::spec::{FULLS, HALFS, NONLINEAR, NONLINEAR2, QUARTERS, concat};
use crate::models::{ModelSpec, NamedInput, full_car, half_car, quarter_car};
use crate::table::InputSpec;

pub(crate) const Q_INPUTS: [InputSpec; quarter_car::spec::INPUTS.len() + NONLINEAR.len()] =
    concat(quarter_car::spec::INPUTS, NONLINEAR);
pub(crate) const H_INPUTS: [InputSpec; half_car::spec::INPUTS.len() + NONLINEAR2.len()] =
    concat(half_car::spec::INPUTS, NONLINEAR2);
pub(crate) const F_INPUTS: [InputSpec; full_car::spec::INPUTS.len() + NONLINEAR2.len()] =
    concat(full_car::spec::INPUTS, NONLINEAR2);

/// The `damper` inputs (kind `Kind::Named`): each names a curve of the study's `[dampers]`.
const DAMPER_CURVES: NamedInput = NamedInput {
    not_a_string: ("expected the name of a [dampers] curve", "a string"),
    unknown: |name| {
        (
            format!("no damper curve {name} in [dampers]"),
            "name a curve of [dampers], e.g. [dampers] soft = { v = [-1.0, 0.0, 1.0], f = [-3000.0, 0.0, 1500.0] }"
                .to_string(),
        )
    },
};

/// Why the exact frequency-domain path does not apply.
const NOT_EXACT: &str = "[road] method applies to the frequency domain: a [time] study is integrated in time";

/// The quarter car in the time domain.
pub const QUARTER: ModelSpec = ModelSpec {
    name: "quarter_car",
    doc: "the quarter car (k | c | b) in the time domain: nonlinear dampers, stops, tyre lift-off",
    inputs: &Q_INPUTS,
    outputs: QUARTERS,
    frf: &[],
    road: Ok(()),
    exact: Err(NOT_EXACT),
    labels: Some(quarter_car::labels::plain_form_only(|v, _| check_car(Body::Quarter, v))),
    named: Some(DAMPER_CURVES),
    part_points: 256,
    headline: &["vdv_body_acc_wk", "rms_body_acc_wk", "min_tyre_load"],
    resolve: |v, mode| resolve(Body::Quarter, v, mode),
    check_car: |v| check_car(Body::Quarter, v),
};

/// The half car in the time domain.
pub const HALF: ModelSpec = ModelSpec {
    name: "half_car",
    doc: "the half car in the time domain: nonlinear dampers, stops, tyre lift-off",
    inputs: &H_INPUTS,
    outputs: HALFS,
    frf: &[],
    road: Ok(()),
    exact: Err(NOT_EXACT),
    labels: None,
    named: Some(DAMPER_CURVES),
    part_points: 128,
    headline: &["vdv_seat_acc_wk", "rms_seat_acc_wk", "min_tyre_load_1"],
    resolve: |v, mode| resolve(Body::Half, v, mode),
    check_car: |v| check_car(Body::Half, v),
};

/// The full car in the time domain.
pub const FULL: ModelSpec = ModelSpec {
    name: "full_car",
    doc: "the full car in the time domain: nonlinear dampers, stops, tyre lift-off, two tracks",
    inputs: &F_INPUTS,
    outputs: FULLS,
    frf: &[],
    road: Ok(()),
    exact: Err(NOT_EXACT),
    labels: None,
    named: Some(DAMPER_CURVES),
    part_points: 64,
    headline: &["vdv_seat_acc_wk", "rms_seat_acc_wk", "min_tyre_load_fl"],
    resolve: |v, mode| resolve(Body::Full, v, mode),
    check_car: |v| check_car(Body::Full, v),
};
