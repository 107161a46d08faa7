//! The README's crate graph (the `text` block under "Layout") is the workspace's: every edge it
//! draws is a dependency of that kind between workspace crates in `cargo metadata`, and every
//! such dependency is drawn. Notation: `A ──► B` and `B ◄── A` (A's normal dependency on B),
//! `A ┄┄► B` (a build dependency); a side may list several crates (`A, B ──► C, D`: each of A
//! and B depends on each of C and D); arrows chain (`A ◄── B ──► C`); statements on one line
//! are separated by two or more spaces; `(nothing)` stands for no crate.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

type Edges = BTreeSet<(String, String, &'static str)>;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The edges drawn in the README's graph block, and every crate it names.
fn drawn(readme: &str) -> (Edges, BTreeSet<String>) {
    let layout = &readme[readme.find("## Layout").expect("a Layout section")..];
    let start = layout
        .find("```text\n")
        .expect("a ```text block under Layout")
        + 8;
    let block = &layout[start..start + layout[start..].find("```").expect("closed")];
    let mut edges = Edges::new();
    let mut names = BTreeSet::new();
    for line in block.lines() {
        for statement in line.split("  ").map(str::trim).filter(|s| !s.is_empty()) {
            // sides and the arrows between them, in order
            let mut sides: Vec<Vec<String>> = Vec::new();
            let mut arrows = Vec::new();
            let mut rest = statement;
            loop {
                let next = ["──►", "◄──", "┄┄►"]
                    .iter()
                    .filter_map(|a| rest.find(a).map(|i| (i, *a)))
                    .min();
                let (side, arrow) = match next {
                    Some((i, a)) => (&rest[..i], Some(a)),
                    None => (rest, None),
                };
                let crates: Vec<String> = side
                    .split(',')
                    .map(str::trim)
                    .filter(|c| !c.is_empty() && *c != "(nothing)")
                    .map(String::from)
                    .collect();
                names.extend(crates.iter().cloned());
                sides.push(crates);
                match arrow {
                    Some(a) => {
                        arrows.push(a);
                        rest = &rest[rest.find(a).unwrap() + a.len()..];
                    }
                    None => break,
                }
            }
            for (k, arrow) in arrows.iter().enumerate() {
                let (from, to, kind) = match *arrow {
                    "──►" => (&sides[k], &sides[k + 1], "normal"),
                    "┄┄►" => (&sides[k], &sides[k + 1], "build"),
                    _ => (&sides[k + 1], &sides[k], "normal"),
                };
                for a in from {
                    for b in to {
                        edges.insert((a.clone(), b.clone(), kind));
                    }
                }
            }
        }
    }
    (edges, names)
}

/// The dependencies between workspace crates, by kind (dev-dependencies left out), and the
/// workspace's crates.
fn metadata() -> (Edges, BTreeSet<String>) {
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(root())
        .output()
        .expect("cargo metadata");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let packages = m["packages"].as_array().unwrap();
    let names: BTreeSet<String> = packages
        .iter()
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect();
    let mut edges = Edges::new();
    for p in packages {
        for d in p["dependencies"].as_array().unwrap() {
            let dep = d["name"].as_str().unwrap();
            let kind = match d["kind"].as_str() {
                None => "normal",
                Some("build") => "build",
                Some(_) => continue,
            };
            if names.contains(dep) {
                edges.insert((p["name"].as_str().unwrap().to_string(), dep.into(), kind));
            }
        }
    }
    (edges, names)
}

#[test]
fn the_readme_draws_the_workspace_crate_graph() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let (drawn, named) = drawn(&readme);
    let (actual, crates) = metadata();
    let missing: Vec<_> = actual.difference(&drawn).collect();
    let extra: Vec<_> = drawn.difference(&actual).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "dependencies not drawn: {missing:?}; drawn but not there: {extra:?}"
    );
    let unnamed: Vec<_> = crates.difference(&named).collect();
    let unknown: Vec<_> = named.difference(&crates).collect();
    assert!(
        unnamed.is_empty() && unknown.is_empty(),
        "workspace crates the graph leaves out: {unnamed:?}; names that are no crate: {unknown:?}"
    );
}

#[test]
fn the_graph_notation_reads_chains_lists_and_build_edges() {
    let (e, names) =
        drawn("## Layout\n```text\na ◄── b, c ──► d        e ┄┄► f\ng ──► (nothing)\n```\n");
    let want: Edges = [
        ("b", "a", "normal"),
        ("c", "a", "normal"),
        ("b", "d", "normal"),
        ("c", "d", "normal"),
        ("e", "f", "build"),
    ]
    .into_iter()
    .map(|(a, b, k)| (a.to_string(), b.to_string(), k))
    .collect();
    assert_eq!(e, want);
    assert_eq!(names.len(), 7);
}
