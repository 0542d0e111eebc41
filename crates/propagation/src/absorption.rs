//! Atmospheric absorption (ANOPP theoretical manual, section 3.1, module ABS).
//!
//! The absorption coefficient α is the sum of four terms, eq (2):
//! classical, rotational, oxygen vibrational and nitrogen vibrational. Three
//! methods are offered ([`AbsorptionMethod`]):
//!
//! * `ansi-s1.26-1978` (default): the manual's equations. Relaxation
//!   frequencies by the dimensionless eqs (5) and (6); classical plus
//!   rotational by eq (10) in the corrected form of `spec/NOTES.md`,
//!   (6.207e-9)(f/c_r)(T*)^½(f/p*); vibrational terms by eqs (11) and (12).
//!   The dimensional eqs (3), (4) are available through
//!   [`relaxation_frequencies_dimensional`]. Eq (7) combines classical and
//!   rotational, so the whole of eq (10) is reported in
//!   [`AbsorptionComponents::classical`] and `rotational` is zero.
//! * `iso-9613-1`: ISO 9613-1:1993 (= ANSI S1.26-1995, the pure-tone basis of
//!   SAE ARP 5534), eqs (3)-(5) of the standard. Again classical and
//!   rotational are one term (in `classical`).
//! * `sae-arp-866a`: SAE ARP 866A (1975), as ISO 3891:1978 Annex A prints it:
//!   `α = 10^(2.05 lg(f0/1000) + 1.1394e-3 θ − 1.916984) +
//!   η(δ) 10^(lg f0 + 8.42994e-3 θ − 2.755624)` dB/100 m, with
//!   `δ = (1010/f0)^½ 10^(lg RH − 1.328924 + 3.179768e-2 θ −
//!   2.173716e-4 θ² + 1.7496e-6 θ³)`, θ in °C. η(δ) is the ARP's Table 1, read by
//!   three-point quadratic interpolation ([`arp866a_eta`]).
//!   The first term goes to `classical`, the molecular term to `oxygen`
//!   (ARP 866A does not split it); `rotational` and `nitrogen` are zero.
//!   Bands above 4 kHz are evaluated at the ARP's lower band-edge frequency
//!   f0 (5000 → 4500, 6300 → 5600, 8000 → 7100, 10000 → 9000 Hz; other bands
//!   above 4 kHz at their exact lower edge). RH is obtained from the absolute
//!   humidity by inverting ATM eq (17) (manual 2.1), the relation anopp used
//!   to produce h, so a relative humidity put into ATM comes back unchanged.
//!   Pressure does not enter ARP 866A except through that conversion.
//!
//! This is the method of ANOPP's absorption table in the STCA validation
//! case (see the integration tests): it reproduces it to 0.31 % (bands
//! 50 Hz..10 kHz, 0..3000 ft, as a ground-to-altitude average).
//!
//! Inputs everywhere: frequency f in Hz, temperature T in K, pressure p in
//! Pa, absolute humidity h in percent mole fraction (ATM eq 17; 1.178 % at
//! 70 % RH and standard sea level). Constants of Table I and II: T_r =
//! 288.15 K, p_r = 101325 Pa, c_r = 340.294 m/s. Outputs are in dB/m; nepers
//! are converted with 20/ln 10 = 8.6859 (the manual rounds to 8.69).
//!
//! The manual gives no validity range for ABS. The standards state theirs:
//! ISO 9613-1 for −20..50 °C, 10..100 % RH, p < 200 kPa, 50 Hz..10 kHz (with
//! looser accuracy outside); ARP 866A for −10..40 °C and the 1/3-octave bands
//! 50 Hz..10 kHz. Inputs outside those ranges are computed, not refused; only
//! physically meaningless inputs (non-finite, f ≤ 0, T ≤ 0, p ≤ 0, h < 0)
//! return [`AbsorptionError`].
//!
//! [`path_average`] implements eq (15): the average from the ground (first)
//! altitude to each altitude, integrated by the trapezoidal rule, which is
//! exact for a profile linear between the given altitudes. The manual
//! writes the average in the dimensionless altitude y; y is proportional to
//! H − H_1 (eq 14), so averaging over metres gives the same result.

/// Sea-level reference temperature T_r, K (manual 3.1 Table I).
pub const T_R: f64 = 288.15;
/// Sea-level reference pressure p_r, Pa.
pub const P_R: f64 = 101_325.0;
/// Sea-level reference speed of sound c_r, m/s (manual 3.1 Table I).
pub const C_R: f64 = 340.294;
/// Decibels per neper, 20/ln 10.
pub const DB_PER_NEPER: f64 = 8.685_889_638_065_037;

/// Errors for inputs that have no physical meaning.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AbsorptionError {
    /// An input was NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite {
        /// Name of the input.
        name: &'static str,
        /// Value given.
        value: f64,
    },
    /// Frequency, temperature or pressure not strictly positive.
    #[error("{name} must be > 0, got {value}")]
    NotPositive {
        /// Name of the input.
        name: &'static str,
        /// Value given.
        value: f64,
    },
    /// Negative humidity.
    #[error("humidity must be >= 0 % mole fraction, got {0}")]
    NegativeHumidity(f64),
    /// The method has no relaxation frequencies (ARP 866A).
    #[error("method {0} defines no relaxation frequencies")]
    NoRelaxationFrequencies(&'static str),
    /// Altitude and value slices of different lengths.
    #[error("{altitudes} altitudes but {values} values")]
    LengthMismatch {
        /// Number of altitudes.
        altitudes: usize,
        /// Number of values.
        values: usize,
    },
    /// Empty profile.
    #[error("profile is empty")]
    EmptyProfile,
    /// Altitudes not strictly increasing.
    #[error("altitudes must be strictly increasing (index {0})")]
    NotIncreasing(usize),
}

/// Absorption model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AbsorptionMethod {
    /// Manual 3.1 eqs (5), (6), (10)-(12) (ANSI S1.26-1978, Sutherland 1975).
    #[default]
    AnsiS126_1978,
    /// ISO 9613-1:1993 / ANSI S1.26-1995.
    Iso9613_1,
    /// SAE ARP 866A (1975).
    SaeArp866a,
}

impl AbsorptionMethod {
    /// All methods, default first.
    pub const ALL: [Self; 3] = [Self::AnsiS126_1978, Self::Iso9613_1, Self::SaeArp866a];

    /// Stable name used in input files.
    pub fn name(&self) -> &'static str {
        match self {
            Self::AnsiS126_1978 => "ansi-s1.26-1978",
            Self::Iso9613_1 => "iso-9613-1",
            Self::SaeArp866a => "sae-arp-866a",
        }
    }

    /// Inverse of [`name`](Self::name); case-insensitive.
    pub fn from_name(s: &str) -> Option<Self> {
        let s = s.trim();
        Self::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
    }
}

impl std::fmt::Display for AbsorptionMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The four terms of eq (2), dB/m. See the module doc for how each method
/// fills them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AbsorptionComponents {
    /// Classical (thermal and viscous) loss; for methods that combine them,
    /// classical plus rotational.
    pub classical: f64,
    /// Rotational relaxation (zero where combined with `classical`).
    pub rotational: f64,
    /// Oxygen vibrational relaxation (ARP 866A: its whole molecular term).
    pub oxygen: f64,
    /// Nitrogen vibrational relaxation.
    pub nitrogen: f64,
}

impl AbsorptionComponents {
    /// Total α, dB/m (eq 2).
    pub fn total(&self) -> f64 {
        self.classical + self.rotational + self.oxygen + self.nitrogen
    }
}

/// Relaxation frequencies, Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxationFrequencies {
    /// Oxygen, f_rl,o (manual) or f_rO (ISO).
    pub oxygen_hz: f64,
    /// Nitrogen, f_rl,n (manual) or f_rN (ISO).
    pub nitrogen_hz: f64,
}

fn finite(name: &'static str, value: f64) -> Result<f64, AbsorptionError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AbsorptionError::NonFinite { name, value })
    }
}

fn positive(name: &'static str, value: f64) -> Result<f64, AbsorptionError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(AbsorptionError::NotPositive { name, value })
    }
}

fn check_state(
    temperature_k: f64,
    pressure_pa: f64,
    humidity_pct_mole: f64,
) -> Result<(), AbsorptionError> {
    positive("temperature", temperature_k)?;
    positive("pressure", pressure_pa)?;
    finite("humidity", humidity_pct_mole)?;
    if humidity_pct_mole < 0.0 {
        return Err(AbsorptionError::NegativeHumidity(humidity_pct_mole));
    }
    Ok(())
}

/// Relaxation frequencies used by `method`.
///
/// ANSI S1.26-1978: the manual's dimensionless eqs (5) and (6), which ABS
/// uses. ISO 9613-1: its eqs (3) and (4). ARP 866A has none and returns
/// [`AbsorptionError::NoRelaxationFrequencies`].
pub fn relaxation_frequencies(
    method: AbsorptionMethod,
    temperature_k: f64,
    pressure_pa: f64,
    humidity_pct_mole: f64,
) -> Result<RelaxationFrequencies, AbsorptionError> {
    check_state(temperature_k, pressure_pa, humidity_pct_mole)?;
    let h = humidity_pct_mole;
    match method {
        AbsorptionMethod::AnsiS126_1978 => {
            let ts = temperature_k / T_R;
            let ps = pressure_pa / P_R;
            Ok(RelaxationFrequencies {
                // eq (5)
                nitrogen_hz: ps / ts.sqrt()
                    * (9.08 + 340.65 * h * (-6.178 * (ts.powf(-1.0 / 3.0) - 1.0)).exp()),
                oxygen_hz: oxygen_relaxation_hz(ps, h),
            })
        }
        AbsorptionMethod::Iso9613_1 => {
            let tt = temperature_k / 293.15;
            let ps = pressure_pa / P_R;
            Ok(RelaxationFrequencies {
                oxygen_hz: ps * (24.0 + 4.04e4 * h * (0.02 + h) / (0.391 + h)),
                nitrogen_hz: ps
                    * tt.powf(-0.5)
                    * (9.0 + 280.0 * h * (-4.170 * (tt.powf(-1.0 / 3.0) - 1.0)).exp()),
            })
        }
        AbsorptionMethod::SaeArp866a => Err(AbsorptionError::NoRelaxationFrequencies(
            AbsorptionMethod::SaeArp866a.name(),
        )),
    }
}

/// The oxygen relaxation frequency of the manual's eqs (4) and (6), one
/// formula (`ps` = p/p_r, `h` in percent mole).
fn oxygen_relaxation_hz(ps: f64, h: f64) -> f64 {
    ps * (24.0 + 44100.0 * h * (0.05 + h) / (0.391 + h))
}

/// The manual's dimensional eqs (3) and (4). They differ from eqs (5), (6)
/// by the rounding of the rewritten constants (about 0.04 % for nitrogen).
pub fn relaxation_frequencies_dimensional(
    temperature_k: f64,
    pressure_pa: f64,
    humidity_pct_mole: f64,
) -> Result<RelaxationFrequencies, AbsorptionError> {
    check_state(temperature_k, pressure_pa, humidity_pct_mole)?;
    let h = humidity_pct_mole;
    let ps = pressure_pa / P_R;
    let r = 293.15 / temperature_k;
    Ok(RelaxationFrequencies {
        nitrogen_hz: ps * r.sqrt() * (9.0 + 350.0 * h * (-6.142 * (r.cbrt() - 1.0)).exp()),
        oxygen_hz: oxygen_relaxation_hz(ps, h),
    })
}

/// The four terms of eq (2) in dB/m at one state and frequency.
pub fn absorption_components(
    method: AbsorptionMethod,
    frequency_hz: f64,
    temperature_k: f64,
    pressure_pa: f64,
    humidity_pct_mole: f64,
) -> Result<AbsorptionComponents, AbsorptionError> {
    let f = positive("frequency", frequency_hz)?;
    check_state(temperature_k, pressure_pa, humidity_pct_mole)?;
    Ok(match method {
        AbsorptionMethod::AnsiS126_1978 => ansi(f, temperature_k, pressure_pa, humidity_pct_mole),
        AbsorptionMethod::Iso9613_1 => iso(f, temperature_k, pressure_pa, humidity_pct_mole),
        AbsorptionMethod::SaeArp866a => {
            let rh =
                relative_humidity_from_mole_fraction(humidity_pct_mole, temperature_k, pressure_pa);
            arp866a(f, temperature_k - 273.15, rh)
        }
    })
}

/// Total α = eq (2), dB/m.
pub fn absorption_db_per_m(
    method: AbsorptionMethod,
    frequency_hz: f64,
    temperature_k: f64,
    pressure_pa: f64,
    humidity_pct_mole: f64,
) -> Result<f64, AbsorptionError> {
    absorption_components(
        method,
        frequency_hz,
        temperature_k,
        pressure_pa,
        humidity_pct_mole,
    )
    .map(|c| c.total())
}

/// Dimensionless coefficient of eq (13), μ = α c_r / f in nepers, from α in
/// dB/m. This is the quantity the ABS table holds.
pub fn dimensionless_coefficient(db_per_m: f64, frequency_hz: f64) -> f64 {
    db_per_m / DB_PER_NEPER * C_R / frequency_hz
}

/// Saturation factor of ATM eq (17): 10^(8.4256 − 10.1995/T* − 4.922 lg T*).
fn atm_saturation_factor(temperature_k: f64) -> f64 {
    let ts = temperature_k / T_R;
    10f64.powf(8.4256 - 10.1995 / ts - 4.922 * ts.log10())
}

/// ATM eq (17): absolute humidity (% mole) from relative humidity (%).
pub fn mole_fraction_from_relative_humidity(
    relative_humidity_pct: f64,
    temperature_k: f64,
    pressure_pa: f64,
) -> f64 {
    relative_humidity_pct / (pressure_pa / P_R) * atm_saturation_factor(temperature_k)
}

/// Inverse of ATM eq (17): relative humidity (%) from absolute humidity.
pub fn relative_humidity_from_mole_fraction(
    humidity_pct_mole: f64,
    temperature_k: f64,
    pressure_pa: f64,
) -> f64 {
    humidity_pct_mole * (pressure_pa / P_R) / atm_saturation_factor(temperature_k)
}

/// Manual eqs (5), (6), (10)-(12), in dB/m.
fn ansi(f: f64, t: f64, p: f64, h: f64) -> AbsorptionComponents {
    let ts = t / T_R;
    let ps = p / P_R;
    let fr = relaxation_frequencies(AbsorptionMethod::AnsiS126_1978, t, p, h)
        .expect("state already checked");
    let fc = f / C_R;
    let relax = |frl: f64| 2.0 * f * frl / (f * f + frl * frl);
    // eq (10), NOTES form
    let cl = 6.207e-9 * fc * ts.sqrt() * (f / ps);
    // eq (11)
    let ox = 9.555e-4 * fc * ts.powf(-2.5) * (7.771 * (ts - 1.0) / ts).exp() * relax(fr.oxygen_hz);
    // eq (12)
    let ni =
        1.683e-4 * fc * ts.powf(-2.5) * (11.633 * (ts - 1.0) / ts).exp() * relax(fr.nitrogen_hz);
    AbsorptionComponents {
        classical: cl * DB_PER_NEPER,
        rotational: 0.0,
        oxygen: ox * DB_PER_NEPER,
        nitrogen: ni * DB_PER_NEPER,
    }
}

/// ISO 9613-1:1993 eq (5), in dB/m (the standard's own 8.686).
fn iso(f: f64, t: f64, p: f64, h: f64) -> AbsorptionComponents {
    let fr = relaxation_frequencies(AbsorptionMethod::Iso9613_1, t, p, h)
        .expect("state already checked");
    let tt = t / 293.15;
    let f2 = f * f;
    let k = 8.686 * f2;
    AbsorptionComponents {
        classical: k * 1.84e-11 * (P_R / p) * tt.sqrt(),
        rotational: 0.0,
        oxygen: k * tt.powf(-2.5) * 0.01275 * (-2239.1 / t).exp()
            / (fr.oxygen_hz + f2 / fr.oxygen_hz),
        nitrogen: k * tt.powf(-2.5) * 0.1068 * (-3352.0 / t).exp()
            / (fr.nitrogen_hz + f2 / fr.nitrogen_hz),
    }
}

/// SAE ARP 866A Table 1: δ and η(δ).
const ARP866A_DELTA: [f64; 29] = [
    0.0, 0.25, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.5, 1.7, 2.0, 2.3, 2.5, 2.8, 3.0, 3.3,
    3.6, 4.15, 4.45, 4.8, 5.25, 5.7, 6.05, 6.5, 7.0, 10.0,
];
const ARP866A_ETA: [f64; 29] = [
    0.0, 0.315, 0.7, 0.84, 0.93, 0.975, 0.996, 1.0, 0.97, 0.9, 0.84, 0.75, 0.67, 0.57, 0.495, 0.45,
    0.4, 0.37, 0.33, 0.30, 0.26, 0.245, 0.23, 0.22, 0.21, 0.205, 0.2, 0.2, 0.2,
];

/// η(δ) of ARP 866A Table 1.
///
/// The ARP asks for "a form of quadratic interpolation" without fixing it.
/// This is the parabola through the entry at or below δ, the one before it
/// and the one after (δ in [2.3, 2.5) reads 2.0, 2.3, 2.5), held at 0.200
/// from δ = 6.5 on, where the table is flat. That reading reproduces every
/// cell of ISO 3891:1978 Table 10; linear interpolation misses 11 of 264.
pub fn arp866a_eta(delta: f64) -> f64 {
    if delta <= 0.0 || delta.is_nan() {
        return 0.0;
    }
    if delta >= 6.5 {
        return 0.2;
    }
    anopp_core::grid::quadratic(&ARP866A_DELTA, &ARP866A_ETA, delta)
}

/// ARP 866A Table 2: frequency f0 at which a band is evaluated.
///
/// Up to the 4 kHz band (f < 4000·2^(1/6)) f itself; above, the band's lower
/// edge, with the ARP's rounded values for the 5, 6.3, 8 and 10 kHz bands.
pub fn arp866a_evaluation_frequency(frequency_hz: f64) -> f64 {
    let upper_edge_4k = 4000.0 * 2f64.powf(1.0 / 6.0);
    if frequency_hz < upper_edge_4k {
        return frequency_hz;
    }
    let band = (10.0 * frequency_hz.log10()).round() as i32;
    match band {
        37 => 4500.0,
        38 => 5600.0,
        39 => 7100.0,
        40 => 9000.0,
        n => 10f64.powf((f64::from(n) - 0.5) / 10.0),
    }
}

/// ARP 866A at temperature θ (°C) and relative humidity RH (%), dB/m.
fn arp866a(f: f64, theta: f64, rh: f64) -> AbsorptionComponents {
    let f0 = arp866a_evaluation_frequency(f);
    let classical = 10f64.powf(2.05 * (f0 / 1000.0).log10() + 1.1394e-3 * theta - 1.916984);
    let molecular_max = 10f64.powf(f0.log10() + 8.42994e-3 * theta - 2.755624);
    let eta = if rh > 0.0 {
        let b = -1.328924 + 3.179768e-2 * theta - 2.173716e-4 * theta * theta
            + 1.7496e-6 * theta * theta * theta;
        arp866a_eta((1010.0 / f0).sqrt() * rh * 10f64.powf(b))
    } else {
        0.0
    };
    // dB/100 m -> dB/m
    AbsorptionComponents {
        classical: classical / 100.0,
        rotational: 0.0,
        oxygen: eta * molecular_max / 100.0,
        nitrogen: 0.0,
    }
}

/// Eq (15): average of a local coefficient from the first (ground) altitude
/// to each altitude. `local_db_per_m[j]` is the value at `altitudes_m[j]`;
/// the profile is taken linear between points (trapezoidal rule). The first
/// entry is the point value. Any unit works for both slices; the average has
/// the unit of the values.
pub fn path_average(
    altitudes_m: &[f64],
    local_db_per_m: &[f64],
) -> Result<Vec<f64>, AbsorptionError> {
    if altitudes_m.len() != local_db_per_m.len() {
        return Err(AbsorptionError::LengthMismatch {
            altitudes: altitudes_m.len(),
            values: local_db_per_m.len(),
        });
    }
    if altitudes_m.is_empty() {
        return Err(AbsorptionError::EmptyProfile);
    }
    for (&z, &a) in altitudes_m.iter().zip(local_db_per_m) {
        finite("altitude", z)?;
        finite("absorption", a)?;
    }
    let z0 = altitudes_m[0];
    let mut out = Vec::with_capacity(altitudes_m.len());
    out.push(local_db_per_m[0]);
    let mut integral = 0.0;
    for j in 1..altitudes_m.len() {
        let dz = altitudes_m[j] - altitudes_m[j - 1];
        if dz <= 0.0 {
            return Err(AbsorptionError::NotIncreasing(j));
        }
        integral += 0.5 * dz * (local_db_per_m[j] + local_db_per_m[j - 1]);
        out.push(integral / (altitudes_m[j] - z0));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in AbsorptionMethod::ALL {
            assert_eq!(AbsorptionMethod::from_name(m.name()), Some(m));
        }
        assert_eq!(AbsorptionMethod::from_name("bogus"), None);
        assert_eq!(AbsorptionMethod::default(), AbsorptionMethod::AnsiS126_1978);
    }

    #[test]
    fn eta_table_nodes_and_tail() {
        for (d, e) in ARP866A_DELTA.iter().zip(ARP866A_ETA) {
            assert!((arp866a_eta(*d) - e).abs() < 1e-15);
        }
        assert_eq!(arp866a_eta(50.0), 0.2);
        assert_eq!(arp866a_eta(6.7), 0.2);
        assert_eq!(arp866a_eta(-1.0), 0.0);
        // Parabola through (2.0, 0.57), (2.3, 0.495), (2.5, 0.45) at 2.4.
        let l = |x: f64, a: f64, b: f64, c: f64| (x - b) * (x - c) / ((a - b) * (a - c));
        let expect = 0.57 * l(2.4, 2.0, 2.3, 2.5)
            + 0.495 * l(2.4, 2.3, 2.0, 2.5)
            + 0.45 * l(2.4, 2.5, 2.0, 2.3);
        assert!((arp866a_eta(2.4) - expect).abs() < 1e-14);
    }

    #[test]
    fn evaluation_frequencies() {
        assert_eq!(arp866a_evaluation_frequency(4000.0), 4000.0);
        assert_eq!(arp866a_evaluation_frequency(3981.07), 3981.07);
        assert_eq!(arp866a_evaluation_frequency(5011.87), 4500.0);
        assert_eq!(arp866a_evaluation_frequency(5000.0), 4500.0);
        assert_eq!(arp866a_evaluation_frequency(10000.0), 9000.0);
        let e = arp866a_evaluation_frequency(12500.0);
        assert!((e - 11220.18).abs() < 0.01, "{e}");
    }

    #[test]
    fn atm_eq17_round_trip_and_manual_value() {
        // Manual 2.1: 1.178 % at 70 % RH and standard conditions.
        let h = mole_fraction_from_relative_humidity(70.0, T_R, P_R);
        assert!((h - 1.178).abs() < 5e-4, "{h}");
        let rh = relative_humidity_from_mole_fraction(h, T_R, P_R);
        assert!((rh - 70.0).abs() < 1e-12);
    }
}
