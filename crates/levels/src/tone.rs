//! Tone correction and PNLT (manual 6.1 eqs 8-14; ICAO Annex 16 Vol. I
//! App. 2 §4.3 = 14 CFR 36 A36.4.3).
//!
//! Two methods ([`ToneMethod`]):
//!
//! * **`IcaoAnnex16`** (the default). The ten steps of Annex 16 App. 2 §4.3.1,
//!   on the 24 bands 50 Hz-10 kHz numbered i = 1..24 (index i−1 in the arrays
//!   of [`Annex16Steps`]):
//!   1. slopes s(i) = SPL(i) − SPL(i−1) for i = 3..24 (from the 80 Hz band);
//!   2. encircle s(i) where |s(i) − s(i−1)| > 5, i = 4..24;
//!   3. for an encircled s(i): if s(i) > 0 and s(i) > s(i−1) encircle
//!      SPL(i); else if s(i) ≤ 0 and s(i−1) > 0 encircle SPL(i−1); else none;
//!   4. adjusted SPL'(i) = SPL(i), except an encircled SPL(i) becomes
//!      ½[SPL(i−1) + SPL(i+1)] for i ≤ 23, and an encircled SPL(24) becomes
//!      SPL(23) + s(23) (the 10 kHz extrapolation);
//!   5. s'(i) = SPL'(i) − SPL'(i−1) for i = 4..24, s'(3) = s'(4) and the
//!      imaginary 25th band s'(25) = s'(24);
//!   6. s̄(i) = ⅓[s'(i) + s'(i+1) + s'(i+2)], i = 3..23;
//!   7. background SPL''(3) = SPL(3), SPL''(i) = SPL''(i−1) + s̄(i−1);
//!   8. F(i) = SPL(i) − SPL''(i); only F ≥ 1.5 dB counts;
//!   9. C(i) from Table A2-2 (Annex 16) / A36-2 (FAR 36), by nominal band f:
//!
//!      | f | 1.5 ≤ F < 3 | 3 ≤ F < 20 | F ≥ 20 |
//!      |---|---|---|---|
//!      | 50 ≤ f < 500 | F/3 − ½ | F/6 | 3⅓ |
//!      | 500 ≤ f ≤ 5000 | 2F/3 − 1 | F/3 | 6⅔ |
//!      | 5000 < f ≤ 10000 | F/3 − ½ | F/6 | 3⅓ |
//!   10. C = the largest C(i).
//!
//!   With `ignore_below_hz = f` the bands whose nominal frequency is below f
//!   take no part in step 10 (their C(i) are still reported). Annex 16
//!   allows this below 800 Hz where low-frequency irregularities are
//!   ground-reflection pseudotones. ANOPP's STCA results behave as f = 1000
//!   Hz, i.e. the 800 Hz band is left out too: with 800 Hz kept, PNLT in the
//!   10-dB-down window differs from ANOPP's by 0.43 / 0.63 dB RMS (jet /
//!   core lateral), with it left out by 0.09 / 0.04 (tests/stca.rs).
//!   Note that by step 7 SPL''(3) = SPL(3), so an 80 Hz band never gets a
//!   correction.
//!
//! * **`Anopp1982`**: the manual's second-difference method, eqs 8-13:
//!   ΔD_i = SPL_{i+1} − 2 SPL_i + SPL_{i−1} (interior bands); where ΔD_i < −5
//!   and SPL_i is a strict local maximum, background = mean of the two
//!   neighbours, F = SPL_i − background and C = 0 (F < 3), F/3 (3 ≤ F < 20),
//!   6.7 (F ≥ 20) for 500 < f < 5000 Hz, or 0, F/6, 3.3 for f ≤ 500 or
//!   f ≥ 5000 Hz (the printed 6.7 and 3.3 are kept). Checked by Table IV.
//!
//! Why Annex 16 is the default: it is the certification procedure, present-day
//! ANOPP uses it, and the ANOPP PNLT − PNL values in the validation data take
//! values between 0 and 0.5 dB, which the 1982 method cannot produce (its
//! smallest non-zero correction is 0.5) but Annex 16's F/3 − ½ and 2F/3 − 1
//! can (NOTES 6.1).
//!
//! Bands with no energy (−∞ dB) enter both procedures at the level of the
//! quietest finite band or 0 dB, whichever is lower, so that the arithmetic
//! stays finite; a spectrum with no finite band gets no correction. NaN in a
//! band makes the correction NaN (this function returns no error; use
//! [`crate::spectrum_levels`] for checked input).

use crate::bands::NOY_BANDS_HZ;

/// Tone-correction method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ToneMethod {
    /// Manual 6.1 eqs 8-14 (second differences), as of 1982.
    Anopp1982,
    /// ICAO Annex 16 Vol. I App. 2 §4.3 (= 14 CFR 36 A36.4.3).
    IcaoAnnex16 {
        /// Leave bands with nominal frequency below this (Hz) out of the
        /// maximum (step 10); 0 keeps all.
        ignore_below_hz: f64,
    },
}

impl Default for ToneMethod {
    /// `IcaoAnnex16 { ignore_below_hz: 0.0 }`.
    fn default() -> Self {
        ToneMethod::IcaoAnnex16 {
            ignore_below_hz: 0.0,
        }
    }
}

/// Intermediate arrays of the Annex 16 procedure, indexed like
/// [`NOY_BANDS_HZ`] (index = band number i − 1). `None` where the standard
/// defines no value (bands 1-2 for most steps).
#[derive(Debug, Clone, PartialEq)]
pub struct Annex16Steps {
    /// Step 1, s(i), i = 3..24.
    pub slope: [Option<f64>; 24],
    /// Step 2, encircled slopes.
    pub slope_encircled: [bool; 24],
    /// Step 3, encircled levels.
    pub spl_encircled: [bool; 24],
    /// Step 4, SPL'(i) (bands 1-2 equal SPL).
    pub adjusted_spl: [f64; 24],
    /// Step 5, s'(i), i = 3..25; index 24 is the imaginary 25th band.
    pub adjusted_slope: [Option<f64>; 25],
    /// Step 6, s̄(i), i = 3..23.
    pub mean_slope: [Option<f64>; 24],
    /// Step 7, background SPL''(i), i = 3..24.
    pub background_spl: [Option<f64>; 24],
}

/// Intermediate arrays of the 1982 method, indexed like [`NOY_BANDS_HZ`].
#[derive(Debug, Clone, PartialEq)]
pub struct Anopp1982Steps {
    /// Eq (8), ΔD_i for the interior bands 2..23.
    pub second_difference: [Option<f64>; 24],
    /// Eq (10), background level where ΔD_i < −5 at a local maximum.
    pub background_spl: [Option<f64>; 24],
}

/// Result of a tone correction.
#[derive(Debug, Clone, PartialEq)]
pub struct ToneCorrection {
    /// C, the correction added to PNL (dB).
    pub correction_db: f64,
    /// Nominal band of the largest correction; `None` when C = 0.
    pub band_hz: Option<f64>,
    /// Method used.
    pub method: ToneMethod,
    /// F(i) (dB) where defined (Annex 16: bands 3..24; 1982: candidate peaks).
    pub f_db: [Option<f64>; 24],
    /// C(i) per band (dB) before the maximum (the 800 Hz option does not
    /// zero these; it only keeps them out of the maximum).
    pub band_correction_db: [f64; 24],
    /// Annex 16 intermediates (None for the 1982 method).
    pub annex16: Option<Annex16Steps>,
    /// 1982 intermediates (None for Annex 16).
    pub anopp1982: Option<Anopp1982Steps>,
}

/// Annex 16 Table A2-2 (FAR 36 Table A36-2).
pub fn annex16_table(nominal_hz: f64, f_db: f64) -> f64 {
    if f_db.is_nan() {
        return f64::NAN;
    }
    if f_db < 1.5 {
        return 0.0;
    }
    let mid = (500.0..=5000.0).contains(&nominal_hz);
    match (mid, f_db) {
        (true, f) if f < 3.0 => 2.0 * f / 3.0 - 1.0,
        (true, f) if f < 20.0 => f / 3.0,
        (true, _) => 20.0 / 3.0,
        (false, f) if f < 3.0 => f / 3.0 - 0.5,
        (false, f) if f < 20.0 => f / 6.0,
        (false, _) => 10.0 / 3.0,
    }
}

/// Manual 6.1 eqs (12)-(13) as printed.
pub fn anopp1982_table(nominal_hz: f64, f_db: f64) -> f64 {
    if f_db.is_nan() {
        return f64::NAN;
    }
    let mid = nominal_hz > 500.0 && nominal_hz < 5000.0;
    match (mid, f_db) {
        (_, f) if f < 3.0 => 0.0,
        (true, f) if f < 20.0 => f / 3.0,
        (true, _) => 6.7,
        (false, f) if f < 20.0 => f / 6.0,
        (false, _) => 3.3,
    }
}

fn finite_levels(spl24: &[f64; 24]) -> Option<[f64; 24]> {
    let lowest = spl24
        .iter()
        .copied()
        .filter(|l| l.is_finite())
        .fold(f64::INFINITY, f64::min);
    if !lowest.is_finite() {
        return None;
    }
    let floor = lowest.min(0.0);
    let mut out = *spl24;
    for l in out.iter_mut() {
        if *l == f64::NEG_INFINITY {
            *l = floor;
        }
    }
    Some(out)
}

/// Tone correction of a 24-band spectrum (50 Hz-10 kHz, order of
/// [`NOY_BANDS_HZ`]) by `method`. PNLT = PNL + `correction_db` (eq 14).
pub fn tone_correction(spl24: &[f64; 24], method: ToneMethod) -> ToneCorrection {
    if spl24.iter().any(|l| l.is_nan() || *l == f64::INFINITY) {
        return ToneCorrection {
            correction_db: f64::NAN,
            band_hz: None,
            method,
            f_db: [None; 24],
            band_correction_db: [f64::NAN; 24],
            annex16: None,
            anopp1982: None,
        };
    }
    let Some(spl) = finite_levels(spl24) else {
        return ToneCorrection {
            correction_db: 0.0,
            band_hz: None,
            method,
            f_db: [None; 24],
            band_correction_db: [0.0; 24],
            annex16: None,
            anopp1982: None,
        };
    };
    match method {
        ToneMethod::Anopp1982 => anopp1982(&spl, method),
        ToneMethod::IcaoAnnex16 { ignore_below_hz } => annex16(&spl, method, ignore_below_hz),
    }
}

impl ToneCorrection {
    /// The largest band correction `c` of the bands `eligible` (the
    /// first on a tie; 0 and no band when none is positive), with the
    /// tone levels `f` it came from; the method's steps are added by the
    /// caller.
    fn largest(
        method: ToneMethod,
        f: [Option<f64>; 24],
        c: [f64; 24],
        eligible: impl Fn(usize) -> bool,
    ) -> ToneCorrection {
        let mut best = 0.0;
        let mut band = None;
        for (j, &cj) in c.iter().enumerate() {
            if eligible(j) && cj > best {
                best = cj;
                band = Some(NOY_BANDS_HZ[j]);
            }
        }
        ToneCorrection {
            correction_db: best,
            band_hz: band,
            method,
            f_db: f,
            band_correction_db: c,
            annex16: None,
            anopp1982: None,
        }
    }
}

fn anopp1982(spl: &[f64; 24], method: ToneMethod) -> ToneCorrection {
    let mut dd = [None; 24];
    let mut bg = [None; 24];
    let mut f = [None; 24];
    let mut c = [0.0; 24];
    for j in 1..23 {
        let d = spl[j + 1] - 2.0 * spl[j] + spl[j - 1];
        dd[j] = Some(d);
        if d < -5.0 && spl[j] > spl[j - 1] && spl[j] > spl[j + 1] {
            let b = 0.5 * (spl[j + 1] + spl[j - 1]);
            bg[j] = Some(b);
            f[j] = Some(spl[j] - b);
            c[j] = anopp1982_table(NOY_BANDS_HZ[j], spl[j] - b);
        }
    }
    ToneCorrection {
        anopp1982: Some(Anopp1982Steps {
            second_difference: dd,
            background_spl: bg,
        }),
        ..ToneCorrection::largest(method, f, c, |_| true)
    }
}

fn annex16(spl: &[f64; 24], method: ToneMethod, ignore_below_hz: f64) -> ToneCorrection {
    // Indices j = i − 1 (band number i = 1..24).
    // Step 1.
    let mut s = [None; 24];
    for j in 2..24 {
        s[j] = Some(spl[j] - spl[j - 1]);
    }
    // Steps 2-3.
    let mut s_enc = [false; 24];
    let mut spl_enc = [false; 24];
    for j in 3..24 {
        let (Some(sj), Some(sp)) = (s[j], s[j - 1]) else {
            continue;
        };
        if (sj - sp).abs() > 5.0 {
            s_enc[j] = true;
            if sj > 0.0 && sj > sp {
                spl_enc[j] = true;
            } else if sj <= 0.0 && sp > 0.0 {
                spl_enc[j - 1] = true;
            }
        }
    }
    // Step 4.
    let mut adj = *spl;
    for j in 2..24 {
        if spl_enc[j] {
            adj[j] = if j < 23 {
                0.5 * (spl[j - 1] + spl[j + 1])
            } else {
                spl[22] + (spl[22] - spl[21])
            };
        }
    }
    // Step 5.
    let mut sp = [None; 25];
    for j in 3..24 {
        sp[j] = Some(adj[j] - adj[j - 1]);
    }
    sp[2] = sp[3];
    sp[24] = sp[23];
    // Step 6.
    let mut sbar = [None; 24];
    for j in 2..23 {
        if let (Some(a), Some(b), Some(c)) = (sp[j], sp[j + 1], sp[j + 2]) {
            sbar[j] = Some((a + b + c) / 3.0);
        }
    }
    // Step 7.
    let mut bg = [None; 24];
    bg[2] = Some(spl[2]);
    for j in 3..24 {
        if let (Some(prev), Some(m)) = (bg[j - 1], sbar[j - 1]) {
            bg[j] = Some(prev + m);
        }
    }
    // Steps 8-9.
    let mut f = [None; 24];
    let mut c = [0.0; 24];
    for j in 2..24 {
        if let Some(b) = bg[j] {
            let fj = spl[j] - b;
            f[j] = Some(fj);
            c[j] = annex16_table(NOY_BANDS_HZ[j], fj);
        }
    }
    // Step 10.
    ToneCorrection {
        annex16: Some(Annex16Steps {
            slope: s,
            slope_encircled: s_enc,
            spl_encircled: spl_enc,
            adjusted_spl: adj,
            adjusted_slope: sp,
            mean_slope: sbar,
            background_spl: bg,
        }),
        ..ToneCorrection::largest(method, f, c, |j| NOY_BANDS_HZ[j] >= ignore_below_hz)
    }
}
