//! Noisiness and perceived noise level (manual 6.1 eqs 5-7, Table III, as
//! corrected in NOTES 6.1; identical to ICAO Annex 16 Vol. I App. 2 /
//! 14 CFR 36 A36.4.7).
//!
//! Eq (5), corrected, with Table III read as A1 = SPL(d), A2 = SPL(e),
//! A3 = SPL(b), A4 = SPL(a), A5 = SPL(c), B1 = M(d), B2 = M(e), B3 = M(b),
//! B5 = M(c):
//!
//! | range | N (noy) |
//! |---|---|
//! | SPL < A1 | 0 |
//! | A1 ≤ SPL < A2 | 0.1 · 10^(B1 (SPL − A1)) |
//! | A2 ≤ SPL < A3 | 0.3 · 10^(B2 (SPL − A2)) |
//! | A3 ≤ SPL < A4 | 10^(B3 (SPL − A3)) |
//! | A4 ≤ SPL | 10^(B5 (SPL − A5)) |
//!
//! Table III's B1 at 10 kHz is 0.059640 (the OCR's "0.0596401" is damaged).
//! Annex 16 defines the last line up to 150 dB; above that it is simply
//! continued. Eq (6): N_t = N_max + 0.15 (Σ_24 N − N_max); eq (7):
//! PNL = 40 + (10 / log10 2) log10 N_t (33.22 is 10/log10 2, NOTES 6.1).
//!
//! When no band reaches its noy threshold (N_t = 0) PNL is undefined; this
//! crate returns 0 PNdB, which is what the ANOPP histories in the validation
//! data show in that case (their smallest non-zero PNL is 7.07 PNdB, above
//! the 6.78 PNdB of a single band at 0.1 noy).

use crate::bands::noy_index;

/// Table III rows, 50 Hz ... 10 kHz: [A1, B1, A2, B2, A3, B3, A4, B5, A5].
const TABLE_III: [[f64; 9]; 24] = [
    [
        49.0, 0.079520, 55.0, 0.058098, 64.0, 0.043478, 91.01, 0.030103, 52.0,
    ],
    [
        44.0, 0.068160, 51.0, 0.058098, 60.0, 0.040570, 85.88, 0.030103, 51.0,
    ],
    [
        39.0, 0.068160, 46.0, 0.052288, 56.0, 0.036831, 87.32, 0.030103, 49.0,
    ],
    [
        34.0, 0.059640, 42.0, 0.047534, 53.0, 0.036831, 79.85, 0.030103, 47.0,
    ],
    [
        30.0, 0.053013, 39.0, 0.043573, 51.0, 0.035336, 79.76, 0.030103, 46.0,
    ],
    [
        27.0, 0.053013, 36.0, 0.043573, 48.0, 0.033333, 75.96, 0.030103, 45.0,
    ],
    [
        24.0, 0.053013, 33.0, 0.040221, 46.0, 0.033333, 73.96, 0.030103, 43.0,
    ],
    [
        21.0, 0.053013, 30.0, 0.037349, 44.0, 0.032051, 74.91, 0.030103, 42.0,
    ],
    [
        18.0, 0.053013, 27.0, 0.034859, 42.0, 0.030675, 94.63, 0.030103, 41.0,
    ],
    [
        16.0, 0.053013, 25.0, 0.034859, 40.0, 0.030103, 100.00, 0.030103, 40.0,
    ],
    [
        16.0, 0.053013, 25.0, 0.034859, 40.0, 0.030103, 100.00, 0.030103, 40.0,
    ],
    [
        16.0, 0.053013, 25.0, 0.034859, 40.0, 0.030103, 100.00, 0.030103, 40.0,
    ],
    [
        16.0, 0.053013, 25.0, 0.034859, 40.0, 0.030103, 100.00, 0.030103, 40.0,
    ],
    [
        16.0, 0.053013, 25.0, 0.034859, 40.0, 0.030103, 100.00, 0.030103, 40.0,
    ],
    [
        15.0, 0.059640, 23.0, 0.034859, 38.0, 0.030103, 100.00, 0.030103, 38.0,
    ],
    [
        12.0, 0.053013, 21.0, 0.040221, 34.0, 0.029960, 100.00, 0.029960, 34.0,
    ],
    [
        9.0, 0.053013, 18.0, 0.037349, 32.0, 0.029960, 100.00, 0.029960, 32.0,
    ],
    [
        5.0, 0.047712, 15.0, 0.034859, 30.0, 0.029960, 100.00, 0.029960, 30.0,
    ],
    [
        4.0, 0.047712, 14.0, 0.034859, 29.0, 0.029960, 100.00, 0.029960, 29.0,
    ],
    [
        5.0, 0.053013, 14.0, 0.034859, 29.0, 0.029960, 100.00, 0.029960, 29.0,
    ],
    [
        6.0, 0.053013, 15.0, 0.034859, 30.0, 0.029960, 100.00, 0.029960, 30.0,
    ],
    [
        10.0, 0.068160, 17.0, 0.037349, 31.0, 0.029960, 100.00, 0.029960, 31.0,
    ],
    [
        17.0, 0.079520, 23.0, 0.037349, 37.0, 0.042285, 44.29, 0.029960, 34.0,
    ],
    [
        21.0, 0.059640, 29.0, 0.043573, 41.0, 0.042285, 50.72, 0.029960, 37.0,
    ],
];

/// 10 / log10(2), the "33.22" of eq (7).
pub const PNL_SCALE: f64 = 10.0 / std::f64::consts::LOG10_2;

/// Noisiness (noy) of one band by the corrected eq (5). `None` if the band
/// is not one of the 24 of [`crate::NOY_BANDS_HZ`] or `spl_db` is NaN.
/// −∞ dB gives 0 noy.
pub fn noy(nominal_band_hz: f64, spl_db: f64) -> Option<f64> {
    let k = noy_index(nominal_band_hz)?;
    if spl_db.is_nan() {
        return None;
    }
    Some(noy_k(k, spl_db))
}

pub(crate) fn noy_k(k: usize, spl: f64) -> f64 {
    noy_with(k, spl, |x| 10f64.powf(x))
}

/// Eq (5) with 10^x given: `powf`, or the vectorisable exponential.
#[inline(always)]
fn noy_with(k: usize, spl: f64, pow10: impl Fn(f64) -> f64) -> f64 {
    let [a1, b1, a2, b2, a3, b3, a4, b5, a5] = TABLE_III[k];
    if spl < a1 {
        0.0
    } else if spl < a2 {
        0.1 * pow10(b1 * (spl - a1))
    } else if spl < a3 {
        0.3 * pow10(b2 * (spl - a2))
    } else if spl < a4 {
        pow10(b3 * (spl - a3))
    } else {
        pow10(b5 * (spl - a5))
    }
}

/// Perceived noise level (PNdB) of a 24-band spectrum, 50 Hz-10 kHz in the
/// order of [`crate::NOY_BANDS_HZ`] (eqs 5-7). −∞ is a band with no energy.
/// N_t = 0 gives 0 PNdB (module docs). NaN in any band gives NaN.
pub fn pnl(spl24: &[f64; 24]) -> f64 {
    pnl_with(spl24, noy_k)
}

/// [`pnl`] with the noy's powers of ten by the vectorisable exponential
/// (`anopp_core::vmath::exp_lane`, within a few ulp of `powf`): the
/// footprint's fast path.
#[inline(always)]
pub fn pnl_fast(spl24: &[f64; 24]) -> f64 {
    use anopp_core::vmath::exp_lane;
    if spl24.iter().any(|l| l.is_nan()) {
        return f64::NAN;
    }
    // Eq (5)'s factor and power of ten per band, then the 24 exponentials
    // in one loop (vectorised).
    let (mut pre, mut arg) = ([0.0; 24], [0.0; 24]);
    for (k, &l) in spl24.iter().enumerate() {
        let [a1, b1, a2, b2, a3, b3, a4, b5, a5] = TABLE_III[k];
        let (p, x) = if l < a1 {
            (0.0, 0.0)
        } else if l < a2 {
            (0.1, b1 * (l - a1))
        } else if l < a3 {
            (0.3, b2 * (l - a2))
        } else if l < a4 {
            (1.0, b3 * (l - a3))
        } else {
            (1.0, b5 * (l - a5))
        };
        pre[k] = p;
        arg[k] = std::f64::consts::LN_10 * x;
    }
    let mut n = [0.0; 24];
    for k in 0..24 {
        n[k] = pre[k] * exp_lane(arg[k]);
    }
    pnl_of_noys(&n)
}

#[inline(always)]
fn pnl_with(spl24: &[f64; 24], noy: impl Fn(usize, f64) -> f64) -> f64 {
    if spl24.iter().any(|l| l.is_nan()) {
        return f64::NAN;
    }
    let mut n = [0.0; 24];
    for (k, (n, &l)) in n.iter_mut().zip(spl24).enumerate() {
        *n = noy(k, l);
    }
    pnl_of_noys(&n)
}

/// Eqs (6)-(7).
#[inline(always)]
fn pnl_of_noys(n: &[f64; 24]) -> f64 {
    let nmax = n.iter().cloned().fold(0.0, f64::max);
    let sum: f64 = n.iter().sum();
    let nt = nmax + 0.15 * (sum - nmax);
    if nt > 0.0 {
        40.0 + PNL_SCALE * nt.log10()
    } else {
        0.0
    }
}
