//! `flexarm-cosim sweep` and `merge`: the sweep's command line (the sweep itself is
//! `flexarm_cosim::sweep`: the spec, the shards' runs, the merge of tables): the arguments, the
//! shard choice (`--shard`, `--shard-env`), `--jobs` threads, the files.

use anyhow::{Context, Result, bail};
use cosim_engine::{System, ssp};
use flexarm_cosim::sweep::{
    MAX_SHARD_BYTES, Progress, Spec, case_numbers, merge_tables, progress_bar, run_jobs, run_shard,
    summary_plot, write_table_parquet,
};
use std::path::PathBuf;
use std::sync::Arc;

/// `sweep`: a parameter sweep.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// The sweep spec, TOML: `system = "target/ssp/ifntsmc2.ssp"` (relative to the spec's
    /// folder), optional `stop = 5.0`, `samples = 10` (random draws per grid point, default 1),
    /// `seed = 1`; any number of `[[grid]]` tables with `name = "controller.ks1"` (a component's
    /// parameter) and `values = [40.0, 60.0]`, and of `[[random]]` tables with `name`, `min`,
    /// `max` (uniform in [min, max)). docs/master.md has more.
    pub spec: PathBuf,
    /// Output folder: sweep.csv, sweep.parquet and sweep.svg (or shard-i-of-N.csv with --shard).
    #[arg(long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Run only the cases of shard i of N (1-based), e.g. --shard 2/4.
    #[arg(long, conflicts_with = "shard_env")]
    pub shard: Option<String>,
    /// Run shard VALUE+1 of N, VALUE the 0-based index in the environment variable VAR, e.g.
    /// --shard-env JOB_COMPLETION_INDEX/16 in a Kubernetes Indexed Job (no shell needed).
    #[arg(long, value_name = "VAR/N")]
    pub shard_env: Option<String>,
    /// Run N shards on N threads of this process and merge them (default 1).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Keep every case's CSV (and its FMU log) under <out>/cases/.
    #[arg(long)]
    pub keep_cases: bool,
    /// With --shard: print one line per finished case on stdout (for a wrapper that counts
    /// them, as a progress bar over shard processes would).
    #[arg(long, hide = true)]
    pub progress_lines: bool,
}

/// `merge`: joins shard tables.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shard tables to join (shard-*-of-N.csv, each with its manifest shard-*-of-N.toml).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// The merged table; the typed table and the plot go beside it (.parquet, .svg).
    #[arg(long)]
    pub out: PathBuf,
    /// Write what is there when shards or cases are missing (they are named on stderr);
    /// without it a set that is not one whole sweep is refused and nothing is written.
    #[arg(long)]
    pub allow_partial: bool,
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

/// `--shard-env VAR/N`: shard (VAR's value + 1) of N.
fn shard_from_env(s: &str) -> Result<(usize, usize)> {
    let (var, n) = s
        .split_once('/')
        .with_context(|| format!("--shard-env {s}: expected VAR/N"))?;
    let value = std::env::var(var)
        .with_context(|| format!("--shard-env {s}: the environment variable {var} is not set"))?;
    let index: usize = value
        .trim()
        .parse()
        .with_context(|| format!("--shard-env {s}: {var} = {value:?} is not a 0-based index"))?;
    parse_shard(&format!("{}/{n}", index.saturating_add(1)))
        .with_context(|| format!("--shard-env {s} with {var} = {value}"))
}

/// Runs `merge`: checks that the shards are one whole sweep (docs/master.md, "Sweeps on a
/// cluster"), then writes the table, the typed table and the plot an unsharded run writes.
pub fn merge(a: &MergeArgs) -> Result<()> {
    let mut tables = Vec::new();
    let mut shards = Vec::new();
    for p in &a.shards {
        let len = std::fs::metadata(p)
            .with_context(|| format!("{}", p.display()))?
            .len();
        if len > MAX_SHARD_BYTES {
            bail!("{}: {len} bytes, more than {MAX_SHARD_BYTES}", p.display());
        }
        let table = std::fs::read_to_string(p).with_context(|| format!("{}", p.display()))?;
        let manifest = flexarm_cosim::shard::read(p)?;
        let rows = case_numbers(&table, p)?;
        shards.push((p.clone(), manifest, rows));
        tables.push(table);
    }
    let (sweep, gaps) = flexarm_cosim::shard::check(&shards)?;
    let missing = gaps.describe(sweep.shards, sweep.cases);
    if !gaps.is_empty() && !a.allow_partial {
        bail!(
            "not one whole sweep, nothing written: {missing} (--allow-partial writes what is there)"
        );
    }
    let spec = Spec::from_text(&shards[0].1.spec).context("the spec in the shards' manifests")?;
    let merged = merge_tables(&tables)?;
    std::fs::write(&a.out, &merged).with_context(|| format!("{}", a.out.display()))?;
    write_table_parquet(&spec, &merged, &a.out.with_extension("parquet"))?;
    summary_plot(&spec, &merged, &a.out.with_extension("svg"))?;
    println!(
        "{} (and .parquet, .svg): {} of {} cases",
        a.out.display(),
        merged.lines().count().saturating_sub(1),
        sweep.cases
    );
    if !gaps.is_empty() {
        eprintln!("merge: partial table: {missing}");
    }
    Ok(())
}

/// Runs `sweep`.
pub fn run(a: &SweepArgs) -> Result<()> {
    let spec = Spec::read(&a.spec)?;
    let started = std::time::Instant::now();
    // the output folder is made once the system opened: a missing system leaves nothing behind
    let create_out = || {
        std::fs::create_dir_all(&a.out)
            .with_context(|| format!("cannot create {}", a.out.display()))
    };
    let n = spec.case_count();
    let shard = match (&a.shard, &a.shard_env) {
        (Some(s), _) => Some(parse_shard(s)?),
        (None, Some(s)) => Some(shard_from_env(s)?),
        (None, None) => None,
    };
    if let Some((i, total)) = shard {
        let progress = if a.progress_lines {
            Progress::Lines
        } else {
            Progress::Quiet
        };
        let system = Arc::new(System::resolve(ssp::open(&spec.system)?)?);
        create_out()?;
        let table = run_shard(&spec, &system, (i, total), &a.out, a.keep_cases, &progress)?;
        let path = a.out.join(format!("shard-{i}-of-{total}.csv"));
        std::fs::write(&path, &table).with_context(|| format!("{}", path.display()))?;
        let manifest = flexarm_cosim::shard::Manifest {
            format: flexarm_cosim::shard::FORMAT,
            shard: i,
            sweep: flexarm_cosim::shard::identity(&spec.text, &spec.system, total, n)?,
            held: flexarm_cosim::shard::cases_of(i, total, n).collect(),
            spec: spec.text.clone(),
        };
        flexarm_cosim::shard::write(&manifest, &path)?;
        if !a.progress_lines {
            println!(
                "{}: {} of {n} cases, {:.2} s",
                path.display(),
                table.lines().count() - 1,
                started.elapsed().as_secs_f64()
            );
        }
        return Ok(());
    }
    if a.jobs == 0 || a.jobs > 256 {
        bail!("--jobs {}: between 1 and 256", a.jobs);
    }
    let bar = progress_bar(n);
    // the FMUs are unpacked and loaded once, not per case or per job
    let system = Arc::new(System::resolve(ssp::open(&spec.system)?)?);
    create_out()?;
    let table = run_jobs(
        &spec,
        &system,
        a.jobs,
        &a.out,
        a.keep_cases,
        &Progress::Bar(bar.clone()),
    )?;
    bar.finish_and_clear();
    let path = a.out.join("sweep.csv");
    std::fs::write(&path, &table).with_context(|| format!("{}", path.display()))?;
    let parquet = a.out.join("sweep.parquet");
    write_table_parquet(&spec, &table, &parquet)?;
    let plot = a.out.join("sweep.svg");
    summary_plot(&spec, &table, &plot)?;
    let failed = table.lines().skip(1).filter(|l| l.ends_with('"')).count();
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{} (and sweep.parquet): {n} cases ({failed} failed) in {wall:.2} s with {} job(s): {:.1} ms per case",
        path.display(),
        a.jobs,
        1e3 * wall / n.max(1) as f64
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shard_is_i_of_n_with_1_le_i_le_n() {
        assert_eq!(parse_shard("2/4").unwrap(), (2, 4));
        assert!(parse_shard("5/4").is_err() && parse_shard("0/4").is_err());
        assert!(
            parse_shard("x/4")
                .unwrap_err()
                .to_string()
                .contains("i is not a number")
        );
    }
}
