//! The chapter's ride models, one folder each with its equations and units:
//! [`quarter_car`] (sections 10.2–10.3, with inerter and the suspension layouts of 10.4),
//! [`pitch_plane`] (bounce and pitch on rigid tyres, sections 10.6–10.9), [`half_car`]
//! (the 4-DOF model of eqs. 10.5–10.8) and [`full_car`] (7 DOF: roll, anti-roll bars and a
//! two-track road). Each folder holds the model's physics, its
//! specification (`spec.rs`: the inputs, outputs and frequency-response fields of its table,
//! with named slots), its resolution of ratios (`resolve.rs`), its road spectra and its
//! adapter to the engine (`point.rs`); this file registers them ([`ModelKind`]). Models map
//! parameters to outputs; they know nothing of grids, threads or files.

pub mod adapter;
pub mod dense;
pub mod full_car;
pub mod geometry;
pub mod half_car;
pub mod network;
pub mod pitch_plane;
pub mod quarter_car;
pub mod time;
pub(crate) mod two_axle;

use crate::road::Road;

use crate::table::{Column, Field, FrfRows, InputSpec, Kind, MAX_OUTPUTS, Mode, ResolveError, Status};
use std::borrow::Cow;
use std::fmt;

pub use crate::table::ModelError;

/// The one registration of every model: its variant and doc, its specification and its
/// table of inputs, the adapter that evaluates its points, and its domain. [`ModelKind`],
/// [`ModelKind::ALL`], [`ModelKind::TIME`], [`ModelKind::spec`], [`ModelKind::visit`],
/// [`ModelKind::visit_pair`] and the capacity of a row, [`MAX_INPUTS`], are generated from
/// this table; adding a model is one row here (see ARCHITECTURE.md, "How to add a model").
macro_rules! register_models {
    ($($(#[doc = $doc:literal])* $name:ident => $spec:expr, $inputs:expr, $points:expr, $domain:ident;)*) => {
        /// Capacity of a point's input vector: the most inputs a registered model has. (The
        /// specifications hold functions of [`Values`], whose size cannot depend on them: it
        /// is read from the rows' tables of inputs, each checked below to be as long as its
        /// specification's.)
        pub const MAX_INPUTS: usize = {
            let counts = [$($inputs.len()),*];
            let (mut most, mut i) = (0, 0);
            while i < counts.len() {
                if counts[i] > most {
                    most = counts[i];
                }
                i += 1;
            }
            most
        };

        /// A model a study can name (`model = "…"`), registered in `register_models!`.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum ModelKind {
            $($(#[doc = $doc])* $name,)*
        }

        impl ModelKind {
            /// Every frequency-domain model, in the order the documentation lists them (each
            /// of the three cars also has a time-domain model, [`Self::TIME`]).
            pub const ALL: &'static [ModelKind] = register_models!(@only frequency $($name $domain)*);

            /// The time-domain models, named like their frequency-domain ones: a study selects
            /// them with a `[time]` table.
            pub const TIME: &'static [ModelKind] = register_models!(@only time $($name $domain)*);

            /// The model's specification.
            pub fn spec(self) -> &'static ModelSpec {
                match self {
                    $(ModelKind::$name => &$spec,)*
                }
            }

            /// Runs `f` with the model's adapter for a study's configuration.
            pub fn visit<R>(self, config: &ModelConfig, f: impl ModelVisitor<Output = R>) -> R {
                match self {
                    $(ModelKind::$name => f.visit(&($points)(config)),)*
                }
            }

            /// Runs `f` with two adapters of the model, for two configurations (an
            /// optimisation's search, which computes only what it needs, and its full row).
            pub fn visit_pair<R>(
                self,
                first: &ModelConfig,
                second: &ModelConfig,
                f: impl PairVisitor<Output = R>,
            ) -> R {
                match self {
                    $(ModelKind::$name => f.visit(&($points)(first), &($points)(second)),)*
                }
            }
        }

        // a row's inputs are sized by the registered tables, each its specification's length; a
        // model with more outputs than a row holds fails to compile here, at its registration
        $(const _: () = assert!(
            $spec.inputs.len() == $inputs.len() && $spec.outputs.len() <= MAX_OUTPUTS,
            concat!("model ", stringify!($name), ": its inputs are not its specification's, or it has more outputs than a row holds (table::row)")
        );)*
    };
    // the variants of one domain, in the table's order
    (@only $want:ident $($name:ident $domain:ident)*) => {{
        const ROWS: &[(ModelKind, bool)] =
            &[$((ModelKind::$name, register_models!(@is $want $domain)),)*];
        const COUNT: usize = {
            let (mut n, mut i) = (0, 0);
            while i < ROWS.len() {
                n += ROWS[i].1 as usize;
                i += 1;
            }
            n
        };
        const ONLY: [ModelKind; COUNT] = {
            let mut out = [ROWS[0].0; COUNT];
            let (mut n, mut i) = (0, 0);
            while i < ROWS.len() {
                if ROWS[i].1 {
                    out[n] = ROWS[i].0;
                    n += 1;
                }
                i += 1;
            }
            out
        };
        &ONLY
    }};
    (@is frequency frequency) => { true };
    (@is time time) => { true };
    (@is $want:ident $domain:ident) => { false };
}

register_models! {
    /// `quarter_car`: the book's full car as a quarter car, Fig. 10.4.
    QuarterCar => quarter_car::SPEC, quarter_car::spec::INPUTS, quarter_car::QuarterCarPoints::new, frequency;
    /// `pitch_plane`: bounce and pitch on rigid tyres, Fig. 10.15.
    PitchPlane => pitch_plane::SPEC, pitch_plane::spec::INPUTS, pitch_plane::PitchPlanePoints::new, frequency;
    /// `half_car`: the 4-DOF model of eqs. 10.5–10.8.
    HalfCar => half_car::SPEC, half_car::spec::INPUTS, half_car::HalfCarPoints::new, frequency;
    /// `full_car`: the 7-DOF car with roll, anti-roll bars and a two-track road.
    FullCar => full_car::SPEC, full_car::spec::INPUTS, full_car::FullCarPoints::new, frequency;
    /// `quarter_car` with `[time]`: integrated in time.
    QuarterCarTime => time::cars::QUARTER, time::cars::Q_INPUTS, time::TimePoints::<time::QuarterBody>::new, time;
    /// `half_car` with `[time]`.
    HalfCarTime => time::cars::HALF, time::cars::H_INPUTS, time::TimePoints::<time::HalfBody>::new, time;
    /// `full_car` with `[time]`.
    FullCarTime => time::cars::FULL, time::cars::F_INPUTS, time::TimePoints::<time::FullBody>::new, time;
}

impl ModelKind {
    /// The model in the time domain (a study with `[time]`), `None` for the pitch plane,
    /// which has no tyres: the time-domain model of the same name.
    pub fn in_time(self) -> Option<ModelKind> {
        Self::TIME.iter().copied().find(|m| m.name() == self.name())
    }

    /// Whether the model is integrated in time.
    pub fn is_time(self) -> bool {
        Self::TIME.contains(&self)
    }

    /// The name used in study files.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// Parses a study file's `model` value.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|m| m.name() == name)
    }

    /// The model's input parameters.
    pub fn inputs(self) -> &'static [InputSpec] {
        self.spec().inputs
    }

    /// The model's output columns.
    pub fn outputs(self) -> &'static [Column] {
        self.spec().outputs
    }

    /// Position of an input by name.
    pub fn input_index(self, name: &str) -> Option<usize> {
        self.inputs().iter().position(|i| i.name == name)
    }

    /// Position of an output column by name.
    pub fn output_index(self, name: &str) -> Option<usize> {
        self.outputs().iter().position(|c| c.name == name)
    }

    /// Checks that the given keys determine every parameter (a study-level error otherwise):
    /// the model's own rules, run on a placeholder for every given key. `given` is indexed
    /// like [`Self::inputs`].
    pub fn check(self, given: &[bool], road: bool) -> Result<(), ResolveError> {
        let spec = self.spec();
        let mut values = [f64::NAN; MAX_INPUTS];
        for (i, input) in spec.inputs.iter().enumerate() {
            if given[i] {
                // a label or a layout is an index; any positive number stands for a value
                values[i] = match input.kind {
                    Kind::Label(_) | Kind::OwnLabel | Kind::Named => 0.0,
                    _ => 1.0 + 0.01 * i as f64,
                };
            }
        }
        (spec.resolve)(&mut values, Mode::Structure { road })
    }

    /// Resolves one point: `values` holds the given inputs (NaN elsewhere) and receives every
    /// input, absolute and ratio.
    pub fn resolve(self, values: &mut Values) -> Result<(), ResolveError> {
        (self.spec().resolve)(values, Mode::Point)
    }

    /// The outputs that exist for the model's plain form only ([`LabelInput::plain_only`]).
    pub fn plain_only(self) -> &'static [&'static str] {
        self.spec().labels.as_ref().map_or(&[], |l| l.plain_only)
    }

    /// Checks that a resolved point describes a valid car (the model's own validation,
    /// through its label input's when it has one: `texts` are the study's texts of it).
    pub fn check_car(self, values: &Values, texts: &[String]) -> Result<(), ModelError> {
        match &self.spec().labels {
            Some(labels) => (labels.check_car)(values, texts),
            None => (self.spec().check_car)(values),
        }
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The inputs of one point, indexed like the model's input table (by a slot's `index()`);
/// NaN where not given.
pub type Values = [f64; MAX_INPUTS];

/// Standard gravity for the dynamic load coefficients [m/s²] (conventions).
pub const G: f64 = 9.81;

/// Everything the engine, the validator, the listing and the plots know of a model.
pub struct ModelSpec {
    /// The name in study files.
    pub name: &'static str,
    /// One line for `ridestudy --help` and the listing.
    pub doc: &'static str,
    /// Input parameters (absolute and ratios, road inputs included), in table order.
    pub inputs: &'static [InputSpec],
    /// Output columns, in table order.
    pub outputs: &'static [Column],
    /// Frequency-response columns (after `point` and `f`); empty when the model has none.
    pub frf: &'static [Field],
    /// Whether the model takes a `[road]`: `Err((why not, what to do))` when it cannot.
    pub road: Result<(), (&'static str, &'static str)>,
    /// Whether `[road] method = "exact"` applies: `Err(why not)` when it never does.
    pub exact: Result<(), &'static str>,
    /// The label input the model parses and checks itself (the quarter car's `layout`);
    /// `None` when it has none.
    pub labels: Option<LabelInput>,
    /// The label inputs whose values name the entries of a table of the study (the time
    /// domain's `damper` inputs, the curves of `[dampers]`); `None` when it has none.
    pub named: Option<NamedInput>,
    /// Largest points per part without on-request outputs or frequency responses (about ten
    /// seconds of single-core work).
    pub part_points: u64,
    /// The columns a heatmap shows first.
    pub headline: &'static [&'static str],
    /// The model's resolution rules, written once: they resolve a point's inputs
    /// ([`Mode::Point`]) and check a study's structure on placeholders ([`Mode::Structure`]).
    pub resolve: fn(&mut Values, Mode) -> Result<(), ResolveError>,
    /// Checks the car of a resolved point in the model's plain form (a model with a label
    /// input checks its other forms through [`LabelInput::check_car`]).
    pub check_car: fn(&Values) -> Result<(), ModelError>,
}

/// Whether an eigen workspace already holds the damped modes of the car at hand: a point
/// that writes its modes and its road statistics decomposes the car once, not twice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solved {
    /// The workspace holds this car's modes.
    Yes,
    /// It does not: decompose the car first.
    No,
}

/// A label input whose texts the model itself parses and checks (the quarter car's
/// suspension layouts, an input of kind `Kind::OwnLabel`): the validator keeps a study's texts
/// in order of appearance, the input's values index them, and the generic layers know them
/// only through these functions.
pub struct LabelInput {
    /// Outputs that exist for the model's plain form only (the chapter's `k | c | b`).
    pub plain_only: &'static [&'static str],
    /// The plain form, as errors name it ("the layout k | c | b").
    pub plain_form: &'static str,
    /// What to ask for instead of an output of `plain_only` (the hint of an error about one).
    pub every_form_hint: &'static str,
    /// The problem of a value that is not a string.
    pub not_a_string: &'static str,
    /// What a value looks like (the hint of an error about one).
    pub hint: &'static str,
    /// Checks one text, `echoed` as errors show it: `Err((problem, hint))`.
    pub parse: ParseLabel,
    /// Whether a study's texts keep the model's plain form (every output of `plain_only`
    /// defined); the texts all parse.
    pub plain: fn(&[String]) -> bool,
    /// The inputs none of a study's texts uses (not written as columns).
    pub unused: fn(&[String]) -> Vec<&'static str>,
    /// The problems of the given inputs (`given(name)`) with a study's texts.
    pub check_given: CheckLabels,
    /// Checks the car of a resolved point with a study's texts (the network of its layout).
    pub check_car: fn(&Values, &[String]) -> Result<(), ModelError>,
    /// Whether the model takes the input at all: `Err` where it has only its plain form
    /// (the time domain's quarter car is `k | c | b`).
    pub taken: Result<(), Refusal>,
}

/// Label inputs whose values name the entries of a table of the study (kind
/// `Kind::Named`: the time domain's `damper` inputs name the curves of `[dampers]`): the
/// table's section returns the names in file order, the inputs' values index them, and the
/// generic layers know the inputs only through this hook.
pub struct NamedInput {
    /// The problem and the hint of a value that is not a string.
    pub not_a_string: (&'static str, &'static str),
    /// The problem and the hint of a name the study's table does not hold, the name given
    /// as errors show it.
    pub unknown: fn(&str) -> (String, String),
}

/// A label input a model does not take ([`LabelInput::taken`]): refused at the first of its
/// keys a study gives.
pub struct Refusal {
    /// The keys: the label input and the inputs only its texts use.
    pub keys: &'static [&'static str],
    /// What is wrong.
    pub problem: &'static str,
    /// What to do.
    pub hint: &'static str,
}

/// [`LabelInput::parse`]: a text and the text as errors show it, to `Err((problem, hint))`.
pub type ParseLabel = fn(&str, &str) -> Result<(), (String, String)>;

/// [`LabelInput::check_given`]: a study's texts and whether a key is given, to the problems.
pub type CheckLabels = fn(&[String], &dyn Fn(&str) -> bool) -> Vec<LabelProblem>;

/// A problem of the given inputs with a study's labels ([`LabelInput::check_given`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LabelProblem {
    /// The key it is about.
    pub key: &'static str,
    /// Where it points: at the label input when it is given (else where `key` belongs), or
    /// at `key`.
    pub at_labels: bool,
    /// What is wrong.
    pub message: String,
    /// What to do.
    pub hint: String,
}

/// What a model's adapter takes from a study: the requested outputs, the road, the peak
/// band, the frequency-response grid and the texts of the model's label input.
#[derive(Clone, Debug)]
pub struct ModelConfig<'a> {
    /// The requested outputs, as positions in the model's output table.
    pub columns: &'a [usize],
    /// The study's `[road]`.
    pub road: Option<&'a Road>,
    /// Every value w takes in the study.
    pub w_values: Vec<f64>,
    /// Band of the peak search \[Hz\].
    pub peak_band: (f64, f64),
    /// The frequency-response grid (lo, hi \[Hz\], count), when asked for.
    pub frf: Option<(f64, f64, usize)>,
    /// The texts of the model's own label input ([`LabelInput`]), which its values index.
    pub labels: &'a [String],
    /// The time domain's settings, road profile and damper curves (a `[time]` study).
    pub time: Option<std::sync::Arc<time::TimeConfig>>,
}

impl ModelConfig<'_> {
    /// The requested outputs as a bit set.
    pub fn wanted(&self) -> u64 {
        self.columns.iter().fold(0u64, |m, &c| m | 1 << c)
    }
}

/// A model as the engine sees it: one call per point, `Sync`, with a reusable per-thread
/// workspace and no allocation.
pub trait PointModel: Sync {
    /// Per-thread scratch storage, allocated once per worker.
    type Workspace: Send;

    /// A fresh workspace.
    fn workspace(&self) -> Self::Workspace;

    /// Evaluates one point: `values` holds the given inputs and receives the resolved ones;
    /// `out` (indexed like the model's output list, NaN-filled) receives the outputs. Outputs
    /// that cannot be computed stay NaN and the status says why.
    fn evaluate(&self, values: &mut Values, ws: &mut Self::Workspace, out: &mut [f64; MAX_OUTPUTS]) -> Status;

    /// Evaluates the row of point `point` (the engine's call): [`Self::evaluate`], unless
    /// the row depends on its index beyond its inputs (a point of an optimisation's
    /// trade-off curve).
    fn evaluate_at(
        &self,
        _point: u64,
        values: &mut Values,
        ws: &mut Self::Workspace,
        out: &mut [f64; MAX_OUTPUTS],
    ) -> Status {
        self.evaluate(values, ws, out)
    }

    /// Appends the frequency-response rows of a resolved point (one per frequency).
    fn frf(&self, _point: u64, _values: &Values, _ws: &mut Self::Workspace, _rows: &mut FrfRows) {}
}

/// A generic operation over whichever [`PointModel`] a study names.
pub trait ModelVisitor {
    /// Result of the operation.
    type Output;
    /// Runs on the model.
    fn visit<M: PointModel>(self, model: &M) -> Self::Output;
}

/// A generic operation over two adapters of the model a study names.
pub trait PairVisitor {
    /// Result of the operation.
    type Output;
    /// Runs on the model's two adapters.
    fn visit<M: PointModel>(self, first: &M, second: &M) -> Self::Output;
}

/// The frequencies of a study's frequency-response table.
#[derive(Clone, Debug, PartialEq)]
pub struct FrfGrid {
    /// Frequencies \[Hz\].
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

/// The status of a point whose road statistics came back infinite (an undamped resonance in
/// the band) or with an error estimate above the study's `rtol`.
pub(crate) fn note_accuracy(status: &mut Status, error: f64, infinite: bool, rtol: f64) {
    if status.is_err() {
        return;
    }
    if infinite {
        *status = Err(Cow::Borrowed("an undamped resonance inside the band makes the variance infinite"));
    } else if error.is_nan() || error > 0.5 * rtol {
        *status = Err(Cow::Borrowed("uncertified: the estimated rms error is above [road] rtol"));
    }
}

/// A model's failure as the point's status (the first failure wins).
pub(crate) fn note(status: &mut Status, result: Result<(), ModelError>) {
    if let (Ok(()), Err(e)) = (&*status, result) {
        *status = Err(Cow::Owned(e.status()));
    }
}

/// The ratios of a two-axle car (sections 10.6.5 and 10.7), shared by the pitch plane and the
/// half car.
pub trait TwoAxle {
    /// (m_s \[kg\], J_y [kg m²], a1 \[m\], a2 \[m\]).
    fn body(&self) -> (f64, f64, f64, f64);
    /// (k1, k2) [N/m].
    fn axle_stiffness(&self) -> (f64, f64);

    /// Wheelbase l = a1 + a2 \[m\].
    fn l(&self) -> f64 {
        let (_, _, a1, a2) = self.body();
        a1 + a2
    }

    /// Dynamic index ρ = J_y/(m_s a1 a2) (10.80) [-].
    fn rho(&self) -> f64 {
        let (m_s, j_y, a1, a2) = self.body();
        j_y / (m_s * a1 * a2)
    }

    /// Stiffness ratio η = k1 a1/(k2 a2) (10.81) [-].
    fn eta(&self) -> f64 {
        let ((_, _, a1, a2), (k1, k2)) = (self.body(), self.axle_stiffness());
        k1 * a1 / (k2 * a2)
    }

    /// χ = a2/l (10.97) [-].
    fn chi(&self) -> f64 {
        let (_, _, _, a2) = self.body();
        a2 / self.l()
    }
}

/// Requires a finite, strictly positive value (masses, stiffnesses, lengths).
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "must be finite and > 0" })
    }
}

/// Requires a finite value ≥ 0 (inertances, interconnection springs).
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "must be finite and >= 0" })
    }
}

/// Requires a finite damping coefficient ≥ 0: the two-axle models have no stuck damper.
pub(crate) fn finite_damping(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            requirement: "must be finite and >= 0 (c = inf, the stuck damper, exists only in quarter_car)",
        })
    }
}

/// Requires a damping coefficient ≥ 0, allowing +∞ (the stuck damper of section 10.2.2.2).
pub(crate) fn damping(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value >= 0.0 && !value.is_nan() {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "must be >= 0 (inf means a stuck damper)" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Kind;

    /// Every model's names are unique, parse back, and its specification is consistent
    /// with what it declares (a road model has the road inputs, a layout model the layout
    /// input, a model with named label inputs its hook for them, every `plain_only` and `headline` name is one of its outputs).
    #[test]
    fn specifications_are_consistent() {
        for &model in ModelKind::ALL.iter().chain(ModelKind::TIME) {
            let spec = model.spec();
            let mut names: Vec<&str> =
                spec.inputs.iter().map(|i| i.name).chain(spec.outputs.iter().map(|c| c.name)).collect();
            let n = names.len();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), n, "{model}: duplicate names");
            let parsed =
                ModelKind::parse(model.name()).and_then(|m| if model.is_time() { m.in_time() } else { Some(m) });
            assert_eq!(parsed, Some(model));
            assert!(spec.outputs.len() <= MAX_OUTPUTS);
            for road in ["u", "B", "w", "class"] {
                assert_eq!(model.input_index(road).is_some(), spec.road.is_ok(), "{model}: {road}");
            }
            let layout = spec.inputs.iter().any(|i| matches!(i.kind, Kind::OwnLabel));
            assert_eq!(layout, spec.labels.is_some(), "{model}");
            let named = spec.inputs.iter().any(|i| matches!(i.kind, Kind::Named));
            assert_eq!(named, spec.named.is_some(), "{model}");
            for name in model.plain_only().iter().chain(spec.headline) {
                assert!(model.output_index(name).is_some(), "{model}: {name}");
            }
            assert!(spec.frf.iter().all(|f| !f.name.is_empty()));
        }
    }

    /// A row holds the inputs of the registered model that has the most, and no more.
    #[test]
    fn a_row_holds_the_largest_model() {
        let most = ModelKind::ALL.iter().chain(ModelKind::TIME).map(|m| m.inputs().len()).max();
        assert_eq!(most, Some(MAX_INPUTS));
    }

    /// The structure check is the model's own rules on placeholders: every combination
    /// here gives the documented first error (or none).
    #[test]
    fn structure_is_checked_by_the_rules() {
        let check = |model: ModelKind, keys: &[&str], road: bool| {
            let given: Vec<bool> = model.inputs().iter().map(|i| keys.contains(&i.name)).collect();
            model.check(&given, road).map_err(|e| (e.keys, e.message))
        };
        let qc = ["m_s", "k", "mn_ms", "p_k", "c_copt"];
        assert_eq!(check(ModelKind::QuarterCar, &qc, false), Ok(()));
        let err = check(ModelKind::QuarterCar, &["m_s", "mn_ms", "p_k", "c_copt"], false).unwrap_err();
        assert_eq!(err.0, ["k"]);
        assert!(err.1.starts_with("under-determined: give the suspension stiffness"), "{}", err.1);
        let err = check(ModelKind::QuarterCar, &["m_s", "k", "p_k", "c_copt"], false).unwrap_err();
        assert_eq!(err.0, ["m_n", "mn_ms"]);
        // a layout may leave out the damper `c`
        assert_eq!(check(ModelKind::QuarterCar, &["m_s", "k", "mn_ms", "p_k", "layout"], false), Ok(()));
        assert!(check(ModelKind::QuarterCar, &["m_s", "k", "mn_ms", "p_k"], false).is_err());
        // the road: inputs only with [road], then a speed and a class or B, not both
        assert_eq!(check(ModelKind::QuarterCar, &[&qc[..], &["u"]].concat(), false).unwrap_err().0, ["road"]);
        assert_eq!(check(ModelKind::QuarterCar, &[&qc[..], &["class"]].concat(), true).unwrap_err().0, ["u"]);
        assert_eq!(check(ModelKind::QuarterCar, &[&qc[..], &["u"]].concat(), true).unwrap_err().0, ["class", "B"]);
        let err = check(ModelKind::QuarterCar, &[&qc[..], &["u", "class", "B"]].concat(), true).unwrap_err();
        assert!(err.1.starts_with("over-determined: an ISO class fixes B"), "{}", err.1);
        assert_eq!(check(ModelKind::QuarterCar, &[&qc[..], &["u", "B", "w"]].concat(), true), Ok(()));
        // placeholders never disagree: keys given three ways are not over-determined here
        assert_eq!(check(ModelKind::QuarterCar, &[&qc[..], &["m_n", "p", "c"]].concat(), false), Ok(()));

        let pp = ["m_s", "l", "chi", "rho", "k2", "eta", "beta"];
        assert_eq!(check(ModelKind::PitchPlane, &pp, false), Ok(()));
        let err = check(ModelKind::PitchPlane, &["m_s", "l", "rho", "k2", "eta", "beta"], false).unwrap_err();
        assert_eq!(err.0, ["a1", "a2", "l", "chi"]);
        let err = check(ModelKind::PitchPlane, &["m_s", "l", "chi", "rho", "k_zz", "beta"], false).unwrap_err();
        assert!(err.1.contains("needs all of `k_zz`"), "{}", err.1);
        let full = ["m_s", "l", "chi", "rho", "k_zz", "k_ztheta", "k_thetatheta", "beta"];
        assert_eq!(check(ModelKind::PitchPlane, &full, false), Ok(()));
        assert_eq!(
            check(ModelKind::PitchPlane, &["m_s", "l", "chi", "rho", "k2", "beta"], false).unwrap_err().0,
            ["k1", "k2", "eta"]
        );
        assert_eq!(
            check(ModelKind::PitchPlane, &["m_s", "l", "chi", "rho", "k2", "eta", "c1"], false).unwrap_err().0,
            ["c1", "c2", "beta"]
        );

        let hc = ["m_s", "J_y", "a1", "a2", "k1", "k2", "beta", "mn_ms", "p_k", "x_seat", "u", "class"];
        assert_eq!(check(ModelKind::HalfCar, &hc, true), Ok(()));
        let no_seat: Vec<&str> = hc.iter().copied().filter(|k| *k != "x_seat").collect();
        assert_eq!(check(ModelKind::HalfCar, &no_seat, true).unwrap_err().0, ["x_seat"]);
        let no_wheels: Vec<&str> = hc.iter().copied().filter(|k| *k != "mn_ms").chain(["m_n1"]).collect();
        assert_eq!(check(ModelKind::HalfCar, &no_wheels, true).unwrap_err().0, ["m_n1", "m_n2", "mn_ms"]);
        assert_eq!(check(ModelKind::HalfCar, &hc[..10], true).unwrap_err().0, ["u"]);
    }
}
