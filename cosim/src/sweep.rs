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
//! `shard-i-of-N.csv`; `flexarm-cosim merge` joins shards into the table an unsharded run
//! writes; `--jobs N` runs N shards as child processes of this binary and merges them (the
//! master's FMU message log is per process, so parallel cases live in separate processes).
//! A case that fails is a row with its error, not the end of the sweep.

use crate::compare::{read_series, recorded_run};
use crate::master::run;
use crate::metrics::figures;
use crate::simulate::apply_set;
use crate::ssp;
use crate::system::System;
use anyhow::{Context, Result, bail};
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The most cases one sweep may have (checked before anything runs).
pub const MAX_CASES: usize = 1_000_000;
/// The largest spec file read.
pub const MAX_SPEC_BYTES: u64 = 1 << 20;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub system: PathBuf,
    pub stop: Option<f64>,
    #[serde(default = "one")]
    pub samples: usize,
    #[serde(default = "one_u64")]
    pub seed: u64,
    #[serde(default)]
    pub grid: Vec<GridParameter>,
    #[serde(default)]
    pub random: Vec<RandomParameter>,
}

fn one() -> usize {
    1
}
fn one_u64() -> u64 {
    1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridParameter {
    pub name: String,
    pub values: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomParameter {
    pub name: String,
    pub min: f64,
    pub max: f64,
}

impl Spec {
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
        let mut spec: Spec =
            toml::from_str(&text).with_context(|| format!("sweep spec {}", path.display()))?;
        if spec.system.is_relative() {
            let dir = path.parent().unwrap_or(Path::new("."));
            spec.system = dir.join(&spec.system);
        }
        spec.check()
            .with_context(|| format!("sweep spec {}", path.display()))?;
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

#[derive(clap::Args)]
pub struct SweepArgs {
    /// The sweep spec (TOML; see `flexarm-cosim sweep --help` and the README).
    pub spec: PathBuf,
    /// Output folder: sweep.csv (or shard-i-of-N.csv with --shard).
    #[arg(long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Run only the cases of shard i of N (1-based), e.g. --shard 2/4.
    #[arg(long)]
    pub shard: Option<String>,
    /// Run N shards as child processes and merge them (default 1: in this process).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Keep every case's CSV under <out>/cases/.
    #[arg(long)]
    pub keep_cases: bool,
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shard tables to join (shard-*-of-N.csv).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// The merged table.
    #[arg(long)]
    pub out: PathBuf,
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let (i, n) = s
        .split_once('/')
        .with_context(|| format!("--shard {s}: expected i/N"))?;
    let (i, n): (usize, usize) = (
        i.trim()
            .parse()
            .with_context(|| format!("--shard {s}: i is not a number"))?,
        n.trim()
            .parse()
            .with_context(|| format!("--shard {s}: N is not a number"))?,
    );
    if n == 0 || i == 0 || i > n {
        bail!("--shard {s}: needs 1 <= i <= N");
    }
    Ok((i, n))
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

/// The parameters every case starts from (the system's files), per component.
type BaseParameters = Vec<Vec<(crate::model_info::VarInfo, crate::ssp::Value, String)>>;

/// One case: the system (loaded once per process) with the case's parameters on top of its
/// own, recorded, its figures.
fn run_case(
    system: &mut System,
    base: &BaseParameters,
    spec: &Spec,
    k: usize,
    stop: f64,
    dir: &Path,
    keep: bool,
) -> String {
    let values = spec.case(k);
    let mut row = k.to_string();
    for v in &values {
        let _ = write!(row, ",{}", ryu::Buffer::new().format(*v));
    }
    let result = (|| -> Result<String> {
        for (c, p) in system.components.iter_mut().zip(base) {
            c.parameters.clone_from(p);
        }
        for (name, v) in spec.names().iter().zip(&values) {
            apply_set(system, &format!("{name}={}", ryu::Buffer::new().format(*v)))?;
        }
        let opts = recorded_run(system, system.spec.start_time, stop);
        let csv = dir.join(format!("case-{k}.csv"));
        let r = run(system, &opts, &csv);
        let series = r.and_then(|_| read_series(&format!("case {k}"), &csv));
        if !keep {
            let _ = std::fs::remove_file(&csv);
            let _ = std::fs::remove_file(csv.with_extension("log"));
        }
        let s = series?;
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

/// Runs the cases of `shard` (i, N) in this process; returns the table's text.
fn run_shard(spec: &Spec, shard: (usize, usize), dir: &Path, keep: bool) -> Result<String> {
    // the FMUs are unpacked and loaded once per process, not per case
    let mut system = System::resolve(ssp::open(&spec.system)?)?;
    let base: BaseParameters = system
        .components
        .iter()
        .map(|c| c.parameters.clone())
        .collect();
    let stop = spec
        .stop
        .or(system.spec.stop_time)
        .context("no stop time (stop in the spec, or DefaultExperiment stopTime)")?;
    let cases = dir.join("cases");
    std::fs::create_dir_all(&cases)
        .with_context(|| format!("cannot create {}", cases.display()))?;
    let mut table = header(spec);
    table.push('\n');
    let n = spec.case_count();
    for k in (0..n).filter(|k| k % shard.1 == shard.0 - 1) {
        table.push_str(&run_case(&mut system, &base, spec, k, stop, &cases, keep));
        table.push('\n');
    }
    Ok(table)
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
fn summary_plot(spec: &Spec, table: &str, path: &Path) -> Result<()> {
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

pub fn merge_cli(a: &MergeArgs) -> Result<()> {
    let tables = a
        .shards
        .iter()
        .map(|p| std::fs::read_to_string(p).with_context(|| format!("{}", p.display())))
        .collect::<Result<Vec<_>>>()?;
    let merged = merge_tables(&tables)?;
    std::fs::write(&a.out, &merged).with_context(|| format!("{}", a.out.display()))?;
    println!(
        "{}: {} cases",
        a.out.display(),
        merged.lines().count().saturating_sub(1)
    );
    Ok(())
}

pub fn run_cli(a: &SweepArgs) -> Result<()> {
    let spec = Spec::read(&a.spec)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let started = std::time::Instant::now();
    let n = spec.case_count();
    if let Some(s) = &a.shard {
        let (i, total) = parse_shard(s)?;
        let table = run_shard(&spec, (i, total), &a.out, a.keep_cases)?;
        let path = a.out.join(format!("shard-{i}-of-{total}.csv"));
        std::fs::write(&path, &table).with_context(|| format!("{}", path.display()))?;
        println!(
            "{}: {} of {n} cases, {:.2} s",
            path.display(),
            table.lines().count() - 1,
            started.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    if a.jobs == 0 || a.jobs > 256 {
        bail!("--jobs {}: between 1 and 256", a.jobs);
    }
    let table = if a.jobs == 1 {
        run_shard(&spec, (1, 1), &a.out, a.keep_cases)?
    } else {
        let exe = std::env::current_exe().context("cannot find this program to start the jobs")?;
        let children: Vec<_> = (1..=a.jobs)
            .map(|i| {
                let mut c = std::process::Command::new(&exe);
                c.arg("sweep")
                    .arg(&a.spec)
                    .arg("--out")
                    .arg(&a.out)
                    .arg("--shard")
                    .arg(format!("{i}/{}", a.jobs))
                    .stdout(std::process::Stdio::null());
                if a.keep_cases {
                    c.arg("--keep-cases");
                }
                c.spawn().with_context(|| format!("cannot start job {i}"))
            })
            .collect::<Result<_>>()?;
        for (i, mut c) in children.into_iter().enumerate() {
            let status = c.wait()?;
            if !status.success() {
                bail!("job {} of {} failed ({status})", i + 1, a.jobs);
            }
        }
        let tables = (1..=a.jobs)
            .map(|i| {
                let p = a.out.join(format!("shard-{i}-of-{}.csv", a.jobs));
                std::fs::read_to_string(&p).with_context(|| format!("{}", p.display()))
            })
            .collect::<Result<Vec<_>>>()?;
        merge_tables(&tables)?
    };
    let path = a.out.join("sweep.csv");
    std::fs::write(&path, &table).with_context(|| format!("{}", path.display()))?;
    let plot = a.out.join("sweep.svg");
    summary_plot(&spec, &table, &plot)?;
    let failed = table.lines().skip(1).filter(|l| l.ends_with('"')).count();
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{}: {n} cases ({failed} failed) in {wall:.2} s with {} job(s): {:.1} ms per case",
        path.display(),
        a.jobs,
        1e3 * wall / n.max(1) as f64
    );
    Ok(())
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
        assert_eq!(parse_shard("2/4").unwrap(), (2, 4));
        assert!(parse_shard("5/4").is_err() && parse_shard("0/4").is_err());
    }
}
