//! Ground reflection and attenuation: ANOPP module GRA (theoretical manual
//! section 3.2), plus the ground-effect geometry that the propagation module
//! PRO uses (section 5.1, eqs 15–21).
//!
//! # Model (manual 3.2)
//!
//! The ground-effects factor `G = <p²>_gr / <p²>_ff` (eq 3) of a point source
//! over a locally reacting plane follows the Chien–Soroka theory:
//!
//! * eq (2)/(5): `G = 1 + R² + 2 R C cos(α + kΔr)`, with `R e^{iα}` the
//!   spherical-wave reflection coefficient and `C` the coherence coefficient;
//! * eq (4): `C = exp[−(a k Δr)²]`, `a` the incoherence constant;
//! * eq (6): `R e^{iα} = Γ + (1 − Γ) F(τ)`;
//! * eq (7): plane-wave coefficient `Γ = (cos θ − ν)/(cos θ + ν)`;
//! * eq (8): `F(τ) = 1 − √π τ W(iτ)`;
//! * eq (9): numerical distance `τ = (k r₂ / 2i)^{1/2} (cos θ + ν)`;
//! * eq (10): `W` is the Faddeeva function `w(z) = exp(−z²) erfc(−iz)`
//!   (spec NOTES.md), used on the whole complex plane, see [`faddeeva`];
//! * eq (11): large-|τ| asymptotic form of `F`, see
//!   [`shape_function_asymptotic`];
//! * eq (13): Delany–Bazley admittance
//!   `ν = [1 + (6.86 η)^{−0.75} + i (4.36 η)^{−0.73}]^{−1}`;
//! * eq (14): dimensionless frequency `η = 2πρf/σ`;
//! * eq (15): hard surface (η = 0): `G = 2 + 2C cos(kΔr)`;
//! * eqs (16)–(17): average of the cosine term over a subband
//!   `[f_c/K, K f_c]`, `K = 2^{1/(6 N_b)}`, approximated by
//!   `cos(α + k_c Δr) · sin(ε k_c Δr)/(ε k_c Δr)` with `ε = K − 1`;
//! * eq (18): subband ground-effects factor
//!   `G = 1 + R² + 2 R C cos(α + kΔr) sin(εkΔr)/(εkΔr)`, see
//!   [`ground_factor`] and [`GroundEffect::subband_factor`];
//! * eq (19): its hard-surface form `G = 2 + 2 C cos(kΔr) sin(εkΔr)/(εkΔr)`.
//!
//! θ is the incidence angle of the reflected ray measured from the ground
//! *normal* (θ = 0: vertical incidence, θ = 90°: grazing), so eq (1) reads
//! `Δr ≈ 2h cos θ`.
//!
//! # Time convention and branches
//!
//! Eq (13) puts `+i` in the specific impedance `1/ν`, which is the
//! `exp(−iωt)` convention (a stiffness-like porous ground has positive
//! reactance). Hence `Im ν ≤ 0`, and the reflected wave lags the direct one
//! by `exp(+ikΔr)`, as in eq (2). The square root in eq (9) is the principal
//! one, `(1/2i)^{1/2} = e^{−iπ/4}/√2`, so `τ = e^{−iπ/4} √(kr₂/2) (cos θ + ν)`.
//! With this choice `iτ` is the usual Weyl–van der Pol numerical distance
//! `w = √(ikr₂/2)(cos θ + ν)` and eq (8) is the standard
//! `F = 1 + i√π w w(w)`. For physical input (`cos θ ≥ 0`, `Re ν ≥ 0`,
//! `Im ν ≤ 0`) the argument `iτ` lies in the sector |arg| ≤ π/4, so `w(iτ)`
//! never overflows; `Re τ < 0` (lower-half-plane argument of `w`) is the
//! surface-wave regime, matching the step function `U[−Re τ]` of eq (11).
//! These choices are confirmed in the tests by the limits of NOTES.md and by
//! comparison with the exact integral solution for a locally reacting plane.
//!
//! # Units and inputs (Table I of 3.2; SI throughout)
//!
//! | input | symbol | min | default | max |
//! |---|---|---|---|---|
//! | incoherence constant | a | 0.001 | 0.010 | 0.100 |
//! | speed of sound, m/s | c | 300 | 340.294 | 400 |
//! | lower frequency, Hz | f_ℓ | 13 | 50 | |
//! | upper frequency, Hz | f_u | | 2000 | 4000 |
//! | subbands per 1/3-octave | N_b | 1 | 5 | 9 |
//! | number of ground dips | N_d | 2 | 5 | 10 |
//! | lower distance, m | r_ℓ | 10 | 10 | |
//! | upper distance, km | r_u | | 10 | 10 |
//! | lower incidence angle, deg | θ_ℓ | 0 | 0 | |
//! | upper incidence angle, deg | θ_u | | 89 | 89 |
//! | air density, kg/m³ | ρ | 1.0 | 1.225 | 1.5 |
//! | flow resistance, kg/(s·m³) | σ | 1.0e5 | 2.5e5 | 5.0e5 |
//!
//! These are *recommended* ranges: [`GroundEffect::validate`] rejects only
//! physically meaningless values (and an even N_b), while
//! [`GroundEffect::validate_recommended`] also enforces Table I. The flow
//! resistance σ is in kg/(s·m³) = Pa·s/m²; 1 slug/(s·ft³) = 515.379
//! kg/(s·m³) ([`SLUG_PER_S_FT3_TO_KG_PER_S_M3`]).
//!
//! # Geometry (manual 5.1 eqs 15–18)
//!
//! From the source-to-observer distance r, elevation angle γ of the source
//! seen from the observer, and observer height h:
//! `r₂² = r² + 4h² + 4rh sin γ` (eq 16), `Δr = r₂ − r` (eq 17),
//! `cos θ = (r sin γ + 2h)/r₂` (eq 18); see
//! [`reflection_geometry_from_elevation`]. Eq (19)–(20) give η and
//! `k = 2πf/c` with ρ and c at the observer, and eq (21) multiplies each
//! subband mean-square pressure by G from eq (18).
//!
//! # Departures from the manual (all deliberate, all small)
//!
//! * `F(τ)` is evaluated from the exact Faddeeva function for |τ| < 1000 and
//!   from eq (11) only beyond; the manual switches at |τ| = 10, where eq (11)
//!   truncation error is about 2e-6 in F.
//! * A hard surface (η = 0 or `ν = 0`) gives `R e^{iα} = 1` exactly, so that
//!   grazing incidence over hard ground (where eq 7 is 0/0) is defined.
//! * [`GroundEffect::band_factor`] averages eq (18) over the N_b subbands of
//!   a 1/3-octave band with equal weights (flat spectrum per subband), the
//!   subband centres being those PRO uses (5.1 eq 7, ratio 10^{1/(10 N_b)}).
//! * The table axes for η and kr₂ are geometric (interpolated in ln), not
//!   equally spaced as the manual's frequency and distance ranges, because
//!   kr₂ spans several decades; see [`GroundTableAxes::from_ranges`].

use errorfunctions::ComplexErrorFunctions;
use num_complex::Complex64;
use std::f64::consts::{FRAC_PI_2, PI};
use thiserror::Error;

pub use crate::ground_table::{AxisScale, GroundTable, GroundTableAxes, GroundTableRanges};

/// 1 slug/(s·ft³) expressed in kg/(s·m³).
pub const SLUG_PER_S_FT3_TO_KG_PER_S_M3: f64 = 515.379;

/// |τ| beyond which eq (11) replaces the direct evaluation of eq (8).
const ASYMPTOTIC_TAU: f64 = 1000.0;

/// Errors from invalid ground-effect parameters.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GroundError {
    /// A parameter is physically meaningless (negative, non-finite, ...).
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// A parameter lies outside the recommended range of GRA Table I.
    #[error("{name} = {value} is outside the recommended range [{min}, {max}] of GRA Table I")]
    OutOfRecommendedRange {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Table I minimum.
        min: f64,
        /// Table I maximum.
        max: f64,
    },
    /// A table axis is empty, unsorted or otherwise unusable.
    #[error("invalid table axis {axis}: {reason}")]
    InvalidTableAxis {
        /// Axis name.
        axis: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
}

pub(crate) fn invalid(name: &'static str, value: f64, reason: &'static str) -> GroundError {
    GroundError::InvalidParameter {
        name,
        value,
        reason,
    }
}

pub(crate) fn require_positive(name: &'static str, value: f64) -> Result<(), GroundError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and > 0"))
    }
}

pub(crate) fn require_non_negative(name: &'static str, value: f64) -> Result<(), GroundError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and >= 0"))
    }
}

fn require_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<(), GroundError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(GroundError::OutOfRecommendedRange {
            name,
            value,
            min,
            max,
        })
    }
}

/// Faddeeva function `w(z) = exp(−z²) erfc(−iz)`, the `W` of eq (10),
/// continued analytically to the whole plane (eq 8 needs `Im z < 0` in the
/// surface-wave regime). S. G. Johnson's algorithm via `errorfunctions`.
pub fn faddeeva(z: Complex64) -> Complex64 {
    z.w()
}

/// Dimensionless frequency `η = 2πρf/σ` (3.2 eq 14, 5.1 eq 19).
pub fn dimensionless_frequency(
    frequency_hz: f64,
    air_density_kg_m3: f64,
    flow_resistance_kg_s_m3: f64,
) -> f64 {
    2.0 * PI * air_density_kg_m3 * frequency_hz / flow_resistance_kg_s_m3
}

/// Complex reciprocal without overflow of `|z|²` for huge `|z|`.
fn reciprocal(z: Complex64) -> Complex64 {
    let s = z.re.abs().max(z.im.abs());
    let zs = z / s;
    zs.conj() / (zs.norm_sqr() * s)
}

/// Delany–Bazley specific admittance `ν(η)` (eq 13), `exp(−iωt)`
/// convention so `Im ν ≤ 0`. `η = 0` (infinite flow resistance) gives the
/// hard-surface limit `ν = 0`. `η` must be finite and `≥ 0`.
pub fn delany_bazley_admittance(eta: f64) -> Result<Complex64, GroundError> {
    require_non_negative("eta", eta)?;
    if eta == 0.0 {
        return Ok(Complex64::new(0.0, 0.0));
    }
    let z = Complex64::new(1.0 + (6.86 * eta).powf(-0.75), (4.36 * eta).powf(-0.73));
    Ok(reciprocal(z))
}

/// `|z| == 0` without the `hypot`: |z| is 0 exactly when both parts are
/// (a NaN part gives a NaN or infinite |z|, and false here too).
fn is_zero(z: Complex64) -> bool {
    z.re == 0.0 && z.im == 0.0
}

/// `|τ| >= ASYMPTOTIC_TAU`, with the `hypot` only near the switch: |τ|²
/// (within a few ulps of the square of |τ|) decides outside a factor √2.
fn beyond_asymptotic(tau: Complex64) -> bool {
    let n2 = tau.norm_sqr();
    let a2 = ASYMPTOTIC_TAU * ASYMPTOTIC_TAU;
    if n2 < 0.5 * a2 {
        false
    } else if n2 > 2.0 * a2 {
        true
    } else {
        tau.norm() >= ASYMPTOTIC_TAU
    }
}

/// Plane-wave reflection coefficient `Γ = (cos θ − ν)/(cos θ + ν)` (eq 7).
/// The indeterminate hard-grazing case `cos θ = ν = 0` returns the hard
/// limit 1.
pub fn plane_wave_reflection(cos_theta: f64, admittance: Complex64) -> Complex64 {
    let den = cos_theta + admittance;
    if is_zero(den) {
        return Complex64::new(1.0, 0.0);
    }
    (cos_theta - admittance) / den
}

/// Numerical distance `τ = (k r₂ / 2i)^{1/2} (cos θ + ν)` (eq 9), principal
/// root: `τ = e^{−iπ/4} √(k r₂/2) (cos θ + ν)`.
pub fn numerical_distance(k_r2: f64, cos_theta: f64, admittance: Complex64) -> Complex64 {
    let root = Complex64::from_polar((0.5 * k_r2).sqrt(), -0.25 * PI);
    root * (cos_theta + admittance)
}

/// Spherical-wave shape function `F(τ) = 1 − √π τ W(iτ)` (eq 8).
///
/// Uses the Faddeeva function directly for |τ| < 1000 (more accurate than
/// the manual's switch to eq 11 at |τ| = 10) and eq (11) beyond, where the
/// direct form would lose digits to cancellation.
pub fn shape_function(tau: Complex64) -> Complex64 {
    if beyond_asymptotic(tau) {
        return shape_function_asymptotic(tau);
    }
    let i = Complex64::new(0.0, 1.0);
    1.0 - PI.sqrt() * tau * faddeeva(i * tau)
}

/// Asymptotic shape function of eq (11):
/// `F ≈ −2√π U[−Re τ] τ e^{τ²} + 1/(2τ²) − 3/(2τ²)²`, `U` the unit step
/// (U(0) = 1/2). Valid for large |τ|; F → 0 as |τ| → ∞ off the surface-wave
/// sector.
pub fn shape_function_asymptotic(tau: Complex64) -> Complex64 {
    let t2 = tau * tau;
    let step = if tau.re < 0.0 {
        1.0
    } else if tau.re == 0.0 {
        0.5
    } else {
        0.0
    };
    let surface = if step > 0.0 {
        -2.0 * PI.sqrt() * step * tau * t2.exp()
    } else {
        Complex64::new(0.0, 0.0)
    };
    let two_t2 = 2.0 * t2;
    surface + 1.0 / two_t2 - 3.0 / (two_t2 * two_t2)
}

/// Spherical-wave reflection coefficient `R e^{iα} = Γ + (1 − Γ) F(τ)`
/// (eqs 6–9) for admittance `ν`, `cos θ` and `k r₂`. `ν = 0` gives exactly 1.
pub fn spherical_reflection(cos_theta: f64, admittance: Complex64, k_r2: f64) -> Complex64 {
    if is_zero(admittance) {
        return Complex64::new(1.0, 0.0);
    }
    let gamma = plane_wave_reflection(cos_theta, admittance);
    let tau = numerical_distance(k_r2, cos_theta, admittance);
    gamma + (1.0 - gamma) * shape_function(tau)
}

/// `sin x / x`, with its Taylor series near 0.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// Subband half-width parameter `ε = K − 1`, `K = 2^{1/(6 N_b)}` (eq 17).
pub fn subband_epsilon(subbands: usize) -> f64 {
    2f64.powf(1.0 / (6.0 * subbands as f64)) - 1.0
}

/// `G` from a given reflection coefficient `q = R e^{iα}` (eqs 5 and 18):
/// `1 + R² + 2 C sinc(ε kΔr) Re(q e^{ikΔr})`, floored at 0 against
/// round-off (the exact value is ≥ (1 − R)² ≥ 0).
pub(crate) fn factor_from_reflection(
    q: Complex64,
    k_dr: f64,
    incoherence: f64,
    epsilon: f64,
) -> f64 {
    let coherence = (-(incoherence * k_dr).powi(2)).exp();
    let phase = Complex64::from_polar(1.0, k_dr);
    let g = 1.0 + q.norm_sqr() + 2.0 * coherence * sinc(epsilon * k_dr) * (q * phase).re;
    g.max(0.0)
}

/// Ground-effects factor in the manual's dimensionless variables
/// `G(kΔr, cos θ, η, kr₂)` (eq 18, or eq 5 with `epsilon = 0`).
///
/// * `k_dr` = kΔr ≥ 0, `cos_theta` in [0, 1], `eta` = 2πρf/σ ≥ 0
///   (0 = hard surface, eq 19/15, where `k_r2` is ignored), `k_r2` > 0;
/// * `incoherence` = a ≥ 0; `epsilon` = ε ≥ 0 ([`subband_epsilon`]).
pub fn ground_factor(
    k_dr: f64,
    cos_theta: f64,
    eta: f64,
    k_r2: f64,
    incoherence: f64,
    epsilon: f64,
) -> Result<f64, GroundError> {
    require_non_negative("k_dr", k_dr)?;
    check_cos_theta(cos_theta)?;
    require_non_negative("eta", eta)?;
    require_non_negative("incoherence", incoherence)?;
    require_non_negative("epsilon", epsilon)?;
    if eta == 0.0 {
        return Ok(hard_factor(k_dr, incoherence, epsilon));
    }
    require_positive("k_r2", k_r2)?;
    let q = spherical_reflection(cos_theta, delany_bazley_admittance(eta)?, k_r2);
    Ok(factor_from_reflection(q, k_dr, incoherence, epsilon))
}

/// Eq (19) (eq 15 when ε = 0), evaluated literally.
pub(crate) fn hard_factor(k_dr: f64, incoherence: f64, epsilon: f64) -> f64 {
    let coherence = (-(incoherence * k_dr).powi(2)).exp();
    (2.0 + 2.0 * coherence * k_dr.cos() * sinc(epsilon * k_dr)).max(0.0)
}

pub(crate) fn check_cos_theta(cos_theta: f64) -> Result<(), GroundError> {
    if (0.0..=1.0).contains(&cos_theta) {
        Ok(())
    } else {
        Err(invalid("cos_theta", cos_theta, "must lie in [0, 1]"))
    }
}

/// `cos θ` of an incidence angle in [0, π/2] (tiny round-off beyond π/2 is
/// accepted and clamped so that grazing gives exactly 0).
pub(crate) fn cos_incidence(incidence_angle_rad: f64) -> Result<f64, GroundError> {
    if !(incidence_angle_rad.is_finite()
        && (0.0..=FRAC_PI_2 * (1.0 + 1e-12)).contains(&incidence_angle_rad))
    {
        return Err(invalid(
            "incidence_angle_rad",
            incidence_angle_rad,
            "must lie in [0, pi/2] (measured from the ground normal)",
        ));
    }
    if incidence_angle_rad >= FRAC_PI_2 {
        return Ok(0.0);
    }
    Ok(incidence_angle_rad.cos().clamp(0.0, 1.0))
}

/// Ground surface model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Surface {
    /// Acoustically hard ground: η = 0, ν = 0, R = 1, α = 0 (eqs 15, 19).
    Hard,
    /// Delany–Bazley impedance (eq 13) with specific flow resistance σ in
    /// kg/(s·m³) (Table I: 1e5 to 5e5, default 2.5e5).
    DelanyBazley {
        /// σ, kg/(s·m³) = Pa·s/m².
        flow_resistance_kg_s_m3: f64,
    },
}

/// GRA parameters: surface, incoherence constant a, subbands N_b and the
/// air density at the observer (needed for η, eq 14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundEffect {
    /// Ground surface model.
    pub surface: Surface,
    /// Incoherence constant a (eq 4). Table I: 0.001 to 0.1, default 0.01.
    /// 0 (fully coherent) is accepted by [`GroundEffect::validate`].
    pub incoherence: f64,
    /// Subbands per 1/3-octave band N_b, odd. Table I: 1 to 9, default 5.
    pub subbands: usize,
    /// Air density at the observer ρ, kg/m³. Table I: 1.0 to 1.5, default
    /// 1.225.
    pub air_density_kg_m3: f64,
}

impl Default for GroundEffect {
    /// Table I defaults: Delany–Bazley ground with σ = 2.5e5 kg/(s·m³),
    /// a = 0.01, N_b = 5, ρ = 1.225 kg/m³.
    fn default() -> Self {
        Self {
            surface: Surface::DelanyBazley {
                flow_resistance_kg_s_m3: 2.5e5,
            },
            incoherence: 0.01,
            subbands: 5,
            air_density_kg_m3: 1.225,
        }
    }
}

impl GroundEffect {
    /// Hard ground with the Table I defaults for everything else.
    pub fn hard() -> Self {
        Self {
            surface: Surface::Hard,
            ..Self::default()
        }
    }

    /// Check physical validity: a ≥ 0, N_b odd ≥ 1, ρ > 0, σ > 0, all
    /// finite.
    pub fn validate(&self) -> Result<(), GroundError> {
        require_non_negative("incoherence", self.incoherence)?;
        if self.subbands & 1 == 0 {
            return Err(invalid(
                "subbands",
                self.subbands as f64,
                "must be an odd number >= 1",
            ));
        }
        require_positive("air_density_kg_m3", self.air_density_kg_m3)?;
        if let Surface::DelanyBazley {
            flow_resistance_kg_s_m3,
        } = self.surface
        {
            require_positive("flow_resistance_kg_s_m3", flow_resistance_kg_s_m3)?;
        }
        Ok(())
    }

    /// [`validate`](Self::validate) plus the recommended ranges of Table I.
    pub fn validate_recommended(&self) -> Result<(), GroundError> {
        self.validate()?;
        require_range("incoherence", self.incoherence, 0.001, 0.1)?;
        require_range("subbands", self.subbands as f64, 1.0, 9.0)?;
        require_range("air_density_kg_m3", self.air_density_kg_m3, 1.0, 1.5)?;
        if let Surface::DelanyBazley {
            flow_resistance_kg_s_m3,
        } = self.surface
        {
            require_range(
                "flow_resistance_kg_s_m3",
                flow_resistance_kg_s_m3,
                1.0e5,
                5.0e5,
            )?;
        }
        Ok(())
    }

    /// `ε = 2^{1/(6 N_b)} − 1` (eq 17).
    pub fn epsilon(&self) -> f64 {
        subband_epsilon(self.subbands)
    }

    /// Dimensionless frequency η (eq 14); 0 for a hard surface.
    pub fn eta(&self, frequency_hz: f64) -> Result<f64, GroundError> {
        self.validate()?;
        require_positive("frequency_hz", frequency_hz)?;
        Ok(match self.surface {
            Surface::Hard => 0.0,
            Surface::DelanyBazley {
                flow_resistance_kg_s_m3,
            } => dimensionless_frequency(
                frequency_hz,
                self.air_density_kg_m3,
                flow_resistance_kg_s_m3,
            ),
        })
    }

    /// Specific ground admittance ν (eq 13; 0 for a hard surface).
    pub fn admittance(&self, frequency_hz: f64) -> Result<Complex64, GroundError> {
        delany_bazley_admittance(self.eta(frequency_hz)?)
    }

    /// Spherical-wave reflection coefficient `R e^{iα}` (eqs 6–14) at one
    /// frequency, for image-source-to-observer distance `r_reflected_m`
    /// (r₂), incidence angle θ from the normal (rad, in [0, π/2]) and sound
    /// speed c (m/s).
    pub fn reflection(
        &self,
        frequency_hz: f64,
        r_reflected_m: f64,
        incidence_angle_rad: f64,
        sound_speed_m_s: f64,
    ) -> Result<Complex64, GroundError> {
        let admittance = self.admittance(frequency_hz)?;
        require_positive("r_reflected_m", r_reflected_m)?;
        require_positive("sound_speed_m_s", sound_speed_m_s)?;
        let cos_theta = cos_incidence(incidence_angle_rad)?;
        let k_r2 = 2.0 * PI * frequency_hz / sound_speed_m_s * r_reflected_m;
        Ok(spherical_reflection(cos_theta, admittance, k_r2))
    }

    /// Shared evaluation of eq (5)/(18) with ε given.
    #[allow(clippy::too_many_arguments)]
    fn factor_with_epsilon(
        &self,
        frequency_hz: f64,
        r_direct_m: f64,
        path_difference_m: f64,
        incidence_angle_rad: f64,
        sound_speed_m_s: f64,
        epsilon: f64,
    ) -> Result<f64, GroundError> {
        require_positive("r_direct_m", r_direct_m)?;
        require_non_negative("path_difference_m", path_difference_m)?;
        let r2 = r_direct_m + path_difference_m;
        let q = self.reflection(frequency_hz, r2, incidence_angle_rad, sound_speed_m_s)?;
        let k_dr = 2.0 * PI * frequency_hz / sound_speed_m_s * path_difference_m;
        if self.surface == Surface::Hard {
            return Ok(hard_factor(k_dr, self.incoherence, epsilon));
        }
        Ok(factor_from_reflection(q, k_dr, self.incoherence, epsilon))
    }

    /// Ground-effects factor G at a single frequency (eq 5, no band
    /// averaging). `r_direct_m` = r₁ (m), `path_difference_m` = Δr = r₂ − r₁
    /// (m), θ from the normal (rad), c (m/s).
    pub fn point_factor(
        &self,
        frequency_hz: f64,
        r_direct_m: f64,
        path_difference_m: f64,
        incidence_angle_rad: f64,
        sound_speed_m_s: f64,
    ) -> Result<f64, GroundError> {
        self.factor_with_epsilon(
            frequency_hz,
            r_direct_m,
            path_difference_m,
            incidence_angle_rad,
            sound_speed_m_s,
            0.0,
        )
    }

    /// Subband ground-effects factor, eq (18) (eq 19 for hard ground), at
    /// subband centre frequency `subband_centre_hz`; this is the G that PRO
    /// applies to each subband (5.1 eq 21).
    pub fn subband_factor(
        &self,
        subband_centre_hz: f64,
        r_direct_m: f64,
        path_difference_m: f64,
        incidence_angle_rad: f64,
        sound_speed_m_s: f64,
    ) -> Result<f64, GroundError> {
        self.factor_with_epsilon(
            subband_centre_hz,
            r_direct_m,
            path_difference_m,
            incidence_angle_rad,
            sound_speed_m_s,
            self.epsilon(),
        )
    }

    /// Subband centre frequencies of the 1/3-octave band centred at
    /// `band_centre_hz`: `f_h = w^{h−m−1} f_c`, `w = 10^{1/(10 N_b)}`,
    /// h = 1..N_b (5.1 eqs 5, 7).
    pub fn subband_centres(&self, band_centre_hz: f64) -> Result<Vec<f64>, GroundError> {
        self.validate()?;
        require_positive("band_centre_hz", band_centre_hz)?;
        let nb = self.subbands as i32;
        let m = (nb - 1) / 2;
        let w = 10f64.powf(1.0 / (10.0 * nb as f64));
        Ok((1..=nb)
            .map(|h| band_centre_hz * w.powi(h - m - 1))
            .collect())
    }

    /// Ground-effects factor of a whole 1/3-octave band: the equal-weight
    /// mean of eq (18) over its N_b subbands
    /// ([`subband_centres`](Self::subband_centres)), i.e. what PRO's
    /// eqs 10, 21, 22 give for a
    /// spectrum that is flat per subband. With N_b = 1 this is eq (18) at
    /// the band centre.
    pub fn band_factor(
        &self,
        band_centre_hz: f64,
        r_direct_m: f64,
        path_difference_m: f64,
        incidence_angle_rad: f64,
        sound_speed_m_s: f64,
    ) -> Result<f64, GroundError> {
        let centres = self.subband_centres(band_centre_hz)?;
        let mut sum = 0.0;
        for f in &centres {
            sum += self.subband_factor(
                *f,
                r_direct_m,
                path_difference_m,
                incidence_angle_rad,
                sound_speed_m_s,
            )?;
        }
        Ok(sum / centres.len() as f64)
    }

    /// Subband factor (eq 18) for a [`ReflectionGeometry`].
    pub fn subband_factor_for(
        &self,
        subband_centre_hz: f64,
        geometry: &ReflectionGeometry,
        sound_speed_m_s: f64,
    ) -> Result<f64, GroundError> {
        self.subband_factor(
            subband_centre_hz,
            geometry.r_direct_m,
            geometry.path_difference_m,
            geometry.incidence_angle_rad,
            sound_speed_m_s,
        )
    }
}

/// Direct and ground-reflected ray geometry over a flat ground plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflectionGeometry {
    /// Direct source-to-observer distance r₁ (m).
    pub r_direct_m: f64,
    /// Image-source-to-observer distance r₂ (m).
    pub r_reflected_m: f64,
    /// Δr = r₂ − r₁ ≥ 0 (m), computed without cancellation.
    pub path_difference_m: f64,
    /// Incidence angle θ of the reflected ray from the ground normal (rad).
    pub incidence_angle_rad: f64,
    /// cos θ = (H + h)/r₂.
    pub cos_incidence: f64,
}

/// Geometry from source height H, observer height h (both ≥ 0, m) and
/// horizontal distance d (m): `r₁ = √(d² + (H−h)²)`, `r₂ = √(d² + (H+h)²)`,
/// `Δr = 4Hh/(r₁ + r₂)`, `cos θ = (H+h)/r₂`. Source and observer must not
/// coincide.
pub fn reflection_geometry(
    source_height_m: f64,
    observer_height_m: f64,
    horizontal_distance_m: f64,
) -> Result<ReflectionGeometry, GroundError> {
    require_non_negative("source_height_m", source_height_m)?;
    require_non_negative("observer_height_m", observer_height_m)?;
    require_non_negative("horizontal_distance_m", horizontal_distance_m)?;
    let (big_h, h, d) = (source_height_m, observer_height_m, horizontal_distance_m);
    let r1 = d.hypot(big_h - h);
    if r1 == 0.0 {
        return Err(invalid(
            "horizontal_distance_m",
            d,
            "source and observer coincide",
        ));
    }
    let sum = big_h + h;
    let r2 = d.hypot(sum);
    Ok(ReflectionGeometry {
        r_direct_m: r1,
        r_reflected_m: r2,
        path_difference_m: 4.0 * big_h * h / (r1 + r2),
        incidence_angle_rad: d.atan2(sum),
        cos_incidence: sum / r2,
    })
}

/// Geometry as PRO computes it (5.1 eqs 15–18) from the source-to-observer
/// distance r (m, > 0), the elevation angle γ of the source above the
/// observer's horizontal (rad, in [−π/2, π/2]) and the observer height h
/// (m, ≥ 0). The source height `h + r sin γ` must be ≥ 0.
pub fn reflection_geometry_from_elevation(
    distance_m: f64,
    elevation_rad: f64,
    observer_height_m: f64,
) -> Result<ReflectionGeometry, GroundError> {
    require_positive("distance_m", distance_m)?;
    require_non_negative("observer_height_m", observer_height_m)?;
    if !(elevation_rad.is_finite() && elevation_rad.abs() <= FRAC_PI_2) {
        return Err(invalid(
            "elevation_rad",
            elevation_rad,
            "must lie in [-pi/2, pi/2]",
        ));
    }
    let (r, h) = (distance_m, observer_height_m);
    let (sin_g, cos_g) = elevation_rad.sin_cos();
    if h + r * sin_g < -1e-12 * r {
        return Err(invalid(
            "elevation_rad",
            elevation_rad,
            "puts the source below the ground",
        ));
    }
    // Eq (16); Δr (eq 17) in the cancellation-free form (r₂² − r²)/(r₂ + r).
    let excess = (4.0 * h * h + 4.0 * r * h * sin_g).max(0.0);
    let r2 = (r * r + excess).sqrt();
    let vertical = (r * sin_g + 2.0 * h).max(0.0);
    Ok(ReflectionGeometry {
        r_direct_m: r,
        r_reflected_m: r2,
        path_difference_m: excess / (r2 + r),
        incidence_angle_rad: (r * cos_g).max(0.0).atan2(vertical),
        cos_incidence: (vertical / r2).min(1.0), // eq (18)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `hypot`-free tests decide as |z| itself does, at the switch and
    /// for zeros, NaN, infinities and overflowing |τ|².
    #[test]
    fn norm_tests_decide_as_the_norm() {
        let nan = f64::NAN;
        let inf = f64::INFINITY;
        for z in [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, 1e-310),
            (nan, 0.0),
            (inf, nan),
            (1.0, -2.0),
        ] {
            let z = Complex64::new(z.0, z.1);
            assert_eq!(is_zero(z), z.norm() == 0.0, "{z}");
        }
        let a = ASYMPTOTIC_TAU;
        let on = a / 2f64.sqrt();
        for z in [
            (a, 0.0),
            (a * (1.0 - 1e-16), 0.0),
            (on, on),
            (on * (1.0 - 1e-15), on),
            (0.7 * a, 0.7 * a),
            (1.5 * a, 0.1),
            (1e200, 1e200),
            (nan, 1.0),
            (inf, 0.0),
            (3.0, 4.0),
        ] {
            let z = Complex64::new(z.0, z.1);
            assert_eq!(beyond_asymptotic(z), z.norm() >= a, "{z}");
        }
    }

    #[test]
    fn sinc_is_continuous_at_threshold() {
        let x = 1e-4;
        assert!((sinc(x) - x.sin() / x).abs() < 1e-15);
        assert_eq!(sinc(0.0), 1.0);
    }

    #[test]
    fn reciprocal_handles_huge_values() {
        let v = reciprocal(Complex64::new(1e200, 2e200));
        let expect = Complex64::new(1.0, -2.0) / 5.0 * 1e-200;
        assert!((v - expect).norm() <= 1e-14 * expect.norm());
    }

    #[test]
    fn validate_rejects_even_subbands_and_bad_sigma() {
        let mut g = GroundEffect {
            subbands: 4,
            ..GroundEffect::default()
        };
        assert!(g.validate().is_err());
        g.subbands = 5;
        assert!(g.validate_recommended().is_ok());
        g.surface = Surface::DelanyBazley {
            flow_resistance_kg_s_m3: -1.0,
        };
        assert!(g.validate().is_err());
        g.surface = Surface::DelanyBazley {
            flow_resistance_kg_s_m3: 1e7,
        };
        assert!(g.validate().is_ok());
        assert!(matches!(
            g.validate_recommended(),
            Err(GroundError::OutOfRecommendedRange { .. })
        ));
    }
}
