//! Sharded runs: `anopp run DECK --shard K/N` computes the K-th of N
//! deterministic parts of a sweep or of a footprint (FPT) into its own
//! folder, with a shard manifest (`anopp-shard.toml`); `anopp merge PART...
//! --out DIR` joins the parts into exactly the bytes the unsharded run
//! writes.
//!
//! Sweep: part K of n cases holds cases ⌊(K−1)n/N⌋+1 … ⌊Kn/N⌋, so every
//! table a sweep writes is the concatenation of its parts' rows in shard
//! order. Footprint: each FPT entry computes only part K of its observers
//! and writes their metrics to `<footprint table>_part.csv`
//! (crates/footprint/src/shard.rs); the merge runs the deck again with FPT
//! taking the metrics from the parts, so the footprint, contours, areas,
//! GeoJSON and map come from the code and numbers of the unsharded run.
//! The deck must be unchanged since the parts ran (its hash is checked). A part that is missing, given twice, from another deck
//! (FNV-1a hash of the deck bytes), of another N or incomplete (no run
//! manifest) is an error naming the folder.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anopp_core::csvio::write_atomic;
use anopp_core::{Error, Result};

use crate::deck::Deck;
use crate::output::{fnv1a64, MANIFEST};

pub const SHARD_MANIFEST: &str = "anopp-shard.toml";

/// Parse `K/N` (1 ≤ K ≤ N).
pub fn parse_spec(s: &str) -> Result<(usize, usize)> {
    let bad = || {
        Error::input(format!(
            "--shard `{s}`: expected K/N with 1 ≤ K ≤ N, e.g. --shard 2/8"
        ))
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Write the shard manifest after the run's own manifest.
pub fn write_manifest(
    dir: &Path,
    deck: &Deck,
    kind: &str,
    k: usize,
    n: usize,
    rows: std::ops::Range<usize>,
    files: &[String],
) -> Result<()> {
    let mut m = String::new();
    m.push_str(
        "# anopp shard manifest: one part of a sharded run; join the parts with `anopp merge`\n",
    );
    m.push_str(&format!("kind = \"{kind}\"\n"));
    m.push_str(&format!("shard = {k}\n"));
    m.push_str(&format!("of = {n}\n"));
    m.push_str(&format!(
        "deck_fnv1a64 = \"{:016x}\"\n",
        fnv1a64(deck.text.as_bytes())
    ));
    let abs = std::fs::canonicalize(&deck.path).unwrap_or_else(|_| deck.path.clone());
    m.push_str(&format!("deck_path = {:?}\n", abs.display().to_string()));
    m.push_str(&format!("first = {}\n", rows.start));
    m.push_str(&format!("end = {}\n", rows.end));
    m.push_str("tables = [\n");
    for t in files {
        m.push_str(&format!("  {t:?},\n"));
    }
    m.push_str("]\n");
    write_atomic(&dir.join(SHARD_MANIFEST), m.as_bytes())
}

#[derive(Debug, serde::Deserialize)]
struct ShardManifest {
    kind: String,
    shard: usize,
    of: usize,
    deck_fnv1a64: String,
    deck_path: String,
    tables: Vec<String>,
}

#[derive(Debug, serde::Deserialize)]
struct RunManifest {
    deck: String,
    deck_fnv1a64: String,
    warnings: usize,
}

struct Part {
    dir: PathBuf,
    shard: ShardManifest,
    run_text: String,
    run: RunManifest,
}

fn read_part(dir: &Path) -> Result<Part> {
    let sp = dir.join(SHARD_MANIFEST);
    let text = std::fs::read_to_string(&sp).map_err(|e| {
        Error::input(format!(
            "{}: not a shard folder (cannot read {SHARD_MANIFEST}: {e}); make it with `anopp run DECK --shard K/N --out {}`",
            dir.display(),
            dir.display()
        ))
    })?;
    let shard: ShardManifest = toml::from_str(&text)
        .map_err(|e| Error::input(format!("{}: malformed shard manifest: {e}", sp.display())))?;
    let rp = dir.join(MANIFEST);
    let run_text = std::fs::read_to_string(&rp).map_err(|e| {
        Error::input(format!(
            "{}: shard {}/{} did not complete (cannot read {MANIFEST}: {e})",
            dir.display(),
            shard.shard,
            shard.of
        ))
    })?;
    let run: RunManifest = toml::from_str(&run_text)
        .map_err(|e| Error::input(format!("{}: malformed run manifest: {e}", rp.display())))?;
    if run.deck_fnv1a64 != shard.deck_fnv1a64 {
        return Err(Error::input(format!(
            "{}: the run manifest and the shard manifest name different decks ({} and {})",
            dir.display(),
            run.deck_fnv1a64,
            shard.deck_fnv1a64
        )));
    }
    Ok(Part {
        dir: dir.to_path_buf(),
        shard,
        run_text,
        run,
    })
}

/// Check the parts form one complete set 1 … N of one deck; sorted by K.
fn check_set(mut parts: Vec<Part>) -> Result<Vec<Part>> {
    let first = &parts[0];
    let (n, hash, kind, tables) = (
        first.shard.of,
        first.shard.deck_fnv1a64.clone(),
        first.shard.kind.clone(),
        first.shard.tables.clone(),
    );
    let d0 = first.dir.display().to_string();
    for p in &parts[1..] {
        let d = p.dir.display();
        if p.shard.deck_fnv1a64 != hash {
            return Err(Error::input(format!(
                "{d}: shard {}/{} is of another deck (hash {}) than {d0} (hash {hash})",
                p.shard.shard, p.shard.of, p.shard.deck_fnv1a64
            )));
        }
        if p.shard.of != n {
            return Err(Error::input(format!(
                "{d}: shard {}/{} is of a split into {} parts, {d0} of {n}",
                p.shard.shard, p.shard.of, p.shard.of
            )));
        }
        if p.shard.kind != kind || p.shard.tables != tables {
            return Err(Error::input(format!(
                "{d}: shard {}/{} holds other tables than {d0}",
                p.shard.shard, p.shard.of
            )));
        }
    }
    let mut by_k: BTreeMap<usize, &Part> = BTreeMap::new();
    for p in &parts {
        if let Some(other) = by_k.insert(p.shard.shard, p) {
            return Err(Error::input(format!(
                "shard {}/{n} given twice: {} and {}",
                p.shard.shard,
                other.dir.display(),
                p.dir.display()
            )));
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| !by_k.contains_key(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(Error::input(format!(
            "missing shard(s) {} of the deck with hash {hash} (given: {})",
            missing.join(", "),
            parts
                .iter()
                .map(|p| p.dir.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    parts.sort_by_key(|p| p.shard.shard);
    Ok(parts)
}

/// Join the parts' CSV files row-wise in shard order. A part without
/// rows may carry a shorter header (a sweep whose cases there all failed);
/// the header is that of the parts with rows.
fn concat(parts: &[Part], file: &str) -> Result<String> {
    let mut texts = Vec::new();
    for p in parts {
        let path = p.dir.join(file);
        let t = std::fs::read_to_string(&path)
            .map_err(|e| Error::input(format!("{}: cannot read: {e}", path.display())))?;
        let (head, body) = match t.split_once('\n') {
            Some((h, b)) => (h.to_string(), b.to_string()),
            None => (t.clone(), String::new()),
        };
        texts.push((p, head, body));
    }
    let with_rows: Vec<&(&Part, String, String)> =
        texts.iter().filter(|(_, _, b)| !b.is_empty()).collect();
    let header = match with_rows.first() {
        Some((_, h, _)) => h.clone(),
        None => texts
            .iter()
            .map(|(_, h, _)| h.clone())
            .max_by_key(String::len)
            .unwrap_or_default(),
    };
    let mut out = header.clone();
    out.push('\n');
    for (p, h, b) in &with_rows {
        if *h != header {
            return Err(Error::input(format!(
                "{}: {file} has other columns than in {}",
                p.dir.join(file).display(),
                with_rows[0].0.dir.display()
            )));
        }
        out.push_str(b);
    }
    Ok(out)
}

/// `anopp merge`: join the parts into `out`; returns the files written.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<usize> {
    if dirs.is_empty() {
        return Err(Error::input("merge needs at least one shard folder"));
    }
    let parts = check_set(dirs.iter().map(|d| read_part(d)).collect::<Result<_>>()?)?;
    if let Ok(o) = std::fs::canonicalize(out) {
        if let Some(p) = parts
            .iter()
            .find(|p| std::fs::canonicalize(&p.dir).is_ok_and(|d| d == o))
        {
            return Err(Error::input(format!(
                "--out {}: is the part folder of shard {}/{}; merge into another folder",
                out.display(),
                p.shard.shard,
                p.shard.of
            )));
        }
    }
    if parts[0].shard.kind == "footprint" {
        return merge_footprint(&parts, out);
    }
    crate::output::clear_previous(out)?;
    std::fs::create_dir_all(out)
        .map_err(|e| Error::run(format!("{}: cannot create: {e}", out.display())))?;
    let tables = parts[0].shard.tables.clone();
    let mut rendered = Vec::new();
    for t in &tables {
        rendered.push((t.clone(), concat(&parts, t)?));
    }
    for (t, text) in &rendered {
        write_atomic(&out.join(t), text.as_bytes())?;
    }
    // The run manifest the unsharded run writes: the same but for the
    // warnings, which are the parts' sum.
    let warnings: usize = parts.iter().map(|p| p.run.warnings).sum();
    let manifest: String = parts[0]
        .run_text
        .lines()
        .map(|l| {
            if l.starts_with("warnings = ") {
                format!("warnings = {warnings}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    write_atomic(&out.join(MANIFEST), manifest.as_bytes())?;
    Ok(rendered.len())
}

/// Footprint parts: gather the metrics, then run the deck with FPT taking
/// them (no observer is computed again).
fn merge_footprint(parts: &[Part], out: &Path) -> Result<usize> {
    use footprint::shard::{parse_part_csv, set_mode, Mode};
    let mut map: BTreeMap<String, BTreeMap<usize, footprint::Metrics>> = BTreeMap::new();
    for p in parts {
        for f in &p.shard.tables {
            let path = p.dir.join(f);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| Error::input(format!("{}: cannot read: {e}", path.display())))?;
            let entry = map.entry(f.clone()).or_default();
            for (k, m) in parse_part_csv(&text, &path.display().to_string())? {
                if entry.insert(k, m).is_some() {
                    return Err(Error::input(format!(
                        "{}: observer {} is also in an earlier part",
                        path.display(),
                        k + 1
                    )));
                }
            }
        }
    }
    // The deck as the parts named it (so the manifest is the unsharded
    // run's), else where the shard manifest found it.
    let run = &parts[0].run;
    let as_named = PathBuf::from(&run.deck);
    let deck_path = if as_named.exists() {
        as_named
    } else {
        PathBuf::from(&parts[0].shard.deck_path)
    };
    let text = std::fs::read(&deck_path).map_err(|e| {
        Error::input(format!(
            "{}: cannot read the deck: {e}",
            deck_path.display()
        ))
    })?;
    let hash = format!("{:016x}", fnv1a64(&text));
    if hash != run.deck_fnv1a64 {
        return Err(Error::input(format!(
            "{}: the deck changed since the shards ran (hash {hash}, shards {})",
            deck_path.display(),
            run.deck_fnv1a64
        )));
    }
    set_mode(Mode::Merge(map));
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let r = crate::run_one(&deck_path, out, threads, true, false, None, false);
    set_mode(Mode::Whole);
    r.map(|(n, ..)| n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_spec() {
        assert_eq!(parse_spec("2/8").unwrap(), (2, 8));
        assert_eq!(parse_spec("1/1").unwrap(), (1, 1));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(parse_spec(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn shard_ranges_cover_every_case_once() {
        for n in 0..40 {
            for parts in 1..12 {
                let mut next = 0;
                for k in 1..=parts {
                    let r = crate::sweep::shard_range(n, k, parts);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, n);
            }
        }
    }
}
