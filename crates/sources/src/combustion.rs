//! Combustion (core) noise, GE method (Emmerling et al., FAA-RD-74-125), as
//! ANOPP Part 2 §8.2 has it: broadband combustor noise radiated aft.
//!
//! Equations (manual 8.2, as restated in the project's
//! `source-noise-methods.md` §8.2; pyNA `core_source.py` cites the same
//! equation numbers), all quantities per engine:
//!
//! * acoustic power re ρ∞c∞³A_e (eq 3):
//!   Π* = 8.85×10⁻⁷ (ṁ_i*/A_c*) [(T_t,j* − T_t,i*)/T_t,i*]² (p_t,i*)² g_TT,
//!   ṁ_i* re ρ∞c∞A_e, p_t,i* re p∞, temperatures re T∞, A_c* = 1;
//! * turbine transmission loss: GE, g_TT = (ΔT_des*)⁻⁴ with ΔT_des* the
//!   design turbine total-temperature drop re T∞ (eq 3); or, as an
//!   option, the Pratt & Whitney form g_TT = 0.8ζ/(1 + ζ)², ζ the ratio of
//!   the turbine exit to entrance characteristic impedances ρc (Hultgren,
//!   NASA TM-2012-217242 eq 6; not in the 1982 manual);
//! * mean-square pressure re (ρ∞c∞²)² at r_s* = r_s/√A_e (eq 1):
//!   ⟨p²⟩* = Π* A_c*/(4π r_s*²) · D(θ) · S(f/f_p) · (1 − M∞ cos θ)⁻⁴,
//!   peak frequency f_p = 400 Hz/(1 − M∞ cos θ) (eq 4);
//! * log10 D(θ) (Table II) linear in θ, log10 S (Table III) linear in
//!   log10(f/f_p), both held at the table edge outside (θ 0…180° covers
//!   every angle; log10(f/f_p) −1.1…1.6).
//!
//! Departure (evidence): the directivity at θ = 170° is −0.76, not the
//! tabulated −0.80, by default ([`Directivity::Anopp`]). NASA ANOPP's STCA
//! core spectra (`source_core_full.csv`, 209 times × 24 bands) recomputed
//! with −0.80 come out 0.385 dB low at 170° on average and within 0.02 dB
//! at every other angle; the deficit is the same in every band and at
//! M∞ = 0 (the ground-roll rows, where neither the Doppler factor nor f_p
//! depends on θ), so it is a table value, not a convection effect:
//! log10 D(170°) = −0.80 + 0.0385 = −0.7615, i.e. −0.76 to the table's two
//! decimals. The published value stays available as
//! [`Directivity::Published`].

use std::sync::OnceLock;

use anopp_core::grid::interp1;
use anopp_core::Grid;

use crate::tables::data_grid;

/// Constant of the acoustic power (eq 3).
pub const POWER_CONSTANT: f64 = 8.85e-7;
/// Peak frequency of the spectrum at M∞ = 0 (eq 4), Hz.
pub const PEAK_FREQUENCY_HZ: f64 = 400.0;
/// ANOPP's log10 D at 170° (see the module docs).
pub const ANOPP_LOG10_D_170: f64 = -0.76;

/// Which combustion directivity table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Directivity {
    /// Table II with 170° = −0.76, as NASA's ANOPP computed (default).
    #[default]
    Anopp,
    /// Table II as published (170° = −0.80).
    Published,
}

/// Turbine transmission loss g_TT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TransmissionLoss {
    /// GE: g_TT = (ΔT_des*)⁻⁴, the design turbine total-temperature drop
    /// re T∞.
    Ge { design_temperature_drop_star: f64 },
    /// Pratt & Whitney (Hultgren 2012): g_TT = 0.8ζ/(1 + ζ)², ζ = ρc at
    /// the turbine exit / ρc at its entrance.
    Pw { impedance_ratio: f64 },
}

impl TransmissionLoss {
    pub fn factor(&self) -> f64 {
        match *self {
            TransmissionLoss::Ge {
                design_temperature_drop_star: d,
            } => d.powi(-4),
            TransmissionLoss::Pw { impedance_ratio: z } => 0.8 * z / ((1.0 + z) * (1.0 + z)),
        }
    }
}

/// Combustor state of one engine at one source time (CNP's outputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombustorState {
    /// ṁ_i* re ρ∞c∞A_e.
    pub mass_flow_star: f64,
    /// p_t,i* re p∞.
    pub total_pressure_star: f64,
    /// T_t,i* re T∞ (combustor entrance).
    pub entrance_temperature_star: f64,
    /// T_t,j* re T∞ (combustor exit).
    pub exit_temperature_star: f64,
    pub loss: TransmissionLoss,
    /// M∞.
    pub aircraft_mach: f64,
}

/// Why a combustor state cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct StateError(pub String);

impl CombustorState {
    /// Checks: finite, positive flow, pressure and temperatures, positive
    /// loss argument, 0 ≤ M∞ < 1.
    pub fn check(&self) -> Result<(), StateError> {
        let pos = [
            ("entrance mass flow ṁ_i*", self.mass_flow_star),
            ("entrance total pressure p_t,i*", self.total_pressure_star),
            (
                "entrance total temperature T_t,i*",
                self.entrance_temperature_star,
            ),
            ("exit total temperature T_t,j*", self.exit_temperature_star),
            (
                match self.loss {
                    TransmissionLoss::Ge { .. } => "design turbine temperature drop ΔT_des*",
                    TransmissionLoss::Pw { .. } => "turbine impedance ratio ζ",
                },
                match self.loss {
                    TransmissionLoss::Ge {
                        design_temperature_drop_star: d,
                    } => d,
                    TransmissionLoss::Pw { impedance_ratio: z } => z,
                },
            ),
        ];
        crate::check_positive_state(&pos, self.aircraft_mach).map_err(StateError)
    }
}

/// Π* re ρ∞c∞³A_e (eq 3), per engine.
pub fn combustion_power_star(s: &CombustorState) -> f64 {
    let rise =
        (s.exit_temperature_star - s.entrance_temperature_star) / s.entrance_temperature_star;
    POWER_CONSTANT
        * s.mass_flow_star
        * rise
        * rise
        * s.total_pressure_star
        * s.total_pressure_star
        * s.loss.factor()
}

struct Tables {
    directivity: Grid,
    /// Table II's values with ANOPP's 170° value.
    directivity_anopp: Vec<f64>,
    spectrum: Grid,
}

fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        let directivity = data_grid!("combustion_directivity.csv", &["theta_deg"], "log10_d");
        let mut directivity_anopp = directivity.values.clone();
        if let Some(i) = directivity.axes[0].iter().position(|&t| t == 170.0) {
            directivity_anopp[i] = ANOPP_LOG10_D_170;
        }
        Tables {
            directivity,
            directivity_anopp,
            spectrum: data_grid!("combustion_spectrum.csv", &["log10_f_over_fp"], "log10_s"),
        }
    })
}

/// log10 D(θ), Table II (linear in θ, degrees).
pub fn log10_directivity(theta_deg: f64, which: Directivity) -> f64 {
    let t = tables();
    let ys = match which {
        Directivity::Anopp => &t.directivity_anopp,
        Directivity::Published => &t.directivity.values,
    };
    interp1(&t.directivity.axes[0], ys, theta_deg)
}

/// log10 S(log10 f/f_p), Table III (linear, held at the ends).
pub fn log10_spectrum(log10_f_over_fp: f64) -> f64 {
    tables().spectrum.at_clamped(&[log10_f_over_fp])
}

/// Range of log10(f/f_p) covered by Table III.
pub fn spectrum_range() -> (f64, f64) {
    let a = &tables().spectrum.axes[0];
    (a[0], a[a.len() - 1])
}

/// ⟨p²⟩* re (ρ∞c∞²)² of one engine at r_s* = r_s/√A_e, polar angle θ
/// (degrees from the inlet axis), at each frequency (Hz) of `freqs_hz`
/// (eq 1). Counts in `*outside` the frequencies whose f/f_p lies outside
/// Table III (level held at the edge).
pub fn combustion_msp_star(
    s: &CombustorState,
    theta_deg: f64,
    freqs_hz: &[f64],
    radius_star: f64,
    which: Directivity,
    outside: &mut usize,
) -> Vec<f64> {
    let pi_star = combustion_power_star(s);
    let doppler = 1.0 - s.aircraft_mach * theta_deg.to_radians().cos();
    let fp = PEAK_FREQUENCY_HZ / doppler;
    let d = 10f64.powf(log10_directivity(theta_deg, which));
    let base =
        pi_star / (4.0 * std::f64::consts::PI * radius_star * radius_star) * d / doppler.powi(4);
    let (lo, hi) = spectrum_range();
    // Table III along its one axis: log10_spectrum's bits without its
    // general corner walk per lookup.
    let spectrum = tables().spectrum.along_last(&[]);
    freqs_hz
        .iter()
        .map(|&f| {
            let x = (f / fp).log10();
            if x < lo || x > hi {
                *outside += 1;
            }
            base * 10f64.powf(spectrum.at(x))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(m: f64) -> CombustorState {
        CombustorState {
            mass_flow_star: 0.1,
            total_pressure_star: 20.0,
            entrance_temperature_star: 2.6,
            exit_temperature_star: 5.6,
            loss: TransmissionLoss::Ge {
                design_temperature_drop_star: 2.7,
            },
            aircraft_mach: m,
        }
    }

    #[test]
    fn tables_read_as_published() {
        assert_eq!(log10_directivity(120.0, Directivity::Published), 0.5);
        assert_eq!(log10_directivity(170.0, Directivity::Published), -0.8);
        assert_eq!(log10_directivity(170.0, Directivity::Anopp), -0.76);
        assert!(
            (log10_directivity(165.0, Directivity::Anopp) - (-0.51 - 0.76) / 2.0).abs() < 1e-12
        );
        assert_eq!(log10_spectrum(0.0), -0.72);
        // Held at the ends outside Table III.
        assert_eq!(log10_spectrum(-3.0), -3.87);
        assert_eq!(log10_spectrum(3.0), -6.2);
    }

    #[test]
    fn table_iii_along_its_axis_is_the_general_lookup() {
        let along = tables().spectrum.along_last(&[]);
        for k in -300..=300 {
            let x = k as f64 * 0.00937;
            assert_eq!(along.at(x).to_bits(), log10_spectrum(x).to_bits(), "{x}");
        }
    }

    #[test]
    fn power_follows_eq_3() {
        let s = state(0.0);
        let expect = 8.85e-7 * 0.1 * (3.0f64 / 2.6).powi(2) * 400.0 / 2.7f64.powi(4);
        assert!((combustion_power_star(&s) / expect - 1.0).abs() < 1e-14);
        // The P&W loss peaks at ζ = 1 with 0.2.
        let pw = TransmissionLoss::Pw {
            impedance_ratio: 1.0,
        };
        assert!((pw.factor() - 0.2).abs() < 1e-15);
    }

    #[test]
    fn static_spectrum_peaks_at_400_hz_and_flight_shifts_it_by_the_doppler_factor() {
        let freqs: Vec<f64> = (17..=40).map(|n| 10f64.powf(n as f64 / 10.0)).collect();
        let mut out = 0;
        let p = combustion_msp_star(&state(0.0), 90.0, &freqs, 0.3, Directivity::Anopp, &mut out);
        let imax = (0..p.len()).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
        assert!((freqs[imax] / 400.0 - 1.0).abs() < 0.03);
        // Sum over bands: Π* A/(4π r²) D · Σ S; at θ = 90° flight changes nothing.
        let q = combustion_msp_star(&state(0.3), 90.0, &freqs, 0.3, Directivity::Anopp, &mut out);
        for (a, b) in p.iter().zip(&q) {
            assert!((a / b - 1.0).abs() < 1e-12);
        }
        // Aft (θ = 150°), M∞ = 0.3: f_p = 400/(1 + 0.3 cos 30°) and the level
        // at the shifted frequency scales by (1 − M cos θ)⁻⁴.
        let th = 150.0f64;
        let dop = 1.0 - 0.3 * th.to_radians().cos();
        let f = [400.0 / dop];
        let a = combustion_msp_star(&state(0.3), th, &f, 0.3, Directivity::Anopp, &mut out)[0];
        let b =
            combustion_msp_star(&state(0.0), th, &[400.0], 0.3, Directivity::Anopp, &mut out)[0];
        assert!((a / b * dop.powi(4) - 1.0).abs() < 1e-12);
        assert_eq!(out, 0);
    }

    #[test]
    fn bad_states_are_refused() {
        let mut s = state(0.0);
        s.mass_flow_star = f64::NAN;
        assert!(s.check().is_err());
        let mut s = state(1.2);
        assert!(s.check().is_err());
        s.aircraft_mach = 0.2;
        s.loss = TransmissionLoss::Ge {
            design_temperature_drop_star: 0.0,
        };
        assert!(s.check().is_err());
    }
}
