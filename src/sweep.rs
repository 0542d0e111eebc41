//! Parameter sweeps: one deck, many cases — what ANOPP users did with
//! control-card loops around a run.
//!
//! ```toml
//! [[sweep]]                    # one axis; several axes make every combination
//! module = "JTO"               # the entry: its module code when the deck runs it once,
//! # entry = 5                  # … or its 1-based position among the [[execute]] entries
//! key = "cutback_altitude"     # a parameter of that module, in the deck's units
//! values = [300.0, 450.0]      # the values, or
//! # range = { from = 300.0, to = 900.0, step = 150.0 }   # from, from+step, … ≤ to
//!
//! [collect]                    # optional
//! tables = ["epnl"]            # tables of each case to collect (default: the deck's written tables)
//! ```
//!
//! Cases are numbered 1, 2, … with the last axis varying fastest, and run in
//! parallel (rayon). Output: `sweep_cases.csv` (case, the swept values,
//! `status` ok/failed, `message`) and per collected table `sweep_<table>.csv`:
//! its rows for each successful case, prefixed by the case number and the
//! swept values (in the deck's units; real parameters carry their unit
//! suffix). A case that fails while computing is reported in
//! `sweep_cases.csv` and on stderr; the others still run, and the exit status
//! is 1. A case that the executive would reject (a swept value out of range,
//! an unknown key) is a deck error at `anopp check` and `anopp run`, naming
//! the file, line and column of the value. Output bytes do not depend on the
//! thread count or on the order the cases finish.

use std::path::Path;

use anopp_core::module::{ParamKind, ParamSpec};
use anopp_core::table::ColumnData;
use anopp_core::units::Dim;
use anopp_core::value::{closest, Location, Value};
use anopp_core::{Column, Error, Result, Table};
use rayon::prelude::*;

use crate::deck::{line_col, Deck};
use crate::executive;

/// Largest number of cases a sweep may have (a guard against a range typo).
pub const MAX_CASES: usize = 100_000;

#[derive(Debug, Clone)]
pub struct Axis {
    /// 0-based index into the deck's entries.
    pub entry: usize,
    pub key: String,
    pub values: Vec<(Value, Location)>,
    /// The parameter's declaration (kind and unit of its column).
    pub spec: Option<ParamSpec>,
}

#[derive(Debug, Clone)]
pub struct Sweep {
    pub axes: Vec<Axis>,
    /// Tables collected from every case (None: the deck's written tables).
    pub collect: Option<Vec<(String, Location)>>,
}

fn loc(deck: &Deck, span: Option<std::ops::Range<usize>>) -> Location {
    let (line, column) = span.map_or((0, 0), |s| line_col(&deck.text, s.start));
    Location {
        file: deck.path.clone(),
        line,
        column,
    }
}

fn number(deck: &Deck, v: &toml_edit::Value, what: &str) -> Result<f64> {
    let x = match v {
        toml_edit::Value::Float(f) => *f.value(),
        toml_edit::Value::Integer(i) => *i.value() as f64,
        _ => {
            return Err(Error::input(format!(
                "{}: {what} must be a number, found {}",
                loc(deck, v.span()),
                v.to_string().trim()
            )))
        }
    };
    if !x.is_finite() {
        return Err(Error::input(format!(
            "{}: {what} must be finite",
            loc(deck, v.span())
        )));
    }
    Ok(x)
}

/// The deck's sweep, if it has one (`[[sweep]]` tables).
pub fn parse(deck: &Deck) -> Result<Option<Sweep>> {
    let doc = toml_edit::Document::parse(deck.text.as_str())
        .map_err(|e| Error::input(format!("{}: {}", deck.path.display(), e.message())))?;
    let root = doc.as_table();
    let collect = match root.get("collect") {
        None => None,
        Some(item) => {
            let Some(t) = item.as_table_like() else {
                return Err(Error::input(format!(
                    "{}: `collect` must be a table ([collect])",
                    loc(deck, item.span())
                )));
            };
            let mut names = Vec::new();
            for (k, v) in t.iter() {
                if k != "tables" {
                    return Err(Error::input(format!(
                        "{}: unknown key `{k}` in [collect]; expected `tables`",
                        loc(deck, v.span())
                    )));
                }
                let arr = v.as_array().filter(|a| !a.is_empty()).ok_or_else(|| {
                    Error::input(format!(
                        "{}: [collect] `tables` must be a non-empty array of table names",
                        loc(deck, v.span())
                    ))
                })?;
                for x in arr.iter() {
                    let name = x.as_str().ok_or_else(|| {
                        Error::input(format!(
                            "{}: [collect] `tables` must hold strings",
                            loc(deck, x.span())
                        ))
                    })?;
                    names.push((name.to_string(), loc(deck, x.span())));
                }
            }
            Some(names)
        }
    };
    let Some(item) = root.get("sweep") else {
        if let Some(c) = &collect {
            return Err(Error::input(format!(
                "{}: [collect] is only used with [[sweep]] axes, and the deck has none",
                c.first()
                    .map_or(deck.path.display().to_string(), |x| x.1.to_string())
            )));
        }
        return Ok(None);
    };
    let Some(aot) = item.as_array_of_tables() else {
        return Err(Error::input(format!(
            "{}: `sweep` must be an array of tables ([[sweep]])",
            loc(deck, item.span())
        )));
    };
    let mut axes = Vec::new();
    for (i, t) in aot.iter().enumerate() {
        let at = loc(deck, t.span());
        let label = format!("[[sweep]] {}", i + 1);
        let allowed = ["module", "entry", "key", "values", "range"];
        for (k, v) in t.iter() {
            if !allowed.contains(&k) {
                let hint = closest(k, allowed)
                    .map(|c| format!("; did you mean `{c}`?"))
                    .unwrap_or_else(|| format!("; expected one of {}", allowed.join(", ")));
                return Err(Error::input(format!(
                    "{}: unknown key `{k}` in {label}{hint}",
                    loc(deck, v.span())
                )));
            }
        }
        let entry = match (t.get("entry"), t.get("module")) {
            (Some(_), Some(m)) => {
                return Err(Error::input(format!(
                    "{}: {label}: give `entry` or `module`, not both",
                    loc(deck, m.span())
                )))
            }
            (Some(e), None) => {
                let n = e.as_integer().ok_or_else(|| {
                    Error::input(format!(
                        "{}: {label}: `entry` must be an integer (1-based position of an [[execute]] entry)",
                        loc(deck, e.span())
                    ))
                })?;
                if n < 1 || n as usize > deck.entries.len() {
                    return Err(Error::input(format!(
                        "{}: {label}: `entry` = {n}, but the deck has entries 1 … {}",
                        loc(deck, e.span()),
                        deck.entries.len()
                    )));
                }
                n as usize - 1
            }
            (None, Some(m)) => {
                let code = m.as_str().ok_or_else(|| {
                    Error::input(format!(
                        "{}: {label}: `module` must be a module code (string)",
                        loc(deck, m.span())
                    ))
                })?;
                let hits: Vec<usize> = deck
                    .entries
                    .iter()
                    .enumerate()
                    .filter(|(_, e)| e.module.eq_ignore_ascii_case(code))
                    .map(|(k, _)| k)
                    .collect();
                match hits.as_slice() {
                    [k] => *k,
                    [] => {
                        return Err(Error::input(format!(
                            "{}: {label}: the deck runs no `{code}` entry",
                            loc(deck, m.span())
                        )))
                    }
                    many => {
                        return Err(Error::input(format!(
                            "{}: {label}: the deck runs `{code}` {} times (entries {}); name one with `entry`",
                            loc(deck, m.span()),
                            many.len(),
                            many.iter().map(|k| (k + 1).to_string()).collect::<Vec<_>>().join(", ")
                        )))
                    }
                }
            }
            (None, None) => {
                return Err(Error::input(format!(
                "{at}: {label} needs `module` (a module code) or `entry` (a 1-based entry number)"
            )))
            }
        };
        let key_item = t.get("key").ok_or_else(|| {
            Error::input(format!(
                "{at}: {label} needs `key` (the parameter to sweep)"
            ))
        })?;
        let key = key_item
            .as_str()
            .ok_or_else(|| {
                Error::input(format!(
                    "{}: {label}: `key` must be a parameter name (string)",
                    loc(deck, key_item.span())
                ))
            })?
            .to_string();
        let key_loc = loc(deck, key_item.span());
        let code = &deck.entries[entry].module;
        let spec = executive::find_module(code)
            .and_then(|m| m.params().iter().find(|p| p.key == key).copied());
        if let Some(m) = executive::find_module(code) {
            if !m.params().iter().any(|p| p.key == key) {
                let hint = closest(&key, m.params().iter().map(|p| p.key))
                    .map(|c| format!("; did you mean `{c}`?"))
                    .unwrap_or_default();
                return Err(Error::input(format!(
                    "{key_loc}: {label}: {} has no parameter `{key}`{hint}",
                    m.code()
                )));
            }
        }
        let values = match (t.get("values"), t.get("range")) {
            (Some(_), Some(r)) => {
                return Err(Error::input(format!(
                    "{}: {label}: give `values` or `range`, not both",
                    loc(deck, r.span())
                )))
            }
            (Some(v), None) => {
                let arr = v.as_array().filter(|a| !a.is_empty()).ok_or_else(|| {
                    Error::input(format!(
                        "{}: {label}: `values` must be a non-empty array",
                        loc(deck, v.span())
                    ))
                })?;
                let mut out = Vec::new();
                for x in arr.iter() {
                    let l = loc(deck, x.span());
                    let val = match x {
                        toml_edit::Value::Float(f) if f.value().is_finite() => {
                            Value::Real(*f.value())
                        }
                        toml_edit::Value::Integer(i) => Value::Int(*i.value()),
                        toml_edit::Value::String(s) => Value::Str(s.value().clone()),
                        toml_edit::Value::Boolean(b) => Value::Bool(*b.value()),
                        other => {
                            return Err(Error::input(format!(
                                "{l}: {label}: a swept value must be a finite number, a string or a boolean, found {}",
                                other.to_string().trim()
                            )))
                        }
                    };
                    out.push((val, l));
                }
                out
            }
            (None, Some(r)) => {
                let rl = loc(deck, r.span());
                let Some(rt) = r.as_inline_table() else {
                    return Err(Error::input(format!(
                        "{rl}: {label}: `range` must be {{ from = …, to = …, step = … }}"
                    )));
                };
                for (k, v) in rt.iter() {
                    if !["from", "to", "step"].contains(&k) {
                        return Err(Error::input(format!(
                            "{}: {label}: unknown key `{k}` in `range`; expected from, to, step",
                            loc(deck, v.span())
                        )));
                    }
                }
                let get = |k: &str| -> Result<f64> {
                    let v = rt.get(k).ok_or_else(|| {
                        Error::input(format!("{rl}: {label}: `range` needs `{k}`"))
                    })?;
                    number(deck, v, &format!("{label}: range `{k}`"))
                };
                let (from, to, step) = (get("from")?, get("to")?, get("step")?);
                if !(step > 0.0) || to < from {
                    return Err(Error::input(format!(
                        "{rl}: {label}: `range` needs step > 0 and to ≥ from (found from = {from}, to = {to}, step = {step})"
                    )));
                }
                // Points from + i·step up to `to`, allowing for rounding at the end.
                let n = ((to - from) / step * (1.0 + 1e-12) + 1e-9).floor();
                if n + 1.0 > MAX_CASES as f64 {
                    return Err(Error::input(format!(
                        "{rl}: {label}: `range` gives {} values, more than {MAX_CASES}",
                        n + 1.0
                    )));
                }
                (0..=n as usize)
                    .map(|i| (Value::Real(from + i as f64 * step), rl.clone()))
                    .collect()
            }
            (None, None) => {
                return Err(Error::input(format!(
                    "{at}: {label} needs `values` (a list) or `range` ({{ from, to, step }})"
                )))
            }
        };
        if axes.iter().any(|a: &Axis| a.entry == entry && a.key == key) {
            return Err(Error::input(format!(
                "{key_loc}: {label} sweeps entry {} key `{key}` a second time",
                entry + 1
            )));
        }
        axes.push(Axis {
            entry,
            key,
            values,
            spec,
        });
    }
    let count = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|n| *n <= MAX_CASES);
    if count.is_none() {
        return Err(Error::input(format!(
            "{}: the sweep has more than {MAX_CASES} cases",
            deck.path.display()
        )));
    }
    Ok(Some(Sweep { axes, collect }))
}

impl Sweep {
    pub fn count(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Value index of each axis for case `c` (0-based; last axis fastest).
    pub fn indices(&self, mut c: usize) -> Vec<usize> {
        let mut idx = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            idx[k] = c % a.values.len();
            c /= a.values.len();
        }
        idx
    }

    /// The deck of case `c`: the base deck with the swept values put in.
    pub fn case_deck(&self, base: &Deck, c: usize) -> Deck {
        let mut d = base.clone();
        for (a, &i) in self.axes.iter().zip(&self.indices(c)) {
            let (v, l) = a.values[i].clone();
            let params = &mut d.entries[a.entry].params;
            match params.iter_mut().find(|(k, _, _)| *k == a.key) {
                Some(p) => *p = (a.key.clone(), v, l),
                None => params.push((a.key.clone(), v, l)),
            }
        }
        d
    }
}

/// One planned case.
pub struct Case {
    pub number: usize,
    pub plan: executive::Plan,
}

/// Plan every case (or those of `range`): a swept value the executive
/// rejects is a deck error naming where the value is written.
pub fn plan_cases(base: &Deck, sweep: &Sweep, range: std::ops::Range<usize>) -> Result<Vec<Case>> {
    let cases: Vec<Result<Case>> = range
        .into_par_iter()
        .map(|c| {
            let mut plan = executive::plan(sweep.case_deck(base, c))
                .map_err(|e| e.context(format!("sweep case {} ({})", c + 1, describe(sweep, c))))?;
            plan.keep
                .extend(sweep.collect.iter().flatten().map(|(n, _)| n.clone()));
            Ok(Case {
                number: c + 1,
                plan,
            })
        })
        .collect();
    let cases: Vec<Case> = cases.into_iter().collect::<Result<_>>()?;
    // Collected tables must be tables the cases produce.
    if let (Some(first), Some(list)) = (cases.first(), &sweep.collect) {
        for (name, l) in list {
            if !first
                .plan
                .steps
                .iter()
                .any(|s| s.output_names.values().any(|n| n == name))
            {
                return Err(Error::input(format!(
                    "{l}: [collect] names table `{name}`, which no entry produces"
                )));
            }
        }
    }
    Ok(cases)
}

/// "JTO cutback_altitude = 450" for messages.
pub fn describe(sweep: &Sweep, c: usize) -> String {
    sweep
        .axes
        .iter()
        .zip(sweep.indices(c))
        .map(|(a, i)| {
            let v = match &a.values[i].0 {
                Value::Real(x) => anopp_core::csvio::format_number(*x),
                Value::Int(x) => x.to_string(),
                Value::Str(s) => s.clone(),
                Value::Bool(b) => b.to_string(),
                other => other.type_name().to_string(),
            };
            format!("entry {} {} = {v}", a.entry + 1, a.key)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Column names of the swept values: the key, or `<key>_<entry>` when two
/// axes sweep the same key of different entries.
fn axis_names(sweep: &Sweep) -> Vec<String> {
    sweep
        .axes
        .iter()
        .map(|a| {
            if sweep.axes.iter().filter(|b| b.key == a.key).count() > 1 {
                format!("{}_entry{}", a.key, a.entry + 1)
            } else {
                a.key.clone()
            }
        })
        .collect()
}

/// The swept values of `cases` as columns (SI inside, deck units on writing).
fn axis_columns(sweep: &Sweep, cases: &[&Case], rows_per_case: &[usize]) -> Vec<Column> {
    let names = axis_names(sweep);
    let mut cols = vec![Column::real(
        "case",
        Dim::None,
        cases
            .iter()
            .zip(rows_per_case)
            .flat_map(|(c, &n)| vec![c.number as f64; n])
            .collect(),
    )];
    for (k, a) in sweep.axes.iter().enumerate() {
        let spec = a.spec;
        let numeric = matches!(
            spec.map(|s| s.kind),
            Some(ParamKind::Real(_)) | Some(ParamKind::Int)
        );
        let repeat = |f: &dyn Fn(&Case) -> String| -> Vec<String> {
            cases
                .iter()
                .zip(rows_per_case)
                .flat_map(|(c, &n)| vec![f(c); n])
                .collect()
        };
        if numeric {
            let dim = spec.map_or(Dim::None, |s| s.dim());
            let data = cases
                .iter()
                .zip(rows_per_case)
                .flat_map(|(c, &n)| {
                    let p = &c.plan.steps[a.entry].params;
                    let x = p
                        .opt_real(&a.key)
                        .ok()
                        .flatten()
                        .or_else(|| p.opt_int(&a.key).ok().flatten().map(|i| i as f64))
                        .unwrap_or(f64::NAN);
                    vec![x; n]
                })
                .collect();
            cols.push(Column::real(&names[k], dim, data));
        } else {
            let idx = k;
            cols.push(Column::text(
                &names[k],
                repeat(&|c: &Case| {
                    let i = sweep.indices(c.number - 1)[idx];
                    match &sweep.axes[idx].values[i].0 {
                        Value::Str(s) => s.clone(),
                        Value::Bool(b) => b.to_string(),
                        Value::Real(x) => anopp_core::csvio::format_number(*x),
                        Value::Int(x) => x.to_string(),
                        other => other.type_name().to_string(),
                    }
                }),
            ));
        }
    }
    cols
}

/// What one case gave.
pub struct Outcome {
    pub tables: Vec<(String, Table)>,
    pub warnings: Vec<String>,
    pub error: Option<String>,
}

/// Run the cases in parallel; a failing case does not stop the others.
pub fn run_cases(cases: &[Case], collect: &[String], threads: usize) -> Vec<Outcome> {
    cases
        .par_iter()
        .map(|case| {
            let mut warnings = Vec::new();
            let mut warn = |w: &str| warnings.push(format!("sweep case {}: {w}", case.number));
            let r = executive::execute(&case.plan, threads, false, None, &mut warn);
            match r {
                Ok(res) => {
                    for (_, tmp) in &res.staged {
                        let _ = std::fs::remove_file(tmp);
                    }
                    let tables = collect
                        .iter()
                        .filter_map(|n| res.store.get(n).map(|t| (n.clone(), t.clone())))
                        .collect();
                    Outcome {
                        tables,
                        warnings,
                        error: None,
                    }
                }
                Err(e) => Outcome {
                    tables: Vec::new(),
                    warnings,
                    error: Some(e.message),
                },
            }
        })
        .collect()
}

/// The tables a sweep writes, in order: `sweep_cases`, then
/// `sweep_<table>` per collected table.
pub fn tables(
    sweep: &Sweep,
    cases: &[Case],
    outcomes: &mut [Outcome],
    collect: &[String],
) -> Vec<(String, Table)> {
    let refs: Vec<&Case> = cases.iter().collect();
    let mut out = Vec::new();
    // Collected tables first, so that a case whose table does not fit the
    // others' columns becomes a failed case in `sweep_cases`.
    let mut collected = Vec::new();
    for name in collect {
        let mut schema: Option<Vec<(String, Dim, bool)>> = None;
        let mut parts: Vec<(usize, Table)> = Vec::new();
        for (k, o) in outcomes.iter_mut().enumerate() {
            if o.error.is_some() {
                continue;
            }
            let Some((_, t)) = o.tables.iter().find(|(n, _)| n == name) else {
                o.error = Some(format!("the case produced no table `{name}`"));
                continue;
            };
            let s: Vec<(String, Dim, bool)> = t
                .columns
                .iter()
                .map(|c| {
                    (
                        c.quantity.clone(),
                        c.dim,
                        matches!(c.data, ColumnData::Real(_)),
                    )
                })
                .collect();
            match &schema {
                None => schema = Some(s),
                Some(first) if *first != s => {
                    o.error = Some(format!(
                        "table `{name}` has other columns than the earlier cases'"
                    ));
                    continue;
                }
                _ => {}
            }
            parts.push((k, t.clone()));
        }
        collected.push((name.clone(), schema, parts));
    }
    // A case failed by a later table must not appear in the earlier ones.
    for (name, schema, parts) in collected {
        let parts: Vec<(usize, Table)> = parts
            .into_iter()
            .filter(|(k, _)| outcomes[*k].error.is_none())
            .collect();
        let sel: Vec<&Case> = parts.iter().map(|(k, _)| refs[*k]).collect();
        let rows: Vec<usize> = parts.iter().map(|(_, t)| t.rows()).collect();
        let mut table = Table::new(format!("sweep_{name}"));
        if sel.is_empty() {
            // Nothing to collect: the swept values' header only.
            table.columns = vec![Column::real("case", Dim::None, Vec::new())];
        } else {
            table.columns = axis_columns(sweep, &sel, &rows);
        }
        for (ci, (q, dim, real)) in schema.unwrap_or_default().into_iter().enumerate() {
            let col = if real {
                let mut v = Vec::new();
                for (_, t) in &parts {
                    if let ColumnData::Real(x) = &t.columns[ci].data {
                        v.extend_from_slice(x);
                    }
                }
                Column::real(&q, dim, v)
            } else {
                let mut v = anopp_core::LabelsBuilder::default();
                for (_, t) in &parts {
                    if let ColumnData::Text(x) = &t.columns[ci].data {
                        x.iter().for_each(|s| v.push(s));
                    }
                }
                Column {
                    quantity: q,
                    dim,
                    data: ColumnData::Text(v.finish()),
                }
            };
            table.push(col);
        }
        out.push((format!("sweep_{name}"), table));
    }
    let ones = vec![1; refs.len()];
    let mut summary = Table::new("sweep_cases");
    summary.columns = axis_columns(sweep, &refs, &ones);
    summary.push(Column::text(
        "status",
        outcomes
            .iter()
            .map(|o| if o.error.is_some() { "failed" } else { "ok" }.to_string())
            .collect::<Vec<String>>(),
    ));
    summary.push(Column::text(
        "message",
        outcomes
            .iter()
            .map(|o| {
                // One line per case in the CSV.
                o.error.clone().unwrap_or_default().replace('\n', " ")
            })
            .collect::<Vec<String>>(),
    ));
    out.insert(0, ("sweep_cases".to_string(), summary));
    out
}

/// The tables to collect: `[collect] tables`, else the deck's written tables.
pub fn collect_names(sweep: &Sweep, first: &Case) -> Vec<String> {
    match &sweep.collect {
        Some(list) => list.iter().map(|(n, _)| n.clone()).collect(),
        None => first.plan.written.clone(),
    }
}

/// Cases `range` of `n` split into `parts`: part k (1-based) gets
/// ⌊(k−1)n/parts⌋ … ⌊kn/parts⌋ − 1.
pub fn shard_range(n: usize, k: usize, parts: usize) -> std::ops::Range<usize> {
    (k - 1) * n / parts..k * n / parts
}

/// Run a sweep deck (all cases, or part `k` of `n`) and write its tables
/// into `out`; returns (tables written, warnings, failed cases).
pub fn run(
    base: &Deck,
    sweep: &Sweep,
    out: &Path,
    threads: usize,
    quiet: bool,
    shard: Option<(usize, usize)>,
) -> Result<(usize, usize, usize)> {
    let n = sweep.count();
    let range = match shard {
        Some((k, parts)) => shard_range(n, k, parts),
        None => 0..n,
    };
    // Plan every case, also those of other shards: a bad value anywhere is
    // the same deck error on every shard.
    let all = plan_cases(base, sweep, 0..n)?;
    let collect = collect_names(sweep, &all[0]);
    let cases: Vec<Case> = all
        .into_iter()
        .filter(|c| range.contains(&(c.number - 1)))
        .collect();
    crate::output::clear_previous(out)?;
    let mut outcomes = run_cases(&cases, &collect, threads);
    let tables = tables(sweep, &cases, &mut outcomes, &collect);
    let mut warnings: Vec<String> = Vec::new();
    let mut failed = 0;
    for (c, o) in cases.iter().zip(&outcomes) {
        warnings.extend(o.warnings.iter().cloned());
        if !quiet {
            for w in &o.warnings {
                eprintln!("{w}");
            }
        }
        if let Some(e) = &o.error {
            failed += 1;
            eprintln!(
                "error: sweep case {} ({}) failed: {e}",
                c.number,
                describe(sweep, c.number - 1)
            );
        }
    }
    let plan = executive::Plan {
        deck: base.clone(),
        deck_dir: out.to_path_buf(),
        steps: Vec::new(),
        written: tables.iter().map(|(n, _)| n.clone()).collect(),
        warnings: Vec::new(),
        keep: Default::default(),
    };
    let store: std::collections::BTreeMap<String, Table> = tables.into_iter().collect();
    let written = crate::output::write_outputs(&plan, &store, out, &warnings, &[], &[])?;
    if let Some((k, parts)) = shard {
        let files: Vec<String> = plan.written.iter().map(|t| format!("{t}.csv")).collect();
        crate::shard::write_manifest(out, base, "sweep", k, parts, range, &files)?;
    }
    Ok((written.len(), warnings.len(), failed))
}
