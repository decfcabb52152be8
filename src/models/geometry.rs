//! What the plots need of a model beyond its columns: its body (a corner, two rigid axles,
//! two axles on tyres, four corners), the columns that stand for comfort and road holding
//! (a family per axle or per wheel), the curves of its frequency-response table, and its
//! undamped modes as bars. The plot kinds ask for these; they never name a model. A new
//! model declares its geometry here and gets every plot whose needs it meets.

use super::ModelKind;
use crate::models::Values;

/// The body a model's plots draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    /// One corner (the quarter car): its frequency responses have the fixed points of
    /// section 10.3, and its suspension can be a layout.
    Corner,
    /// Two axles on rigid tyres (the pitch plane): nodes, the side view of the modes and the
    /// free oscillation are drawn from its columns and inputs.
    RigidAxles,
    /// Two axles on tyres (the half car).
    TwoAxles,
    /// Four corners (the full car).
    FourCorners,
}

/// A family of columns, one per axle or wheel: the plots take the worst (the largest).
pub type Family = &'static [&'static str];

/// Curves of the frequency-response table: one plot draws each `(column, label)` of the
/// family for every chosen point.
#[derive(Debug)]
pub struct FrfCurves {
    /// The columns of the frequency-response table and their legend suffixes (empty for a
    /// family of one).
    pub columns: &'static [(&'static str, &'static str)],
    /// The y axis.
    pub y_desc: &'static str,
    /// The title's words.
    pub what: &'static str,
}

/// An undamped mode as the plots draw it: its frequency, its displacements (the body's parts
/// then the wheels', the largest 1) and its node from G_s (positive rearward; infinite for a
/// mode without pitch).
#[derive(Clone, Debug, PartialEq)]
pub struct ModeBars {
    /// Frequency \[Hz\].
    pub f: f64,
    /// Displacements, in the order of [`Modes::parts`].
    pub bars: Vec<f64>,
    /// Node d = z_s/θ \[m\].
    pub node: f64,
}

/// The undamped modes of a model with wheels, drawn as bars.
#[derive(Debug)]
pub struct Modes {
    /// The bars' names: the body's parts first (`z_s`, `pitch`, then `roll` when it has one),
    /// then the wheels, front first.
    pub parts: &'static [&'static str],
    /// How many of `parts` are the body's.
    pub body: usize,
    /// The modes of a resolved point, by increasing frequency (`Err(why)` for a point that
    /// is not a valid car).
    pub of: fn(&Values) -> Result<Vec<ModeBars>, String>,
    /// The note under the panels.
    pub note: &'static str,
}

/// What a model's plots draw of it.
#[derive(Debug)]
pub struct Geometry {
    /// The body.
    pub body: Body,
    /// The comfort columns, best first.
    pub comfort: &'static [&'static str],
    /// The road-holding families, best first.
    pub road_holding: &'static [Family],
    /// `frf_body_acc`'s curves.
    pub frf_body_acc: Option<FrfCurves>,
    /// `frf_tyre_load`'s curves.
    pub frf_tyre_load: Option<FrfCurves>,
    /// The undamped modes as bars.
    pub modes: Option<Modes>,
}

impl Geometry {
    /// The frequency-response curves of a plot (`frf_body_acc` or `frf_tyre_load`).
    pub fn frf(&self, plot: &str) -> Option<&FrfCurves> {
        if plot == "frf_body_acc" { self.frf_body_acc.as_ref() } else { self.frf_tyre_load.as_ref() }
    }
}

impl ModelKind {
    /// What the model's plots draw of it.
    pub fn geometry(self) -> &'static Geometry {
        match self {
            ModelKind::QuarterCar | ModelKind::QuarterCarTime => &QUARTER_CAR,
            ModelKind::PitchPlane => &PITCH_PLANE,
            ModelKind::HalfCar | ModelKind::HalfCarTime => &HALF_CAR,
            ModelKind::FullCar | ModelKind::FullCarTime => &FULL_CAR,
        }
    }
}

const QUARTER_CAR: Geometry = Geometry {
    body: Body::Corner,
    comfort: &["rms_body_acc_wk", "rms_body_acc"],
    road_holding: &[&["dlc"], &["rms_tyre_load"]],
    frf_body_acc: Some(FrfCurves {
        columns: &[("body_acc", "")],
        y_desc: "body acceleration Ω²|Z/H| [1/s²]",
        what: "comfort, body acceleration per unit road amplitude",
    }),
    frf_tyre_load: Some(FrfCurves {
        columns: &[("tyre_load", "")],
        y_desc: "dynamic tyre load N/(pH) [-]",
        what: "road holding, dynamic tyre load per unit road amplitude",
    }),
    modes: None,
};

const PITCH_PLANE: Geometry = Geometry {
    body: Body::RigidAxles,
    comfort: &[],
    road_holding: &[],
    frf_body_acc: None,
    frf_tyre_load: None,
    modes: None,
};

const HALF_CAR: Geometry = Geometry {
    body: Body::TwoAxles,
    comfort: &["rms_seat_acc_wk", "rms_seat_acc"],
    road_holding: &[&["dlc_1", "dlc_2"], &["rms_tyre_load_1", "rms_tyre_load_2"]],
    frf_body_acc: Some(FrfCurves {
        columns: &[("seat_acc", "")],
        y_desc: "seat acceleration |a_seat/H| [1/s²]",
        what: "comfort, seat acceleration per unit road amplitude",
    }),
    frf_tyre_load: Some(FrfCurves {
        columns: &[("tyre_load_1", "front"), ("tyre_load_2", "rear")],
        y_desc: "dynamic tyre load |N/H| [N/m]",
        what: "road holding, dynamic tyre load per unit road amplitude",
    }),
    modes: Some(Modes {
        parts: &["z_s", "pitch", "front", "rear"],
        body: 2,
        of: half_car_modes,
        note: "Each mode's body bounce z_s, pitch as the front axle's lift a1·θ, and wheel hops, the largest \
               scaled to 1. Nodes from G_s, positive rearward.",
    }),
};

const FULL_CAR: Geometry = Geometry {
    body: Body::FourCorners,
    comfort: &["rms_seat_acc_wk", "rms_seat_acc"],
    road_holding: &[&["dlc_fl", "dlc_rl"], &["rms_tyre_load_fl", "rms_tyre_load_rl"]],
    frf_body_acc: Some(FrfCurves {
        columns: &[("seat_acc_s", "")],
        y_desc: "seat acceleration |a_seat/H| [1/s²], both tracks alike",
        what: "comfort, seat acceleration per unit road amplitude",
    }),
    frf_tyre_load: Some(FrfCurves {
        columns: &[("tyre_load_f_s", "front"), ("tyre_load_r_s", "rear")],
        y_desc: "dynamic tyre load |N/H| [N/m], both tracks alike",
        what: "road holding, dynamic tyre load per unit road amplitude",
    }),
    modes: Some(Modes {
        parts: &["z_s", "pitch", "roll", "fl", "fr", "rl", "rr"],
        body: 3,
        of: full_car_modes,
        note: "Each mode's body bounce z_s, pitch as the front axle's lift a1·θ, roll as the left side's lift \
               (t1/2)·φ, and wheel hops, the largest scaled to 1. Nodes from G_s, positive rearward; tramp: an \
               axle's wheels in opposition.",
    }),
};

/// The full car's seven undamped modes.
fn full_car_modes(v: &Values) -> Result<Vec<ModeBars>, String> {
    let car = super::full_car::FullCar::from_values(v).map_err(|e| e.to_string())?;
    let modes = car.undamped_modes().ok_or("the mass matrix is singular")?;
    Ok(modes
        .iter()
        .map(|(f, shape)| ModeBars { f: *f, bars: car.mode_displacements(shape).to_vec(), node: shape[0] / shape[1] })
        .collect())
}

/// The half car's four undamped modes, K φ = ω² M φ of (10.6) and (10.8), in the
/// coordinates (z_s, θ, y_1, y_2) shown as (z_s, a1·θ, y_1, y_2), the largest 1.
fn half_car_modes(v: &Values) -> Result<Vec<ModeBars>, String> {
    use super::half_car::spec::In;
    let axle = |m_n, k, c, b, p| super::half_car::Axle { m_n, k, c, b, p };
    let front = axle(v[In::m_n1], v[In::k1], v[In::c1], v[In::b1], v[In::p1]);
    let rear = axle(v[In::m_n2], v[In::k2], v[In::c2], v[In::b2], v[In::p2]);
    let car = super::half_car::HalfCar::new(v[In::m_s], v[In::J_y], v[In::a1], v[In::a2], front, rear, v[In::x_seat])
        .map_err(|e| e.to_string())?;
    let l = car.mass_matrix().cholesky().ok_or("the mass matrix is singular")?.l();
    let l_inv = l.try_inverse().ok_or("the mass matrix is singular")?;
    let a = l_inv * car.stiffness_matrix() * l_inv.transpose();
    let eig = nalgebra::SymmetricEigen::new((a + a.transpose()) * 0.5);
    let a1 = v[In::a1];
    let mut modes: Vec<ModeBars> = (0..4)
        .map(|i| {
            let shape = l_inv.transpose() * eig.eigenvectors.column(i);
            let mut bars = vec![shape[0], a1 * shape[1], shape[2], shape[3]];
            let (big, sign) =
                bars.iter().fold((0.0f64, 1.0), |(m, s), &x| if x.abs() > m { (x.abs(), x.signum()) } else { (m, s) });
            bars.iter_mut().for_each(|x| *x *= sign / big.max(f64::MIN_POSITIVE));
            let f = eig.eigenvalues[i].max(0.0).sqrt() / std::f64::consts::TAU;
            ModeBars { f, bars, node: shape[0] / shape[1] }
        })
        .collect();
    modes.sort_by(|a, b| a.f.total_cmp(&b.f));
    Ok(modes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The half car's modes on stiff tyres approach the pitch plane's: two body modes with
    /// its frequencies and nodes, and two wheel hops near sqrt((k + p)/m_n).
    #[test]
    fn half_car_modes_are_the_pitch_planes_on_stiff_tyres() {
        use super::super::half_car::spec::In;
        let mut v = [f64::NAN; crate::models::MAX_INPUTS];
        for (slot, value) in [
            (In::m_s, 1000.0),
            (In::J_y, 1620.0),
            (In::a1, 1.2),
            (In::a2, 1.5),
            (In::m_n1, 1.0),
            (In::m_n2, 1.0),
            (In::k1, 31500.0),
            (In::k2, 28000.0),
            (In::c1, 0.0),
            (In::c2, 0.0),
            (In::b1, 0.0),
            (In::b2, 0.0),
            (In::p1, 1e9),
            (In::p2, 1e9),
            (In::x_seat, 0.0),
        ] {
            v[slot] = value;
        }
        let modes = half_car_modes(&v).unwrap();
        assert_eq!(modes.len(), 4);
        let plane = crate::models::pitch_plane::PitchPlane::new(1000.0, 1620.0, 1.2, 1.5, 31500.0, 28000.0, 0.0, 0.0)
            .unwrap()
            .undamped_modes();
        for (j, m) in modes[..2].iter().enumerate() {
            let f = plane.omega[j] / std::f64::consts::TAU;
            assert!((m.f - f).abs() < 1e-3 * f, "{} against {f}", m.f);
            assert!((m.node - plane.d[j]).abs() < 1e-2, "node {} against {}", m.node, plane.d[j]);
        }
        for m in &modes[2..] {
            assert!(m.bars[2].abs().max(m.bars[3].abs()) > 0.99, "a wheel hop: {:?}", m.bars);
        }
        assert!(modes.iter().all(|m| (m.bars.iter().fold(0.0f64, |a, b| a.max(b.abs())) - 1.0).abs() < 1e-12));
    }
}
