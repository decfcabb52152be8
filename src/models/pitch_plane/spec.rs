//! The table of the pitch plane (Fig. 10.15): its inputs, outputs, with
//! named slots generated together with the table, so that no index is written by hand.

use crate::models::two_axle::inputs as two_axle;
use crate::table::{Column, InputSpec, Kind};

crate::slots! {
    /// The inputs of the pitch plane, in table order (the results' input columns).
    pub enum In: InputSpec = INPUTS {
        m_s = two_axle::M_S,
        J_y = two_axle::J_Y,
        a1 = two_axle::A1,
        a2 = two_axle::A2,
        k1 = InputSpec::new("N/m", "front axle stiffness"),
        k2 = InputSpec::new("N/m", "rear axle stiffness"),
        c1 = InputSpec::new("N s/m", "front axle damping"),
        c2 = InputSpec::new("N s/m", "rear axle damping"),
        k3 = InputSpec::new("N/m", "bounce-only interconnection stiffness (10.9)"),
        c3 = InputSpec::new("N s/m", "bounce-only interconnection damping (10.9)"),
        rho = two_axle::RHO,
        eta = two_axle::ETA,
        l = two_axle::L,
        chi = two_axle::CHI,
        beta = two_axle::BETA,
        k_zz = InputSpec::new("N/m", "bounce stiffness of the general matrix (10.111)"),
        k_ztheta = InputSpec::new("N", "bounce-pitch coupling stiffness (10.111)"),
        k_thetatheta = InputSpec::new("N m", "pitch stiffness (10.111)"),
    }
}

crate::slots! {
    /// The outputs of the pitch plane, in table order.
    pub enum Out: Column = OUTPUTS {
        f_1 = Column::new("Hz", "undamped natural frequency of mode 1 (10.65)"),
        f_2 = Column::new("Hz", "undamped natural frequency of mode 2"),
        d_1 = Column::new("m", "node of mode 1 from G_s, positive rearward (10.75)"),
        d_2 = Column::new("m", "node of mode 2 from G_s, positive rearward"),
        d_rear = Column::new("m", "the node behind G_s (the exercise tables' d1)"),
        d_front = Column::new("m", "the node ahead of G_s (the exercise tables' d2)"),
        bounce_mode = Column::new("", "the mode whose node is farther from G_s").kind(Kind::U32),
        zeta_1 = Column::new("1", "damping ratio of damped mode 1"),
        zeta_2 = Column::new("1", "damping ratio of damped mode 2"),
        f_d1 = Column::new("Hz", "damped frequency of mode 1"),
        f_d2 = Column::new("Hz", "damped frequency of mode 2"),
        proportional = Column::new("", "whether C = beta K (10.70)").kind(Kind::Bool),
        modal_m1 = Column::new("kg", "principal mass of mode 1 (10.78), x = (d, 1)"),
        modal_m2 = Column::new("kg", "principal mass of mode 2"),
        modal_k1 = Column::new("N/m", "principal stiffness of mode 1"),
        modal_k2 = Column::new("N/m", "principal stiffness of mode 2"),
        modal_c1 = Column::new("N s/m", "principal damping of mode 1"),
        modal_c2 = Column::new("N s/m", "principal damping of mode 2"),
        node_in_wheelbase_1 = Column::new("1", "fraction of a period the moving node of mode 1 stays between the axles (10.110)"),
        node_in_wheelbase_2 = Column::new("1", "fraction of a period the moving node of mode 2 stays between the axles"),
    }
}
