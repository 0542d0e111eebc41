//! Source spectra by source time × band × polar angle (× azimuth), and the
//! source-noise table every source module writes (the form PRO reads).

use std::sync::Mutex;

use anopp_core::bands::Band;
use anopp_core::table::{Reals, WeakReals};
use anopp_core::{Column, Dim, Error, Result, Table};
use ndarray::Array4;

/// Reference pressure of SPL, 20 µPa.
pub const P_REF_PA: f64 = 2.0e-5;

/// Mean-square pressures ⟨p²⟩ (Pa²) of one source component at radius
/// `radius_m`, indexed `[time, band, theta, phi]`. Without azimuth
/// dependence `phis_deg` is empty and the last axis has length 1.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceSpectra {
    pub times_s: Vec<f64>,
    pub bands: Vec<Band>,
    pub thetas_deg: Vec<f64>,
    pub phis_deg: Vec<f64>,
    pub radius_m: f64,
    pub msp_pa2: Array4<f64>,
}

impl SourceSpectra {
    /// Zero spectra on the given axes.
    pub fn zeros(
        times_s: Vec<f64>,
        bands: Vec<Band>,
        thetas_deg: Vec<f64>,
        phis_deg: Vec<f64>,
        radius_m: f64,
    ) -> SourceSpectra {
        let shape = (
            times_s.len(),
            bands.len(),
            thetas_deg.len(),
            phis_deg.len().max(1),
        );
        SourceSpectra {
            times_s,
            bands,
            thetas_deg,
            phis_deg,
            radius_m,
            msp_pa2: Array4::zeros(shape),
        }
    }

    /// Add another component on the same axes (energy sum).
    pub fn add(&mut self, other: &SourceSpectra) -> Result<()> {
        if self.times_s != other.times_s
            || self.bands != other.bands
            || self.thetas_deg != other.thetas_deg
            || self.phis_deg != other.phis_deg
            || self.radius_m != other.radius_m
        {
            return Err(Error::run(
                "internal error: source spectra on different axes cannot be summed",
            ));
        }
        self.msp_pa2 += &other.msp_pa2;
        Ok(())
    }

    /// The source-noise table: rows ordered by time, band, θ (, φ); the
    /// mean-square pressure in `msp_pa2`, shown as SPL in dB re 20 µPa
    /// wherever the table leaves the run (`Table::shown_in_db`), a zero
    /// ⟨p²⟩ (or one below it) as `floor_db`'s; `source_radius_m` constant.
    /// Non-finite values are an error, never written.
    pub fn to_table(&self, origin: &str, floor_db: f64) -> Result<Table> {
        let msp = self.msp_pa2.iter().copied().collect();
        self.table_of(self.msp_pa2.dim(), msp, origin, floor_db)
    }

    /// [`SourceSpectra::to_table`], the level column made in the spectra's
    /// own buffer (no second buffer of the grid's size).
    pub fn into_table(mut self, origin: &str, floor_db: f64) -> Result<Table> {
        let dim = self.msp_pa2.dim();
        let msp = std::mem::take(&mut self.msp_pa2);
        let values = if msp.is_standard_layout() {
            // Row-major and contiguous: the values in order, from `offset`.
            let n = msp.len();
            let (mut v, offset) = msp.into_raw_vec_and_offset();
            let offset = offset.unwrap_or(0);
            v.truncate(offset + n);
            v.drain(..offset);
            v
        } else {
            msp.iter().copied().collect()
        };
        self.table_of(dim, values, origin, floor_db)
    }

    /// The table of the spectra's axes with the values `msp` of the
    /// spectra of shape `dim` in row-major order.
    fn table_of(
        &self,
        dim: (usize, usize, usize, usize),
        mut msp: Vec<f64>,
        origin: &str,
        floor_db: f64,
    ) -> Result<Table> {
        let with_phi = !self.phis_deg.is_empty();
        let n = msp.len();
        let (nt, nb, nth, nph) = dim;
        let bad = |flat: usize, msp: f64| {
            let (it, ib, ith) = (
                flat / (nph * nth * nb),
                flat / (nph * nth) % nb,
                flat / nph % nth,
            );
            Error::run(format!(
                "{origin}: mean-square pressure {msp} at t = {} s, {} Hz, θ = {}°",
                self.times_s[it], self.bands[ib].nominal_hz, self.thetas_deg[ith]
            ))
        };
        // Not finite or negative (a NaN fails both comparisons); found
        // branch-free in 8 lanes first (x · 0 is ±0 for every finite x and
        // NaN otherwise; the least value), the position only when wrong.
        let (mut zero, mut least) = ([0.0f64; 8], [0.0f64; 8]);
        let chunks = msp.chunks_exact(8);
        let rest = chunks.remainder();
        for c in chunks {
            for ((z, l), m) in zero.iter_mut().zip(&mut least).zip(c) {
                *z += m * 0.0;
                *l = l.min(*m);
            }
        }
        for ((z, l), m) in zero.iter_mut().zip(&mut least).zip(rest) {
            *z += m * 0.0;
            *l = l.min(*m);
        }
        if zero.iter().zip(&least).any(|(z, l)| *z != 0.0 || *l < 0.0) {
            let wrong = |m: f64| !(0.0..f64::INFINITY).contains(&m);
            if let Some(k) = msp.iter().position(|&m| wrong(m)) {
                return Err(bad(k, msp[k]));
            }
        }
        // The floor as a reader of the dB form had it: what an interpolation
        // in dB sees of a silent grid point stays what it was.
        let floor = anopp_core::table::floor_msp(floor_db);
        for m in &mut msp {
            *m = m.max(floor);
        }
        let level = msp;
        // The axis columns, shared with every live table on the same grid.
        let hz: Vec<f64> = self.bands.iter().map(|b| b.nominal_hz).collect();
        let t = grid_column(GridColumn::Time, &[nph * nth * nb], &self.times_s, || {
            let mut t = Vec::with_capacity(n);
            for &ti in &self.times_s {
                t.extend(std::iter::repeat_n(ti, nph * nth * nb));
            }
            t
        });
        let b = grid_column(GridColumn::Band, &[nt, nph * nth], &hz, || {
            let mut b = Vec::with_capacity(n);
            for _ in 0..nt {
                for &f in &hz {
                    b.extend(std::iter::repeat_n(f, nph * nth));
                }
            }
            b
        });
        let th = grid_column(GridColumn::Theta, &[nt * nb, nph], &self.thetas_deg, || {
            let mut th = Vec::with_capacity(n);
            for _ in 0..nt * nb {
                for &x in &self.thetas_deg {
                    th.extend(std::iter::repeat_n(x, nph));
                }
            }
            th
        });
        let mut table = Table::new(origin)
            .with(Column::shared("source_time", Dim::Time, t))
            .with(Column::shared("band", Dim::Frequency, b))
            .with(Column::shared("theta", Dim::Angle, th));
        if with_phi {
            let ph = grid_column(GridColumn::Phi, &[nt * nb * nth], &self.phis_deg, || {
                let mut ph = Vec::with_capacity(n);
                for _ in 0..nt * nb * nth {
                    ph.extend_from_slice(&self.phis_deg);
                }
                ph
            });
            table.push(Column::shared("phi", Dim::Angle, ph));
        }
        table.push(Column::real("msp", Dim::MeanSquarePressure, level));
        let r = grid_column(GridColumn::Radius, &[n], &[self.radius_m], || {
            vec![self.radius_m; n]
        });
        table.push(Column::shared("source_radius", Dim::Length, r));
        table.shown_in_db = Some(floor_db);
        Ok(table)
    }
}

/// The axis columns of a source table.
#[derive(Clone, Copy)]
enum GridColumn {
    Time,
    Band,
    Theta,
    Phi,
    Radius,
}

/// The axis columns made so far, by the exact bits of what each is made
/// of: its kind, its repeat counts and its axis values. Source tables on
/// the same grid (FAN's inlet and discharge, the jet, core and airframe
/// tables of one aircraft) share them instead of holding a copy each; held
/// weakly, a column lives only as long as some table holds it.
static GRID_COLUMNS: Mutex<Vec<(Vec<u64>, WeakReals)>> = Mutex::new(Vec::new());

/// The axis column of `kind` on these counts and values, made by `make`
/// unless a live table already holds it.
fn grid_column(
    kind: GridColumn,
    counts: &[usize],
    values: &[f64],
    make: impl FnOnce() -> Vec<f64>,
) -> Reals {
    let key: Vec<u64> = [kind as u64]
        .into_iter()
        .chain(counts.iter().map(|&c| c as u64))
        .chain(values.iter().map(|x| x.to_bits()))
        .collect();
    // Made under the lock (a fraction of a millisecond), so that modules
    // running at the same time make each column once.
    let mut memo = GRID_COLUMNS.lock().unwrap_or_else(|e| e.into_inner());
    memo.retain(|(_, w)| w.upgrade().is_some());
    if let Some(r) = memo
        .iter()
        .find(|(k, _)| *k == key)
        .and_then(|(_, w)| w.upgrade())
    {
        return r;
    }
    let r = Reals::from(make());
    memo.push((key, r.downgrade()));
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::bands::noy_bands;

    #[test]
    fn a_non_finite_or_negative_value_is_refused_naming_its_cell() {
        let times: Vec<f64> = (0..12).map(f64::from).collect();
        let mut s = SourceSpectra::zeros(times, noy_bands(), vec![10.0, 20.0], vec![], 0.3);
        s.msp_pa2.fill(1e-6);
        assert!(s.to_table("t", -100.0).is_ok());
        for bad in [f64::NAN, f64::INFINITY, -1e-9] {
            // Value 7 × 48 + 5 × 2 + 1 = 347, in the second block: 160 Hz, θ = 20°.
            let mut c = s.clone();
            c.msp_pa2[[7, 5, 1, 0]] = bad;
            let e = c.to_table("t", -100.0).unwrap_err().message;
            assert!(e.contains("at t = 7 s, 160 Hz, θ = 20°"), "{e}");
        }
        s.msp_pa2[[0, 0, 0, 0]] = -0.0;
        assert!(s.to_table("t", -100.0).is_ok());
        // Past the last full lane of 8 (5 values, all in the remainder).
        let bands = noy_bands()[..5].to_vec();
        let mut r = SourceSpectra::zeros(vec![3.0], bands, vec![40.0], vec![], 0.3);
        r.msp_pa2.fill(1e-6);
        assert!(r.clone().into_table("r", -100.0).is_ok());
        for bad in [f64::NAN, f64::NEG_INFINITY, -5e-324] {
            let mut c = r.clone();
            c.msp_pa2[[0, 4, 0, 0]] = bad;
            let e = c.into_table("r", -100.0).unwrap_err().message;
            assert!(
                e.contains(&format!("{bad} at t = 3 s, 125 Hz, θ = 40°")),
                "{e}"
            );
        }
    }

    #[test]
    fn into_table_is_to_table_in_any_layout() {
        let mut s = SourceSpectra::zeros(
            vec![0.0, 1.0, 2.0],
            noy_bands(),
            vec![10.0, 20.0],
            vec![],
            0.3,
        );
        for (k, m) in s.msp_pa2.iter_mut().enumerate() {
            *m = if k % 7 == 0 { 0.0 } else { k as f64 * 1e-9 };
        }
        let want = s.to_table("t", -100.0).unwrap();
        assert_eq!(s.clone().into_table("t", -100.0).unwrap(), want);
        // Column-major values, and values at an offset in their buffer.
        let mut f = s.clone();
        f.msp_pa2 = Array4::zeros(ndarray::ShapeBuilder::f(s.msp_pa2.raw_dim()));
        f.msp_pa2.assign(&s.msp_pa2);
        assert!(!f.msp_pa2.is_standard_layout());
        assert_eq!(f.into_table("t", -100.0).unwrap(), want);
        let mut o = s.clone();
        let mut wide = Array4::zeros((4, 24, 2, 1));
        wide.slice_mut(ndarray::s![1.., .., .., ..])
            .assign(&s.msp_pa2);
        o.msp_pa2 = wide.slice_move(ndarray::s![1.., .., .., ..]);
        assert!(o.msp_pa2.is_standard_layout());
        assert_eq!(o.into_table("t", -100.0).unwrap(), want);
    }

    /// The values of column `name` of `t`.
    fn reals<'a>(t: &'a Table, name: &str) -> &'a Reals {
        match &t.column(name).unwrap().data {
            anopp_core::ColumnData::Real(v) => v,
            anopp_core::ColumnData::Text(_) => panic!("{name} is text"),
        }
    }

    #[test]
    fn tables_on_the_same_grid_share_their_axis_columns_and_only_those() {
        // Axes no other test uses, so that no table of another test shares.
        let times = vec![0.125, 0.25, 0.375];
        let mut s = SourceSpectra::zeros(times, noy_bands(), vec![11.0, 22.0], vec![], 0.7);
        s.msp_pa2.fill(1e-6);
        let a = s.to_table("a", -100.0).unwrap();
        s.msp_pa2.fill(2e-6);
        let b = s.to_table("b", -100.0).unwrap();
        for name in ["source_time_s", "band_hz", "theta_deg", "source_radius_m"] {
            assert!(reals(&a, name).shares(reals(&b, name)), "{name}");
        }
        assert!(!reals(&a, "msp_pa2").shares(reals(&b, "msp_pa2")));
        assert_eq!(b.real("msp_pa2").unwrap()[0], 2e-6);
        // Another radius: its own radius column, the same others.
        let mut r = s.clone();
        r.radius_m = 0.8;
        let c = r.to_table("c", -100.0).unwrap();
        assert!(!reals(&a, "source_radius_m").shares(reals(&c, "source_radius_m")));
        assert_eq!(c.real("source_radius_m").unwrap()[5], 0.8);
        assert!(reals(&a, "theta_deg").shares(reals(&c, "theta_deg")));
        // θ = −0 is not θ = 0: a grid is the same only bit for bit.
        let z = |theta: f64| {
            let mut z = SourceSpectra::zeros(vec![0.5], noy_bands(), vec![theta], vec![], 0.7);
            z.msp_pa2.fill(1e-6);
            z.to_table("z", -100.0).unwrap()
        };
        let (plus, minus) = (z(0.0), z(-0.0));
        assert!(!reals(&plus, "theta_deg").shares(reals(&minus, "theta_deg")));
        assert_eq!(
            minus.real("theta_deg").unwrap()[0].to_bits(),
            (-0.0f64).to_bits()
        );
        // Once no table holds a column, it is made anew.
        let time_of_a = reals(&a, "source_time_s").downgrade();
        drop((a, b, c));
        assert!(time_of_a.upgrade().is_none());
        let d = s.to_table("d", -100.0).unwrap();
        assert_eq!(d.real("source_time_s").unwrap()[..3], [0.125; 3]);
    }

    #[test]
    fn table_rows_follow_time_band_theta_and_levels_are_re_20_upa() {
        let mut s = SourceSpectra::zeros(
            vec![0.0, 1.0],
            noy_bands(),
            vec![10.0, 20.0],
            vec![],
            0.3048,
        );
        s.msp_pa2.fill(P_REF_PA * P_REF_PA * 100.0);
        s.msp_pa2[[1, 0, 1, 0]] = 0.0;
        let t = s.to_table("test", -100.0).unwrap();
        let msp = t.real("msp_pa2").unwrap();
        assert_eq!(msp[0], P_REF_PA * P_REF_PA * 100.0);
        let t = t.levels_in_db();
        let spl = t.real("spl_db").unwrap();
        assert_eq!(spl.len(), 2 * 24 * 2);
        assert!((spl[0] - 20.0).abs() < 1e-12);
        assert_eq!(spl[24 * 2 + 1], -100.0);
        assert_eq!(t.real("theta_deg").unwrap()[..2], [10.0, 20.0]);
        assert_eq!(t.real("band_hz").unwrap()[2], 63.0);
        let mut other = s.clone();
        other.msp_pa2.fill(P_REF_PA * P_REF_PA * 100.0);
        s.add(&other).unwrap();
        assert!((s.msp_pa2[[0, 0, 0, 0]] / (P_REF_PA * P_REF_PA) - 200.0).abs() < 1e-9);
    }
}
