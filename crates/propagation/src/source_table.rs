//! The one reader of source-noise tables (issue 12): the long form
//! `[source_time_s,] band_hz, theta_deg, [phi_deg,]` and exactly one level
//! column, `spl_db` (dB re 20 µPa) or `msp_pa2` (mean-square pressure,
//! Pa²), as `sources::spectrum::SourceSpectra` writes them. PRO (and FPT,
//! through PRO's `SourceTable`) and SUP read through it, so a column rule
//! or a check is written once.
//!
//! Checks, each naming the table and the row: every `band_hz` is a
//! 1/3-octave band (`anopp_core::bands`, one tolerance); a table has
//! exactly one of `spl_db` and `msp_pa2` (PRO used to take `msp_pa2`
//! when both were given, SUP refused: now both refuse, the two could
//! disagree); a mean-square pressure is not negative.

use anopp_core::bands::Band;
use anopp_core::constants::P_REF;
use anopp_core::grid::node_index;
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::{Error, Result};

/// The columns of a source-noise table, checked, by row.
#[derive(Debug)]
pub struct SourceRows<'a> {
    pub table: &'a Table,
    /// `source_time_s`, when the table has it.
    pub time: Option<&'a [f64]>,
    /// Band number of each row's `band_hz`.
    pub band_n: Vec<i32>,
    /// The distinct bands, in increasing order.
    pub bands: Vec<Band>,
    pub theta_deg: &'a [f64],
    /// `phi_deg`, when the table has it (axisymmetric otherwise).
    pub phi_deg: Option<&'a [f64]>,
    /// The level column's name: `spl_db` or `msp_pa2`.
    pub level_column: &'static str,
    /// Its values, per row.
    pub level: &'a [f64],
}

impl<'a> SourceRows<'a> {
    pub fn read(t: &'a Table) -> Result<SourceRows<'a>> {
        let in_db = t.one_of("the noise table", schema::SPL_DB, schema::MSP_PA2)?;
        let level_column = if in_db {
            schema::SPL_DB
        } else {
            schema::MSP_PA2
        };
        let time = t.opt_real(schema::SOURCE_TIME_S)?;
        let band = t.real(schema::BAND_HZ)?;
        let theta_deg = t.real(schema::THETA_DEG)?;
        let phi_deg = t.opt_real(schema::PHI_DEG)?;
        let level = t.real(level_column)?;
        // Tested without branching per row, searched when one is found.
        if !in_db && level.iter().fold(false, |neg, x| neg | (*x < 0.0)) {
            if let Some(i) = level.iter().position(|x| *x < 0.0) {
                return Err(Error::input(format!(
                    "{}: {}: negative mean-square pressure",
                    t.origin,
                    t.row_label(i)
                )));
            }
        }
        let (band_n, bands) = row_bands(t, band)?;
        Ok(SourceRows {
            table: t,
            time,
            band_n,
            bands,
            theta_deg,
            phi_deg,
            level_column,
            level,
        })
    }

    /// Whether the levels are in dB (`spl_db`) rather than Pa².
    pub fn in_db(&self) -> bool {
        self.level_column == schema::SPL_DB
    }

    /// `source_time_s`, or the table's missing-column error.
    pub fn require_time(&self) -> Result<&'a [f64]> {
        match self.time {
            Some(t) => Ok(t),
            None => self.table.real(schema::SOURCE_TIME_S),
        }
    }
}

/// The band number of every row of a `band_hz` column and the distinct
/// bands in order; a value that is no 1/3-octave band is an error naming
/// its row. Band lookups are memoised on the (few) distinct values.
pub fn row_bands(t: &Table, band: &[f64]) -> Result<(Vec<i32>, Vec<Band>)> {
    let mut seen: Vec<(u64, Band)> = Vec::new();
    let mut band_n = Vec::with_capacity(band.len());
    // Long tables hold a band in runs of rows, of one length, cycling
    // through the bands: a run is tried at the previous one's length and
    // its value at the slot after the previous one's in `seen`, before
    // the scan and the search.
    let (mut i, mut len, mut slot) = (0, 0, 0);
    while i < band.len() {
        let b = band[i];
        let bits = b.to_bits();
        let rest = &band[i..];
        let run = if len > 0
            && len <= rest.len()
            && all_bits(&rest[..len], b)
            && rest.get(len).is_none_or(|x| x.to_bits() != bits)
        {
            len
        } else {
            rest.iter()
                .position(|x| x.to_bits() != bits)
                .unwrap_or(rest.len())
        };
        let next = if slot + 1 < seen.len() { slot + 1 } else { 0 };
        slot = match seen.get(next) {
            Some(&(sb, _)) if sb == bits => next,
            _ => match seen.iter().position(|(sb, _)| *sb == bits) {
                Some(k) => k,
                None => {
                    let bb = Band::from_hz(b).ok_or_else(|| {
                        Error::input(format!(
                            "{}: {}: {b} Hz is not a 1/3-octave band",
                            t.origin,
                            t.row_label(i)
                        ))
                    })?;
                    seen.push((bits, bb));
                    seen.len() - 1
                }
            },
        };
        band_n.resize(i + run, seen[slot].1.n);
        (i, len) = (i + run, run);
    }
    let mut bands: Vec<Band> = Vec::new();
    for (_, bb) in seen {
        if !bands.iter().any(|x| x.n == bb.n) {
            bands.push(bb);
        }
    }
    bands.sort_by_key(|b| b.n);
    Ok((band_n, bands))
}

/// A source noise table ⟨p²⟩(t, band, θ, φ) in Pa², on a full grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceTable {
    pub times: Vec<f64>,
    pub bands: Vec<Band>,
    pub thetas: Vec<f64>,
    pub phis: Vec<f64>,
    /// Index ((t·nθ + θ)·nφ + φ)·n_band + band.
    pub msp: Vec<f64>,
    /// The reference radius r_s the table's levels are given at, from its
    /// constant `source_radius_m` column (None when it has none).
    pub radius_m: Option<f64>,
    /// Where the table came from, for messages.
    pub origin: String,
}

pub(crate) fn unique_sorted(v: &[f64]) -> Vec<f64> {
    // The distinct values kept sorted as they come (a long table has few:
    // its axes), then equal ones merged as a sort and dedup would.
    // An axis that cycles (θ within a band) finds each value at the slot
    // after the previous one's (or the first): tried before the search.
    let mut u: Vec<f64> = Vec::new();
    let mut last = None;
    let mut next = 0;
    for &x in v {
        if last == Some(x.to_bits()) {
            continue;
        }
        last = Some(x.to_bits());
        let k = if next == u.len() { 0 } else { next };
        if u.get(k).is_some_and(|a| a.to_bits() == x.to_bits()) {
            next = k + 1;
            continue;
        }
        match u.binary_search_by(|a| a.total_cmp(&x)) {
            Ok(i) => next = i + 1,
            Err(i) => {
                if u.len() == 1024 {
                    // Many distinct values: sorting them all is cheaper.
                    let mut all = v.to_vec();
                    all.sort_by(f64::total_cmp);
                    all.dedup();
                    return all;
                }
                u.insert(i, x);
                next = i + 1;
            }
        }
    }
    u.dedup();
    u
}

/// The constant `source_radius_m` of a table, if it has the column.
fn source_radius(t: &Table) -> Result<Option<f64>> {
    if !t.has(schema::SOURCE_RADIUS_M) {
        return Ok(None);
    }
    let r = t.real(schema::SOURCE_RADIUS_M)?;
    // Once r[0] > 0, `x != r[0] || !(x > 0)` is "other bits than r[0]":
    // tested without branching per row, searched on a miss.
    let all_r0 = r[0] > 0.0 && all_bits(r, r[0]);
    if !all_r0 {
        if let Some(i) = r.iter().position(|x| *x != r[0] || !(*x > 0.0)) {
            return Err(Error::input(format!(
                "{}: {}: source_radius_m must be one positive value for the whole table, found {} after {}",
                t.origin,
                t.row_label(i),
                r[i],
                r[0]
            )));
        }
    }
    Ok(Some(r[0]))
}

/// Whether `v` holds exactly the bits of `want`, compared without
/// branching per element (the layout checks below run over every row).
fn same_bits(v: &[f64], want: &[f64]) -> bool {
    v.len() == want.len()
        && v.iter()
            .zip(want)
            .fold(true, |same, (a, b)| same & (a.to_bits() == b.to_bits()))
}

/// Whether every value of `v` has the bits of `x` (eight at a time,
/// without branching per element).
fn all_bits(v: &[f64], x: f64) -> bool {
    let b = x.to_bits();
    let chunks = v.chunks_exact(8);
    let tail = chunks.remainder().iter().all(|a| a.to_bits() == b);
    tail && chunks
        .into_iter()
        .all(|c| c.iter().fold(true, |same, a| same & (a.to_bits() == b)))
}

/// The axes (times, θ, φ) when the rows are the full grid in the order the
/// source modules write (time, then band, then θ, then φ slowest to
/// fastest), every axis strictly increasing and every row's value the bits
/// of its node: what the general reading would find, without its searches.
/// None for any other table (which the general reading takes).
fn product_layout(
    time: &[f64],
    band_n: &[i32],
    theta: &[f64],
    phi: Option<&[f64]>,
) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let n = time.len();
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
    let run = |v: &[f64]| v.iter().position(|x| !same(*x, v[0])).unwrap_or(v.len());
    let nph = match phi {
        Some(p) => p[1..].iter().position(|x| same(*x, p[0]))? + 1,
        None => 1,
    };
    let per_band = match band_n.iter().position(|b| *b != band_n[0]) {
        Some(k) => k,
        None => run(time),
    };
    let per_time = run(time);
    if nph == 0 || per_band % nph != 0 || per_band == 0 || per_time % per_band != 0 {
        return None;
    }
    let (nth, nb) = (per_band / nph, per_time / per_band);
    if !n.is_multiple_of(per_time) {
        return None;
    }
    let nt = n / per_time;
    let times: Vec<f64> = (0..nt).map(|i| time[i * per_time]).collect();
    let thetas: Vec<f64> = (0..nth).map(|i| theta[i * nph]).collect();
    let phis: Vec<f64> = match phi {
        Some(p) => p[..nph].to_vec(),
        None => vec![0.0],
    };
    let increasing = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
    if !(increasing(&times) && increasing(&thetas) && increasing(&phis)) {
        return None;
    }
    // Every row against its node, one (time, band) block of rows at a
    // time: the block's time and band, its θ (each repeated nφ times) and φ
    // (cycling) columns.
    let b0 = band_n[0];
    let theta_block: Vec<f64> = thetas
        .iter()
        .flat_map(|th| std::iter::repeat_n(*th, nph))
        .collect();
    let phi_block: Vec<f64> = (0..nth).flat_map(|_| phis.iter().copied()).collect();
    for (it, &t) in times.iter().enumerate() {
        for ib in 0..nb {
            let r = (it * nb + ib) * per_band;
            let rows = r..r + per_band;
            let ok = all_bits(&time[rows.clone()], t)
                && band_n[rows.clone()].iter().all(|b| *b == b0 + ib as i32)
                && same_bits(&theta[rows.clone()], &theta_block)
                && phi.is_none_or(|p| same_bits(&p[rows], &phi_block));
            if !ok {
                return None;
            }
        }
    }
    Some((times, thetas, phis))
}

impl SourceTable {
    pub fn from_table(t: &Table) -> Result<SourceTable> {
        if t.rows() == 0 {
            return Err(Error::input(format!(
                "{}: the source noise table has no rows",
                t.origin
            )));
        }
        let rows = SourceRows::read(t)?;
        let time = rows.require_time()?;
        let theta = rows.theta_deg;
        let to_msp = |l: f64| P_REF * P_REF * 10f64.powf(l / 10.0);
        if let Some((times, thetas, phis)) = product_layout(time, &rows.band_n, theta, rows.phi_deg)
        {
            // The source modules' row order: each value's place follows from
            // its row, with no search (the same grid the general path finds).
            // Row block (time, band) holds the (θ, φ) nodes in order: its
            // values go to every nb-th place from (time's nodes, band).
            let (per_band, nb) = (thetas.len() * phis.len(), rows.bands.len());
            let in_db = rows.in_db();
            let mut values = vec![0.0; rows.level.len()];
            for (k, block) in rows.level.chunks(per_band).enumerate() {
                let (it, ib) = (k / nb, k % nb);
                let dst = &mut values[it * per_band * nb..(it + 1) * per_band * nb];
                for (node, &l) in dst.chunks_exact_mut(nb).zip(block) {
                    node[ib] = if in_db { to_msp(l) } else { l };
                }
            }
            return Ok(SourceTable {
                times,
                bands: rows.bands,
                thetas,
                phis,
                msp: values,
                radius_m: source_radius(t)?,
                origin: t.origin.clone(),
            });
        }
        let msp: Vec<f64> = if rows.in_db() {
            rows.level.iter().map(|&l| to_msp(l)).collect()
        } else {
            rows.level.to_vec()
        };
        let zeros;
        let phi: &[f64] = match rows.phi_deg {
            Some(p) => p,
            None => {
                zeros = vec![0.0; t.rows()];
                &zeros
            }
        };
        let times = unique_sorted(time);
        let thetas = unique_sorted(theta);
        let phis = unique_sorted(phi);
        let SourceRows { band_n, bands, .. } = rows;
        if bands.windows(2).any(|w| w[1].n != w[0].n + 1) {
            return Err(Error::input(format!(
                "{}: the bands must be contiguous 1/3-octave bands (for the subband slopes)",
                t.origin
            )));
        }
        let (nt, nth, nph, nb) = (times.len(), thetas.len(), phis.len(), bands.len());
        let n = nt * nth * nph * nb;
        if t.rows() != n {
            return Err(Error::input(format!(
                "{}: {} rows, but {nt} times × {nb} bands × {nth} θ × {nph} φ need {n}",
                t.origin,
                t.rows()
            )));
        }
        let mut values = vec![f64::NAN; n];
        let b0 = bands[0].n;
        // A row's node on each axis; the previous row's when its value is
        // the same (long tables repeat values in runs), else the next node
        // (or the first) when it holds the value (axes cycle), else a search.
        let node = |axis: &[f64], x: f64, last: &mut (u64, usize)| {
            if x.to_bits() != last.0 {
                let k = if last.1 + 1 < axis.len() {
                    last.1 + 1
                } else {
                    0
                };
                let i = if axis[k] == x && (k == 0 || axis[k - 1] < x) {
                    k
                } else {
                    node_index(axis, x)
                };
                *last = (x.to_bits(), i);
            }
            last.1
        };
        let (mut lt, mut lth, mut lph) = ((u64::MAX, 0), (u64::MAX, 0), (u64::MAX, 0));
        for r in 0..t.rows() {
            let it = node(&times, time[r], &mut lt);
            let ith = node(&thetas, theta[r], &mut lth);
            let iph = node(&phis, phi[r], &mut lph);
            let ib = (band_n[r] - b0) as usize;
            let k = ((it * nth + ith) * nph + iph) * nb + ib;
            if !values[k].is_nan() {
                return Err(Error::input(format!(
                    "{}: {} repeats a grid point",
                    t.origin,
                    t.row_label(r)
                )));
            }
            values[k] = msp[r];
        }
        Ok(SourceTable {
            times,
            bands,
            thetas,
            phis,
            msp: values,
            radius_m: source_radius(t)?,
            origin: t.origin.clone(),
        })
    }

    /// Mean-square pressure per band at (t, θ, φ), multilinear in p² or dB.
    pub fn at(&self, t: f64, theta: f64, phi: f64, in_db: bool, out: &mut [f64]) {
        use anopp_core::grid::{bracket, for_each_corner};
        let nb = self.bands.len();
        let (nth, nph) = (self.thetas.len(), self.phis.len());
        let ax = [
            bracket(&self.times, t),
            bracket(&self.thetas, theta),
            bracket(&self.phis, phi),
        ];
        let lens = [self.times.len(), nth, nph];
        out.iter_mut().for_each(|x| *x = 0.0);
        let mut wsum = 0.0;
        for_each_corner(&lens, &ax, |cell, w| {
            wsum += w;
            let base = cell * nb;
            for (o, v) in out.iter_mut().zip(&self.msp[base..base + nb]) {
                *o += w * if in_db {
                    10.0 * (v.max(1e-300)).log10()
                } else {
                    *v
                };
            }
        });
        if in_db {
            out.iter_mut()
                .for_each(|x| *x = 10f64.powf(*x / wsum / 10.0));
        } else if wsum != 1.0 && wsum > 0.0 {
            out.iter_mut().for_each(|x| *x /= wsum);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::table::Column;
    use anopp_core::units::Dim;

    #[test]
    fn unique_sorted_is_sort_and_dedup() {
        let reference = |v: &[f64]| {
            let mut u = v.to_vec();
            u.sort_by(f64::total_cmp);
            u.dedup();
            u
        };
        let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let periodic: Vec<f64> = (0..2000).map(|i| ((i * 7) % 17) as f64 * 10.0).collect();
        let runs: Vec<f64> = (0..2000).map(|i| (i / 24) as f64 * 0.5).collect();
        let zeros = vec![0.0, -0.0, 1.0, 0.0, -0.0, -1.0];
        let many: Vec<f64> = (0..3000).map(|i| ((i * 7919) % 3001) as f64).collect();
        for v in [periodic, runs, zeros, many, vec![], vec![5.0]] {
            assert_eq!(bits(unique_sorted(&v)), bits(reference(&v)));
        }
    }

    /// A table in the source modules' row order is read by its layout;
    /// the same rows in another order by searching: the same grid.
    #[test]
    fn the_product_layout_gives_the_searched_grid() {
        let mut cols: [Vec<f64>; 5] = Default::default();
        for t in [0.0, 0.5, 2.0] {
            for b in [500.0, 630.0, 800.0] {
                for th in [10.0, 90.0] {
                    for ph in [-30.0, 0.0, 45.0] {
                        let l = 60.0 + t + b / 100.0 + th / 10.0 + ph / 7.0;
                        for (c, v) in cols.iter_mut().zip([t, b, th, ph, l]) {
                            c.push(v);
                        }
                    }
                }
            }
        }
        let make = |cols: &[Vec<f64>; 5], with_phi: bool| {
            let mut t = Table::new("noise")
                .with(Column::real("source_time", Dim::Time, cols[0].clone()))
                .with(Column::real("band", Dim::Frequency, cols[1].clone()))
                .with(Column::real("theta", Dim::Angle, cols[2].clone()));
            if with_phi {
                t.push(Column::real("phi", Dim::Angle, cols[3].clone()));
            }
            t.with(Column::real("spl", Dim::Decibel, cols[4].clone()))
        };
        let reversed = |cols: &[Vec<f64>; 5]| {
            let mut r = cols.clone();
            r.iter_mut().for_each(|c| c.reverse());
            r
        };
        let rows = cols[0].len();
        let t = SourceTable::from_table(&make(&cols, true)).unwrap();
        assert_eq!(t.msp.len(), rows);
        assert_eq!(
            t,
            SourceTable::from_table(&make(&reversed(&cols), true)).unwrap()
        );
        assert_eq!((t.times.len(), t.thetas.len(), t.phis.len()), (3, 2, 3));
        // Without φ: one azimuth per (time, band, θ).
        let one: [Vec<f64>; 5] =
            std::array::from_fn(|k| cols[k].iter().step_by(3).copied().collect());
        let t = SourceTable::from_table(&make(&one, false)).unwrap();
        assert_eq!(t.phis, vec![0.0]);
        assert_eq!(
            t,
            SourceTable::from_table(&make(&reversed(&one), false)).unwrap()
        );
        // A repeated row is still refused.
        let mut dup = one.clone();
        dup.iter_mut().for_each(|c| c[1] = c[0]);
        assert!(SourceTable::from_table(&make(&dup, false)).is_err());
    }

    fn table(level: Vec<Column>) -> Table {
        let mut t = Table::new("noise")
            .with(Column::real("band", Dim::Frequency, vec![500.0, 630.0]))
            .with(Column::real("theta", Dim::Angle, vec![90.0, 90.0]));
        for c in level {
            t = t.with(c);
        }
        t
    }

    #[test]
    fn one_level_column_no_negative_pressure() {
        let spl = || Column::real("spl", Dim::Decibel, vec![80.0, 70.0]);
        let msp = |v: Vec<f64>| Column::real("msp", Dim::MeanSquarePressure, v);
        let t = table(vec![spl()]);
        let rows = SourceRows::read(&t).unwrap();
        assert!(rows.in_db());
        assert_eq!(rows.band_n, vec![27, 28]);
        assert!(rows.time.is_none() && rows.require_time().is_err());
        let both = table(vec![spl(), msp(vec![1.0, 1.0])]);
        let e = SourceRows::read(&both).unwrap_err();
        assert!(e.message.contains("exactly one of"), "{}", e.message);
        let neither = table(vec![]);
        assert!(SourceRows::read(&neither).is_err());
        let negative = table(vec![msp(vec![1.0, -1.0])]);
        let e = SourceRows::read(&negative).unwrap_err();
        assert!(e.message.contains("row 2: negative"), "{}", e.message);
    }

    /// Runs of one length cycling through the bands (the source modules'
    /// layout), then runs of other lengths and bands revisited out of
    /// order: each row's band is its own value's.
    #[test]
    fn row_bands_is_each_rows_band() {
        let hz = [50.0, 63.0, 80.0, 100.0, 125.0];
        let mut band: Vec<f64> = (0..6).flat_map(|k| vec![hz[k % 5]; 3]).collect();
        for (k, n) in [(2, 1), (0, 4), (4, 3), (4, 3), (1, 2), (3, 3), (0, 1)] {
            band.extend(std::iter::repeat_n(hz[k], n));
        }
        let t = Table::new("noise").with(Column::real("band", Dim::Frequency, band.clone()));
        let (band_n, bands) = row_bands(&t, &band).unwrap();
        let want: Vec<i32> = band.iter().map(|b| Band::from_hz(*b).unwrap().n).collect();
        assert_eq!(band_n, want);
        assert_eq!(
            bands.iter().map(|b| b.n).collect::<Vec<_>>(),
            [17, 18, 19, 20, 21]
        );
        // A band off the set in a run of the cycle's length: its first row.
        band[7] = 70.0;
        band[8] = 70.0;
        let e = row_bands(&t, &band).unwrap_err();
        assert!(e.message.contains("row 8: 70 Hz"), "{}", e.message);
    }

    #[test]
    fn a_band_off_the_set_names_its_row() {
        let t = Table::new("noise")
            .with(Column::real("band", Dim::Frequency, vec![500.0, 520.0]))
            .with(Column::real("theta", Dim::Angle, vec![90.0, 90.0]))
            .with(Column::real("spl", Dim::Decibel, vec![80.0, 70.0]));
        let e = SourceRows::read(&t).unwrap_err();
        assert!(
            e.message.contains("row 2: 520 Hz is not a 1/3-octave band"),
            "{}",
            e.message
        );
    }
}
