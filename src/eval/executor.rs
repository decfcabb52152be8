//! The one place that runs points in parallel. Chunks of consecutive points are claimed in
//! order by rayon workers, evaluated with a per-worker workspace, and handed to the sink on
//! the calling thread in point order (a small reorder window bounds memory), so that writing
//! stays off the compute threads and the files come out the same whatever the thread count.

use super::{Chunk, FrfRows, MAX_OUTPUTS, OK, PointModel, TableSchema};
use crate::points::{Part, PointSource};
use crate::sink::{ChunkEncoder, Sink, SinkError};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::{Condvar, Mutex};
use std::time::Duration;

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The sink failed (the message says which file and why).
    #[error(transparent)]
    Sink(#[from] SinkError),
    /// `--fail-fast`: a point failed.
    #[error("point {point} failed: {status} (stopped by --fail-fast; completed parts are kept)")]
    FailFast {
        /// The point.
        point: u64,
        /// Its status.
        status: String,
    },
    /// A signal asked the run to stop (see [`super::stop`]); completed parts are kept.
    #[error("interrupted by signal {signal}")]
    Interrupted {
        /// The signal number (2 for SIGINT, 15 for SIGTERM).
        signal: i32,
    },
    /// The thread pool could not be built.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads {
        /// Requested threads.
        threads: usize,
        /// rayon's message.
        message: String,
    },
}

/// Shared progress of a run, read by observers (the progress bar) while it runs.
#[derive(Debug, Default)]
pub struct Progress {
    /// Points evaluated so far.
    pub done: AtomicU64,
}

/// What to evaluate: some parts of a study's points, written with its table schema.
#[derive(Clone, Copy)]
pub struct Job<'a> {
    /// Where the study's points come from.
    pub points: &'a dyn PointSource,
    /// The columns to produce.
    pub schema: &'a TableSchema,
    /// The parts to evaluate, in order.
    pub parts: &'a [Part],
}

/// Runs chunks of a study on a rayon pool.
pub struct Executor {
    pool: rayon::ThreadPool,
    threads: usize,
    chunk: u64,
    fail_fast: bool,
}

/// Chunks claimed ahead of the writer, per worker.
const WINDOW_PER_THREAD: usize = 4;

impl Executor {
    /// An executor with `threads` workers (0: one per core) and chunks of `chunk` points.
    pub fn new(threads: usize, chunk: u64, fail_fast: bool) -> Result<Self, RunError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("ridestudy-{i}"))
            .build()
            .map_err(|e| RunError::Threads { threads, message: e.to_string() })?;
        let threads = pool.current_num_threads();
        Ok(Self { pool, threads, chunk: chunk.max(1), fail_fast })
    }

    /// Number of worker threads.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Evaluates `parts` of the grid with `model` and writes them to `sink`; `tick` is called
    /// on the calling thread a few times a second (for progress output). A stop request
    /// ([`super::stop`]) ends it early with [`RunError::Interrupted`]: no chunk is handed
    /// out any more, and each chunk in flight is dropped, unwritten, at its next point (an
    /// optimisation hears it at its next evaluation of the model, so a chunk of long
    /// optimisations stops as promptly as one of grid points); the chunks finished before it
    /// are written, and the sink then holds an unfinished part to abandon.
    pub fn run<M: PointModel, S: Sink>(
        &self,
        model: &M,
        job: Job<'_>,
        sink: &mut S,
        progress: &Progress,
        mut tick: impl FnMut(),
    ) -> Result<(), RunError> {
        let Job { points, schema, parts } = job;
        let chunks = ChunkList::new(parts, self.chunk);
        let next = AtomicU64::new(0);
        let abort = AtomicBool::new(false);
        let failure: Mutex<Option<(u64, String)>> = Mutex::new(None);
        let encode_error: Mutex<Option<SinkError>> = Mutex::new(None);
        let encoder = sink.encoder();
        let written = (Mutex::new(0u64), Condvar::new());
        let window = (self.threads * WINDOW_PER_THREAD) as u64;
        type Encoded<S> = <<S as Sink>::Encoder as ChunkEncoder>::Encoded;
        let (tx, rx) = mpsc::sync_channel::<(u64, Encoded<S>)>(self.threads * 2);
        let mut result = Ok(0);
        self.pool.in_place_scope(|scope| {
            for _ in 0..self.threads {
                let tx = tx.clone();
                let (next, abort, failure, written, chunks) = (&next, &abort, &failure, &written, &chunks);
                let (encoder, encode_error) = (&encoder, &encode_error);
                scope.spawn(move |_| {
                    let mut ws = model.workspace();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= chunks.len() || abort.load(Ordering::Relaxed) || super::stop::requested().is_some() {
                            break;
                        }
                        let mut w = written.0.lock().expect("window lock");
                        while i >= *w + window && !abort.load(Ordering::Relaxed) {
                            w = written.1.wait(w).expect("window lock");
                        }
                        drop(w);
                        let Some(chunk) = evaluate_chunk(model, points, schema, chunks.get(i), &mut ws) else {
                            break;
                        };
                        if self.fail_fast
                            && let Some(k) = chunk.status.iter().position(|s| s != OK)
                        {
                            failure
                                .lock()
                                .expect("failure lock")
                                .get_or_insert((chunk.points[k], chunk.status[k].to_string()));
                            abort.store(true, Ordering::Relaxed);
                            written.1.notify_all();
                            break;
                        }
                        let n = chunk.points.len() as u64;
                        let encoded = match encoder.encode(chunk) {
                            Ok(e) => e,
                            Err(e) => {
                                encode_error.lock().expect("error lock").get_or_insert(e);
                                abort.store(true, Ordering::Relaxed);
                                written.1.notify_all();
                                break;
                            }
                        };
                        progress.done.fetch_add(n, Ordering::Relaxed);
                        if tx.send((i, encoded)).is_err() {
                            break;
                        }
                    }
                });
            }
            drop(tx);
            result = self.write_in_order(&rx, sink, &written, &abort, &mut tick);
            if result.is_err() {
                abort.store(true, Ordering::Relaxed);
                written.1.notify_all();
            }
            drop(rx);
        });
        let written_chunks = result?;
        if let Some(e) = encode_error.into_inner().expect("error lock") {
            return Err(e.into());
        }
        match failure.into_inner().expect("failure lock") {
            Some((point, status)) => Err(RunError::FailFast { point, status }),
            // a stop that came after the last chunk was written interrupted nothing
            None => match super::stop::requested() {
                Some(signal) if written_chunks < chunks.len() => Err(RunError::Interrupted { signal }),
                _ => Ok(()),
            },
        }
    }

    fn write_in_order<S: Sink>(
        &self,
        rx: &mpsc::Receiver<(u64, <S::Encoder as ChunkEncoder>::Encoded)>,
        sink: &mut S,
        written: &(Mutex<u64>, Condvar),
        abort: &AtomicBool,
        tick: &mut dyn FnMut(),
    ) -> Result<u64, RunError> {
        let mut pending = BTreeMap::new();
        let mut next_out = 0u64;
        loop {
            match rx.recv_timeout(Duration::from_millis(200)) {
                Ok((i, chunk)) => {
                    pending.insert(i, chunk);
                    while let Some(chunk) = pending.remove(&next_out) {
                        if abort.load(Ordering::Relaxed) {
                            return Ok(next_out);
                        }
                        sink.write(chunk)?;
                        next_out += 1;
                        *written.0.lock().expect("window lock") = next_out;
                        written.1.notify_all();
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => return Ok(next_out),
            }
            tick();
        }
    }
}

/// The chunks of a list of parts, addressed by a global index without materialising them.
struct ChunkList<'a> {
    parts: &'a [Part],
    /// First global chunk index of each part, plus the total at the end.
    offsets: Vec<u64>,
    chunk: u64,
}

/// One chunk: points `start..end` of `part`.
struct ChunkSpec {
    part: u64,
    start: u64,
    end: u64,
    last: bool,
}

impl<'a> ChunkList<'a> {
    fn new(parts: &'a [Part], chunk: u64) -> Self {
        let mut offsets = Vec::with_capacity(parts.len() + 1);
        let mut total = 0;
        for p in parts {
            offsets.push(total);
            total += p.len().div_ceil(chunk);
        }
        offsets.push(total);
        Self { parts, offsets, chunk }
    }

    fn len(&self) -> u64 {
        *self.offsets.last().expect("sentinel")
    }

    fn get(&self, i: u64) -> ChunkSpec {
        let p = self.offsets.partition_point(|&o| o <= i) - 1;
        let part = self.parts[p];
        let start = part.start + (i - self.offsets[p]) * self.chunk;
        let end = (start + self.chunk).min(part.end);
        ChunkSpec { part: part.index, start, end, last: end == part.end }
    }
}

/// The rows of one chunk; `None` when a stop request came before its last point was done
/// (the point in flight may have been abandoned half way, so no row of the chunk is kept).
fn evaluate_chunk<M: PointModel>(
    model: &M,
    source: &dyn PointSource,
    schema: &TableSchema,
    spec: ChunkSpec,
    ws: &mut M::Workspace,
) -> Option<Chunk> {
    let n = (spec.end - spec.start) as usize;
    let mut columns: Vec<Vec<f64>> = (0..schema.fields.len()).map(|_| Vec::with_capacity(n)).collect();
    let mut points = Vec::with_capacity(n);
    let mut status = Vec::with_capacity(n);
    let mut frf = schema.frf.as_ref().map(|f| FrfRows { columns: vec![Vec::new(); f.len()], ..FrfRows::default() });
    let mut out = [f64::NAN; MAX_OUTPUTS];
    let mut cursor = source.walk(spec.start);
    for point in spec.start..spec.end {
        let mut values = *cursor.values();
        cursor.advance();
        out.fill(f64::NAN);
        let mut st = model.evaluate_at(point, &mut values, ws, &mut out);
        if super::stop::requested().is_some() {
            return None;
        }
        if st.is_ok()
            && let Some(&c) = schema.outputs.iter().find(|&&c| out[c].is_nan())
        {
            // Never a silent NaN: a point whose requested output is not a number says so.
            st =
                Err(Cow::Owned(format!("undefined: `{}` is not a number for these parameters", schema.output_name(c))));
        }
        for (col, &i) in columns.iter_mut().zip(&schema.inputs) {
            col.push(values[i]);
        }
        for (col, &c) in columns[schema.inputs.len()..].iter_mut().zip(&schema.outputs) {
            col.push(out[c]);
        }
        let extra = schema.inputs.len() + schema.outputs.len();
        if !schema.feasible.is_empty() {
            let feasible = st.is_ok() && schema.feasible.iter().all(|b| b.holds(&values, &out));
            columns[extra].push(if feasible { 1.0 } else { 0.0 });
        }
        if schema.pareto {
            // null until every row of its group is known
            columns[schema.fields.len() - 1].push(f64::NAN);
        }
        if let Some(rows) = frf.as_mut() {
            model.frf(point, &values, ws, rows);
        }
        points.push(point);
        status.push(st.err().unwrap_or(Cow::Borrowed(OK)));
    }
    Some(Chunk { part: spec.part, last_in_part: spec.last, points, status, columns, frf })
}
