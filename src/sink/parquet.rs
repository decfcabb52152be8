//! The Parquet sink. Chunks are encoded and compressed into Parquet pages on the worker
//! threads ([`TableEncoder`]); the writer thread only appends the pages of each chunk as one
//! row group to a file in `.ridestudy/tmp/`, and when the part is complete fsyncs it and
//! renames it into `results/` (and `frf/`). A reader never sees a half-written file at a final
//! name, a crash loses only the parts in flight, and the encoding work scales with the
//! workers. Units go into the Arrow field metadata (key `unit`) and, all columns together,
//! into the file metadata's `ridestudy.units`, beside the study text, its hash and the
//! ridestudy version.

use super::dir::sync_dir;
use super::{ChunkEncoder, FileRecord, OutputDir, PartRecord, Sink, SinkError};
use crate::table::Kind;
use crate::table::{Chunk, Field, FrfRows, TableSchema};
use polars::prelude::*;
use polars_parquet::write::{
    CompressedPage, CompressionOptions, Compressor, DynIter, DynStreamingIterator, Encoding, FileWriter, ParquetType,
    StatisticsOptions, Version, WriteOptions, array_to_columns, fallible_streaming_iterator, to_parquet_schema,
};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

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

/// How one column is stored.
#[derive(Clone, Copy, Debug)]
struct ColumnFormat {
    encoding: Encoding,
    compression: CompressionOptions,
    /// Whether its pages carry min/max statistics (which end up in the row-group metadata).
    statistics: bool,
}

/// The format of one table (results or frequency responses), shared by the workers.
#[derive(Clone, Debug)]
struct TableFormat {
    schema: Arc<ArrowSchema>,
    types: Arc<Vec<ParquetType>>,
    columns: Arc<Vec<ColumnFormat>>,
}

/// Options of one column's pages. Statistics (min/max, null count) are kept for `point` and
/// the inputs, so that readers can skip row groups when they filter on them; the computed
/// outputs go without (their min/max cost a tenth of a cheap run).
fn write_options(compression: CompressionOptions, statistics: bool) -> WriteOptions {
    let statistics = if statistics { StatisticsOptions::default() } else { StatisticsOptions::empty() };
    WriteOptions { statistics, version: Version::V1, compression, data_page_size: None }
}

impl TableFormat {
    /// The format of a table whose first columns are `leading` (name, unit) and then
    /// `fields`. Labels (status, class, comfort) are dictionary-encoded, everything is
    /// compressed with LZ4 (raw): on the W1 benchmark 30 MB per million rows, against 25 MB
    /// with zstd everywhere, which took a third of the run's time (zstd allocates a context
    /// per page).
    fn new(leading: &[(&str, &'static str)], fields: &[Field], inputs: usize) -> Result<Self, SinkError> {
        // The second leading column is the status (a string) or, in the frequency-response
        // table, the frequency f (a float).
        let second = (leading[1].0 != "status").then(Vec::new);
        let empty = frame(leading, fields, Vec::new(), &[], vec![Vec::new(); fields.len()], second)
            .map_err(|e| SinkError::Parquet { action: "writing", path: PathBuf::new(), message: e.to_string() })?;
        let mut schema = empty.schema().to_arrow(CompatLevel::newest());
        let units = leading.iter().map(|(n, u)| (*n, *u)).chain(fields.iter().map(|f| (f.name, f.unit)));
        for (name, unit) in units {
            if let Some(field) = schema.get_mut(name) {
                let mut md = BTreeMap::new();
                md.insert(PlSmallStr::from("unit"), PlSmallStr::from(unit));
                *field = field.clone().with_metadata(md);
            }
        }
        let types = to_parquet_schema(&schema)
            .map_err(|e| SinkError::Parquet { action: "writing", path: PathBuf::new(), message: e.to_string() })?
            .fields()
            .to_vec();
        let lz4 = CompressionOptions::Lz4Raw;
        let mut columns = Vec::with_capacity(types.len());
        for (i, (_, field)) in schema.iter().enumerate() {
            let label =
                matches!(field.dtype(), ArrowDataType::Utf8View | ArrowDataType::LargeUtf8 | ArrowDataType::Utf8);
            let format = if label {
                ColumnFormat { encoding: Encoding::RleDictionary, compression: lz4, statistics: true }
            } else {
                ColumnFormat { encoding: Encoding::Plain, compression: lz4, statistics: i < leading.len() + inputs }
            };
            columns.push(format);
        }
        Ok(Self { schema: Arc::new(schema), types: Arc::new(types), columns: Arc::new(columns) })
    }

    /// Encodes and compresses a frame into the pages of one row group.
    fn encode(&self, df: &DataFrame) -> PolarsResult<Vec<Vec<CompressedPage>>> {
        let mut pages = Vec::with_capacity(self.types.len());
        for batch in df.iter_chunks(CompatLevel::newest(), false) {
            for ((array, type_), format) in
                batch.into_arrays().into_iter().zip(self.types.iter()).zip(self.columns.iter())
            {
                let options = write_options(format.compression, format.statistics);
                for column in array_to_columns(array, type_.clone(), options, &[format.encoding])? {
                    let compressed = Compressor::new_from_vec(
                        column.map(|r| {
                            r.map_err(|e| polars_parquet::parquet::error::ParquetError::OutOfSpec(e.to_string()))
                        }),
                        format.compression,
                        Vec::new(),
                    )
                    .collect::<Result<Vec<_>, _>>()?;
                    pages.push(compressed);
                }
            }
        }
        Ok(pages)
    }
}

/// A chunk encoded on a worker: its part, its rows, its status counts and its pages.
pub struct EncodedChunk {
    part: u64,
    last_in_part: bool,
    rows: u64,
    status: BTreeMap<String, u64>,
    results: Vec<Vec<CompressedPage>>,
    frf: Option<(u64, Vec<Vec<CompressedPage>>)>,
}

impl EncodedChunk {
    /// Bytes of compressed pages (for disk estimates).
    pub fn bytes(&self) -> usize {
        let page_size = |p: &CompressedPage| match p {
            CompressedPage::Data(d) => d.compressed_size(),
            CompressedPage::Dict(_) => 0, // the dictionaries of the label columns: a few bytes
        };
        let size = |pages: &Vec<Vec<CompressedPage>>| pages.iter().flatten().map(page_size).sum::<usize>();
        size(&self.results) + self.frf.as_ref().map_or(0, |(_, p)| size(p))
    }
}

/// Encodes chunks into Parquet pages; cheap to clone, shared by the workers.
#[derive(Clone, Debug)]
pub struct TableEncoder {
    schema: Arc<TableSchema>,
    results: TableFormat,
    frf: Option<TableFormat>,
}

impl TableEncoder {
    /// The encoder of a study's table schema.
    pub fn new(schema: &TableSchema) -> Result<Self, SinkError> {
        let results = TableFormat::new(&[("point", ""), ("status", "")], &schema.fields, schema.inputs.len())?;
        let frf = match &schema.frf {
            Some(fields) => Some(TableFormat::new(&[("point", ""), schema.second.key], fields, 0)?),
            None => None,
        };
        Ok(Self { schema: Arc::new(schema.clone()), results, frf })
    }
}

impl ChunkEncoder for TableEncoder {
    type Encoded = EncodedChunk;

    fn encode(&self, chunk: Chunk) -> Result<EncodedChunk, SinkError> {
        let err = |e: PolarsError| SinkError::Parquet {
            action: "writing",
            path: PathBuf::from("(encoding a chunk)"),
            message: e.to_string(),
        };
        // Counted by reference, so that no row allocates.
        let mut counts: BTreeMap<&str, u64> = BTreeMap::new();
        for s in &chunk.status {
            *counts.entry(s.as_ref()).or_default() += 1;
        }
        let status: BTreeMap<String, u64> = counts.into_iter().map(|(s, n)| (s.to_string(), n)).collect();
        let rows = chunk.points.len() as u64;
        let leading = [("point", ""), ("status", "")];
        let df = frame(&leading, &self.schema.fields, chunk.points, &chunk.status, chunk.columns, None).map_err(err)?;
        let results = self.results.encode(&df).map_err(err)?;
        let frf = match (&self.frf, &self.schema.frf, chunk.frf) {
            (Some(format), Some(fields), Some(rows)) => {
                let n = rows.points.len() as u64;
                let df = frf_frame(fields, self.schema.second.key, rows).map_err(err)?;
                Some((n, format.encode(&df).map_err(err)?))
            }
            _ => None,
        };
        Ok(EncodedChunk { part: chunk.part, last_in_part: chunk.last_in_part, rows, status, results, frf })
    }
}

/// A file being written, hashed as it goes: its record costs no second read.
struct Hashing {
    file: File,
    hasher: xxhash_rust::xxh3::Xxh3,
    bytes: u64,
}

impl std::io::Write for Hashing {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.hasher.update(&buf[..n]);
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// The hex form of a content hash, as the manifest records it.
pub(crate) fn hex(hash: u64) -> String {
    format!("{hash:016x}")
}

/// One table file being written.
struct OpenTable {
    writer: FileWriter<BufWriter<Hashing>>,
    part: u64,
    rows: u64,
    tmp: PathBuf,
    dest: PathBuf,
}

/// A table file complete under its temporary name, not yet renamed.
struct Closed {
    record: FileRecord,
    tmp: PathBuf,
    dest: PathBuf,
}

impl Closed {
    fn rename(self) -> Result<(), SinkError> {
        std::fs::rename(&self.tmp, &self.dest).map_err(SinkError::io("cannot rename into place", &self.dest))?;
        sync_dir(self.dest.parent().unwrap_or(Path::new(".")));
        Ok(())
    }
}

/// Writes a study's chunks as Parquet parts.
pub struct ParquetSink {
    dir: OutputDir,
    encoder: TableEncoder,
    meta: TableMeta,
    results: Option<OpenTable>,
    frf: Option<OpenTable>,
    counts: PartRecord,
    on_part: Box<dyn FnMut(u64, PartRecord) -> Result<(), SinkError>>,
    record_first: bool,
}

impl ParquetSink {
    /// A sink into `dir` with the study's table schema; `on_part` is told of every part that
    /// reached its final name, with its status counts and its files' records.
    pub fn new(
        dir: OutputDir,
        schema: TableSchema,
        meta: TableMeta,
        on_part: Box<dyn FnMut(u64, PartRecord) -> Result<(), SinkError>>,
    ) -> Result<Self, SinkError> {
        dir.create()?;
        if schema.frf.is_some() {
            let second = dir.second(schema.second);
            std::fs::create_dir_all(&second).map_err(SinkError::io("cannot create", &second))?;
        }
        let encoder = TableEncoder::new(&schema)?;
        let counts = PartRecord::default();
        Ok(Self { dir, encoder, meta, results: None, frf: None, counts, on_part, record_first: false })
    }

    /// A sink that rewrites parts already recorded (a step's pass): `on_part` hears of each
    /// part before its file replaces the old one, so that the manifest always knows the file
    /// at the final name, whenever the pass is cut short.
    pub fn rewriting(mut self) -> Self {
        self.record_first = true;
        self
    }

    fn open(&self, table: &Path, part: u64, format: &TableFormat) -> Result<OpenTable, SinkError> {
        let dest = OutputDir::part_file(table, part);
        let name = table.file_name().unwrap_or_default().to_string_lossy();
        let tmp = self.dir.temporary(&format!("{name}-part-{part:05}"));
        let file = File::create(&tmp).map_err(SinkError::io("cannot create", &tmp))?;
        let file = Hashing { file, hasher: xxhash_rust::xxh3::Xxh3::new(), bytes: 0 };
        let writer = FileWriter::try_new(
            BufWriter::with_capacity(1 << 20, file),
            (*format.schema).clone(),
            // no page index (it would need statistics on every column)
            write_options(CompressionOptions::Uncompressed, false),
        )
        .map_err(|e| parquet_error(&tmp, e))?;
        Ok(OpenTable { writer, part, rows: 0, tmp, dest })
    }

    /// The study's keys, as they appear in every file's metadata.
    fn study_keys<'a>(&'a self, part: &'a str) -> [(&'static str, &'a str); 6] {
        [
            ("ridestudy.part", part),
            ("ridestudy.version", env!("CARGO_PKG_VERSION")),
            ("ridestudy.model", &self.meta.model),
            ("ridestudy.study_hash", &self.meta.study_hash),
            ("ridestudy.method", &self.meta.method),
            ("ridestudy.study", &self.meta.study_text),
        ]
    }

    /// File metadata: the study's keys and `ridestudy.units` (the columns' units, as a JSON
    /// object in column order, for the readers that show the footer but not the Arrow
    /// fields' metadata: polars' `read_parquet_metadata`, DuckDB's `parquet_kv_metadata`),
    /// and the Arrow schema (with the units) carrying the same keys in its own metadata,
    /// where pyarrow and pandas look for them (`pq.read_table(f).schema.metadata`).
    fn key_values(&self, schema: &ArrowSchema, part: u64) -> Vec<polars_parquet::write::KeyValue> {
        let part = part.to_string();
        let units = units_json(schema);
        let keys: Vec<(&str, &str)> = self.study_keys(&part).into_iter().chain([(UNITS_KEY, units.as_str())]).collect();
        let mut kv: Vec<_> = keys
            .iter()
            .map(|(k, v)| polars_parquet::write::KeyValue { key: (*k).into(), value: Some((*v).into()) })
            .collect();
        let custom = keys.iter().map(|(k, v)| (PlSmallStr::from(*k), PlSmallStr::from(*v))).collect();
        kv.insert(0, arrow_schema_key(schema, &custom));
        kv
    }

    fn append(table: &mut OpenTable, rows: u64, pages: &[Vec<CompressedPage>]) -> Result<(), SinkError> {
        let group =
            DynIter::new(pages.iter().map(|column| {
                Ok(DynStreamingIterator::new(fallible_streaming_iterator::convert(column.iter().map(Ok))))
            }));
        table.rows += rows;
        table.writer.write(rows, group).map_err(|e| parquet_error(&table.tmp, e))
    }

    /// Ends a file under its temporary name, synced, with its record; removes it on failure.
    fn close(&self, table: OpenTable, schema: &ArrowSchema) -> Result<Closed, SinkError> {
        let tmp = table.tmp.clone();
        self.close_file(table, schema).inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
    }

    fn close_file(&self, mut table: OpenTable, schema: &ArrowSchema) -> Result<Closed, SinkError> {
        let keys = self.key_values(schema, table.part);
        table.writer.end(Some(keys)).map_err(|e| parquet_error(&table.tmp, e))?;
        let hashing = table
            .writer
            .into_inner()
            .into_inner()
            .map_err(|e| SinkError::io("cannot flush", &table.tmp)(e.into_error()))?;
        hashing.file.sync_all().map_err(SinkError::io("cannot sync", &table.tmp))?;
        let record = FileRecord { rows: table.rows, bytes: hashing.bytes, xxh3: hex(hashing.hasher.digest()) };
        Ok(Closed { record, tmp: table.tmp, dest: table.dest })
    }

    /// Removes the files of an unfinished part (after a failure).
    pub fn abandon(&mut self) {
        for table in [self.results.take(), self.frf.take()].into_iter().flatten() {
            let tmp = table.tmp.clone();
            drop(table);
            let _ = std::fs::remove_file(&tmp);
        }
    }
}

impl Sink for ParquetSink {
    type Encoder = TableEncoder;

    fn encoder(&self) -> TableEncoder {
        self.encoder.clone()
    }

    fn write(&mut self, chunk: EncodedChunk) -> Result<(), SinkError> {
        for (status, n) in chunk.status {
            *self.counts.status.entry(status).or_default() += n;
        }
        self.counts.rows += chunk.rows;
        if self.results.is_none() {
            self.results = Some(self.open(&self.dir.results(), chunk.part, &self.encoder.results)?);
        }
        Self::append(self.results.as_mut().expect("opened"), chunk.rows, &chunk.results)?;
        // a part without history rows has no history file
        if let (Some((rows, pages)), Some(format)) = (chunk.frf, &self.encoder.frf)
            && (rows > 0 || self.encoder.schema.second.every_point)
        {
            if self.frf.is_none() {
                self.frf = Some(self.open(&self.dir.second(self.encoder.schema.second), chunk.part, format)?);
            }
            Self::append(self.frf.as_mut().expect("opened"), rows, &pages)?;
        }
        if chunk.last_in_part {
            let second = match (self.frf.take(), &self.encoder.frf) {
                (Some(t), Some(format)) => Some(self.close(t, &format.schema)?),
                _ => None,
            };
            let t = self.results.take().expect("opened");
            let results = self.close(t, &self.encoder.results.schema).inspect_err(|_| {
                if let Some(s) = &second {
                    let _ = std::fs::remove_file(&s.tmp);
                }
            })?;
            let mut record = std::mem::take(&mut self.counts);
            record.file = Some(results.record.clone());
            record.second = second.as_ref().map(|s| s.record.clone());
            // the second table first: a results part at its final name has all it needs
            let temporaries: Vec<PathBuf> = second.iter().chain([&results]).map(|c| c.tmp.clone()).collect();
            let recorded = if self.record_first { (self.on_part)(chunk.part, record.clone()) } else { Ok(()) };
            let renamed = recorded.and_then(|()| second.map_or(Ok(()), Closed::rename)).and_then(|()| results.rename());
            if let Err(e) = renamed {
                for tmp in temporaries {
                    let _ = std::fs::remove_file(tmp);
                }
                return Err(e);
            }
            if !self.record_first {
                (self.on_part)(chunk.part, record)?;
            }
        }
        Ok(())
    }
}

/// The file-level key holding each column's unit.
pub const UNITS_KEY: &str = "ridestudy.units";

/// The units of a table's columns as a JSON object, column → unit (the Arrow field's `unit`,
/// empty where it has none), in column order.
fn units_json(schema: &ArrowSchema) -> String {
    let pairs: Vec<String> = schema
        .iter()
        .map(|(name, field)| {
            let unit = field.metadata.as_ref().and_then(|m| m.get("unit")).map_or("", |u| u.as_str());
            let text = |s: &str| serde_json::to_string(s).expect("a string is JSON");
            format!("{}:{}", text(name.as_str()), text(unit))
        })
        .collect();
    format!("{{{}}}", pairs.join(","))
}

/// The `ARROW:schema` key as Arrow writers store it (the IPC schema message, length-prefixed
/// as the legacy format wants, in base64), with `custom` as the schema's metadata. The
/// tables have no nested columns, so the schema is serialised as it is.
fn arrow_schema_key(
    schema: &ArrowSchema,
    custom: &BTreeMap<PlSmallStr, PlSmallStr>,
) -> polars_parquet::write::KeyValue {
    use base64::Engine as _;
    use polars_arrow::io::ipc::write::{default_ipc_fields, schema_to_bytes};
    let message = schema_to_bytes(schema, &default_ipc_fields(schema.iter_values()), Some(custom));
    let mut prefixed = Vec::with_capacity(message.len() + 8);
    prefixed.extend_from_slice(&[255, 255, 255, 255]);
    prefixed.extend_from_slice(&(message.len() as u32).to_le_bytes());
    prefixed.extend_from_slice(&message);
    polars_parquet::write::KeyValue {
        key: "ARROW:schema".into(),
        value: Some(base64::engine::general_purpose::STANDARD.encode(&prefixed)),
    }
}

fn parquet_error(path: &Path, e: PolarsError) -> SinkError {
    SinkError::Parquet { action: "writing", path: path.to_path_buf(), message: e.to_string() }
}

/// A read failure of a Parquet file.
pub(crate) fn read_error(path: &Path, e: PolarsError) -> SinkError {
    SinkError::Parquet { action: "reading", path: path.to_path_buf(), message: e.to_string() }
}

/// A column of typed values from the engine's f64 encoding (NaN is null for booleans,
/// integers and labels).
fn column(field: &Field, values: Vec<f64>) -> Column {
    let name = PlSmallStr::from(field.name);
    let opt = |v: &f64| (!v.is_nan()).then_some(*v);
    match &field.kind {
        // a schema field is turned into a label by the schema of the study; as a fallback its
        // index is written
        Kind::F64 | Kind::OwnLabel | Kind::Named => Float64Chunked::from_vec(name, values).into_series().into_column(),
        Kind::Bool => {
            BooleanChunked::from_iter_options(name, values.iter().map(|v| opt(v).map(|v| v != 0.0))).into_column()
        }
        Kind::U32 => {
            UInt32Chunked::from_iter_options(name, values.iter().map(|v| opt(v).map(|v| v as u32))).into_column()
        }
        Kind::Label(labels) => {
            StringChunked::from_iter_options(name, values.iter().map(|v| opt(v).map(|v| &labels[v as usize])))
                .into_column()
        }
    }
}

/// A frame of `point`, then `status` (or a float column such as `f`), then the fields.
fn frame(
    leading: &[(&str, &'static str)],
    fields: &[Field],
    points: Vec<u64>,
    status: &[std::borrow::Cow<'static, str>],
    columns: Vec<Vec<f64>>,
    second: Option<Vec<f64>>,
) -> PolarsResult<DataFrame> {
    let n = points.len();
    let mut cols = Vec::with_capacity(columns.len() + 2);
    cols.push(UInt64Chunked::from_vec(leading[0].0.into(), points).into_column());
    match second {
        Some(values) => cols.push(Float64Chunked::from_vec(leading[1].0.into(), values).into_column()),
        None => cols.push(
            StringChunked::from_iter_values(leading[1].0.into(), status.iter().map(|s| s.as_ref())).into_column(),
        ),
    }
    cols.extend(fields.iter().zip(columns).map(|(f, v)| column(f, v)));
    DataFrame::new(n, cols)
}

fn frf_frame(fields: &[Field], key: (&'static str, &'static str), rows: FrfRows) -> PolarsResult<DataFrame> {
    frame(&[("point", ""), key], fields, rows.points, &[], rows.columns, Some(rows.f))
}

/// Reads the `point` column of a part file.
pub fn read_points(path: &Path) -> Result<Vec<u64>, SinkError> {
    let file = File::open(path).map_err(SinkError::io("cannot open", path))?;
    let df =
        ParquetReader::new(file).with_columns(Some(vec!["point".into()])).finish().map_err(|e| read_error(path, e))?;
    let points = df.column("point").and_then(|c| c.u64().cloned()).map_err(|e| read_error(path, e))?;
    Ok(points.into_no_null_iter().collect())
}

/// Reads the `status` column of a part file.
pub fn read_statuses(path: &Path) -> Result<Vec<String>, SinkError> {
    let file = File::open(path).map_err(SinkError::io("cannot open", path))?;
    let df =
        ParquetReader::new(file).with_columns(Some(vec!["status".into()])).finish().map_err(|e| read_error(path, e))?;
    let status = df.column("status").and_then(|c| c.str().cloned()).map_err(|e| read_error(path, e))?;
    Ok(status.iter().map(|s| s.unwrap_or("").to_string()).collect())
}
