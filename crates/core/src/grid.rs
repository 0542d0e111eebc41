//! Gridded n-dimensional tables and the one table lookup of anopp.
//!
//! Every bracketing and interpolation of tabulated data in the workspace
//! goes through this file (issue 12): [`bracket`] / [`bracket_log`] find
//! the bracketing nodes of one axis, [`for_each_corner`] walks the corners
//! of the bracketing cell in 1 to 8 dimensions, [`blend`] and [`interp1`]
//! are the two 1-D linear formulas in use, [`quadratic`] the three-point
//! scheme of ARP 866A, [`node_index`] places a tabulated value on its
//! axis, [`step_index`] reads a step table, [`outside_range`] is the one
//! out-of-range test and [`axis_defect`] is the check every axis passes
//! when a table is built.
//!
//! Behaviour, for every table interpolated anywhere in anopp:
//! - axes are finite and strictly increasing, checked when a table is
//!   built (a NaN or a repeated node is refused there, not met at lookup);
//! - inside the grid: multilinear interpolation between the bracketing
//!   points of each axis (exact at grid points), linear in the coordinate
//!   or, for the axes that tabulate over decades (GRA's η and kr₂, manual
//!   §5.2), in its logarithm;
//! - outside an axis range: the value is held at the nearest edge
//!   (`Extrapolation::Clamp`, the ANOPP table-lookup convention), or the
//!   lookup fails (`Extrapolation::Error`, the `outside_source = error` of
//!   issue 11) where a module documents that; [`Grid::at`] is where that
//!   report is made, naming the axis, the value and the range;
//! - an axis with a single point is constant along that axis;
//! - a NaN coordinate (a computation gone wrong upstream) never panics: it
//!   gives a NaN weight, so the NaN reaches the result and is refused where
//!   outputs are checked.

use crate::error::{Error, Result};
use crate::table::Table;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extrapolation {
    Clamp,
    Error,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub axis_names: Vec<String>,
    pub axes: Vec<Vec<f64>>,
    /// Row-major values (last axis fastest).
    pub values: Vec<f64>,
}

/// What is wrong with a table axis, if anything: empty, a non-finite node,
/// or not strictly increasing. The one check every table axis passes.
pub fn axis_defect(axis: &[f64]) -> Option<&'static str> {
    if axis.is_empty() {
        Some("axis is empty")
    } else if axis.iter().any(|v| !v.is_finite()) {
        Some("axis has a non-finite value")
    } else if axis.windows(2).any(|w| !(w[1] > w[0])) {
        Some("axis must be strictly increasing")
    } else {
        None
    }
}

/// Whether `x` lies outside the range of a sorted axis: the one
/// out-of-range test, behind [`Grid::at`]'s `Extrapolation::Error`, PRO's
/// `outside_source` tally (`propagation::source_range`) and the source
/// methods' range checks. An axis of one point covers everything (the
/// table is constant along it). A NaN is not counted here; it reaches the
/// result as NaN and is refused there.
pub fn outside_range(axis: &[f64], x: f64) -> bool {
    axis.len() > 1 && (x < axis[0] || x > axis[axis.len() - 1])
}

/// Index of `x` on a sorted axis: the first node not below `x` (the node
/// itself when `x` is one of the axis values). Used to place the rows of a
/// long-form table on the grid built from its unique values.
pub fn node_index(axis: &[f64], x: f64) -> usize {
    axis.partition_point(|&a| a < x)
}

/// Index of the last node at or below `x` on a sorted axis (0 before the
/// first): the row a step (hold-the-last-value) table gives at `x`, e.g.
/// a power setting that holds from its time until the next row's.
pub fn step_index(axis: &[f64], x: f64) -> usize {
    count_at_or_below(axis, x).saturating_sub(1)
}

/// How many values of a sorted axis are at or below `x` (0 before the
/// first, all after the last), e.g. the band edges a frequency has passed.
pub fn count_at_or_below(axis: &[f64], x: f64) -> usize {
    axis.partition_point(|&a| a <= x)
}

/// Bracketing index and weight of `x` on a sorted axis: value =
/// (1 − w)·v\[i\] + w·v\[i+1\]. Clamped outside. A NaN `x` (a computation that
/// has gone wrong upstream) gives weight NaN, so that the NaN reaches the
/// result and is refused where tables are checked, instead of a panic here.
pub fn bracket(axis: &[f64], x: f64) -> (usize, f64) {
    bracket_by(axis, |a| *a, x)
}

/// [`bracket`], looking first in interval `hint` (the previous lookup's):
/// the same index and weight, without the search when x lies there.
pub fn bracket_near(axis: &[f64], x: f64, hint: usize) -> (usize, f64) {
    let n = axis.len();
    if hint + 1 < n && axis[hint] < x && x < axis[hint + 1] {
        let (a, b) = (axis[hint], axis[hint + 1]);
        return (hint, (x - a) / (b - a));
    }
    bracket(axis, x)
}

/// [`bracket`] on a sorted sequence of records, `key` giving each one's
/// coordinate (e.g. the times of a history of spectra).
pub fn bracket_by<T>(items: &[T], key: impl Fn(&T) -> f64, x: f64) -> (usize, f64) {
    let n = items.len();
    if x.is_nan() {
        return (0, f64::NAN);
    }
    if n < 2 || x <= key(&items[0]) {
        return (0, 0.0);
    }
    let (first, last) = (key(&items[0]), key(&items[n - 1]));
    if x >= last {
        return (n - 2, 1.0);
    }
    // Where x would be on an evenly spaced axis (most axes here are:
    // altitudes, times, angles), checked against its nodes: the interval the
    // search finds (the only i with key(i) ≤ x < key(i+1)), without the
    // search unless the guess misses.
    let g = ((x - first) / (last - first) * (n - 1) as f64) as usize;
    let i = if g + 1 < n && key(&items[g]) <= x && x < key(&items[g + 1]) {
        g
    } else {
        // The last index with key ≤ x.
        items.partition_point(|a| key(a) <= x) - 1
    };
    let (a, b) = (key(&items[i]), key(&items[i + 1]));
    let w = (x - a) / (b - a);
    (i, w)
}

/// As [`bracket`], with the weight linear in ln x (w = ln(x/a) / ln(b/a))
/// where the lower node `a` is positive, linear in x otherwise; clamped to
/// [0, 1] against rounding. For axes that span decades (GRA's η, kr₂).
pub fn bracket_log(axis: &[f64], x: f64) -> (usize, f64) {
    let n = axis.len();
    if x.is_nan() || n < 2 || x <= axis[0] || x >= axis[n - 1] {
        return bracket(axis, x);
    }
    let i = axis.partition_point(|&a| a <= x) - 1;
    let (a, b) = (axis[i], axis[i + 1]);
    let w = if a > 0.0 {
        (x / a).ln() / (b / a).ln()
    } else {
        (x - a) / (b - a)
    };
    (i, w.clamp(0.0, 1.0))
}

/// (1 − w)·a + w·b: the weighted form of linear interpolation (the
/// trajectory tables'; kept apart from [`interp1`]'s a + w·(b − a) because
/// the two round differently and outputs must not change).
pub fn blend(a: f64, b: f64, w: f64) -> f64 {
    (1.0 - w) * a + w * b
}

/// 1-D linear interpolation on sorted `xs`, clamped at the ends.
pub fn interp1(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if xs.len() == 1 {
        return ys[0];
    }
    let (i, w) = bracket(xs, x);
    if w == 0.0 {
        ys[i]
    } else {
        ys[i] + w * (ys[i + 1] - ys[i])
    }
}

/// Quadratic interpolation on sorted `xs` (at least three nodes): the
/// three-point Lagrange parabola through the node at or below `x`, the one
/// before it and the one after (on the first interval, the first three).
/// The scheme ABS reads ARP 866A Table 1 with (manual 3.1; see
/// `propagation::absorption::arp866a_eta`). For `x` inside the axis; the
/// caller decides what holds outside it.
pub fn quadratic(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let k = bracket(xs, x).0;
    let j = k.saturating_sub(1).min(xs.len().saturating_sub(3));
    let (xs, ys) = (&xs[j..j + 3], &ys[j..j + 3]);
    let mut y = 0.0;
    for a in 0..3 {
        let mut term = ys[a];
        for b in 0..3 {
            if b != a {
                term *= (x - xs[b]) / (xs[a] - xs[b]);
            }
        }
        y += term;
    }
    y
}

/// The corners of the bracketing cell of a multilinear lookup: for a grid
/// of `shape` (row-major, last axis fastest) and one `(index, weight)` per
/// axis from [`bracket`] / [`bracket_log`], calls `f(flat_index, weight)`
/// for every corner of non-zero weight, in corner order (bit k of the
/// corner number set = upper node on axis k). The weight is the product of
/// the axes' (1 − w) or w, multiplied in axis order; an axis of one point
/// contributes its node with factor one. At most 8 axes.
pub fn for_each_corner(shape: &[usize], brackets: &[(usize, f64)], mut f: impl FnMut(usize, f64)) {
    let d = shape.len();
    debug_assert!(d <= 8 && brackets.len() == d);
    let mut strides = [1usize; 8];
    for k in (0..d.saturating_sub(1)).rev() {
        strides[k] = strides[k + 1] * shape[k + 1];
    }
    'corner: for corner in 0..(1usize << d) {
        let mut weight = 1.0;
        let mut flat = 0;
        for k in 0..d {
            let up = (corner >> k) & 1 == 1;
            let (i, w) = brackets[k];
            if shape[k] < 2 {
                if up {
                    continue 'corner;
                }
                continue;
            }
            let wk = if up { w } else { 1.0 - w };
            if wk == 0.0 {
                continue 'corner;
            }
            weight *= wk;
            flat += (i + usize::from(up)) * strides[k];
        }
        f(flat, weight);
    }
}

impl Grid {
    pub fn new(axis_names: Vec<String>, axes: Vec<Vec<f64>>, values: Vec<f64>) -> Result<Grid> {
        let n: usize = axes.iter().map(Vec::len).product();
        if n != values.len() || axes.iter().any(Vec::is_empty) {
            return Err(Error::input(format!(
                "grid of shape {:?} needs {n} values, has {}",
                axes.iter().map(Vec::len).collect::<Vec<_>>(),
                values.len()
            )));
        }
        for (name, a) in axis_names.iter().zip(&axes) {
            if let Some(defect) = axis_defect(a) {
                return Err(Error::input(format!("grid axis `{name}`: {defect}")));
            }
        }
        Ok(Grid {
            axis_names,
            axes,
            values,
        })
    }

    /// Build from a long-form table: one row per grid point, the axes given
    /// by `axis_cols`, every combination present exactly once.
    pub fn from_long(table: &Table, axis_cols: &[&str], value_col: &str) -> Result<Grid> {
        let cols: Vec<&[f64]> = axis_cols
            .iter()
            .map(|c| table.real(c))
            .collect::<Result<_>>()?;
        let vals = table.real(value_col)?;
        let mut axes: Vec<Vec<f64>> = Vec::new();
        for c in &cols {
            // Runs of one value (the slow axes of a long table) first: the
            // sort then sees the few distinct values, not every row.
            let mut a: Vec<f64> = c.to_vec();
            a.dedup_by(|x, y| x.to_bits() == y.to_bits());
            a.sort_by(f64::total_cmp);
            a.dedup();
            axes.push(a);
        }
        let shape: Vec<usize> = axes.iter().map(Vec::len).collect();
        let n: usize = shape.iter().product();
        let mut values = vec![f64::NAN; n];
        let mut seen = vec![false; n];
        // Each axis's node of the previous row: most rows repeat it or
        // take the next one.
        let mut last = vec![0usize; axes.len()];
        for r in 0..table.rows() {
            let mut flat = 0;
            for (k, a) in axes.iter().enumerate() {
                let x = cols[k][r];
                let j = last[k];
                let idx = if a.get(j).is_some_and(|&v| v == x) && (j == 0 || a[j - 1] < x) {
                    j
                } else if a.get(j + 1).is_some_and(|&v| v == x) && a[j] < x {
                    j + 1
                } else {
                    node_index(a, x)
                };
                last[k] = idx;
                flat = flat * shape[k] + idx;
            }
            if seen[flat] {
                return Err(Error::input(format!(
                    "{}: {} repeats a grid point already given",
                    table.origin,
                    table.row_label(r)
                )));
            }
            seen[flat] = true;
            values[flat] = vals[r];
        }
        if let Some(missing) = seen.iter().position(|s| !s) {
            let mut rem = missing;
            let mut point = vec![0.0; axes.len()];
            for k in (0..axes.len()).rev() {
                point[k] = axes[k][rem % shape[k]];
                rem /= shape[k];
            }
            let desc: Vec<String> = axis_cols
                .iter()
                .zip(&point)
                .map(|(c, v)| format!("{c} = {v}"))
                .collect();
            return Err(Error::input(format!(
                "{}: not a complete grid: no row for {}",
                table.origin,
                desc.join(", ")
            )));
        }
        Grid::new(
            axis_cols.iter().map(|s| s.to_string()).collect(),
            axes,
            values,
        )
    }

    pub fn shape(&self) -> Vec<usize> {
        self.axes.iter().map(Vec::len).collect()
    }

    /// Multilinear interpolation at `x` (one coordinate per axis).
    pub fn at(&self, x: &[f64], mode: Extrapolation) -> Result<f64> {
        if x.len() != self.axes.len() {
            return Err(Error::run(format!(
                "grid lookup with {} coordinates on {} axes",
                x.len(),
                self.axes.len()
            )));
        }
        if mode == Extrapolation::Error {
            for (k, a) in self.axes.iter().enumerate() {
                let (lo, hi) = (a[0], a[a.len() - 1]);
                if outside_range(a, x[k]) {
                    return Err(Error::run(format!(
                        "{} = {} is outside the table range [{lo}, {hi}]",
                        self.axis_names[k], x[k]
                    )));
                }
            }
        }
        Ok(self.at_clamped(x))
    }

    /// [`Grid::at_clamped`] with every coordinate but the last fixed: the
    /// corners of the leading axes are found once, and each lookup along
    /// the last axis gives the bits `at_clamped` gives (same corners, same
    /// weights multiplied in axis order, same summation order).
    pub fn along_last(&self, lead: &[f64]) -> AlongLast<'_> {
        let d = self.axes.len();
        debug_assert!(d >= 1 && lead.len() == d - 1 && d <= 8);
        let mut br = [(0usize, 0f64); 8];
        let mut shape = [0usize; 8];
        for k in 0..d - 1 {
            br[k] = bracket(&self.axes[k], lead[k]);
            shape[k] = self.axes[k].len();
        }
        // The leading cell's corners in `for_each_corner` order, on the
        // grid without its last axis, then scaled to flat indices.
        let last_len = self.axes[d - 1].len();
        let mut corners = Vec::with_capacity(1 << (d - 1));
        for_each_corner(&shape[..d - 1], &br[..d - 1], |flat, w| {
            corners.push((flat * last_len, w));
        });
        AlongLast {
            grid: self,
            corners,
        }
    }

    pub fn at_clamped(&self, x: &[f64]) -> f64 {
        let d = self.axes.len();
        let mut br = [(0usize, 0f64); 8];
        let mut shape = [0usize; 8];
        for k in 0..d {
            br[k] = bracket(&self.axes[k], x[k]);
            shape[k] = self.axes[k].len();
        }
        let mut sum = 0.0;
        for_each_corner(&shape[..d], &br[..d], |flat, w| {
            sum += w * self.values[flat];
        });
        sum
    }
}

/// Lookups along a grid's last axis at fixed leading coordinates
/// ([`Grid::along_last`]).
pub struct AlongLast<'a> {
    grid: &'a Grid,
    corners: Vec<(usize, f64)>,
}

impl AlongLast<'_> {
    pub fn at(&self, x: f64) -> f64 {
        self.at_bracket(bracket(self.last_axis(), x))
    }
    /// The last axis, for callers that bracket a coordinate once and look
    /// it up along several leading coordinates ([`AlongLast::at_bracket`]).
    pub fn last_axis(&self) -> &[f64] {
        &self.grid.axes[self.grid.axes.len() - 1]
    }
    /// [`AlongLast::at`] with `bracket(last_axis, x)` given: the same bits.
    pub fn at_bracket(&self, (i, w): (usize, f64)) -> f64 {
        let axis = self.last_axis();
        let mut sum = 0.0;
        for up in [false, true] {
            let node = if axis.len() < 2 {
                if up {
                    continue;
                }
                (0, None)
            } else {
                let wk = if up { w } else { 1.0 - w };
                if wk == 0.0 {
                    continue;
                }
                (i + usize::from(up), Some(wk))
            };
            for &(flat, wl) in &self.corners {
                let weight = match node.1 {
                    Some(wk) => wl * wk,
                    None => wl,
                };
                sum += weight * self.grid.values[flat + node.0];
            }
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The evenly-spaced guess finds the interval of the search alone, on
    /// even, uneven and repeated-node axes and at the nodes themselves.
    #[test]
    fn bracket_guess_is_the_search() {
        let search = |axis: &[f64], x: f64| {
            let i = axis.partition_point(|a| *a <= x) - 1;
            (i, (x - axis[i]) / (axis[i + 1] - axis[i]))
        };
        let axes: Vec<Vec<f64>> = vec![
            (0..301).map(|i| 10.0 * i as f64).collect(),
            (0..50).map(|i| 0.1 * i as f64).collect(),
            (0..40).map(|i| (i as f64).powi(3)).collect(),
            vec![0.0, 1.0, 1.0, 1.0, 2.0, 9.0],
            vec![-5.0, 7.0],
        ];
        for axis in &axes {
            let (lo, hi) = (axis[0], axis[axis.len() - 1]);
            let mut xs: Vec<f64> = (1..2000)
                .map(|k| lo + (hi - lo) * k as f64 / 2000.0)
                .collect();
            xs.extend(axis.iter().copied().filter(|x| *x > lo && *x < hi));
            for x in xs {
                let (i, w) = bracket(axis, x);
                let (j, v) = search(axis, x);
                assert_eq!((i, w.to_bits()), (j, v.to_bits()), "{x} on {axis:?}");
            }
        }
    }

    #[test]
    fn bracket_near_is_bracket_whatever_the_hint() {
        let axis = [0.0, 0.5, 1.25, 3.0, 7.5];
        for k in 0..200 {
            let x = -1.0 + 0.05 * k as f64;
            for hint in 0..6 {
                let (a, b) = (bracket_near(&axis, x, hint), bracket(&axis, x));
                assert_eq!(a.0, b.0, "x {x} hint {hint}");
                assert_eq!(a.1.to_bits(), b.1.to_bits(), "x {x} hint {hint}");
            }
        }
        assert!(bracket_near(&axis, f64::NAN, 1).1.is_nan());
    }

    #[test]
    fn bracket_never_panics_on_nan() {
        let (i, w) = bracket(&[0.0, 1.0, 2.0], f64::NAN);
        assert_eq!(i, 0);
        assert!(w.is_nan());
        assert!(interp1(&[0.0, 1.0], &[1.0, 2.0], f64::NAN).is_nan());
    }
    use crate::table::Column;
    use crate::units::Dim;

    #[test]
    fn axes_are_checked_once_for_every_table() {
        assert_eq!(axis_defect(&[]), Some("axis is empty"));
        assert_eq!(
            axis_defect(&[0.0, f64::NAN]),
            Some("axis has a non-finite value")
        );
        assert_eq!(
            axis_defect(&[f64::INFINITY]),
            Some("axis has a non-finite value")
        );
        assert_eq!(
            axis_defect(&[0.0, 1.0, 1.0]),
            Some("axis must be strictly increasing")
        );
        assert_eq!(axis_defect(&[0.0]), None);
        let e = Grid::new(vec!["x".into()], vec![vec![0.0, f64::NAN]], vec![1.0, 2.0]);
        assert!(e.unwrap_err().message.contains("non-finite"));
    }

    #[test]
    fn log_bracket_is_linear_in_ln_x() {
        // Half way in decades between 1 and 100 is 10.
        let (i, w) = bracket_log(&[1.0, 100.0, 1e4], 10.0);
        assert_eq!(i, 0);
        assert!((w - 0.5).abs() < 1e-15);
        assert_eq!(bracket_log(&[1.0, 100.0], 1000.0), (0, 1.0));
        assert_eq!(bracket_log(&[1.0, 100.0], 0.5), (0, 0.0));
        // A zero lower node falls back to linear.
        assert_eq!(bracket_log(&[0.0, 4.0], 1.0), (0, 0.25));
        assert!(bracket_log(&[1.0, 2.0], f64::NAN).1.is_nan());
    }

    #[test]
    fn single_point_axes_are_constant_even_for_nan() {
        // A one-point axis contributes its node whatever the coordinate
        // (it used to index past the end for a NaN).
        let g = Grid::new(
            vec!["x".into(), "y".into()],
            vec![vec![0.0, 2.0], vec![5.0]],
            vec![1.0, 3.0],
        )
        .unwrap();
        assert_eq!(g.at_clamped(&[1.0, f64::NAN]), 2.0);
        assert_eq!(g.at_clamped(&[1.0, 1e9]), 2.0);
        assert!(g.at_clamped(&[f64::NAN, 5.0]).is_nan());
        // The corner weights of a cell sum to one.
        let mut total = 0.0;
        for_each_corner(&[3, 2, 4], &[(1, 0.25), (0, 0.5), (2, 0.75)], |_, w| {
            total += w
        });
        assert!((total - 1.0).abs() < 1e-15);
        assert_eq!(blend(2.0, 4.0, 0.25), 2.5);
        assert_eq!(node_index(&[1.0, 2.0, 3.0], 2.0), 1);
        assert_eq!(step_index(&[1.0, 2.0, 3.0], 2.5), 1);
        assert_eq!(step_index(&[1.0, 2.0, 3.0], 2.0), 1);
        assert_eq!(step_index(&[1.0, 2.0, 3.0], 0.0), 0);
        assert_eq!(step_index(&[1.0, 2.0, 3.0], 9.0), 2);
        assert!(outside_range(&[1.0, 2.0], 2.5) && outside_range(&[1.0, 2.0], 0.5));
        assert!(!outside_range(&[1.0, 2.0], 2.0) && !outside_range(&[5.0], 9.0));
        // The parabola reproduces a quadratic exactly, on every interval.
        let xs = [0.0, 1.0, 3.0, 4.0];
        let ys: Vec<f64> = xs.iter().map(|x| 2.0 - x + 0.5 * x * x).collect();
        for x in [0.5, 2.0, 3.5] {
            assert!((quadratic(&xs, &ys, x) - (2.0 - x + 0.5 * x * x)).abs() < 1e-12);
        }
    }

    #[test]
    fn multilinear_reproduces_bilinear_functions() {
        // f = 1 + 2x + 3y + 4xy is reproduced exactly by bilinear interpolation.
        let xs = vec![0.0, 1.0, 3.0];
        let ys = vec![-1.0, 2.0];
        let mut v = Vec::new();
        for &x in &xs {
            for &y in &ys {
                v.push(1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y);
            }
        }
        let g = Grid::new(vec!["x".into(), "y".into()], vec![xs, ys], v).unwrap();
        for (x, y) in [(0.5, 0.0), (2.0, 1.5), (1.0, 2.0), (0.0, -1.0)] {
            let f = 1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y;
            assert!((g.at_clamped(&[x, y]) - f).abs() < 1e-12);
        }
        // Clamped outside: held at the edge.
        assert_eq!(g.at_clamped(&[-5.0, -1.0]), g.at_clamped(&[0.0, -1.0]));
        assert!(g.at(&[4.0, 0.0], Extrapolation::Error).is_err());
    }

    #[test]
    fn lookups_along_the_last_axis_give_the_bits_of_the_full_lookup() {
        // Axes of 3, 1 and 4 nodes (one constant), 3-D and 1-D, inside,
        // on nodes, outside and NaN.
        let axes = vec![vec![0.0, 1.5, 4.0], vec![2.0], vec![-1.0, 0.3, 2.0, 7.0]];
        let n = 3 * 4;
        let values: Vec<f64> = (0..n).map(|i| (i as f64 * 0.731).sin() * 10.0).collect();
        let g = Grid::new(vec!["a".into(), "b".into(), "c".into()], axes, values).unwrap();
        let lasts = [-3.0, -1.0, 0.1, 0.3, 1.234, 7.0, 9.0, f64::NAN];
        for a in [-1.0, 0.0, 0.7, 1.5, 3.9, 5.0] {
            for b in [0.0, 2.0, 3.0] {
                let along = g.along_last(&[a, b]);
                for c in lasts {
                    let (x, y) = (along.at(c), g.at_clamped(&[a, b, c]));
                    assert!(x.to_bits() == y.to_bits(), "{a} {b} {c}: {x} {y}");
                }
            }
        }
        let g1 = Grid::new(vec!["c".into()], vec![vec![0.0, 1.0]], vec![3.0, 5.0]).unwrap();
        for c in lasts {
            let (x, y) = (g1.along_last(&[]).at(c), g1.at_clamped(&[c]));
            assert!(x.to_bits() == y.to_bits(), "{c}: {x} {y}");
        }
        assert_eq!(g1.along_last(&[]).at(0.25), 3.5);
    }

    /// Rows in any order, repeated axis values in runs or not, ±0: the
    /// grid of the sorted rows.
    #[test]
    fn long_form_rows_in_any_order_give_one_grid() {
        let rows = [
            (2.0, 1.0, 6.0),
            (-0.0, 0.5, 2.0),
            (1.0, 0.5, 4.0),
            (0.0, 1.0, 3.0),
            (2.0, 0.5, 5.0),
            (1.0, 1.0, 1.5),
        ];
        let table = |rows: &[(f64, f64, f64)]| {
            Table::new("t")
                .with(Column::real(
                    "a",
                    Dim::None,
                    rows.iter().map(|r| r.0).collect(),
                ))
                .with(Column::real(
                    "b",
                    Dim::None,
                    rows.iter().map(|r| r.1).collect(),
                ))
                .with(Column::real(
                    "v",
                    Dim::None,
                    rows.iter().map(|r| r.2).collect(),
                ))
        };
        let g = Grid::from_long(&table(&rows), &["a", "b"], "v").unwrap();
        assert_eq!(g.axes, vec![vec![-0.0, 1.0, 2.0], vec![0.5, 1.0]]);
        assert_eq!(g.values, vec![2.0, 3.0, 4.0, 1.5, 5.0, 6.0]);
        let mut sorted = rows;
        sorted.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        let h = Grid::from_long(&table(&sorted), &["a", "b"], "v").unwrap();
        assert_eq!((g.axes, g.values), (h.axes, h.values));
    }

    #[test]
    fn long_form_needs_a_full_grid() {
        let t = Table::new("t")
            .with(Column::real("a", Dim::None, vec![1.0, 1.0, 2.0]))
            .with(Column::real("b", Dim::None, vec![0.0, 1.0, 0.0]))
            .with(Column::real("v", Dim::None, vec![1.0, 2.0, 3.0]));
        let e = Grid::from_long(&t, &["a", "b"], "v").unwrap_err();
        assert!(e.message.contains("a = 2, b = 1"), "{}", e.message);
    }
}
