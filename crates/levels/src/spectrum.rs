//! All the levels of one received spectrum at once (manual 6.1).

use crate::bands::noy_index;
use crate::error::LevelsError;
use crate::pnl::pnl;
use crate::tone::{tone_correction, ToneCorrection, ToneMethod};
use crate::weighting::{check_levels, check_spectrum, weighting_db, Weighting};

/// Levels of one spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumLevels {
    /// Overall SPL over all bands given (eq 1), dB.
    pub oaspl_db: f64,
    /// A-weighted level (eq 2) over the given bands inside Table I's
    /// 50 Hz-12.5 kHz, dB(A).
    pub la_dba: f64,
    /// D-weighted level (eq 3) over the given bands inside Table II's
    /// 50 Hz-12.5 kHz, dB(D).
    pub ld_dbd: f64,
    /// Perceived noise level (eqs 5-7) over the 24 bands 50 Hz-10 kHz, PNdB.
    pub pnl_pndb: f64,
    /// PNL + tone correction, TPNdB.
    pub pnlt_tpndb: f64,
    /// The tone correction C, dB.
    pub tone_correction_db: f64,
    /// Band of the tone correction, if any.
    pub tone_band_hz: Option<f64>,
    /// Bands given but left out of L_A and L_D (outside 50 Hz-12.5 kHz).
    pub unweighted_bands_hz: Vec<f64>,
    /// Of the 24 noy bands, those absent from the input (taken as no energy).
    pub missing_noy_bands_hz: Vec<f64>,
    /// The full tone-correction result (intermediates for explain output).
    pub tone: ToneCorrection,
}

/// OASPL, L_A, L_D, PNL and PNLT of a spectrum.
///
/// `bands_hz` are 1/3-octave bands (nominal labels or exact centres, any
/// order, any subset or superset of 50 Hz-10 kHz); `spl_db` their levels in
/// dB re 20 µPa, −∞ for no energy.
///
/// * OASPL sums every band given.
/// * L_A and L_D sum the bands inside the 50 Hz-12.5 kHz range of Tables I/II;
///   others are listed in `unweighted_bands_hz`.
/// * PNL and the tone correction use the 24 bands 50 Hz-10 kHz. A band of the
///   24 that is not given is taken as **no energy** (0 noy) and listed in
///   `missing_noy_bands_hz`. For the tone procedure, bands missing below the
///   lowest or above the highest band given repeat that end band's level
///   (so a spectrum starting at 80 Hz, as in Table IV, has no spurious edge
///   tone); bands missing inside follow [`crate::tone`];
///   bands outside the 24 do not enter PNL.
///
/// Errors: empty or mismatched slices, NaN/+∞ levels, a frequency that is
/// not a 1/3-octave band, a band given twice.
pub fn spectrum_levels(
    bands_hz: &[f64],
    spl_db: &[f64],
    method: ToneMethod,
) -> Result<SpectrumLevels, LevelsError> {
    check_spectrum(bands_hz, spl_db)?;
    PreparedBands::new(bands_hz)?.levels(spl_db, method)
}

/// A band set checked and classified once (band numbers, weightings, noy
/// positions), for the many spectra of one history: [`spectrum_levels`]
/// without re-deriving each band's number for every spectrum.
#[derive(Debug, Clone)]
pub struct PreparedBands {
    bands_hz: Vec<f64>,
    /// (A, D) weightings in dB where Tables I/II have the band.
    weights: Vec<Option<(f64, f64)>>,
    /// The same as factors on the band's energy, 10^(W/10).
    factors: Vec<Option<(f64, f64)>>,
    noy: Vec<Option<usize>>,
    unweighted: Vec<f64>,
    missing: Vec<f64>,
    /// First and last of the 24 noy bands given.
    present: Option<(usize, usize)>,
}

impl PreparedBands {
    /// Errors: no bands, a frequency that is not a 1/3-octave band, a band
    /// given twice.
    pub fn new(bands_hz: &[f64]) -> Result<PreparedBands, LevelsError> {
        check_spectrum(bands_hz, &vec![0.0; bands_hz.len()])?;
        let weights: Vec<Option<(f64, f64)>> = bands_hz
            .iter()
            .map(
                |&f| match (weighting_db(Weighting::A, f), weighting_db(Weighting::D, f)) {
                    (Some(a), Some(d)) => Some((a, d)),
                    _ => None,
                },
            )
            .collect();
        let factors = weights
            .iter()
            .map(|w| w.map(|(a, d)| (10f64.powf(a / 10.0), 10f64.powf(d / 10.0))))
            .collect();
        let unweighted = bands_hz
            .iter()
            .zip(&weights)
            .filter(|(_, w)| w.is_none())
            .map(|(f, _)| *f)
            .collect();
        let noy: Vec<Option<usize>> = bands_hz.iter().map(|&f| noy_index(f)).collect();
        let mut present = [false; 24];
        for k in noy.iter().flatten() {
            present[*k] = true;
        }
        let missing = (0..24)
            .filter(|&k| !present[k])
            .map(|k| crate::NOY_BANDS_HZ[k])
            .collect();
        Ok(PreparedBands {
            bands_hz: bands_hz.to_vec(),
            weights,
            factors,
            noy,
            unweighted,
            missing,
            present: present
                .iter()
                .position(|p| *p)
                .zip(present.iter().rposition(|p| *p)),
        })
    }

    pub fn bands_hz(&self) -> &[f64] {
        &self.bands_hz
    }

    /// Every level of one spectrum on these bands (as [`spectrum_levels`]).
    pub fn levels(
        &self,
        spl_db: &[f64],
        method: ToneMethod,
    ) -> Result<SpectrumLevels, LevelsError> {
        check_levels(self.bands_hz.len(), spl_db)?;
        let energy: Vec<f64> = spl_db.iter().map(|&l| 10f64.powf(l / 10.0)).collect();
        Ok(self.levels_of(&energy, spl_db, method))
    }

    /// Every level of one spectrum given as band energies, ⟨p²⟩ re p_ref²
    /// (≥ 0; 0 is no energy): what PRO and SUM pass on. The energy sums
    /// (OASPL, L_A, L_D) use the energies as they are, without a dB round
    /// trip; PNL and the tone correction use their levels, 10 lg.
    pub fn levels_of_energies(
        &self,
        energy: &[f64],
        method: ToneMethod,
    ) -> Result<SpectrumLevels, LevelsError> {
        let spl: Vec<f64> = energy
            .iter()
            .map(|&e| {
                if e > 0.0 {
                    10.0 * e.log10()
                } else if e == 0.0 {
                    f64::NEG_INFINITY
                } else {
                    f64::NAN
                }
            })
            .collect();
        check_levels(self.bands_hz.len(), &spl)?;
        Ok(self.levels_of(energy, &spl, method))
    }

    /// `spl_db` is 10 lg `energy`, both checked.
    fn levels_of(&self, energy: &[f64], spl_db: &[f64], method: ToneMethod) -> SpectrumLevels {
        let (la_dba, pnl_pndb, tone, ld_dbd) = self.core(energy, spl_db, method, true);
        SpectrumLevels {
            oaspl_db: 10.0 * energy.iter().sum::<f64>().log10(),
            la_dba,
            ld_dbd,
            pnl_pndb,
            pnlt_tpndb: pnl_pndb + tone.correction_db,
            tone_correction_db: tone.correction_db,
            tone_band_hz: tone.band_hz,
            unweighted_bands_hz: self.unweighted.clone(),
            missing_noy_bands_hz: self.missing.clone(),
            tone,
        }
    }

    /// PNLT (TPNdB) and L_A (dB(A)) only, the footprint's per-spectrum
    /// need: the same arithmetic as [`PreparedBands::levels`].
    pub fn pnlt_and_la(
        &self,
        spl_db: &[f64],
        method: ToneMethod,
    ) -> Result<(f64, f64), LevelsError> {
        check_levels(self.bands_hz.len(), spl_db)?;
        let energy: Vec<f64> = spl_db.iter().map(|&l| 10f64.powf(l / 10.0)).collect();
        let (la, pnl, tone, _) = self.core(&energy, spl_db, method, false);
        Ok((pnl + tone.correction_db, la))
    }

    /// [`PreparedBands::pnlt_and_la`] with the powers of ten (A-weighted
    /// energies, noy) by the vectorisable exponential
    /// (`anopp_core::vmath::exp_lane`, within a few ulp of libm's) instead
    /// of `powf`: the same levels to about 1e-13 dB, not the same bits. The
    /// footprint's fast path (FPT with `ground_method = "cache"`). Inlined
    /// always, so that a caller's AVX2 copy vectorises it 4 lanes wide.
    #[inline(always)]
    pub fn pnlt_and_la_fast(
        &self,
        spl_db: &[f64],
        method: ToneMethod,
    ) -> Result<(f64, f64), LevelsError> {
        check_levels(self.bands_hz.len(), spl_db)?;
        use anopp_core::vmath::exp_lane;
        // 10^(x/10) = e^(x ln10/10), the arguments gathered first so that
        // the exponentials run in one loop (vectorised).
        const K: f64 = std::f64::consts::LN_10 / 10.0;
        let mut spl24 = [f64::NEG_INFINITY; 24];
        let mut arg = [0.0; 64];
        let mut na = 0;
        let mut ea = 0.0;
        for ((w, k), &l) in self.weights.iter().zip(&self.noy).zip(spl_db) {
            if let Some((a, _)) = w {
                if na == arg.len() {
                    ea += arg.iter().map(|x| exp_lane(*x)).sum::<f64>();
                    na = 0;
                }
                arg[na] = K * (l + a);
                na += 1;
            }
            if let Some(k) = k {
                spl24[*k] = l;
            }
        }
        for x in &mut arg[..na] {
            *x = exp_lane(*x);
        }
        ea += arg[..na].iter().sum::<f64>();
        let pnl_pndb = crate::pnl::pnl_fast(&spl24);
        let tone = tone_correction(&self.tone_levels(&spl24), method);
        Ok((pnl_pndb + tone.correction_db, 10.0 * ea.log10()))
    }

    /// The tone procedure's levels: a spectrum given over part of the 24
    /// bands (manual Table IV runs from 80 Hz) is extended at its ends by
    /// repeating its end bands, for the tone procedure only: an absent band
    /// is no tone, and a 0 dB floor there would make the edge look like one.
    fn tone_levels(&self, spl24: &[f64; 24]) -> [f64; 24] {
        let mut tone_spl = *spl24;
        if let Some((lo, hi)) = self.present {
            tone_spl[..lo].fill(spl24[lo]);
            tone_spl[hi + 1..].fill(spl24[hi]);
        }
        tone_spl
    }

    /// L_A, PNL, the tone correction and (with `with_d`) L_D of checked
    /// band energies (re p_ref²) and their levels.
    fn core(
        &self,
        energy: &[f64],
        spl_db: &[f64],
        method: ToneMethod,
        with_d: bool,
    ) -> (f64, f64, ToneCorrection, f64) {
        let mut ea = 0.0;
        let mut ed = 0.0;
        let mut spl24 = [f64::NEG_INFINITY; 24];
        for (((w, k), &e), &l) in self.factors.iter().zip(&self.noy).zip(energy).zip(spl_db) {
            if let Some((a, d)) = w {
                ea += e * a;
                if with_d {
                    ed += e * d;
                }
            }
            if let Some(k) = k {
                spl24[*k] = l;
            }
        }
        let pnl_pndb = pnl(&spl24);
        let tone = tone_correction(&self.tone_levels(&spl24), method);
        (10.0 * ea.log10(), pnl_pndb, tone, 10.0 * ed.log10())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Levels from band energies are those of their dB levels (eqs 1-14)
    /// to rounding: OASPL 10 lg Σe, L_A and L_D by the weighted sums of
    /// `weighted_level`, PNL and the tone correction unchanged; a band of
    /// no energy is −∞ dB; a negative energy is refused.
    #[test]
    fn levels_of_energies_are_the_levels_of_their_db() {
        let bands: Vec<f64> = crate::NOY_BANDS_HZ.to_vec();
        let prep = PreparedBands::new(&bands).unwrap();
        for s in 0..50 {
            let spl: Vec<f64> = (0..24)
                .map(|i| {
                    let u = ((s * 13 + i * 5) as f64 * 0.618_033_988_749_895).fract();
                    if (s + i) % 11 == 0 {
                        f64::NEG_INFINITY
                    } else {
                        40.0 + s as f64 + 20.0 * u - 0.5 * i as f64
                    }
                })
                .collect();
            let e: Vec<f64> = spl.iter().map(|l| 10f64.powf(l / 10.0)).collect();
            let a = prep.levels(&spl, ToneMethod::default()).unwrap();
            let b = prep.levels_of_energies(&e, ToneMethod::default()).unwrap();
            let total = 10.0 * e.iter().sum::<f64>().log10();
            assert!((b.oaspl_db - total).abs() < 1e-12);
            let la = crate::weighted_level(Weighting::A, &bands, &spl).unwrap();
            let ld = crate::weighted_level(Weighting::D, &bands, &spl).unwrap();
            for (x, y) in [
                (a.oaspl_db, b.oaspl_db),
                (la, b.la_dba),
                (la, a.la_dba),
                (ld, b.ld_dbd),
                (a.pnl_pndb, b.pnl_pndb),
                (a.pnlt_tpndb, b.pnlt_tpndb),
            ] {
                assert!((x - y).abs() < 1e-11, "{x} vs {y}");
            }
            assert_eq!(a.tone_band_hz, b.tone_band_hz);
        }
        let mut e = vec![1e6; 24];
        e[3] = -1.0;
        assert!(prep.levels_of_energies(&e, ToneMethod::default()).is_err());
        assert!(prep
            .levels_of_energies(&e[..23], ToneMethod::default())
            .is_err());
    }

    /// The fast path's PNLT and L_A are libm's to 1e-12 dB over spectra
    /// from quiet to loud, with floored bands, tones and a partial band set.
    #[test]
    fn fast_levels_are_the_levels_to_rounding() {
        let all: Vec<f64> = crate::NOY_BANDS_HZ.to_vec();
        let part: Vec<f64> = all[2..20].to_vec();
        for bands in [&all, &part] {
            let prep = PreparedBands::new(bands).unwrap();
            for s in 0..400 {
                let spl: Vec<f64> = (0..bands.len())
                    .map(|i| {
                        let u = ((s * 31 + i * 7) as f64 * 0.618_033_988_749_895).fract();
                        let l = -20.0 + 1.5 * s as f64 / 4.0 + 25.0 * u - 0.8 * i as f64;
                        if (s + i) % 17 == 0 {
                            -100.0
                        } else {
                            l
                        }
                    })
                    .collect();
                for method in [ToneMethod::default(), ToneMethod::Anopp1982] {
                    let (p, a) = prep.pnlt_and_la(&spl, method).unwrap();
                    let (pf, af) = prep.pnlt_and_la_fast(&spl, method).unwrap();
                    assert!((p - pf).abs() < 1e-12, "PNLT {p} vs {pf}");
                    assert!((a - af).abs() < 1e-12, "L_A {a} vs {af}");
                }
            }
            let mut bad = vec![50.0; bands.len()];
            bad[3] = f64::NAN;
            assert!(prep.pnlt_and_la_fast(&bad, ToneMethod::default()).is_err());
        }
    }
}
