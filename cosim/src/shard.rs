//! What a sweep shard is (docs/master.md, "Sweeps on a cluster"): beside each
//! `shard-i-of-N.csv` a manifest `shard-i-of-N.toml` says which sweep it belongs to (the spec's
//! text and its SHA-256, the SHA-256 of the system's files, the build of the binary that ran
//! it), which shard it is (i of N) and which cases its table holds. `merge` reads the
//! manifests and refuses a set that is not one whole sweep, naming the missing shards, the
//! missing cases and each foreign shard with the field that differs.

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The manifest format this build writes and reads.
pub const FORMAT: u32 = 1;
/// The largest manifest read (its spec is at most `sweep::MAX_SPEC_BYTES`, its case list at most
/// `sweep::MAX_CASES` numbers).
pub const MAX_MANIFEST_BYTES: u64 = 16 << 20;
/// The largest system file hashed (an .ssp and everything under a system folder, each).
pub const MAX_SYSTEM_FILE_BYTES: u64 = 1 << 30;
/// Most files under a system folder that are hashed.
pub const MAX_SYSTEM_FILES: usize = 10_000;
/// Missing cases named in an error (the rest counted).
const NAMED: usize = 10;

/// The identity of one sweep: equal for every shard of it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sweep {
    /// SHA-256 of the spec file's bytes.
    pub spec_sha256: String,
    /// SHA-256 over the system's files (path and bytes of each, in path order).
    pub system_sha256: String,
    /// The binary that ran the shard: its name, version and SHA-256.
    pub build: String,
    /// The number of shards N.
    pub shards: usize,
    /// The sweep's case count.
    pub cases: usize,
}

/// The manifest of one shard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// `FORMAT`.
    pub format: u32,
    /// Which shard, 1..=N.
    pub shard: usize,
    /// The sweep it belongs to.
    pub sweep: Sweep,
    /// The case numbers its table holds.
    pub held: Vec<usize>,
    /// The spec's text (merge writes the typed table and the plot from it).
    pub spec: String,
}

fn hex(digest: impl AsRef<[u8]>) -> String {
    digest.as_ref().iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 of a file's bytes, refusing one above `MAX_SYSTEM_FILE_BYTES`.
fn file_digest(path: &Path) -> Result<[u8; 32]> {
    let len = std::fs::metadata(path)
        .with_context(|| format!("{}", path.display()))?
        .len();
    if len > MAX_SYSTEM_FILE_BYTES {
        bail!(
            "{}: {len} bytes, more than the {MAX_SYSTEM_FILE_BYTES} a shard's identity hashes",
            path.display()
        );
    }
    let bytes = std::fs::read(path).with_context(|| format!("{}", path.display()))?;
    Ok(Sha256::digest(bytes).into())
}

/// SHA-256 over the system: an .ssp or .ssd file's bytes, or for a folder every file under it
/// (relative path and bytes, in path order).
pub fn system_digest(system: &Path) -> Result<String> {
    if !system.is_dir() {
        return Ok(hex(file_digest(system)?));
    }
    let mut files = Vec::new();
    let mut stack = vec![system.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).with_context(|| format!("{}", dir.display()))? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                files.push(path);
            }
            if files.len() > MAX_SYSTEM_FILES {
                bail!(
                    "{}: more than {MAX_SYSTEM_FILES} files to hash",
                    system.display()
                );
            }
        }
    }
    files.sort();
    let mut all = Sha256::new();
    for f in &files {
        let rel = f.strip_prefix(system).unwrap_or(f);
        all.update(rel.to_string_lossy().as_bytes());
        all.update([0]);
        all.update(file_digest(f)?);
    }
    Ok(hex(all.finalize()))
}

/// The running binary: name, version and the SHA-256 of its file.
pub fn build_id() -> Result<String> {
    let exe = std::env::current_exe().context("the running binary's path")?;
    Ok(format!(
        "flexarm-cosim {} {}",
        env!("CARGO_PKG_VERSION"),
        hex(file_digest(&exe)?)
    ))
}

/// The identity of the sweep of `spec_text` over `system` in `shards` shards of `cases` cases.
pub fn identity(spec_text: &str, system: &Path, shards: usize, cases: usize) -> Result<Sweep> {
    Ok(Sweep {
        spec_sha256: hex(Sha256::digest(spec_text.as_bytes())),
        system_sha256: system_digest(system)?,
        build: build_id()?,
        shards,
        cases,
    })
}

/// The cases shard i of N holds: k < cases with k mod N = i - 1.
pub fn cases_of(shard: usize, shards: usize, cases: usize) -> impl Iterator<Item = usize> {
    (shard - 1..cases).step_by(shards)
}

/// The manifest path beside a shard table: shard-i-of-N.csv -> shard-i-of-N.toml.
pub fn manifest_path(table: &Path) -> PathBuf {
    table.with_extension("toml")
}

/// Writes `m` beside `table`.
pub fn write(m: &Manifest, table: &Path) -> Result<()> {
    let path = manifest_path(table);
    let text = toml::to_string(m).context("the shard manifest")?;
    std::fs::write(&path, text).with_context(|| format!("{}", path.display()))
}

/// Reads the manifest beside `table`.
pub fn read(table: &Path) -> Result<Manifest> {
    let path = manifest_path(table);
    let len = std::fs::metadata(&path)
        .with_context(|| {
            format!(
                "{} has no manifest {} beside it (not a shard of this build's sweep)",
                table.display(),
                path.display()
            )
        })?
        .len();
    if len > MAX_MANIFEST_BYTES {
        bail!(
            "{}: {len} bytes, more than {MAX_MANIFEST_BYTES}",
            path.display()
        );
    }
    let text = std::fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let m: Manifest = toml::from_str(&text).with_context(|| format!("{}", path.display()))?;
    if m.format != FORMAT {
        bail!(
            "{}: manifest format {}, this build reads {FORMAT}",
            path.display(),
            m.format
        );
    }
    Ok(m)
}

/// What a set of shards lacks to be one whole sweep.
#[derive(Debug, Default, PartialEq)]
pub struct Gaps {
    /// Shard numbers of 1..=N with no table.
    pub missing_shards: Vec<usize>,
    /// Cases of 0..n in no table.
    pub missing_cases: Vec<usize>,
}

impl Gaps {
    /// Nothing is missing.
    pub fn is_empty(&self) -> bool {
        self.missing_shards.is_empty() && self.missing_cases.is_empty()
    }

    /// A sentence naming what is missing.
    pub fn describe(&self, shards: usize, cases: usize) -> String {
        let list = |v: &[usize]| {
            let mut s: Vec<String> = v.iter().take(NAMED).map(|x| x.to_string()).collect();
            if v.len() > NAMED {
                s.push(format!("and {} more", v.len() - NAMED));
            }
            s.join(", ")
        };
        let mut parts = Vec::new();
        if !self.missing_shards.is_empty() {
            parts.push(format!(
                "shard(s) {} of {shards} missing",
                list(&self.missing_shards)
            ));
        }
        if !self.missing_cases.is_empty() {
            parts.push(format!(
                "{} of {cases} cases missing (case {})",
                self.missing_cases.len(),
                list(&self.missing_cases)
            ));
        }
        parts.join("; ")
    }
}

/// Checks that the shards (each a table path, its manifest and the case numbers its table
/// holds) belong to one sweep and agree with their manifests. A foreign shard, a shard given
/// twice, a table that does not hold what its manifest says: an error naming the file. What is
/// missing from the whole sweep is returned, for the caller to refuse or to report.
pub fn check(shards: &[(PathBuf, Manifest, Vec<usize>)]) -> Result<(Sweep, Gaps)> {
    let Some((first_path, first, _)) = shards.first() else {
        bail!("no shards given");
    };
    let sweep = first.sweep.clone();
    let fields = |s: &Sweep| {
        [
            ("spec (SHA-256 of the spec file)", s.spec_sha256.clone()),
            ("system (SHA-256 of its files)", s.system_sha256.clone()),
            ("build", s.build.clone()),
            ("shard count N", s.shards.to_string()),
            ("case count", s.cases.to_string()),
        ]
    };
    let mut seen = BTreeSet::new();
    for (path, m, rows) in shards {
        for ((what, a), (_, b)) in fields(&m.sweep).into_iter().zip(fields(&sweep)) {
            if a != b {
                bail!(
                    "{} is a shard of another sweep than {}: its {what} is {a}, not {b}",
                    path.display(),
                    first_path.display()
                );
            }
        }
        if !(1..=sweep.shards).contains(&m.shard) {
            bail!("{}: shard {} of {}", path.display(), m.shard, sweep.shards);
        }
        if !seen.insert(m.shard) {
            bail!(
                "{}: shard {} of {} given twice",
                path.display(),
                m.shard,
                sweep.shards
            );
        }
        let expected: Vec<usize> = cases_of(m.shard, sweep.shards, sweep.cases).collect();
        if m.held != expected {
            bail!(
                "{}: its manifest lists other cases than shard {} of {} holds",
                path.display(),
                m.shard,
                sweep.shards
            );
        }
        if *rows != m.held {
            let missing: Vec<usize> = m
                .held
                .iter()
                .filter(|k| !rows.contains(k))
                .copied()
                .collect();
            bail!(
                "{}: the table does not hold the cases its manifest lists ({} rows for {} cases{})",
                path.display(),
                rows.len(),
                m.held.len(),
                if missing.is_empty() {
                    String::new()
                } else {
                    format!(", case {} missing", missing[0])
                }
            );
        }
    }
    let missing_shards: Vec<usize> = (1..=sweep.shards).filter(|i| !seen.contains(i)).collect();
    let missing_cases = missing_shards
        .iter()
        .flat_map(|&i| cases_of(i, sweep.shards, sweep.cases))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    Ok((
        sweep,
        Gaps {
            missing_shards,
            missing_cases,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(shards: usize, cases: usize) -> Sweep {
        Sweep {
            spec_sha256: "s".into(),
            system_sha256: "y".into(),
            build: "b".into(),
            shards,
            cases,
        }
    }

    fn shard(i: usize, s: &Sweep) -> (PathBuf, Manifest, Vec<usize>) {
        let held: Vec<usize> = cases_of(i, s.shards, s.cases).collect();
        (
            PathBuf::from(format!("shard-{i}-of-{}.csv", s.shards)),
            Manifest {
                format: FORMAT,
                shard: i,
                sweep: s.clone(),
                held: held.clone(),
                spec: String::new(),
            },
            held,
        )
    }

    #[test]
    fn a_whole_set_passes_and_a_partial_one_names_what_is_missing() {
        let s = sweep(4, 10);
        let all: Vec<_> = (1..=4).map(|i| shard(i, &s)).collect();
        assert_eq!(check(&all).unwrap().1, Gaps::default());
        let partial = vec![all[0].clone(), all[2].clone(), all[3].clone()];
        let (_, gaps) = check(&partial).unwrap();
        assert_eq!(gaps.missing_shards, [2]);
        assert_eq!(gaps.missing_cases, [1, 5, 9]);
        assert_eq!(
            gaps.describe(4, 10),
            "shard(s) 2 of 4 missing; 3 of 10 cases missing (case 1, 5, 9)"
        );
        // more shards than cases: the empty ones count too
        let s = sweep(5, 3);
        let some: Vec<_> = (1..=4).map(|i| shard(i, &s)).collect();
        let (_, gaps) = check(&some).unwrap();
        assert_eq!((gaps.missing_shards, gaps.missing_cases), (vec![5], vec![]));
    }

    #[test]
    fn a_foreign_twice_given_or_inconsistent_shard_is_refused_by_name() {
        let s = sweep(4, 10);
        let mut other = s.clone();
        other.spec_sha256 = "t".into();
        let set = vec![shard(1, &s), shard(2, &other)];
        let e = check(&set).unwrap_err().to_string();
        assert!(
            e.contains("shard-2-of-4.csv is a shard of another sweep") && e.contains("spec"),
            "{e}"
        );
        let mut built = s.clone();
        built.build = "c".into();
        let e = check(&[shard(1, &s), shard(3, &built)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("shard-3-of-4.csv") && e.contains("build"), "{e}");
        let e = check(&[shard(1, &s), shard(1, &s)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("given twice"), "{e}");
        let mut short = shard(2, &s);
        short.2.pop();
        let e = check(&[short]).unwrap_err().to_string();
        assert!(
            e.contains("does not hold the cases") && e.contains("case 9 missing"),
            "{e}"
        );
        assert!(check(&[]).is_err());
    }
}
