//! Result files as Parquet (the `parquet` crate of the Apache Arrow project, its low-level
//! column writer and reader): a run's time series ([`ParquetTimeseriesWriter`], the columns
//! of `timeseries.csv`) and tables of typed columns ([`write_table`], [`read_table`]: a
//! sweep's or a study's rows). Format: `docs/output.md`, "Parquet files".
//!
//! Like the CSV files they are written to a temporary file beside the target and renamed
//! into place when complete ([`AtomicFile`]), and the same input gives byte-identical files:
//! the writer's `created_by` is [`CREATED_BY`], and Parquet files hold no time stamp.

use std::fs::File;
use std::io;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as PhysicalType, ZstdLevel};
use parquet::column::reader::ColumnReader;
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{WriterProperties, WriterPropertiesBuilder};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::{SerializedColumnWriter, SerializedFileWriter};
use parquet::schema::types::{ColumnPath, Type};
use rover_sim::Snapshot;

use crate::ScenarioError;
use crate::output::{AtomicFile, RowLayout, for_each_value, io_error, timeseries_header};
use crate::run::RunObserver;

/// The `created_by` of every file (the format's name for the writing program): fixed, so that
/// the bytes depend on the input alone.
pub const CREATED_BY: &str = concat!("rover-slip-sim ", env!("CARGO_PKG_VERSION"));
/// Rows per row group: the time-series writer holds at most this many rows in memory
/// (65 536 rows of the four-wheel rover's 57 columns are 28.5 MiB; a 40 s run at 0.01 s is one
/// row group of 4001 rows).
pub const ROW_GROUP_ROWS: usize = 65_536;
/// The metadata key of the scenario that ran, as TOML.
pub const SCENARIO_TOML_KEY: &str = "rover.scenario_toml";
/// The metadata key of the scenario's hash.
pub const SCENARIO_HASH_KEY: &str = "rover.scenario_hash";
/// The key-value metadata of a run's or a study's Parquet file: the scenario as TOML under
/// [`SCENARIO_TOML_KEY`], and under [`SCENARIO_HASH_KEY`] the SHA-256 of it with the
/// friction model ([`crate::monte_carlo::scenario_hash`], as in a study's part files).
#[must_use]
pub fn scenario_metadata(scenario_toml: &str, kind: crate::FrictionKind) -> Metadata {
    vec![
        (SCENARIO_TOML_KEY.to_string(), scenario_toml.to_string()),
        (SCENARIO_HASH_KEY.to_string(), crate::monte_carlo::scenario_hash(scenario_toml, kind)),
    ]
}

/// The zstd level: zstd's own default. The 40 s `serpentine-2d` run (8.3 MB as CSV) takes
/// 3.00 MB at level 3, 3.01 MB at level 1 and 2.96 MB at level 9, which takes twice as long.
const ZSTD_LEVEL: i32 = 3;

/// Writes a run's time series as Parquet: the columns of `timeseries.csv`, with its names and
/// the same `f64` values, bit for bit, every column `DOUBLE` and `REQUIRED`, zstd-compressed,
/// in row groups of [`ROW_GROUP_ROWS`] rows (memory does not grow with the run), with the
/// caller's key-value metadata (the scenario under [`SCENARIO_TOML_KEY`] and
/// [`SCENARIO_HASH_KEY`], and whatever else it passes).
///
/// The file is written under a temporary name beside `path` and renamed into place by
/// [`ParquetTimeseriesWriter::finish`]; dropped before that, the writer leaves nothing.
#[derive(Debug)]
pub struct ParquetTimeseriesWriter {
    target: PathBuf,
    state: State,
    /// The rows of the row group being filled, one buffer per column (kept between row groups).
    columns: Vec<Vec<f64>>,
    sinkage: bool,
}

#[derive(Debug)]
enum State {
    /// Created, waiting for the layout of the rows ([`RunObserver::start`]).
    Created { file: AtomicFile, properties: WriterPropertiesBuilder },
    /// Started: the schema is written.
    Writing(SerializedFileWriter<AtomicFile>),
    /// After an error: nothing more is written, and the temporary file is gone.
    Failed,
}

impl ParquetTimeseriesWriter {
    /// Starts `path` (not visible under that name until [`ParquetTimeseriesWriter::finish`]),
    /// with `metadata` as the file's key-value metadata.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] naming `path` if its temporary file cannot be created.
    pub fn create(path: &Path, metadata: &[(String, String)]) -> Result<Self, ScenarioError> {
        let file = AtomicFile::create(path)?;
        // Doubles differ from row to row: a dictionary would only cost time. PLAIN, which every
        // reader reads; BYTE_STREAM_SPLIT would make `serpentine-2d` 21 % smaller (2.37 MB) but
        // needs a reader of 2020 or later (Parquet format 2.8).
        let properties = properties(metadata).set_dictionary_enabled(false).set_encoding(Encoding::PLAIN);
        Ok(Self {
            target: path.to_path_buf(),
            state: State::Created { file, properties },
            columns: Vec::new(),
            sinkage: false,
        })
    }

    /// Writes the rows still buffered and the footer, and renames the file into place. A
    /// writer that was never started writes a file with no columns.
    ///
    /// # Errors
    /// [`ScenarioError::Io`] naming the path (the temporary file is then removed).
    pub fn finish(mut self) -> Result<(), ScenarioError> {
        if matches!(self.state, State::Created { .. }) {
            self.begin(Vec::new())?;
        }
        self.flush_row_group()?;
        let target = self.target;
        match self.state {
            State::Writing(writer) => writer.into_inner().map_err(|e| parquet_error(&target, e))?.commit(),
            State::Created { .. } | State::Failed => Err(failed(&target, ABANDONED)),
        }
    }

    /// Opens the Parquet writer on the temporary file with one `DOUBLE` column per name.
    fn begin(&mut self, names: Vec<String>) -> Result<(), ScenarioError> {
        let State::Created { file, properties } = std::mem::replace(&mut self.state, State::Failed) else {
            return Err(failed(&self.target, ABANDONED));
        };
        let fields = names.iter().map(|name| (name.as_str(), PhysicalType::DOUBLE, None));
        let writer = schema(fields)
            .and_then(|schema| SerializedFileWriter::new(file, schema, Arc::new(properties.build())))
            .map_err(|e| parquet_error(&self.target, e))?;
        self.state = State::Writing(writer);
        self.columns = vec![Vec::new(); names.len()];
        Ok(())
    }

    /// Writes the buffered rows as one row group, if there are any.
    fn flush_row_group(&mut self) -> Result<(), ScenarioError> {
        let rows = self.columns.first().map_or(0, Vec::len);
        if rows == 0 {
            return Ok(());
        }
        let State::Writing(writer) = &mut self.state else {
            return Err(failed(&self.target, ABANDONED));
        };
        let columns = &self.columns;
        let result = write_row_group(writer, |index, column| {
            column.typed::<DoubleType>().write_batch(&columns[index], None, None).map(drop)
        });
        if let Err(e) = result {
            // The temporary file goes with the writer.
            self.state = State::Failed;
            return Err(parquet_error(&self.target, e));
        }
        for column in &mut self.columns {
            column.clear();
        }
        Ok(())
    }
}

impl RunObserver for ParquetTimeseriesWriter {
    fn start(&mut self, layout: &RowLayout) -> Result<(), ScenarioError> {
        self.sinkage = layout.sinkage;
        self.begin(timeseries_header(layout).split(',').map(str::to_owned).collect())
    }

    fn record(&mut self, s: &Snapshot) -> Result<(), ScenarioError> {
        match self.state {
            State::Writing(_) => {}
            State::Created { .. } => {
                return Err(failed(&self.target, "a row came before the layout (RunObserver::start)"));
            }
            State::Failed => return Err(failed(&self.target, ABANDONED)),
        }
        let columns = &mut self.columns;
        for_each_value(s, self.sinkage, |index, value| {
            if let Some(column) = columns.get_mut(index) {
                column.push(value);
            }
        });
        if self.columns.first().is_some_and(|c| c.len() >= ROW_GROUP_ROWS) {
            self.flush_row_group()?;
        }
        Ok(())
    }
}

/// A file's key-value metadata, (key, value) in the file's order.
pub type Metadata = Vec<(String, String)>;

/// The values of one column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Numbers: `DOUBLE`.
    F64(Vec<f64>),
    /// Counts: `INT64`.
    I64(Vec<i64>),
    /// Flags: `BOOLEAN`.
    Bool(Vec<bool>),
    /// Text: `BYTE_ARRAY` with the `String` (UTF-8) logical type.
    Text(Vec<String>),
}

impl ColumnData {
    /// The number of values.
    #[must_use]
    pub fn len(&self) -> usize {
        match self {
            Self::F64(v) => v.len(),
            Self::I64(v) => v.len(),
            Self::Bool(v) => v.len(),
            Self::Text(v) => v.len(),
        }
    }

    /// Whether it holds no value.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One column of a table: its name and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The name.
    pub name: String,
    /// The values, one per row.
    pub data: ColumnData,
}

/// Writes a table as one Parquet file, atomically (a temporary file beside `path`, renamed
/// into place when complete), zstd-compressed, in row groups of [`ROW_GROUP_ROWS`] rows,
/// with `metadata` as its key-value metadata. Every column is `REQUIRED`.
///
/// # Errors
/// [`ScenarioError::Io`] naming `path`: the file cannot be written, or the columns differ
/// in length (nothing is then written).
pub fn write_table(path: &Path, columns: &[Column], metadata: &[(String, String)]) -> Result<(), ScenarioError> {
    let rows = columns.first().map_or(0, |c| c.data.len());
    if let Some(c) = columns.iter().find(|c| c.data.len() != rows) {
        let message = format!("column {} has {} rows, column {} has {rows}", c.name, c.data.len(), columns[0].name);
        return Err(io_error(path, io::Error::new(io::ErrorKind::InvalidInput, message)));
    }
    let mut properties = properties(metadata);
    for column in columns.iter().filter(|c| matches!(c.data, ColumnData::F64(_))) {
        // As in the time series: numbers rarely repeat.
        let name = ColumnPath::from(column.name.as_str());
        properties =
            properties.set_column_dictionary_enabled(name.clone(), false).set_column_encoding(name, Encoding::PLAIN);
    }
    let fields = columns.iter().map(|column| {
        let (physical, logical) = match column.data {
            ColumnData::F64(_) => (PhysicalType::DOUBLE, None),
            ColumnData::I64(_) => (PhysicalType::INT64, None),
            ColumnData::Bool(_) => (PhysicalType::BOOLEAN, None),
            ColumnData::Text(_) => (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)),
        };
        (column.name.as_str(), physical, logical)
    });
    let schema = schema(fields).map_err(|e| parquet_error(path, e))?;
    let file = AtomicFile::create(path)?;
    let write = |file| {
        let mut writer = SerializedFileWriter::new(file, schema, Arc::new(properties.build()))?;
        for start in (0..rows).step_by(ROW_GROUP_ROWS) {
            let range = start..rows.min(start + ROW_GROUP_ROWS);
            write_row_group(&mut writer, |index, column| write_chunk(column, &columns[index].data, range.clone()))?;
        }
        writer.into_inner()
    };
    write(file).map_err(|e| parquet_error(path, e))?.commit()
}

/// Reads a Parquet file of flat, `REQUIRED` columns of the four types of [`ColumnData`] (what
/// [`write_table`] and [`ParquetTimeseriesWriter`] write): the columns, in the file's order,
/// and the key-value metadata (a key without a value reads as an empty string).
///
/// # Errors
/// [`ScenarioError::Io`] naming `path`: it cannot be read, is no Parquet file, or holds a
/// column of another type, nested or optional.
pub fn read_table(path: &Path) -> Result<(Vec<Column>, Metadata), ScenarioError> {
    let file = File::open(path).map_err(|e| io_error(path, e))?;
    let reader = SerializedFileReader::new(file).map_err(|e| parquet_error(path, e))?;
    let metadata = reader.metadata();
    let schema = metadata.file_metadata().schema_descr();
    let mut columns = Vec::with_capacity(schema.num_columns());
    for descr in schema.columns() {
        let name = descr.path().string();
        let flat = descr.path().parts().len() == 1 && descr.max_def_level() == 0 && descr.max_rep_level() == 0;
        let data = match (descr.physical_type(), descr.logical_type_ref()) {
            _ if !flat => None,
            (PhysicalType::DOUBLE, None) => Some(ColumnData::F64(Vec::new())),
            (PhysicalType::INT64, None) => Some(ColumnData::I64(Vec::new())),
            (PhysicalType::BOOLEAN, None) => Some(ColumnData::Bool(Vec::new())),
            (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)) => Some(ColumnData::Text(Vec::new())),
            _ => None,
        };
        let Some(data) = data else {
            let message = format!(
                "column {name} ({:?}, {:?}{}): rover reads flat REQUIRED DOUBLE, INT64, BOOLEAN and UTF-8 columns",
                descr.physical_type(),
                descr.logical_type_ref(),
                if flat { "" } else { ", nested or optional" },
            );
            return Err(io_error(path, io::Error::new(io::ErrorKind::InvalidData, message)));
        };
        columns.push(Column { name, data });
    }
    for group in 0..reader.num_row_groups() {
        let row_group = reader.get_row_group(group).map_err(|e| parquet_error(path, e))?;
        let rows = usize::try_from(row_group.metadata().num_rows()).unwrap_or(0);
        for (index, column) in columns.iter_mut().enumerate() {
            let reader = row_group.get_column_reader(index).map_err(|e| parquet_error(path, e))?;
            read_chunk(reader, &mut column.data, rows).map_err(|e| parquet_error(path, e))?;
        }
    }
    let pairs = metadata.file_metadata().key_value_metadata().map_or_else(Vec::new, |kv| {
        kv.iter().map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default())).collect()
    });
    Ok((columns, pairs))
}

/// The writer properties every file shares: fixed `created_by`, zstd, the row-group bound and
/// the caller's metadata.
fn properties(metadata: &[(String, String)]) -> WriterPropertiesBuilder {
    let pairs = metadata.iter().map(|(key, value)| KeyValue::new(key.clone(), value.clone())).collect();
    WriterProperties::builder()
        .set_created_by(CREATED_BY.to_string())
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(ZSTD_LEVEL).unwrap_or_default()))
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_key_value_metadata(Some(pairs))
}

/// A flat schema of `REQUIRED` columns: (name, physical type, logical type), in order.
fn schema<'a>(
    columns: impl Iterator<Item = (&'a str, PhysicalType, Option<LogicalType>)>,
) -> Result<Arc<Type>, ParquetError> {
    let fields = columns
        .map(|(name, physical, logical)| {
            let field = Type::primitive_type_builder(name, physical).with_repetition(Repetition::REQUIRED);
            field.with_logical_type(logical).build().map(Arc::new)
        })
        .collect::<Result<_, _>>()?;
    Type::group_type_builder("schema").with_fields(fields).build().map(Arc::new)
}

/// Writes one row group, `write(index, column)` writing the values of each column.
fn write_row_group(
    writer: &mut SerializedFileWriter<AtomicFile>,
    mut write: impl FnMut(usize, &mut SerializedColumnWriter<'_>) -> Result<(), ParquetError>,
) -> Result<(), ParquetError> {
    let mut row_group = writer.next_row_group()?;
    // The row group hands out its columns in schema order.
    let mut index = 0;
    while let Some(mut column) = row_group.next_column()? {
        write(index, &mut column)?;
        column.close()?;
        index += 1;
    }
    row_group.close().map(drop)
}

/// Writes the values of `data` in `range` to `column`.
fn write_chunk(
    column: &mut SerializedColumnWriter<'_>,
    data: &ColumnData,
    range: Range<usize>,
) -> Result<(), ParquetError> {
    match data {
        ColumnData::F64(v) => column.typed::<DoubleType>().write_batch(&v[range], None, None),
        ColumnData::I64(v) => column.typed::<Int64Type>().write_batch(&v[range], None, None),
        ColumnData::Bool(v) => column.typed::<BoolType>().write_batch(&v[range], None, None),
        ColumnData::Text(v) => {
            let values: Vec<ByteArray> = v[range].iter().map(|s| ByteArray::from(s.as_str())).collect();
            column.typed::<ByteArrayType>().write_batch(&values, None, None)
        }
    }
    .map(drop)
}

/// Appends the `rows` values of one column chunk to `data` (of the chunk's type).
fn read_chunk(reader: ColumnReader, data: &mut ColumnData, rows: usize) -> Result<(), ParquetError> {
    let mismatch = || ParquetError::General("a column chunk of another type than its column".into());
    match (reader, data) {
        (ColumnReader::DoubleColumnReader(mut r), ColumnData::F64(v)) => {
            read_all(|| r.read_records(rows, None, None, v))
        }
        (ColumnReader::Int64ColumnReader(mut r), ColumnData::I64(v)) => {
            read_all(|| r.read_records(rows, None, None, v))
        }
        (ColumnReader::BoolColumnReader(mut r), ColumnData::Bool(v)) => {
            read_all(|| r.read_records(rows, None, None, v))
        }
        (ColumnReader::ByteArrayColumnReader(mut r), ColumnData::Text(v)) => {
            let mut bytes = Vec::with_capacity(rows);
            read_all(|| r.read_records(rows, None, None, &mut bytes))?;
            for b in bytes {
                v.push(String::from_utf8(b.data().to_vec())?);
            }
            Ok(())
        }
        _ => Err(mismatch()),
    }
}

/// Calls `read` until it reads no more records.
fn read_all(mut read: impl FnMut() -> Result<(usize, usize, usize), ParquetError>) -> Result<(), ParquetError> {
    while read()?.0 > 0 {}
    Ok(())
}

/// A Parquet error as [`ScenarioError::Io`] naming `path`; an I/O error inside it is kept as
/// it was.
fn parquet_error(path: &Path, error: ParquetError) -> ScenarioError {
    let source = match error {
        ParquetError::External(inner) => match inner.downcast::<io::Error>() {
            Ok(io) => *io,
            Err(other) => io::Error::other(other),
        },
        other => io::Error::other(other),
    };
    io_error(path, source)
}

/// The error of a writer used out of order (`reason`), or after one of its errors.
fn failed(path: &Path, reason: &str) -> ScenarioError {
    io_error(path, io::Error::other(reason))
}

/// What [`failed`] says of a writer used after one of its errors.
const ABANDONED: &str = "the file was abandoned after an earlier error";
