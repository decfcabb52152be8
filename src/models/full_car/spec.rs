//! The table of the full car (7 DOF): its inputs, outputs and frequency-response fields, with
//! named slots generated together with the table, so that no index is written by hand. The
//! per-wheel parameters (`m_n1` … `p2`) are those of each of the two wheels of an axle.

use crate::models::two_axle::inputs as two_axle;
use crate::road::inputs as road;
use crate::road::iso2631::COMFORT_LABELS;
use crate::table::{Column, Field, InputSpec, Kind, Written};

crate::slots! {
    /// The inputs of the full car, in table order (the results' input columns).
    pub enum In: InputSpec = INPUTS {
        m_s = two_axle::M_S,
        J_x = InputSpec::new("kg m^2", "roll moment of inertia about G_s"),
        J_y = two_axle::J_Y,
        a1 = two_axle::A1,
        a2 = two_axle::A2,
        t1 = InputSpec::new("m", "front track width"),
        t2 = InputSpec::new("m", "rear track width"),
        m_n1 = InputSpec::new("kg", "unsprung mass of each front wheel"),
        m_n2 = InputSpec::new("kg", "unsprung mass of each rear wheel"),
        k1 = InputSpec::new("N/m", "suspension stiffness of each front wheel"),
        k2 = InputSpec::new("N/m", "suspension stiffness of each rear wheel"),
        c1 = InputSpec::new("N s/m", "damping of each front wheel"),
        c2 = InputSpec::new("N s/m", "damping of each rear wheel"),
        b1 = InputSpec::new("kg", "inertance of each front wheel"),
        b2 = InputSpec::new("kg", "inertance of each rear wheel"),
        p1 = InputSpec::new("N/m", "tyre stiffness of each front wheel"),
        p2 = InputSpec::new("N/m", "tyre stiffness of each rear wheel"),
        k_arb1 = InputSpec::new("N/m", "front anti-roll bar: 1/2 k_arb1 (travel_fl - travel_fr)^2"),
        k_arb2 = InputSpec::new("N/m", "rear anti-roll bar: 1/2 k_arb2 (travel_rl - travel_rr)^2"),
        x_seat = InputSpec::new("m", "seat position from G_s, positive rearward"),
        y_seat = InputSpec::new("m", "seat position from G_s, positive to the left"),
        rho = two_axle::RHO,
        eta = two_axle::ETA,
        l = two_axle::L,
        chi = two_axle::CHI,
        // a ratio of a proportionally damped car, written only when the study gives it: a
        // car given by c1, c2 (or p1, p2) in other ratios has no beta (or p_k)
        beta = two_axle::BETA.written(Written::WhenGiven),
        mn_ms = InputSpec::new("1", "total unsprung (four wheels) / sprung mass, split between the axles as the sprung mass is, then equally between the wheels"),
        p_k = InputSpec::new("1", "tyre / suspension stiffness, per wheel").written(Written::WhenGiven),
        r_x = InputSpec::new("m", "roll radius of gyration, J_x = m_s r_x^2"),
        u = road::U,
        B = road::B,
        w = road::W,
        class = road::CLASS,
        coherence = road::COHERENCE,
    }
}

crate::slots! {
    /// The outputs of the full car, in table order.
    pub enum Out: Column = OUTPUTS {
        f_d1 = Column::new("Hz", "damped frequency of mode 1"),
        f_d2 = Column::new("Hz", "damped frequency of mode 2"),
        f_d3 = Column::new("Hz", "damped frequency of mode 3"),
        f_d4 = Column::new("Hz", "damped frequency of mode 4"),
        f_d5 = Column::new("Hz", "damped frequency of mode 5"),
        f_d6 = Column::new("Hz", "damped frequency of mode 6"),
        f_d7 = Column::new("Hz", "damped frequency of mode 7"),
        zeta_1 = Column::new("1", "damping ratio of mode 1"),
        zeta_2 = Column::new("1", "damping ratio of mode 2"),
        zeta_3 = Column::new("1", "damping ratio of mode 3"),
        zeta_4 = Column::new("1", "damping ratio of mode 4"),
        zeta_5 = Column::new("1", "damping ratio of mode 5"),
        zeta_6 = Column::new("1", "damping ratio of mode 6"),
        zeta_7 = Column::new("1", "damping ratio of mode 7"),
        rms_seat_acc = Column::road("m/s^2", "RMS vertical acceleration at (x_seat, y_seat)"),
        rms_seat_acc_wk = Column::road("m/s^2", "ISO 2631-1 Wk-weighted RMS seat acceleration"),
        rms_pitch_acc = Column::road("rad/s^2", "RMS pitch acceleration"),
        rms_roll_acc = Column::road("rad/s^2", "RMS roll acceleration"),
        rms_tyre_load_fl = Column::road("N", "RMS dynamic tyre load, front left"),
        rms_tyre_load_fr = Column::road("N", "RMS dynamic tyre load, front right"),
        rms_tyre_load_rl = Column::road("N", "RMS dynamic tyre load, rear left"),
        rms_tyre_load_rr = Column::road("N", "RMS dynamic tyre load, rear right"),
        rms_travel_fl = Column::road("m", "RMS suspension travel, front left"),
        rms_travel_fr = Column::road("m", "RMS suspension travel, front right"),
        rms_travel_rl = Column::road("m", "RMS suspension travel, rear left"),
        rms_travel_rr = Column::road("m", "RMS suspension travel, rear right"),
        dlc_fl = Column::road("1", "dynamic load coefficient, front left"),
        dlc_fr = Column::road("1", "dynamic load coefficient, front right"),
        dlc_rl = Column::road("1", "dynamic load coefficient, rear left"),
        dlc_rr = Column::road("1", "dynamic load coefficient, rear right"),
        comfort = Column::road("", "ISO 2631-1 Annex C label of rms_seat_acc_wk").kind(Kind::Label(COMFORT_LABELS)),
        rms_error = Column::new("1", "estimated relative error of the row's least accurate RMS").with_road().on_request(),
    }
}

crate::slots! {
    /// The frequency-response columns of the full car (after `point` and `f`), modulus then
    /// phase: `_s` per unit of the two tracks' common part (h_left = h_right = 1, one profile),
    /// `_a` per unit of their difference (h_left = 1, h_right = −1), the rear axle l/u behind
    /// the front in both. A left wheel responds with s + a, a right wheel with s − a (the
    /// `_f`/`_r` columns are the left wheels of the front and rear axles).
    pub enum Frf: Field = FRF {
        seat_acc_s = Field::new("1/s^2"),
        seat_acc_s_phase = Field::new("rad"),
        seat_acc_a = Field::new("1/s^2"),
        seat_acc_a_phase = Field::new("rad"),
        pitch_acc_s = Field::new("rad/(m s^2)"),
        pitch_acc_s_phase = Field::new("rad"),
        roll_acc_a = Field::new("rad/(m s^2)"),
        roll_acc_a_phase = Field::new("rad"),
        tyre_load_f_s = Field::new("N/m"),
        tyre_load_f_s_phase = Field::new("rad"),
        tyre_load_f_a = Field::new("N/m"),
        tyre_load_f_a_phase = Field::new("rad"),
        tyre_load_r_s = Field::new("N/m"),
        tyre_load_r_s_phase = Field::new("rad"),
        tyre_load_r_a = Field::new("N/m"),
        tyre_load_r_a_phase = Field::new("rad"),
        travel_f_s = Field::new("1"),
        travel_f_s_phase = Field::new("rad"),
        travel_f_a = Field::new("1"),
        travel_f_a_phase = Field::new("rad"),
        travel_r_s = Field::new("1"),
        travel_r_s_phase = Field::new("rad"),
        travel_r_a = Field::new("1"),
        travel_r_a_phase = Field::new("rad"),
    }
}

/// Where the table holds the road inputs.
pub(crate) const ROAD: road::RoadInputs =
    road::RoadInputs { u: In::u.index(), b: In::B.index(), w: In::w.index(), class: In::class.index() };
