//! The road under the wheels in the time domain (CONVENTIONS.md, "Time-domain simulation"): the height z(x) \[m\] of
//! each wheel track at road coordinate x \[m\], from a CSV profile file (linear between its samples, constant beyond
//! its ends), from a synthesis of the point's PSD S_g(s) = B s^−w as a sum of cosines on the lines s_j = j/L of the
//! band with phases drawn from the seed (a second track sharing the coherence γ of each line with the first), or
//! flat, with bumps, potholes and steps on top. A synthesised track is periodic, so its value and first two
//! derivatives are computed exactly on a uniform grid by an inverse FFT of its lines and evaluated between the grid
//! points by quintic Hermite interpolation: C2, so the integrator meets no kink, and within ~1e-9 of the amplitude
//! even at the highest line because the grid has at least 32 points per wavelength there, in O(1) per height where
//! the direct sum would cost thousands of cosines.

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::{PI, TAU};
use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// The shape of an [`Event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// `bump { height, length, at }`: height·(1 − cos(2π(x − at)/length))/2 over at ≤ x ≤ at + length.
    Bump,
    /// `pothole { depth, length, at }`: the bump's shape, subtracted (depth > 0).
    Pothole,
    /// `step { height, length, at }`: height·(1 − cos(π(x − at)/length))/2 over the length, `height` beyond.
    Step,
}

/// The wheel tracks an [`Event`] lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Track 0 only.
    Left,
    /// Track 1 only.
    Right,
    /// Every track.
    Both,
}

/// An obstacle on top of the profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Its shape.
    pub kind: EventKind,
    /// Height of a bump or step, depth of a pothole (> 0) \[m\].
    pub height: f64,
    /// Length along the road \[m\].
    pub length: f64,
    /// Road coordinate of its start \[m\].
    pub at: f64,
    /// The tracks it is on.
    pub side: Side,
}

impl Event {
    /// Its contribution to the height at road coordinate x \[m\].
    pub fn offset(&self, x: f64) -> f64 {
        let xi = x - self.at;
        match self.kind {
            EventKind::Step if xi > self.length => self.height,
            // a zero length would divide 0 by 0 at x = at; such a step is already `height` just after it
            _ if xi < 0.0 || xi > self.length || self.length <= 0.0 => 0.0,
            EventKind::Step => 0.5 * self.height * (1.0 - (PI * xi / self.length).cos()),
            EventKind::Bump => 0.5 * self.height * (1.0 - (TAU * xi / self.length).cos()),
            EventKind::Pothole => -0.5 * self.height * (1.0 - (TAU * xi / self.length).cos()),
        }
    }

    /// Whether it lies on track `track` of a road of `tracks` tracks (every event does on a one-track road).
    pub fn applies_to(&self, track: usize, tracks: usize) -> bool {
        tracks == 1
            || match self.side {
                Side::Left => track == 0,
                Side::Right => track == 1,
                Side::Both => true,
            }
    }
}

/// The synthesis of `synth = { seed, length }`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Synth {
    /// Seed of the phases.
    pub seed: u64,
    /// L \[m\]: the lines are s_j = j/L, and the profile repeats every L metres (2L with two tracks).
    pub length: f64,
}

/// One line of a synthesised track: amp·cos(2π s x + phase).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Spatial frequency [cycles/m].
    pub s: f64,
    /// Amplitude \[m\].
    pub amp: f64,
    /// Phase \[rad\], in [0, 2π).
    pub phase: f64,
}

/// The lines of a synthesised road: the left track is Σ left; the right track is Σ `gamma[i]·left[i]` + Σ own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lines {
    /// Track 0's lines s_j = j/L, amplitude √(2 S_g(s_j)/L), phase φ_j.
    pub left: Vec<Line>,
    /// γ(s_j) of each left line (two tracks; empty for one).
    pub gamma: Vec<f64>,
    /// Track 1's own lines s_k = (k + ½)/L, amplitude √(1 − γ(s_k)²)·√(2 S_g(s_k)/L), phase ψ_k (empty for one track).
    pub own: Vec<Line>,
}

/// A band edge within this relative distance of a line takes it in: L f/u is an integer only up to rounding.
const EDGE: f64 = 1e-9;
/// Grid points per wavelength of the highest line, at least: the quintic Hermite error (2π/32)^6/46080 ≈ 1.2e-9.
const POINTS_PER_WAVE: usize = 32;

/// One track's heights.
#[derive(Clone)]
enum Track {
    /// A profile file: samples, linear between, constant beyond the ends; its knots are breakpoints.
    Samples {
        x: Vec<f64>,
        z: Vec<f64>,
    },
    /// A synthesised track of period `period`, tabulated on N = z.len() points dx = period/N apart with its exact
    /// value and first and second derivatives, evaluated by quintic Hermite interpolation (C2).
    Periodic {
        period: f64,
        dx: f64,
        z: Vec<f64>,
        dz: Vec<f64>,
        ddz: Vec<f64>,
    },
    Flat,
}

// megabytes of samples are no use in a message
impl fmt::Debug for Track {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Track::Samples { x, .. } => write!(f, "Samples({} over [{}, {}])", x.len(), x[0], x[x.len() - 1]),
            Track::Periodic { period, z, .. } => write!(f, "Periodic({} points over {period} m)", z.len()),
            Track::Flat => write!(f, "Flat"),
        }
    }
}

/// What a synthesis keeps for the next one: the FFT plan and buffers, and the lines.
#[derive(Clone, Default)]
struct Work {
    plan: Option<Arc<dyn Fft<f64>>>,
    buf: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    lines: Lines,
}

impl fmt::Debug for Work {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Work({} + {} lines, FFT of {})", self.lines.left.len(), self.lines.own.len(), self.buf.len())
    }
}

/// A position in a file track's samples, kept between calls of [`Profile::height_with`] at nearby x
/// (one per track): the sample found last, and its interval [lo, hi) with the line through its ends and
/// the events' offset when no event varies on it, so that a call landing there again reads the line
/// without a search.
#[derive(Clone, Copy, Debug)]
pub struct Cursor {
    i: usize,
    lo: f64,
    hi: f64,
    z0: f64,
    dz: f64,
    offset: f64,
}

impl Default for Cursor {
    fn default() -> Self {
        // an empty interval: the first call searches
        Self { i: 0, lo: f64::INFINITY, hi: f64::NEG_INFINITY, z0: 0.0, dz: 0.0, offset: 0.0 }
    }
}

/// The road: one or two tracks of heights, and the events on top.
#[derive(Clone, Debug)]
pub struct Profile {
    tracks: Vec<Track>,
    events: Vec<Event>,
    x0: f64,
    work: Option<Box<Work>>,
}

/// A profile file that cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    /// 1-based line of the CSV, 0 for the file as a whole.
    pub line: usize,
    /// What is wrong.
    pub problem: String,
    /// How to fix it.
    pub hint: String,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "line {}: ", self.line)?;
        }
        write!(f, "{}; {}", self.problem, self.hint)
    }
}

impl std::error::Error for ProfileError {}

fn error(line: usize, problem: impl Into<String>, hint: impl Into<String>) -> ProfileError {
    ProfileError { line, problem: problem.into(), hint: hint.into() }
}

/// The phase of line `j` of track `track`, uniform on [0, 2π): the splitmix64 finaliser over the three keys, so
/// that a line keeps its phase whatever the band or the other lines.
fn phase(seed: u64, j: u64, track: u64) -> f64 {
    fn mix(mut z: u64) -> u64 {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    let h = mix(mix(mix(seed ^ 0x9e37_79b9_7f4a_7c15) ^ j.wrapping_mul(0xd6e8_feb8_6659_fd93))
        ^ track.wrapping_mul(0xa076_1d64_78bd_642f));
    // 53 bits fill the mantissa; (2^53 − 1)·2π/2^53 still rounds below 2π
    (h >> 11) as f64 * (TAU / (1u64 << 53) as f64)
}

/// The segment i of `x` with x[i] ≤ v < x[i + 1], for x[0] ≤ v < x[n − 1]: `guess` or a neighbour, else a bisection.
fn segment(x: &[f64], v: f64, guess: usize) -> usize {
    let last = x.len() - 2;
    let g = guess.min(last);
    let holds = |i: usize| x[i] <= v && v < x[i + 1];
    if holds(g) {
        g
    } else if g < last && holds(g + 1) {
        g + 1
    } else if g > 0 && holds(g - 1) {
        g - 1
    } else {
        (x.partition_point(|&xi| xi <= v) - 1).min(last)
    }
}

impl Track {
    fn height(&self, v: f64, cursor: Option<&mut usize>) -> f64 {
        match self {
            Track::Samples { x, z } => {
                let n = x.len();
                if v <= x[0] {
                    return z[0];
                } else if v >= x[n - 1] {
                    return z[n - 1];
                }
                let i = match cursor {
                    Some(c) => {
                        *c = segment(x, v, *c);
                        *c
                    }
                    // exact for evenly spaced samples
                    None => segment(x, v, ((v - x[0]) / (x[n - 1] - x[0]) * (n - 1) as f64) as usize),
                };
                z[i] + (z[i + 1] - z[i]) * (v - x[i]) / (x[i + 1] - x[i])
            }
            Track::Periodic { period, dx, z, dz, ddz } => {
                let n = z.len();
                // reducing first keeps the cell's fraction to N·ε however far along the road
                let u = v.rem_euclid(*period) / dx;
                let i = (u as usize).min(n - 1);
                let t = u - i as f64;
                let j = if i + 1 == n { 0 } else { i + 1 };
                let (p0, d) = (z[i], z[j] - z[i]);
                let (m0, m1) = (dz[i] * dx, dz[j] * dx);
                let (c0, c1) = (ddz[i] * dx * dx, ddz[j] * dx * dx);
                let a = 10.0 * d - 6.0 * m0 - 4.0 * m1 - 1.5 * c0 + 0.5 * c1;
                let b = -15.0 * d + 8.0 * m0 + 7.0 * m1 + 1.5 * c0 - c1;
                let c = 6.0 * d - 3.0 * (m0 + m1) - 0.5 * (c0 - c1);
                p0 + t * (m0 + t * (0.5 * c0 + t * (a + t * (b + t * c))))
            }
            Track::Flat => 0.0,
        }
    }

    fn max_abs(&self) -> f64 {
        match self {
            Track::Samples { z, .. } | Track::Periodic { z, .. } => z.iter().fold(0.0, |m, v| v.abs().max(m)),
            Track::Flat => 0.0,
        }
    }
}

/// Adds the line amp·cos(2π s x + phase), differentiated `order` times, to the spectrum `buf` of an inverse FFT
/// whose real (or, with `imag`, imaginary) part is the signal: a real signal's spectrum is the Hermitian pair
/// c at the bin and c̄ at N − bin, so two real signals share one complex FFT.
fn add_line(buf: &mut [Complex<f64>], period: f64, line: &Line, amp: f64, order: usize, imag: bool) {
    let n = buf.len();
    let bin = (line.s * period).round() as usize;
    let (sin, cos) = line.phase.sin_cos();
    let omega = TAU * line.s;
    let c = Complex::new(cos, sin) * (0.5 * amp);
    let c = match order {
        0 => c,
        1 => c * Complex::new(0.0, omega),
        _ => c * -(omega * omega),
    };
    let slot = if imag { Complex::i() } else { Complex::new(1.0, 0.0) };
    buf[bin] += slot * c;
    buf[n - bin] += slot * c.conj();
}

impl Profile {
    /// A flat road (z = 0) of `tracks` (1 or 2) tracks with the events on top.
    pub fn flat(tracks: usize, events: Vec<Event>) -> Self {
        assert!(tracks == 1 || tracks == 2, "a road has 1 or 2 tracks, not {tracks}");
        Profile { tracks: (0..tracks).map(|_| Track::Flat).collect(), events, x0: 0.0, work: None }
    }

    /// Reads a CSV profile with the events on top. Errors name the file's line (1-based) and say what to do.
    pub fn read_csv(path: &Path, events: Vec<Event>) -> Result<Profile, ProfileError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            error(0, format!("cannot read {}: {e}", path.display()), "check the path and that it is a UTF-8 text file")
        })?;
        Self::parse_csv(&text, events)
    }

    /// [`Profile::read_csv`] from the file's text.
    pub fn parse_csv(text: &str, events: Vec<Event>) -> Result<Profile, ProfileError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let rows: Vec<&str> = text.lines().collect();
        let used = rows.iter().rposition(|r| !r.trim().is_empty()).map_or(0, |i| i + 1);
        if used == 0 {
            return Err(error(0, "the file is empty", "write a header `x,z` (or `x,z_left,z_right`) and the samples"));
        }
        let header: Vec<&str> = rows[0].split(',').map(str::trim).collect();
        let names: &[&str] = match header[..] {
            ["x", "z"] => &["x", "z"],
            ["x", "z_left", "z_right"] => &["x", "z_left", "z_right"],
            _ => {
                return Err(error(
                    1,
                    format!("the header is `{}`", rows[0].trim()),
                    "the columns must be `x,z` (one track) or `x,z_left,z_right` (two tracks), in that order",
                ));
            }
        };
        let mut x: Vec<f64> = Vec::with_capacity(used);
        let mut z = vec![Vec::with_capacity(used); names.len() - 1];
        for (i, row) in rows[1..used].iter().enumerate() {
            let line = i + 2;
            if row.trim().is_empty() {
                return Err(error(
                    line,
                    "a blank line among the samples",
                    "remove it (only trailing blank lines may be)",
                ));
            }
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(error(
                    line,
                    format!("{} fields where the header has {}", fields.len(), names.len()),
                    format!("give every row the values of {}, separated by commas", names.join(", ")),
                ));
            }
            for (c, (&field, name)) in fields.iter().zip(names).enumerate() {
                let v: f64 = field.parse().map_err(|_| {
                    error(line, format!("{name} = `{field}` is not a number"), "write a decimal number such as 0.0125")
                })?;
                if !v.is_finite() {
                    return Err(error(line, format!("{name} = {field}"), "every value must be a finite number"));
                }
                if c == 0 {
                    if let Some(&prev) = x.last()
                        && v <= prev
                    {
                        return Err(error(
                            line,
                            format!("x = {v} after x = {prev}: x must increase strictly"),
                            "sort the rows by x and remove repeated x",
                        ));
                    }
                    x.push(v);
                } else if v.abs() > 1.0 {
                    return Err(error(
                        line,
                        format!("{name} = {v} m: metres that look like millimetres (|z| > 1 m)"),
                        "the profile must be in metres: divide the heights by 1000",
                    ));
                } else {
                    z[c - 1].push(v);
                }
            }
        }
        if x.len() < 2 {
            return Err(error(0, format!("{} sample(s)", x.len()), "a profile needs at least 2 rows of samples"));
        }
        let x0 = x[0];
        let tracks = z.into_iter().map(|z| Track::Samples { x: x.clone(), z }).collect();
        Ok(Profile { tracks, events, x0, work: None })
    }

    /// Synthesises `tracks` (1 or 2) tracks of S_g = b s^−w on the lines of the band `band` = (f_lo, f_hi) \[Hz\] seen
    /// at u [m/s], `gamma` the coherence of the two tracks at s [cycles/m]; the events stay. Reuses the buffers of the
    /// previous synthesis when the sizes are the same (no allocation then): it is called once per design point.
    /// Memory: 24 N bytes a track, N ≥ 32 s_max P a power of two (P = L, or 2L with two tracks).
    #[allow(clippy::too_many_arguments)] // the point's road inputs, as the contract names them
    pub fn synthesize(
        &mut self,
        synth: &Synth,
        tracks: usize,
        b: f64,
        w: f64,
        band: (f64, f64),
        u: f64,
        gamma: &dyn Fn(f64) -> f64,
    ) {
        assert!(tracks == 1 || tracks == 2, "a road has 1 or 2 tracks, not {tracks}");
        assert!(synth.length > 0.0 && u > 0.0, "synthesis needs L > 0 and u > 0");
        let l = synth.length;
        let mut work = self.work.take().unwrap_or_default();
        let lines = &mut work.lines;
        let (lo, hi) = (l * band.0 / u * (1.0 - EDGE), l * band.1 / u * (1.0 + EDGE));
        let amp = |s: f64| (2.0 * b * s.powf(-w) / l).sqrt();
        lines.left.clear();
        lines.gamma.clear();
        lines.own.clear();
        for j in (lo.ceil().max(1.0) as i64)..=(hi.floor() as i64) {
            let s = j as f64 / l;
            lines.left.push(Line { s, amp: amp(s), phase: phase(synth.seed, j as u64, 0) });
            if tracks == 2 {
                lines.gamma.push(gamma(s).clamp(0.0, 1.0));
            }
        }
        if tracks == 2 {
            for k in ((lo - 0.5).ceil().max(0.0) as i64)..=((hi - 0.5).floor() as i64) {
                let s = (k as f64 + 0.5) / l;
                let g = gamma(s).clamp(0.0, 1.0);
                lines.own.push(Line { s, amp: (1.0 - g * g).sqrt() * amp(s), phase: phase(synth.seed, k as u64, 1) });
            }
        }
        let period = l * tracks as f64;
        let top = lines.left.iter().chain(&lines.own).fold(0.0, |m: f64, line| m.max(line.s));
        let n = ((POINTS_PER_WAVE as f64 * top * period).ceil() as usize).next_power_of_two().max(64);
        let dx = period / n as f64;

        self.tracks.truncate(tracks);
        for t in 0..tracks {
            match self.tracks.get_mut(t) {
                Some(Track::Periodic { period: p, dx: d, z, .. }) if z.len() == n => (*p, *d) = (period, dx),
                slot => {
                    let new = Track::Periodic { period, dx, z: vec![0.0; n], dz: vec![0.0; n], ddz: vec![0.0; n] };
                    match slot {
                        Some(old) => *old = new,
                        None => self.tracks.push(new),
                    }
                }
            }
        }
        if work.plan.as_ref().is_none_or(|p| p.len() != n) {
            let plan = FftPlanner::new().plan_fft_inverse(n);
            work.scratch.resize(plan.get_inplace_scratch_len(), Complex::default());
            work.plan = Some(plan);
        }
        work.buf.resize(n, Complex::default());
        // the 3 signals of each track (z, z', z'') two to an FFT
        let signals = 3 * tracks;
        for pair in 0..signals.div_ceil(2) {
            work.buf.fill(Complex::default());
            for sig in (2 * pair)..(2 * pair + 2).min(signals) {
                let (t, order, imag) = (sig / 3, sig % 3, sig % 2 == 1);
                let lines = &work.lines;
                for (i, line) in lines.left.iter().enumerate() {
                    let a = if t == 0 { line.amp } else { lines.gamma[i] * line.amp };
                    add_line(&mut work.buf, period, line, a, order, imag);
                }
                if t == 1 {
                    for line in &lines.own {
                        add_line(&mut work.buf, period, line, line.amp, order, imag);
                    }
                }
            }
            if let Some(plan) = &work.plan {
                plan.process_with_scratch(&mut work.buf, &mut work.scratch);
            }
            for sig in (2 * pair)..(2 * pair + 2).min(signals) {
                if let Track::Periodic { z, dz, ddz, .. } = &mut self.tracks[sig / 3] {
                    let out = [z, dz, ddz];
                    let dst = &mut *out[sig % 3];
                    for (d, c) in dst.iter_mut().zip(&work.buf) {
                        *d = if sig % 2 == 1 { c.im } else { c.re };
                    }
                }
            }
        }
        self.x0 = 0.0;
        self.work = Some(work);
    }

    /// [`Profile::synthesize`] into a new profile, with the events on top.
    #[allow(clippy::too_many_arguments)] // the point's road inputs, as the contract names them
    pub fn new_synthesized(
        synth: &Synth,
        tracks: usize,
        b: f64,
        w: f64,
        band: (f64, f64),
        u: f64,
        gamma: &dyn Fn(f64) -> f64,
        events: Vec<Event>,
    ) -> Self {
        let mut profile = Profile { tracks: Vec::new(), events, x0: 0.0, work: None };
        profile.synthesize(synth, tracks, b, w, band, u, gamma);
        profile
    }

    /// The number of tracks, 1 or 2.
    pub fn tracks(&self) -> usize {
        self.tracks.len()
    }

    /// The events on top of the profile.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The first x of a file profile, else 0 \[m\].
    pub fn x0(&self) -> f64 {
        self.x0
    }

    /// The last x of a file profile (None for flat and synthesised roads, which have no end) \[m\].
    pub fn x_end(&self) -> Option<f64> {
        match &self.tracks[0] {
            Track::Samples { x, .. } => x.last().copied(),
            _ => None,
        }
    }

    /// The track a wheel on track `track` reads: the one track of a one-track road serves every wheel.
    fn track(&self, track: usize) -> &Track {
        &self.tracks[if self.tracks.len() == 1 { 0 } else { track }]
    }

    fn events_at(&self, track: usize, x: f64) -> f64 {
        let tracks = self.tracks.len();
        self.events.iter().filter(|e| e.applies_to(track, tracks)).map(|e| e.offset(x)).sum()
    }

    /// The height under track `track` at x \[m\], events included (on a one-track road every track reads the one).
    pub fn height(&self, track: usize, x: f64) -> f64 {
        self.track(track).height(x, None) + self.events_at(track, x)
    }

    /// [`Profile::height`] starting the search of a file's samples at `cursor`, O(1) for x moving a sample or less
    /// between calls (one cursor per track).
    /// The same value to the bit: the interval's line is the one `Track::height` evaluates, and the
    /// offset the constant sum it adds there.
    #[inline]
    pub fn height_with(&self, track: usize, x: f64, cursor: &mut Cursor) -> f64 {
        let c = cursor;
        if c.lo <= x && x < c.hi {
            return c.z0 + c.dz * (x - c.lo) / (c.hi - c.lo) + c.offset;
        }
        self.height_searched(track, x, c)
    }

    /// [`Profile::height_with`] away from the cursor's interval: the search, and the interval
    /// found kept when no event varies on it.
    #[inline(never)]
    fn height_searched(&self, track: usize, x: f64, c: &mut Cursor) -> f64 {
        let t = self.track(track);
        let offset = self.events_at(track, x);
        let h = t.height(x, Some(&mut c.i)) + offset;
        if let Track::Samples { x: xs, z } = t
            && xs[0] < x
            && x < xs[xs.len() - 1]
        {
            let (lo, hi) = (xs[c.i], xs[c.i + 1]);
            let tracks = self.tracks.len();
            // each event's offset is constant on [lo, hi) when the interval ends before it starts
            // or begins after it ends (0 there, or a step's height)
            if self.events.iter().filter(|e| e.applies_to(track, tracks)).all(|e| hi <= e.at || lo > e.at + e.length) {
                *c = Cursor { i: c.i, lo, hi, z0: z[c.i], dz: z[c.i + 1] - z[c.i], offset };
            }
        }
        h
    }

    /// The first breakpoint strictly after x on `track` (a file knot, an event's start or end; synthesised tracks
    /// have none: they are C2): f64::INFINITY when none.
    pub fn next_break(&self, track: usize, x: f64) -> f64 {
        let knot = match self.track(track) {
            Track::Samples { x: xs, .. } => xs.get(xs.partition_point(|&xi| xi <= x)).copied(),
            _ => None,
        };
        let tracks = self.tracks.len();
        self.events
            .iter()
            .filter(|e| e.applies_to(track, tracks))
            .flat_map(|e| [e.at, e.at + e.length])
            .filter(|&b| b > x)
            .chain(knot)
            .fold(f64::INFINITY, f64::min)
    }

    /// The lines of a synthesised road (None for the others), for tests and the frequency-domain line sums.
    pub fn lines(&self) -> Option<&Lines> {
        match self.tracks[0] {
            Track::Periodic { .. } => self.work.as_ref().map(|w| &w.lines),
            _ => None,
        }
    }

    /// A bound on |height| for scales: the largest |z| of a track (file samples, a synthesised track's grid) plus
    /// the heights of the events on it, exact for separate events on a flat road.
    pub fn max_abs(&self) -> f64 {
        let tracks = self.tracks.len();
        (0..tracks)
            .map(|t| {
                let events = self.events.iter().filter(|e| e.applies_to(t, tracks)).map(|e| e.height.abs());
                self.tracks[t].max_abs() + events.sum::<f64>()
            })
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
#[path = "profile_tests.rs"]
mod tests;
