//! `[time]`, `[dampers]` and the time domain's `[road] profile` and `events`: the
//! settings, the damper curves and the road, each refused at its line; and, for a study
//! without `[time]`, the refusal of everything that needs it.

use super::*;
use crate::models::time::config::{DEFAULT_HISTORY_DT, DEFAULT_RTOL};
use crate::models::time::{Curve, ProfileSource, TimeConfig};
use crate::road::profile::{Event, EventKind, Profile, Side, Synth};
use std::sync::Arc;

/// The hint of every `[time]` refusal of a frequency-domain study.
const NEEDS_TIME: &str = "add a [time] table (duration, settle, rtol) to integrate the car in time: nonlinear elements, profiles and events exist only there";
/// What an event looks like.
const EVENT_HINT: &str = "{ bump = { height = 0.08, length = 0.6, at = 40.0 } }, { pothole = { depth = 0.05, length = 0.4, at = 120.0, track = \"left\" } } or { step = { height = 0.05, length = 0.5, at = 10.0 } }";

/// Most points of a `[dampers]` curve: four wheels × (points + the stops and the tyre)
/// switching functions fit the integrator's [`crate::numeric::ode::MAX_SWITCHES`].
const MAX_CURVE_POINTS: usize = 12;

/// A number of a TOML value (integers too).
fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or(v.as_integer().map(|x| x as f64))
}

impl Validator<'_> {
    /// Refuses the time domain's keys in a study without `[time]`, each at its line.
    pub(super) fn refuse_time_keys(&self, raw: &RawStudy) {
        let road = raw.road.as_ref().map(|r| r.get_ref());
        let history = raw.output.as_ref().and_then(|o| o.get_ref().history.as_ref()).map(|h| h.span());
        let keys = [
            (raw.dampers.as_ref().map(|d| d.span()), "dampers", "[dampers] curves are used only in the time domain"),
            (
                road.and_then(|r| r.profile.as_ref()).map(|p| p.span()),
                "road.profile",
                "a road profile is driven only in the time domain",
            ),
            (
                road.and_then(|r| r.events.as_ref()).map(|e| e.span()),
                "road.events",
                "bumps, potholes and steps are driven only in the time domain",
            ),
            (history, "output.history", "histories are written only in the time domain"),
        ];
        for (span, key, problem) in keys {
            if let Some(span) = span {
                self.keep(self.err(span, key, problem, NEEDS_TIME));
            }
        }
    }

    /// The error for a nonlinear input in a frequency-domain study, when `name` is one.
    pub(super) fn nonlinear_key(&self, model: ModelKind, key: &Spanned<String>, table: &str) -> Result<(), StudyError> {
        let name = key.get_ref().as_str();
        let time = model.in_time().filter(|_| !model.is_time());
        if let Some(time) = time
            && time.input_index(name).is_some()
            && model.input_index(name).is_none()
        {
            // the car it belongs to is not missing a linear element
            self.incomplete.set(true);
            return self.err(
                key.span(),
                &format!("{table}.{name}"),
                format!("`{name}` is a nonlinear element: the frequency domain has linear cars only"),
                NEEDS_TIME,
            );
        }
        Ok(())
    }

    /// `[dampers]`: the curves, by name, each checked at its line; and their names, which
    /// the `damper` inputs name (those refused too, so that a damper naming one is not
    /// reported again).
    pub(super) fn dampers(&self, raw: &RawStudy) -> (Vec<Curve>, inputs::Names) {
        let mut curves = Vec::new();
        let mut names = inputs::Names::default();
        for (name, curve) in raw.dampers.as_ref().map(|t| t.get_ref().iter()).into_iter().flatten() {
            match self.kept(self.curve(name, curve)) {
                Some(curve) => {
                    names.read.push(curve.name.clone());
                    curves.push(curve);
                }
                None => names.refused.push(name.get_ref().clone()),
            }
        }
        (curves, names)
    }

    /// One curve of `[dampers]`.
    fn curve(&self, name: &Spanned<String>, curve: &Spanned<raw::RawCurve>) -> Result<Curve, StudyError> {
        let key = format!("dampers.{}", echo::short(name.get_ref()));
        let c = curve.get_ref();
        let (v, f) = (c.v.get_ref().clone(), c.f.get_ref().clone());
        let hint = "{ v = [-1.0, -0.1, 0.0, 0.1, 1.0], f = [-4000.0, -1500.0, 0.0, 800.0, 2000.0] }: compression velocity v [m/s] increasing, force f [N] increasing with f >= 0 for v >= 0";
        if v.len() > MAX_CURVE_POINTS {
            return self.err(
                curve.span(),
                &key,
                format!("{} points: at most {MAX_CURVE_POINTS}", v.len()),
                "each point is a kink the integration lands on (four wheels of curves must fit its 64 switching functions): resample the curve",
            );
        }
        if v.len() < 2 || v.len() != f.len() {
            return self.err(curve.span(), &key, format!("{} velocities and {} forces", v.len(), f.len()), hint);
        }
        if let Some(x) = v.iter().chain(&f).find(|x| !x.is_finite()) {
            return self.err(curve.span(), &key, format!("{x} is not a finite number"), hint);
        }
        if let Some(w) = v.windows(2).find(|w| w[1] <= w[0]) {
            return self.err(c.v.span(), &key, format!("v is not increasing: {} then {}", w[0], w[1]), hint);
        }
        if let Some(w) = f.windows(2).find(|w| w[1] < w[0]) {
            return self.err(
                c.f.span(),
                &key,
                format!("the force falls from {} to {} N as v grows: a damper absorbs energy", w[0], w[1]),
                hint,
            );
        }
        let curve_value = Curve { name: name.get_ref().clone(), v: v.clone(), f: f.clone() };
        let scale = f.iter().fold(0f64, |m, x| m.max(x.abs())).max(1.0);
        let wrong = v.iter().zip(&f).find(|(v, f)| **v * **f < 0.0);
        if wrong.is_some() || curve_value.force(0.0).abs() > 1e-9 * scale {
            let (v0, f0) = wrong.map_or((0.0, curve_value.force(0.0)), |(v, f)| (*v, *f));
            return self.err(
                c.f.span(),
                &key,
                format!("the force has the wrong sign: F({v0}) = {f0} N (compression v > 0 needs F >= 0, rebound F <= 0, F(0) = 0)"),
                hint,
            );
        }
        Ok(curve_value)
    }

    /// `[road] events`.
    fn events(&self, road: &RawRoad) -> Result<Vec<(Event, std::ops::Range<usize>)>, StudyError> {
        let Some(list) = &road.events else { return Ok(Vec::new()) };
        let mut events = Vec::new();
        for item in list.get_ref() {
            let span = item.span();
            let bad = |problem: String| self.err(span.clone(), "road.events", problem, EVENT_HINT);
            let Some((kind, spec)) = item.get_ref().as_table().filter(|t| t.len() == 1).and_then(|t| t.iter().next())
            else {
                return bad("an event is a table with one key, bump, pothole or step".into());
            };
            let kind = match kind.as_str() {
                "bump" => EventKind::Bump,
                "pothole" => EventKind::Pothole,
                "step" => EventKind::Step,
                other => return bad(format!("unknown event `{}`", echo::short(other))),
            };
            let Some(t) = spec.as_table() else { return bad("an event's keys are a table".into()) };
            let size = if kind == EventKind::Pothole { "depth" } else { "height" };
            let allowed: [&str; 4] = crate::study::keys::names(if kind == EventKind::Pothole {
                crate::study::keys::POTHOLE
            } else {
                crate::study::keys::BUMP
            });
            if let Some(k) = t.keys().find(|k| !allowed.contains(&k.as_str())) {
                return bad(format!("unknown key `{}` of the event (it takes {})", echo::short(k), allowed.join(", ")));
            }
            let get = |k: &str| t.get(k).and_then(number);
            let (Some(height), Some(length), Some(at)) = (get(size), get("length"), get("at")) else {
                return bad(format!("the event needs `{size}`, `length` and `at` as numbers [m]"));
            };
            if !(length > 0.0 && length.is_finite() && at.is_finite() && height.is_finite()) {
                return bad(format!("length = {length} m must be > 0, at = {at} m and {size} = {height} m finite"));
            }
            if kind != EventKind::Step && height <= 0.0 {
                return bad(format!("{size} = {height} m must be > 0 (a pothole is a depth, a bump a height)"));
            }
            let side = match t.get("track").map(|v| v.as_str()) {
                None | Some(Some("both")) => Side::Both,
                Some(Some("left")) => Side::Left,
                Some(Some("right")) => Side::Right,
                _ => return bad("`track` is \"left\", \"right\" or \"both\" (default)".into()),
            };
            events.push((Event { kind, height, length, at, side }, span.clone()));
        }
        Ok(events)
    }

    /// `[time]` with `[road] profile` and `events`, `[dampers]` and `[output] history`.
    pub(super) fn time(
        &self,
        model: ModelKind,
        raw: &RawStudy,
        inputs: &[Option<Source>],
        axes: &[Axis],
        curves: Vec<Curve>,
    ) -> Result<TimeConfig, StudyError> {
        let time = raw.time.as_ref().expect("a [time] study");
        let t = time.get_ref();
        let Some(road) = &raw.road else {
            if self.refused("road") {
                return Err(already_reported());
            }
            return self.err(
                time.span(),
                "road",
                "a [time] study drives the car at a speed over a road",
                "add a [road] table with the speed `u` (and a `profile`, `events`, or a PSD with profile = { synth = {} })",
            );
        };
        let r = road.get_ref();
        let (duration, settle, rtol, lift_off) = self.time_settings(t);
        if t.duration.is_some() && duration.is_none() {
            return Err(already_reported()); // the road's checks need the duration refused
        }
        let spanned = self.events(r)?;
        let events: Vec<Event> = spanned.iter().map(|(e, _)| *e).collect();
        let two_tracks = model.input_index("coherence").is_some();
        let u_range = self.u_range(model, inputs, axes);
        let span_of = |v: &Option<Spanned<toml::Value>>| v.as_ref().map_or(road.span(), |p| p.span());
        let ctx = RoadContext { model, road, time, inputs, events: &events, two_tracks, u_range, settle, duration };
        let (profile, duration) = match r.profile.as_ref().map(|p| p.get_ref()) {
            None | Some(toml::Value::String(_)) => self.given_road(&ctx)?,
            Some(toml::Value::Table(table)) => self.synthesised_road(&ctx, table)?,
            Some(_) => {
                return self.err(span_of(&r.profile), "road.profile", "a profile is a file name or { synth = { seed, length } }", "profile = \"roads/measured.csv\" (relative to the study file) or profile = { synth = { seed = 1, length = 1000.0 } }");
            }
        };
        if duration <= settle {
            let span = t.duration.as_ref().map_or(time.span(), |d| d.span());
            return self.err(
                span,
                "time.duration",
                format!("duration = {duration} s is not after settle = {settle} s: no time is left for the statistics"),
                "make `duration` larger than `settle`",
            );
        }
        let x0 = match &profile {
            ProfileSource::Given { profile, .. } => profile.x0(),
            ProfileSource::Synth { .. } => 0.0,
        };
        let reach = x0 + u_range.1 * duration;
        if let Some((e, span)) = spanned.iter().find(|(e, _)| e.at >= reach || e.at + e.length < x0 - 10.0) {
            return self.err(
                span.clone(),
                "road.events",
                format!("the event at {} m is outside the road the car drives ({x0} to {reach} m)", e.at),
                "move `at` inside the stretch driven in `duration` at the speed `u`",
            );
        }
        let band = self.time_band(road, &profile)?;
        let history = self.history(raw)?;
        Ok(TimeConfig {
            duration,
            settle,
            rtol,
            lift_off,
            profile,
            band,
            curves,
            history: history.0,
            history_dt: history.1,
        })
    }

    /// The band of a time-domain road: its synthesised profile's lines (a file's profile
    /// takes the default for a full band).
    fn time_band(&self, road: &Spanned<RawRoad>, profile: &ProfileSource) -> Result<(f64, f64), StudyError> {
        match road.get_ref().band.as_ref().map(|b| self.band(b)).transpose()? {
            None => Ok(DEFAULT_BAND),
            Some(Band::Hz(lo, hi)) => Ok((lo, hi)),
            Some(Band::Full) if matches!(profile, ProfileSource::Given { .. }) => Ok(DEFAULT_BAND),
            Some(Band::Full) => self.err(
                road.span(),
                "road.band",
                "a synthesised profile needs a finite band of lines",
                "give band = [f_lo, f_hi] in Hz (default [0.5, 80])",
            ),
        }
    }

    /// The least and largest speed of the study (its fixed value or an axis's extremes; a
    /// sampled or optimised speed counts as unknown, 1 m/s), and whether it is fixed.
    fn u_range(&self, model: ModelKind, inputs: &[Option<Source>], axes: &[Axis]) -> (f64, f64, bool) {
        match model.input_index("u").and_then(|i| inputs[i]) {
            Some(Source::Fixed(u)) => (u, u, true),
            Some(Source::Axis(a)) => {
                let v = &axes[a].values;
                let (lo, hi) = (0..v.len().min(1 << 20))
                    .map(|i| v.value(i))
                    .fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
                (lo, hi, v.len() == 1)
            }
            // sampled or optimised: not known here
            _ => (0.0, f64::INFINITY, false),
        }
    }

    /// A profile file, relative to the study file, with its digest (its text).
    fn profile_file(
        &self,
        path: &str,
        span: std::ops::Range<usize>,
        events: Vec<Event>,
        two_tracks: bool,
    ) -> Result<(Profile, String), StudyError> {
        let full = self.path.parent().unwrap_or(Path::new(".")).join(path);
        let text = std::fs::read_to_string(&full).map_err(|e| StudyError::Invalid {
            path: self.path.to_path_buf(),
            line: self.line(span.clone()),
            key: "road.profile".into(),
            problem: format!("cannot read the profile {}: {e}", echo::short(full.display())),
            hint: "give the path of a CSV file (x, z) relative to the study file".into(),
        })?;
        let profile = Profile::parse_csv(&text, events).map_err(|e| StudyError::Invalid {
            path: self.path.to_path_buf(),
            line: self.line(span.clone()),
            key: "road.profile".into(),
            problem: format!("{}:{}: {}", echo::short(full.display()), e.line, e.problem),
            hint: e.hint.clone(),
        })?;
        let sided = profile.events().iter().any(|e| e.side != Side::Both);
        if profile.tracks() == 1 && two_tracks && sided {
            return self.err(
                span,
                "road.profile",
                "an event on one track needs a profile of two tracks, and this file has one (x, z)",
                "give the columns x, z_left, z_right (the same z twice for the same road under both tracks), or track = \"both\"",
            );
        }
        if profile.tracks() == 2 && !two_tracks {
            return self.err(
                span,
                "road.profile",
                "the profile has two tracks (z_left, z_right) and this car runs on one",
                "give a profile with the columns x, z, or use model = \"full_car\"",
            );
        }
        Ok((profile, format!("{:016x}", crate::study::fnv1a(text.as_bytes()))))
    }

    /// `synth = { seed, length }`: (seed, length if given).
    fn synth(&self, table: &toml::Table, span: std::ops::Range<usize>) -> Result<(u64, Option<f64>), StudyError> {
        let hint =
            "profile = { synth = { seed = 1, length = 1000.0 } } (seed an integer >= 0, length [m] > 0, both optional)";
        let inner = table.get("synth").and_then(|s| s.as_table()).filter(|_| table.len() == 1);
        let Some(inner) = inner else {
            return self.err(span, "road.profile", "a profile table has one key, synth", hint);
        };
        if let Some(k) =
            inner.keys().find(|k| !crate::study::keys::names::<2>(crate::study::keys::SYNTH).contains(&k.as_str()))
        {
            return self.err(span, "road.profile", format!("unknown key `{}` of synth", echo::short(k)), hint);
        }
        let seed = match inner.get("seed") {
            None => 1,
            Some(v) => match v.as_integer().filter(|s| *s >= 0) {
                Some(s) => s as u64,
                None => return self.err(span, "road.profile", "the seed is an integer >= 0", hint),
            },
        };
        let length = match inner.get("length") {
            None => None,
            Some(v) => match number(v).filter(|l| *l > 0.0 && l.is_finite()) {
                Some(l) => Some(l),
                None => return self.err(span, "road.profile", "the length is a number of metres > 0", hint),
            },
        };
        Ok((seed, length))
    }

    /// `[output] history = { points = [...], dt = 0.001 }`.
    fn history(&self, raw: &RawStudy) -> Result<(Vec<u64>, f64), StudyError> {
        let Some(h) = raw.output.as_ref().and_then(|o| o.get_ref().history.as_ref()) else {
            return Ok((Vec::new(), DEFAULT_HISTORY_DT));
        };
        let hint = "history = { points = [0, 12], dt = 0.001 } (the points' indices; dt [s], default 0.001)";
        let Some(t) = h.get_ref().as_table() else {
            return self.err(h.span(), "output.history", "expected a table", hint);
        };
        if let Some(k) =
            t.keys().find(|k| !crate::study::keys::names::<2>(crate::study::keys::HISTORY).contains(&k.as_str()))
        {
            return self.err(h.span(), "output.history", format!("unknown key `{}`", echo::short(k)), hint);
        }
        let points: Option<Vec<u64>> = t
            .get("points")
            .and_then(|p| p.as_array())
            .map(|a| a.iter().map(|v| v.as_integer().filter(|i| *i >= 0).map(|i| i as u64)).collect())
            .unwrap_or(None);
        let Some(mut points) = points.filter(|p| !p.is_empty()) else {
            return self.err(h.span(), "output.history", "`points` is a list of point indices (integers >= 0)", hint);
        };
        points.sort_unstable();
        points.dedup();
        let dt = match t.get("dt") {
            None => DEFAULT_HISTORY_DT,
            Some(v) => match number(v).filter(|d| *d >= 1e-5 && *d <= 1.0) {
                Some(d) => d,
                None => return self.err(h.span(), "output.history", "dt is a time step from 1e-5 to 1 s", hint),
            },
        };
        Ok((points, dt))
    }
}

/// The events as they determine the rows.
fn events_digest(events: &[Event]) -> Vec<String> {
    events.iter().map(|e| format!("{:?} {} {} {} {:?}", e.kind, e.height, e.length, e.at, e.side)).collect()
}

impl Validator<'_> {
    /// The points of `[output] history` exist.
    pub(super) fn check_history(&self, study: &Study, span: std::ops::Range<usize>) -> Result<(), StudyError> {
        let Some(time) = &study.time else { return Ok(()) };
        if let Some(&p) = time.history.iter().find(|&&p| p >= study.points()) {
            return self.err(
                span,
                "output.history",
                format!(
                    "point {p} does not exist: the study has {} point{}",
                    study.points(),
                    if study.points() == 1 { "" } else { "s" }
                ),
                format!("indices from 0 to {}", study.points().saturating_sub(1)),
            );
        }
        Ok(())
    }
}

/// What the road's two kinds need from `[time]` and `[road]`.
struct RoadContext<'a> {
    model: ModelKind,
    road: &'a Spanned<RawRoad>,
    time: &'a Spanned<raw::RawTime>,
    inputs: &'a [Option<Source>],
    events: &'a [Event],
    two_tracks: bool,
    u_range: (f64, f64, bool),
    settle: f64,
    duration: Option<f64>,
}

impl Validator<'_> {
    /// A flat road or a profile file, with the events; the duration (given, or the file's
    /// length over the largest speed).
    fn given_road(&self, ctx: &RoadContext) -> Result<(ProfileSource, f64), StudyError> {
        let RoadContext { model, road, time, inputs, events, two_tracks, u_range, duration, .. } = *ctx;
        let r = road.get_ref();
        let span_of = |v: &Option<Spanned<toml::Value>>| v.as_ref().map_or(road.span(), |p| p.span());
        let events = events.to_vec();
        let file = r.profile.as_ref().and_then(|p| p.get_ref().as_str().map(str::to_string));
        // a PSD that drives nothing would leave a flat road where a random one was meant
        let psd = ["class", "B", "w"].into_iter().find(|k| model.input_index(k).is_some_and(|i| inputs[i].is_some()));
        if let Some(key) = psd {
            let what = if file.is_some() { "the road is the profile file" } else { "the road is flat" };
            return self.err(
                r.profile.as_ref().map_or(road.span(), |p| p.span()),
                &format!("road.{key}"),
                format!("`{key}` sets a PSD that only a synthesised profile uses, and {what}"),
                "add profile = { synth = { seed = 1 } } to drive on a road synthesised from the PSD, or remove the PSD",
            );
        }
        if file.is_none() && events.is_empty() {
            return self.err(
                road.span(),
                "road.events",
                "the road is flat and has no events: nothing moves the car",
                "give a `profile` (a CSV file or { synth = { seed = 1 } } with a class), or `events` such as [{ bump = { height = 0.08, length = 0.6, at = 10.0 } }]",
            );
        }
        let (profile, digest) = match &file {
            Some(path) => self.profile_file(path, span_of(&r.profile), events.clone(), two_tracks)?,
            None => (Profile::flat(if two_tracks { 2 } else { 1 }, events.clone()), String::new()),
        };
        let duration = match (duration, profile.x_end()) {
            (Some(d), _) => d,
            (None, Some(_)) if !u_range.1.is_finite() => {
                return self.err(
                    time.span(),
                    "time.duration",
                    "a sampled or optimised speed gives the profile no single duration",
                    "give `duration` [s] in [time]",
                );
            }
            (None, Some(end)) => (end - profile.x0()) / u_range.1,
            (None, None) => {
                return self.err(
                    time.span(),
                    "time.duration",
                    "a flat road has no length to take the duration from",
                    "give `duration` [s] in [time], or a `profile` in [road]",
                );
            }
        };
        if let Some(end) = profile.x_end()
            && u_range.1.is_finite()
            && profile.x0() + u_range.1 * duration > end * (1.0 + 1e-12)
        {
            self.notes.borrow_mut().push(format!(
                "road.profile: at u = {} m/s the front wheels pass the profile's end x = {end} m before {duration} s; the road beyond it is flat at its last height",
                u_range.1
            ));
        }
        let digest = format!("{digest}|{:?}", events_digest(&events));
        Ok((ProfileSource::Given { profile: Arc::new(profile), digest }, duration))
    }

    /// A profile synthesised from each point's PSD (`synth = { seed, length }`), with the
    /// events; the duration and the period, one from the other when only one is given.
    fn synthesised_road(&self, ctx: &RoadContext, table: &toml::Table) -> Result<(ProfileSource, f64), StudyError> {
        let RoadContext { model, road, time, inputs, events, two_tracks, u_range, settle, duration, .. } = *ctx;
        let r = road.get_ref();
        let span_of = |v: &Option<Spanned<toml::Value>>| v.as_ref().map_or(road.span(), |p| p.span());
        let events = events.to_vec();
        let span = span_of(&r.profile);
        let synth = self.synth(table, span.clone())?;
        let psd = ["class", "B"].iter().any(|k| model.input_index(k).is_some_and(|i| inputs[i].is_some()));
        if !psd {
            return self.err(
                span,
                "road.profile",
                "a synthesised profile needs the road's PSD",
                "give `class` (ISO 8608) or `B` (and `w`) in [road] or as an axis",
            );
        }
        if two_tracks && model.input_index("coherence").is_some_and(|i| inputs[i].is_none()) {
            return self.err(
                span,
                "road.profile",
                "the full car's two synthesised tracks need their coherence",
                "give `coherence` in [road]: \"identical\", \"independent\" or \"isotropic\"",
            );
        }
        let tracks = if two_tracks { 2.0 } else { 1.0 };
        // one period of the road over [settle, duration] when only one of the two is given
        let (duration, length) = match (duration, synth.1) {
            (Some(d), Some(l)) => (d, l),
            (Some(d), None) if u_range.2 => (d, (u_range.0 * (d - settle) / tracks).max(0.0)),
            (Some(_), None) => {
                return self.err(
                    span,
                    "road.profile",
                    "with the speed `u` varying, a synthesised profile needs its `length` [m] (one period over [settle, duration] exists at one speed only)",
                    "give synth = { seed = 1, length = 1000.0 }",
                );
            }
            (None, Some(l)) if u_range.2 => (settle + tracks * l / u_range.0, l),
            (None, Some(_)) => {
                return self.err(
                    time.span(),
                    "time.duration",
                    "with the speed `u` varying, the duration cannot be one period of the road",
                    "give `duration` [s] in [time]",
                );
            }
            (None, None) => {
                return self.err(
                    time.span(),
                    "time.duration",
                    "a synthesised road needs its duration or its length",
                    "give `duration` [s] in [time] (the road is then one period over [settle, duration]), or `length` [m] in synth",
                );
            }
        };
        let synth = Synth { seed: synth.0, length };
        let digest = format!("{:?}", events_digest(&events));
        Ok((
            ProfileSource::Synth {
                synth,
                events: Arc::new(Profile::flat(if two_tracks { 2 } else { 1 }, events.clone())),
                digest,
            },
            duration,
        ))
    }
}

impl Validator<'_> {
    /// `[time]`'s own keys: (duration if given, settle, rtol, tyre_lift_off), each refused
    /// at its line (and then its default).
    fn time_settings(&self, t: &raw::RawTime) -> (Option<f64>, f64, f64, bool) {
        let seconds = |v: &Option<Spanned<toml::Value>>, key: &str| -> Option<f64> {
            let v = v.as_ref()?;
            match number(v.get_ref()).filter(|x| x.is_finite() && *x >= 0.0) {
                Some(x) => Some(x),
                None => self.kept(self.err(v.span(), key, "expected a time in seconds >= 0", "a number such as 10.0")),
            }
        };
        let duration = seconds(&t.duration, "time.duration");
        let settle = seconds(&t.settle, "time.settle").unwrap_or(0.0);
        let rtol = match &t.rtol {
            None => DEFAULT_RTOL,
            // a synthesised road is its line sum to about 1e-9: no tighter
            Some(x) if (1e-8..=1e-2).contains(x.get_ref()) => *x.get_ref(),
            Some(x) => {
                self.keep(self.err(
                    x.span(),
                    "time.rtol",
                    format!("a relative tolerance of {}", x.get_ref()),
                    format!("a number from 1e-8 to 1e-2 (default {DEFAULT_RTOL:e}): the accuracy of every RMS and VDV"),
                ));
                DEFAULT_RTOL
            }
        };
        let lift_off = t.tyre_lift_off.as_ref().is_none_or(|l| *l.get_ref());
        (duration, settle, rtol, lift_off)
    }
}
