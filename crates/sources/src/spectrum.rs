//! Source spectra by source time × band × polar angle (× azimuth), and the
//! source-noise table every source module writes (the form PRO reads).

use anopp_core::bands::Band;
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
        let with_phi = !self.phis_deg.is_empty();
        let n = self.msp_pa2.len();
        let (nt, nb, nth, nph) = self.msp_pa2.dim();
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
        // Row-major [time, band, θ, φ]: the level column in one pass over
        // the values, the axis columns as runs of repeated values.
        let standard = self.msp_pa2.as_slice();
        let owned;
        let msp_all: &[f64] = match standard {
            Some(v) => v,
            None => {
                owned = self.msp_pa2.iter().copied().collect::<Vec<f64>>();
                &owned
            }
        };
        // Not finite or negative (a NaN fails both comparisons); tested a
        // block at a time without an exit per value, so that it vectorises.
        let wrong = |m: f64| !(0.0..f64::INFINITY).contains(&m);
        for (j, block) in msp_all.chunks(256).enumerate() {
            if block.iter().fold(false, |w, &m| w | wrong(m)) {
                let k = j * 256 + block.iter().position(|&m| wrong(m)).unwrap_or(0);
                return Err(bad(k, msp_all[k]));
            }
        }
        // The floor as a reader of the dB form had it: what an interpolation
        // in dB sees of a silent grid point stays what it was.
        let floor = anopp_core::table::floor_msp(floor_db);
        let level: Vec<f64> = msp_all.iter().map(|&msp| msp.max(floor)).collect();
        let inner = nph * nth * nb;
        let mut t = Vec::with_capacity(n);
        for &ti in &self.times_s {
            t.extend(std::iter::repeat_n(ti, inner));
        }
        let mut b = Vec::with_capacity(n);
        for _ in 0..nt {
            for band in &self.bands {
                b.extend(std::iter::repeat_n(band.nominal_hz, nph * nth));
            }
        }
        let mut th = Vec::with_capacity(n);
        for _ in 0..nt * nb {
            for &x in &self.thetas_deg {
                th.extend(std::iter::repeat_n(x, nph));
            }
        }
        let mut ph = Vec::new();
        if with_phi {
            ph.reserve(n);
            for _ in 0..nt * nb * nth {
                ph.extend_from_slice(&self.phis_deg);
            }
        }
        let mut table = Table::new(origin)
            .with(Column::real("source_time", Dim::Time, t))
            .with(Column::real("band", Dim::Frequency, b))
            .with(Column::real("theta", Dim::Angle, th));
        if with_phi {
            table.push(Column::real("phi", Dim::Angle, ph));
        }
        table.push(Column::real("msp", Dim::MeanSquarePressure, level));
        table.push(Column::real(
            "source_radius",
            Dim::Length,
            vec![self.radius_m; n],
        ));
        table.shown_in_db = Some(floor_db);
        Ok(table)
    }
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
