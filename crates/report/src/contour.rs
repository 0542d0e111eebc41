//! Contour lines and enclosed areas of a gridded field (noise footprints).
//!
//! # Method
//!
//! Marching squares on the rectangular grid. A grid point is *inside* a
//! level when its value is `>= level`. On every cell edge whose two ends
//! differ (one inside, one outside) the crossing point is placed by linear
//! interpolation along the edge, `t = (level − v_a) / (v_b − v_a)` from the
//! lower-index end `a` (the same expression for both cells sharing the edge,
//! so the point is bit-identical). Within a cell the contour is a straight
//! segment between two crossings.
//!
//! **Saddle rule.** A cell whose diagonal corners are inside and the other
//! two outside is decided by its centre value, taken as the mean of its four
//! corners (the bilinear interpolant's value at the centre): if the mean is
//! `>= level` the two inside corners are joined through the cell (the
//! segments cut off the outside corners), otherwise the two inside corners
//! are cut off separately.
//!
//! **Values equal to the level.** Such a point is inside (`>=`), so the
//! topology is that of a field nudged up by an infinitesimal amount: every
//! crossing belongs to exactly one grid edge, and each crossing has at most
//! one segment arriving and one leaving, so chains never branch or cross.
//! Crossings that fall on the same grid point (t = 0 or 1) are the grid
//! point's exact coordinates; consecutive equal points are merged, so no
//! zero-length segment is written, and a chain that collapses to a single
//! point (a grid value equal to the level at an isolated maximum) is
//! dropped. Interpolation never divides by zero (the two ends differ).
//!
//! **Chains.** Segments are oriented with the inside (higher values) on the
//! left and joined end to end into maximal polylines: open chains run from
//! the grid boundary to the grid boundary, closed chains repeat their first
//! point at the end (and run counter-clockwise around a maximum). Order is
//! deterministic: chains start at the first unused segment in cell order
//! (rows of increasing `y`, cells of increasing `x`), open chains first.
//!
//! **Area.** The area of the region `value >= level` is the area of the
//! polygons the contour cuts out of each cell — corners inside the level
//! plus the crossing points, split along the contour segments (two pieces
//! in a saddle cell joined the other way) — summed over the cells with the
//! shoelace formula. It is therefore *exactly* the area bounded by the
//! returned polylines and the grid boundary (no separate approximation): it
//! is exact for a field linear in `x` and `y`, and for a smooth field its
//! error is that of the polygon, second order in the grid spacing: for the
//! circle of radius `R` of `100 − 20·log10(r/r0)` on spacing `h` the area
//! is low by 0.06–0.10·(h/R)² (−3.3e-5 at h/R = 0.02, −3.8e-4 at 0.08) and
//! the contour points lie within h²/(8R) of the circle (tests/contour.rs).
//! A level at or below every value gives the
//! whole grid area and no lines; a level above every value gives no lines
//! and zero area.

use anopp_core::{Error, Result};

/// A rectangular grid of values: `xs` (length `nx`, strictly increasing),
/// `ys` (length `ny`, strictly increasing), `values[iy * nx + ix]`.
#[derive(Debug, Clone, PartialEq)]
pub struct GridField {
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<f64>,
}

impl GridField {
    /// The value at grid point `(ix, iy)`.
    pub fn at(&self, ix: usize, iy: usize) -> f64 {
        self.values[iy * self.xs.len() + ix]
    }

    /// Fails unless the grid is at least 2 × 2, the axes are finite and
    /// strictly increasing, `values` has `nx · ny` entries and every value
    /// is finite (NaN is rejected, naming the grid point).
    pub fn validate(&self) -> Result<()> {
        let (nx, ny) = (self.xs.len(), self.ys.len());
        if nx < 2 || ny < 2 {
            return Err(Error::input(format!(
                "contour grid: need at least 2 x 2 points, got {nx} x {ny}"
            )));
        }
        for (name, axis) in [("x", &self.xs), ("y", &self.ys)] {
            if let Some(i) = axis.iter().position(|v| !v.is_finite()) {
                return Err(Error::input(format!(
                    "contour grid: {name}[{i}] = {} is not finite",
                    axis[i]
                )));
            }
            if let Some(i) = axis.windows(2).position(|w| !(w[1] > w[0])) {
                return Err(Error::input(format!(
                    "contour grid: {name} must be strictly increasing, but {name}[{}] = {} follows {name}[{i}] = {}",
                    i + 1,
                    axis[i + 1],
                    axis[i]
                )));
            }
        }
        if self.values.len() != nx * ny {
            return Err(Error::input(format!(
                "contour grid: {} values for a {nx} x {ny} grid (need {})",
                self.values.len(),
                nx * ny
            )));
        }
        if let Some(k) = self.values.iter().position(|v| !v.is_finite()) {
            return Err(Error::input(format!(
                "contour grid: value at x = {}, y = {} (ix {}, iy {}) is {}",
                self.xs[k % nx],
                self.ys[k / nx],
                k % nx,
                k / nx,
                self.values[k]
            )));
        }
        Ok(())
    }

    /// `(min, max)` of the values (`(0, 0)` when empty).
    pub fn value_range(&self) -> (f64, f64) {
        crate::axis::min_max(self.values.iter())
    }
}

/// The contour of one level: its polylines (closed ones repeat the first
/// point at the end) and the area, m² (in units of x·y), where the field is
/// `>= level`.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    pub level: f64,
    pub polylines: Vec<Vec<(f64, f64)>>,
    pub area: f64,
}

impl Contour {
    /// Whether polyline `i` is closed (first point equals last).
    pub fn is_closed(&self, i: usize) -> bool {
        let p = &self.polylines[i];
        p.len() > 2 && p.first() == p.last()
    }
}

/// Contours of `field` at each of `levels` (in the given order).
pub fn contours(field: &GridField, levels: &[f64]) -> Result<Vec<Contour>> {
    field.validate()?;
    if let Some(i) = levels.iter().position(|l| !l.is_finite()) {
        return Err(Error::input(format!(
            "contour levels: level {} ({}) is not finite",
            i + 1,
            levels[i]
        )));
    }
    Ok(levels.iter().map(|&l| contour_level(field, l)).collect())
}

/// Mirror a one-sided field (`ys[0] >= 0`) about `y = 0`: every row with
/// `y > 0` is copied to `−y`; a row at exactly `y = 0` is kept once (the
/// duplicated track row is dropped). The result has `2·ny − 1` rows when
/// `ys[0] == 0` and `2·ny` otherwise. A field that already reaches `y < 0`
/// is returned unchanged.
pub fn mirror_about_track(field: &GridField) -> GridField {
    let nx = field.xs.len();
    if !matches!(field.ys.first(), Some(&y0) if y0 >= 0.0)
        || field.values.len() != nx * field.ys.len()
    {
        return field.clone();
    }
    let mut ys = Vec::with_capacity(2 * field.ys.len());
    let mut values = Vec::with_capacity(2 * field.values.len());
    for (iy, &y) in field.ys.iter().enumerate().rev() {
        if y > 0.0 {
            ys.push(-y);
            values.extend_from_slice(&field.values[iy * nx..(iy + 1) * nx]);
        }
    }
    ys.extend_from_slice(&field.ys);
    values.extend_from_slice(&field.values);
    GridField {
        xs: field.xs.clone(),
        ys,
        values,
    }
}

/// Node id of a crossing: horizontal edge `(ix, iy)–(ix+1, iy)` is
/// `2·(iy·nx + ix)`, vertical edge `(ix, iy)–(ix, iy+1)` is that plus 1.
fn edge_id(nx: usize, ix: usize, iy: usize, vertical: bool) -> usize {
    2 * (iy * nx + ix) + usize::from(vertical)
}

/// The crossing point on edge `node` (interpolated from its lower-index
/// end; exact grid-point coordinates at t = 0 and t = 1).
fn crossing(field: &GridField, level: f64, node: usize) -> (f64, f64) {
    let nx = field.xs.len();
    let k = node / 2;
    let (ix, iy) = (k % nx, k / nx);
    let vertical = node % 2 == 1;
    let va = field.at(ix, iy);
    let (vb, (xa, ya), (xb, yb)) = if vertical {
        (
            field.at(ix, iy + 1),
            (field.xs[ix], field.ys[iy]),
            (field.xs[ix], field.ys[iy + 1]),
        )
    } else {
        (
            field.at(ix + 1, iy),
            (field.xs[ix], field.ys[iy]),
            (field.xs[ix + 1], field.ys[iy]),
        )
    };
    let t = (level - va) / (vb - va);
    if t <= 0.0 {
        (xa, ya)
    } else if t >= 1.0 {
        (xb, yb)
    } else {
        (xa + t * (xb - xa), ya + t * (yb - ya))
    }
}

/// One event on the counter-clockwise walk round a cell.
#[derive(Clone, Copy)]
enum Event {
    /// Corner `k` (inside the level), at this position.
    Corner((f64, f64)),
    /// Crossing on edge `k` of the cell: node id, exit (inside → outside)?
    Cross(usize, bool),
}

fn contour_level(field: &GridField, level: f64) -> Contour {
    let (nx, ny) = (field.xs.len(), field.ys.len());
    let mut segments: Vec<(usize, usize)> = Vec::new();
    let mut area = 0.0;
    for iy in 0..ny - 1 {
        for ix in 0..nx - 1 {
            let v = [
                field.at(ix, iy),
                field.at(ix + 1, iy),
                field.at(ix + 1, iy + 1),
                field.at(ix, iy + 1),
            ];
            let inside = v.map(|x| x >= level);
            let n_in = inside.iter().filter(|&&b| b).count();
            let (x0, x1, y0, y1) = (
                field.xs[ix],
                field.xs[ix + 1],
                field.ys[iy],
                field.ys[iy + 1],
            );
            if n_in == 0 {
                continue;
            }
            if n_in == 4 {
                area += (x1 - x0) * (y1 - y0);
                continue;
            }
            let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
            let edges = [
                edge_id(nx, ix, iy, false),
                edge_id(nx, ix + 1, iy, true),
                edge_id(nx, ix, iy + 1, false),
                edge_id(nx, ix, iy, true),
            ];
            let mut events: Vec<Event> = Vec::with_capacity(8);
            for k in 0..4 {
                if inside[k] {
                    events.push(Event::Corner(corners[k]));
                }
                if inside[k] != inside[(k + 1) % 4] {
                    events.push(Event::Cross(edges[k], inside[k]));
                }
            }
            // Pair each exit with the next entry (counter-clockwise) or,
            // in a saddle whose centre is outside, with the previous one.
            let crosses: Vec<(usize, usize, bool)> = events
                .iter()
                .enumerate()
                .filter_map(|(i, e)| match *e {
                    Event::Cross(id, exit) => Some((i, id, exit)),
                    Event::Corner(_) => None,
                })
                .collect();
            let m = crosses.len();
            let saddle = m == 4;
            let join_inside = !saddle || 0.25 * ((v[0] + v[1]) + (v[2] + v[3])) >= level;
            // pair[j] = index in `crosses` of the entry that exit j leads to.
            let mut pair = vec![usize::MAX; m];
            for j in 0..m {
                if crosses[j].2 {
                    let e = if join_inside {
                        (j + 1) % m
                    } else {
                        (j + m - 1) % m
                    };
                    pair[j] = e;
                    segments.push((crosses[j].1, crosses[e].1));
                }
            }
            // Polygons: exit → (segment) → entry → inside corners → exit …
            let pos = |e: &Event| match *e {
                Event::Corner(p) => p,
                Event::Cross(id, _) => crossing(field, level, id),
            };
            let mut used = vec![false; m];
            for start in 0..m {
                if !crosses[start].2 || used[start] {
                    continue;
                }
                let mut poly: Vec<(f64, f64)> = Vec::with_capacity(8);
                let mut j = start;
                loop {
                    used[j] = true;
                    poly.push(pos(&events[crosses[j].0]));
                    let entry = pair[j];
                    poly.push(pos(&events[crosses[entry].0]));
                    // Walk on from the entry to the next exit.
                    let mut i = (crosses[entry].0 + 1) % events.len();
                    while let Event::Corner(p) = events[i] {
                        poly.push(p);
                        i = (i + 1) % events.len();
                    }
                    j = crosses.iter().position(|c| c.0 == i).unwrap_or(start);
                    if j == start || used[j] {
                        break;
                    }
                }
                area += polygon_area(&poly, (x0, y0));
            }
        }
    }
    Contour {
        level,
        polylines: join_chains(field, level, &segments),
        area,
    }
}

/// Shoelace area (counter-clockwise positive) about `origin`.
fn polygon_area(poly: &[(f64, f64)], origin: (f64, f64)) -> f64 {
    let n = poly.len();
    let mut s = 0.0;
    for i in 0..n {
        let (ax, ay) = (poly[i].0 - origin.0, poly[i].1 - origin.1);
        let (bx, by) = (
            poly[(i + 1) % n].0 - origin.0,
            poly[(i + 1) % n].1 - origin.1,
        );
        s += ax * by - bx * ay;
    }
    0.5 * s
}

/// Join oriented segments `(from, to)` into maximal chains of points.
fn join_chains(field: &GridField, level: f64, segments: &[(usize, usize)]) -> Vec<Vec<(f64, f64)>> {
    use std::collections::{HashMap, HashSet};
    // Lookups only (never iterated), so the output order does not depend on
    // the hash order.
    let mut out_of: HashMap<usize, usize> = HashMap::with_capacity(segments.len());
    let mut has_in: HashSet<usize> = HashSet::with_capacity(segments.len());
    for (i, &(a, b)) in segments.iter().enumerate() {
        out_of.insert(a, i);
        has_in.insert(b);
    }
    let mut used = vec![false; segments.len()];
    let mut chains = Vec::new();
    let mut trace = |first: usize, used: &mut Vec<bool>| {
        let mut nodes = vec![segments[first].0];
        let mut s = first;
        loop {
            used[s] = true;
            let to = segments[s].1;
            nodes.push(to);
            match out_of.get(&to) {
                Some(&n) if !used[n] => s = n,
                _ => break,
            }
        }
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(nodes.len());
        for &n in &nodes {
            let p = crossing(field, level, n);
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        let closed = nodes.first() == nodes.last();
        let distinct = if closed && pts.len() > 1 && pts.first() == pts.last() {
            pts.len() - 1
        } else {
            pts.len()
        };
        if distinct >= 2 {
            if closed && pts.first() != pts.last() {
                // The closing point was merged into its neighbour.
                let p0 = pts[0];
                pts.push(p0);
            }
            chains.push(pts);
        }
    };
    // Open chains start where nothing arrives (on the grid boundary).
    for i in 0..segments.len() {
        if !used[i] && !has_in.contains(&segments[i].0) {
            trace(i, &mut used);
        }
    }
    for i in 0..segments.len() {
        if !used[i] {
            trace(i, &mut used);
        }
    }
    chains
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_cell_cases() {
        let f = GridField {
            xs: vec![0.0, 1.0],
            ys: vec![0.0, 1.0],
            values: vec![1.0, 0.0, 0.0, 0.0],
        };
        let c = contour_level(&f, 0.5);
        assert_eq!(c.polylines, vec![vec![(0.5, 0.0), (0.0, 0.5)]]);
        assert!((c.area - 0.125).abs() < 1e-15);
    }
}
