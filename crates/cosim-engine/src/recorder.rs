//! What a run records and where it goes: the chosen variables (or every output of every
//! component) at each communication point, as one row, into a CSV file, a Parquet file or
//! memory.
//!
//! - CSV (any other extension): a header `time,component.variable,...`, each number the
//!   shortest text that reads back to the same double (ryu), written straight into the csv
//!   writer's buffer; Integer as decimal, Boolean as 0/1.
//! - Parquet (`.parquet`): one column per variable, `time` and Reals as DOUBLE, Integers as
//!   INT32, Booleans as BOOLEAN, all REQUIRED, Snappy-compressed; a row group every
//!   `ROW_GROUP_ROWS` rows, so the memory held is bounded whatever the run's length. The values
//!   are the doubles themselves (no text), which is what makes recording every output cheap.
//! - memory (the sweep's cases): every column as f64, bounded by `MAX_MEMORY_VALUES`.
//!
//! The recorder is an observer: it records a row at every communication point; whatever the
//! sink, it writes what was recorded when the run ends, also after a failed step.

use crate::Result;
use crate::description::VarType;
use crate::error::{Context as _, err, fail};
use crate::observer::{Observer, ObserverResult, Point, RunStart};
use crate::system::System;
use crate::view::View;
use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, DoubleType, Int32Type};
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
    fn resolve(system: &System, chosen: Option<&[String]>) -> Result<Self> {
        let mut header = vec!["time".to_string()];
        let mut columns = Vec::new();
        match chosen {
            None => {
                for (ci, c) in system.components.iter().enumerate() {
                    for v in c
                        .description()
                        .outputs()
                        .filter(|v| v.ty != VarType::String)
                    {
                        header.push(format!("{}.{}", c.name, v.name));
                        columns.push((ci, v.vr, v.ty));
                    }
                }
            }
            Some(names) => {
                for n in names {
                    let (ci, v) = system.variable(n)?;
                    if v.ty == VarType::String {
                        return Err(crate::Error::Variable(format!(
                            "variable {n}: String variables are not recorded"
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

/// A Parquet file being written: the current row group's columns.
struct ParquetSink {
    writer: SerializedFileWriter<BufWriter<File>>,
    types: Vec<VarType>,
    time: Vec<f64>,
    reals: Vec<Vec<f64>>,
    ints: Vec<Vec<i32>>,
    bools: Vec<Vec<bool>>,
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
        for (name, ty) in header[1..].iter().zip(types) {
            let physical = match ty {
                VarType::Real => PhysicalType::DOUBLE,
                VarType::Integer => PhysicalType::INT32,
                VarType::Boolean => PhysicalType::BOOLEAN,
                VarType::String => fail!(Observer, "{name}: String variables are not recorded"),
            };
            fields.push(Arc::new(
                Type::primitive_type_builder(name, physical)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .map_err(observer)?,
            ));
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
        let count = |t: VarType| types.iter().filter(|&&x| x == t).count();
        Ok(ParquetSink {
            writer,
            types: types.to_vec(),
            time: Vec::with_capacity(ROW_GROUP_ROWS),
            reals: vec![Vec::with_capacity(ROW_GROUP_ROWS); count(VarType::Real)],
            ints: vec![Vec::new(); count(VarType::Integer)],
            bools: vec![Vec::new(); count(VarType::Boolean)],
            path: path.to_path_buf(),
        })
    }

    fn push(&mut self, t: f64, values: &[Sample]) -> Result<()> {
        self.time.push(t);
        let (mut r, mut i, mut b) = (0, 0, 0);
        for v in values {
            match *v {
                Sample::Real(x) => {
                    self.reals[r].push(x);
                    r += 1;
                }
                Sample::Integer(x) => {
                    self.ints[i].push(x);
                    i += 1;
                }
                Sample::Boolean(x) => {
                    self.bools[b].push(x);
                    b += 1;
                }
            }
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
        let shown = self.path.display().to_string();
        let mut group = self.writer.next_row_group().map_err(observer)?;
        let (mut r, mut i, mut b) = (0, 0, 0);
        let mut column = 0usize;
        while let Some(mut col) = group.next_column().map_err(observer)? {
            if column == 0 {
                col.typed::<DoubleType>()
                    .write_batch(&self.time, None, None)
                    .map_err(observer)?;
            } else {
                match self.types[column - 1] {
                    VarType::Real => {
                        col.typed::<DoubleType>()
                            .write_batch(&self.reals[r], None, None)
                            .map_err(observer)?;
                        r += 1;
                    }
                    VarType::Integer => {
                        col.typed::<Int32Type>()
                            .write_batch(&self.ints[i], None, None)
                            .map_err(observer)?;
                        i += 1;
                    }
                    VarType::Boolean => {
                        col.typed::<BoolType>()
                            .write_batch(&self.bools[b], None, None)
                            .map_err(observer)?;
                        b += 1;
                    }
                    VarType::String => unreachable!("refused when the sink was created"),
                }
            }
            col.close().map_err(observer)?;
            column += 1;
        }
        group.close().with_kind(crate::Error::Observer, || {
            format!("{shown}: writing a row group")
        })?;
        self.time.clear();
        self.reals.iter_mut().for_each(Vec::clear);
        self.ints.iter_mut().for_each(Vec::clear);
        self.bools.iter_mut().for_each(Vec::clear);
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

/// A sample read for one column.
#[derive(Clone, Copy, Debug)]
enum Sample {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// Records rows of a run into its `Output`.
pub struct Recorder {
    path: Option<PathBuf>,
    cols: Columns,
    sink: Sink,
    rows: usize,
    buffer: Vec<f64>,
    values: Vec<Sample>,
}

impl Recorder {
    /// The recorder for `system`'s chosen variables (None: every output), creating the
    /// output file (and its folder) now, so that a path that cannot be written fails before
    /// the run.
    pub fn new(system: &System, out: &Output, chosen: Option<&[String]>) -> crate::Result<Self> {
        Self::create(system, out, chosen)
    }

    fn create(system: &System, out: &Output, chosen: Option<&[String]>) -> Result<Self> {
        let cols = Columns::resolve(system, chosen)?;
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
            .resize(self.cols.columns.len(), Sample::Real(0.0));
        for (ci, first, vrs) in &self.cols.real_runs {
            self.buffer.resize(vrs.len(), 0.0);
            fmus.get_real(*ci, vrs, &mut self.buffer)?;
            for (k, x) in self.buffer.iter().enumerate() {
                self.values[first + k] = Sample::Real(*x);
            }
        }
        for (k, &(ci, vr, ty)) in self.cols.columns.iter().enumerate() {
            let mut x = [0];
            match ty {
                VarType::Real => {}
                VarType::Integer => {
                    fmus.get_integer(ci, &[vr], &mut x)?;
                    self.values[k] = Sample::Integer(x[0]);
                }
                VarType::Boolean => {
                    let mut b = [false];
                    fmus.get_boolean(ci, &[vr], &mut b)?;
                    self.values[k] = Sample::Boolean(b[0]);
                }
                VarType::String => fail!(Observer, "String variables are not recorded"),
            }
        }
        match &mut self.sink {
            Sink::Csv(w) => {
                let mut number = ryu::Buffer::new();
                let mut int = itoa::Buffer::new();
                w.write_all(number.format(t).as_bytes()).map_err(observer)?;
                for v in &self.values {
                    w.write_all(b",").map_err(observer)?;
                    let text = match *v {
                        Sample::Real(x) => number.format(x),
                        Sample::Integer(x) => int.format(x),
                        Sample::Boolean(x) => {
                            if x {
                                "1"
                            } else {
                                "0"
                            }
                        }
                    };
                    w.write_all(text.as_bytes()).map_err(observer)?;
                }
                w.write_all(b"\n").map_err(observer)?;
            }
            Sink::Parquet(p) => p.push(t, &self.values)?,
            Sink::Done => fail!(Observer, "the recording was already written out"),
            Sink::Memory(cols) => {
                room_for_a_row(self.rows, cols.len())?;
                cols[0].push(t);
                for (c, v) in cols[1..].iter_mut().zip(&self.values) {
                    c.push(match *v {
                        Sample::Real(x) => x,
                        Sample::Integer(x) => x as f64,
                        Sample::Boolean(x) => f64::from(u8::from(x)),
                    });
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
