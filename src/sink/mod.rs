//! Table sinks: where evaluated chunks go. [`ParquetSink`] streams each part of a study into
//! a Parquet file (one row group per chunk) that appears at its final name only when complete;
//! [`OutputDir`] owns the folder layout, [`Manifest`] the record of what is done, and
//! [`RunLock`] keeps two runs of the same shard apart.

mod dir;
mod lock;
mod manifest;
mod parquet;
pub mod verify;

pub use dir::OutputDir;
pub use lock::{LockError, RunLock};
pub use manifest::{FileRecord, Manifest, PartRecord, ShardRecord, StepRecord, host_name, local_time, now_unix};
pub(crate) use parquet::read_error;
pub use parquet::{EncodedChunk, ParquetSink, TableEncoder, TableMeta, read_points, read_statuses};

use crate::table::Chunk;
use std::path::PathBuf;

/// Why a sink could not write.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SinkError {
    /// A file operation failed (a full disk, a read-only folder, …).
    #[error("{action} {path}: {cause}")]
    Io {
        /// What was being done.
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// polars could not encode, write or read a table.
    #[error("{action} {path}: {message}")]
    Parquet {
        /// "writing" or "reading".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// polars' message.
        message: String,
    },
    /// The manifest is unreadable or belongs to another study.
    #[error("{0}")]
    Manifest(String),
    /// The folder holds files the manifest does not vouch for, or misses some it lists.
    #[error("{0}")]
    Damaged(String),
}

impl SinkError {
    pub(crate) fn io(action: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> SinkError {
        let path = path.into();
        move |cause| SinkError::Io { action, path, cause }
    }
}

/// Turns evaluated chunks into what a sink writes, on the worker threads (so that the
/// costly part of writing, encoding and compression, runs in parallel).
pub trait ChunkEncoder: Clone + Send + Sync {
    /// The encoded form of a chunk.
    type Encoded: Send;
    /// Encodes one chunk.
    fn encode(&self, chunk: Chunk) -> Result<Self::Encoded, SinkError>;
}

/// Receives a study's encoded chunks in point order, on one thread.
pub trait Sink {
    /// The encoder the workers use for this sink.
    type Encoder: ChunkEncoder;
    /// A copy of the encoder for the workers.
    fn encoder(&self) -> Self::Encoder;
    /// Takes one encoded chunk.
    fn write(&mut self, chunk: <Self::Encoder as ChunkEncoder>::Encoded) -> Result<(), SinkError>;
}
