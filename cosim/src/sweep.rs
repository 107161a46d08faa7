//! `flexarm-cosim sweep SPEC`: many runs of one system over a grid and a seeded random sample
//! of any parameters of any components, one row of metrics per case.
//!
//! The spec (TOML):
//!
//! ```toml
//! system = "target/ssp/ifntsmc2.ssp"   # relative to the spec file's folder, or absolute
//! stop = 5.0                           # optional: the system's stop time otherwise
//! samples = 10                         # random draws per grid point (default 1)
//! seed = 1                             # of the random draws (default 1)
//! [[grid]]
//! name = "controller.ks1"              # component.variable, a parameter
//! values = [40.0, 60.0, 80.0]
//! [[random]]
//! name = "controller.eps"
//! min = 0.005                          # uniform in [min, max)
//! max = 0.02
//! ```
//!
//! Cases are numbered in a fixed order: the grid's cartesian product (the first grid
//! parameter varies slowest), each grid point `samples` times with its own random draws; case
//! k's draws come from a generator seeded with (seed, k), so a case is the same whichever
//! process runs it. `--shard i/N` runs the cases k with k mod N = i - 1 and writes
//! `shard-i-of-N.csv` with its manifest `shard-i-of-N.toml` (`shard.rs`); `flexarm-cosim merge`
//! checks that the shards are one whole sweep and joins them into what an unsharded run
//! writes; `--jobs N` runs N shards on N threads of this process and merges them (the
//! engine keeps each execution's FMU messages apart). A case that fails is a row with its
//! error, not the end of the sweep.
//!
//! The system is loaded once; each shard keeps one execution (one instance per component):
//! a case resets it with fmi2Reset, sets its parameters, runs and records in memory
//! (`Output::Memory`), and only its row of figures is kept. The table goes to `sweep.csv`
//! and, typed, to `sweep.parquet`; `sweep.svg` plots it.

use crate::compare::{recorded_run, series_from_table};
use crate::metrics::figures;
use anyhow::{Context, Result, bail};
use cosim_engine::{Execution, Output, System, run_on};
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most cases one sweep may have (checked before anything runs).
pub const MAX_CASES: usize = 1_000_000;
/// The largest spec file read.
pub const MAX_SPEC_BYTES: u64 = 1 << 20;

/// A sweep spec (TOML): the system, the run length, a grid and a random sample of parameters.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The system to run (.ssp, .ssd or a directory), relative to the spec.
    pub system: PathBuf,
    /// Stop time (s); the system's own when absent.
    pub stop: Option<f64>,
    /// Random cases per grid point.
    #[serde(default = "one")]
    pub samples: usize,
    /// The random sample's seed.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Parameters stepped over given values (every combination).
    #[serde(default)]
    pub grid: Vec<GridParameter>,
    /// Parameters drawn uniformly from a range.
    #[serde(default)]
    pub random: Vec<RandomParameter>,
    /// The spec file's text, as read (a shard's manifest carries it).
    #[serde(skip)]
    pub text: String,
}

fn one() -> usize {
    1
}
fn one_u64() -> u64 {
    1
}

/// One grid parameter.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridParameter {
    /// `component.variable`.
    pub name: String,
    /// Its values.
    pub values: Vec<f64>,
}

/// One random parameter.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomParameter {
    /// `component.variable`.
    pub name: String,
    /// The least value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

impl Spec {
    /// Reads and checks the spec at `path` (at most `MAX_SPEC_BYTES`).
    pub fn read(path: &Path) -> Result<Spec> {
        let len = std::fs::metadata(path)
            .with_context(|| format!("sweep spec {}", path.display()))?
            .len();
        if len > MAX_SPEC_BYTES {
            bail!(
                "sweep spec {}: {len} bytes, more than {MAX_SPEC_BYTES}",
                path.display()
            );
        }
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("sweep spec {}", path.display()))?;
        let mut spec =
            Self::from_text(&text).with_context(|| format!("sweep spec {}", path.display()))?;
        if spec.system.is_relative() {
            let dir = path.parent().unwrap_or(Path::new("."));
            spec.system = dir.join(&spec.system);
        }
        Ok(spec)
    }

    /// The spec of `text`, checked; its system path as written.
    pub fn from_text(text: &str) -> Result<Spec> {
        let mut spec: Spec = toml::from_str(text)?;
        spec.check()?;
        spec.text = text.to_string();
        Ok(spec)
    }

    fn check(&self) -> Result<()> {
        if self.samples == 0 {
            bail!("samples must be at least 1");
        }
        let mut names = std::collections::HashSet::new();
        for g in &self.grid {
            if g.values.is_empty() || g.values.iter().any(|x| !x.is_finite()) {
                bail!("grid {}: values must be finite and not empty", g.name);
            }
            if !names.insert(g.name.as_str()) {
                bail!("parameter {} is swept twice", g.name);
            }
        }
        for r in &self.random {
            if !(r.min.is_finite() && r.max.is_finite() && r.min < r.max) {
                bail!(
                    "random {}: needs finite min < max, got [{}, {}]",
                    r.name,
                    r.min,
                    r.max
                );
            }
            if !names.insert(r.name.as_str()) {
                bail!("parameter {} is swept twice", r.name);
            }
        }
        let n = self.case_count_f64();
        if n > MAX_CASES as f64 {
            bail!("{n:e} cases, more than the {MAX_CASES} a sweep may have");
        }
        Ok(())
    }

    fn case_count_f64(&self) -> f64 {
        self.grid
            .iter()
            .map(|g| g.values.len() as f64)
            .product::<f64>()
            * self.samples as f64
    }

    /// The number of cases (grid points times samples).
    pub fn case_count(&self) -> usize {
        self.case_count_f64() as usize
    }

    /// The parameter names, grid first, in column order.
    pub fn names(&self) -> Vec<&str> {
        self.grid
            .iter()
            .map(|g| g.name.as_str())
            .chain(self.random.iter().map(|r| r.name.as_str()))
            .collect()
    }

    /// The values of case `k` (same order as `names`).
    pub fn case(&self, k: usize) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.grid.len() + self.random.len());
        let mut rest = k / self.samples;
        let mut grid_idx = vec![0; self.grid.len()];
        for (i, g) in self.grid.iter().enumerate().rev() {
            grid_idx[i] = rest % g.values.len();
            rest /= g.values.len();
        }
        for (g, &i) in self.grid.iter().zip(&grid_idx) {
            values.push(g.values[i]);
        }
        let mut rng = fastrand::Rng::with_seed(
            self.seed
                .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                .wrapping_add(k as u64),
        );
        for r in &self.random {
            values.push(r.min + (r.max - r.min) * rng.f64());
        }
        values
    }
}

fn header(spec: &Spec) -> String {
    let mut h = String::from("case");
    for n in spec
        .names()
        .into_iter()
        .chain(crate::metrics::Figures::COLUMNS)
        .chain(["left_validity", "error"])
    {
        h.push(',');
        h.push_str(n);
    }
    h
}

/// What every case of a shard shares.
struct CaseContext<'a> {
    spec: &'a Spec,
    stop: f64,
    /// Where --keep-cases writes each case's CSV.
    dir: &'a Path,
    keep: bool,
}

/// One case: the system (loaded once) with the case's parameters on top of its own, run in
/// memory on the shard's execution (reset), its figures.
fn run_case(exec: &mut Execution, cx: &CaseContext<'_>, k: usize) -> String {
    let CaseContext {
        spec,
        stop,
        dir,
        keep,
    } = *cx;
    let values = spec.case(k);
    let mut row = k.to_string();
    for v in &values {
        let _ = write!(row, ",{}", ryu::Buffer::new().format(*v));
    }
    let result = (|| -> Result<String> {
        // the instances of the previous case reset, the parameters back to the system's
        if !exec.is_instantiated() {
            exec.reset()?;
        }
        for (name, v) in spec.names().iter().zip(&values) {
            exec.set_parameter_text(
                &format!("{name}={}", ryu::Buffer::new().format(*v)),
                "--set",
            )?;
        }
        let system = exec.system();
        let opts = recorded_run(system, system.experiment.start_time, stop);
        let name = format!("case {k}");
        // in memory; --keep-cases also writes the case's CSV (and its log)
        let (mut report, table) = run_on(exec, &opts, &Output::Memory)?;
        let table = table.context("an in-memory run returns its table")?;
        if keep {
            let csv = dir.join(format!("case-{k}.csv"));
            write_case_csv(&table, &csv)?;
            let log = cosim_engine::log_path(&csv);
            report
                .messages
                .write(&log)
                .with_context(|| format!("cannot write {}", log.display()))?;
        }
        let s = series_from_table(&name, &table)?;
        let f = figures(&s);
        let mut m = String::new();
        for x in f.values() {
            let _ = write!(m, ",{}", ryu::Buffer::new().format(x));
        }
        let _ = write!(m, ",{},", u8::from(s.left_validity));
        Ok(m)
    })();
    match result {
        Ok(m) => row + &m,
        Err(e) => {
            let text = format!("{e:#}").replace(['"', '\n', '\r'], " ");
            // empty figures and validity, then the error
            let empty = ",".repeat(crate::metrics::Figures::COLUMNS.len() + 1);
            row + &empty + &format!(",\"{text}\"")
        }
    }
}

/// A case's recorded columns as CSV (--keep-cases), numbers as the master writes them.
fn write_case_csv(table: &cosim_engine::Table, path: &Path) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record(&table.header)?;
    let rows = table.columns.first().map_or(0, Vec::len);
    let mut number = ryu::Buffer::new();
    for r in 0..rows {
        for c in &table.columns {
            w.write_field(number.format(c[r]))?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// How a shard reports finished cases: not at all, a progress bar, or one line per case on
/// stdout (a child of `--jobs`, read by its parent's bar).
/// How a shard reports its finished cases.
#[derive(Clone)]
pub enum Progress {
    /// Not at all.
    Quiet,
    /// On a progress bar.
    Bar(indicatif::ProgressBar),
    /// One line per case on stdout.
    Lines,
}

/// A bar counting `len` cases.
pub fn progress_bar(len: usize) -> indicatif::ProgressBar {
    let b = indicatif::ProgressBar::new(len as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b
}

/// Runs the cases of `shard` (i, N) of `system` on one execution; returns the table's text.
pub fn run_shard(
    spec: &Spec,
    system: &Arc<System>,
    shard: (usize, usize),
    dir: &Path,
    keep: bool,
    progress: &Progress,
) -> Result<String> {
    let stop = spec
        .stop
        .or(system.experiment.stop_time)
        .context("no stop time (stop in the spec, or DefaultExperiment stopTime)")?;
    let cases = dir.join("cases");
    if keep {
        std::fs::create_dir_all(&cases)
            .with_context(|| format!("cannot create {}", cases.display()))?;
    }
    let mut table = header(spec);
    table.push('\n');
    let n = spec.case_count();
    let step = system.experiment.step_size.unwrap_or(0.002);
    let mut exec = Execution::new(Arc::clone(system), step)?;
    let cx = CaseContext {
        spec,
        stop,
        dir: &cases,
        keep,
    };
    for k in (0..n).filter(|k| k % shard.1 == shard.0 - 1) {
        let row = run_case(&mut exec, &cx, k);
        table.push_str(&row);
        table.push('\n');
        match progress {
            Progress::Quiet => {}
            Progress::Bar(b) => b.inc(1),
            Progress::Lines => {
                use std::io::Write as _;
                let mut out = std::io::stdout().lock();
                let _ = writeln!(out, "case {k}");
                let _ = out.flush();
            }
        }
    }
    Ok(table)
}

/// Every case of `spec` on `system` with `jobs` threads (1 to 256), each a shard with its own
/// execution of the one loaded system, merged into the table one job writes (the same text,
/// byte for byte, whatever `jobs`). `dir` and `keep` as for `run_shard`.
pub fn run_jobs(
    spec: &Spec,
    system: &Arc<System>,
    jobs: usize,
    dir: &Path,
    keep: bool,
    progress: &Progress,
) -> Result<String> {
    if jobs == 0 || jobs > 256 {
        bail!("jobs {jobs}: between 1 and 256");
    }
    if jobs == 1 {
        return run_shard(spec, system, (1, 1), dir, keep, progress);
    }
    let tables = std::thread::scope(|scope| {
        let handles: Vec<_> = (1..=jobs)
            .map(|i| {
                let progress = progress.clone();
                scope.spawn(move || run_shard(spec, system, (i, jobs), dir, keep, &progress))
            })
            .collect();
        handles
            .into_iter()
            .enumerate()
            .map(|(i, h)| {
                h.join()
                    .map_err(|_| anyhow::anyhow!("job {} of {jobs} panicked", i + 1))?
            })
            .collect::<Result<Vec<_>>>()
    })?;
    merge_tables(&tables)
}

/// Joins shard tables: one header, rows sorted by case number.
pub fn merge_tables(tables: &[String]) -> Result<String> {
    let mut header: Option<&str> = None;
    let mut rows: Vec<(usize, &str)> = Vec::new();
    for (i, t) in tables.iter().enumerate() {
        let mut lines = t.lines();
        let h = lines
            .next()
            .with_context(|| format!("shard {} is empty", i + 1))?;
        match header {
            None => header = Some(h),
            Some(x) if x != h => bail!("shard {} has another header: {h}", i + 1),
            Some(_) => {}
        }
        for l in lines {
            let k: usize = l
                .split(',')
                .next()
                .and_then(|c| c.parse().ok())
                .with_context(|| format!("shard {}: a row without a case number: {l}", i + 1))?;
            rows.push((k, l));
        }
    }
    rows.sort_by_key(|r| r.0);
    if rows.windows(2).any(|w| w[0].0 == w[1].0) {
        bail!("a case appears in two shards");
    }
    let mut out = String::from(header.unwrap_or(""));
    out.push('\n');
    for (_, l) in rows {
        out.push_str(l);
        out.push('\n');
    }
    Ok(out)
}

/// The summary plot: joint-2 settling time and RMS tip deflection against each swept
/// parameter, one point per case that ran.
/// The sweep's plot: joint-2 settling and RMS tip deflection against each swept parameter.
pub fn summary_plot(spec: &Spec, table: &str, path: &Path) -> Result<()> {
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n);
    let (Some(settle2), Some(rms)) = (col("settle2"), col("rms_w")) else {
        return Ok(());
    };
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let mut panels = Vec::new();
    for (j, name) in spec.names().iter().enumerate() {
        for (m, label, unit) in [
            (settle2, "settling time, joint 2", "s"),
            (rms, "RMS tip deflection", "m"),
        ] {
            let pts = rows
                .iter()
                .filter(|r| r.len() > m)
                .map(|r| (r[1 + j], r[m]))
                .collect();
            panels.push(crate::plots::ScatterPanel {
                title: format!("{label} against {name}"),
                x_label: name.to_string(),
                y_label: unit.to_string(),
                points: pts,
            });
        }
    }
    if panels.is_empty() {
        return Ok(());
    }
    let title = format!("sweep of {} ({} cases)", spec.system.display(), rows.len());
    crate::plots::scatter(path, &title, 2, &panels)
}

/// The case numbers of a shard table's rows, in order.
/// The case numbers of a shard table's rows.
pub fn case_numbers(table: &str, path: &Path) -> Result<Vec<usize>> {
    table
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .next()
                .and_then(|c| c.parse().ok())
                .with_context(|| format!("{}: a row without a case number: {l}", path.display()))
        })
        .collect()
}

/// The largest shard table `merge` reads.
pub const MAX_SHARD_BYTES: u64 = 1 << 30;

/// The sweep's table as Parquet: `case` INT64, the swept parameters DOUBLE, the figures
/// DOUBLE and `left_validity` BOOLEAN (both null for a case that failed), `error` UTF-8 (null
/// for a case that ran); the same rows as sweep.csv, in the same order.
pub fn write_table_parquet(spec: &Spec, table: &str, path: &Path) -> Result<()> {
    use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::writer::SerializedFileWriter;
    let shown = path.display().to_string();
    let params = spec.names().len();
    let figures = crate::metrics::Figures::COLUMNS.len();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(table.as_bytes());
    let header: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    if header.len() != 1 + params + figures + 2 {
        bail!(
            "{shown}: the table has {} columns, expected {}",
            header.len(),
            1 + params + figures + 2
        );
    }
    let mut case = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); params];
    // figures: values and definition levels (1 = present, 0 = null)
    let mut figs: Vec<(Vec<f64>, Vec<i16>)> = vec![(Vec::new(), Vec::new()); figures];
    let mut valid: (Vec<bool>, Vec<i16>) = (Vec::new(), Vec::new());
    let mut error: (Vec<ByteArray>, Vec<i16>) = (Vec::new(), Vec::new());
    for (r, rec) in reader.records().enumerate() {
        let rec = rec.with_context(|| format!("{shown}: row {}", r + 1))?;
        let num = |i: usize| -> Result<f64> {
            rec[i]
                .parse()
                .with_context(|| format!("{shown}: row {}, {}: {:?}", r + 1, header[i], &rec[i]))
        };
        case.push(
            rec[0]
                .parse::<i64>()
                .with_context(|| format!("{shown}: row {}: case {:?}", r + 1, &rec[0]))?,
        );
        for (p, col) in values.iter_mut().enumerate() {
            col.push(num(1 + p)?);
        }
        for (f, (vals, defs)) in figs.iter_mut().enumerate() {
            let i = 1 + params + f;
            if rec[i].is_empty() {
                defs.push(0);
            } else {
                vals.push(num(i)?);
                defs.push(1);
            }
        }
        let v = &rec[1 + params + figures];
        if v.is_empty() {
            valid.1.push(0);
        } else {
            valid.0.push(v != "0");
            valid.1.push(1);
        }
        let e = &rec[2 + params + figures];
        if e.is_empty() {
            error.1.push(0);
        } else {
            error.0.push(ByteArray::from(e));
            error.1.push(1);
        }
    }
    let schema = sweep_schema(&header, params, figures)?;
    // a sweep's table repeats parameter values and error texts: a dictionary pays here
    let props = cosim_engine::parquet_properties(true);
    let file = std::fs::File::create(path).with_context(|| format!("cannot write {shown}"))?;
    let mut writer = SerializedFileWriter::new(std::io::BufWriter::new(file), schema, props)?;
    let mut group = writer.next_row_group()?;
    let mut column = 0usize;
    while let Some(mut col) = group.next_column()? {
        if column == 0 {
            col.typed::<Int64Type>().write_batch(&case, None, None)?;
        } else if column <= params {
            col.typed::<DoubleType>()
                .write_batch(&values[column - 1], None, None)?;
        } else if column <= params + figures {
            let (v, d) = &figs[column - 1 - params];
            col.typed::<DoubleType>().write_batch(v, Some(d), None)?;
        } else if column == params + figures + 1 {
            col.typed::<BoolType>()
                .write_batch(&valid.0, Some(&valid.1), None)?;
        } else {
            col.typed::<ByteArrayType>()
                .write_batch(&error.0, Some(&error.1), None)?;
        }
        col.close()?;
        column += 1;
    }
    group.close()?;
    writer
        .close()
        .with_context(|| format!("{shown}: writing the Parquet footer"))?;
    Ok(())
}

/// The Parquet schema of the sweep's table (`write_table_parquet`) with the CSV's `header`.
fn sweep_schema(
    header: &[String],
    params: usize,
    figures: usize,
) -> Result<std::sync::Arc<parquet::schema::types::Type>> {
    use parquet::basic::{LogicalType, Repetition, Type as Physical};
    use parquet::schema::types::Type;
    use std::sync::Arc;
    let field = |name: &str, ty: Physical, rep: Repetition| -> Result<Arc<Type>> {
        let mut b = Type::primitive_type_builder(name, ty).with_repetition(rep);
        if ty == Physical::BYTE_ARRAY {
            b = b.with_logical_type(Some(LogicalType::String));
        }
        Ok(Arc::new(b.build()?))
    };
    let mut fields = vec![field("case", Physical::INT64, Repetition::REQUIRED)?];
    for h in &header[1..1 + params] {
        fields.push(field(h, Physical::DOUBLE, Repetition::REQUIRED)?);
    }
    for h in &header[1 + params..1 + params + figures] {
        fields.push(field(h, Physical::DOUBLE, Repetition::OPTIONAL)?);
    }
    fields.push(field(
        "left_validity",
        Physical::BOOLEAN,
        Repetition::OPTIONAL,
    )?);
    fields.push(field("error", Physical::BYTE_ARRAY, Repetition::OPTIONAL)?);
    Ok(Arc::new(
        Type::group_type_builder("sweep")
            .with_fields(fields)
            .build()?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> Result<Spec> {
        let s: Spec = toml::from_str(text)?;
        s.check()?;
        Ok(s)
    }

    #[test]
    fn cases_enumerate_the_grid_and_draw_reproducibly() {
        let s = spec(
            r#"system = "x.ssp"
samples = 2
seed = 7
[[grid]]
name = "a.x"
values = [1.0, 2.0]
[[grid]]
name = "b.y"
values = [10.0, 20.0, 30.0]
[[random]]
name = "c.z"
min = 0.0
max = 1.0
"#,
        )
        .unwrap();
        assert_eq!(s.case_count(), 12);
        assert_eq!(s.names(), vec!["a.x", "b.y", "c.z"]);
        // the first grid parameter varies slowest; each grid point `samples` times
        let grid: Vec<(f64, f64)> = (0..12).map(|k| (s.case(k)[0], s.case(k)[1])).collect();
        assert_eq!(
            &grid[..4],
            &[(1.0, 10.0), (1.0, 10.0), (1.0, 20.0), (1.0, 20.0)]
        );
        assert_eq!(grid[11], (2.0, 30.0));
        // draws in [min, max), different per case, the same on every call
        let z: Vec<f64> = (0..12).map(|k| s.case(k)[2]).collect();
        assert!(z.iter().all(|x| (0.0..1.0).contains(x)));
        assert_ne!(z[0], z[1]);
        assert_eq!(s.case(5), s.case(5));
    }

    #[test]
    fn bad_specs_are_named() {
        for (text, needle) in [
            ("system = \"x\"\nsamples = 0", "samples must be at least 1"),
            (
                "system = \"x\"\n[[grid]]\nname = \"a.b\"\nvalues = []",
                "values must be finite",
            ),
            (
                "system = \"x\"\n[[random]]\nname = \"a.b\"\nmin = 2.0\nmax = 1.0",
                "min < max",
            ),
            (
                "system = \"x\"\n[[grid]]\nname = \"a.b\"\nvalues = [1.0]\n[[random]]\nname = \"a.b\"\nmin = 0.0\nmax = 1.0",
                "swept twice",
            ),
            ("system = \"x\"\nsamples = 2000000", "more than the 1000000"),
            ("system = \"x\"\nbogus = 1", "unknown field"),
        ] {
            let e = format!("{:#}", spec(text).unwrap_err());
            assert!(e.contains(needle), "{e} should say {needle}");
        }
    }

    #[test]
    fn merging_sorts_by_case_and_refuses_mismatches() {
        let a = "case,x\n0,a\n2,c\n".to_string();
        let b = "case,x\n1,b\n".to_string();
        assert_eq!(
            merge_tables(&[a.clone(), b]).unwrap(),
            "case,x\n0,a\n1,b\n2,c\n"
        );
        assert!(merge_tables(&[a.clone(), "case,y\n1,b\n".into()]).is_err());
        assert!(
            merge_tables(&[a.clone(), a])
                .unwrap_err()
                .to_string()
                .contains("two shards")
        );
    }
}
