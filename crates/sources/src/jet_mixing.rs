//! Single-stream circular jet mixing noise (SAE ARP 876 method), ANOPP
//! Part 2 §8.4: shock-free mixing noise of a circular jet with flight
//! effects.
//!
//! Equations (manual 8.4 as restated in the project's
//! `source-noise-methods.md` §8.4; pyNA `jet_source.py` cites the same
//! numbers), per engine, for the fully expanded jet of JNP (manual 4.4):
//! V* re c∞, ρ* re ρ∞, A* re A_e, T_t* re T∞:
//!
//! * acoustic power re ρ∞c∞³A_e (eq 3): Π* = 6.67×10⁻⁵ (ρ*)^ω (V*)⁸ P(V*),
//!   density exponent ω(log10 V*) (Table II) and power deviation
//!   log10 P(log10 V*) (Table III);
//! * directivity log10 D(θ, log10 V*) (Table IV, bilinear);
//! * Strouhal number S = f* D_j*/[ξ (V* − M∞)], f* = f√A_e/c∞,
//!   D_j* = √(4A*/π); ξ(V*, θ) (Table V) is 1 for V* ≤ 1.4 or θ ≤ 120° and
//!   never above 1;
//! * spectral function F = 10^(−X/10), X(θ, T_t*, log10 V*, log10 S)
//!   (Table VI, quadrilinear; no change with θ below 90°);
//! * forward-velocity index m(θ) (Table VII);
//! * ⟨p²⟩* re (ρ∞c∞²)² at r_s* = r_s/√A_e (eq 8):
//!   ⟨p²⟩* = Π* A*/(4π r_s*²) · D · F · (1 − M∞ cos(θ − δ))⁻¹ ·
//!   ((V* − M∞)/V*)^m(θ), δ the jet inclination to the inlet axis.
//!
//! Outside the tables every lookup is held at the table edge (the ANOPP
//! table-lookup convention of `anopp_core::grid`), and [`OutsideTables`]
//! counts where that happened so the deck module can warn. The ranges:
//! log10 V* −0.45 … 0.6 (ω; constant 2 above 0.25), −0.4 … 0.4 (P, D,
//! F), T_t* 1 … 3.5 (F), log10 S −2 … 2.5 (F), V* ≤ 2.5 (ξ). Departure:
//! pyNA extrapolates F linearly in T_t* outside 1 … 3.5 ("a computational
//! fix", its comment says) and refuses log10 V* outside ±0.4; the manual's
//! rule for these cases could not be read, so anopp clamps and warns.
//! V* ≤ M∞ (no relative jet velocity) is refused.
//!
//! # Not implemented: 8.6 Stone jet noise and 8.7 dual-stream coannular jet
//!
//! Neither module could be sourced well enough to implement, so neither is
//! in anopp; a separate-flow turbofan's jet therefore has to be modelled
//! as one mixed stream through SGLJET for now, with the error that
//! implies. What was searched (this project's `search` tool over public
//! docs, web pages, code and issue threads, December 2026):
//!
//! * Part 2 itself: only its contents page is readable (studylib.net doc
//!   27070468), which names 8.6 "Stone jet noise module" and 8.7 the
//!   double-stream coannular jet noise module, nothing more.
//! * Stone, NASA TM X-71618 (1974) and Stone & Montegani, NASA TM-81470
//!   (1980): pages corpus — only the TM-81470 abstract (documentspdfs.org
//!   355533) and that of its journal version (comparisons with Bertin
//!   Aerotrain/J85, DC-10/JT9D, DC-9/JT8D); no equation, table or figure.
//!   Code corpus — pyNA's `jet_mixing_stone()` is an empty stub; no other
//!   implementation found. Issues corpus — nothing.
//! * 8.7 as ANOPP has it (candidates: Stone, Groesbeck & Zola, NASA
//!   TM-82712, 1981; a Pratt & Whitney coannular method): nothing beyond
//!   titles.
//! * Russell, NASA CR-3786 (1984), the public NASA alternative for coaxial
//!   jets: the report was not readable. It exists in code: CHOICE
//!   (`choice/choice_physics.py`, GPL-3.0) and a Fortran translation of
//!   unidentified repository and licence (code index id 47652790106); both
//!   evaluate a 36-term Taylor expansion in five log flow ratios with
//!   Tables IV–VI of the report (about 1,800 coefficients) and shape-
//!   preserving cubic interpolation in angle. Carrying those coefficients
//!   over from GPL or unlicensed code, with nothing to check them against
//!   (no example case of the report was readable), would not meet this
//!   project's standard, so it was not done.
//! * SAE ARP 876's coaxial (primary/secondary/mixed) method: paywalled;
//!   RCAIDE and SUAVE implement a version (licence to be confirmed), not
//!   ANOPP's method.

use std::sync::OnceLock;

use anopp_core::Grid;

use crate::tables::{data_grid, outside};

/// Constant of the acoustic power (eq 3).
pub const POWER_CONSTANT: f64 = 6.67e-5;

/// Fully expanded jet of one engine at one source time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JetState {
    /// V* = V_j/c∞.
    pub velocity_star: f64,
    /// ρ* = ρ_j/ρ∞.
    pub density_star: f64,
    /// A* = A_j/A_e (fully expanded area).
    pub area_star: f64,
    /// T_t* = T_t,j/T∞.
    pub total_temperature_star: f64,
    /// M∞.
    pub aircraft_mach: f64,
    /// Jet inclination δ to the inlet axis, degrees.
    pub inclination_deg: f64,
}

/// Why a jet state cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct StateError(pub String);

impl JetState {
    pub fn check(&self) -> Result<(), StateError> {
        crate::check_positive_state(
            &[
                ("jet velocity V*", self.velocity_star),
                ("jet density ρ*", self.density_star),
                ("jet area A*", self.area_star),
                ("jet total temperature T_t*", self.total_temperature_star),
            ],
            self.aircraft_mach,
        )
        .map_err(StateError)?;
        if !(self.velocity_star > self.aircraft_mach) {
            return Err(StateError(format!(
                "jet velocity V* = {} does not exceed the flight Mach number {}: no relative jet velocity",
                self.velocity_star, self.aircraft_mach
            )));
        }
        if !self.inclination_deg.is_finite() {
            return Err(StateError("jet inclination δ is not finite".into()));
        }
        Ok(())
    }
}

/// Lookups that left a table (value held at its edge), counted per table.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OutsideTables {
    /// ω (Table II) or P (Table III) or D (Table IV): log10 V* outside.
    pub velocity: usize,
    /// F (Table VI): T_t* outside 1 … 3.5.
    pub temperature: usize,
    /// F (Table VI): log10 S outside −2 … 2.5.
    pub strouhal: usize,
    /// ξ (Table V): V* above 2.5.
    pub strouhal_correction: usize,
}

impl OutsideTables {
    pub fn any(&self) -> bool {
        *self != OutsideTables::default()
    }
}

struct Tables {
    omega: Grid,
    log10_p: Grid,
    log10_d: Grid,
    xi: Grid,
    minus_10log10_f: Grid,
    m: Grid,
}

fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| Tables {
        omega: data_grid!(
            "jet_mixing_density_exponent.csv",
            &["log10_velocity_ratio"],
            "omega",
        ),
        log10_p: data_grid!(
            "jet_mixing_power_deviation.csv",
            &["log10_velocity_ratio"],
            "log10_p",
        ),
        log10_d: data_grid!(
            "jet_mixing_directivity.csv",
            &["theta_deg", "log10_velocity_ratio"],
            "log10_d",
        ),
        xi: data_grid!(
            "jet_mixing_strouhal_correction.csv",
            &["velocity_ratio", "theta_deg"],
            "xi",
        ),
        minus_10log10_f: data_grid!(
            "jet_mixing_spectral_function.csv",
            &[
                "theta_deg",
                "total_temperature_ratio",
                "log10_velocity_ratio",
                "log10_strouhal",
            ],
            "minus_10log10_f_db",
        ),
        m: data_grid!("jet_mixing_forward_velocity_index.csv", &["theta_deg"], "m"),
    })
}

/// Density exponent ω(log10 V*), Table II.
pub fn density_exponent(log10_v: f64) -> f64 {
    tables().omega.at_clamped(&[log10_v])
}

/// Power deviation log10 P(log10 V*), Table III.
pub fn log10_power_deviation(log10_v: f64) -> f64 {
    tables().log10_p.at_clamped(&[log10_v])
}

/// Directivity log10 D(θ, log10 V*), Table IV.
pub fn log10_directivity(theta_deg: f64, log10_v: f64) -> f64 {
    tables().log10_d.at_clamped(&[theta_deg, log10_v])
}

/// Strouhal correction ξ(V*, θ), Table V (1 for V* ≤ 1.4 or θ ≤ 120°; at
/// most 1).
pub fn strouhal_correction(velocity_star: f64, theta_deg: f64) -> f64 {
    if velocity_star <= 1.4 || theta_deg <= 120.0 {
        1.0
    } else {
        tables().xi.at_clamped(&[velocity_star, theta_deg]).min(1.0)
    }
}

/// −10 log10 F (dB), Table VI.
pub fn spectral_function_db(theta_deg: f64, tt_star: f64, log10_v: f64, log10_s: f64) -> f64 {
    tables()
        .minus_10log10_f
        .at_clamped(&[theta_deg, tt_star, log10_v, log10_s])
}

/// Forward-velocity index m(θ), Table VII.
pub fn forward_velocity_index(theta_deg: f64) -> f64 {
    tables().m.at_clamped(&[theta_deg])
}

/// Π* re ρ∞c∞³A_e (eq 3), per engine.
pub fn jet_mixing_power_star(s: &JetState) -> f64 {
    let lv = s.velocity_star.log10();
    POWER_CONSTANT
        * s.density_star.powf(density_exponent(lv))
        * s.velocity_star.powi(8)
        * 10f64.powf(log10_power_deviation(lv))
}

/// ⟨p²⟩* re (ρ∞c∞²)² of one engine at r_s* (eq 8), at polar angle θ
/// (degrees from the inlet axis), for each dimensionless frequency
/// f* = f√A_e/c∞ of `freqs_star`. Lookups outside the tables are counted
/// in `out` (once per lookup).
pub fn jet_mixing_msp_star(
    s: &JetState,
    theta_deg: f64,
    freqs_star: &[f64],
    radius_star: f64,
    out: &mut OutsideTables,
) -> Vec<f64> {
    JetAtTime::new(s, freqs_star, radius_star)
        .msp_star(theta_deg, out)
        .to_vec()
}

/// [`jet_mixing_msp_star`] at one jet state for one angle after another,
/// with the same bits: Π* and D_j* are worked out once, and the Strouhal
/// numbers' logarithms are kept while ξ is the same (1 up to 120°).
/// (Table VI's rows are equal below 90°, but its interpolation between
/// the 0° and 90° nodes does not give equal bits, so F is not shared.)
pub struct JetAtTime<'a> {
    s: JetState,
    freqs_star: &'a [f64],
    radius_star: f64,
    lv: f64,
    power: f64,
    dj: f64,
    /// The bits of ξ that `log10_s` is for.
    xi_bits: Option<u64>,
    log10_s: Vec<f64>,
    /// Each log10 S bracketed on Table VI's Strouhal axis (kept with it).
    brackets: Vec<(usize, f64)>,
    msp: Vec<f64>,
}

impl<'a> JetAtTime<'a> {
    pub fn new(s: &JetState, freqs_star: &'a [f64], radius_star: f64) -> JetAtTime<'a> {
        JetAtTime {
            s: *s,
            freqs_star,
            radius_star,
            lv: s.velocity_star.log10(),
            power: jet_mixing_power_star(s),
            dj: (4.0 * s.area_star / std::f64::consts::PI).sqrt(),
            xi_bits: None,
            log10_s: Vec::new(),
            brackets: Vec::new(),
            msp: Vec::new(),
        }
    }

    /// ⟨p²⟩* per band at θ, as [`jet_mixing_msp_star`].
    pub fn msp_star(&mut self, theta_deg: f64, out: &mut OutsideTables) -> &[f64] {
        let t = tables();
        let s = &self.s;
        let v = s.velocity_star;
        let lv = self.lv;
        if outside(&t.log10_p, 0, lv) || outside(&t.omega, 0, lv) {
            out.velocity += 1;
        }
        if outside(&t.minus_10log10_f, 1, s.total_temperature_star) {
            out.temperature += 1;
        }
        if v > 1.4 && theta_deg > 120.0 && outside(&t.xi, 0, v) {
            out.strouhal_correction += 1;
        }
        let d = 10f64.powf(log10_directivity(theta_deg, lv));
        let xi = strouhal_correction(v, theta_deg);
        let convection = 1.0 - s.aircraft_mach * (theta_deg - s.inclination_deg).to_radians().cos();
        let flight = ((v - s.aircraft_mach) / v).powf(forward_velocity_index(theta_deg));
        let radius_star = self.radius_star;
        let base =
            self.power * s.area_star / (4.0 * std::f64::consts::PI * radius_star * radius_star) * d
                / convection
                * flight;
        if self.xi_bits != Some(xi.to_bits()) {
            let dj = self.dj;
            self.log10_s.clear();
            self.log10_s.extend(
                self.freqs_star
                    .iter()
                    .map(|&f| (f * dj / (xi * (v - s.aircraft_mach))).log10()),
            );
            let axis = &t.minus_10log10_f.axes[3];
            self.brackets.clear();
            self.brackets.extend(
                self.log10_s
                    .iter()
                    .map(|&ls| anopp_core::grid::bracket(axis, ls)),
            );
            self.xi_bits = Some(xi.to_bits());
        }
        // Table VI at this θ, T_t* and V*: only the Strouhal number varies.
        let spectral = t
            .minus_10log10_f
            .along_last(&[theta_deg, s.total_temperature_star, lv]);
        self.msp.clear();
        for (&ls, &br) in self.log10_s.iter().zip(&self.brackets) {
            if outside(&t.minus_10log10_f, 3, ls) {
                out.strouhal += 1;
            }
            let x = spectral.at_bracket(br);
            self.msp.push(base * 10f64.powf(-x / 10.0));
        }
        &self.msp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(v: f64, m: f64) -> JetState {
        JetState {
            velocity_star: v,
            density_star: 0.7,
            area_star: 0.6,
            total_temperature_star: 1.7,
            aircraft_mach: m,
            inclination_deg: 0.0,
        }
    }

    #[test]
    fn tables_read_as_published() {
        // Table II, III, VII values quoted in source-noise-methods.md §8.4.
        assert_eq!(density_exponent(0.0), 0.77);
        assert_eq!(density_exponent(0.5), 2.0);
        assert_eq!(log10_power_deviation(0.25), 0.43);
        assert_eq!(forward_velocity_index(130.0), 7.0);
        assert!((forward_velocity_index(125.0) - 5.85).abs() < 1e-12);
        // Table IV at log10 V* = 0: −0.86 at 0°, +0.63 at 150°.
        assert_eq!(log10_directivity(0.0, 0.0), -0.86);
        assert_eq!(log10_directivity(150.0, 0.0), 0.63);
        // Table VI does not vary below 90°.
        for ls in [-1.0, 0.0, 1.0] {
            let (a, b) = (
                spectral_function_db(30.0, 2.0, 0.15, ls),
                spectral_function_db(90.0, 2.0, 0.15, ls),
            );
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
        assert_eq!(strouhal_correction(1.2, 150.0), 1.0);
        assert!(strouhal_correction(2.0, 150.0) < 1.0);
    }

    #[test]
    fn power_scales_as_v8_where_omega_and_p_are_flat() {
        // At ρ* = 1 the density exponent drops out; for log10 V* in −0.4 …
        // −0.2 log10 P = −0.13, so Π* ∝ V*⁸ there.
        let mut a = state(10f64.powf(-0.35), 0.0);
        a.density_star = 1.0;
        let mut b = a;
        b.velocity_star = 10f64.powf(-0.25);
        let r = jet_mixing_power_star(&b) / jet_mixing_power_star(&a);
        assert!((r / 10f64.powf(0.8) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn flight_factors_and_area_scaling() {
        let freqs: Vec<f64> = (17..=40)
            .map(|n| 10f64.powf(n as f64 / 10.0) / 340.0)
            .collect();
        let mut out = OutsideTables::default();
        // At θ = 50°…60°, m = 0: with V* − M∞ scaled as V*, the Strouhal
        // numbers are unchanged and only the convective factor remains.
        let s0 = state(1.2, 0.0);
        let s1 = state(1.2, 0.2);
        let p0 = jet_mixing_msp_star(&s0, 60.0, &freqs, 0.3, &mut out);
        let mut f1 = freqs.clone();
        f1.iter_mut().for_each(|f| *f *= 1.2);
        let p0s = jet_mixing_msp_star(&s0, 60.0, &f1, 0.3, &mut out);
        let p1 = jet_mixing_msp_star(&s1, 60.0, &freqs, 0.3, &mut out);
        let conv = 1.0 - 0.2 * 60f64.to_radians().cos();
        for (a, b) in p0s.iter().zip(&p1) {
            assert!((b * conv / a - 1.0).abs() < 1e-12, "{a} {b}");
        }
        // A* enters as A* (eq 8) times the Strouhal shift through D_j*: the
        // band sum is ∝ A* wherever the spectrum lies inside Table VI.
        let mut big = s0;
        big.area_star = 4.0 * s0.area_star;
        let half: Vec<f64> = freqs.iter().map(|f| f / 2.0).collect();
        let pb = jet_mixing_msp_star(&big, 60.0, &half, 0.3, &mut out);
        for (a, b) in p0.iter().zip(&pb) {
            assert!((b / a / 4.0 - 1.0).abs() < 1e-12);
        }
        assert!(!out.any());
    }

    #[test]
    fn spectrum_peaks_near_the_strouhal_number_of_the_table() {
        // Find the peak of F in Table VI at 90° and check the band spectrum
        // peaks there (within a band) once f* is mapped to S.
        let s = state(1.2, 0.0);
        let lv = 1.2f64.log10();
        let dj = (4.0 * s.area_star / std::f64::consts::PI).sqrt();
        let freqs: Vec<f64> = (0..200)
            .map(|k| 10f64.powf(-1.5 + k as f64 * 0.02))
            .collect();
        let mut out = OutsideTables::default();
        let p = jet_mixing_msp_star(&s, 90.0, &freqs, 0.3, &mut out);
        let imax = (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
        let s_peak = freqs[imax] * dj / 1.2;
        let x_peak = spectral_function_db(90.0, 1.7, lv, s_peak.log10());
        let x_min = (0..=450)
            .map(|k| spectral_function_db(90.0, 1.7, lv, -2.0 + k as f64 * 0.01))
            .fold(f64::INFINITY, f64::min);
        assert!((x_peak - x_min).abs() < 0.05, "{x_peak} {x_min}");
    }

    #[test]
    fn one_state_over_every_angle_gives_each_angles_own_bits() {
        let freqs: Vec<f64> = (17..=40)
            .map(|n| 10f64.powf(n as f64 / 10.0) / 340.0)
            .collect();
        for v in [0.9, 1.6, 2.2] {
            let s = state(v, 0.25);
            let (mut a, mut b) = (OutsideTables::default(), OutsideTables::default());
            let mut at = JetAtTime::new(&s, &freqs, 0.3);
            for th in (0..=18).map(|k| 10.0 * k as f64).chain([95.0, 125.0, 45.0]) {
                let shared = at.msp_star(th, &mut a).to_vec();
                let alone = jet_mixing_msp_star(&s, th, &freqs, 0.3, &mut b);
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&shared), bits(&alone), "V* = {v}, θ = {th}");
            }
            assert_eq!(a, b);
        }
    }

    #[test]
    fn lookups_outside_the_tables_are_counted() {
        let mut s = state(1.2, 0.0);
        s.total_temperature_star = 5.0;
        let mut out = OutsideTables::default();
        let _ = jet_mixing_msp_star(&s, 90.0, &[1e-6, 1.0], 0.3, &mut out);
        assert_eq!(out.temperature, 1);
        assert_eq!(out.strouhal, 1);
        assert!(state(0.2, 0.3).check().is_err());
    }
}
