use super::*;
use approx::{assert_abs_diff_eq, assert_relative_eq};

/// Uniform numbers in [0, 1) for test abscissae, independent of the phases' hash.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The direct line sums of a track and of its slope.
fn direct(lines: &Lines, track: usize, x: f64) -> (f64, f64) {
    let mut terms: Vec<(f64, &Line)> = Vec::new();
    for (i, line) in lines.left.iter().enumerate() {
        terms.push((if track == 0 { 1.0 } else { lines.gamma[i] }, line));
    }
    if track == 1 {
        terms.extend(lines.own.iter().map(|line| (1.0, line)));
    }
    terms.iter().fold((0.0, 0.0), |(z, dz), (g, line)| {
        let arg = TAU * line.s * x + line.phase;
        (z + g * line.amp * arg.cos(), dz - g * line.amp * TAU * line.s * arg.sin())
    })
}

/// Σ amp²/2 of a track: its variance over a period.
fn variance(lines: &Lines, track: usize) -> f64 {
    let left: f64 = lines
        .left
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let g = if track == 0 { 1.0 } else { lines.gamma[i] };
            0.5 * (g * l.amp).powi(2)
        })
        .sum();
    let own: f64 = if track == 1 { lines.own.iter().map(|l| 0.5 * l.amp * l.amp).sum() } else { 0.0 };
    left + own
}

/// Samples a track enough times over one period that the sample moments are exact (more than twice the top bin),
/// off the grid so that the interpolation is exercised.
fn period_samples(p: &Profile, track: usize, period: f64) -> Vec<f64> {
    let lines = p.lines().unwrap();
    let top = lines.left.iter().chain(&lines.own).map(|l| (l.s * period).round() as usize).max().unwrap();
    let m = 4 * top + 7;
    (0..m).map(|i| p.height(track, 0.123_456 + i as f64 * period / m as f64)).collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

const ISO_B: f64 = 16e-6;

fn one_track(seed: u64, length: f64, w: f64, band: (f64, f64), u: f64) -> Profile {
    Profile::new_synthesized(&Synth { seed, length }, 1, ISO_B, w, band, u, &|_| 1.0, Vec::new())
}

#[test]
fn synthesised_track_is_its_line_sum() {
    let mut rng = Lcg(3);
    for (w, u) in [(2.0, 5.0), (2.0, 30.0), (2.5, 5.0), (2.5, 30.0)] {
        let l = 200.0;
        let p = one_track(11, l, w, (0.5, 80.0), u);
        let lines = p.lines().unwrap();
        assert_eq!(lines.left.len(), (l * 80.0 / u).floor() as usize - (l * 0.5 / u).ceil() as usize + 1);
        let rms = variance(lines, 0).sqrt();
        let slope_rms = lines.left.iter().map(|l| 0.5 * (l.amp * TAU * l.s).powi(2)).sum::<f64>().sqrt();
        let mut xs: Vec<f64> = (0..400).map(|_| (rng.next() - 0.5) * 6.0 * l).collect();
        // across the period's boundary and far along the road
        xs.extend([0.0, 1e-12, -1e-12, l, l - 1e-9, l + 1e-9, -l, 37.0 * l + 0.3, 1e4 + 0.7]);
        let h = 1e-5;
        for &x in &xs {
            let (z, _) = direct(lines, 0, x);
            assert_abs_diff_eq!(p.height(0, x), z, epsilon = 1e-9 * rms);
            // the interpolant's slope against the sums' over the same step: the difference's own error cancels
            let fd = (p.height(0, x + h) - p.height(0, x - h)) / (2.0 * h);
            let fd_direct = (direct(lines, 0, x + h).0 - direct(lines, 0, x - h).0) / (2.0 * h);
            assert_abs_diff_eq!(fd, fd_direct, epsilon = 1e-7 * slope_rms);
            assert_abs_diff_eq!(fd, direct(lines, 0, x).1, epsilon = 1e-6 * slope_rms);
        }
        let z = period_samples(&p, 0, l);
        assert_abs_diff_eq!(mean(&z), 0.0, epsilon = 1e-12 * rms);
        let var = z.iter().map(|z| z * z).sum::<f64>() / z.len() as f64;
        assert_relative_eq!(var, rms * rms, max_relative = 1e-9);
        assert!(p.lines().unwrap().left.iter().all(|l| l.amp > 0.0));
        assert!(p.next_break(0, 3.0).is_infinite());
        assert!(p.x_end().is_none());
    }
}

fn coherence(s: f64) -> f64 {
    1.0 / (1.0 + (s / 0.4).powi(2))
}

fn two_tracks(gamma: &dyn Fn(f64) -> f64) -> Profile {
    Profile::new_synthesized(&Synth { seed: 5, length: 100.0 }, 2, ISO_B, 2.0, (0.5, 80.0), 20.0, gamma, Vec::new())
}

#[test]
fn two_tracks_are_their_line_sums() {
    let p = two_tracks(&coherence);
    let lines = p.lines().unwrap();
    assert_eq!(lines.gamma.len(), lines.left.len());
    // own lines (k + ½)/L from 2.5/L up to 399.5/L
    assert_eq!(lines.own.len(), 398);
    let mut rng = Lcg(8);
    for track in 0..2 {
        let rms = variance(lines, track).sqrt();
        for _ in 0..300 {
            let x = (rng.next() - 0.3) * 700.0;
            assert_abs_diff_eq!(p.height(track, x), direct(lines, track, x).0, epsilon = 1e-9 * rms);
        }
        // the period is 2L
        assert_abs_diff_eq!(p.height(track, 13.7), p.height(track, 213.7), epsilon = 1e-12 * rms);
        let z = period_samples(&p, track, 200.0);
        let var = z.iter().map(|z| z * z).sum::<f64>() / z.len() as f64;
        assert_relative_eq!(var, rms * rms, max_relative = 1e-9);
    }
    // the right track alone does not repeat every L
    assert!((p.height(1, 13.7) - p.height(1, 113.7)).abs() > 1e-3 * variance(lines, 1).sqrt());
}

#[test]
fn coherence_one_is_one_profile_and_zero_two_uncorrelated() {
    let same = two_tracks(&|_| 1.0);
    let rms = variance(same.lines().unwrap(), 0).sqrt();
    assert!(same.lines().unwrap().own.iter().all(|l| l.amp.to_bits() == 0));
    for i in 0..500 {
        let x = i as f64 * 0.4137 - 50.0;
        assert_abs_diff_eq!(same.height(1, x), same.height(0, x), epsilon = 1e-12 * rms);
    }
    // the cross-covariance over a period is Σ γ amp²/2
    for g in [0.0, 0.6] {
        let p = two_tracks(&|_| g);
        let lines = p.lines().unwrap();
        let (left, right) = (period_samples(&p, 0, 200.0), period_samples(&p, 1, 200.0));
        let cross = left.iter().zip(&right).map(|(a, b)| a * b).sum::<f64>() / left.len() as f64;
        let scale = (variance(lines, 0) * variance(lines, 1)).sqrt();
        assert_abs_diff_eq!(cross / scale, g * variance(lines, 0) / scale, epsilon = 1e-9);
    }
}

#[test]
fn band_edges_on_a_line_include_it() {
    let (l, u) = (100.0, 20.0);
    // L f/u = 3 and 40, as rounding leaves them
    let first = |f_lo: f64| one_track(1, l, 2.0, (f_lo, 8.0), u).lines().unwrap().left[0].s;
    let last = |f_hi: f64| *one_track(1, l, 2.0, (0.6, f_hi), u).lines().unwrap().left.last().map(|l| &l.s).unwrap();
    for f_lo in [0.6, 3.0 * u / l, 0.1 * 6.0, 0.6 * (1.0 + 1e-12), 0.6 * (1.0 - 1e-12)] {
        assert_relative_eq!(first(f_lo), 0.03, max_relative = 1e-15);
    }
    assert_relative_eq!(first(0.6 * (1.0 + 1e-6)), 0.04, max_relative = 1e-15);
    for f_hi in [8.0, 0.8 * 10.0, 40.0 * u / l, 8.0 * (1.0 - 1e-12), 8.0 * (1.0 + 1e-12)] {
        assert_relative_eq!(last(f_hi), 0.4, max_relative = 1e-15);
    }
    assert_relative_eq!(last(8.0 * (1.0 - 1e-6)), 0.39, max_relative = 1e-15);
    // the right track's own lines by the same rule; no line at s = 0
    let own = |f_lo: f64| {
        let p =
            Profile::new_synthesized(&Synth { seed: 1, length: l }, 2, ISO_B, 2.0, (f_lo, 8.0), u, &|_| 0.5, vec![]);
        let lines = p.lines().unwrap();
        (lines.left[0].s, lines.own[0].s, lines.own.last().unwrap().s)
    };
    let (j, k, k_last) = own(2.5 * u / l * (1.0 + 1e-12));
    assert_relative_eq!(j, 0.03, max_relative = 1e-15);
    assert_relative_eq!(k, 0.025, max_relative = 1e-15);
    assert_relative_eq!(k_last, 0.395, max_relative = 1e-15);
    let (j, k, _) = own(0.0);
    assert_relative_eq!(j, 0.01, max_relative = 1e-15);
    assert_relative_eq!(k, 0.005, max_relative = 1e-15);
}

#[test]
fn phases_are_a_function_of_seed_line_and_track() {
    let a = one_track(42, 100.0, 2.0, (0.5, 80.0), 20.0);
    let b = one_track(42, 100.0, 2.0, (0.5, 80.0), 20.0);
    let c = one_track(43, 100.0, 2.0, (0.5, 80.0), 20.0);
    let (a, b, c) = (a.lines().unwrap(), b.lines().unwrap(), c.lines().unwrap());
    for ((la, lb), lc) in a.left.iter().zip(&b.left).zip(&c.left) {
        assert_eq!(la.phase.to_bits(), lb.phase.to_bits());
        assert_ne!(la.phase.to_bits(), lc.phase.to_bits());
    }
    // a line's phase whatever the band, L and the other track
    let narrow = one_track(42, 50.0, 2.0, (5.0, 6.0), 20.0);
    let two = Profile::new_synthesized(
        &Synth { seed: 42, length: 100.0 },
        2,
        ISO_B,
        2.0,
        (0.5, 80.0),
        20.0,
        &coherence,
        vec![],
    );
    for line in &narrow.lines().unwrap().left {
        let j = (line.s * 50.0).round() as u64;
        assert_eq!(line.phase.to_bits(), phase(42, j, 0).to_bits());
    }
    let two = two.lines().unwrap();
    for (i, (left, own)) in two.left.iter().zip(&two.own).enumerate() {
        assert_eq!(left.phase.to_bits(), a.left[i].phase.to_bits());
        let k = (own.s * 100.0 - 0.5).round() as u64;
        assert_eq!(own.phase.to_bits(), phase(42, k, 1).to_bits());
        assert_ne!(phase(42, k, 1).to_bits(), phase(42, k, 0).to_bits());
    }
    // uniform on [0, 2π)
    let phases: Vec<f64> = (0..100_000).map(|j| phase(9, j, 0)).collect();
    assert!(phases.iter().all(|p| (0.0..TAU).contains(p)));
    assert_abs_diff_eq!(mean(&phases), PI, epsilon = 0.03);
    let below = phases.iter().filter(|&&p| p < 0.25 * TAU).count() as f64 / phases.len() as f64;
    assert_abs_diff_eq!(below, 0.25, epsilon = 0.005);
}

#[test]
fn resynthesis_reuses_the_buffers() {
    let synth = |seed| Synth { seed, length: 100.0 };
    let mut p = Profile::new_synthesized(&synth(1), 2, ISO_B, 2.0, (0.5, 80.0), 20.0, &coherence, vec![]);
    let ptr = |p: &Profile| match &p.tracks[1] {
        Track::Periodic { z, ddz, .. } => (z.as_ptr(), ddz.as_ptr(), p.work.as_ref().unwrap().buf.as_ptr()),
        _ => panic!("not synthesised"),
    };
    let before = ptr(&p);
    p.synthesize(&synth(2), 2, 2.0 * ISO_B, 2.5, (0.5, 80.0), 20.0, &|_| 0.3);
    assert_eq!(ptr(&p), before);
    let fresh = Profile::new_synthesized(&synth(2), 2, 2.0 * ISO_B, 2.5, (0.5, 80.0), 20.0, &|_| 0.3, vec![]);
    for track in 0..2 {
        for i in 0..200 {
            let x = i as f64 * 1.37;
            assert_eq!(p.height(track, x).to_bits(), fresh.height(track, x).to_bits());
        }
    }
    // other sizes: one track, another L
    p.synthesize(&Synth { seed: 2, length: 30.0 }, 1, ISO_B, 2.0, (0.5, 80.0), 20.0, &|_| 1.0);
    assert_eq!(p.tracks(), 1);
    let lines = p.lines().unwrap();
    assert_abs_diff_eq!(p.height(0, 7.7), direct(lines, 0, 7.7).0, epsilon = 1e-9 * variance(lines, 0).sqrt());
}

#[test]
fn file_errors_name_their_line() {
    let check = |text: &str, line: usize, problem: &str, hint: &str| {
        let e = Profile::parse_csv(text, Vec::new()).unwrap_err();
        assert_eq!(e.line, line, "{text:?}: {e}");
        assert!(e.problem.contains(problem), "{text:?}: {e}");
        assert!(e.hint.contains(hint), "{text:?}: {e}");
    };
    check("", 0, "empty", "header");
    check("\n  \n", 0, "empty", "header");
    check("x,y\n0,0\n1,0\n", 1, "x,y", "`x,z_left,z_right`");
    check("z,x\n0,0\n1,0\n", 1, "z,x", "`x,z`");
    check("x,z_left\n0,0\n1,0\n", 1, "x,z_left", "`x,z`");
    check("x,z\n0,0\n1,0,3\n", 3, "3 fields", "x, z");
    check("x,z_left,z_right\n0,0\n", 2, "2 fields", "x, z_left, z_right");
    check("x,z\n0,0\n1,abc\n", 3, "`abc` is not a number", "decimal");
    check("x,z\n0,0\n1,\n", 3, "z = `` is not a number", "decimal");
    check("x,z\n0,NaN\n1,0\n", 2, "z = NaN", "finite");
    check("x,z\n0,0\ninf,0\n", 3, "x = inf", "finite");
    check("x,z\n0,0\n2,0\n1.5,0\n", 4, "x = 1.5 after x = 2", "sort");
    check("x,z\n0,0\n0,0.1\n", 3, "x = 0 after x = 0", "repeated");
    check("x,z\n0,0\n", 0, "1 sample", "at least 2");
    check("x,z\n", 0, "0 sample", "at least 2");
    check("x,z\n0,0\n1,12.5\n", 3, "millimetres", "divide the heights by 1000");
    check("x,z_left,z_right\n0,0,0\n1,0.01,-2\n", 3, "z_right = -2", "metres");
    check("x,z\n0,0\n\n1,0\n", 3, "blank", "remove");
    let missing = Path::new("/nonexistent/road.csv");
    let e = Profile::read_csv(missing, Vec::new()).unwrap_err();
    assert_eq!(e.line, 0);
    assert!(e.problem.contains("/nonexistent/road.csv") && e.hint.contains("path"), "{e}");
    assert!(e.to_string().starts_with("cannot read"), "{e}");
    let e = Profile::parse_csv("x,z\n0,0\n1,abc\n", Vec::new()).unwrap_err();
    assert!(e.to_string().starts_with("line 3: z = `abc` is not a number; "), "{e}");
}

#[test]
fn files_interpolate_linearly_and_break_at_their_knots() {
    let text = "\u{feff} x , z \r\n 0 , 0\r\n1,0.01\n3, 0.03 \n4,-0.01\n\n  \n";
    let p = Profile::parse_csv(text, Vec::new()).unwrap();
    assert_eq!((p.tracks(), p.x_end(), p.lines().is_none()), (1, Some(4.0), true));
    assert_abs_diff_eq!(p.x0(), 0.0);
    for (x, z) in
        [(-5.0, 0.0), (0.0, 0.0), (0.5, 0.005), (1.0, 0.01), (2.0, 0.02), (3.5, 0.01), (4.0, -0.01), (9.0, -0.01)]
    {
        assert_abs_diff_eq!(p.height(0, x), z, epsilon = 1e-16);
        // a one-track road serves both wheels
        assert_abs_diff_eq!(p.height(1, x), z, epsilon = 1e-16);
    }
    for (x, next) in [(-1.0, 0.0), (0.0, 1.0), (0.5, 1.0), (2.9, 3.0), (3.0, 4.0)] {
        assert_abs_diff_eq!(p.next_break(0, x), next);
    }
    assert!(p.next_break(0, 4.0).is_infinite());
    assert_abs_diff_eq!(p.max_abs(), 0.03);

    // the cursor gives the same heights, forwards, backwards and jumping
    let uneven: String = std::iter::once("x,z_left,z_right\n".to_string())
        .chain((0..500).map(|i| {
            let x = i as f64 * 0.1 + 0.03 * (i as f64).sin();
            format!("{x},{},{}\n", 0.01 * (0.3 * x).sin(), -0.002 * x.cos())
        }))
        .collect();
    let even: String = std::iter::once("x,z\n".to_string())
        .chain((0..500).map(|i| format!("{},{}\n", 10.0 + i as f64 * 0.05, 0.01 * (i as f64 * 0.7).cos())))
        .collect();
    let mut rng = Lcg(1);
    let events = || {
        // a step, a bump over several samples, and a pothole inside one sample interval
        let e = |kind, at, length, height| Event { kind, at, length, height, side: Side::Both };
        vec![
            e(EventKind::Step, 20.0, 1.3, 0.02),
            e(EventKind::Bump, 30.0, 2.0, 0.05),
            e(EventKind::Pothole, 40.51, 0.02, 0.03),
        ]
    };
    for (text, events) in
        [(uneven.clone(), Vec::new()), (even.clone(), Vec::new()), (uneven, events()), (even, events())]
    {
        let with_events = !events.is_empty();
        let p = Profile::parse_csv(&text, events).unwrap();
        let rows: Vec<Vec<f64>> =
            text.lines().skip(1).map(|r| r.split(',').map(|f| f.parse().unwrap()).collect()).collect();
        let mut cursors = [Cursor::default(); 2];
        let mut xs: Vec<f64> = (0..2000).map(|i| p.x0() - 1.0 + i as f64 * 0.03).collect();
        xs.extend((0..300).map(|_| p.x0() - 2.0 + rng.next() * 55.0));
        xs.extend((0..300).rev().map(|i| p.x0() + i as f64 * 0.07));
        for &x in &xs {
            for track in 0..p.tracks() {
                let i = rows.partition_point(|r| r[0] <= x);
                let z = match i {
                    0 => rows[0][1 + track],
                    i if i == rows.len() => rows[i - 1][1 + track],
                    i => {
                        let (a, b) = (&rows[i - 1], &rows[i]);
                        a[1 + track] + (b[1 + track] - a[1 + track]) * (x - a[0]) / (b[0] - a[0])
                    }
                };
                let offset: f64 = p.events.iter().map(|e| e.offset(x)).sum();
                assert_abs_diff_eq!(p.height(track, x), z + offset, epsilon = 1e-15);
                assert!(with_events || offset == 0.0);
                assert_eq!(p.height_with(track, x, &mut cursors[track]).to_bits(), p.height(track, x).to_bits());
            }
        }
    }
}

#[test]
fn two_track_files_and_read_csv() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("road.csv");
    std::fs::write(&path, "x,z_left,z_right\n2,0,0.1\n3,0.02,0.1\n5,0.02,-0.3\n").unwrap();
    let p = Profile::read_csv(&path, Vec::new()).unwrap();
    assert_eq!((p.tracks(), p.x_end()), (2, Some(5.0)));
    assert_abs_diff_eq!(p.x0(), 2.0);
    assert_abs_diff_eq!(p.height(0, 2.5), 0.01, epsilon = 1e-16);
    assert_abs_diff_eq!(p.height(1, 2.5), 0.1, epsilon = 1e-16);
    assert_abs_diff_eq!(p.height(1, 4.0), -0.1, epsilon = 1e-16);
    assert_abs_diff_eq!(p.height(1, 0.0), 0.1, epsilon = 1e-16);
    assert_abs_diff_eq!(p.next_break(1, 3.0), 5.0);
    assert_abs_diff_eq!(p.max_abs(), 0.3);
}

fn event(kind: EventKind, side: Side) -> Event {
    Event { kind, height: 0.05, length: 0.4, at: 10.0, side }
}

#[test]
fn events_have_their_shapes() {
    let bump = event(EventKind::Bump, Side::Both);
    let pothole = event(EventKind::Pothole, Side::Both);
    let step = event(EventKind::Step, Side::Both);
    for (x, b, s) in [
        (9.0, 0.0, 0.0),
        (10.0, 0.0, 0.0),
        (10.1, 0.025, 0.05 * (1.0 - 0.5f64.sqrt()) / 2.0),
        (10.2, 0.05, 0.025),
        (10.3, 0.025, 0.05 * (1.0 + 0.5f64.sqrt()) / 2.0),
        (10.4, 0.0, 0.05),
        (10.5, 0.0, 0.05),
        (1e3, 0.0, 0.05),
    ] {
        assert_abs_diff_eq!(bump.offset(x), b, epsilon = 1e-15);
        assert_abs_diff_eq!(pothole.offset(x), -b, epsilon = 1e-15);
        assert_abs_diff_eq!(step.offset(x), s, epsilon = 1e-15);
    }
    // an abrupt step
    let abrupt = Event { length: 0.0, ..step };
    assert_eq!(
        (abrupt.offset(9.999).to_bits(), abrupt.offset(10.0001).to_bits()),
        (0.0f64.to_bits(), 0.05f64.to_bits())
    );
    let right = event(EventKind::Bump, Side::Right);
    assert_eq!((right.applies_to(0, 2), right.applies_to(1, 2), right.applies_to(0, 1)), (false, true, true));
    let left = event(EventKind::Bump, Side::Left);
    assert_eq!((left.applies_to(0, 2), left.applies_to(1, 2), left.applies_to(0, 1)), (true, false, true));
}

#[test]
fn events_on_a_flat_road_and_on_a_file() {
    let flat = Profile::flat(2, vec![event(EventKind::Step, Side::Right)]);
    assert_abs_diff_eq!(flat.height(0, 10.2), 0.0);
    assert_abs_diff_eq!(flat.height(1, 10.2), 0.025, epsilon = 1e-15);
    assert_abs_diff_eq!(flat.height(1, 20.0), 0.05);
    assert_abs_diff_eq!(flat.next_break(1, 0.0), 10.0);
    assert_abs_diff_eq!(flat.next_break(1, 10.0), 10.4, epsilon = 1e-14);
    assert!(flat.next_break(1, 10.4).is_infinite());
    assert!(flat.next_break(0, 0.0).is_infinite());
    assert_abs_diff_eq!(flat.max_abs(), 0.05);
    assert!(flat.x_end().is_none() && flat.lines().is_none());
    // one track: every event applies
    let one = Profile::flat(1, vec![event(EventKind::Pothole, Side::Right)]);
    assert_abs_diff_eq!(one.height(0, 10.2), -0.05, epsilon = 1e-15);

    let bump = Event { kind: EventKind::Bump, height: 0.1, length: 1.0, at: 0.5, side: Side::Both };
    let file = Profile::parse_csv("x,z\n0,0\n1,0.01\n3,0.03\n4,-0.01\n", vec![bump]).unwrap();
    assert_eq!(file.events(), &[bump]);
    assert_abs_diff_eq!(file.height(0, 1.0), 0.11, epsilon = 1e-15);
    assert_abs_diff_eq!(file.height(0, 0.75), 0.0075 + 0.05, epsilon = 1e-15);
    assert_abs_diff_eq!(file.height(0, 2.0), 0.02, epsilon = 1e-15);
    let breaks: Vec<f64> =
        std::iter::successors(Some(-1.0), |&x| Some(file.next_break(0, x)).filter(|b| b.is_finite())).skip(1).collect();
    assert_eq!(
        breaks.iter().map(|b| b.to_bits()).collect::<Vec<_>>(),
        [0.0, 0.5, 1.0, 1.5, 3.0, 4.0].map(f64::to_bits)
    );
    assert_abs_diff_eq!(file.max_abs(), 0.13, epsilon = 1e-15);

    // and on a synthesised road
    let events = vec![event(EventKind::Bump, Side::Left)];
    let synth = Synth { seed: 3, length: 50.0 };
    let p = Profile::new_synthesized(&synth, 2, ISO_B, 2.0, (0.5, 50.0), 20.0, &coherence, events);
    let bare = Profile::new_synthesized(&synth, 2, ISO_B, 2.0, (0.5, 50.0), 20.0, &coherence, vec![]);
    assert_abs_diff_eq!(p.height(0, 10.2) - bare.height(0, 10.2), 0.05, epsilon = 1e-15);
    assert_abs_diff_eq!(p.height(1, 10.2), bare.height(1, 10.2));
    assert_abs_diff_eq!(p.next_break(0, 3.0), 10.0);
    assert!(p.next_break(1, 3.0).is_infinite());
}
