//! What a run records and where it goes: the chosen variables (or every output of every
//! component) at each communication point, as one row, into a CSV file, a Parquet file or
//! memory.
//!
//! - CSV (any other extension): a header `time,component.variable,...`, each float the
//!   shortest text that reads back to the same value (ryu; a Float32 as a float, not widened),
//!   written straight into the csv writer's buffer; integers in decimal, Boolean as 0/1, a
//!   String quoted as CSV needs, a Binary in hexadecimal.
//! - Parquet (`.parquet`): one column per variable, all REQUIRED, Snappy-compressed, each of
//!   its type: `time` and Reals DOUBLE, Float32 FLOAT, Integer INT32, Int8, UInt8, Int16,
//!   UInt16 and UInt32 INT32 and Int64 and UInt64 INT64 with the integer logical type of their
//!   width and sign (an unsigned value stored in its bits, as Parquet defines it), Boolean
//!   BOOLEAN, String BYTE_ARRAY with the STRING logical type, Binary BYTE_ARRAY; a row group
//!   every `ROW_GROUP_ROWS` rows, so the memory held is bounded whatever the run's length. The
//!   values are the numbers themselves (no text), which is what makes recording every output
//!   cheap.
//! - memory (the sweep's cases): every column as f64 ([`Value::as_f64`]), bounded by
//!   `MAX_MEMORY_VALUES`; Strings and Binaries are not recorded there (left out of "every
//!   output", refused when named).
//!
//! The recorder is an observer: it records a row at every communication point; whatever the
//! sink, it writes what was recorded when the run ends, also after a failed step.

use crate::Result;
use crate::description::VarType;
use crate::error::{Context as _, err, fail};
use crate::observer::{Observer, ObserverResult, Point, RunStart};
use crate::system::System;
use crate::value::Value;
use crate::view::View;
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{
    BoolType, ByteArray, ByteArrayType, DoubleType, FloatType, Int32Type, Int64Type,
};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Rows per Parquet row group (the buffered part of a Parquet recording).
pub const ROW_GROUP_ROWS: usize = 16_384;
/// The most values an in-memory recording holds (1 GiB of doubles).
pub const MAX_MEMORY_VALUES: usize = 1 << 27;

/// Where a run's rows go.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    /// A CSV file, or a Parquet file if the name ends in `.parquet`.
    File(PathBuf),
    /// Memory: the run returns the columns (`Table`).
    Memory,
}

impl Output {
    /// The file a run's FMU messages go to (`<out>.log`), if any.
    pub fn log_path(&self) -> Option<PathBuf> {
        match self {
            Output::File(p) => Some(crate::messages::log_path(p)),
            Output::Memory => None,
        }
    }
}

/// True if `path` names a Parquet file (by its extension, case-insensitive).
pub fn is_parquet(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

/// An in-memory recording: the header (`time` first) and one column per name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// `time`, then `component.variable` per column.
    pub header: Vec<String>,
    /// One column per header name, one value per row.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.header
            .iter()
            .position(|h| h == name)
            .map(|i| self.columns[i].as_slice())
    }
}

/// The recorded variables, resolved to (component, value reference, type) once.
struct Columns {
    header: Vec<String>,
    columns: Vec<(usize, u32, VarType)>,
    /// Consecutive Real columns of one component, read with one fmi2GetReal: (component,
    /// first column, value references).
    real_runs: Vec<(usize, usize, Vec<u32>)>,
}

impl Columns {
    /// `numbers_only`: an in-memory recording, of f64 columns.
    fn resolve(system: &System, chosen: Option<&[String]>, numbers_only: bool) -> Result<Self> {
        let mut header = vec!["time".to_string()];
        let mut columns = Vec::new();
        match chosen {
            None => {
                for (ci, c) in system.components.iter().enumerate() {
                    for v in c
                        .description()
                        .outputs()
                        .filter(|v| v.ty.is_numeric() || !numbers_only)
                    {
                        header.push(format!("{}.{}", c.name, v.name));
                        columns.push((ci, v.vr, v.ty));
                    }
                }
            }
            Some(names) => {
                for n in names {
                    let (ci, v) = system.variable(n)?;
                    if numbers_only && !v.ty.is_numeric() {
                        return Err(crate::Error::Variable(format!(
                            "variable {n}: a {} is not recorded in memory (columns of numbers); record it into a file",
                            v.ty.name()
                        )));
                    }
                    if header.contains(n) {
                        return Err(crate::Error::Variable(format!(
                            "variable {n}: recorded twice"
                        )));
                    }
                    header.push(n.clone());
                    columns.push((ci, v.vr, v.ty));
                }
            }
        }
        Ok(Columns {
            header,
            real_runs: real_runs(&columns),
            columns,
        })
    }
}

/// Whether an in-memory recording of `rows` rows of `columns` values may take one more row
/// within `MAX_MEMORY_VALUES`.
fn room_for_a_row(rows: usize, columns: usize) -> Result<()> {
    if rows.saturating_add(1).saturating_mul(columns) > MAX_MEMORY_VALUES {
        fail!(
            Observer,
            "an in-memory recording holds at most {MAX_MEMORY_VALUES} values; this run records {columns} columns, so at most {} rows",
            MAX_MEMORY_VALUES / columns
        );
    }
    Ok(())
}

/// The runs of consecutive Real columns of one component: (component, first column, value
/// references), each read with one fmi2GetReal.
fn real_runs(columns: &[(usize, u32, VarType)]) -> Vec<(usize, usize, Vec<u32>)> {
    let mut runs: Vec<(usize, usize, Vec<u32>)> = Vec::new();
    for (k, &(ci, vr, ty)) in columns.iter().enumerate() {
        if ty != VarType::Real {
            continue;
        }
        match runs.last_mut() {
            Some((c, first, vrs)) if *c == ci && *first + vrs.len() == k => vrs.push(vr),
            _ => runs.push((ci, k, vec![vr])),
        }
    }
    runs
}

/// The project's Parquet writer settings: Snappy, the writer named, a dictionary if asked.
pub fn parquet_properties(dictionary: bool) -> Arc<WriterProperties> {
    Arc::new(
        WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(dictionary)
            .set_created_by(format!("cosim-engine {}", env!("CARGO_PKG_VERSION")))
            .build(),
    )
}

/// The values of one Parquet column in the current row group, in its physical type.
enum ColumnBuf {
    Double(Vec<f64>),
    Float(Vec<f32>),
    Int32(Vec<i32>),
    Int64(Vec<i64>),
    Bool(Vec<bool>),
    Bytes(Vec<ByteArray>),
}

impl ColumnBuf {
    /// The column of a variable of type `ty`: its physical type, its logical type, and the
    /// buffer of its values.
    fn of(ty: VarType) -> (PhysicalType, Option<LogicalType>, ColumnBuf) {
        use ColumnBuf as C;
        let int = |w: i8, signed: bool| Some(LogicalType::integer(w, signed));
        match ty {
            VarType::Real => (PhysicalType::DOUBLE, None, C::Double(Vec::new())),
            VarType::Float32 => (PhysicalType::FLOAT, None, C::Float(Vec::new())),
            VarType::Integer => (PhysicalType::INT32, None, C::Int32(Vec::new())),
            VarType::Int8 => (PhysicalType::INT32, int(8, true), C::Int32(Vec::new())),
            VarType::UInt8 => (PhysicalType::INT32, int(8, false), C::Int32(Vec::new())),
            VarType::Int16 => (PhysicalType::INT32, int(16, true), C::Int32(Vec::new())),
            VarType::UInt16 => (PhysicalType::INT32, int(16, false), C::Int32(Vec::new())),
            VarType::UInt32 => (PhysicalType::INT32, int(32, false), C::Int32(Vec::new())),
            VarType::Int64 => (PhysicalType::INT64, int(64, true), C::Int64(Vec::new())),
            VarType::UInt64 => (PhysicalType::INT64, int(64, false), C::Int64(Vec::new())),
            VarType::Boolean => (PhysicalType::BOOLEAN, None, C::Bool(Vec::new())),
            VarType::String => (
                PhysicalType::BYTE_ARRAY,
                Some(LogicalType::String),
                C::Bytes(Vec::new()),
            ),
            VarType::Binary => (PhysicalType::BYTE_ARRAY, None, C::Bytes(Vec::new())),
        }
    }

    /// Appends `v`, a value of the column's variable's type. An unsigned 32- or 64-bit value
    /// goes in as its bits (Parquet's unsigned logical types are read back so).
    fn push(&mut self, v: &Value) {
        use ColumnBuf as C;
        match (self, v) {
            (C::Double(c), Value::Real(x)) => c.push(*x),
            (C::Float(c), Value::Float32(x)) => c.push(*x),
            (C::Int32(c), Value::Integer(x)) => c.push(*x),
            (C::Int32(c), Value::Int8(x)) => c.push(i32::from(*x)),
            (C::Int32(c), Value::UInt8(x)) => c.push(i32::from(*x)),
            (C::Int32(c), Value::Int16(x)) => c.push(i32::from(*x)),
            (C::Int32(c), Value::UInt16(x)) => c.push(i32::from(*x)),
            (C::Int32(c), Value::UInt32(x)) => c.push(*x as i32),
            (C::Int64(c), Value::Int64(x)) => c.push(*x),
            (C::Int64(c), Value::UInt64(x)) => c.push(*x as i64),
            (C::Bool(c), Value::Boolean(x)) => c.push(*x),
            (C::Bytes(c), Value::String(x)) => c.push(ByteArray::from(x.as_bytes().to_vec())),
            (C::Bytes(c), Value::Binary(x)) => c.push(ByteArray::from(x.clone())),
            _ => unreachable!("a column holds its variable's type"),
        }
    }

    fn len(&self) -> usize {
        match self {
            ColumnBuf::Double(c) => c.len(),
            ColumnBuf::Float(c) => c.len(),
            ColumnBuf::Int32(c) => c.len(),
            ColumnBuf::Int64(c) => c.len(),
            ColumnBuf::Bool(c) => c.len(),
            ColumnBuf::Bytes(c) => c.len(),
        }
    }

    fn clear(&mut self) {
        match self {
            ColumnBuf::Double(c) => c.clear(),
            ColumnBuf::Float(c) => c.clear(),
            ColumnBuf::Int32(c) => c.clear(),
            ColumnBuf::Int64(c) => c.clear(),
            ColumnBuf::Bool(c) => c.clear(),
            ColumnBuf::Bytes(c) => c.clear(),
        }
    }

    fn write(&self, col: &mut parquet::file::writer::SerializedColumnWriter<'_>) -> Result<()> {
        match self {
            ColumnBuf::Double(c) => col.typed::<DoubleType>().write_batch(c, None, None),
            ColumnBuf::Float(c) => col.typed::<FloatType>().write_batch(c, None, None),
            ColumnBuf::Int32(c) => col.typed::<Int32Type>().write_batch(c, None, None),
            ColumnBuf::Int64(c) => col.typed::<Int64Type>().write_batch(c, None, None),
            ColumnBuf::Bool(c) => col.typed::<BoolType>().write_batch(c, None, None),
            ColumnBuf::Bytes(c) => col.typed::<ByteArrayType>().write_batch(c, None, None),
        }
        .map_err(observer)?;
        Ok(())
    }
}

/// A Parquet file being written: the current row group's columns.
struct ParquetSink {
    writer: SerializedFileWriter<BufWriter<File>>,
    time: Vec<f64>,
    columns: Vec<ColumnBuf>,
    path: PathBuf,
}

impl ParquetSink {
    fn create(path: &Path, header: &[String], types: &[VarType]) -> Result<Self> {
        let shown = path.display();
        let mut fields = vec![Arc::new(
            Type::primitive_type_builder("time", PhysicalType::DOUBLE)
                .with_repetition(Repetition::REQUIRED)
                .build()
                .map_err(observer)?,
        )];
        let mut columns = Vec::with_capacity(types.len());
        for (name, &ty) in header[1..].iter().zip(types) {
            let (physical, logical, buffer) = ColumnBuf::of(ty);
            fields.push(Arc::new(
                Type::primitive_type_builder(name, physical)
                    .with_repetition(Repetition::REQUIRED)
                    .with_logical_type(logical)
                    .build()
                    .map_err(observer)?,
            ));
            columns.push(buffer);
        }
        let schema = Arc::new(
            Type::group_type_builder("run")
                .with_fields(fields)
                .build()
                .map_err(observer)?,
        );
        // plain encoding: a dictionary costs time per value and most recorded signals never
        // repeat a value; Snappy still shrinks the constant columns
        let props = parquet_properties(false);
        let file = File::create(path)
            .with_kind(crate::Error::Observer, || format!("cannot write {shown}"))?;
        let writer = SerializedFileWriter::new(BufWriter::new(file), schema, props)
            .with_kind(crate::Error::Observer, || {
                format!("{shown}: cannot start the Parquet file")
            })?;
        Ok(ParquetSink {
            writer,
            time: Vec::with_capacity(ROW_GROUP_ROWS),
            columns,
            path: path.to_path_buf(),
        })
    }

    fn push(&mut self, t: f64, values: &[Value]) -> Result<()> {
        self.time.push(t);
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push(v);
        }
        if self.time.len() >= ROW_GROUP_ROWS {
            self.flush_row_group()?;
        }
        Ok(())
    }

    /// Writes the buffered rows as one row group (nothing if there are none).
    fn flush_row_group(&mut self) -> Result<()> {
        if self.time.is_empty() {
            return Ok(());
        }
        debug_assert!(self.columns.iter().all(|c| c.len() == self.time.len()));
        let shown = self.path.display().to_string();
        let mut group = self.writer.next_row_group().map_err(observer)?;
        let mut column = 0usize;
        while let Some(mut col) = group.next_column().map_err(observer)? {
            if column == 0 {
                col.typed::<DoubleType>()
                    .write_batch(&self.time, None, None)
                    .map_err(observer)?;
            } else {
                self.columns[column - 1].write(&mut col)?;
            }
            col.close().map_err(observer)?;
            column += 1;
        }
        group.close().with_kind(crate::Error::Observer, || {
            format!("{shown}: writing a row group")
        })?;
        self.time.clear();
        self.columns.iter_mut().for_each(ColumnBuf::clear);
        Ok(())
    }

    fn finish(mut self) -> Result<()> {
        self.flush_row_group()?;
        let shown = self.path.display().to_string();
        self.writer.close().with_kind(crate::Error::Observer, || {
            format!("{shown}: writing the Parquet footer")
        })?;
        Ok(())
    }
}

enum Sink {
    /// The header through the csv crate (names are quoted as needed); the rows written
    /// directly (numbers never need quoting), each value through ryu or itoa.
    Csv(BufWriter<File>),
    Parquet(Box<ParquetSink>),
    Memory(Vec<Vec<f64>>),
    /// A file sink written out.
    Done,
}

/// Records rows of a run into its `Output`.
pub struct Recorder {
    path: Option<PathBuf>,
    cols: Columns,
    sink: Sink,
    rows: usize,
    buffer: Vec<f64>,
    values: Vec<Value>,
}

impl Recorder {
    /// The recorder for `system`'s chosen variables (None: every output), creating the
    /// output file (and its folder) now, so that a path that cannot be written fails before
    /// the run.
    pub fn new(system: &System, out: &Output, chosen: Option<&[String]>) -> crate::Result<Self> {
        Self::create(system, out, chosen)
    }

    fn create(system: &System, out: &Output, chosen: Option<&[String]>) -> Result<Self> {
        let cols = Columns::resolve(system, chosen, *out == Output::Memory)?;
        let sink = match out {
            Output::Memory => Sink::Memory(vec![Vec::new(); cols.header.len()]),
            Output::File(path) => {
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).with_kind(crate::Error::Observer, || {
                        format!("cannot create {}", dir.display())
                    })?;
                }
                if is_parquet(path) {
                    let types: Vec<VarType> = cols.columns.iter().map(|c| c.2).collect();
                    Sink::Parquet(Box::new(ParquetSink::create(path, &cols.header, &types)?))
                } else {
                    let file = File::create(path).with_kind(crate::Error::Observer, || {
                        format!("cannot write {}", path.display())
                    })?;
                    let mut w = BufWriter::with_capacity(1 << 16, file);
                    let mut header = csv::Writer::from_writer(Vec::new());
                    header.write_record(&cols.header).map_err(observer)?;
                    let header = header.into_inner().map_err(|e| err!(Observer, "{e}"))?;
                    w.write_all(&header).with_kind(crate::Error::Observer, || {
                        format!("cannot write {}", path.display())
                    })?;
                    Sink::Csv(w)
                }
            }
        };
        Ok(Recorder {
            path: match out {
                Output::File(p) => Some(p.clone()),
                Output::Memory => None,
            },
            values: Vec::with_capacity(cols.columns.len()),
            cols,
            sink,
            rows: 0,
            buffer: Vec::new(),
        })
    }

    /// Rows recorded so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// One row at time `t`: the Real columns with one fmi2GetReal per run of consecutive
    /// columns of a component, the others one by one.
    fn record(&mut self, t: f64, fmus: &mut View<'_, '_>) -> Result<()> {
        self.values.clear();
        self.values
            .resize(self.cols.columns.len(), Value::Real(0.0));
        for (ci, first, vrs) in &self.cols.real_runs {
            self.buffer.resize(vrs.len(), 0.0);
            fmus.get_real(*ci, vrs, &mut self.buffer)?;
            for (k, x) in self.buffer.iter().enumerate() {
                self.values[first + k] = Value::Real(*x);
            }
        }
        for (k, &(ci, vr, ty)) in self.cols.columns.iter().enumerate() {
            if ty != VarType::Real {
                self.values[k] = fmus.value(ci, vr, ty)?;
            }
        }
        match &mut self.sink {
            Sink::Csv(w) => {
                let mut number = ryu::Buffer::new();
                let mut int = itoa::Buffer::new();
                w.write_all(number.format(t).as_bytes()).map_err(observer)?;
                for v in &self.values {
                    w.write_all(b",").map_err(observer)?;
                    match v {
                        Value::Real(x) => w.write_all(number.format(*x).as_bytes()),
                        Value::Integer(x) => w.write_all(int.format(*x).as_bytes()),
                        Value::Boolean(x) => w.write_all(if *x { b"1" } else { b"0" }),
                        Value::String(x) => write_csv_text(w, x),
                        other => w.write_all(other.to_text().as_bytes()),
                    }
                    .map_err(observer)?;
                }
                w.write_all(b"\n").map_err(observer)?;
            }
            Sink::Parquet(p) => p.push(t, &self.values)?,
            Sink::Done => fail!(Observer, "the recording was already written out"),
            Sink::Memory(cols) => {
                room_for_a_row(self.rows, cols.len())?;
                cols[0].push(t);
                for (c, v) in cols[1..].iter_mut().zip(&self.values) {
                    c.push(v.as_f64().unwrap_or(f64::NAN));
                }
            }
        }
        self.rows += 1;
        Ok(())
    }

    /// Writes out what was recorded (flush, or the last row group and the footer); nothing
    /// for memory. Called when the run ends; a second call does nothing.
    fn write_out(&mut self) -> Result<()> {
        match std::mem::replace(&mut self.sink, Sink::Done) {
            Sink::Csv(mut w) => {
                let shown = self.path.as_deref().unwrap_or(Path::new("?")).display();
                w.flush().with_kind(crate::Error::Observer, || {
                    format!("writing the results to {shown}")
                })?;
            }
            Sink::Parquet(p) => p.finish()?,
            memory @ Sink::Memory(_) => self.sink = memory,
            Sink::Done => {}
        }
        Ok(())
    }

    /// The in-memory table (`Output::Memory`; None for a file).
    pub fn into_table(self) -> Option<Table> {
        match self.sink {
            Sink::Memory(columns) => Some(Table {
                header: self.cols.header,
                columns,
            }),
            _ => None,
        }
    }
}

impl Observer for Recorder {
    fn started(&mut self, run: &RunStart<'_>) -> ObserverResult {
        if let Sink::Parquet(p) = &mut self.sink {
            p.writer.append_key_value_metadata(KeyValue::new(
                "cosim.algorithm".to_string(),
                run.algorithm.to_string(),
            ));
        }
        Ok(())
    }

    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        let t = point.time;
        Ok(self.record(t, &mut point.view)?)
    }

    fn finished(&mut self) -> ObserverResult {
        Ok(self.write_out()?)
    }
}

/// A String as one CSV field (RFC 4180): as it is, or in double quotes (each inner quote
/// doubled) when it holds a comma, a quote, a line break or leading or trailing space.
fn write_csv_text(w: &mut impl std::io::Write, text: &str) -> std::io::Result<()> {
    let quote = text.contains([',', '"', '\n', '\r'])
        || text.starts_with(' ')
        || text.ends_with(' ')
        || text.is_empty();
    if !quote {
        return w.write_all(text.as_bytes());
    }
    w.write_all(b"\"")?;
    w.write_all(text.replace('"', "\"\"").as_bytes())?;
    w.write_all(b"\"")
}

/// A failure of the writers (CSV, Parquet, the file system) as the recorder's error.
fn observer(e: impl std::fmt::Display) -> crate::Error {
    crate::Error::Observer(e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run holds consecutive Real columns of one component and nothing else: another
    /// component, a column of another type in between, or a gap ends it.
    #[test]
    fn real_columns_are_read_in_runs_of_one_component() {
        use VarType::{Boolean, Integer, Real};
        let columns = [
            (0, 10, Real),
            (0, 11, Real),
            (0, 12, Boolean),
            (0, 13, Real),
            (1, 20, Real),
            (1, 21, Real),
            (1, 22, Integer),
            (0, 14, Real),
            (0, 15, Real),
        ];
        assert_eq!(
            real_runs(&columns),
            vec![
                (0, 0, vec![10, 11]),
                (0, 3, vec![13]),
                (1, 4, vec![20, 21]),
                (0, 7, vec![14, 15]),
            ]
        );
        assert!(real_runs(&[]).is_empty());
    }

    /// The memory cap at its boundary: 66 columns (every output of the paper's system) leave
    /// room for 2^27 / 66 = 2 033 601 rows, and the message says so.
    #[test]
    fn an_in_memory_recording_stops_at_its_cap_and_says_how_many_rows_fit() {
        let rows = MAX_MEMORY_VALUES / 66;
        assert_eq!(rows, 2_033_601);
        assert!(
            room_for_a_row(rows - 1, 66).is_ok(),
            "the last row that fits"
        );
        let e = room_for_a_row(rows, 66).unwrap_err().to_string();
        assert!(e.contains("66 columns, so at most 2033601 rows"), "{e}");
        assert!(room_for_a_row(MAX_MEMORY_VALUES - 1, 1).is_ok());
        assert!(room_for_a_row(MAX_MEMORY_VALUES, 1).is_err());
        assert!(room_for_a_row(usize::MAX, 2).is_err(), "no overflow");
    }
}
