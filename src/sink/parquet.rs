//! The Parquet sink. Each part is written to `.ridestudy/tmp/` with polars' batched writer,
//! one row group per chunk, then fsynced and renamed into `results/` (and `frf/`), so a
//! reader never sees a half-written file at a final name and a crash loses only the parts
//! in flight. Units go into the Arrow field metadata (key `unit`), the study text, its hash
//! and the ridestudy version into the file metadata.

use super::dir::sync_dir;
use super::{OutputDir, PartRecord, Sink, SinkError};
use crate::eval::{Chunk, Field, FrfRows, Layout};
use crate::schema::Kind;
use polars::io::parquet::write::{
    BatchedWriter, KeyValueMetadata, ParquetCompression, ParquetWriter, StatisticsOptions,
};
use polars::prelude::*;
use polars_buffer::Buffer;
use polars_parquet::write::{Encoding, ParquetType, Version, WriteOptions, ZstdLevel, row_group_iter};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// What every file of a study carries in its metadata.
#[derive(Clone, Debug)]
pub struct TableMeta {
    /// The study file's text.
    pub study_text: String,
    /// The study hash.
    pub study_hash: String,
    /// Model name.
    pub model: String,
    /// How the road statistics were computed, for the record.
    pub method: String,
}

/// A file handle shared with polars' writer, so that it can be flushed and fsynced after the
/// writer is done with it.
#[derive(Clone)]
struct Shared(Arc<Mutex<BufWriter<File>>>);

impl Write for Shared {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.lock().expect("file lock").write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0.lock().expect("file lock").flush()
    }
}

/// Compression of every page: zstd at level 1, nearly the size of the default level at a
/// fraction of its cost.
fn compression() -> ParquetCompression {
    ParquetCompression::Zstd(ZstdLevel::try_new(1).ok())
}

/// One table file being written.
struct OpenTable {
    writer: BatchedWriter<Shared>,
    file: Shared,
    tmp: PathBuf,
    dest: PathBuf,
    /// The Parquet type of each column, for the row-group serialiser.
    types: Vec<ParquetType>,
    /// The encoding tried for each column: dictionary for the label columns (status, class,
    /// comfort), plain for the numbers. polars would otherwise estimate every column's
    /// cardinality chunk after chunk (15 % of a quarter-car run), and zstd removes the
    /// repetition of constant inputs as well (measured: the same file size).
    encodings: Buffer<Vec<Encoding>>,
}

impl OpenTable {
    /// Encodes and writes one chunk as a row group.
    fn write(&mut self, df: &DataFrame) -> Result<(), SinkError> {
        let options = WriteOptions {
            statistics: StatisticsOptions::default(),
            version: Version::V1,
            compression: compression().into(),
            data_page_size: None,
        };
        for batch in df.iter_chunks(CompatLevel::newest(), false) {
            let group = row_group_iter(batch, self.encodings.clone(), self.types.clone(), options);
            self.writer.write_row_groups(vec![group]).map_err(|e| parquet_error(&self.tmp, e))?;
        }
        Ok(())
    }
}

/// Writes a study's chunks as Parquet parts.
pub struct ParquetSink {
    dir: OutputDir,
    layout: Layout,
    meta: TableMeta,
    results: Option<OpenTable>,
    frf: Option<OpenTable>,
    counts: PartRecord,
    on_part: Box<dyn FnMut(u64, PartRecord) -> Result<(), SinkError>>,
}

impl ParquetSink {
    /// A sink into `dir` with the study's layout; `on_part` is told of every part that
    /// reached its final name, with its status counts.
    pub fn new(
        dir: OutputDir,
        layout: Layout,
        meta: TableMeta,
        on_part: Box<dyn FnMut(u64, PartRecord) -> Result<(), SinkError>>,
    ) -> Result<Self, SinkError> {
        dir.create()?;
        if layout.frf.is_some() {
            std::fs::create_dir_all(dir.frf()).map_err(SinkError::io("cannot create", dir.frf()))?;
        }
        Ok(Self { dir, layout, meta, results: None, frf: None, counts: PartRecord::default(), on_part })
    }

    fn open(
        &self,
        table: &Path,
        part: u64,
        df: &DataFrame,
        fields: &[(String, &'static str)],
        dictionary: &[usize],
    ) -> Result<OpenTable, SinkError> {
        let dest = OutputDir::part_file(table, part);
        let tmp = self.dir.private().join("tmp").join(format!(
            "{}-part-{part:05}.{}.tmp",
            table.file_name().unwrap_or_default().to_string_lossy(),
            std::process::id()
        ));
        let file = File::create(&tmp).map_err(SinkError::io("cannot create", &tmp))?;
        let shared = Shared(Arc::new(Mutex::new(BufWriter::with_capacity(1 << 20, file))));
        let kv = self.key_values(df, fields, &tmp)?;
        let mut writer = ParquetWriter::new(shared.clone())
            .with_compression(compression())
            .with_statistics(StatisticsOptions::default())
            .set_parallel(false)
            .with_key_value_metadata(Some(KeyValueMetadata::from_static(kv)))
            .batched(df.schema())
            .map_err(|e| parquet_error(&tmp, e))?;
        let types = writer.parquet_schema().fields().to_vec();
        let encodings: Vec<Vec<Encoding>> = (0..types.len())
            .map(|i| vec![if dictionary.contains(&i) { Encoding::RleDictionary } else { Encoding::Plain }])
            .collect();
        let encodings = Buffer::from(encodings);
        Ok(OpenTable { writer, file: shared, tmp, dest, types, encodings })
    }

    /// File metadata: an Arrow schema with the units as field metadata, and the study.
    fn key_values(
        &self,
        df: &DataFrame,
        fields: &[(String, &'static str)],
        path: &Path,
    ) -> Result<Vec<(String, String)>, SinkError> {
        let mut schema = df.schema().to_arrow(CompatLevel::newest());
        for (name, unit) in fields {
            if let Some(field) = schema.get_mut(name.as_str()) {
                let mut md = BTreeMap::new();
                md.insert(PlSmallStr::from("unit"), PlSmallStr::from(*unit));
                *field = field.clone().with_metadata(md);
            }
        }
        let arrow = polars_parquet::write::schema_to_metadata_key(&schema);
        let Some(value) = arrow.value else {
            return Err(SinkError::Parquet { path: path.to_path_buf(), message: "no Arrow schema".into() });
        };
        Ok(vec![
            (arrow.key, value),
            ("ridestudy.version".into(), env!("CARGO_PKG_VERSION").into()),
            ("ridestudy.model".into(), self.meta.model.clone()),
            ("ridestudy.study_hash".into(), self.meta.study_hash.clone()),
            ("ridestudy.method".into(), self.meta.method.clone()),
            ("ridestudy.study".into(), self.meta.study_text.clone()),
        ])
    }

    fn finish(table: OpenTable) -> Result<(), SinkError> {
        table.writer.finish().map_err(|e| parquet_error(&table.tmp, e))?;
        drop(table.writer);
        let buf = Arc::try_unwrap(table.file.0)
            .map_err(|_| SinkError::Parquet { path: table.tmp.clone(), message: "file still shared".into() })?;
        let file = buf
            .into_inner()
            .expect("unpoisoned")
            .into_inner()
            .map_err(|e| SinkError::io("cannot flush", &table.tmp)(e.into_error()))?;
        file.sync_all().map_err(SinkError::io("cannot sync", &table.tmp))?;
        std::fs::rename(&table.tmp, &table.dest).map_err(SinkError::io("cannot rename into place", &table.dest))?;
        sync_dir(table.dest.parent().unwrap_or(Path::new(".")));
        Ok(())
    }

    /// Removes the files of an unfinished part (after a failure).
    pub fn abandon(&mut self) {
        for table in [self.results.take(), self.frf.take()].into_iter().flatten() {
            drop(table.writer);
            let _ = std::fs::remove_file(&table.tmp);
        }
    }
}

impl Sink for ParquetSink {
    fn write(&mut self, chunk: Chunk) -> Result<(), SinkError> {
        let part = chunk.part;
        let last = chunk.last_in_part;
        for status in &chunk.status {
            *self.counts.status.entry(status.to_string()).or_default() += 1;
        }
        self.counts.rows += chunk.points.len() as u64;
        let df = results_frame(&self.layout.fields, chunk.points, &chunk.status, chunk.columns)
            .map_err(|e| parquet_error(self.dir.results().as_path(), e))?;
        if self.results.is_none() {
            let units = units(&self.layout.fields, &[("point", ""), ("status", "")]);
            let labels = self
                .layout
                .fields
                .iter()
                .enumerate()
                .filter(|(_, f)| matches!(f.kind, Kind::Label(_)))
                .map(|(j, _)| 2 + j);
            let dictionary: Vec<usize> = std::iter::once(1).chain(labels).collect();
            self.results = Some(self.open(&self.dir.results(), part, &df, &units, &dictionary)?);
        }
        self.results.as_mut().expect("opened").write(&df)?;
        if let (Some(fields), Some(rows)) = (self.layout.frf.clone(), chunk.frf) {
            let df = frf_frame(&fields, rows).map_err(|e| parquet_error(self.dir.frf().as_path(), e))?;
            if self.frf.is_none() {
                let units = units(&fields, &[("point", ""), ("f", "Hz")]);
                self.frf = Some(self.open(&self.dir.frf(), part, &df, &units, &[])?);
            }
            self.frf.as_mut().expect("opened").write(&df)?;
        }
        if last {
            if let Some(t) = self.frf.take() {
                Self::finish(t)?;
            }
            Self::finish(self.results.take().expect("opened"))?;
            (self.on_part)(part, std::mem::take(&mut self.counts))?;
        }
        Ok(())
    }
}

fn units(fields: &[Field], leading: &[(&str, &'static str)]) -> Vec<(String, &'static str)> {
    leading
        .iter()
        .map(|(n, u)| (n.to_string(), *u))
        .chain(fields.iter().map(|f| (f.name.to_string(), f.unit)))
        .collect()
}

fn parquet_error(path: &Path, e: PolarsError) -> SinkError {
    SinkError::Parquet { path: path.to_path_buf(), message: e.to_string() }
}

/// A column of typed values from the engine's f64 encoding (NaN is null for booleans,
/// integers and labels).
fn column(field: &Field, values: Vec<f64>) -> Column {
    let name = PlSmallStr::from(field.name);
    match field.kind {
        Kind::F64 => Float64Chunked::from_vec(name, values).into_series().into_column(),
        Kind::Bool => {
            BooleanChunked::from_iter_options(name, values.iter().map(|v| (!v.is_nan()).then_some(*v != 0.0)))
                .into_series()
                .into_column()
        }
        Kind::U32 => UInt32Chunked::from_iter_options(name, values.iter().map(|v| (!v.is_nan()).then_some(*v as u32)))
            .into_series()
            .into_column(),
        Kind::Label(labels) => {
            StringChunked::from_iter_options(name, values.iter().map(|v| (!v.is_nan()).then(|| labels[*v as usize])))
                .into_series()
                .into_column()
        }
    }
}

fn results_frame(
    fields: &[Field],
    points: Vec<u64>,
    status: &[std::borrow::Cow<'static, str>],
    columns: Vec<Vec<f64>>,
) -> PolarsResult<DataFrame> {
    let n = points.len();
    let mut cols = Vec::with_capacity(columns.len() + 2);
    cols.push(UInt64Chunked::from_vec("point".into(), points).into_series().into_column());
    cols.push(
        StringChunked::from_iter_values("status".into(), status.iter().map(|s| s.as_ref())).into_series().into_column(),
    );
    cols.extend(fields.iter().zip(columns).map(|(f, v)| column(f, v)));
    DataFrame::new(n, cols)
}

fn frf_frame(fields: &[Field], rows: FrfRows) -> PolarsResult<DataFrame> {
    let n = rows.points.len();
    let mut cols = Vec::with_capacity(rows.columns.len() + 2);
    cols.push(UInt64Chunked::from_vec("point".into(), rows.points).into_series().into_column());
    cols.push(Float64Chunked::from_vec("f".into(), rows.f).into_series().into_column());
    cols.extend(fields.iter().zip(rows.columns).map(|(f, v)| column(f, v)));
    DataFrame::new(n, cols)
}

/// Reads the `point` column of a part file.
pub fn read_points(path: &Path) -> Result<Vec<u64>, SinkError> {
    let file = File::open(path).map_err(SinkError::io("cannot open", path))?;
    let df = ParquetReader::new(file)
        .with_columns(Some(vec!["point".into()]))
        .finish()
        .map_err(|e| parquet_error(path, e))?;
    let points = df.column("point").and_then(|c| c.u64().cloned()).map_err(|e| parquet_error(path, e))?;
    Ok(points.into_no_null_iter().collect())
}

/// Reads the `status` column of a part file.
pub fn read_statuses(path: &Path) -> Result<Vec<String>, SinkError> {
    let file = File::open(path).map_err(SinkError::io("cannot open", path))?;
    let df = ParquetReader::new(file)
        .with_columns(Some(vec!["status".into()]))
        .finish()
        .map_err(|e| parquet_error(path, e))?;
    let status = df.column("status").and_then(|c| c.str().cloned()).map_err(|e| parquet_error(path, e))?;
    Ok(status.iter().map(|s| s.unwrap_or("").to_string()).collect())
}
