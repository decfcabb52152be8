//! The table of the half car (eqs. 10.5-10.8): its inputs, outputs and frequency-response fields, with
//! named slots generated together with the table, so that no index is written by hand.

use crate::models::two_axle::inputs as two_axle;
use crate::road::inputs as road;
use crate::road::iso2631::COMFORT_LABELS;
use crate::table::{Column, Field, InputSpec, Kind, Written};

crate::slots! {
    /// The inputs of the half car, in table order (the results' input columns).
    pub enum In: InputSpec = INPUTS {
        m_s = two_axle::M_S,
        J_y = two_axle::J_Y,
        a1 = two_axle::A1,
        a2 = two_axle::A2,
        m_n1 = InputSpec::new("kg", "front unsprung mass"),
        m_n2 = InputSpec::new("kg", "rear unsprung mass"),
        k1 = InputSpec::new("N/m", "front suspension stiffness"),
        k2 = InputSpec::new("N/m", "rear suspension stiffness"),
        c1 = InputSpec::new("N s/m", "front damping"),
        c2 = InputSpec::new("N s/m", "rear damping"),
        b1 = InputSpec::new("kg", "front inertance"),
        b2 = InputSpec::new("kg", "rear inertance"),
        p1 = InputSpec::new("N/m", "front tyre stiffness"),
        p2 = InputSpec::new("N/m", "rear tyre stiffness"),
        x_seat = InputSpec::new("m", "seat position from G_s, positive rearward"),
        rho = two_axle::RHO,
        eta = two_axle::ETA,
        l = two_axle::L,
        chi = two_axle::CHI,
        // written only when given: a car given by c1, c2 (or p1, p2) in other ratios has no
        // beta (or p_k), and the column would hold NaN in ok rows
        beta = two_axle::BETA.written(Written::WhenGiven),
        mn_ms = InputSpec::new("1", "total unsprung / sprung mass, split between the axles as the sprung mass is (10.9)"),
        p_k = InputSpec::new("1", "tyre / suspension stiffness, per axle").written(Written::WhenGiven),
        u = road::U,
        B = road::B,
        w = road::W,
        class = road::CLASS,
    }
}

crate::slots! {
    /// The outputs of the half car, in table order.
    pub enum Out: Column = OUTPUTS {
        f_d1 = Column::new("Hz", "damped frequency of mode 1"),
        f_d2 = Column::new("Hz", "damped frequency of mode 2"),
        f_d3 = Column::new("Hz", "damped frequency of mode 3"),
        f_d4 = Column::new("Hz", "damped frequency of mode 4"),
        zeta_1 = Column::new("1", "damping ratio of mode 1"),
        zeta_2 = Column::new("1", "damping ratio of mode 2"),
        zeta_3 = Column::new("1", "damping ratio of mode 3"),
        zeta_4 = Column::new("1", "damping ratio of mode 4"),
        rms_seat_acc = Column::road("m/s^2", "RMS vertical acceleration at x_seat"),
        rms_seat_acc_wk = Column::road("m/s^2", "ISO 2631-1 Wk-weighted RMS seat acceleration"),
        rms_pitch_acc = Column::road("rad/s^2", "RMS pitch acceleration"),
        rms_tyre_load_1 = Column::road("N", "RMS dynamic tyre load, front"),
        rms_tyre_load_2 = Column::road("N", "RMS dynamic tyre load, rear"),
        rms_travel_1 = Column::road("m", "RMS suspension travel, front"),
        rms_travel_2 = Column::road("m", "RMS suspension travel, rear"),
        dlc_1 = Column::road("1", "dynamic load coefficient, front"),
        dlc_2 = Column::road("1", "dynamic load coefficient, rear"),
        comfort = Column::road("", "ISO 2631-1 Annex C label of rms_seat_acc_wk").kind(Kind::Label(COMFORT_LABELS)),
        rms_error = Column::new("1", "estimated relative error of the row's least accurate RMS").with_road().on_request(),
    }
}

crate::slots! {
    /// The frequency-response columns of the half car (after `point` and `f`), modulus then phase.
    pub enum Frf: Field = FRF {
        seat_acc = Field::new("1/s^2"),
        seat_acc_phase = Field::new("rad"),
        pitch_acc = Field::new("rad/(m s^2)"),
        pitch_acc_phase = Field::new("rad"),
        tyre_load_1 = Field::new("N/m"),
        tyre_load_1_phase = Field::new("rad"),
        tyre_load_2 = Field::new("N/m"),
        tyre_load_2_phase = Field::new("rad"),
        travel_1 = Field::new("1"),
        travel_1_phase = Field::new("rad"),
        travel_2 = Field::new("1"),
        travel_2_phase = Field::new("rad"),
    }
}

/// Where the table holds the road inputs.
pub(crate) const ROAD: road::RoadInputs =
    road::RoadInputs { u: In::u.index(), b: In::B.index(), w: In::w.index(), class: In::class.index() };
