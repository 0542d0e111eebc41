//! Named tables: ANOPP's data-base units. Columns are held in SI under
//! their SI names (`altitude_m`); text columns carry names such as the
//! observer's.

use std::sync::{Arc, OnceLock, Weak};

use crate::error::{Error, Result};
use crate::units::{column_name, Dim, UnitSystem};

/// Longest table name a deck may give (it becomes `<name>.csv`).
pub const MAX_NAME_LEN: usize = 64;

/// A table name (or any deck name that becomes part of a file name) must
/// be a plain identifier: ASCII letters, digits, `_` and `-`, starting with
/// a letter or digit, at most [`MAX_NAME_LEN`] characters. This keeps every
/// file a run writes inside its output folder (no `/`, `..`, absolute paths
/// or hidden files) and makes bad names fail at `anopp check`, not after
/// the computation. Returns what is wrong, for the caller to locate.
pub fn check_name(name: &str) -> std::result::Result<(), String> {
    if name.is_empty() {
        return Err("a name must not be empty".into());
    }
    if name.chars().count() > MAX_NAME_LEN {
        return Err(format!(
            "a name must be at most {MAX_NAME_LEN} characters, found {}",
            name.chars().count()
        ));
    }
    let first = name.chars().next().unwrap_or('_');
    let bad = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_' || *c == '-'));
    if let Some(c) = bad {
        return Err(format!(
            "`{}` holds the character {c:?}; names may hold only ASCII letters, digits, `_` and `-`",
            name.escape_default()
        ));
    }
    if !first.is_ascii_alphanumeric() {
        return Err(format!("`{name}` must start with a letter or a digit"));
    }
    Ok(())
}

/// The values of a real column, shared by every table that holds the
/// column: cloning a column or a table copies no values (SUP's output
/// shares all but its level column with its input, source tables on the
/// same grid share their grid columns). Read as a slice; changed only
/// through [`Reals::make_mut`], which copies values still shared
/// (copy-on-write), so a table never sees another's change.
#[derive(Clone, Default)]
pub struct Reals(Arc<Shared>);

#[derive(Default)]
struct Shared {
    values: Vec<f64>,
    /// Whether every value is finite, found once by [`Reals::all_finite`]:
    /// the values cannot change while shared, and a change through
    /// `make_mut` forgets it.
    finite: OnceLock<bool>,
}

impl Clone for Shared {
    fn clone(&self) -> Shared {
        Shared {
            values: self.values.clone(),
            finite: OnceLock::new(),
        }
    }
}

impl Reals {
    /// The values to change, copied first if another column shares them.
    pub fn make_mut(&mut self) -> &mut Vec<f64> {
        let shared = Arc::make_mut(&mut self.0);
        shared.finite = OnceLock::new();
        &mut shared.values
    }

    /// The values as a vector, copied only if still shared.
    pub fn into_vec(self) -> Vec<f64> {
        match Arc::try_unwrap(self.0) {
            Ok(shared) => shared.values,
            Err(shared) => shared.values.clone(),
        }
    }

    /// A handle that does not keep the values alive (for a memo of
    /// columns that lives no longer than the tables holding them).
    pub fn downgrade(&self) -> WeakReals {
        WeakReals(Arc::downgrade(&self.0))
    }

    /// Whether both hold the very same values (not a copy).
    pub fn shares(&self, other: &Reals) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }

    /// Whether every value is finite; scanned once per set of values,
    /// however many tables share them.
    pub fn all_finite(&self) -> bool {
        *self.0.finite.get_or_init(|| {
            // Branch-free: x · 0 is ±0 for every finite x and NaN
            // otherwise, summed in 8 independent lanes (SSE2 vectorises
            // them; a 64-bit integer compare would need SSE4.1).
            let v = &self.0.values;
            let mut acc = [0.0f64; 8];
            let chunks = v.chunks_exact(8);
            let rest = chunks.remainder();
            for c in chunks {
                for (a, x) in acc.iter_mut().zip(c) {
                    *a += x * 0.0;
                }
            }
            for (a, x) in acc.iter_mut().zip(rest) {
                *a += x * 0.0;
            }
            acc.iter().all(|a| *a == 0.0)
        })
    }
}

/// [`Reals`] that some table may still hold: [`WeakReals::upgrade`]
/// gives them back while one does.
#[derive(Clone, Debug, Default)]
pub struct WeakReals(Weak<Shared>);

impl WeakReals {
    pub fn upgrade(&self) -> Option<Reals> {
        self.0.upgrade().map(Reals)
    }
}

impl std::ops::Deref for Reals {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.0.values
    }
}

impl From<Vec<f64>> for Reals {
    fn from(values: Vec<f64>) -> Reals {
        Reals(Arc::new(Shared {
            values,
            finite: OnceLock::new(),
        }))
    }
}

impl FromIterator<f64> for Reals {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Reals {
        Reals::from(iter.into_iter().collect::<Vec<f64>>())
    }
}

impl PartialEq for Reals {
    fn eq(&self, other: &Reals) -> bool {
        self.shares(other) || self[..] == other[..]
    }
}

impl std::fmt::Debug for Reals {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self[..].fmt(f)
    }
}

/// The values of a text column (observer, component, path names): each
/// distinct value is held once and each row is its index, so a column of
/// thousands of rows naming two observers allocates two strings, and
/// cloning or dropping it (every table in the store, every filtered copy)
/// touches no row. Read by row as `&str` (`labels[r]`, [`Labels::iter`]).
#[derive(Clone, Default)]
pub struct Labels(Arc<LabelRows>);

#[derive(Clone, Default)]
struct LabelRows {
    /// Distinct values, in order of first appearance.
    values: Vec<Box<str>>,
    /// Each row's index into `values`.
    rows: Vec<u32>,
}

impl Labels {
    /// `n` rows of one value.
    pub fn repeat(value: &str, n: usize) -> Labels {
        let values = if n == 0 {
            Vec::new()
        } else {
            vec![value.into()]
        };
        Labels(Arc::new(LabelRows {
            values,
            rows: vec![0; n],
        }))
    }
    pub fn len(&self) -> usize {
        self.0.rows.len()
    }
    pub fn is_empty(&self) -> bool {
        self.0.rows.is_empty()
    }
    /// The rows' values in row order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.0.rows.iter().map(|&k| &*self.0.values[k as usize])
    }
    /// The rows as owned strings.
    pub fn to_vec(&self) -> Vec<String> {
        self.iter().map(str::to_string).collect()
    }
    /// The rows whose `keep` is true.
    pub fn filter(&self, keep: &[bool]) -> Labels {
        let rows = self
            .0
            .rows
            .iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|(r, _)| *r)
            .collect();
        Labels(Arc::new(LabelRows {
            values: self.0.values.clone(),
            rows,
        }))
    }
}

/// Builds [`Labels`] row by row; a run of equal values (the usual order of
/// a table) costs one comparison a row.
#[derive(Default)]
pub struct LabelsBuilder {
    inner: LabelRows,
    index: std::collections::HashMap<Box<str>, u32>,
    last: Option<u32>,
}

impl LabelsBuilder {
    pub fn with_capacity(n: usize) -> LabelsBuilder {
        LabelsBuilder {
            inner: LabelRows {
                values: Vec::new(),
                rows: Vec::with_capacity(n),
            },
            ..LabelsBuilder::default()
        }
    }
    pub fn push(&mut self, value: &str) {
        self.push_n(value, 1);
    }
    /// `n` rows of `value`.
    pub fn push_n(&mut self, value: &str, n: usize) {
        let k = match self.last {
            Some(k) if &*self.inner.values[k as usize] == value => k,
            _ => {
                let k = match self.index.get(value) {
                    Some(&k) => k,
                    None => {
                        let k = self.inner.values.len() as u32;
                        self.inner.values.push(value.into());
                        self.index.insert(value.into(), k);
                        k
                    }
                };
                self.last = Some(k);
                k
            }
        };
        self.inner.rows.extend(std::iter::repeat_n(k, n));
    }
    pub fn finish(self) -> Labels {
        Labels(Arc::new(self.inner))
    }
}

impl std::ops::Index<usize> for Labels {
    type Output = str;
    fn index(&self, r: usize) -> &str {
        &self.0.values[self.0.rows[r] as usize]
    }
}

impl<S: AsRef<str>> FromIterator<S> for Labels {
    fn from_iter<I: IntoIterator<Item = S>>(iter: I) -> Labels {
        let iter = iter.into_iter();
        let mut b = LabelsBuilder::with_capacity(iter.size_hint().0);
        for s in iter {
            b.push(s.as_ref());
        }
        b.finish()
    }
}

impl From<Vec<String>> for Labels {
    fn from(v: Vec<String>) -> Labels {
        v.iter().collect()
    }
}

impl PartialEq for Labels {
    fn eq(&self, other: &Labels) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
            || (self.len() == other.len() && self.iter().eq(other.iter()))
    }
}

impl std::fmt::Debug for Labels {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    Real(Reals),
    Text(Labels),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Quantity without unit suffix, e.g. `altitude`.
    pub quantity: String,
    pub dim: Dim,
    pub data: ColumnData,
}

impl Column {
    pub fn real(quantity: &str, dim: Dim, data: Vec<f64>) -> Column {
        Column::shared(quantity, dim, data.into())
    }
    /// A real column of values another column may hold too (not copied).
    pub fn shared(quantity: &str, dim: Dim, data: Reals) -> Column {
        Column {
            quantity: quantity.to_string(),
            dim,
            data: ColumnData::Real(data),
        }
    }
    pub fn text(quantity: &str, data: impl Into<Labels>) -> Column {
        Column {
            quantity: quantity.to_string(),
            dim: Dim::None,
            data: ColumnData::Text(data.into()),
        }
    }
    /// Name in SI, the name modules use.
    pub fn name(&self) -> String {
        column_name(&self.quantity, self.dim, UnitSystem::Si)
    }
    pub fn name_in(&self, system: UnitSystem) -> String {
        column_name(&self.quantity, self.dim, system)
    }
    pub fn len(&self) -> usize {
        match &self.data {
            ColumnData::Real(v) => v.len(),
            ColumnData::Text(v) => v.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<Column>,
    /// Where the table came from (a file, a module), for error messages.
    pub origin: String,
    /// 1-based file line of each row when read from CSV.
    pub row_lines: Option<Vec<usize>>,
    /// Set on a source-noise table that modules pass on in mean-square
    /// pressure (`msp_pa2`) while shown in dB: wherever the table leaves
    /// the run (written, plotted, returned) its `msp_pa2` column becomes
    /// `spl_db` = 10 lg(⟨p²⟩/p_ref²), at least this floor (dB), by
    /// [`Table::levels_in_db`]. Modules reading the table get the exact
    /// ⟨p²⟩ a source module computed, without a dB round trip.
    pub shown_in_db: Option<f64>,
}

impl Table {
    pub fn new(origin: impl Into<String>) -> Table {
        Table {
            columns: Vec::new(),
            origin: origin.into(),
            row_lines: None,
            shown_in_db: None,
        }
    }

    /// The table as shown outside the run: with [`Table::shown_in_db`]
    /// set, its `msp_pa2` column as `spl_db` (in place, the same position;
    /// at or below the floor's ⟨p²⟩ exactly the floor); otherwise unchanged.
    pub fn levels_in_db(mut self) -> Table {
        let Some(floor) = self.shown_in_db.take() else {
            return self;
        };
        let p_ref2 = crate::constants::P_REF * crate::constants::P_REF;
        let floor_msp = floor_msp(floor);
        for c in &mut self.columns {
            if c.dim != Dim::MeanSquarePressure || c.quantity != "msp" {
                continue;
            }
            if let ColumnData::Real(v) = &mut c.data {
                for x in v.make_mut().iter_mut() {
                    *x = if *x > floor_msp {
                        (10.0 * (*x / p_ref2).log10()).max(floor)
                    } else {
                        floor
                    };
                }
            }
            c.quantity = "spl".to_string();
            c.dim = Dim::Decibel;
        }
        self
    }

    pub fn with(mut self, column: Column) -> Table {
        self.columns.push(column);
        self
    }

    pub fn push(&mut self, column: Column) {
        self.columns.push(column);
    }

    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c.name() == name)
    }

    pub fn column(&self, name: &str) -> Result<&Column> {
        self.columns
            .iter()
            .find(|c| c.name() == name)
            .ok_or_else(|| {
                let names: Vec<String> = self.columns.iter().map(Column::name).collect();
                // A column of the same quantity with a suffix that is no
                // known unit (`x_furlong` for `x_m`) was most likely meant.
                let (quantity, _) = crate::units::split_column_unit(name);
                let hint = self
                    .columns
                    .iter()
                    .find(|c| {
                        c.dim == Dim::None
                            && c.quantity.len() > quantity.len() + 1
                            && c.quantity.starts_with(&format!("{quantity}_"))
                    })
                    .map(|c| {
                        format!(
                            "; `{}` ends in `{}`, which is not a known unit (accepted: {})",
                            c.quantity,
                            &c.quantity[quantity.len() + 1..],
                            crate::units::suffix_list()
                        )
                    })
                    .unwrap_or_default();
                Error::input(format!(
                    "{}: no column `{name}` (columns are: {}){hint}",
                    self.origin,
                    names.join(", ")
                ))
            })
    }

    /// A numeric column in SI whose every value is finite (and > 0 when
    /// `positive`); the error names the row and the value.
    pub fn finite_real(&self, name: &str, positive: bool) -> Result<&[f64]> {
        let v = self.real(name)?;
        if let Some(i) = v
            .iter()
            .position(|&x| !x.is_finite() || (positive && x <= 0.0))
        {
            return Err(Error::input(format!(
                "{}: {}: `{name}` = {}: expected a finite number{}",
                self.origin,
                self.row_label(i),
                v[i],
                if positive { " > 0" } else { "" }
            )));
        }
        Ok(v)
    }

    /// A numeric column in SI.
    pub fn real(&self, name: &str) -> Result<&[f64]> {
        match &self.column(name)?.data {
            ColumnData::Real(v) => Ok(v),
            ColumnData::Text(v) => {
                let (row, cell) = v
                    .iter()
                    .enumerate()
                    .find(|(_, s)| s.trim().parse::<f64>().is_err())
                    .map(|(i, s)| (i, s.to_string()))
                    .unwrap_or((0, String::new()));
                Err(Error::input(format!(
                    "{}: column `{name}` must be numeric, found `{cell}` at {}",
                    self.origin,
                    self.row_label(row)
                )))
            }
        }
    }

    /// A text column as owned strings; numeric columns are turned into text.
    pub fn text(&self, name: &str) -> Result<Vec<String>> {
        Ok(match &self.column(name)?.data {
            ColumnData::Text(v) => v.to_vec(),
            ColumnData::Real(v) => v.iter().map(|x| format_number(*x)).collect(),
        })
    }

    /// A text column (shared, not copied); numeric columns are turned
    /// into text as [`Table::text`] does.
    pub fn labels(&self, name: &str) -> Result<Labels> {
        Ok(match &self.column(name)?.data {
            ColumnData::Text(v) => v.clone(),
            ColumnData::Real(v) => v.iter().map(|x| format_number(*x)).collect(),
        })
    }

    /// [`Table::real`] of a column the table may lack (`None` then).
    pub fn opt_real(&self, name: &str) -> Result<Option<&[f64]>> {
        self.opt(name, Table::real)
    }

    /// [`Table::text`] of a column the table may lack.
    pub fn opt_text(&self, name: &str) -> Result<Option<Vec<String>>> {
        self.opt(name, Table::text)
    }

    /// [`Table::labels`] of a column the table may lack.
    pub fn opt_labels(&self, name: &str) -> Result<Option<Labels>> {
        self.opt(name, Table::labels)
    }

    fn opt<'a, T>(
        &'a self,
        name: &str,
        read: impl FnOnce(&'a Table, &str) -> Result<T>,
    ) -> Result<Option<T>> {
        if self.has(name) {
            read(self, name).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Which of two alternative columns the table has (`true` for `a`):
    /// exactly one must be there; the error says so of `what`.
    pub fn one_of(&self, what: &str, a: &str, b: &str) -> Result<bool> {
        match (self.has(a), self.has(b)) {
            (true, false) => Ok(true),
            (false, true) => Ok(false),
            _ => Err(Error::input(format!(
                "{}: {what} needs exactly one of `{a}` and `{b}`",
                self.origin
            ))),
        }
    }

    /// "line N" for rows read from a file, "row N" otherwise.
    pub fn row_label(&self, row: usize) -> String {
        match &self.row_lines {
            Some(lines) if row < lines.len() => format!("line {}", lines[row]),
            _ => format!("row {}", row + 1),
        }
    }

    /// Check that every column has the same length and no real is non-finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.rows();
        for c in &self.columns {
            if c.len() != n {
                return Err(Error::run(format!(
                    "{}: column `{}` has {} rows, expected {n}",
                    self.origin,
                    c.name(),
                    c.len()
                )));
            }
            if let ColumnData::Real(v) = &c.data {
                // A branch-free pass first (once for values shared by
                // several tables), the position only when something is wrong.
                let bad = if v.all_finite() {
                    None
                } else {
                    v.iter().position(|x| !x.is_finite())
                };
                if let Some(i) = bad {
                    return Err(Error::run(format!(
                        "{}: column `{}` has the non-finite value {} at {}",
                        self.origin,
                        c.name(),
                        v[i],
                        self.row_label(i)
                    )));
                }
            }
        }
        Ok(())
    }

    /// Rows selected by a predicate, as a new table.
    pub fn filter_rows(&self, keep: &[bool]) -> Table {
        let cols = self
            .columns
            .iter()
            .map(|c| Column {
                quantity: c.quantity.clone(),
                dim: c.dim,
                data: match &c.data {
                    ColumnData::Real(v) => ColumnData::Real(
                        v.iter()
                            .zip(keep)
                            .filter(|(_, k)| **k)
                            .map(|(x, _)| *x)
                            .collect(),
                    ),
                    ColumnData::Text(v) => ColumnData::Text(v.filter(keep)),
                },
            })
            .collect();
        Table {
            columns: cols,
            origin: self.origin.clone(),
            row_lines: self.row_lines.as_ref().map(|l| {
                l.iter()
                    .zip(keep)
                    .filter(|(_, k)| **k)
                    .map(|(x, _)| *x)
                    .collect()
            }),
            shown_in_db: self.shown_in_db,
        }
    }
}

/// The mean-square pressure of a dB floor, p_ref² 10^(floor/10), as a
/// reader of the floor in dB computes it.
pub fn floor_msp(floor_db: f64) -> f64 {
    crate::constants::P_REF * crate::constants::P_REF * 10f64.powf(floor_db / 10.0)
}

/// Shortest decimal that reads back as the same f64; −0 is written as 0.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optional_and_alternative_columns() {
        let t = Table::new("t.csv")
            .with(Column::real("x", Dim::None, vec![1.0]))
            .with(Column::text("name", vec!["a".to_string()]));
        assert_eq!(t.opt_real("x").unwrap(), Some(&[1.0][..]));
        assert_eq!(t.opt_real("y").unwrap(), None);
        assert_eq!(t.opt_text("name").unwrap(), Some(vec!["a".to_string()]));
        assert!(
            t.opt_real("name").is_err(),
            "a text column is not read as numbers"
        );
        assert!(t.one_of("the table", "x", "y").unwrap());
        assert!(!t.one_of("the table", "y", "x").unwrap());
        for (a, b) in [("x", "name"), ("y", "z")] {
            let e = t.one_of("the table", a, b).unwrap_err().message;
            assert_eq!(
                e,
                format!("t.csv: the table needs exactly one of `{a}` and `{b}`")
            );
        }
    }

    #[test]
    fn finite_real_names_the_row_and_value() {
        let t = Table::new("t.csv").with(Column::real("x", Dim::None, vec![1.0, 0.0, f64::NAN]));
        let e = t.finite_real("x", false).unwrap_err().message;
        assert!(e.contains("`x` = NaN: expected a finite number"), "{e}");
        let e = t.finite_real("x", true).unwrap_err().message;
        assert!(e.contains("`x` = 0: expected a finite number > 0"), "{e}");
    }

    #[test]
    fn validate_finds_every_non_finite_value_where_it_is() {
        for n in [1usize, 7, 8, 9, 23, 64, 1000] {
            for at in [0, n / 2, n - 1] {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut v: Vec<f64> = (0..n).map(|i| i as f64 * 1e300 - 5e300).collect();
                    assert!(Table::new("t")
                        .with(Column::real("x", Dim::None, v.clone()))
                        .validate()
                        .is_ok());
                    v[at] = bad;
                    let e = Table::new("t")
                        .with(Column::real("x", Dim::None, v))
                        .validate()
                        .unwrap_err()
                        .message;
                    assert!(e.contains(&format!("at row {}", at + 1)), "{n} {at}: {e}");
                }
            }
        }
        let extremes = vec![f64::MAX, -f64::MAX, f64::MIN_POSITIVE, 5e-324, -0.0];
        assert!(Table::new("t")
            .with(Column::real("x", Dim::None, extremes))
            .validate()
            .is_ok());
    }

    #[test]
    fn shared_values_are_copied_on_write_and_their_check_forgotten() {
        let a = Table::new("a").with(Column::real("x", Dim::None, vec![1.0, 2.0, 3.0]));
        assert!(a.validate().is_ok());
        let mut b = a.clone();
        let (ColumnData::Real(va), ColumnData::Real(vb)) = (&a.columns[0].data, &b.columns[0].data)
        else {
            unreachable!()
        };
        assert!(va.shares(vb), "a clone copies no values");
        let vb_ptr = vb.as_ptr();
        // A change to b's (shared) values copies them: a keeps its own.
        if let ColumnData::Real(v) = &mut b.columns[0].data {
            v.make_mut()[1] = f64::NAN;
        }
        assert_eq!(a.real("x").unwrap(), &[1.0, 2.0, 3.0]);
        assert!(a.validate().is_ok());
        let e = b.validate().unwrap_err().message;
        assert!(e.contains("non-finite value NaN at row 2"), "{e}");
        // Unshared, values change in place, and the verdict is found anew.
        if let ColumnData::Real(v) = &mut b.columns[0].data {
            assert_ne!(v.as_ptr(), vb_ptr);
            let at = v.as_ptr();
            v.make_mut()[1] = 2.0;
            assert_eq!(v.as_ptr(), at);
        }
        assert!(b.validate().is_ok());
        assert_eq!(a, b, "equal values compare equal, shared or not");
        let ColumnData::Real(v) = b.columns.remove(0).data else {
            unreachable!()
        };
        assert_eq!(v.into_vec(), vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn levels_in_db_shows_msp_as_spl_with_the_floor() {
        let p2 = crate::constants::P_REF * crate::constants::P_REF;
        let msp = vec![p2 * 1e8, 0.0, p2 * 1e-25, floor_msp(-200.0)];
        let mut t = Table::new("t")
            .with(Column::real("band", Dim::Frequency, vec![500.0; 4]))
            .with(Column::real("msp", Dim::MeanSquarePressure, msp.clone()));
        assert_eq!(t.clone().levels_in_db(), t, "unchanged without the flag");
        t.shown_in_db = Some(-200.0);
        let shown = t.clone().levels_in_db();
        assert_eq!(
            t.real("msp_pa2").unwrap(),
            &msp[..],
            "the clone's values copied"
        );
        assert_eq!(shown.shown_in_db, None);
        assert!(!shown.has("msp_pa2"));
        assert_eq!(shown.real("band_hz").unwrap(), &[500.0; 4]);
        let spl = shown.real("spl_db").unwrap();
        assert!((spl[0] - 80.0).abs() < 1e-12, "{}", spl[0]);
        assert_eq!(spl[1..], [-200.0; 3]);
    }

    #[test]
    fn labels_hold_each_value_once_and_read_back_row_by_row() {
        let rows = ["lateral", "lateral", "flyover", "lateral", "", "flyover"];
        let l: Labels = rows.iter().collect();
        assert_eq!(l.len(), rows.len());
        assert_eq!(l.iter().collect::<Vec<_>>(), rows);
        assert_eq!(&l[2], "flyover");
        assert_eq!(l.0.values.len(), 3, "three distinct values");
        assert_eq!(l.to_vec(), rows.map(String::from).to_vec());
        // Row by row, in runs, or repeated: the same rows compare equal
        // whatever the order of the distinct values.
        let mut b = LabelsBuilder::with_capacity(6);
        b.push_n("", 0);
        b.push("lateral");
        b.push_n("lateral", 1);
        b.push_n("flyover", 1);
        b.push("lateral");
        b.push("");
        b.push("flyover");
        assert_eq!(b.finish(), l);
        let other: Labels = ["flyover", "lateral"].iter().collect();
        assert_ne!(other, l);
        assert_eq!(Labels::repeat("x", 3).to_vec(), ["x", "x", "x"]);
        assert!(Labels::repeat("x", 0).is_empty());
        // A clone shares the rows; a filter keeps their values.
        assert!(Arc::ptr_eq(&l.clone().0, &l.0));
        let kept = l.filter(&[false, true, true, false, true, false]);
        assert_eq!(kept.iter().collect::<Vec<_>>(), ["lateral", "flyover", ""]);
        let t = Table::new("t").with(Column::text("observer", l.clone()));
        assert_eq!(t.labels("observer").unwrap(), l);
        let f = t.filter_rows(&[true, false, false, false, false, true]);
        assert_eq!(f.text("observer").unwrap(), ["lateral", "flyover"]);
    }

    #[test]
    fn names_that_reach_the_file_system_are_plain() {
        for ok in [
            "levels",
            "flight_path",
            "jet-2",
            "A1",
            &"x".repeat(MAX_NAME_LEN),
        ] {
            assert!(check_name(ok).is_ok(), "{ok}");
        }
        for bad in [
            "",
            "../x",
            "/tmp/x",
            ".hidden",
            "..",
            "a/b",
            "a\\b",
            "a b",
            "_x",
            "-x",
            "é",
            "a.b",
            &"x".repeat(MAX_NAME_LEN + 1),
        ] {
            assert!(check_name(bad).is_err(), "{bad:?} accepted");
        }
    }
}
