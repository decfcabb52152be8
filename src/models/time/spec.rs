//! The tables of the time-domain cars: each car's inputs are its frequency-domain inputs
//! (at the same positions, so that the model's own resolution runs on them) followed by the
//! nonlinear elements of CONVENTIONS.md, per axle for the two-axle cars; and the
//! time-domain outputs.

use crate::road::iso2631::COMFORT_LABELS;
use crate::table::{Column, Field, InputSpec, Kind, Written};

/// `a` then `b`, for a table built from two.
pub(crate) const fn concat<const N: usize>(a: &[InputSpec], b: &[InputSpec]) -> [InputSpec; N] {
    let mut out = [InputSpec::new("", ""); N];
    let mut i = 0;
    while i < a.len() {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < b.len() {
        out[a.len() + j] = b[j];
        j += 1;
    }
    out
}

const fn nl(unit: &'static str, doc: &'static str) -> InputSpec {
    InputSpec::new(unit, doc).written(Written::WhenGiven)
}

crate::slots! {
    /// The nonlinear elements of the quarter car (time domain only).
    pub enum Nl: InputSpec = NONLINEAR {
        c_bump = nl("N s/m", "damping in compression (v = y' - z' >= 0), instead of c"),
        c_rebound = nl("N s/m", "damping in extension (v < 0), instead of c"),
        damper = nl("", "a force-velocity curve of [dampers], instead of c").kind(Kind::Named),
        damper_scale = nl("1", "factor on the damper curve's force (default 1)"),
        bump_stop_gap = nl("m", "compression from the static position at which the bump stop engages"),
        k_bump_stop = nl("N/m", "bump-stop stiffness"),
        rebound_stop_gap = nl("m", "extension from the static position at which the rebound stop engages"),
        k_rebound_stop = nl("N/m", "rebound-stop stiffness"),
    }
}

crate::slots! {
    /// The nonlinear elements of a two-axle car, per axle (both wheels of an axle share them).
    pub enum Nl2: InputSpec = NONLINEAR2 {
        c_bump1 = nl("N s/m", "front damping in compression, instead of c1"),
        c_rebound1 = nl("N s/m", "front damping in extension, instead of c1"),
        damper1 = nl("", "front force-velocity curve of [dampers], instead of c1").kind(Kind::Named),
        damper_scale1 = nl("1", "factor on the front damper curve (default 1)"),
        bump_stop_gap1 = nl("m", "front bump-stop gap from the static position"),
        k_bump_stop1 = nl("N/m", "front bump-stop stiffness"),
        rebound_stop_gap1 = nl("m", "front rebound-stop gap from the static position"),
        k_rebound_stop1 = nl("N/m", "front rebound-stop stiffness"),
        c_bump2 = nl("N s/m", "rear damping in compression, instead of c2"),
        c_rebound2 = nl("N s/m", "rear damping in extension, instead of c2"),
        damper2 = nl("", "rear force-velocity curve of [dampers], instead of c2").kind(Kind::Named),
        damper_scale2 = nl("1", "factor on the rear damper curve (default 1)"),
        bump_stop_gap2 = nl("m", "rear bump-stop gap from the static position"),
        k_bump_stop2 = nl("N/m", "rear bump-stop stiffness"),
        rebound_stop_gap2 = nl("m", "rear rebound-stop gap from the static position"),
        k_rebound_stop2 = nl("N/m", "rear rebound-stop stiffness"),
    }
}

/// The nonlinear elements of one axle as positions in [`NONLINEAR2`] (axle 0 or 1), or of the
/// quarter car in [`NONLINEAR`], in the order of [`Nl`].
pub(crate) fn axle_slots(axle: usize) -> [usize; 8] {
    std::array::from_fn(|k| 8 * axle + k)
}

const fn t(unit: &'static str, doc: &'static str) -> Column {
    Column::road(unit, doc)
}

crate::slots! {
    /// The quarter car's time-domain outputs.
    pub enum Quarter: Column = QUARTERS {
        rms_body_acc = t("m/s^2", "RMS body acceleration"),
        rms_body_acc_wk = t("m/s^2", "RMS ISO 2631-1 Wk-weighted body acceleration"),
        vdv_body_acc_wk = t("m/s^1.75", "vibration dose value (integral of a_w^4 dt)^(1/4), ISO 2631-1 6.3.2"),
        mtvv_body_acc_wk = t("m/s^2", "maximum transient vibration value, the largest 1 s running RMS of a_w (ISO 2631-1 6.3.1)"),
        crest_body_acc_wk = t("1", "crest factor max |a_w| / RMS a_w"),
        max_body_acc = t("m/s^2", "largest |body acceleration|"),
        comfort = t("", "ISO 2631-1 Annex C label of the RMS Wk-weighted body acceleration").kind(Kind::Label(COMFORT_LABELS)),
        rms_tyre_load = t("N", "RMS dynamic tyre load (clipped with lift-off)"),
        min_tyre_load = t("N", "least total tyre load (>= 0 with lift-off)"),
        dlc = t("1", "rms_tyre_load over the static wheel load"),
        lift_off_time = t("s", "time with the total tyre load <= 0"),
        rms_travel = t("m", "RMS suspension travel z - y"),
        max_travel = t("m", "largest extension z - y"),
        min_travel = t("m", "largest compression z - y (< 0)"),
        bump_stop_time = t("s", "time on either stop"),
        max_damper_force = t("N", "largest |damper force|"),
        f_d1 = Column::new("Hz", "damped frequency of the linear car's mode 1").on_request(),
        f_d2 = Column::new("Hz", "damped frequency of the linear car's mode 2").on_request(),
        zeta_1 = Column::new("1", "damping ratio of the linear car's mode 1").on_request(),
        zeta_2 = Column::new("1", "damping ratio of the linear car's mode 2").on_request(),
        time_error = Column::new("1", "largest relative difference of the RMS and VDV columns between the last two integrations").with_road().on_request(),
    }
}

crate::slots! {
    /// The half car's time-domain outputs (per axle: _1 front, _2 rear).
    pub enum Half: Column = HALFS {
        rms_seat_acc = t("m/s^2", "RMS seat acceleration"),
        rms_seat_acc_wk = t("m/s^2", "RMS ISO 2631-1 Wk-weighted seat acceleration"),
        vdv_seat_acc_wk = t("m/s^1.75", "vibration dose value (integral of a_w^4 dt)^(1/4), ISO 2631-1 6.3.2"),
        mtvv_seat_acc_wk = t("m/s^2", "maximum transient vibration value, the largest 1 s running RMS of a_w (ISO 2631-1 6.3.1)"),
        crest_seat_acc_wk = t("1", "crest factor max |a_w| / RMS a_w"),
        max_seat_acc = t("m/s^2", "largest |seat acceleration|"),
        comfort = t("", "ISO 2631-1 Annex C label of the RMS Wk-weighted seat acceleration").kind(Kind::Label(COMFORT_LABELS)),
        rms_pitch_acc = t("rad/s^2", "RMS pitch acceleration"),
        rms_tyre_load_1 = t("N", "RMS dynamic tyre load (front) (clipped with lift-off)"),
        min_tyre_load_1 = t("N", "least total tyre load (front) (>= 0 with lift-off)"),
        dlc_1 = t("1", "rms_tyre_load over the static wheel load (front)"),
        lift_off_time_1 = t("s", "time with the total tyre load <= 0 (front)"),
        rms_travel_1 = t("m", "RMS suspension travel z - y (front)"),
        max_travel_1 = t("m", "largest extension z - y (front)"),
        min_travel_1 = t("m", "largest compression z - y (front) (< 0)"),
        bump_stop_time_1 = t("s", "time on either stop (front)"),
        max_damper_force_1 = t("N", "largest |damper force| (front)"),
        rms_tyre_load_2 = t("N", "RMS dynamic tyre load (rear) (clipped with lift-off)"),
        min_tyre_load_2 = t("N", "least total tyre load (rear) (>= 0 with lift-off)"),
        dlc_2 = t("1", "rms_tyre_load over the static wheel load (rear)"),
        lift_off_time_2 = t("s", "time with the total tyre load <= 0 (rear)"),
        rms_travel_2 = t("m", "RMS suspension travel z - y (rear)"),
        max_travel_2 = t("m", "largest extension z - y (rear)"),
        min_travel_2 = t("m", "largest compression z - y (rear) (< 0)"),
        bump_stop_time_2 = t("s", "time on either stop (rear)"),
        max_damper_force_2 = t("N", "largest |damper force| (rear)"),
        f_d1 = Column::new("Hz", "damped frequency of the linear car's mode 1").on_request(),
        f_d2 = Column::new("Hz", "damped frequency of the linear car's mode 2").on_request(),
        f_d3 = Column::new("Hz", "damped frequency of the linear car's mode 3").on_request(),
        f_d4 = Column::new("Hz", "damped frequency of the linear car's mode 4").on_request(),
        zeta_1 = Column::new("1", "damping ratio of the linear car's mode 1").on_request(),
        zeta_2 = Column::new("1", "damping ratio of the linear car's mode 2").on_request(),
        zeta_3 = Column::new("1", "damping ratio of the linear car's mode 3").on_request(),
        zeta_4 = Column::new("1", "damping ratio of the linear car's mode 4").on_request(),
        time_error = Column::new("1", "largest relative difference of the RMS and VDV columns between the last two integrations").with_road().on_request(),
    }
}

crate::slots! {
    /// The full car's time-domain outputs (per wheel: _fl, _fr, _rl, _rr).
    pub enum Full: Column = FULLS {
        rms_seat_acc = t("m/s^2", "RMS seat acceleration"),
        rms_seat_acc_wk = t("m/s^2", "RMS ISO 2631-1 Wk-weighted seat acceleration"),
        vdv_seat_acc_wk = t("m/s^1.75", "vibration dose value (integral of a_w^4 dt)^(1/4), ISO 2631-1 6.3.2"),
        mtvv_seat_acc_wk = t("m/s^2", "maximum transient vibration value, the largest 1 s running RMS of a_w (ISO 2631-1 6.3.1)"),
        crest_seat_acc_wk = t("1", "crest factor max |a_w| / RMS a_w"),
        max_seat_acc = t("m/s^2", "largest |seat acceleration|"),
        comfort = t("", "ISO 2631-1 Annex C label of the RMS Wk-weighted seat acceleration").kind(Kind::Label(COMFORT_LABELS)),
        rms_pitch_acc = t("rad/s^2", "RMS pitch acceleration"),
        rms_roll_acc = t("rad/s^2", "RMS roll acceleration"),
        rms_tyre_load_fl = t("N", "RMS dynamic tyre load (front left) (clipped with lift-off)"),
        min_tyre_load_fl = t("N", "least total tyre load (front left) (>= 0 with lift-off)"),
        dlc_fl = t("1", "rms_tyre_load over the static wheel load (front left)"),
        lift_off_time_fl = t("s", "time with the total tyre load <= 0 (front left)"),
        rms_travel_fl = t("m", "RMS suspension travel z - y (front left)"),
        max_travel_fl = t("m", "largest extension z - y (front left)"),
        min_travel_fl = t("m", "largest compression z - y (front left) (< 0)"),
        bump_stop_time_fl = t("s", "time on either stop (front left)"),
        max_damper_force_fl = t("N", "largest |damper force| (front left)"),
        rms_tyre_load_fr = t("N", "RMS dynamic tyre load (front right) (clipped with lift-off)"),
        min_tyre_load_fr = t("N", "least total tyre load (front right) (>= 0 with lift-off)"),
        dlc_fr = t("1", "rms_tyre_load over the static wheel load (front right)"),
        lift_off_time_fr = t("s", "time with the total tyre load <= 0 (front right)"),
        rms_travel_fr = t("m", "RMS suspension travel z - y (front right)"),
        max_travel_fr = t("m", "largest extension z - y (front right)"),
        min_travel_fr = t("m", "largest compression z - y (front right) (< 0)"),
        bump_stop_time_fr = t("s", "time on either stop (front right)"),
        max_damper_force_fr = t("N", "largest |damper force| (front right)"),
        rms_tyre_load_rl = t("N", "RMS dynamic tyre load (rear left) (clipped with lift-off)"),
        min_tyre_load_rl = t("N", "least total tyre load (rear left) (>= 0 with lift-off)"),
        dlc_rl = t("1", "rms_tyre_load over the static wheel load (rear left)"),
        lift_off_time_rl = t("s", "time with the total tyre load <= 0 (rear left)"),
        rms_travel_rl = t("m", "RMS suspension travel z - y (rear left)"),
        max_travel_rl = t("m", "largest extension z - y (rear left)"),
        min_travel_rl = t("m", "largest compression z - y (rear left) (< 0)"),
        bump_stop_time_rl = t("s", "time on either stop (rear left)"),
        max_damper_force_rl = t("N", "largest |damper force| (rear left)"),
        rms_tyre_load_rr = t("N", "RMS dynamic tyre load (rear right) (clipped with lift-off)"),
        min_tyre_load_rr = t("N", "least total tyre load (rear right) (>= 0 with lift-off)"),
        dlc_rr = t("1", "rms_tyre_load over the static wheel load (rear right)"),
        lift_off_time_rr = t("s", "time with the total tyre load <= 0 (rear right)"),
        rms_travel_rr = t("m", "RMS suspension travel z - y (rear right)"),
        max_travel_rr = t("m", "largest extension z - y (rear right)"),
        min_travel_rr = t("m", "largest compression z - y (rear right) (< 0)"),
        bump_stop_time_rr = t("s", "time on either stop (rear right)"),
        max_damper_force_rr = t("N", "largest |damper force| (rear right)"),
        f_d1 = Column::new("Hz", "damped frequency of the linear car's mode 1").on_request(),
        f_d2 = Column::new("Hz", "damped frequency of the linear car's mode 2").on_request(),
        f_d3 = Column::new("Hz", "damped frequency of the linear car's mode 3").on_request(),
        f_d4 = Column::new("Hz", "damped frequency of the linear car's mode 4").on_request(),
        f_d5 = Column::new("Hz", "damped frequency of the linear car's mode 5").on_request(),
        f_d6 = Column::new("Hz", "damped frequency of the linear car's mode 6").on_request(),
        f_d7 = Column::new("Hz", "damped frequency of the linear car's mode 7").on_request(),
        zeta_1 = Column::new("1", "damping ratio of the linear car's mode 1").on_request(),
        zeta_2 = Column::new("1", "damping ratio of the linear car's mode 2").on_request(),
        zeta_3 = Column::new("1", "damping ratio of the linear car's mode 3").on_request(),
        zeta_4 = Column::new("1", "damping ratio of the linear car's mode 4").on_request(),
        zeta_5 = Column::new("1", "damping ratio of the linear car's mode 5").on_request(),
        zeta_6 = Column::new("1", "damping ratio of the linear car's mode 6").on_request(),
        zeta_7 = Column::new("1", "damping ratio of the linear car's mode 7").on_request(),
        time_error = Column::new("1", "largest relative difference of the RMS and VDV columns between the last two integrations").with_road().on_request(),
    }
}

/// Where a time-domain output table holds its blocks: the seat's 7 columns first, then the
/// angular accelerations, 9 columns per wheel, the modes' frequencies and damping ratios,
/// and `time_error`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    /// Angular accelerations (0, 1 pitch, 2 pitch and roll).
    pub angular: usize,
    /// Wheels.
    pub wheels: usize,
    /// Modes.
    pub modes: usize,
}

/// Columns of the seat's block and of one wheel's.
pub(crate) const SEAT_COLUMNS: usize = 7;
/// Columns per wheel.
pub(crate) const WHEEL_COLUMNS: usize = 9;

impl Layout {
    /// The first wheel column of wheel `w`.
    pub fn wheel(&self, w: usize) -> usize {
        SEAT_COLUMNS + self.angular + WHEEL_COLUMNS * w
    }
    /// The first mode column.
    pub fn modes(&self) -> usize {
        self.wheel(self.wheels)
    }
    /// `time_error`.
    pub fn error(&self) -> usize {
        self.modes() + 2 * self.modes
    }
    /// Columns in all.
    pub fn len(&self) -> usize {
        self.error() + 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generated tables follow [`Layout`]: the generic writer puts each value under its
    /// name.
    #[test]
    fn tables_follow_the_layout() {
        let cases: [(&[Column], Layout, &[&str]); 3] = [
            (QUARTERS, Layout { angular: 0, wheels: 1, modes: 2 }, &[""]),
            (HALFS, Layout { angular: 1, wheels: 2, modes: 4 }, &["_1", "_2"]),
            (FULLS, Layout { angular: 2, wheels: 4, modes: 7 }, &["_fl", "_fr", "_rl", "_rr"]),
        ];
        for (table, layout, suffixes) in cases {
            assert_eq!(table.len(), layout.len());
            for (w, suffix) in suffixes.iter().enumerate() {
                assert_eq!(table[layout.wheel(w)].name, format!("rms_tyre_load{suffix}"));
                assert_eq!(table[layout.wheel(w) + 8].name, format!("max_damper_force{suffix}"));
            }
            assert_eq!(table[layout.modes()].name, "f_d1");
            assert_eq!(table[layout.modes() + layout.modes].name, "zeta_1");
            assert_eq!(table[layout.error()].name, "time_error");
            assert!(table[..layout.wheel(0)].iter().take(6).all(|c| c.name.contains("_acc")));
        }
    }
}

crate::slots! {
    /// The history columns of the quarter car (after `point` and `t`).
    pub enum QuarterHistory: Field = QUARTER_HISTORY {
        road = Field::new("m"),
        body_acc = Field::new("m/s^2"),
        body_acc_wk = Field::new("m/s^2"),
        travel = Field::new("m"),
        tyre_load = Field::new("N"),
        damper_force = Field::new("N"),
    }
}

crate::slots! {
    /// The history columns of the half car (after `point` and `t`).
    pub enum HalfHistory: Field = HALF_HISTORY {
        road_1 = Field::new("m"),
        road_2 = Field::new("m"),
        seat_acc = Field::new("m/s^2"),
        seat_acc_wk = Field::new("m/s^2"),
        pitch_acc = Field::new("rad/s^2"),
        travel_1 = Field::new("m"),
        travel_2 = Field::new("m"),
        tyre_load_1 = Field::new("N"),
        tyre_load_2 = Field::new("N"),
        damper_force_1 = Field::new("N"),
        damper_force_2 = Field::new("N"),
    }
}

crate::slots! {
    /// The history columns of the full car (after `point` and `t`).
    pub enum FullHistory: Field = FULL_HISTORY {
        road_fl = Field::new("m"),
        road_fr = Field::new("m"),
        road_rl = Field::new("m"),
        road_rr = Field::new("m"),
        seat_acc = Field::new("m/s^2"),
        seat_acc_wk = Field::new("m/s^2"),
        pitch_acc = Field::new("rad/s^2"),
        roll_acc = Field::new("rad/s^2"),
        travel_fl = Field::new("m"),
        travel_fr = Field::new("m"),
        travel_rl = Field::new("m"),
        travel_rr = Field::new("m"),
        tyre_load_fl = Field::new("N"),
        tyre_load_fr = Field::new("N"),
        tyre_load_rl = Field::new("N"),
        tyre_load_rr = Field::new("N"),
        damper_force_fl = Field::new("N"),
        damper_force_fr = Field::new("N"),
        damper_force_rl = Field::new("N"),
        damper_force_rr = Field::new("N"),
    }
}
