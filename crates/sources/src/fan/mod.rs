//! Fan noise, Heidmann's method (ANOPP Part 2 §8.1, NASA TM X-71763,
//! 1975, rev. 1979), with the two 1996 revisions ANOPP later carried: the
//! GE large-fan method (Kontos, Janardan & Gliebe, NASA CR-195480) and the
//! AlliedSignal small-engine method (Hough & Weir, NASA CR-198300).
//!
//! Five components, each a 1/3-octave spectrum of mean-square pressure at
//! the source radius r_s, at polar angle θ from the inlet axis:
//! inlet and discharge broadband, inlet and discharge rotor–stator
//! interaction tones (at the blade-passing frequency and its harmonics),
//! and combination tones ("buzz-saw", inlet, supersonic relative tip only).
//!
//! # Level of a component (dB re 20 µPa at r_s)
//!
//! L = T + F1(M_r, M_d) + F2(RSS) + F3(θ) + C(IGV), with the base term
//!
//! T = 10 log10[(ΔT/ΔT₀)² (ṁ/ṁ₀) / (r_s/r₀)²] − 40 log10(1 − M∞ cos θ)
//!     + 20 log10[ρ∞c∞² / (ρ_sl c_sl²)],
//!
//! ΔT₀ = 1 °R (5/9 K), ṁ₀ = 1 lbm/s (0.45359237 kg/s), r₀ = 1 m (see
//! "Unit convention" below). Broadband bands add the spectrum shape
//! −FLOG(f/f_b); tones sit at h·f_b, f_b = B N/(1 − M∞ cos θ), and fall by
//! a per-harmonic amount; combination tones add F3_K(f/f_b) for the three
//! sub-harmonic families K = 1, 2, 3 (f_b/2, f_b/4, f_b/8).
//!
//! Derived state: tangential tip Mach M_t = π N D/c∞; fan-face axial Mach
//! M_x = ṁ/(ρ∞ c∞ A_f) (fan-face density taken as ambient, as ANOPP's
//! fan-parameter normalisation does); relative tip Mach M_r = √(M_t² + M_x²).
//!
//! # Sources of the constants
//!
//! No copy of TM X-71763, of Part 2 §8.1 or of the two CR reports could be
//! read. Every constant below is as the MIT-licensed pyNA code
//! (MIT-LAE/pyNA, `pyNA/src/noise_src_py/fan_source.py`, the
//! implementation of J. Berton, NASA Glenn, whose comments cite the
//! report's equations and figures) tabulates it, restated as facts with
//! the figure numbers its comments give; the project's
//! `source-noise-methods.md` §8.1 lists them too. Departures from that
//! code, each found by a test of this crate:
//!
//! * Combination tones, Heidmann's original F1 (Fig. 15): pyNA breaks the
//!   two straight lines of each family at M_r = 1.14, 1.25, 1.61, where
//!   its own line constants jump by 1.9 dB (K = 1) and 10.7 dB (K = 2).
//!   The lines meet at M_r = 1.146, 1.322, 1.610 (the breaks pyNA's
//!   Krejsa variant tabulates); here the break is that intersection,
//!   10^((b₂ − b₁)/(a₁ − a₂)), so F1 is continuous as a figure read as
//!   two lines must be. The GE and AlliedSignal constants are continuous
//!   at their stated breaks and are used as given.
//! * Combination tones are added to the inlet only (Heidmann: they are
//!   radiated forward from the inlet; pyNA adds them to the discharge
//!   too).
//! * The Krejsa variant pyNA also carries is left out: its report could
//!   not be identified.
//! * GE flight clean-up (TCS tables, subtracted from the first two inlet
//!   tone harmonics): applied when the inflow is clean (no inlet
//!   distortion), as pyNA's own comments describe the GE method ("inlet
//!   distortion effects are always included in the basic inlet tone model
//!   … flight cleanup levels are then subtracted … if the flow is not
//!   distorted"; its `none` option: "i.e., fan inlet flow is distorted").
//!   pyNA's code applies them only *with* distortion, which contradicts
//!   that and would leave GE's static-test distortion in every clean
//!   in-flight prediction. With inlet distortion the clean-up is zero and
//!   the distortion increment of the original method (the fundamental's
//!   level falling 10 dB per harmonic) is added, as pyNA's code does. No
//!   STCA setting uses GE tones, so nothing here could be checked.
//!
//! # Which inlet-tone form
//!
//! For M_d > 1 the 1975 TM X-71763 writes the second branch of the inlet
//! tone F1 as 59.5 + 20 log10 M_d + 80 log10(M_d/M_r), the 1979 revision
//! as 59.5 + 80 log10(M_d/M_r) (pyNA's comment quotes both). The default
//! is the 1979 form: Part 2 (1982) postdates the revision and the later
//! revisions (GE, AlliedSignal) are written on it (no 20 log10 M_d in
//! their second branch either). `InletToneForm::Tm1975` gives the other.
//!
//! # Powers as products
//! A band's broadband ⟨p²⟩ is 10^(L/10) · 10^(shape/10) (one power per
//! band for both paths), a tone's 10^(L/10) times its harmonic drop's
//! 10^(−ΔL_h/10) (worked out once per source time) and its clean-up's:
//! equal to 10^((L + …)/10) but for rounding (≤ 6.3e-15 relative,
//! tested; ≤ 5.7e-14 dB in the STCA fan tables, EPNL ≤ 1.4e-14 dB).

//! # Unit convention and altitude scaling (issue 14; the 8 dB places)
//!
//! Heidmann's correlation is dimensional: ΔT in °R (°F increments), ṁ in
//! lbm/s, level the SPL at 1 m. ANOPP (in pyNA's rendering) divides the
//! base term by ρ_sl² c_sl⁴ (ρ_sl = 1.22514 kg/m³, c_sl = 340.29395 m/s)
//! to make it a normalised mean-square pressure ⟨p²⟩/(ρ∞c∞²)², and its
//! propagation multiplies by the ambient (ρ∞c∞²)²: the fan level scales
//! by (ρ∞c∞²/ρ_sl c_sl²)², the last term of T. Evidence: pyNA's
//! `fan_source.py` (base term) and `spl.jl` (SPL = 10 log10⟨p²⟩* +
//! 20 log10 ρ∞c∞²); the project specification records that an
//! implementation with exactly these conventions (°R, lbm/s, sea-level ρc²
//! in the base term, ambient ρc² at the source) reproduces NASA ANOPP's
//! STCA fan-discharge EPNL within 0.05 EPNdB at both departure observers.
//! In SI units the base term would be 20 log10(1.8²) + 10 log10(2.20462)
//! = 8.5 dB lower. `AmbientScaling::None` drops the density term (the
//! correlation read as a sea-level static one).
//!
//! Measured with this crate on the STCA takeoff
//! (`decks/validation/stca_fan_source.toml`, `cargo test --test
//! sources_fan -- --nocapture`), against NASA ANOPP's fan EPNL, which was
//! not used to set anything: discharge 76.85 / 71.72 EPNdB (lateral /
//! flyover) against ANOPP's 76.9 / 71.8, i.e. −0.05 / −0.08; without the
//! ambient scaling +0.28 / +0.67 (PRO reading ANOPP's absorption table at
//! ARP 866A's band-edge frequencies, as the deck does). The scaling brings
//! the two observers' differences together (the flyover PNLTM is emitted
//! higher, at lower ρ∞c∞²), which is what a correct altitude law must do;
//! the SI reading would put both about 8.5 EPNdB low. Inlet 49.52 / 35.50
//! against 49.5 / 37.0: the inlet is dominated by the shielding tables
//! (16–24 EPNdB of attenuation) and at 35–40 PNdB its flyover levels sit
//! near the noy thresholds, where PNL is most sensitive.

use anopp_core::bands::Band;

use crate::spectrum::P_REF_PA;

/// Sea-level density and sound speed of ANOPP's fan base term (pyNA).
pub const RHO_SL: f64 = 1.22514;
pub const C_SL: f64 = 340.29395;
/// Heidmann's reference temperature rise (1 °R) and mass flow (1 lbm/s).
pub const DELTA_T_REF_K: f64 = 5.0 / 9.0;
pub const MASS_FLOW_REF_KG_S: f64 = 0.453_592_37;

/// Method of a component family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Heidmann, TM X-71763 (1975/1979).
    Heidmann,
    /// GE large-fan revision, NASA CR-195480 (1996).
    GeLargeFan,
    /// AlliedSignal small-engine revision, NASA CR-198300 (1996).
    AlliedSignal,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InletToneForm {
    Tm1975,
    Tm1979,
}

/// GE in-flight "turbulence control structure" clean-up of the inlet tones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightCleanup {
    None,
    Takeoff,
    Approach,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CutoffRule {
    /// δ = |M_t/(1 − V/B)| < 1.05 with M_t < 1: fundamental cut off.
    Heidmann,
    /// Fundamental always cut on.
    Never,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AmbientScaling {
    /// Level × (ρ∞c∞²/ρ_sl c_sl²)² (ANOPP).
    Anopp,
    None,
}

/// Fan design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanDesign {
    pub blades: u32,
    pub vanes: u32,
    /// Rotor–stator spacing, % of rotor chord.
    pub rss_percent: f64,
    /// Design relative tip Mach number M_d.
    pub design_tip_mach: f64,
    pub inlet_guide_vanes: bool,
    pub inlet_distortion: bool,
    /// Fan tip diameter D, m.
    pub diameter_m: f64,
    /// Fan inlet (face) area A_f, m².
    pub inlet_area_m2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanOptions {
    pub broadband: Method,
    pub tones: Method,
    pub inlet_tone_form: InletToneForm,
    pub cleanup: FlightCleanup,
    pub cutoff: CutoffRule,
    pub harmonics: usize,
    pub combination_tones: bool,
    /// Fraction of a band's filter with unit gain, w of the tone filter.
    pub tone_filter_width: f64,
    pub ambient: AmbientScaling,
}

impl Default for FanOptions {
    fn default() -> Self {
        FanOptions {
            broadband: Method::Heidmann,
            tones: Method::Heidmann,
            inlet_tone_form: InletToneForm::Tm1979,
            cleanup: FlightCleanup::Takeoff,
            cutoff: CutoffRule::Heidmann,
            harmonics: 10,
            combination_tones: true,
            tone_filter_width: 1.0,
            ambient: AmbientScaling::Anopp,
        }
    }
}

/// Fan operating state at one source time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanOperating {
    pub temperature_rise_k: f64,
    pub mass_flow_kg_s: f64,
    /// Shaft speed N, rev/s.
    pub rotational_speed_hz: f64,
    pub flight_mach: f64,
    pub sound_speed_m_s: f64,
    pub density_kg_m3: f64,
}

/// Tip Mach numbers (M_t, M_x, M_r).
pub fn tip_machs(op: &FanOperating, d: &FanDesign) -> (f64, f64, f64) {
    let m_t = std::f64::consts::PI * op.rotational_speed_hz * d.diameter_m / op.sound_speed_m_s;
    let m_x = op.mass_flow_kg_s / (op.density_kg_m3 * op.sound_speed_m_s * d.inlet_area_m2);
    (m_t, m_x, m_t.hypot(m_x))
}

/// Base term T (dB) without the Doppler factor; None when ΔT or ṁ is not
/// positive (no fan noise).
pub fn base_term_db(op: &FanOperating, radius_m: f64, ambient: AmbientScaling) -> Option<f64> {
    if !(op.temperature_rise_k > 0.0 && op.mass_flow_kg_s > 0.0 && radius_m > 0.0) {
        return None;
    }
    let dt = op.temperature_rise_k / DELTA_T_REF_K;
    let m = op.mass_flow_kg_s / MASS_FLOW_REF_KG_S;
    let mut t = 10.0 * (dt * dt * m / (radius_m * radius_m)).log10();
    if ambient == AmbientScaling::Anopp {
        let q = op.density_kg_m3 * op.sound_speed_m_s.powi(2) / (RHO_SL * C_SL * C_SL);
        t += 20.0 * q.log10();
    }
    Some(t)
}

/// −40 log10(1 − M∞ cos θ), the convective amplification of the base term.
pub fn doppler_db(flight_mach: f64, theta_deg: f64) -> f64 {
    -40.0 * (1.0 - flight_mach * theta_deg.to_radians().cos()).log10()
}

mod terms;
pub use terms::*;

/// One rotor–stator interaction tone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tone {
    pub path: Path,
    pub harmonic: usize,
    pub frequency_hz: f64,
    /// Mean-square pressure at r_s, Pa².
    pub msp_pa2: f64,
}

/// The five components at one source time and angle: mean-square
/// pressure (Pa²) per band at r_s, for one engine.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FanSpectra {
    pub inlet_broadband: Vec<f64>,
    pub discharge_broadband: Vec<f64>,
    pub inlet_tones: Vec<f64>,
    pub discharge_tones: Vec<f64>,
    pub combination_tones: Vec<f64>,
}

fn msp(level_db: f64) -> f64 {
    P_REF_PA * P_REF_PA * 10f64.powf(0.1 * level_db)
}

/// Fan noise at polar angle θ (deg from the inlet axis) and source radius
/// `radius_m`, on `bands` (spectral shapes at the exact band centres);
/// with the individual tones. Zero when ΔT or ṁ is not positive.
pub fn fan_noise(
    op: &FanOperating,
    d: &FanDesign,
    o: &FanOptions,
    theta_deg: f64,
    radius_m: f64,
    bands: &[Band],
) -> (FanSpectra, Vec<Tone>) {
    let mut s = FanSpectra::default();
    let mut tones = Vec::new();
    let filter = ToneFilter::new(bands, o.tone_filter_width);
    FanAtTime::new(op, d, o, radius_m).spectra(theta_deg, bands, &filter, &mut s, &mut tones);
    (s, tones)
}

/// Inlet and discharge levels T + F1 + F2 + F3 (eq 1), summed in that
/// order; the discharge's IGV term is the caller's.
fn path_levels(
    t: f64,
    inlet: (f64, f64),
    discharge: (f64, f64),
    f3: impl Fn(Path) -> f64,
) -> (f64, f64) {
    (
        t + inlet.0 + inlet.1 + f3(Path::Inlet),
        t + discharge.0 + discharge.1 + f3(Path::Discharge),
    )
}

/// The terms of [`fan_noise`] that do not depend on the angle, worked out
/// once per source time (the same operations, so the same bits).
#[derive(Debug, Clone, Copy)]
pub struct FanAtTime<'a> {
    op: &'a FanOperating,
    d: &'a FanDesign,
    o: &'a FanOptions,
    /// None: no fan noise (ΔT or ṁ not positive).
    base: Option<f64>,
    m_r: f64,
    /// F1 + F2 of inlet and discharge broadband, inlet and discharge tones,
    /// each kept as its two terms (the sums run in the original order).
    ib: (f64, f64),
    db: (f64, f64),
    it: (f64, f64),
    dt: (f64, f64),
    /// 10^(−ΔL_h/10) of each harmonic's drop, inlet and discharge (at
    /// most 50 harmonics, the deck's limit): the same at every angle.
    tone_drops: [(f64, f64); MAX_HARMONICS],
}

/// The most rotor–stator harmonics FAN takes (its `harmonics` range).
pub const MAX_HARMONICS: usize = 50;

impl<'a> FanAtTime<'a> {
    pub fn new(
        op: &'a FanOperating,
        d: &'a FanDesign,
        o: &'a FanOptions,
        radius_m: f64,
    ) -> FanAtTime<'a> {
        let base = base_term_db(op, radius_m, o.ambient);
        let (m_t, _, m_r) = tip_machs(op, d);
        let (rss, dist) = (d.rss_percent, d.inlet_distortion);
        let m_d = d.design_tip_mach;
        let (bb, tm) = (o.broadband, o.tones);
        FanAtTime {
            op,
            d,
            o,
            base,
            m_r,
            ib: (
                f1_inlet_broadband(bb, m_r, m_d),
                f2_broadband(bb, Path::Inlet, rss, dist),
            ),
            db: (
                f1_discharge_broadband(bb, m_r, m_d),
                f2_broadband(bb, Path::Discharge, rss, dist),
            ),
            it: (
                f1_inlet_tones(tm, o.inlet_tone_form, m_r, m_d),
                f2_tones(tm, Path::Inlet, rss, dist),
            ),
            dt: (
                f1_discharge_tones(tm, m_r, m_d),
                f2_tones(tm, Path::Discharge, rss, dist),
            ),
            tone_drops: {
                let cut = is_cut_off(o.cutoff, m_t, d.blades, d.vanes);
                let igv = d.inlet_guide_vanes;
                let mut drops = [(0.0, 0.0); MAX_HARMONICS];
                for (k, dr) in drops.iter_mut().enumerate().take(o.harmonics) {
                    let h = k + 1;
                    *dr = (
                        10f64.powf(-0.1 * harmonic_drop_db(tm, Path::Inlet, h, cut, igv, m_r)),
                        10f64.powf(-0.1 * harmonic_drop_db(tm, Path::Discharge, h, cut, igv, m_r)),
                    );
                }
                drops
            },
        }
    }

    /// [`fan_noise`] at θ into `s` and `tones` (overwritten; their buffers
    /// are reused), `filter` being `ToneFilter::new(bands, o.tone_filter_width)`.
    pub fn spectra(
        &self,
        theta_deg: f64,
        bands: &[Band],
        filter: &ToneFilter,
        s: &mut FanSpectra,
        tones: &mut Vec<Tone>,
    ) {
        let nb = bands.len();
        for v in [
            &mut s.inlet_broadband,
            &mut s.discharge_broadband,
            &mut s.inlet_tones,
            &mut s.discharge_tones,
            &mut s.combination_tones,
        ] {
            v.clear();
            v.resize(nb, 0.0);
        }
        tones.clear();
        let Some(base) = self.base else {
            return;
        };
        let (op, d, o, m_r) = (self.op, self.d, self.o, self.m_r);
        let doppler = 1.0 - op.flight_mach * theta_deg.to_radians().cos();
        let t = base + doppler_db(op.flight_mach, theta_deg);
        let f_b = d.blades as f64 * op.rotational_speed_hz / doppler;
        let (dist, igv) = (d.inlet_distortion, d.inlet_guide_vanes);

        // Broadband.
        let bb = o.broadband;
        let (l_ib, l_db) = path_levels(t, self.ib, self.db, |p| f3_broadband(bb, p, theta_deg));
        let l_db = l_db + igv_db(Path::Discharge, false, igv);
        // 10^((L + shape)/10) as 10^(L/10) 10^(shape/10): one power per
        // band for both paths (equal to rounding; see the module docs).
        let (a_ib, a_db) = (msp(l_ib), msp(l_db));
        for (j, band) in bands.iter().enumerate() {
            let shape = 10f64.powf(0.1 * broadband_shape_db(bb, band.centre_hz / f_b));
            s.inlet_broadband[j] = a_ib * shape;
            s.discharge_broadband[j] = a_db * shape;
        }

        // Rotor–stator tones.
        let tm = o.tones;
        let (l_it, l_dt) = path_levels(t, self.it, self.dt, |p| f3_tones(tm, p, theta_deg));
        let l_dt = l_dt + igv_db(Path::Discharge, true, igv);
        // Each harmonic as 10^(L/10) times its drop's 10^(−ΔL_h/10) (worked
        // out per source time) and the clean-up's, where there is one.
        let (e_it, e_dt) = (msp(l_it), msp(l_dt));
        for h in 1..=o.harmonics.min(MAX_HARMONICS) {
            let f = h as f64 * f_b;
            // GE: the in-flight clean-up where the inflow is clean (see the
            // module doc for why not pyNA's code's reading).
            let tcs = if tm == Method::GeLargeFan && !dist {
                cleanup_db(o.cleanup, h, theta_deg)
            } else {
                0.0
            };
            let distortion = if dist {
                msp(l_it - tcs - 10.0 * (h as f64 - 1.0))
            } else {
                0.0
            };
            let (drop_in, drop_dis) = self.tone_drops[h - 1];
            let cleanup = if tcs == 0.0 {
                1.0
            } else {
                10f64.powf(-0.1 * tcs)
            };
            let p_in = e_it * drop_in * cleanup + distortion;
            let p_dis = e_dt * drop_dis;
            for (path, p, out) in [
                (Path::Inlet, p_in, &mut s.inlet_tones),
                (Path::Discharge, p_dis, &mut s.discharge_tones),
            ] {
                tones.push(Tone {
                    path,
                    harmonic: h,
                    frequency_hz: f,
                    msp_pa2: p,
                });
                filter.for_each(f, |j, w| out[j] += w * p);
            }
        }

        // Combination tones (inlet).
        if o.combination_tones {
            for (j, band) in bands.iter().enumerate() {
                if let Some(c) = combination_db(tm, m_r, theta_deg, band.centre_hz / f_b, igv) {
                    s.combination_tones[j] = msp(t + c);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
