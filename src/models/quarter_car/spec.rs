//! The table of the quarter car (Fig. 10.4): its inputs, outputs and frequency-response fields, with
//! named slots generated together with the table, so that no index is written by hand.

use crate::road::inputs as road;
use crate::road::iso2631::COMFORT_LABELS;
use crate::table::{Column, Field, InputSpec, Kind, Written};

crate::slots! {
    /// The inputs of the quarter car, in table order (the results' input columns).
    pub enum In: InputSpec = INPUTS {
        m_s = InputSpec::new("kg", "sprung mass (the whole car's)"),
        m_n = InputSpec::new("kg", "unsprung mass"),
        k = InputSpec::new("N/m", "suspension stiffness"),
        c = InputSpec::new("N s/m", "damping coefficient (inf: stuck damper)"),
        b = InputSpec::new("kg", "inertance of the inerter (10.1)"),
        p = InputSpec::new("N/m", "tyre vertical stiffness"),
        mn_ms = InputSpec::new("1", "m_n / m_s"),
        p_k = InputSpec::new("1", "p / k"),
        c_copt = InputSpec::new("1", "c / c_opt, c_opt of 10.43"),
        u = road::U,
        B = road::B,
        w = road::W,
        class = road::CLASS,
        layout = InputSpec::new("", "suspension layout, e.g. \"k | (c_s - b_s)\" (section 10.4)")
            .kind(Kind::OwnLabel)
            .written(Written::WhenGiven),
        k_s = InputSpec::new("N/m", "a layout's second spring").written(Written::WhenGiven),
        c_s = InputSpec::new("N s/m", "a layout's second damper").written(Written::WhenGiven),
        b_s = InputSpec::new("kg", "a layout's second inerter").written(Written::WhenGiven),
        k_n = InputSpec::new("N/m", "a layout's third spring").written(Written::WhenGiven),
        c_n = InputSpec::new("N s/m", "a layout's third damper").written(Written::WhenGiven),
        b_n = InputSpec::new("kg", "a layout's third inerter").written(Written::WhenGiven),
    }
}

crate::slots! {
    /// The outputs of the quarter car, in table order.
    pub enum Out: Column = OUTPUTS {
        f_u1 = Column::new("Hz", "undamped natural frequency 1, exact (10.37)"),
        f_u2 = Column::new("Hz", "undamped natural frequency 2, exact (10.37)"),
        f_u1_approx = Column::new("Hz", "approximate undamped frequency 1 (10.39)"),
        f_u2_approx = Column::new("Hz", "approximate undamped frequency 2 (10.39)"),
        f_c = Column::new("Hz", "stuck-damper frequency (10.41)"),
        c_opt = Column::new("N s/m", "optimal comfort damping (10.43)"),
        c_tangent = Column::new("N s/m", "damping with a horizontal tangent at A (10.42, exact)"),
        zeta_1 = Column::new("1", "damping ratio of mode 1"),
        zeta_2 = Column::new("1", "damping ratio of mode 2"),
        omega_1 = Column::new("rad/s", "natural angular frequency |mu_1|"),
        omega_2 = Column::new("rad/s", "natural angular frequency |mu_2|"),
        f_d1 = Column::new("Hz", "damped frequency Im(mu_1)/2pi"),
        f_d2 = Column::new("Hz", "damped frequency Im(mu_2)/2pi"),
        shape_1 = Column::new("1", "|Z/Y| of damped mode 1"),
        shape_2 = Column::new("1", "|Y/Z| of damped mode 2"),
        peak_body_acc = Column::new("1/s^2", "maximum of Omega^2 |G_z| over the peak band"),
        f_peak_body_acc = Column::new("Hz", "frequency of peak_body_acc"),
        peak_tyre_load = Column::new("1", "maximum of N/(pH) over the peak band"),
        f_peak_tyre_load = Column::new("Hz", "frequency of peak_tyre_load"),
        rms_body_acc = Column::road("m/s^2", "RMS body acceleration"),
        rms_body_acc_wk = Column::road("m/s^2", "ISO 2631-1 Wk-weighted RMS body acceleration"),
        rms_tyre_load = Column::road("N", "RMS dynamic tyre load"),
        rms_travel = Column::road("m", "RMS suspension travel z - y"),
        dlc = Column::road("1", "dynamic load coefficient rms_tyre_load / ((m_s + m_n) g)"),
        comfort = Column::road("", "ISO 2631-1 Annex C label of rms_body_acc_wk").kind(Kind::Label(COMFORT_LABELS)),
        c_road_holding = Column::new("N s/m", "damping minimising peak_tyre_load (10.3.2)").on_request(),
        peak_tyre_load_min = Column::new("1", "peak_tyre_load at c_road_holding").on_request(),
        c_min_rms_body_acc = Column::new("N s/m", "damping minimising rms_body_acc").with_road().on_request(),
        c_min_rms_body_acc_wk = Column::new("N s/m", "damping minimising rms_body_acc_wk").with_road().on_request(),
        c_min_rms_tyre_load = Column::new("N s/m", "damping minimising rms_tyre_load").with_road().on_request(),
        rms_body_acc_min = Column::new("m/s^2", "rms_body_acc at c_min_rms_body_acc").with_road().on_request(),
        rms_body_acc_wk_min = Column::new("m/s^2", "rms_body_acc_wk at c_min_rms_body_acc_wk").with_road().on_request(),
        rms_tyre_load_min = Column::new("N", "rms_tyre_load at c_min_rms_tyre_load").with_road().on_request(),
        best_rms_body_acc_wk = Column::new("m/s^2", "least rms_body_acc_wk over the layout's element values (k fixed)").with_road().on_request(),
        best_rms_tyre_load = Column::new("N", "least rms_tyre_load over the layout's element values (k fixed)").with_road().on_request(),
        rms_error = Column::new("1", "estimated relative error of the row's least accurate RMS").with_road().on_request(),
        best_rms_body_acc_wk_at_c = Column::new("N s/m", "c where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_b = Column::new("kg", "b where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_k_s = Column::new("N/m", "k_s where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_c_s = Column::new("N s/m", "c_s where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_b_s = Column::new("kg", "b_s where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_k_n = Column::new("N/m", "k_n where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_c_n = Column::new("N s/m", "c_n where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_body_acc_wk_at_b_n = Column::new("kg", "b_n where best_rms_body_acc_wk is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_c = Column::new("N s/m", "c where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_b = Column::new("kg", "b where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_k_s = Column::new("N/m", "k_s where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_c_s = Column::new("N s/m", "c_s where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_b_s = Column::new("kg", "b_s where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_k_n = Column::new("N/m", "k_n where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_c_n = Column::new("N s/m", "c_n where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
        best_rms_tyre_load_at_b_n = Column::new("kg", "b_n where best_rms_tyre_load is reached (0 when the layout has no such element)").with_road().on_request(),
    }
}

crate::slots! {
    /// The frequency-response columns of the quarter car (after `point` and `f`), modulus then phase.
    pub enum Frf: Field = FRF {
        body_acc = Field::new("1/s^2"),
        body_acc_phase = Field::new("rad"),
        tyre_load = Field::new("1"),
        tyre_load_phase = Field::new("rad"),
        travel = Field::new("1"),
        travel_phase = Field::new("rad"),
        z = Field::new("1"),
        z_phase = Field::new("rad"),
        y = Field::new("1"),
        y_phase = Field::new("rad"),
    }
}

/// Where the table holds the road inputs.
pub(crate) const ROAD: road::RoadInputs =
    road::RoadInputs { u: In::u.index(), b: In::B.index(), w: In::w.index(), class: In::class.index() };
