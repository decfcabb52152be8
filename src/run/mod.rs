//! A run: one study (or one shard of it) into its output folder, end to end. It takes the
//! shard's lock, reconciles what the folder already holds (refusing another study's results
//! unless forced), evaluates the parts still missing, and records each completed part in the
//! manifest as it lands, so that an interrupted run resumes where it stopped.

pub mod analyze;
mod estimate;
mod preview;
mod reconcile;
mod status;
mod summary;

pub use estimate::{Estimate, estimate};
pub use preview::{StatusPreview, holds_a_result, preview, preview_points, preview_statuses};
pub use status::{DatasetStatus, dataset_status};
pub use summary::{SUMMARY_ROWS, SummaryTable, format_number, indices_table, summary_table};

use crate::eval::{self, Executor, Job, ModelVisitor, PointModel, Progress, RunError};
use crate::points::{Part, Parts, Shard, StudyPoints};
use crate::sink::now_unix;
use crate::sink::{Manifest, OutputDir, ParquetSink, PartRecord, RunLock, ShardRecord, SinkError, TableMeta, verify};
use crate::study::{Band, Method, Study};
use analyze::sensitivity::IndexRow;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Points per chunk (row group): large enough to amortise the per-chunk work, small enough
/// for a smooth progress display and little memory.
pub const CHUNK_POINTS: u64 = 16384;

/// Frequency-response rows a chunk may hold (about 100 MB in memory for the quarter car).
const MAX_FRF_ROWS: u64 = 1 << 20;

/// Rows per chunk of an optimisation study: each row costs hundreds of evaluations, so that
/// a part's chunks keep every worker busy.
const OPTIMA_PER_CHUNK: u64 = 32;

/// Points per chunk of a time-domain study.
const TIME_POINTS_PER_CHUNK: u64 = 8;

/// Points per chunk of a study: [`CHUNK_POINTS`], fewer when each point brings many
/// frequency-response rows, so that memory stays bounded whatever `frf_points` is, or is
/// an optimisation.
pub fn chunk_points(study: &Study) -> u64 {
    if let Some(time) = &study.time {
        // a point integrates seconds of driving (milliseconds of work), an optimum hundreds
        // of them: small chunks keep both workers busy; a history (thousands of rows) is held
        // until its chunk is written, so with histories a chunk is one point and the
        // executor's window holds a dozen histories at most, however many are asked for
        let single = study.optimize.is_some() || !time.history.is_empty();
        return if single { 1 } else { TIME_POINTS_PER_CHUNK };
    }
    if study.optimize.is_some() {
        return OPTIMA_PER_CHUNK;
    }
    match study.output.frf {
        Some((_, _, n)) => (MAX_FRF_ROWS / n as u64).clamp(1, CHUNK_POINTS),
        None => CHUNK_POINTS,
    }
}

/// How a run treats what is already in its folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunOptions {
    /// Folder under which `<name>/` is written.
    pub out_base: PathBuf,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Continue an interrupted run, computing only the missing parts.
    pub resume: bool,
    /// Replace another study's (or an incomplete) results.
    pub force: bool,
    /// The shard to run.
    pub shard: Shard,
    /// Stop at the first failed point.
    pub fail_fast: bool,
}

/// What a run observer hears.
pub trait RunObserver {
    /// The run starts: `todo` of the shard's points remain to be computed.
    fn start(&mut self, study: &Study, todo: u64) {
        let _ = (study, todo);
    }
    /// Progress: `done` of `todo` points evaluated.
    fn tick(&mut self, done: u64) {
        let _ = done;
    }
    /// The run ended (successfully or not).
    fn finish(&mut self) {}
    /// Something the user should know.
    fn note(&mut self, message: &str) {
        let _ = message;
    }
}

/// An observer that ignores everything.
pub struct Silent;

impl RunObserver for Silent {}

/// Why a run did not start or did not finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunFailure {
    /// The folder holds something this run must not touch.
    #[error("{0}")]
    Refused(String),
    /// Another run holds the lock.
    #[error(transparent)]
    Locked(#[from] crate::sink::LockError),
    /// Writing failed.
    #[error("{0}\n  (completed parts are kept: fix the cause and run again with --resume)")]
    Sink(SinkError),
    /// A signal stopped the run (Ctrl-C, SIGTERM); its completed parts are kept.
    #[error(
        "interrupted by {}{}: {points_done} of {points} points are in {}{}",
        signal_name(*signal),
        step.map(|s| format!(" during the {s} step")).unwrap_or_default(),
        dir.display(),
        if step.is_some() { " (the step is not done: a plain rerun finishes it)" } else { " (the parts in flight were dropped)" }
    )]
    Interrupted {
        /// The step it stopped, when the parts were all done.
        step: Option<&'static str>,
        /// The signal number.
        signal: i32,
        /// Points in the folder.
        points_done: u64,
        /// Points in the study.
        points: u64,
        /// The output folder.
        dir: PathBuf,
    },
    /// A step that needs every row failed; the parts are whole.
    #[error(
        "{error}\n  (every part is whole; fix the cause, then run the study again or `ridestudy analyze {}` to finish the step)",
        dir.display()
    )]
    Step {
        /// What failed.
        error: analyze::StepError,
        /// The output folder.
        dir: PathBuf,
    },
    /// Evaluation stopped.
    #[error(transparent)]
    Run(#[from] RunError),
}

/// A signal's name, for messages.
pub fn signal_name(signal: i32) -> String {
    match signal {
        2 => "SIGINT (Ctrl-C)".into(),
        15 => "SIGTERM".into(),
        1 => "SIGHUP".into(),
        s => format!("signal {s}"),
    }
}

impl From<SinkError> for RunFailure {
    fn from(e: SinkError) -> Self {
        RunFailure::Sink(e)
    }
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// The output folder.
    pub dir: OutputDir,
    /// The shard that ran.
    pub shard: Shard,
    /// Points in the study.
    pub points: u64,
    /// Points evaluated by this run.
    pub computed: u64,
    /// Points of the shard already present (resumed or up to date).
    pub kept: u64,
    /// Rows per status over the whole folder, after the run.
    pub status_counts: BTreeMap<String, u64>,
    /// Points present in the folder after the run.
    pub points_done: u64,
    /// Wall time of the evaluation.
    pub elapsed: Duration,
    /// Worker threads.
    pub threads: usize,
    /// The folder already held the complete results of this study: nothing was done.
    pub up_to_date: bool,
    /// The Sobol' indices, when this run completed a `[sensitivity]` study.
    pub indices: Vec<analyze::sensitivity::IndexRow>,
}

/// Largest points per part for a study, from a static estimate of its cost per point:
/// about ten seconds of single-core work, so that a crash loses little.
pub fn max_part_points(study: &Study) -> u64 {
    let outputs = study.model.outputs();
    let optimisers = study.output.columns.iter().any(|&c| outputs[c].on_request);
    let base = study.model.spec().part_points;
    if study.optimize.is_some() {
        // a row is an optimisation, hundreds of evaluations: the smallest parts
        1
    } else if optimisers {
        base.min(1 << 12)
    } else if study.output.frf.is_some() {
        // every point adds a row per response frequency
        base.min(1 << 14)
    } else {
        base
    }
}

/// How the study's road statistics are computed, for the file metadata and `check`.
pub fn method_description(study: &Study) -> String {
    let Some(r) = study.road else { return "no road".into() };
    let band = match r.band {
        Band::Full => "the full band".to_string(),
        Band::Hz(lo, hi) => format!("{lo}-{hi} Hz"),
    };
    match r.method {
        Method::Quadrature => format!(
            "fixed-grid quadrature over {band} ({} log-spaced points, Simpson in ln f), error estimated from the coarse rule and the grid's resolution of the modes; rtol {:e}",
            (if r.band == Band::Full { r.points.max(1024) } else { r.points }) | 1,
            r.rtol
        ),
        Method::Exact => {
            format!("exact over {band} (w = 2: partial fractions, Lyapunov over the full band); rtol {:e}", r.rtol)
        }
        Method::Auto => format!(
            "certified over {band} to rtol {:e}: exact for w = 2 (partial fractions, Lyapunov over the full band), adaptive Gauss-Kronrod around the modes otherwise",
            r.rtol
        ),
    }
}

/// How a time-domain study is integrated and certified, for `check`.
pub fn time_description(study: &Study) -> String {
    use crate::models::time::ProfileSource;
    let Some(t) = &study.time else { return "none".into() };
    let road = match &t.profile {
        ProfileSource::Given { profile, .. } if profile.x_end().is_some() => {
            format!("the profile file ({} track(s), x from {} m)", profile.tracks(), profile.x0())
        }
        ProfileSource::Given { .. } => "a flat road".to_string(),
        ProfileSource::Synth { synth, .. } => format!(
            "a profile synthesised from each point's PSD (seed {}, period {} m, lines over {}-{} Hz)",
            synth.seed, synth.length, t.band.0, t.band.1
        ),
    };
    let events = match &t.profile {
        ProfileSource::Given { profile, .. } => profile.events().len(),
        ProfileSource::Synth { events, .. } => events.events().len(),
    };
    format!(
        "{} s on {road} with {events} event(s), statistics over [{}, {}] s; Dormand-Prince 5(4) landing on every road kink and force switch, each point integrated twice a decade of tolerance apart (three times when two disagree) and ok when the last two agree to rtol {:e} (RMS, VDV), 1e-3 (extremes, MTVV, crest factors) and 1 ms (times); tyre lift-off {}",
        t.duration,
        t.settle,
        t.duration,
        t.rtol,
        if t.lift_off { "on" } else { "off (a linear tyre)" }
    )
}

/// Runs a study (or a shard of it).
pub fn run_study(study: &Study, opts: &RunOptions, observer: &mut dyn RunObserver) -> Result<RunSummary, RunFailure> {
    let dir = OutputDir::new(&opts.out_base, &study.name);
    dir.create()?;
    let lock = RunLock::acquire(&dir, opts.shard, opts.force)?;
    if let Some(holder) = &lock.stale {
        observer.note(&format!("cleared a stale lock left by a run that ended without releasing it ({holder})"));
    }
    let parts = Parts::new(study.points(), max_part_points(study));
    let existing = reconcile::reconcile(study, &dir, &parts, opts, observer)?;
    let shard_parts: Vec<Part> = parts.of_shard(opts.shard).collect();
    let todo: Vec<Part> = shard_parts.iter().copied().filter(|p| !existing.contains_key(&p.index)).collect();
    let kept: u64 = shard_parts.iter().filter(|p| existing.contains_key(&p.index)).map(Part::len).sum();
    let started = Instant::now();
    if todo.is_empty() && !shard_parts.is_empty() && !opts.resume && !opts.force && kept > 0 {
        // up to date; the steps a run cut short (or a changed [sensitivity]) are finished
        let indices = finish_steps(study, &dir, observer)?;
        let m = Manifest::read(&dir)?.unwrap_or_default();
        let summary = summary(&dir, opts, study, 0, kept, &m, started.elapsed(), 0, true);
        return Ok(RunSummary { indices, ..summary });
    }
    if !todo.is_empty() && kept > 0 && !opts.resume {
        return Err(RunFailure::Refused(format!(
            "{} already holds {kept} of this shard's {} points from an earlier run of this study; use --resume to compute only the missing ones, or --force to start over",
            dir.root().display(),
            kept + todo.iter().map(Part::len).sum::<u64>()
        )));
    }
    dir.remove_leftovers(|j| todo.iter().any(|p| p.index == j));
    mark_shard(&dir, opts.shard, "running")?;
    let todo_points: u64 = todo.iter().map(Part::len).sum();
    observer.start(study, todo_points);
    let progress = Progress::default();
    let executor = Executor::new(opts.threads, chunk_points(study), opts.fail_fast)?;
    let outcome = Evaluate { study, dir: &dir, parts: &todo, executor: &executor, progress: &progress, observer }.run();
    let computed = progress.done.load(std::sync::atomic::Ordering::Relaxed);
    let interrupted = match &outcome {
        Err(RunFailure::Run(RunError::Interrupted { signal })) => Some(*signal),
        _ => None,
    };
    let state = match (&outcome, interrupted) {
        (Ok(()), _) => "done",
        (_, Some(_)) => "interrupted",
        _ => "failed",
    };
    let marked = Manifest::update(&dir, |m| {
        if let Some(s) = m.shards.get_mut(&opts.shard.to_string()) {
            s.state = state.into();
            s.finished_unix = now_unix();
            s.threads = executor.threads();
        }
        Ok(())
    });
    // the first error is the one reported: a full disk that stopped a part also stops the
    // manifest's update, which would otherwise hide it
    let manifest = match (outcome, marked) {
        (Err(e), _) if interrupted.is_none() => return Err(e),
        (_, Err(e)) => return Err(e.into()),
        (_, Ok(m)) => m,
    };
    if let Some(signal) = interrupted {
        let (points_done, points) = (manifest.points_done, study.points());
        let dir = dir.root().to_path_buf();
        return Err(RunFailure::Interrupted { signal, points_done, points, dir, step: None });
    }
    // the run that completes the dataset does the steps that need every row
    let indices = finish_steps(study, &dir, observer)?;
    let manifest = Manifest::read(&dir)?.unwrap_or(manifest);
    drop(lock);
    let summary = summary(&dir, opts, study, computed, kept, &manifest, started.elapsed(), executor.threads(), false);
    Ok(RunSummary { indices, ..summary })
}

/// The study a complete output folder holds: the manifest's copy (as the last run read it,
/// validated again where its file was), or `file` when given, which must be the same study
/// (the same hash; settings outside it, such as `[sensitivity] outputs`, may differ).
pub fn folder_study(dir: &OutputDir, file: Option<&std::path::Path>) -> Result<Study, RunFailure> {
    // an incomplete or damaged folder is refused, with what to run (not "--resume" blindly)
    let m = verify::complete_dataset(dir).map_err(|e| match e {
        SinkError::Damaged(message) => RunFailure::Refused(message),
        e => RunFailure::Sink(e),
    })?;
    let study = match file {
        Some(path) => Study::load(path).map_err(|e| RunFailure::Refused(e.to_string()))?,
        None => {
            let path = PathBuf::from(&m.study_file);
            crate::study::from_text(&path, &m.study_text).map_err(|e| {
                RunFailure::Refused(format!(
                    "the study recorded in {} no longer validates ({e}); give the study file with --study FILE",
                    dir.manifest().display()
                ))
            })?
        }
    };
    if study.hash() != m.study_hash {
        return Err(RunFailure::Refused(format!(
            "{} holds results of another study (manifest hash {}, {} has {}): analyze it with the study that wrote it",
            dir.root().display(),
            m.study_hash,
            study.path.display(),
            study.hash()
        )));
    }
    if file.is_some() {
        Manifest::update(dir, |m| {
            m.study_text = study.text.clone();
            analyze::plan_steps(&study, m);
            Ok(())
        })?;
    }
    Ok(study)
}

/// Does the steps of a complete folder (`analyze`): all of them, or those due.
pub fn analyze_folder(study: &Study, dir: &OutputDir) -> Result<analyze::StepsDone, RunFailure> {
    analyze::run_steps(study, dir, true).map_err(|e| step_failure(e, dir))
}

fn step_failure(e: analyze::StepError, dir: &OutputDir) -> RunFailure {
    let m = Manifest::read(dir).ok().flatten().unwrap_or_default();
    match e {
        analyze::StepError::Interrupted { step, signal } => RunFailure::Interrupted {
            signal,
            points_done: m.points_done,
            points: m.points,
            dir: dir.root().to_path_buf(),
            step: Some(step),
        },
        e => RunFailure::Step { error: e, dir: dir.root().to_path_buf() },
    }
}

/// Does the steps due once the dataset is complete (nothing before); returns the Sobol'
/// indices of a `[sensitivity]` study, computed now or read back.
fn finish_steps(study: &Study, dir: &OutputDir, observer: &mut dyn RunObserver) -> Result<Vec<IndexRow>, RunFailure> {
    let m = Manifest::read(dir)?.unwrap_or_default();
    if !m.complete() {
        return Ok(Vec::new());
    }
    let due = m.steps_due();
    if !due.is_empty() {
        observer.note(&format!(
            "completing the dataset: the {} step{}",
            due.join(" and "),
            if due.len() > 1 { "s" } else { "" }
        ));
    }
    let done = analyze::run_steps(study, dir, false).map_err(|e| step_failure(e, dir))?;
    match done.indices {
        Some(rows) => Ok(rows),
        None if m.steps.contains_key(analyze::SENSITIVITY) => Ok(analyze::sensitivity::read_indices(study, dir)?),
        None => Ok(Vec::new()),
    }
}

#[allow(clippy::too_many_arguments)]
fn summary(
    dir: &OutputDir,
    opts: &RunOptions,
    study: &Study,
    computed: u64,
    kept: u64,
    m: &Manifest,
    elapsed: Duration,
    threads: usize,
    up_to_date: bool,
) -> RunSummary {
    RunSummary {
        dir: dir.clone(),
        shard: opts.shard,
        points: study.points(),
        computed,
        kept,
        status_counts: m.status_counts.clone(),
        points_done: m.points_done,
        elapsed,
        threads,
        up_to_date,
        indices: Vec::new(),
    }
}

fn mark_shard(dir: &OutputDir, shard: Shard, state: &str) -> Result<(), SinkError> {
    Manifest::update(dir, |m| {
        m.shards.insert(
            shard.to_string(),
            ShardRecord {
                state: state.into(),
                host: crate::sink::host_name(),
                pid: std::process::id(),
                started_unix: now_unix(),
                finished_unix: 0,
                threads: 0,
            },
        );
        Ok(())
    })
    .map(|_| ())
}

/// The keys every Parquet file of a study carries.
fn table_meta(study: &Study) -> TableMeta {
    TableMeta {
        study_text: study.text.clone(),
        study_hash: study.hash(),
        model: study.model.name().into(),
        method: method_description(study),
    }
}

/// The evaluation of a list of parts, generic over the study's model.
struct Evaluate<'a> {
    study: &'a Study,
    dir: &'a OutputDir,
    parts: &'a [Part],
    executor: &'a Executor,
    progress: &'a Progress,
    observer: &'a mut dyn RunObserver,
}

impl Evaluate<'_> {
    fn run(self) -> Result<(), RunFailure> {
        eval::with_model(self.study, self)
    }
}

impl ModelVisitor for Evaluate<'_> {
    type Output = Result<(), RunFailure>;

    fn visit<M: PointModel>(self, model: &M) -> Self::Output {
        let schema = self.study.table();
        let meta = table_meta(self.study);
        let dir = self.dir.clone();
        let on_part = Box::new(move |j: u64, record: PartRecord| {
            Manifest::update(&dir, |m| {
                m.parts_done.insert(j, record);
                m.steps_undone();
                Ok(())
            })
            .map(|_| ())
        });
        let mut sink = ParquetSink::new(self.dir.clone(), schema.clone(), meta, on_part)?;
        let grid = StudyPoints::new(self.study);
        let progress = self.progress;
        let observer = self.observer;
        let result = self.executor.run(
            model,
            Job { points: &grid, schema: &schema, parts: self.parts },
            &mut sink,
            progress,
            || observer.tick(progress.done.load(std::sync::atomic::Ordering::Relaxed)),
        );
        observer.tick(progress.done.load(std::sync::atomic::Ordering::Relaxed));
        observer.finish();
        if result.is_err() {
            sink.abandon();
        }
        match result {
            Err(RunError::Sink(e)) => Err(RunFailure::Sink(e)),
            other => Ok(other?),
        }
    }
}
