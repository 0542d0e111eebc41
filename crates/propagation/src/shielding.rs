//! Shielding of a source by the airframe, per observer: an attenuation in
//! dB by source (emission) time and 1/3-octave band, applied by PRO to the
//! source spectrum interpolated at each emission time, before spreading,
//! subbands, absorption and ground effect (as ANOPP's STCA inputs give the
//! fan-inlet shielding: `fan_inlet_shielding_<observer>.csv`, "attenuation
//! in dB by emission time (trajectory row) and band"; pyNA divides the
//! source mean-square pressure of each row by 10^(dB/10) the same way).
//!
//! Table form (input role `shielding` of PRO, one table or several):
//! `observer, source_time_s, band_hz, attenuation_db` (positive = less
//! sound), a full grid of times × bands per observer. A table without an
//! `observer` column needs one given by LOAD's `constants`. Between source
//! times the attenuation is interpolated linearly in dB, held at the first
//! and last times outside; every band of the source table must be in it.

use anopp_core::bands::Band;
use anopp_core::grid::bracket;
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::{Error, Grid, Result};

/// One observer's attenuation, dB, by source time and band number.
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverShielding {
    pub times_s: Vec<f64>,
    /// Band numbers of the columns (n of 10^(n/10) Hz).
    pub bands: Vec<i32>,
    /// `[time][band]`, dB.
    pub attenuation_db: Vec<Vec<f64>>,
}

/// Shielding of every observer named in the tables.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Shielding {
    pub observers: Vec<(String, ObserverShielding)>,
}

impl Shielding {
    pub fn from_tables(tables: &[&Table]) -> Result<Shielding> {
        let mut out = Shielding::default();
        for t in tables {
            let obs = t.labels(schema::OBSERVER).map_err(|_| {
                Error::input(format!(
                    "{}: a shielding table needs an `observer` column (LOAD's constants = {{ observer = \"…\" }})",
                    t.origin
                ))
            })?;
            t.finite_real(schema::ATTENUATION_DB, false)?;
            // The distinct names (a table usually holds one observer).
            let mut names: Vec<&str> = Vec::new();
            for o in obs.iter() {
                if names.last() != Some(&o) && !names.contains(&o) {
                    names.push(o);
                }
            }
            names.sort();
            for name in names {
                let name = name.to_string();
                if out.observers.iter().any(|(n, _)| *n == name) {
                    return Err(Error::input(format!(
                        "{}: observer `{name}` has shielding in more than one table",
                        t.origin
                    )));
                }
                let keep: Vec<bool> = obs.iter().map(|o| *o == name).collect();
                let sub;
                let rows = if keep.iter().all(|k| *k) {
                    *t
                } else {
                    sub = t.filter_rows(&keep);
                    &sub
                };
                let grid = Grid::from_long(
                    rows,
                    &[schema::SOURCE_TIME_S, schema::BAND_HZ],
                    schema::ATTENUATION_DB,
                )?;
                let bands = grid.axes[1]
                    .iter()
                    .map(|hz| {
                        Band::from_hz(*hz).map(|b| b.n).ok_or_else(|| {
                            Error::input(format!(
                                "{}: `band_hz` = {hz} is not a 1/3-octave band",
                                t.origin
                            ))
                        })
                    })
                    .collect::<Result<Vec<i32>>>()?;
                let nb = bands.len();
                let attenuation_db = grid.values.chunks(nb).map(<[f64]>::to_vec).collect();
                out.observers.push((
                    name,
                    ObserverShielding {
                        times_s: grid.axes[0].clone(),
                        bands,
                        attenuation_db,
                    },
                ));
            }
        }
        Ok(out)
    }

    pub fn for_observer(&self, name: &str) -> Option<&ObserverShielding> {
        self.observers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| s)
    }
}

impl ObserverShielding {
    /// Column of each source band; an error names a missing band.
    pub fn band_columns(&self, bands: &[Band]) -> Result<Vec<usize>> {
        bands
            .iter()
            .map(|b| {
                self.bands.iter().position(|n| *n == b.n).ok_or_else(|| {
                    Error::input(format!(
                        "PRO: the shielding table has no band {} Hz of the source table",
                        b.nominal_hz
                    ))
                })
            })
            .collect()
    }

    /// Multiply the band mean-square pressures `msp` (bands at `columns`)
    /// by 10^(−A(t)/10).
    pub fn apply(&self, time_s: f64, columns: &[usize], msp: &mut [f64]) {
        let (i, w) = bracket(&self.times_s, time_s);
        let row0 = &self.attenuation_db[i];
        let row1 = &self.attenuation_db[(i + 1).min(self.times_s.len() - 1)];
        for (x, &c) in msp.iter_mut().zip(columns) {
            let a = if w == 0.0 {
                row0[c]
            } else {
                row0[c] + w * (row1[c] - row0[c])
            };
            *x *= 10f64.powf(-0.1 * a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::{Column, Dim};

    fn table(observer: Option<&str>) -> Table {
        let mut t = Table::new("test");
        let times = vec![0.0, 0.0, 1.0, 1.0];
        let bands = vec![50.0, 63.0, 50.0, 63.0];
        let att = vec![0.0, 10.0, 20.0, 30.0];
        if let Some(o) = observer {
            t.push(Column::text("observer", vec![o.to_string(); 4]));
        }
        t.push(Column::real("source_time", Dim::Time, times));
        t.push(Column::real("band", Dim::Frequency, bands));
        t.push(Column::real("attenuation", Dim::Decibel, att));
        t
    }

    #[test]
    fn attenuation_is_linear_in_db_between_times_and_held_outside() {
        let t = table(Some("lateral"));
        let s = Shielding::from_tables(&[&t]).unwrap();
        let o = s.for_observer("lateral").unwrap();
        assert!(s.for_observer("flyover").is_none());
        let bands = [Band::from_hz(50.0).unwrap(), Band::from_hz(63.0).unwrap()];
        let cols = o.band_columns(&bands).unwrap();
        let mut msp = [1.0, 1.0];
        o.apply(0.5, &cols, &mut msp);
        assert!((10.0 * msp[0].log10() + 10.0).abs() < 1e-12);
        assert!((10.0 * msp[1].log10() + 20.0).abs() < 1e-12);
        let mut late = [1.0, 1.0];
        o.apply(5.0, &cols, &mut late);
        assert!((10.0 * late[1].log10() + 30.0).abs() < 1e-12);
        let missing = [Band::from_hz(80.0).unwrap()];
        assert!(o
            .band_columns(&missing)
            .unwrap_err()
            .to_string()
            .contains("80"));
    }

    #[test]
    fn a_table_without_observer_is_an_error_that_says_how_to_name_one() {
        let e = Shielding::from_tables(&[&table(None)]).unwrap_err();
        assert!(e.to_string().contains("observer"), "{e}");
        let t = table(Some("lateral"));
        let e = Shielding::from_tables(&[&t, &t]).unwrap_err();
        assert!(e.to_string().contains("more than one"), "{e}");
    }
}
