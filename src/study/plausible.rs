//! Plausibility notes: values a study allows but that a car seldom has, so that a stiffness
//! in kN/m written as N/m, a road band above every mode or a peak band beside the peak is
//! said before the run instead of giving confident numbers of another car. Each note names
//! the input and the value, once per study, with the range of the values that offend and the
//! share of the points they come from. They are warnings, never errors: a study may be about
//! odd cars. The ranges (README, "Plausibility notes"):
//! - static sag m_s·g/k of each spring (per axle of the pitch plane and half car, per corner
//!   of the full car, from the share of the sprung mass the axle carries) outside 1–50 cm;
//! - an undamped body mode (bounce, pitch, roll) outside 0.3–5 Hz, a wheel mode (hop) outside
//!   3–30 Hz, estimated from the resolved inputs (the quarter car's exact 10.37; the body on
//!   its springs in series with the tyres and the wheels on springs and tyres otherwise);
//! - a `[road] band` that holds none of these modes;
//! - a peak column (`f_peak_*`) on an edge of `[output] peak_band`, from the preview's rows;
//! - a heatmap whose every contour level is outside the preview's values of its column.
//!
//! The quarter car with a layout other than `k | c | b` gets no sag or mode estimate (its
//! static stiffness and modes depend on the network).

use super::Study;
use crate::models::G;
use crate::models::Values;
use crate::road::Band;
use std::collections::BTreeMap;

/// Plausible static sag \[m\].
pub const SAG: (f64, f64) = (0.01, 0.5);
/// Plausible body modes \[Hz\].
pub const BODY: (f64, f64) = (0.3, 5.0);
/// Plausible wheel modes \[Hz\].
pub const WHEEL: (f64, f64) = (3.0, 30.0);

/// One quantity of one point and the inputs it comes from.
struct Estimate {
    /// What it is, as the note says it (`static sag m_s·g/k`).
    what: String,
    value: f64,
    inputs: Vec<(&'static str, f64)>,
}

/// The points where one quantity offends: how many, the range of its values and of the
/// inputs behind it.
#[derive(Default)]
struct Tally {
    n: u64,
    lo: f64,
    hi: f64,
    inputs: Vec<(&'static str, f64, f64)>,
}

impl Tally {
    fn add(&mut self, e: &Estimate) {
        if self.n == 0 {
            (self.lo, self.hi) = (e.value, e.value);
            self.inputs = e.inputs.iter().map(|&(k, v)| (k, v, v)).collect();
        }
        self.n += 1;
        (self.lo, self.hi) = (self.lo.min(e.value), self.hi.max(e.value));
        for (t, &(_, v)) in self.inputs.iter_mut().zip(&e.inputs) {
            (t.1, t.2) = (t.1.min(v), t.2.max(v));
        }
    }
}

/// A number with three significant digits, without trailing zeros.
pub(crate) fn num(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

fn span(lo: f64, hi: f64, scale: f64) -> String {
    if num(lo * scale) == num(hi * scale) {
        num(lo * scale)
    } else {
        format!("{}-{}", num(lo * scale), num(hi * scale))
    }
}

/// A length in cm below a metre, else in m.
fn length(lo: f64, hi: f64) -> String {
    if hi < 1.0 { format!("{} cm", span(lo, hi, 100.0)) } else { format!("{} m", span(lo, hi, 1.0)) }
}

/// The notes on the resolved `points` of `study` (each resolved already; points that did
/// not resolve are left out by the caller).
pub fn input_notes<'a>(study: &Study, points: impl Iterator<Item = &'a Values>) -> Vec<String> {
    let mut sag: BTreeMap<String, Tally> = BTreeMap::new();
    let mut modes: BTreeMap<String, Tally> = BTreeMap::new();
    let mut band_misses = Tally::default();
    let (mut total, mut mode_range) = (0u64, (f64::INFINITY, 0.0f64));
    let band = study.road.as_ref().and_then(|r| match r.band {
        Band::Hz(lo, hi) => Some((lo, hi)),
        Band::Full => None,
    });
    for v in points {
        let Some(car) = Car::of(study, v) else { continue };
        total += 1;
        for e in car.sags() {
            if !(SAG.0..=SAG.1).contains(&e.value) {
                sag.entry(e.what.clone()).or_default().add(&e);
            }
        }
        let all = car.modes();
        for (e, range) in &all {
            if !(range.0..=range.1).contains(&e.value) {
                modes.entry(e.what.clone()).or_default().add(e);
            }
            mode_range = (mode_range.0.min(e.value), mode_range.1.max(e.value));
        }
        if let Some((lo, hi)) = band
            && !all.is_empty()
            && all.iter().all(|(e, _)| !(lo..=hi).contains(&e.value))
        {
            band_misses.add(&Estimate { what: String::new(), value: 0.0, inputs: Vec::new() });
        }
    }
    let mut notes = Vec::new();
    for (what, t) in &sag {
        let hint = if t.hi > SAG.1 {
            "is the stiffness in N/m (not kN/m)?"
        } else {
            "are the masses in kg and the stiffness in N/m?"
        };
        notes.push(format!(
            "{what} = {} at {}{} (plausible: 1-50 cm): {hint}",
            length(t.lo, t.hi),
            inputs_text(study, &t.inputs),
            share(t.n, total)
        ));
    }
    for (what, t) in &modes {
        let range = if what.starts_with("wheel") { WHEEL } else { BODY };
        notes.push(format!(
            "{what} = {} Hz (undamped estimate) at {}{} (plausible: {}-{} Hz): check the masses and stiffnesses and their units",
            span(t.lo, t.hi, 1.0),
            inputs_text(study, &t.inputs),
            share(t.n, total),
            range.0,
            range.1
        ));
    }
    if let Some((lo, hi)) = band
        && band_misses.n > 0
    {
        notes.push(format!(
            "[road] band = [{}, {}] Hz holds no mode of the car{} (undamped estimates: {} Hz): the rms_* columns integrate only a response's tail; is the band in Hz?",
            num(lo),
            num(hi),
            share(band_misses.n, total),
            span(mode_range.0, mode_range.1, 1.0)
        ));
    }
    notes
}

/// ` (N of M points)`, or nothing for a single point.
fn share(n: u64, total: u64) -> String {
    if total <= 1 { String::new() } else { format!(" ({n} of {total} points)") }
}

fn inputs_text(study: &Study, inputs: &[(&'static str, f64, f64)]) -> String {
    inputs
        .iter()
        .map(|&(k, lo, hi)| {
            let unit = study.model.input_index(k).map(|i| study.model.inputs()[i].unit).unwrap_or("");
            let unit = if unit == "1" || unit.is_empty() { String::new() } else { format!(" {unit}") };
            format!("{k} = {}{unit}", span(lo, hi, 1.0))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The notes on a preview's evaluated columns: `edges` holds, per `f_peak_*` column, the
/// `ok` rows whose peak is on the low and on the high edge of the peak band and the `ok`
/// rows in all; `ranges` the least and largest finite value of each heatmap's column.
pub fn output_notes(study: &Study, edges: &[(&str, u64, u64, u64)], ranges: &[(&str, f64, f64)]) -> Vec<String> {
    let (lo, hi) = study.output.peak_band;
    let mut notes = Vec::new();
    for &(name, at_lo, at_hi, ok) in edges {
        if at_lo + at_hi == 0 {
            continue;
        }
        let edge = match (at_lo > 0, at_hi > 0) {
            (true, false) => format!("its lower edge {} Hz", num(lo)),
            (false, true) => format!("its upper edge {} Hz", num(hi)),
            _ => "its edges".to_string(),
        };
        notes.push(format!(
            "{name} is on {edge} of [output] peak_band = [{}, {}] Hz in {} of {ok} ok rows of the preview: the response rises beyond the band and the column holds the band's edge, not a peak; widen peak_band to hold the mode",
            num(lo),
            num(hi),
            at_lo + at_hi
        ));
    }
    for heatmap in &study.output.heatmaps {
        let Some(&(_, min, max)) = ranges.iter().find(|r| r.0 == heatmap.column) else { continue };
        if heatmap.levels.is_empty()
            || min > max
            || min.is_nan()
            || heatmap.levels.iter().any(|&l| (min..=max).contains(&l))
        {
            continue;
        }
        let levels: Vec<String> = heatmap.levels.iter().map(|&l| num(l)).collect();
        notes.push(format!(
            "the heatmap of {}: every contour level ({}) is outside the preview's values {}, so no contour will be drawn; give levels inside the data",
            heatmap.column,
            levels.join(", "),
            span(min, max, 1.0)
        ));
    }
    notes
}

/// The car of a resolved point, as far as the estimates need it.
enum Car {
    /// m_s, m_n, k, p.
    Quarter { m_s: f64, m_n: f64, k: f64, p: f64 },
    /// The two-axle cars: the body, the axles (stiffness, tyre, unsprung mass per wheel) and
    /// the wheels per axle (1 for the half car, 2 for the full car; 0: rigid tyres).
    Axles { m_s: f64, j_y: f64, a: [f64; 2], k: [f64; 2], p: [f64; 2], m_n: [f64; 2], wheels: f64, roll: Option<Roll> },
}

/// The full car's roll: J_x, the tracks and the anti-roll bars.
struct Roll {
    j_x: f64,
    t: [f64; 2],
    k_arb: [f64; 2],
}

impl Car {
    fn of(study: &Study, v: &Values) -> Option<Car> {
        let get = |k: &str| study.model.input_index(k).map(|i| v[i]).filter(|x| x.is_finite());
        let m_s = get("m_s")?;
        if get("m_n").is_some() {
            if study.model.spec().labels.as_ref().is_some_and(|l| !(l.plain)(&study.labels)) {
                return None;
            }
            return Some(Car::Quarter { m_s, m_n: get("m_n")?, k: get("k")?, p: get("p")? });
        }
        let a = [get("a1")?, get("a2")?];
        let k = [get("k1")?, get("k2")?];
        let tyres = get("p1").is_some();
        let (p, m_n) = if tyres {
            ([get("p1")?, get("p2")?], [get("m_n1")?, get("m_n2")?])
        } else {
            ([f64::INFINITY; 2], [0.0; 2])
        };
        let roll = match get("t1") {
            Some(t1) => Some(Roll {
                j_x: get("J_x")?,
                t: [t1, get("t2")?],
                k_arb: [get("k_arb1").unwrap_or(0.0), get("k_arb2").unwrap_or(0.0)],
            }),
            None => None,
        };
        let wheels = if roll.is_some() { 2.0 } else { 1.0 };
        Some(Car::Axles { m_s, j_y: get("J_y")?, a, k, p, m_n, wheels, roll })
    }

    fn sags(&self) -> Vec<Estimate> {
        match *self {
            Car::Quarter { m_s, k, .. } => {
                vec![Estimate {
                    what: "static sag m_s·g/k".into(),
                    value: m_s * G / k,
                    inputs: vec![("k", k), ("m_s", m_s)],
                }]
            }
            Car::Axles { m_s, a, k, wheels, .. } => {
                let l = a[0] + a[1];
                let per = if wheels > 1.0 { "each wheel's share of m_s" } else { "the axle's share of m_s" };
                let names = [("front", "k1"), ("rear", "k2")];
                (0..2)
                    .map(|i| Estimate {
                        what: format!("{} static sag ({per})·g/{}", names[i].0, names[i].1),
                        value: m_s * a[1 - i] / l / wheels * G / k[i],
                        inputs: vec![(names[i].1, k[i]), ("m_s", m_s)],
                    })
                    .collect()
            }
        }
    }

    /// The undamped modes \[Hz\], each with its plausible range.
    fn modes(&self) -> Vec<(Estimate, (f64, f64))> {
        let hz = |omega2: f64| omega2.max(0.0).sqrt() / std::f64::consts::TAU;
        match *self {
            Car::Quarter { m_s, m_n, k, p } => {
                // 10.37: m_s m_n λ² − (k m_n + (k + p) m_s) λ + k p = 0, λ = ω²
                let (b, c) = (k / m_s + (k + p) / m_n, k * p / (m_s * m_n));
                let root = (b * b - 4.0 * c).max(0.0).sqrt();
                let inputs = vec![("k", k), ("m_s", m_s), ("m_n", m_n), ("p", p)];
                vec![
                    (
                        Estimate { what: "body mode f_u1".into(), value: hz((b - root) / 2.0), inputs: inputs.clone() },
                        BODY,
                    ),
                    (Estimate { what: "wheel mode f_u2".into(), value: hz((b + root) / 2.0), inputs }, WHEEL),
                ]
            }
            Car::Axles { m_s, j_y, a, k, p, m_n, wheels, ref roll } => {
                let series = |k: f64, p: f64| if p.is_finite() { k * p / (k + p) } else { k };
                let ke = [wheels * series(k[0], p[0]), wheels * series(k[1], p[1])];
                let (k11, k12, k22) =
                    (ke[0] + ke[1], ke[0] * a[0] - ke[1] * a[1], ke[0] * a[0] * a[0] + ke[1] * a[1] * a[1]);
                let (b, c) = (k11 / m_s + k22 / j_y, (k11 * k22 - k12 * k12) / (m_s * j_y));
                let root = (b * b - 4.0 * c).max(0.0).sqrt();
                let body = vec![("k1", k[0]), ("k2", k[1]), ("m_s", m_s), ("J_y", j_y)];
                let mut modes = vec![
                    (
                        Estimate {
                            what: "body mode 1 (bounce and pitch)".into(),
                            value: hz((b - root) / 2.0),
                            inputs: body.clone(),
                        },
                        BODY,
                    ),
                    (
                        Estimate {
                            what: "body mode 2 (bounce and pitch)".into(),
                            value: hz((b + root) / 2.0),
                            inputs: body,
                        },
                        BODY,
                    ),
                ];
                if let Some(r) = roll {
                    let axle = |i: usize| {
                        let suspension = k[i] * r.t[i] * r.t[i] / 2.0 + r.k_arb[i] * r.t[i] * r.t[i];
                        series(suspension, p[i] * r.t[i] * r.t[i] / 2.0)
                    };
                    let inputs = vec![("k1", k[0]), ("k2", k[1]), ("J_x", r.j_x)];
                    modes.push((
                        Estimate { what: "body mode (roll)".into(), value: hz((axle(0) + axle(1)) / r.j_x), inputs },
                        BODY,
                    ));
                }
                if p[0].is_finite() {
                    for (i, name) in ["front", "rear"].iter().enumerate() {
                        let inputs =
                            vec![(["k1", "k2"][i], k[i]), (["p1", "p2"][i], p[i]), (["m_n1", "m_n2"][i], m_n[i])];
                        let value = hz((k[i] + p[i]) / m_n[i]);
                        modes.push((Estimate { what: format!("wheel mode ({name} hop)"), value, inputs }, WHEEL));
                    }
                }
                modes
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_three_digits() {
        assert_eq!(num(392.4), "392");
        assert_eq!(num(0.039_24), "0.0392");
        assert_eq!(num(25.0), "25");
        assert_eq!(num(1.0), "1");
        assert_eq!(length(0.05, 0.2), "5-20 cm");
        assert_eq!(length(157.0, 157.0), "157 m");
    }
}
