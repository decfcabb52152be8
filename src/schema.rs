//! The user-facing contract of names: the models a study can name, the input parameters each
//! accepts (absolute and ratios, with units), and the output columns each can compute. The
//! study parser validates keys against these lists, the engine writes columns in this order,
//! and the Parquet field metadata carries these units.

use std::fmt;

/// A model a study can name (`model = "…"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// `quarter_car`: the book's full car as a quarter car, Fig. 10.4.
    QuarterCar,
    /// `pitch_plane`: bounce and pitch on rigid tyres, Fig. 10.15.
    PitchPlane,
    /// `half_car`: the 4-DOF model of eqs. 10.5–10.8.
    HalfCar,
}

impl ModelKind {
    /// Every model, in the order the documentation lists them.
    pub const ALL: [ModelKind; 3] = [ModelKind::QuarterCar, ModelKind::PitchPlane, ModelKind::HalfCar];

    /// The name used in study files.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::QuarterCar => "quarter_car",
            ModelKind::PitchPlane => "pitch_plane",
            ModelKind::HalfCar => "half_car",
        }
    }

    /// Parses a study file's `model` value.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The model's input parameters, road inputs last.
    pub fn inputs(self) -> &'static [Input] {
        match self {
            ModelKind::QuarterCar => QUARTER_CAR_INPUTS,
            ModelKind::PitchPlane => PITCH_PLANE_INPUTS,
            ModelKind::HalfCar => HALF_CAR_INPUTS,
        }
    }

    /// The model's output columns.
    pub fn outputs(self) -> &'static [Column] {
        match self {
            ModelKind::QuarterCar => QUARTER_CAR_OUTPUTS,
            ModelKind::PitchPlane => PITCH_PLANE_OUTPUTS,
            ModelKind::HalfCar => HALF_CAR_OUTPUTS,
        }
    }

    /// Position of an input by name.
    pub fn input_index(self, name: &str) -> Option<usize> {
        self.inputs().iter().position(|i| i.name == name)
    }

    /// Position of an output column by name.
    pub fn output_index(self, name: &str) -> Option<usize> {
        self.outputs().iter().position(|c| c.name == name)
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How a column's values are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// 64-bit float.
    F64,
    /// Boolean (stored as 0/1 while computing).
    Bool,
    /// Unsigned integer (mode numbers).
    U32,
    /// A label from a fixed list (stored as its index while computing, written as a string).
    Label(&'static [&'static str]),
    /// A suspension layout expression (section 10.4); the study keeps the list of its
    /// layouts, and the column is written as the expression.
    Layout,
}

/// An input parameter of a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Input {
    /// Key in study files and column name in the results.
    pub name: &'static str,
    /// SI unit (Parquet field metadata).
    pub unit: &'static str,
    /// What it is, with the chapter's equation.
    pub doc: &'static str,
    /// Storage.
    pub kind: Kind,
    /// Road inputs live in `[road]` when fixed.
    pub road: bool,
}

/// An output column of a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Column {
    /// Column name.
    pub name: &'static str,
    /// SI unit (Parquet field metadata).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Storage.
    pub kind: Kind,
    /// Needs a `[road]` table.
    pub needs_road: bool,
    /// Computed only when named in `[output] columns` (costly optimisations).
    pub on_request: bool,
}

/// ISO 8608 road classes, A (very good) to H (very poor).
pub const ROAD_CLASSES: &[&str] = &["A", "B", "C", "D", "E", "F", "G", "H"];

/// ISO 2631-1 Annex C comfort labels, by increasing weighted RMS acceleration.
pub const COMFORT_LABELS: &[&str] = &[
    "not uncomfortable",
    "a little uncomfortable",
    "fairly uncomfortable",
    "uncomfortable",
    "very uncomfortable",
    "extremely uncomfortable",
];

const fn input(name: &'static str, unit: &'static str, doc: &'static str) -> Input {
    Input { name, unit, doc, kind: Kind::F64, road: false }
}

const fn road(name: &'static str, unit: &'static str, doc: &'static str, kind: Kind) -> Input {
    Input { name, unit, doc, kind, road: true }
}

const fn col(name: &'static str, unit: &'static str, doc: &'static str) -> Column {
    Column { name, unit, doc, kind: Kind::F64, needs_road: false, on_request: false }
}

const fn rms(name: &'static str, unit: &'static str, doc: &'static str) -> Column {
    Column { name, unit, doc, kind: Kind::F64, needs_road: true, on_request: false }
}

const fn extra(name: &'static str, unit: &'static str, doc: &'static str, needs_road: bool) -> Column {
    Column { name, unit, doc, kind: Kind::F64, needs_road, on_request: true }
}

/// Road inputs shared by every model (section 10.5).
const ROAD_INPUTS: [Input; 4] = [
    road("u", "m/s", "vehicle speed (10.47)", Kind::F64),
    road("B", "m^(3-w)", "road roughness B of S_g(s) = B s^-w (10.50), s in cycles/m", Kind::F64),
    road("w", "1", "waviness exponent of S_g (the book's k in 10.50)", Kind::F64),
    road("class", "", "ISO 8608 road class (w = 2, geometric-mean Gd(n0))", Kind::Label(ROAD_CLASSES)),
];

const QUARTER_CAR_INPUTS: &[Input] = &[
    input("m_s", "kg", "sprung mass (the whole car's)"),
    input("m_n", "kg", "unsprung mass"),
    input("k", "N/m", "suspension stiffness"),
    input("c", "N s/m", "damping coefficient (inf: stuck damper)"),
    input("b", "kg", "inertance of the inerter (10.1)"),
    input("p", "N/m", "tyre vertical stiffness"),
    input("mn_ms", "1", "m_n / m_s"),
    input("p_k", "1", "p / k"),
    input("c_copt", "1", "c / c_opt, c_opt of 10.43"),
    ROAD_INPUTS[0],
    ROAD_INPUTS[1],
    ROAD_INPUTS[2],
    ROAD_INPUTS[3],
    Input {
        name: "layout",
        unit: "",
        doc: "suspension layout, e.g. \"k | (c_s - b_s)\" (section 10.4)",
        kind: Kind::Layout,
        road: false,
    },
    input("k_s", "N/m", "a layout's second spring"),
    input("c_s", "N s/m", "a layout's second damper"),
    input("b_s", "kg", "a layout's second inerter"),
    input("k_n", "N/m", "a layout's third spring"),
    input("c_n", "N s/m", "a layout's third damper"),
    input("b_n", "kg", "a layout's third inerter"),
];

const PITCH_PLANE_INPUTS: &[Input] = &[
    input("m_s", "kg", "sprung mass"),
    input("J_y", "kg m^2", "pitch moment of inertia about G_s"),
    input("a1", "m", "distance of the front axle ahead of G_s"),
    input("a2", "m", "distance of the rear axle behind G_s"),
    input("k1", "N/m", "front axle stiffness"),
    input("k2", "N/m", "rear axle stiffness"),
    input("c1", "N s/m", "front axle damping"),
    input("c2", "N s/m", "rear axle damping"),
    input("k3", "N/m", "bounce-only interconnection stiffness (10.9)"),
    input("c3", "N s/m", "bounce-only interconnection damping (10.9)"),
    input("rho", "1", "dynamic index J_y/(m_s a1 a2) (10.80)"),
    input("eta", "1", "stiffness ratio k1 a1/(k2 a2) (10.81)"),
    input("l", "m", "wheelbase a1 + a2"),
    input("chi", "1", "a2 / l"),
    input("beta", "s", "proportional damping c1/k1 = c2/k2 (10.70)"),
    input("k_zz", "N/m", "bounce stiffness of the general matrix (10.111)"),
    input("k_ztheta", "N", "bounce-pitch coupling stiffness (10.111)"),
    input("k_thetatheta", "N m", "pitch stiffness (10.111)"),
];

const HALF_CAR_INPUTS: &[Input] = &[
    input("m_s", "kg", "sprung mass"),
    input("J_y", "kg m^2", "pitch moment of inertia about G_s"),
    input("a1", "m", "distance of the front axle ahead of G_s"),
    input("a2", "m", "distance of the rear axle behind G_s"),
    input("m_n1", "kg", "front unsprung mass"),
    input("m_n2", "kg", "rear unsprung mass"),
    input("k1", "N/m", "front suspension stiffness"),
    input("k2", "N/m", "rear suspension stiffness"),
    input("c1", "N s/m", "front damping"),
    input("c2", "N s/m", "rear damping"),
    input("b1", "kg", "front inertance"),
    input("b2", "kg", "rear inertance"),
    input("p1", "N/m", "front tyre stiffness"),
    input("p2", "N/m", "rear tyre stiffness"),
    input("x_seat", "m", "seat position from G_s, positive rearward"),
    input("rho", "1", "dynamic index J_y/(m_s a1 a2)"),
    input("eta", "1", "stiffness ratio k1 a1/(k2 a2)"),
    input("l", "m", "wheelbase a1 + a2"),
    input("chi", "1", "a2 / l"),
    input("beta", "s", "proportional damping c1/k1 = c2/k2"),
    input("mn_ms", "1", "total unsprung / sprung mass, split between the axles as the sprung mass is (10.9)"),
    input("p_k", "1", "tyre / suspension stiffness, per axle"),
    ROAD_INPUTS[0],
    ROAD_INPUTS[1],
    ROAD_INPUTS[2],
    ROAD_INPUTS[3],
];

const QUARTER_CAR_OUTPUTS: &[Column] = &[
    col("f_u1", "Hz", "undamped natural frequency 1, exact (10.37)"),
    col("f_u2", "Hz", "undamped natural frequency 2, exact (10.37)"),
    col("f_u1_approx", "Hz", "approximate undamped frequency 1 (10.39)"),
    col("f_u2_approx", "Hz", "approximate undamped frequency 2 (10.39)"),
    col("f_c", "Hz", "stuck-damper frequency (10.41)"),
    col("c_opt", "N s/m", "optimal comfort damping (10.43)"),
    col("c_tangent", "N s/m", "damping with a horizontal tangent at A (10.42, exact)"),
    col("zeta_1", "1", "damping ratio of mode 1"),
    col("zeta_2", "1", "damping ratio of mode 2"),
    col("omega_1", "rad/s", "natural angular frequency |mu_1|"),
    col("omega_2", "rad/s", "natural angular frequency |mu_2|"),
    col("f_d1", "Hz", "damped frequency Im(mu_1)/2pi"),
    col("f_d2", "Hz", "damped frequency Im(mu_2)/2pi"),
    col("shape_1", "1", "|Z/Y| of damped mode 1"),
    col("shape_2", "1", "|Y/Z| of damped mode 2"),
    col("peak_body_acc", "1/s^2", "maximum of Omega^2 |G_z| over the peak band"),
    col("f_peak_body_acc", "Hz", "frequency of peak_body_acc"),
    col("peak_tyre_load", "1", "maximum of N/(pH) over the peak band"),
    col("f_peak_tyre_load", "Hz", "frequency of peak_tyre_load"),
    rms("rms_body_acc", "m/s^2", "RMS body acceleration"),
    rms("rms_body_acc_wk", "m/s^2", "ISO 2631-1 Wk-weighted RMS body acceleration"),
    rms("rms_tyre_load", "N", "RMS dynamic tyre load"),
    rms("rms_travel", "m", "RMS suspension travel z - y"),
    rms("dlc", "1", "dynamic load coefficient rms_tyre_load / ((m_s + m_n) g)"),
    Column {
        name: "comfort",
        unit: "",
        doc: "ISO 2631-1 Annex C label of rms_body_acc_wk",
        kind: Kind::Label(COMFORT_LABELS),
        needs_road: true,
        on_request: false,
    },
    extra("c_road_holding", "N s/m", "damping minimising peak_tyre_load (10.3.2)", false),
    extra("peak_tyre_load_min", "1", "peak_tyre_load at c_road_holding", false),
    extra("c_min_rms_body_acc", "N s/m", "damping minimising rms_body_acc", true),
    extra("c_min_rms_body_acc_wk", "N s/m", "damping minimising rms_body_acc_wk", true),
    extra("c_min_rms_tyre_load", "N s/m", "damping minimising rms_tyre_load", true),
    extra("best_rms_body_acc_wk", "m/s^2", "least rms_body_acc_wk over the layout's element values (k fixed)", true),
    extra("best_rms_tyre_load", "N", "least rms_tyre_load over the layout's element values (k fixed)", true),
    extra("rms_error", "1", "estimated relative error of the row's least accurate RMS", true),
];

/// Quarter-car outputs that exist for the chapter's `k | c | b` only (undamped frequencies of
/// 10.37, the tangent of 10.42, the optimisers of c), not for a general layout.
pub const PLAIN_ONLY: &[&str] = &[
    "f_u1",
    "f_u2",
    "f_u1_approx",
    "f_u2_approx",
    "f_c",
    "c_tangent",
    "c_road_holding",
    "peak_tyre_load_min",
    "c_min_rms_body_acc",
    "c_min_rms_body_acc_wk",
    "c_min_rms_tyre_load",
];

const PITCH_PLANE_OUTPUTS: &[Column] = &[
    col("f_1", "Hz", "undamped natural frequency of mode 1 (10.65)"),
    col("f_2", "Hz", "undamped natural frequency of mode 2"),
    col("d_1", "m", "node of mode 1 from G_s, positive rearward (10.75)"),
    col("d_2", "m", "node of mode 2 from G_s, positive rearward"),
    col("d_rear", "m", "the node behind G_s (the exercise tables' d1)"),
    col("d_front", "m", "the node ahead of G_s (the exercise tables' d2)"),
    Column {
        name: "bounce_mode",
        unit: "",
        doc: "the mode whose node is farther from G_s",
        kind: Kind::U32,
        needs_road: false,
        on_request: false,
    },
    col("zeta_1", "1", "damping ratio of damped mode 1"),
    col("zeta_2", "1", "damping ratio of damped mode 2"),
    col("f_d1", "Hz", "damped frequency of mode 1"),
    col("f_d2", "Hz", "damped frequency of mode 2"),
    Column {
        name: "proportional",
        unit: "",
        doc: "whether C = beta K (10.70)",
        kind: Kind::Bool,
        needs_road: false,
        on_request: false,
    },
    col("modal_m1", "kg", "principal mass of mode 1 (10.78), x = (d, 1)"),
    col("modal_m2", "kg", "principal mass of mode 2"),
    col("modal_k1", "N/m", "principal stiffness of mode 1"),
    col("modal_k2", "N/m", "principal stiffness of mode 2"),
    col("modal_c1", "N s/m", "principal damping of mode 1"),
    col("modal_c2", "N s/m", "principal damping of mode 2"),
    col("node_in_wheelbase_1", "1", "fraction of a period the moving node of mode 1 stays between the axles (10.110)"),
    col("node_in_wheelbase_2", "1", "fraction of a period the moving node of mode 2 stays between the axles"),
];

const HALF_CAR_OUTPUTS: &[Column] = &[
    col("f_d1", "Hz", "damped frequency of mode 1"),
    col("f_d2", "Hz", "damped frequency of mode 2"),
    col("f_d3", "Hz", "damped frequency of mode 3"),
    col("f_d4", "Hz", "damped frequency of mode 4"),
    col("zeta_1", "1", "damping ratio of mode 1"),
    col("zeta_2", "1", "damping ratio of mode 2"),
    col("zeta_3", "1", "damping ratio of mode 3"),
    col("zeta_4", "1", "damping ratio of mode 4"),
    rms("rms_seat_acc", "m/s^2", "RMS vertical acceleration at x_seat"),
    rms("rms_seat_acc_wk", "m/s^2", "ISO 2631-1 Wk-weighted RMS seat acceleration"),
    rms("rms_pitch_acc", "rad/s^2", "RMS pitch acceleration"),
    rms("rms_tyre_load_1", "N", "RMS dynamic tyre load, front"),
    rms("rms_tyre_load_2", "N", "RMS dynamic tyre load, rear"),
    rms("rms_travel_1", "m", "RMS suspension travel, front"),
    rms("rms_travel_2", "m", "RMS suspension travel, rear"),
    rms("dlc_1", "1", "dynamic load coefficient, front"),
    rms("dlc_2", "1", "dynamic load coefficient, rear"),
    Column {
        name: "comfort",
        unit: "",
        doc: "ISO 2631-1 Annex C label of rms_seat_acc_wk",
        kind: Kind::Label(COMFORT_LABELS),
        needs_road: true,
        on_request: false,
    },
    extra("rms_error", "1", "estimated relative error of the row's least accurate RMS", true),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_per_model() {
        for model in ModelKind::ALL {
            let mut names: Vec<&str> =
                model.inputs().iter().map(|i| i.name).chain(model.outputs().iter().map(|c| c.name)).collect();
            let n = names.len();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), n, "{model}: duplicate names");
            assert_eq!(ModelKind::parse(model.name()), Some(model));
        }
    }
}
