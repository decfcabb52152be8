//! A run: one study (or one shard of it) into its output folder, end to end. It takes the
//! shard's lock, reconciles what the folder already holds (refusing another study's results
//! unless forced), evaluates the parts still missing, and records each completed part in the
//! manifest as it lands, so that an interrupted run resumes where it stopped.

pub mod analyze;
mod estimate;
mod preview;
mod status;
mod summary;

pub use estimate::{Estimate, estimate};
pub use preview::{StatusPreview, preview_points, preview_statuses};
pub use status::{DatasetStatus, dataset_status};
pub use summary::{SUMMARY_ROWS, SummaryTable, format_number, indices_table, summary_table};

use crate::eval::{self, Executor, Job, ModelVisitor, PointModel, Progress, RunError};
use crate::points::{Part, Parts, Shard, StudyPoints};
use crate::sink::now_unix;
use crate::sink::{Manifest, OutputDir, ParquetSink, PartRecord, RunLock, ShardRecord, SinkError, TableMeta};
use crate::study::{Band, Method, Study};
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
        "interrupted by {}: {points_done} of {points} points are in {} (the parts in flight were dropped)",
        signal_name(*signal),
        dir.display()
    )]
    Interrupted {
        /// The signal number.
        signal: i32,
        /// Points in the folder.
        points_done: u64,
        /// Points in the study.
        points: u64,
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
        "{} s on {road} with {events} event(s), statistics over [{}, {}] s; Dormand-Prince 5(4) landing on every road kink and force switch, each point integrated twice a decade of tolerance apart and ok when the two agree to rtol {:e} (RMS, VDV), 1e-3 (extremes, MTVV, crest factors) and 1 ms (times); tyre lift-off {}",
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
    let lock = RunLock::acquire(&dir, opts.shard)?;
    if let Some(holder) = &lock.stale {
        observer.note(&format!("cleared a stale lock left by a run that ended without releasing it ({holder})"));
    }
    let parts = Parts::new(study.points(), max_part_points(study));
    let existing = reconcile(study, &dir, &parts, opts)?;
    let shard_parts: Vec<Part> = parts.of_shard(opts.shard).collect();
    let todo: Vec<Part> = shard_parts.iter().copied().filter(|p| !existing.contains_key(&p.index)).collect();
    let kept: u64 = shard_parts.iter().filter(|p| existing.contains_key(&p.index)).map(Part::len).sum();
    let started = Instant::now();
    if todo.is_empty() && !shard_parts.is_empty() && !opts.resume && !opts.force && kept > 0 {
        let m = Manifest::read(&dir)?.unwrap_or_default();
        // the indices depend on [sensitivity]'s outputs and bootstrap, which the rows do not:
        // recomputed, so that they always answer the study as written
        let indices =
            if m.points_done == study.points() { analyze::sensitivity::compute(study, &dir)? } else { Vec::new() };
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
    remove_stale_temporaries(&dir, &todo);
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
    let manifest = Manifest::update(&dir, |m| {
        if let Some(s) = m.shards.get_mut(&opts.shard.to_string()) {
            s.state = state.into();
            s.finished_unix = now_unix();
        }
        Ok(())
    })?;
    if let Some(signal) = interrupted {
        let (points_done, points) = (manifest.points_done, study.points());
        return Err(RunFailure::Interrupted { signal, points_done, points, dir: dir.root().to_path_buf() });
    }
    outcome?;
    // the run that completes the dataset fills in what needs every row
    let complete = manifest.points_done == study.points();
    let manifest = if study.output.pareto.is_some() && complete {
        analyze::pareto_column(study, &dir)?;
        Manifest::read(&dir)?.unwrap_or(manifest)
    } else {
        manifest
    };
    let indices = if complete { analyze::sensitivity::compute(study, &dir)? } else { Vec::new() };
    drop(lock);
    let summary = summary(&dir, opts, study, computed, kept, &manifest, started.elapsed(), executor.threads(), false);
    Ok(RunSummary { indices, ..summary })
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

/// Brings the manifest in line with the part files and checks that the folder belongs to
/// this study; returns the parts present at their final names.
fn reconcile(
    study: &Study,
    dir: &OutputDir,
    parts: &Parts,
    opts: &RunOptions,
) -> Result<BTreeMap<u64, PartRecord>, RunFailure> {
    let hash = study.hash();
    if let Some(m) = Manifest::read(dir)? {
        let same = m.study_hash == hash && m.ridestudy == env!("CARGO_PKG_VERSION") && m.part_size == parts.size();
        if !same && !opts.force {
            let what = if m.study_hash != hash {
                "a different study (or different settings of it)"
            } else {
                "another ridestudy version"
            };
            return Err(RunFailure::Refused(format!(
                "{} holds results of {what} (manifest hash {}, this study {hash}); use --force to replace them, or --out to write elsewhere",
                dir.root().display(),
                m.study_hash
            )));
        }
        if !same {
            dir.clear()?;
        }
    } else if !DirIsEmpty::check(dir) && !opts.force {
        return Err(RunFailure::Refused(format!(
            "{} holds part files but no manifest; use --force to replace them, or --out to write elsewhere",
            dir.root().display()
        )));
    }
    if opts.force && !opts.resume {
        dir.clear()?;
    }
    let present = present_parts(study, dir, parts);
    let mut records = BTreeMap::new();
    let m = Manifest::update(dir, |m| {
        m.ridestudy = env!("CARGO_PKG_VERSION").into();
        m.study = study.name.clone();
        m.model = study.model.name().into();
        m.study_hash = hash.clone();
        m.points = study.points();
        m.part_size = parts.size();
        m.parts = parts.count();
        m.frf = study.output.frf.is_some();
        m.parts_done.retain(|j, _| present.contains(j));
        for &j in &present {
            if let std::collections::btree_map::Entry::Vacant(e) = m.parts_done.entry(j) {
                e.insert(count_statuses(dir, j)?);
            }
        }
        Ok(())
    })?;
    for (j, r) in m.parts_done {
        records.insert(j, r);
    }
    Ok(records)
}

struct DirIsEmpty;

impl DirIsEmpty {
    fn check(dir: &OutputDir) -> bool {
        OutputDir::parts_present(&dir.results()).is_empty()
    }
}

/// Parts complete at their final names (results, and the frequency responses when asked for).
fn present_parts(study: &Study, dir: &OutputDir, parts: &Parts) -> Vec<u64> {
    let results = OutputDir::parts_present(&dir.results());
    // a history exists for the chosen points only, and is finished before its part's results
    let frf = study.output.frf.is_some().then(|| OutputDir::parts_present(&dir.frf()));
    results
        .into_iter()
        .filter(|j| *j < parts.count() && frf.as_ref().is_none_or(|f| f.binary_search(j).is_ok()))
        .collect()
}

/// Status counts of a part file that is not in the manifest (its run died between the
/// rename and the manifest update).
fn count_statuses(dir: &OutputDir, j: u64) -> Result<PartRecord, SinkError> {
    let path = OutputDir::part_file(&dir.results(), j);
    let statuses = crate::sink::read_statuses(&path)?;
    let mut record = PartRecord::default();
    for s in statuses {
        record.rows += 1;
        *record.status.entry(s).or_default() += 1;
    }
    Ok(record)
}

fn remove_stale_temporaries(dir: &OutputDir, todo: &[Part]) {
    let tmp = dir.private().join("tmp");
    let Ok(entries) = std::fs::read_dir(&tmp) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let part = name.split("-part-").nth(1).and_then(|r| r.split('.').next()).and_then(|n| n.parse::<u64>().ok());
        if part.is_some_and(|j| todo.iter().any(|p| p.index == j)) {
            let _ = std::fs::remove_file(entry.path());
        }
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
