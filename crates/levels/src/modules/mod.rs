//! LEV and EFF as deck modules (manual 6.1, 6.2): tables in, tables out.
//!
//! LEV reads one or more `received_spectra` tables (`observer, time_s,
//! band_hz, [frequency_hz,] spl_db`: from PRO, or LOADed measured data;
//! PRO's and SUM's tables hold `msp_pa2` in place of `spl_db` inside a
//! run, read at least at their dB floor),
//! sums them on energy band by band at equal (observer, time) — a band
//! missing from one table contributes no energy — and writes `levels`:
//! `observer, time_s, oaspl_db, la_dba, ld_dbd, pnl_pndb, pnlt_tpndb,
//! tone_correction_db, tone_band_hz` (tone_band_hz = 0 when no band is
//! corrected). Observers keep the order of their first appearance; times
//! are ascending.
//!
//! EFF reads `levels` (`observer, time_s, pnlt_tpndb`, with `la_dba` for SEL
//! and L_Amax and `tone_correction_db` for bandsharing) and writes `epnl`:
//! `observer, epnl_epndb, pnltm_tpndb, t_pnltm_s, t_10db_start_s,
//! t_10db_end_s, duration_correction_db, sel_dba, lamax_dba,
//! pnlt_initial_tpndb, pnlt_final_tpndb, complete` (`complete` is false when
//! a 10-dB-down point lies outside the record; a warning says so).
//!
//! Components: when the spectra carry a `component` column (PRO with
//! `component`, or SUM), LEV keeps the components apart (it sums tables at
//! equal observer, component and time) and writes `component` after
//! `observer`, rows ordered by observer, component (first appearance) and
//! time; EFF then gives one EPNL row per observer and component, with the
//! same column. Without such a column both tables are as above.
//!
//! Tones: LEV's tone correction (Annex 16 App. 2 §4.3, or the manual's
//! 6.1 eqs 8–14) is defined on the 1/3-octave band SPLs, so it needs no
//! narrow-band input of its own: a tone is seen where it lies when its
//! energy is in the band that contains its frequency at the observer. PRO
//! does that when it is given the source module's narrow-band tone table
//! (`tones`, e.g. FAN's `fan_tones`; `propagation::tones`): each tone is
//! propagated at its own frequency and added to its band, instead of being
//! shared among the subbands of a band. The correction then falls in that
//! band and takes its size from that band's level (and C(i)'s frequency
//! range, 500–5000 Hz or outside, from that band's nominal frequency).

pub mod eff;
pub mod lev;
pub mod sum;

use anopp_core::constants::P_REF;
use anopp_core::schema;

/// p_ref², Pa².
pub(crate) const P_REF2: f64 = P_REF * P_REF;
use anopp_core::table::Table;

/// The band levels of a received-spectra table as mean-square pressure,
/// Pa², row by row: its `msp_pa2` column as the table shows it (at least
/// the floor of [`Table::shown_in_db`]: PRO's and SUM's −100 dB), or
/// p_ref² 10^(L/10) of its `spl_db` column (spectra LOADed in dB).
pub(crate) enum BandMsp<'a> {
    Msp { msp: &'a [f64], floor: f64 },
    Db(&'a [f64]),
}

impl<'a> BandMsp<'a> {
    pub(crate) fn of(t: &'a Table) -> anopp_core::Result<BandMsp<'a>> {
        if t.has(schema::MSP_PA2) && !t.has(schema::SPL_DB) {
            let msp = t.real(schema::MSP_PA2)?;
            if let Some(r) = msp.iter().position(|x| !(*x >= 0.0 && x.is_finite())) {
                return Err(anopp_core::Error::input(format!(
                    "{}: {}: `msp_pa2` = {}: expected a finite number ≥ 0",
                    t.origin,
                    t.row_label(r),
                    msp[r]
                )));
            }
            let floor = t.shown_in_db.map_or(0.0, anopp_core::table::floor_msp);
            Ok(BandMsp::Msp { msp, floor })
        } else {
            Ok(BandMsp::Db(t.real(schema::SPL_DB)?))
        }
    }

    /// Row `r`'s ⟨p²⟩, Pa².
    pub(crate) fn at(&self, r: usize) -> f64 {
        match self {
            BandMsp::Msp { msp, floor } => msp[r].max(*floor),
            BandMsp::Db(spl) => P_REF2 * 10f64.powf(spl[r] / 10.0),
        }
    }
}

/// Band numbers of the `band_hz` values seen lately, by their bits: a
/// spectra table repeats the same few bands in every spectrum. Direct
/// mapped (a value that misses is worked out again, never wrong).
pub(crate) struct BandNumbers([(u64, i32); 64]);

impl BandNumbers {
    pub(crate) fn new() -> BandNumbers {
        // A NaN's bits: never a hit (a value that is not finite is looked up).
        BandNumbers([(u64::MAX, 0); 64])
    }
}

/// The band number of row `r` of a spectra table.
pub(crate) fn row_band_number(
    t: &anopp_core::table::Table,
    band: &[f64],
    r: usize,
    seen: &mut BandNumbers,
) -> anopp_core::Result<i32> {
    let bits = band[r].to_bits();
    let slot = &mut seen.0[(bits.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 58) as usize];
    if slot.0 != bits || !band[r].is_finite() {
        let n = crate::bands::band_number(band[r]).ok_or_else(|| {
            anopp_core::Error::input(format!(
                "{}: {}: {} Hz is not a 1/3-octave band",
                t.origin,
                t.row_label(r),
                band[r]
            ))
        })?;
        *slot = (bits, n);
    }
    Ok(slot.1)
}

pub use eff::{eff_options, epnl_table, Eff, EFF_PARAMS};
pub use lev::{levels_table, tone_method, Lev, LEV_PARAMS};
pub use sum::Sum;

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::table::{Column, Table};
    use anopp_core::units::Dim;

    #[test]
    fn band_numbers_are_those_of_the_bands_and_a_bad_band_names_its_row() {
        let band = vec![500.0, 1000.0, 500.0, 10000.0, 1000.0, 1100.0];
        let t = Table::new("spectra").with(Column::real("band", Dim::Frequency, band.clone()));
        let mut seen = BandNumbers::new();
        for (r, b) in band.iter().enumerate().take(5) {
            let n = row_band_number(&t, &band, r, &mut seen).unwrap();
            assert_eq!(Some(n), crate::bands::band_number(*b), "{b} Hz");
        }
        let e = row_band_number(&t, &band, 5, &mut seen).unwrap_err();
        assert!(
            e.message
                .contains("row 6: 1100 Hz is not a 1/3-octave band"),
            "{}",
            e.message
        );
        // A value that is not finite is looked up (and refused), never a hit.
        let nan = [f64::from_bits(u64::MAX)];
        assert!(row_band_number(&t, &nan, 0, &mut seen).is_err());
    }
}
