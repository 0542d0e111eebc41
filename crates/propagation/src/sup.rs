//! General Suppression Module, SUP (manual 5.2): a suppression factor
//! S(f, θ, φ) = ⟨p²⟩_s / ⟨p²⟩ (eq 1) applied to a source noise table.
//!
//! Inputs: `source`, a noise table in long form with `band_hz, theta_deg,
//! [phi_deg,]` and `spl_db` (dB re 20 µPa) or `msp_pa2` (mean-square
//! pressure), any other columns (e.g. `source_time_s`) carried through
//! unchanged; `suppression`, a table with `band_hz, theta_deg, [phi_deg,]`
//! and either `factor` (S, linear, ≥ 0) or `suppression_db` (10 log10 S,
//! negative for a reduction). S is taken at the band of each row (every
//! band of the noise table must be in the suppression table) and
//! interpolated linearly in θ and φ (in the form given), held at the edges
//! of its angle ranges. Without `phi_deg` in the suppression table S is
//! axisymmetric. With a `source_time_s` column S also depends on source
//! time (an anopp extension: a suppressor or power setting that changes
//! along the flight path), interpolated linearly in it and held at its
//! ends; the noise table must then have `source_time_s`. The noise table
//! is read by `source_table::SourceRows`, the reader PRO uses: exactly one
//! of `spl_db` and `msp_pa2`, every band a 1/3-octave band, no negative
//! mean-square pressure (refused, with its row).
//!
//! Output `suppressed_noise`: the input table with `spl_db` or `msp_pa2`
//! replaced by the suppressed values, in the same form (eq 1; eq 2 is how
//! an SPL follows from a mean-square pressure). A factor of 0 on a dB
//! table gives the −100 dB floor of PRO, never −∞. Every other column
//! shares its values with the input's (none are copied).

use anopp_core::bands::Band;
use anopp_core::schema;
use anopp_core::table::{Column, ColumnData, Table};
use anopp_core::{Error, Grid, Result};

use crate::pro::SPL_FLOOR_DB;
use crate::source_table::SourceRows;

/// S(θ, φ) per band, as grids in the form given (dB or linear).
pub(crate) struct Suppression {
    in_db: bool,
    by_band: Vec<(i32, Grid)>,
    has_phi: bool,
    has_time: bool,
}

impl Suppression {
    pub(crate) fn from_table(t: &Table) -> Result<Suppression> {
        // `factor` is linear, `suppression_db` in dB.
        let in_db = !t.one_of(
            "the suppression table",
            schema::FACTOR,
            schema::SUPPRESSION_DB,
        )?;
        let value_col = if in_db {
            schema::SUPPRESSION_DB
        } else {
            schema::FACTOR
        };
        let band = t.real(schema::BAND_HZ)?;
        let v = t.real(value_col)?;
        if !in_db {
            if let Some(i) = v.iter().position(|x| *x < 0.0) {
                return Err(Error::input(format!(
                    "{}: {}: negative suppression factor",
                    t.origin,
                    t.row_label(i)
                )));
            }
        }
        let has_phi = t.has(schema::PHI_DEG);
        let has_time = t.has(schema::SOURCE_TIME_S);
        let mut numbers: Vec<i32> = Vec::new();
        let mut n_of_row = Vec::with_capacity(t.rows());
        for (i, b) in band.iter().enumerate() {
            let n = Band::from_hz(*b)
                .ok_or_else(|| {
                    Error::input(format!(
                        "{}: {}: {b} Hz is not a 1/3-octave band",
                        t.origin,
                        t.row_label(i)
                    ))
                })?
                .n;
            n_of_row.push(n);
            if !numbers.contains(&n) {
                numbers.push(n);
            }
        }
        let mut by_band = Vec::new();
        for n in numbers {
            let keep: Vec<bool> = n_of_row.iter().map(|m| *m == n).collect();
            let sub = t.filter_rows(&keep);
            let mut axes: Vec<&str> = vec![schema::THETA_DEG];
            if has_phi {
                axes.push(schema::PHI_DEG);
            }
            if has_time {
                axes.insert(0, schema::SOURCE_TIME_S);
            }
            by_band.push((n, Grid::from_long(&sub, &axes, value_col)?));
        }
        Ok(Suppression {
            in_db,
            by_band,
            has_phi,
            has_time,
        })
    }
}

/// Apply the suppression to a noise table (manual 5.2 eq 1).
pub fn suppress(noise: &Table, s: &Table) -> Result<Table> {
    let sup = Suppression::from_table(s)?;
    let rows = SourceRows::read(noise)?;
    let (level_col, noise_db) = (rows.level_column, rows.in_db());
    let (band, theta, phi) = (noise.real(schema::BAND_HZ)?, rows.theta_deg, rows.phi_deg);
    let time = if sup.has_time {
        if rows.time.is_none() {
            return Err(Error::input(format!(
                "{}: the suppression table {} depends on source_time_s, which the noise table lacks",
                noise.origin, s.origin
            )));
        }
        rows.time
    } else {
        None
    };
    let level = rows.level;
    // The grid of each band number, found once (band numbers are small).
    let b_lo = sup.by_band.iter().map(|(n, _)| *n).min().unwrap_or(0);
    let b_hi = sup.by_band.iter().map(|(n, _)| *n).max().unwrap_or(0);
    let mut grid_of: Vec<Option<&Grid>> = vec![None; (b_hi - b_lo + 1).max(0) as usize];
    for (n, g) in &sup.by_band {
        grid_of[(n - b_lo) as usize] = Some(g);
    }
    // S depends on the row's band and coordinates only: rows that repeat
    // them (the same band and angles at every source time) reuse it from
    // the slot of their position in the first time's block (the key
    // compared in full); a grid value seen on the previous lookup reuses
    // its conversion.
    let period = match rows.time {
        Some(t) => t
            .iter()
            .position(|x| x.to_bits() != t[0].to_bits())
            .unwrap_or(t.len()),
        None => noise.rows(),
    }
    .max(1);
    // (key, (S, 10 lg S)) per slot.
    type Slot = Option<([u64; 4], (f64, f64))>;
    let mut memo: Vec<Slot> = vec![None; period.min(noise.rows())];
    let mut last_sv: Option<(u64, (f64, f64))> = None;
    // S (and 10 lg S) of one row, through the slot memo.
    let s_of_row = |r: usize,
                    memo: &mut Vec<Slot>,
                    last_sv: &mut Option<(u64, (f64, f64))>|
     -> Result<(f64, f64)> {
        let n = rows.band_n[r];
        let grid = (n >= b_lo && n <= b_hi)
            .then(|| grid_of[(n - b_lo) as usize])
            .flatten()
            .ok_or_else(|| {
                Error::input(format!(
                    "{}: the suppression table has no band {} Hz (needed by {} {})",
                    s.origin,
                    band[r],
                    noise.origin,
                    noise.row_label(r)
                ))
            })?;
        // Coordinates in the grid's axis order: [time,] θ [, φ].
        let mut x = [0.0; 3];
        let mut d = 0;
        if let Some(t) = time {
            x[d] = t[r];
            d += 1;
        }
        x[d] = theta[r];
        d += 1;
        if sup.has_phi {
            x[d] = phi.map_or(0.0, |p| p[r]);
            d += 1;
        }
        // The grid's value depends on a time only through its bracket on
        // the grid's time axis: rows at times with the same bracket (held
        // before and after the table's times) share it.
        let (ti, tw) = match time {
            Some(_) => anopp_core::grid::bracket(&grid.axes[0], x[0]),
            None => (0, 0.0),
        };
        let at = usize::from(time.is_some());
        let key = [
            n as u32 as u64 | (ti as u64) << 32,
            tw.to_bits(),
            x[at].to_bits(),
            x[at + 1].to_bits(),
        ];
        let slot = &mut memo[r % period];
        Ok(match slot {
            Some((k, v)) if *k == key => *v,
            _ => {
                let sv = grid.at_clamped(&x[..d]);
                let v = match *last_sv {
                    Some((bits, v)) if bits == sv.to_bits() => v,
                    _ if sup.in_db => (10f64.powf(sv / 10.0), sv),
                    _ => (sv, 10.0 * sv.log10()),
                };
                *last_sv = Some((sv.to_bits(), v));
                *slot = Some((key, v));
                v
            }
        })
    };
    let n_rows = noise.rows();
    let mut out_level = Vec::with_capacity(level.len());
    // S of the last block of `period` rows, and what made it: the time
    // brackets on every band's grid, when the block was one source time
    // laid out as the first block (same bands and angles, bit for bit).
    // A block with the same layout and brackets has every slot's key equal
    // to the last block's, so the same S: it is reused whole.
    let mut block_s: Vec<(f64, f64)> = vec![(0.0, 0.0); period.min(n_rows)];
    let mut block_made_by: Option<Vec<(usize, u64)>> = None;
    let same_bits = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    let mut start = 0;
    while start < n_rows {
        let end = (start + period).min(n_rows);
        let laid_out_as_first = end - start == period
            && (start == 0
                || (rows.band_n[start..end] == rows.band_n[..period]
                    && same_bits(&theta[start..end], &theta[..period])
                    && phi.is_none_or(|p| same_bits(&p[start..end], &p[..period]))))
            && time.is_none_or(|t| {
                t[start..end]
                    .iter()
                    .all(|x| x.to_bits() == t[start].to_bits())
            });
        let made_by: Option<Vec<(usize, u64)>> = laid_out_as_first.then(|| match time {
            Some(t) => sup
                .by_band
                .iter()
                .map(|(_, g)| {
                    let (i, w) = anopp_core::grid::bracket(&g.axes[0], t[start]);
                    (i, w.to_bits())
                })
                .collect(),
            None => Vec::new(),
        });
        let reuse = made_by.is_some() && made_by == block_made_by;
        if !reuse {
            for r in start..end {
                block_s[r - start] = s_of_row(r, &mut memo, &mut last_sv)?;
            }
            block_made_by = made_by;
        }
        let lv = &level[start..end];
        if noise_db {
            out_level.extend(lv.iter().zip(&block_s).map(|(l, (s_lin, s_db))| {
                if *s_lin > 0.0 {
                    (l + s_db).max(SPL_FLOOR_DB)
                } else {
                    SPL_FLOOR_DB
                }
            }));
        } else {
            out_level.extend(lv.iter().zip(&block_s).map(|(l, (s_lin, _))| l * s_lin));
        }
        start = end;
    }
    // The input's columns, shared (no values copied: `Reals`), the level
    // column replaced (not copied first).
    let mut out_level = Some(out_level);
    let columns = noise
        .columns
        .iter()
        .map(|c| {
            if c.name() == level_col {
                Column {
                    quantity: c.quantity.clone(),
                    dim: c.dim,
                    data: ColumnData::Real(out_level.take().unwrap_or_default().into()),
                }
            } else {
                c.clone()
            }
        })
        .collect();
    let out = Table {
        columns,
        origin: String::new(),
        row_lines: None,
        shown_in_db: noise.shown_in_db,
    };
    debug_assert!(out.columns.iter().any(|c: &Column| c.name() == level_col));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::units::Dim;

    fn noise(db: bool) -> Table {
        let band = vec![500.0, 500.0, 1000.0, 1000.0];
        let theta = vec![30.0, 90.0, 30.0, 90.0];
        let v = vec![100.0, 90.0, 80.0, 70.0];
        let level = if db {
            Column::real("spl", Dim::Decibel, v)
        } else {
            Column::real("msp", Dim::MeanSquarePressure, v)
        };
        Table::new("noise")
            .with(Column::real(
                "source_time",
                Dim::Time,
                vec![0.0, 0.0, 1.0, 1.0],
            ))
            .with(Column::real("band", Dim::Frequency, band))
            .with(Column::real("theta", Dim::Angle, theta))
            .with(level)
    }

    fn suppression(db: bool) -> Table {
        // S at 500 Hz: 0 dB at 0°, −6 dB at 180° (linear in θ); 1 kHz: −3 dB.
        let (band, theta) = (vec![500.0, 500.0, 1000.0], vec![0.0, 180.0, 90.0]);
        let s_db = [0.0, -6.0, -3.0];
        let col = if db {
            Column::real("suppression", Dim::Decibel, s_db.to_vec())
        } else {
            Column::real(
                "factor",
                Dim::None,
                s_db.iter().map(|d| 10f64.powf(d / 10.0)).collect(),
            )
        };
        Table::new("s")
            .with(Column::real("band", Dim::Frequency, band))
            .with(Column::real("theta", Dim::Angle, theta))
            .with(col)
    }

    #[test]
    fn db_noise_with_db_suppression() {
        let out = suppress(&noise(true), &suppression(true)).unwrap();
        let l = out.real("spl_db").unwrap();
        // 500 Hz at 30°: −6·30/180 = −1 dB; at 90°: −3 dB. 1 kHz: −3 dB held.
        assert_eq!(l, &[99.0, 87.0, 77.0, 67.0]);
        assert_eq!(out.real("source_time_s").unwrap(), &[0.0, 0.0, 1.0, 1.0]);
    }

    #[test]
    fn the_output_shares_every_column_but_the_level_with_the_input() {
        let input = noise(false);
        let out = suppress(&input, &suppression(false)).unwrap();
        assert_eq!(out.columns.len(), input.columns.len());
        for (a, b) in input.columns.iter().zip(&out.columns) {
            let (ColumnData::Real(x), ColumnData::Real(y)) = (&a.data, &b.data) else {
                panic!("{} is not real", a.name());
            };
            assert_eq!(x.shares(y), a.name() != "msp_pa2", "{}", a.name());
        }
    }

    #[test]
    fn linear_noise_with_linear_factor() {
        let out = suppress(&noise(false), &suppression(false)).unwrap();
        let p = out.real("msp_pa2").unwrap();
        // Linear factor interpolated linearly in θ at 500 Hz: between 1 and 10^-0.6.
        let s30 = 1.0 + (10f64.powf(-0.6) - 1.0) * 30.0 / 180.0;
        assert!((p[0] - 100.0 * s30).abs() < 1e-12);
        assert!((p[2] - 80.0 * 10f64.powf(-0.3)).abs() < 1e-12);
    }

    #[test]
    fn suppression_by_source_time() {
        // −2 dB until t = 0, 0 dB from t = 1 (both bands, all angles).
        let mut rows = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for t in [0.0, 1.0] {
            for b in [500.0, 1000.0] {
                for th in [0.0, 180.0] {
                    rows.0.push(t);
                    rows.1.push(b);
                    rows.2.push(th);
                    rows.3.push(if t == 0.0 { -2.0 } else { 0.0 });
                }
            }
        }
        let s = Table::new("s")
            .with(Column::real("source_time", Dim::Time, rows.0))
            .with(Column::real("band", Dim::Frequency, rows.1))
            .with(Column::real("theta", Dim::Angle, rows.2))
            .with(Column::real("suppression", Dim::Decibel, rows.3));
        let out = suppress(&noise(true), &s).unwrap();
        assert_eq!(out.real("spl_db").unwrap(), &[98.0, 88.0, 80.0, 70.0]);
        let mut no_time = noise(true);
        no_time.columns.remove(0);
        assert!(suppress(&no_time, &s).is_err());
    }

    #[test]
    fn repeated_blocks_get_the_suppression_of_their_own_time_and_angles() {
        // S: −2 dB at t = 0 and 0 dB from t = 1 (held after), at 500 Hz;
        // −4 dB at 1 kHz at every time. Blocks of (500, 1000 Hz) rows at
        // t = 0 … 3, the last at other angles (S does not depend on θ here,
        // the block must still be looked up, not reused).
        let s = Table::new("s")
            .with(Column::real(
                "source_time",
                Dim::Time,
                vec![0.0, 1.0, 0.0, 1.0],
            ))
            .with(Column::real(
                "band",
                Dim::Frequency,
                vec![500.0, 500.0, 1000.0, 1000.0],
            ))
            .with(Column::real("theta", Dim::Angle, vec![90.0; 4]))
            .with(Column::real(
                "suppression",
                Dim::Decibel,
                vec![-2.0, 0.0, -4.0, -4.0],
            ));
        let t = vec![0.0, 0.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 3.0];
        let band = vec![
            500.0, 1000.0, 500.0, 1000.0, 500.0, 1000.0, 500.0, 1000.0, 500.0,
        ];
        let theta = vec![30.0, 30.0, 30.0, 30.0, 30.0, 30.0, 60.0, 60.0, 60.0];
        let noise = Table::new("noise")
            .with(Column::real("source_time", Dim::Time, t))
            .with(Column::real("band", Dim::Frequency, band))
            .with(Column::real("theta", Dim::Angle, theta))
            .with(Column::real("spl", Dim::Decibel, vec![100.0; 9]));
        let out = suppress(&noise, &s).unwrap();
        assert_eq!(
            out.real("spl_db").unwrap(),
            &[98.0, 96.0, 100.0, 96.0, 100.0, 96.0, 100.0, 96.0, 100.0]
        );
    }

    #[test]
    fn missing_band_is_an_error() {
        let mut s = suppression(true);
        s = s.filter_rows(&[true, true, false]);
        let e = suppress(&noise(true), &s).unwrap_err();
        assert!(e.message.contains("no band 1000 Hz"), "{}", e.message);
    }
}
