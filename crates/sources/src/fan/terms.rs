//! The terms of Heidmann's levels and their revisions (F1 tip-Mach, F2
//! spacing, F3 directivity, C guide vanes), the spectrum shapes, the
//! harmonic fall-off and cut-off rule, the GE clean-up, the combination
//! tones and the tone-to-band filter; sources and departures in the
//! parent module's doc.

use anopp_core::bands::Band;
use anopp_core::grid::interp1;

use super::{CutoffRule, FlightCleanup, InletToneForm, Method};

/// M_d where above 1, else 1 (the 20 log10 M_d terms vanish for M_d ≤ 1).
fn md(m_d: f64) -> f64 {
    m_d.max(1.0)
}

fn lg(x: f64) -> f64 {
    x.log10()
}

/// F1 of the inlet broadband (Fig. 4A).
pub fn f1_inlet_broadband(method: Method, m_r: f64, m_d: f64) -> f64 {
    let (c, slope) = match method {
        Method::Heidmann => (58.5, 20.0),
        Method::GeLargeFan => (58.5, 50.0),
        Method::AlliedSignal => (55.5, 20.0),
    };
    c + 20.0 * lg(md(m_d))
        - if m_r > 0.9 {
            slope * lg(m_r / 0.9)
        } else {
            0.0
        }
}

/// F1 of the discharge broadband (Fig. 4B).
pub fn f1_discharge_broadband(method: Method, m_r: f64, m_d: f64) -> f64 {
    let (c, slope) = match method {
        Method::Heidmann => (60.0, 20.0),
        Method::GeLargeFan => (63.0, 30.0),
        Method::AlliedSignal => (58.0, 20.0),
    };
    c + 20.0 * lg(md(m_d)) - if m_r > 1.0 { slope * lg(m_r) } else { 0.0 }
}

/// F1 of the inlet rotor–stator tones (Fig. 10A).
pub fn f1_inlet_tones(method: Method, form: InletToneForm, m_r: f64, m_d: f64) -> f64 {
    let m = md(m_d);
    let (a, b) = match method {
        Method::Heidmann => (60.5, 59.5),
        Method::GeLargeFan => (60.5, 64.5),
        Method::AlliedSignal => (54.5, 53.5),
    };
    let low = a + 20.0 * lg(m);
    if m_r <= 0.72 {
        return low;
    }
    let rising = low + 50.0 * lg(m_r / 0.72);
    let extra = if method == Method::Heidmann && form == InletToneForm::Tm1975 {
        20.0 * lg(m)
    } else {
        0.0
    };
    let falling = b + extra + 80.0 * lg(m / m_r);
    rising.min(falling)
}

/// F1 of the discharge rotor–stator tones (Fig. 10B).
pub fn f1_discharge_tones(method: Method, m_r: f64, m_d: f64) -> f64 {
    let c = match method {
        Method::Heidmann | Method::GeLargeFan => 63.0,
        Method::AlliedSignal => 59.0,
    };
    c + 20.0 * lg(md(m_d)) - if m_r > 1.0 { 20.0 * lg(m_r) } else { 0.0 }
}

/// Which path a component radiates from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    Inlet,
    Discharge,
}

/// RSS with inlet distortion: spacing beyond 100 % gains nothing.
fn rss_eff(rss: f64, distortion: bool) -> f64 {
    if distortion {
        rss.min(100.0)
    } else {
        rss
    }
}

/// F2 of the broadband (Fig. 6B): −5 log10(RSS/300); zero for the GE
/// inlet; the GE discharge ignores the distortion cap.
pub fn f2_broadband(method: Method, path: Path, rss: f64, distortion: bool) -> f64 {
    match (method, path) {
        (Method::GeLargeFan, Path::Inlet) => 0.0,
        (Method::GeLargeFan, Path::Discharge) => -5.0 * lg(rss / 300.0),
        _ => -5.0 * lg(rss_eff(rss, distortion) / 300.0),
    }
}

/// F2 of the tones (Fig. 12): −10 log10(RSS/300); zero for the GE inlet.
pub fn f2_tones(method: Method, path: Path, rss: f64, distortion: bool) -> f64 {
    match (method, path) {
        (Method::GeLargeFan, Path::Inlet) => 0.0,
        (Method::GeLargeFan, Path::Discharge) => -10.0 * lg(rss / 300.0),
        _ => -10.0 * lg(rss_eff(rss, distortion) / 300.0),
    }
}

const TH10: [f64; 19] = [
    0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0,
    150.0, 160.0, 170.0, 180.0,
];
const TH_DISCHARGE: [f64; 14] = [
    0.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0, 170.0, 180.0,
];
// Fig. 7A, inlet broadband (Heidmann, GE; AlliedSignal uses it too).
const TH_7A: [f64; 13] = [
    0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 180.0,
];
const FIG_7A: [f64; 13] = [
    -2.0, -1.0, 0.0, 0.0, 0.0, -2.0, -4.5, -7.5, -11.0, -15.0, -19.5, -25.0, -63.5,
];
// Fig. 7B, discharge broadband.
const FIG_7B: [f64; 14] = [
    -41.6, -15.8, -11.5, -8.0, -5.0, -2.7, -1.2, -0.3, 0.0, -2.0, -6.0, -10.0, -15.0, -20.0,
];
// AlliedSignal discharge broadband. The 0° value (0 dB after −29.5 at
// 10°) is as pyNA tabulates it; it looks like a transcription slip but no
// source says otherwise (it matters only for angles below 10°).
const FIG_7B_AS: [f64; 19] = [
    0.0, -29.5, -26.0, -22.5, -19.0, -15.5, -12.0, -8.5, -5.0, -3.5, -2.5, -2.0, -1.3, 0.0, -3.0,
    -7.0, -11.0, -15.0, -20.0,
];
// Fig. 13A, inlet tones.
const TH_13A: [f64; 12] = [
    0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 180.0,
];
const FIG_13A: [f64; 12] = [
    -3.0, -1.5, 0.0, 0.0, 0.0, -1.2, -3.5, -6.8, -10.5, -14.5, -19.0, -55.0,
];
const FIG_13A_AS: [f64; 19] = [
    -3.0, -1.5, -1.5, -1.5, -1.5, -2.0, -3.0, -4.0, -6.0, -9.0, -12.5, -16.0, -19.5, -23.0, -26.5,
    -30.0, -33.5, -37.0, -40.5,
];
// Fig. 13B, discharge tones.
const FIG_13B: [f64; 14] = [
    -39.0, -15.0, -11.0, -8.0, -5.0, -3.0, -1.0, 0.0, 0.0, -2.0, -5.5, -9.0, -13.0, -18.0,
];
const FIG_13B_AS: [f64; 19] = [
    -34.0, -30.0, -26.0, -22.0, -18.0, -14.0, -10.5, -6.5, -4.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0,
    -3.5, -7.0, -11.0, -16.0,
];
// Fig. 16, combination tones.
const TH_16: [f64; 11] = [
    0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 180.0,
];
const FIG_16: [f64; 11] = [
    -9.5, -8.5, -7.0, -5.0, -2.0, 0.0, 0.0, -3.5, -7.5, -9.0, -13.5,
];
const FIG_16_AS: [f64; 19] = [
    -5.5, -4.5, -3.0, -1.5, 0.0, 0.0, 0.0, 0.0, -2.5, -5.0, -6.0, -6.9, -7.9, -8.8, -9.8, -10.7,
    -11.7, -12.6, -13.6,
];
// GE flight clean-up (TCS) of the inlet tones, dB subtracted, 1st and 2nd
// harmonic, takeoff and approach.
const TCS_T1: [f64; 19] = [
    4.8, 4.8, 5.5, 5.5, 5.3, 5.3, 5.1, 4.4, 3.9, 2.6, 2.3, 1.8, 2.1, 1.7, 1.7, 2.6, 3.5, 3.5, 3.5,
];
const TCS_T2: [f64; 19] = [
    5.8, 5.8, 3.8, 5.3, 6.4, 3.5, 3.0, 2.1, 2.1, 1.1, 1.4, 0.9, 0.7, 0.7, 0.4, 0.6, 0.8, 0.8, 0.8,
];
const TCS_A1: [f64; 19] = [
    5.6, 5.6, 5.8, 4.7, 4.6, 4.9, 5.1, 2.9, 3.2, 1.6, 1.6, 1.8, 2.1, 2.4, 2.2, 2.0, 2.8, 2.8, 2.8,
];
const TCS_A2: [f64; 19] = [
    5.4, 5.4, 4.3, 3.4, 4.1, 2.0, 2.9, 1.6, 1.3, 1.5, 1.1, 1.4, 1.5, 1.0, 1.8, 1.6, 1.6, 1.6, 1.6,
];

/// F3 directivity (dB) of a component at θ (linear interpolation).
pub fn f3_broadband(method: Method, path: Path, theta_deg: f64) -> f64 {
    match (path, method) {
        (Path::Inlet, _) => interp1(&TH_7A, &FIG_7A, theta_deg),
        (Path::Discharge, Method::AlliedSignal) => interp1(&TH10, &FIG_7B_AS, theta_deg),
        (Path::Discharge, _) => interp1(&TH_DISCHARGE, &FIG_7B, theta_deg),
    }
}

pub fn f3_tones(method: Method, path: Path, theta_deg: f64) -> f64 {
    match (path, method) {
        (Path::Inlet, Method::AlliedSignal) => interp1(&TH10, &FIG_13A_AS, theta_deg),
        (Path::Inlet, _) => interp1(&TH_13A, &FIG_13A, theta_deg),
        (Path::Discharge, Method::AlliedSignal) => interp1(&TH10, &FIG_13B_AS, theta_deg),
        (Path::Discharge, _) => interp1(&TH_DISCHARGE, &FIG_13B, theta_deg),
    }
}

/// C: inlet guide vanes add 3 dB to the discharge broadband and 6 dB to
/// the discharge tones.
pub fn igv_db(path: Path, tones: bool, igv: bool) -> f64 {
    match (igv, path, tones) {
        (true, Path::Discharge, false) => 3.0,
        (true, Path::Discharge, true) => 6.0,
        _ => 0.0,
    }
}

/// 10 log10(e) / (2 (ln 2.2)²): FLOG = this × (ln(f/f_peak))² for a
/// Gaussian in ln f of standard deviation ln 2.2 (Fig. 3A).
pub fn flog_coefficient() -> f64 {
    10.0 * std::f64::consts::E.log10() / (2.0 * 2.2f64.ln().powi(2))
}

/// Broadband spectrum shape, dB relative to the peak band (≤ 0): peak at
/// 2.5 f_b (Heidmann, GE), or at 2 f_b with the AlliedSignal widths
/// (exp(−0.35 (ln(f/2f_b)/ln 2.2)²) below, exp(−2 (…)²) above).
pub fn broadband_shape_db(method: Method, f_over_fb: f64) -> f64 {
    let c = flog_coefficient();
    match method {
        Method::AlliedSignal => {
            let l = (f_over_fb / 2.0).ln();
            let k = if f_over_fb < 2.0 { 0.7 } else { 4.0 };
            -k * c * l * l
        }
        _ => {
            let l = (f_over_fb / 2.5).ln();
            -c * l * l
        }
    }
}

/// Heidmann's cut-off rule (Part 2 §8.1 eq. 8 as pyNA cites it).
pub fn is_cut_off(rule: CutoffRule, m_t: f64, blades: u32, vanes: u32) -> bool {
    if rule == CutoffRule::Never || m_t >= 1.0 {
        return false;
    }
    let mut r = 1.0 - vanes as f64 / blades as f64;
    if r == 0.0 {
        r = 1e-6;
    }
    (m_t / r).abs() < 1.05
}

/// Fall of harmonic h (≥ 1) below the tone level, dB.
pub fn harmonic_drop_db(
    method: Method,
    path: Path,
    h: usize,
    cut_off: bool,
    igv: bool,
    m_r: f64,
) -> f64 {
    let h_f = h as f64;
    if h == 1 {
        return if cut_off { 8.0 } else { 0.0 };
    }
    if igv {
        return 3.0 * (h_f + 1.0);
    }
    match method {
        Method::Heidmann => 3.0 * (h_f - 1.0),
        Method::AlliedSignal => {
            if h == 2 {
                9.2
            } else {
                3.0 * h_f + 1.8
            }
        }
        Method::GeLargeFan => match path {
            Path::Discharge => 3.0 * (h_f - 1.0),
            Path::Inlet if m_r < 1.15 => 6.0 * (h_f - 1.0),
            Path::Inlet => 9.0 * (h_f - 1.0),
        },
    }
}

/// GE flight clean-up of inlet tone harmonic h at θ, dB (subtracted).
pub fn cleanup_db(cleanup: FlightCleanup, h: usize, theta_deg: f64) -> f64 {
    let table = match (cleanup, h) {
        (FlightCleanup::Takeoff, 1) => &TCS_T1,
        (FlightCleanup::Takeoff, 2) => &TCS_T2,
        (FlightCleanup::Approach, 1) => &TCS_A1,
        (FlightCleanup::Approach, 2) => &TCS_A2,
        _ => return 0.0,
    };
    interp1(&TH10, table, theta_deg)
}

/// F1 of combination-tone family K (1, 2, 3; Fig. 15): two straight lines
/// in log10 M_r meeting at the break (see the module doc).
pub fn f1_combination(method: Method, k: usize, m_r: f64) -> f64 {
    let i = k - 1;
    match method {
        Method::Heidmann => {
            const A1: [f64; 3] = [785.68, 391.81, 199.2];
            const A2: [f64; 3] = [-49.62, -50.06, -49.89];
            const B2: [f64; 3] = [79.44, 83.57, 81.52];
            let x = lg(m_r);
            let x_break = (B2[i] - 30.0) / (A1[i] - A2[i]);
            if x < x_break {
                A1[i] * x + 30.0
            } else {
                A2[i] * x + B2[i]
            }
        }
        Method::GeLargeFan => {
            const BR: [f64; 3] = [1.14, 1.25, 1.61];
            const A1: [f64; 3] = [746.8608, 398.3077, 118.9406];
            const B1: [f64; 3] = [30.0, 30.0, 36.0];
            const A2: [f64; 3] = [-278.96, -284.64, -43.52];
            const B2: [f64; 3] = [88.37, 96.18, 69.6];
            let x = lg(m_r);
            if m_r < BR[i] {
                A1[i] * x + B1[i]
            } else {
                A2[i] * x + B2[i]
            }
        }
        Method::AlliedSignal => {
            // Lines in 20 log10 M_r.
            const BR: [f64; 3] = [1.135, 1.135, 1.413];
            const A1: [f64; 3] = [5.9036, 5.54769, 2.43439];
            const B1: [f64; 3] = [50.0, 50.0, 40.0];
            const A2: [f64; 3] = [-0.632839, -0.632839, -1.030931];
            const B2: [f64; 3] = [57.1896, 56.7981, 50.4058];
            let x = 20.0 * lg(m_r);
            if m_r < BR[i] {
                A1[i] * x + B1[i]
            } else {
                A2[i] * x + B2[i]
            }
        }
    }
}

/// F2 of the combination tones (Fig. 16).
pub fn f2_combination(method: Method, theta_deg: f64) -> f64 {
    match method {
        Method::AlliedSignal => interp1(&TH10, &FIG_16_AS, theta_deg),
        _ => interp1(&TH_16, &FIG_16, theta_deg),
    }
}

/// F3 of combination-tone family K at f/f_b (Fig. 14): rising below the
/// sub-harmonic f_b/2^K, falling above, 0 dB at it.
pub fn f3_combination(method: Method, k: usize, f_over_fb: f64) -> f64 {
    let i = k - 1;
    let (up, down): ([f64; 3], [f64; 3]) = match method {
        Method::AlliedSignal => ([30.0, 50.0, 50.0], [-15.0, -50.0, -30.0]),
        _ => ([30.0, 50.0, 50.0], [-30.0, -50.0, -30.0]),
    };
    // The tabulated intercepts are slope × log10 2^K, i.e. 0 dB at f_b/2^K.
    let x = lg(f_over_fb * 2f64.powi(k as i32));
    if x <= 0.0 {
        up[i] * x
    } else {
        down[i] * x
    }
}

/// Combination-tone band level relative to the base term (dB) at θ and
/// band frequency ratio f/f_b; None at or below M_r = 1.
pub fn combination_db(
    method: Method,
    m_r: f64,
    theta_deg: f64,
    f_over_fb: f64,
    igv: bool,
) -> Option<f64> {
    if m_r <= 1.0 {
        return None;
    }
    let c = if igv { -5.0 } else { 0.0 };
    let f2 = f2_combination(method, theta_deg);
    let sum: f64 = (1..=3)
        .map(|k| {
            10f64.powf(
                0.1 * (f1_combination(method, k, m_r)
                    + f2
                    + c
                    + f3_combination(method, k, f_over_fb)),
            )
        })
        .sum();
    Some(10.0 * sum.log10())
}

/// Weights of a tone at `f_hz` in each band: ANOPP's trapezoidal band
/// filter on the ratio f_tone/f_centre, unit gain between F2 = 1 −
/// 0.10874906 w and F3 = 1 + 0.12201845 w, falling linearly to zero at
/// F1 = 0.78250188 + 0.10874906 w and F4 = 1.2440369 − 0.12201845 w. With
/// w = 1 (default) F1 = F2 and F3 = F4 are the band edges 10^(∓1/20): the
/// whole tone goes to the band that contains it (lower edge inclusive),
/// the only width that keeps the tone's energy exactly: with w < 1 the
/// weights of a tone sum to between about 0.99 and 1.05.
pub fn tone_band_weights(f_hz: f64, bands: &[Band], width: f64) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    ToneFilter::new(bands, width).for_each(f_hz, |i, w| out.push((i, w)));
    out
}

/// [`tone_band_weights`] on fixed bands and width, the band edges worked
/// out once: a fan run places 20 tones per source time and angle.
#[derive(Debug, Clone)]
pub struct ToneFilter {
    width: f64,
    centres: Vec<f64>,
    /// Band edges when `width ≥ 1`.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Both edge lists increase, so the bands holding a tone are the
    /// contiguous run found by two searches (else every band is tried).
    sorted: bool,
}

impl ToneFilter {
    pub fn new(bands: &[Band], width: f64) -> ToneFilter {
        let (lo, hi): (Vec<f64>, Vec<f64>) = bands.iter().map(|b| b.edges_hz()).unzip();
        let sorted = lo.windows(2).all(|w| w[0] <= w[1]) && hi.windows(2).all(|w| w[0] <= w[1]);
        ToneFilter {
            width,
            centres: bands.iter().map(|b| b.centre_hz).collect(),
            lo,
            hi,
            sorted,
        }
    }

    /// Calls `f(band index, weight)` for each band of non-zero weight, in
    /// band order: the pairs [`tone_band_weights`] returns.
    #[inline]
    pub fn for_each(&self, f_hz: f64, mut f: impl FnMut(usize, f64)) {
        if !(f_hz.is_finite() && f_hz > 0.0) {
            return;
        }
        let width = self.width;
        if width >= 1.0 {
            if self.sorted {
                // lo ≤ f holds on a prefix, f < hi on a suffix: the bands
                // below the prefix's end down to the suffix's start (one,
                // unless rounding makes neighbouring edges overlap).
                let end = anopp_core::grid::count_at_or_below(&self.lo, f_hz);
                let mut start = end;
                while start > 0 && self.hi[start - 1] > f_hz {
                    start -= 1;
                }
                for i in start..end {
                    f(i, 1.0);
                }
            } else {
                for i in 0..self.lo.len() {
                    if f_hz >= self.lo[i] && f_hz < self.hi[i] {
                        f(i, 1.0);
                    }
                }
            }
            return;
        }
        let f1 = 0.78250188 + 0.10874906 * width;
        let f2 = 1.0 - 0.10874906 * width;
        let f3 = 1.0 + 0.12201845 * width;
        let f4 = 1.2440369 - 0.12201845 * width;
        for (i, &c) in self.centres.iter().enumerate() {
            let r = f_hz / c;
            let w = if r < f1 || r > f4 {
                0.0
            } else if r > f3 {
                (f4 - r) / (f4 - f3)
            } else if r < f2 {
                (r - f1) / (f2 - f1)
            } else {
                1.0
            };
            if w > 0.0 {
                f(i, w);
            }
        }
    }
}
