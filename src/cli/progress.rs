//! Progress display: an indicatif bar with rate and ETA on a terminal, a plain line every
//! few seconds otherwise (a batch job's log), nothing with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use ridestudy::run::RunObserver;
use ridestudy::study::Study;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between plain progress lines.
const LINE_EVERY: Duration = Duration::from_secs(5);

/// The run observer of the command line.
pub enum Display {
    /// Interactive bar.
    Bar(Option<ProgressBar>),
    /// Log lines.
    Lines { name: String, todo: u64, start: Instant, last: Instant },
    /// Nothing.
    Quiet,
}

impl Display {
    /// The display suited to stderr (a bar on a terminal), or none when `quiet`.
    pub fn new(quiet: bool) -> Self {
        if quiet {
            Display::Quiet
        } else if std::io::stderr().is_terminal() {
            Display::Bar(None)
        } else {
            let now = Instant::now();
            Display::Lines { name: String::new(), todo: 0, start: now, last: now }
        }
    }
}

impl RunObserver for Display {
    fn start(&mut self, study: &Study, todo: u64) {
        match self {
            Display::Bar(bar) => {
                let b = ProgressBar::with_draw_target(Some(todo), ProgressDrawTarget::stderr_with_hz(8));
                b.set_style(
                    ProgressStyle::with_template("{prefix:.bold} [{elapsed_precise}] {wide_bar:.cyan/blue} {human_pos}/{human_len} points  {per_sec}  ETA {eta}")
                        .expect("valid template")
                        .progress_chars("=> "),
                );
                b.set_prefix(study.name.clone());
                *bar = Some(b);
            }
            Display::Lines { name, todo: t, start, last } => {
                *name = study.name.clone();
                *t = todo;
                *start = Instant::now();
                *last = *start;
                eprintln!("{name}: {todo} points to compute");
            }
            Display::Quiet => {}
        }
    }

    fn tick(&mut self, done: u64) {
        match self {
            Display::Bar(Some(bar)) => bar.set_position(done),
            Display::Lines { name, todo, start, last } if last.elapsed() >= LINE_EVERY => {
                *last = Instant::now();
                let secs = start.elapsed().as_secs_f64();
                let rate = done as f64 / secs.max(1e-9);
                let eta = if rate > 0.0 { (*todo - done.min(*todo)) as f64 / rate } else { f64::NAN };
                let pct = 100.0 * done as f64 / (*todo).max(1) as f64;
                eprintln!("{name}: {pct:5.1}% ({done}/{todo} points), {rate:.0} points/s, ETA {}", human_seconds(eta));
            }
            _ => {}
        }
    }

    fn finish(&mut self) {
        if let Display::Bar(Some(bar)) = self {
            bar.finish_and_clear();
        }
    }

    fn note(&mut self, message: &str) {
        match self {
            Display::Bar(Some(bar)) => bar.println(format!("note: {message}")),
            // a note is not progress: what a run repaired or cleared is said even with -q
            _ => eprintln!("note: {message}"),
        }
    }
}

/// "1h 02m", "3m 05s", "12.3 s".
pub fn human_seconds(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let t = s.round() as u64;
    match t {
        0..60 => format!("{s:.1} s"),
        60..3600 => format!("{}m {:02}s", t / 60, t % 60),
        _ => format!("{}h {:02}m", t / 3600, (t % 3600) / 60),
    }
}
