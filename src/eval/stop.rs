//! A request to stop a run early, made from a signal handler (Ctrl-C, SIGTERM from Slurm's
//! pre-emption or `kill`): the executor stops handing out chunks, the chunks in flight are
//! dropped unwritten at their next point (an optimisation hears it at its next evaluation of
//! the model and abandons its row), the part being written is dropped and the run ends with
//! [`RunError::Interrupted`](super::RunError::Interrupted), its completed parts kept for
//! `--resume`. One relaxed load of [`requested`] is all a check costs.

use std::sync::atomic::{AtomicI32, Ordering};

/// The signal that asked for the stop; 0 while none did.
static REQUESTED: AtomicI32 = AtomicI32::new(0);

/// Asks the running study to stop, because of `signal`; returns whether a stop had been
/// asked already. Async-signal-safe (one lock-free atomic swap), so a signal handler may
/// call it.
pub fn request(signal: i32) -> bool {
    REQUESTED.swap(signal, Ordering::SeqCst) != 0
}

/// The signal that asked for a stop, if one did.
pub fn requested() -> Option<i32> {
    match REQUESTED.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}
