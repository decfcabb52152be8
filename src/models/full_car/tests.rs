//! The full car's invariants: the symmetric car on one profile is the half car with doubled
//! per-axle elements and no roll, where the anti-roll bars change nothing; on independent
//! tracks the bars change roll and the left and right wheels agree; the study-level errors.

use super::dense_tests::{Axle, Body, engine};
use super::spec::Out;
use crate::models::ModelKind;
use crate::models::dense;
use crate::models::half_car::HalfCarPoints;
use crate::models::half_car::spec::{In as HalfIn, Out as HalfOut};
use crate::road::coherence::Coherence;
use crate::road::{Band, Method, Road, RoadPoint};
use crate::table::Outputs;

const BODY: Body = (1400.0, 520.0, 2100.0, 1.2, 1.5, 1.55, 1.53);
const FRONT: Axle = (38.0, 24000.0, 1900.0, 6.0, 220e3, 0.0);
const REAR: Axle = (34.0, 21000.0, 1700.0, 0.0, 220e3, 0.0);
const ROAD: RoadPoint = RoadPoint { b: 2.56e-6, w: 2.0, u: 25.0 };

fn with_bars(a: Axle, k_arb: f64) -> Axle {
    (a.0, a.1, a.2, a.3, a.4, k_arb)
}

fn full(front: Axle, rear: Axle, seat: (f64, f64), coherence: Coherence) -> Outputs {
    let (status, out) = engine(BODY, front, rear, seat, ROAD, coherence);
    assert!(status.is_ok(), "{status:?}");
    out
}

/// The half car with each axle's two wheels as one (m_n, k, c, b, p doubled).
fn half_car(x_seat: f64) -> Outputs {
    let (m_s, _, j_y, a1, a2, ..) = BODY;
    let columns = dense::default_columns(&crate::models::half_car::SPEC);
    let road = Road { band: Band::Hz(0.5, 80.0), points: 512, method: Method::Auto, rtol: 1e-8 };
    let config = dense::road_config(&columns, &road, 2.0);
    let mut v = [f64::NAN; crate::models::MAX_INPUTS];
    let axle = |a: Axle, slots: [HalfIn; 5]| slots.into_iter().zip([a.0, a.1, a.2, a.3, a.4].map(|x| 2.0 * x));
    let given = [(HalfIn::m_s, m_s), (HalfIn::J_y, j_y), (HalfIn::a1, a1), (HalfIn::a2, a2), (HalfIn::x_seat, x_seat)]
        .into_iter()
        .chain(axle(FRONT, [HalfIn::m_n1, HalfIn::k1, HalfIn::c1, HalfIn::b1, HalfIn::p1]))
        .chain(axle(REAR, [HalfIn::m_n2, HalfIn::k2, HalfIn::c2, HalfIn::b2, HalfIn::p2]))
        .chain([(HalfIn::u, ROAD.u), (HalfIn::B, ROAD.b), (HalfIn::w, ROAD.w)]);
    for (slot, value) in given {
        v[slot] = value;
    }
    let (status, out) = dense::evaluate(&HalfCarPoints::new(&config), &mut v);
    assert!(status.is_ok(), "{status:?}");
    out
}

/// The full car's columns against the half car's (tyre loads halved: one wheel of two).
fn against_half_car(out: &Outputs, half: &Outputs, rtol: f64) -> Result<(), String> {
    let pairs = [
        ("rms_seat_acc", out[Out::rms_seat_acc], half[HalfOut::rms_seat_acc]),
        ("rms_seat_acc_wk", out[Out::rms_seat_acc_wk], half[HalfOut::rms_seat_acc_wk]),
        ("rms_pitch_acc", out[Out::rms_pitch_acc], half[HalfOut::rms_pitch_acc]),
        ("rms_tyre_load_fl", out[Out::rms_tyre_load_fl], 0.5 * half[HalfOut::rms_tyre_load_1]),
        ("rms_tyre_load_fr", out[Out::rms_tyre_load_fr], 0.5 * half[HalfOut::rms_tyre_load_1]),
        ("rms_tyre_load_rl", out[Out::rms_tyre_load_rl], 0.5 * half[HalfOut::rms_tyre_load_2]),
        ("rms_tyre_load_rr", out[Out::rms_tyre_load_rr], 0.5 * half[HalfOut::rms_tyre_load_2]),
        ("rms_travel_fl", out[Out::rms_travel_fl], half[HalfOut::rms_travel_1]),
        ("rms_travel_rr", out[Out::rms_travel_rr], half[HalfOut::rms_travel_2]),
        ("dlc_fl", out[Out::dlc_fl], half[HalfOut::dlc_1]),
        ("dlc_rr", out[Out::dlc_rr], half[HalfOut::dlc_2]),
    ];
    dense::compare(&pairs, rtol)
}

/// On identical tracks the symmetric car is the half car with doubled per-axle elements
/// (every RMS, the dlc, and its four modes among the seven), with no roll whatever the bars.
#[test]
fn identical_tracks_give_the_half_car() {
    let half = half_car(0.4);
    for k_arb in [0.0, 30000.0] {
        let out = full(with_bars(FRONT, k_arb), with_bars(REAR, 0.5 * k_arb), (0.4, 0.0), Coherence::Identical);
        against_half_car(&out, &half, 1e-8).unwrap_or_else(|e| panic!("k_arb {k_arb}:\n{e}"));
        assert!(out[Out::rms_roll_acc].abs() < f64::MIN_POSITIVE, "{}", out[Out::rms_roll_acc]);
        let full_f: Vec<f64> = [Out::f_d1, Out::f_d2, Out::f_d3, Out::f_d4, Out::f_d5, Out::f_d6, Out::f_d7]
            .iter()
            .map(|s| out[*s])
            .collect();
        for slot in [HalfOut::f_d1, HalfOut::f_d2, HalfOut::f_d3, HalfOut::f_d4] {
            let f = half[slot];
            assert!(full_f.iter().any(|g| (g - f).abs() < 1e-9 * f), "half-car mode {f} Hz not in {full_f:?}");
        }
    }
    // a seat off the centre line sees no roll either here
    let off = full(FRONT, REAR, (0.4, 0.45), Coherence::Identical);
    against_half_car(&off, &half, 1e-8).unwrap();
}

/// The bars act on roll only: on independent (and isotropic) tracks they change the roll
/// acceleration and the wheels' loads, and a stiffer bar raises roll acceleration (it
/// couples the wheels of an axle to the body).
#[test]
fn anti_roll_bars_change_roll_on_two_tracks() {
    for coherence in [Coherence::Independent, Coherence::Isotropic] {
        let soft = full(FRONT, REAR, (0.4, 0.0), coherence);
        let stiff = full(with_bars(FRONT, 30000.0), with_bars(REAR, 10000.0), (0.4, 0.0), coherence);
        let roll = (soft[Out::rms_roll_acc], stiff[Out::rms_roll_acc]);
        assert!(roll.1 > 1.05 * roll.0, "{coherence:?}: roll {roll:?}");
        assert!((stiff[Out::dlc_fl] - soft[Out::dlc_fl]).abs() > 1e-3 * soft[Out::dlc_fl]);
        // the symmetric motion does not see the bars
        let pitch = (soft[Out::rms_pitch_acc], stiff[Out::rms_pitch_acc]);
        assert!((pitch.0 - pitch.1).abs() <= 1e-8 * pitch.0, "{pitch:?}");
    }
}

/// The car and the two tracks are mirror images: fl = fr and rl = rr on independent and
/// isotropic tracks, bars or not; only a seat off the centre line tells left from right,
/// and it feels the roll.
#[test]
fn left_and_right_wheels_agree() {
    for coherence in [Coherence::Independent, Coherence::Isotropic] {
        let out = full(with_bars(FRONT, 20000.0), REAR, (0.4, 0.0), coherence);
        for (l, r) in [
            (Out::rms_tyre_load_fl, Out::rms_tyre_load_fr),
            (Out::rms_tyre_load_rl, Out::rms_tyre_load_rr),
            (Out::rms_travel_fl, Out::rms_travel_fr),
            (Out::rms_travel_rl, Out::rms_travel_rr),
            (Out::dlc_fl, Out::dlc_fr),
            (Out::dlc_rl, Out::dlc_rr),
        ] {
            assert!((out[l] - out[r]).abs() <= 1e-12 * out[l], "{}: {} vs {}", l.name(), out[l], out[r]);
        }
        let left = full(with_bars(FRONT, 20000.0), REAR, (0.4, 0.5), coherence);
        let right = full(with_bars(FRONT, 20000.0), REAR, (0.4, -0.5), coherence);
        assert!(left[Out::rms_seat_acc] > 1.01 * out[Out::rms_seat_acc]);
        assert!((left[Out::rms_seat_acc] - right[Out::rms_seat_acc]).abs() <= 1e-8 * left[Out::rms_seat_acc]);
    }
}

/// More coherent tracks roll the car less: independent > isotropic > identical (0).
#[test]
fn coherence_orders_roll() {
    let roll = |c| full(FRONT, REAR, (0.4, 0.0), c)[Out::rms_roll_acc];
    let (independent, isotropic) = (roll(Coherence::Independent), roll(Coherence::Isotropic));
    assert!(independent > isotropic && isotropic > 0.0, "{independent} {isotropic}");
}

/// A study that leaves out what roll needs gets an error naming the keys; a negative track
/// is an invalid parameter named at check time.
#[test]
fn missing_and_unphysical_parameters_are_named() {
    let model = ModelKind::FullCar;
    let keys = ["m_s", "r_x", "rho", "l", "chi", "t1", "t2", "k2", "eta", "beta", "mn_ms", "p_k"];
    let seat = ["x_seat", "y_seat"];
    let road = ["u", "class", "coherence"];
    let check = |keys: &[&str], road: bool| {
        let given: Vec<bool> = model.inputs().iter().map(|i| keys.contains(&i.name)).collect();
        model.check(&given, road).map_err(|e| e.keys.to_vec())
    };
    let all: Vec<&str> = keys.iter().chain(&seat).chain(&road).copied().collect();
    assert_eq!(check(&all, true), Ok(()));
    let without = |gone: &str| all.iter().copied().filter(|k| *k != gone).collect::<Vec<_>>();
    assert_eq!(check(&without("t2"), true), Err(["t1", "t2"].to_vec()));
    assert_eq!(check(&without("r_x"), true), Err(["J_x", "r_x"].to_vec()));
    assert_eq!(check(&without("y_seat"), true), Err(["x_seat", "y_seat"].to_vec()));
    assert_eq!(check(&without("coherence"), true), Err(["coherence"].to_vec()));
    let mut v = [f64::NAN; crate::models::MAX_INPUTS];
    let (m_s, j_x, j_y, a1, a2, _, t2) = BODY;
    use super::spec::In;
    for (slot, value) in [
        (In::m_s, m_s),
        (In::J_x, j_x),
        (In::J_y, j_y),
        (In::a1, a1),
        (In::a2, a2),
        (In::t1, -1.5),
        (In::t2, t2),
        (In::k1, FRONT.1),
        (In::k2, REAR.1),
        (In::beta, 0.08),
        (In::mn_ms, 0.1),
        (In::p_k, 9.0),
        (In::x_seat, 0.0),
        (In::y_seat, 3.0),
    ] {
        v[slot] = value;
    }
    model.resolve(&mut v).unwrap();
    match model.check_car(&v, &[]) {
        Err(crate::models::ModelError::InvalidParameter { name, .. }) => assert_eq!(name, "t1"),
        other => panic!("{other:?}"),
    }
    // a seat outside the car (3 m to the left) is a point of the body: allowed
    v[In::t1.index()] = 1.5;
    assert!(model.check_car(&v, &[]).is_ok());
}

/// A mid-size car (1400 kg, tracks 1.55/1.53 m, β = 0.08 s, tyres nine times the springs)
/// with an inertance `b_front` at each front wheel and the bars `k_arb`.
fn mid_size_car(b_front: f64, k_arb: [f64; 2]) -> super::FullCar {
    let axle = |m_n: f64, k: f64, b: f64| crate::models::half_car::Axle { m_n, k, c: 0.08 * k, b, p: 9.0 * k };
    super::FullCar {
        m_s: 1400.0,
        j_x: 504.0,
        j_y: 2526.0,
        a1: 1.215,
        a2: 1.485,
        t1: 1.55,
        t2: 1.53,
        front: axle(42.0, 24000.0, b_front),
        rear: axle(35.0, 20000.0, 0.0),
        k_arb,
        x_seat: 0.1,
        y_seat: 0.37,
    }
    .validated()
    .unwrap()
}

/// Each of the seven damped modes is a root of det(μ²M + μC + K) = 0: the determinant,
/// relative to Hadamard's bound (the product of the column norms), vanishes to rounding,
/// where it is of order one a little off the root.
#[test]
fn modes_are_roots_of_the_characteristic_determinant() {
    use nalgebra::{Complex, SMatrix};
    let car = mid_size_car(5.0, [20000.0, 8000.0]);
    let (m, c, k) = (car.mass_matrix(), car.damping_matrix(), car.stiffness_matrix());
    let relative_det = |mu: Complex<f64>| {
        let d: SMatrix<Complex<f64>, 7, 7> =
            SMatrix::from_fn(|i, j| mu * mu * m[(i, j)] + mu * c[(i, j)] + Complex::new(k[(i, j)], 0.0));
        let bound: f64 = d.column_iter().map(|col| col.norm()).product();
        d.determinant().norm() / bound
    };
    let modes = car.damped_modes(&mut super::FullCar::eigen_workspace()).unwrap();
    for (j, mode) in modes.iter().enumerate() {
        assert!(relative_det(mode.mu) < 1e-10, "mode {}: {}", j + 1, relative_det(mode.mu));
        assert!(relative_det(mode.mu * 1.01) > 1e-6, "mode {}: off the root {}", j + 1, relative_det(mode.mu * 1.01));
        assert!(j == 0 || mode.omega >= modes[j - 1].omega);
    }
}

/// The undamped modes drawn by the `modes` plot satisfy K φ = ω² M φ, are M-orthogonal,
/// rise in frequency, and on a symmetric car without bars include the half car's modes
/// (the symmetric ones) at the half car's undamped frequencies; the bars raise roll only.
#[test]
fn undamped_modes_solve_the_eigenproblem() {
    let car = |k_arb: [f64; 2]| mid_size_car(0.0, k_arb);
    let c = car([20000.0, 8000.0]);
    let (m, k) = (c.mass_matrix(), c.stiffness_matrix());
    let modes = c.undamped_modes().unwrap();
    assert_eq!(modes.len(), 7);
    for (i, (f, phi)) in modes.iter().enumerate() {
        let w2 = (std::f64::consts::TAU * f).powi(2);
        let residual = (k * phi - m * phi * w2).norm() / (k * phi).norm();
        assert!(residual < 1e-10, "mode {i}: residual {residual}");
        assert!(i == 0 || *f >= modes[i - 1].0);
        for (j, (_, psi)) in modes.iter().enumerate().take(i) {
            let cross = (phi.transpose() * m * psi)[0]
                / ((phi.transpose() * m * phi)[0] * (psi.transpose() * m * psi)[0]).sqrt();
            assert!(cross.abs() < 1e-9, "modes {j}, {i}: {cross}");
        }
        let d = c.mode_displacements(phi);
        assert!((d.iter().map(|v| v.abs()).fold(0.0, f64::max) - 1.0).abs() < 1e-12);
    }
    // the symmetric modes are the doubled half car's: det(K_h − ω² M_h) = 0 there
    let half = c.symmetric();
    let (mh, kh) = (half.mass_matrix(), half.stiffness_matrix());
    let bare = car([0.0, 0.0]).undamped_modes().unwrap();
    let symmetric: Vec<f64> =
        bare.iter().filter(|(_, phi)| phi[2].abs() < 1e-9 && (phi[3] - phi[4]).abs() < 1e-9).map(|m| m.0).collect();
    assert_eq!(symmetric.len(), 4, "{bare:?}");
    for f in symmetric {
        let w2 = (std::f64::consts::TAU * f).powi(2);
        let d = kh - mh * w2;
        let bound: f64 = d.column_iter().map(|col| col.norm()).product();
        assert!(d.determinant().abs() / bound < 1e-9, "{f} Hz is not a half-car mode");
    }
    // the bars leave the symmetric modes and raise the lowest antisymmetric one (roll)
    let roll =
        |modes: &[(f64, super::Vector7)]| modes.iter().find(|(_, phi)| phi[2].abs() > 1e-9).map(|m| m.0).unwrap();
    assert!(roll(&modes) > roll(&bare) * 1.05, "{} then {}", roll(&bare), roll(&modes));
}
