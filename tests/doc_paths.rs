//! Every repository path that README.md and docs/*.md name exists: a path written from the
//! repository root (starting with one of the top-level folders below, or naming a top-level
//! file) must be a file or folder of the checkout. Generated paths (`target/`, `out/`),
//! patterns (`*`, `<name>`) and paths inside other projects are not checked.

use std::path::{Path, PathBuf};

const TOP: [&str; 16] = [
    "src/",
    "crates/",
    "cosim/",
    "fmus/",
    "rig/",
    "docs/",
    "scripts/",
    "systems/",
    "tests/",
    "modelDescription/",
    "fmu-pack/",
    "interop/",
    "deploy/",
    "benches/",
    ".ci/",
    "build.rs",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The candidate paths of a Markdown text: tokens split at whitespace and at the characters
/// that end a path in prose, trimmed of trailing punctuation and a `:line` suffix.
fn paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for raw in text.split(|c: char| {
        c.is_whitespace()
            || matches!(
                c,
                '`' | '(' | ')' | '[' | ']' | ',' | ';' | '"' | '\'' | '|'
            )
    }) {
        let t = raw.trim_end_matches(['.', ':', '!', '?']);
        let t = match t.split_once(':') {
            Some((p, rest)) if rest.chars().all(|c| c.is_ascii_digit() || c == '-') => p,
            _ => t,
        };
        if !TOP.iter().any(|top| t.starts_with(top)) {
            continue;
        }
        if t.contains(['*', '<', '>', '{', '}', '$', '=']) || t.contains("..") {
            continue;
        }
        out.push(t.to_string());
    }
    out
}

#[test]
fn every_path_the_readme_and_the_docs_name_exists() {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut missing = Vec::new();
    let mut checked = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for p in paths(&text) {
            checked += 1;
            if !Path::new(&root()).join(&p).exists() {
                missing.push(format!(
                    "{}: {p}",
                    f.strip_prefix(root()).unwrap().display()
                ));
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} paths found: is the parser broken?"
    );
    assert!(
        missing.is_empty(),
        "paths that do not exist:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_path_parser_finds_paths_in_prose_and_skips_patterns() {
    let got = paths(
        "see `cosim/src/sweep.rs`, (docs/master.md) and src/arm/dynamics.rs:120; not \
         target/fmu/x.fmu, systems/*.ssd or fmus/<name>/; tests/fmpy/.",
    );
    assert_eq!(
        got,
        [
            "cosim/src/sweep.rs",
            "docs/master.md",
            "src/arm/dynamics.rs",
            "tests/fmpy/"
        ]
    );
}
