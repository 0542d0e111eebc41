//! Helpers for integration tests: run the real binary, read its CSV output.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::atomic::{AtomicUsize, Ordering};

pub fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_anopp")
}

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh, empty scratch folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = root().join("target").join("test-scratch").join(format!(
        "{name}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn anopp(args: &[&str]) -> Output {
    std::process::Command::new(bin())
        .args(args)
        .current_dir(root())
        .output()
        .expect("run anopp")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).to_string()
}

/// The `error…` lines of a run's stderr.
pub fn error_of(o: &Output) -> String {
    stderr(o)
        .lines()
        .filter(|l| l.starts_with("error"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `anopp args`, which must fail on its input (exit 2); its error lines.
pub fn input_error(args: &[&str], what: &str) -> String {
    let o = anopp(args);
    assert_eq!(o.status.code(), Some(2), "{what}: {}", stderr(&o));
    error_of(&o)
}

/// Write a deck into a scratch folder and return its path.
pub fn write_deck(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A CSV file as (header, rows of cells).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let text = text.trim_start_matches('\u{feff}');
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect();
    (header, rows)
}

/// Numeric column by name.
pub fn column(path: &Path, name: &str) -> Vec<f64> {
    let (h, rows) = read_csv(path);
    let i = h
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("{}: no column {name} in {h:?}", path.display()));
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

/// Files in a folder (names), sorted.
pub fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().to_string())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// A run's manifest without its warning count and list: a sharded run's
/// merge keeps the warnings raised while computing observers (e.g.
/// outside-table counts) in the parts' manifests (README, sharding).
pub fn manifest_without_warnings(manifest: &str) -> String {
    let mut out = String::new();
    let mut in_list = false;
    for line in manifest.lines() {
        if line.starts_with("warning_messages = [") {
            in_list = true;
        } else if in_list {
            in_list = line != "]";
        } else if !line.starts_with("warnings = ") {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Two output folders hold the same files with the same bytes, the
/// manifests compared without their warnings.
pub fn assert_same_run(whole: &Path, merged: &Path, what: &str) {
    assert_eq!(files(whole), files(merged), "{what}");
    for f in files(whole) {
        let (a, b) = (whole.join(&f), merged.join(&f));
        if a.is_dir() {
            assert_same_run(&a, &b, what);
        } else if f == "anopp-manifest.toml" {
            let read = |p: &Path| std::fs::read_to_string(p).unwrap();
            assert_eq!(
                manifest_without_warnings(&read(&a)),
                manifest_without_warnings(&read(&b)),
                "{f} differs ({what})"
            );
        } else {
            assert!(
                std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
                "{f} differs ({what})"
            );
        }
    }
}

/// Run a deck into a fresh scratch folder named `name`; panic with its
/// stderr unless it succeeds.
pub fn run_ok(deck: &Path, name: &str) -> PathBuf {
    let out = scratch(name);
    let o = anopp(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    out
}

/// A path under the repository's `decks/`.
pub fn deck_path(rel: &str) -> PathBuf {
    root().join("decks").join(rel)
}
