//! `anopp compare`: two output folders or two CSV tables, column by column.
//! A numeric cell passes when |a − b| ≤ atol + rtol·max(|a|, |b|); text
//! cells must be equal; headers and row counts must match.
//!
//! Differences are ranked by how far outside tolerance they are, measured
//! quantities first: a changed category (a text cell, or a band label such
//! as `tone_band_hz`, whose relative change says nothing about a level) is
//! listed after every numeric difference. Each difference names its row by
//! the table's identifying columns (observer, metric, time, band) as well
//! as the file line.

use std::path::Path;

use anopp_core::csvio::parse_csv;
use anopp_core::table::ColumnData;
use anopp_core::{Error, Result};

pub struct Difference {
    pub file: String,
    pub line: usize,
    pub column: String,
    pub a: String,
    pub b: String,
    /// How far outside tolerance: |a − b| / (atol + rtol·max).
    pub excess: f64,
    /// A category changed (text, or a band label) rather than a quantity.
    pub categorical: bool,
    /// The row by its identifying columns, e.g. `observer=lateral time_s=12`.
    pub row: String,
}

/// Columns that label a row rather than measure something.
fn is_categorical(name: &str) -> bool {
    name.ends_with("band_hz")
}

/// Columns that identify a row, in the order they are shown.
const ROW_KEYS: &[&str] = &[
    "observer",
    "metric",
    "component",
    "source",
    "time_s",
    "source_time_s",
    "band_hz",
    "level",
];

pub struct Report {
    pub compared_files: usize,
    pub compared_cells: usize,
    pub problems: Vec<String>,
    pub differences: Vec<Difference>,
}

impl Report {
    pub fn ok(&self) -> bool {
        self.problems.is_empty() && self.differences.is_empty()
    }
}

pub fn compare(a: &Path, b: &Path, rtol: f64, atol: f64) -> Result<Report> {
    let mut report = Report {
        compared_files: 0,
        compared_cells: 0,
        problems: Vec::new(),
        differences: Vec::new(),
    };
    if a.is_dir() && b.is_dir() {
        let list = |d: &Path| -> Result<Vec<String>> {
            let mut v: Vec<String> = std::fs::read_dir(d)
                .map_err(|e| Error::input(format!("{}: {e}", d.display())))?
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().to_string())
                .filter(|n| n.ends_with(".csv"))
                .collect();
            v.sort();
            Ok(v)
        };
        let (la, lb) = (list(a)?, list(b)?);
        for f in &la {
            if !lb.contains(f) {
                report
                    .problems
                    .push(format!("{f}: only in {}", a.display()));
            }
        }
        for f in &lb {
            if !la.contains(f) {
                report
                    .problems
                    .push(format!("{f}: only in {}", b.display()));
            }
        }
        for f in la.iter().filter(|f| lb.contains(f)) {
            compare_files(&a.join(f), &b.join(f), f, rtol, atol, &mut report)?;
        }
    } else if a.is_file() && b.is_file() {
        let name = a
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().to_string());
        compare_files(a, b, &name, rtol, atol, &mut report)?;
    } else {
        return Err(Error::input(format!(
            "compare needs two folders or two files: {} and {}",
            a.display(),
            b.display()
        )));
    }
    report.differences.sort_by(|x, y| {
        x.categorical
            .cmp(&y.categorical)
            .then(y.excess.total_cmp(&x.excess))
            .then(x.file.cmp(&y.file))
            .then(x.line.cmp(&y.line))
    });
    Ok(report)
}

fn compare_files(
    a: &Path,
    b: &Path,
    name: &str,
    rtol: f64,
    atol: f64,
    r: &mut Report,
) -> Result<()> {
    let read = |p: &Path| -> Result<anopp_core::Table> {
        let text = std::fs::read_to_string(p)
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
        parse_csv(&text, &p.display().to_string(), 0)
    };
    let (ta, tb) = (read(a)?, read(b)?);
    r.compared_files += 1;
    let ha: Vec<&str> = ta.columns.iter().map(|c| c.quantity.as_str()).collect();
    let hb: Vec<&str> = tb.columns.iter().map(|c| c.quantity.as_str()).collect();
    if ha != hb {
        r.problems.push(format!(
            "{name}: columns differ: [{}] vs [{}]",
            ha.join(", "),
            hb.join(", ")
        ));
        return Ok(());
    }
    if ta.rows() != tb.rows() {
        r.problems
            .push(format!("{name}: {} rows vs {} rows", ta.rows(), tb.rows()));
        return Ok(());
    }
    let lines = ta.row_lines.clone().unwrap_or_default();
    let keys: Vec<&anopp_core::Column> = ROW_KEYS
        .iter()
        .filter_map(|k| ta.columns.iter().find(|c| c.quantity == *k))
        .collect();
    let row_of = |i: usize| {
        keys.iter()
            .map(|c| format!("{}={}", c.quantity, text_cell(&c.data, i)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (ca, cb) in ta.columns.iter().zip(&tb.columns) {
        let categorical = is_categorical(&ca.quantity);
        for i in 0..ta.rows() {
            r.compared_cells += 1;
            let line = lines.get(i).copied().unwrap_or(i + 2);
            let (sa, sb, excess, categorical) = match (&ca.data, &cb.data) {
                (ColumnData::Real(x), ColumnData::Real(y)) if categorical => {
                    let excess = if x[i] == y[i] { 0.0 } else { f64::INFINITY };
                    (x[i].to_string(), y[i].to_string(), excess, true)
                }
                (ColumnData::Real(x), ColumnData::Real(y)) => {
                    let (x, y) = (x[i], y[i]);
                    let tol = atol + rtol * x.abs().max(y.abs());
                    let d = (x - y).abs();
                    let excess = if d <= tol {
                        0.0
                    } else if tol > 0.0 {
                        d / tol
                    } else {
                        f64::INFINITY
                    };
                    (x.to_string(), y.to_string(), excess, false)
                }
                _ => {
                    let sa = text_cell(&ca.data, i);
                    let sb = text_cell(&cb.data, i);
                    let excess = if sa == sb { 0.0 } else { f64::INFINITY };
                    (sa, sb, excess, true)
                }
            };
            if excess > 0.0 {
                r.differences.push(Difference {
                    file: name.to_string(),
                    line,
                    column: ca.quantity.clone(),
                    a: sa,
                    b: sb,
                    excess,
                    categorical,
                    row: row_of(i),
                });
            }
        }
    }
    Ok(())
}

fn text_cell(d: &ColumnData, i: usize) -> String {
    match d {
        ColumnData::Real(v) => anopp_core::csvio::format_number(v[i]),
        ColumnData::Text(v) => v[i].to_string(),
    }
}
