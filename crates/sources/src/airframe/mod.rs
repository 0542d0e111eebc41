//! Airframe noise after Fink (manual 8.8; FAA-RD-77-29, written for ANOPP):
//! trailing edges of the wing and the tails, leading-edge slats,
//! trailing-edge flaps and the landing gear, each as plain functions of the
//! flight state and the geometry.
//!
//! Every component has the form of eq (1), in ANOPP's nondimensional
//! variables (r_s* = r_s/b_w, Π* re ρ∞c∞³b_w², ⟨p²⟩* re (ρ∞c∞²)²):
//!
//! ⟨p²⟩* = Π* D(θ, φ) F(S) / (4π r_s*² (1 − M∞ cos θ)⁴)
//!
//! θ is the polar angle from the flight direction (wind axes, 0° forward;
//! manual 1), φ the azimuth about it, 0° straight below the aircraft (GEO
//! eq 27). Which GEO axes index the table is PRO's `source_system`: NASA's
//! STCA run evidently used the body axes, as for its engines (propagated
//! so, these spectra give ANOPP's tabulated airframe EPNL to 0.05 EPNdB;
//! in the wind axes 0.4–0.5 EPNdB more: README, tests/components.rs).
//! Constants and forms are those of `shared/spec/source-noise-methods.md`
//! §8.8 (Part 2 itself is not public; its equations reach us through pyNA,
//! MIT-LAE, whose authors cite Part 2 equation by equation):
//!
//! | component | Π* | D | F(S) |
//! |---|---|---|---|
//! | trailing edge (eqs 5–12) | K M⁵ δ* (b/b_w)², K = 7.075e-6 clean, 4.464e-5 not clean | 4 cos²φ cos²(θ/2); vertical tail 4 sin²φ cos²(θ/2) | a (10S)⁴ ((10S)^p + 0.5)⁻⁴, S = f δ* b (1 − M cos θ)/(M c) |
//! | slat (eqs 4, 13) | 4.464e-5 M⁵ δ_w* (twice) | as the wing | 0.613 (10S)⁴((10S)^1.5+0.5)⁻⁴ + 0.613 (2.19S)⁴((2.19S)^1.5+0.5)⁻⁴ |
//! | flap (eqs 14–19) | 2.787e-4 (1–2 slots), 3.509e-4 (3 slots) × M⁶ (S_f/b_w²) sin²δ_f | 3 (sin δ_f cos θ + cos δ_f sin θ cos φ)² | piecewise in S = f (S_f/b_f)(1 − M cos θ)/(M c) |
//! | gear (eqs 20–29) | wheels 4.349e-4 (1–2 wheels) or 3.414e-4 (4) × M⁶ n_w (d/b_w)²; strut 2.753e-4 M⁶ (d/b_w)² (l/d) | wheels 1.5 sin²θ, strut 3 sin²θ sin²φ | wheels 13.59 S²(12.5+S²)^−2.25 or 0.0577 S²(1+0.25S²)^−1.5; strut 5.32 S²(30+S⁸)⁻¹ or 1.28 S³(1.06+S²)⁻³, S = f d (1 − M cos θ)/(M c) |
//!
//! with δ* = 0.37 (S/b²)(ρ∞ M∞ c∞ S/(μ∞ b))^−0.2 the turbulent boundary-layer
//! thickness at the trailing edge re b (eq 5).
//!
//! # The trailing-edge spectrum: ANOPP's pairing (departure from Fink)
//! Fink's report pairs 0.613 with the exponent 1.5 (conventional wing,
//! band sum 0.998) and 0.485 with 1.35 (delta wing, band sum 1.007). NASA's
//! ANOPP pairs them the other way: the **delta wing** spectrum is
//! 0.613 (10S)⁴((10S)^1.35 + 0.5)⁻⁴ (band sum 1.273) and the
//! **conventional** one 0.485 (10S)⁴((10S)^1.5 + 0.5)⁻⁴ (band sum 0.790):
//! with that pairing pyNA reproduces ANOPP's own STCA airframe spectra
//! (delta wing) to 0.06 dB RMS (spec §8.8). This module follows ANOPP, so
//! these two spectra are **not normalised to 1** (+1.05 dB and −1.02 dB of
//! acoustic power against a normalised spectrum). Likewise after ANOPP (as
//! pyNA has it, and as the STCA check covers): the horizontal tail always
//! takes the conventional spectrum; the vertical tail takes the wing's
//! (pyNA gives a conventional vertical tail 0.485 with 1.35, which looks
//! like a slip and which no ANOPP result here checks: not followed).
//! (The band sums quoted are the spec's, per base-2 third octave: the
//! integral over ln S divided by ln 2/3; over the base-10 bands the module
//! evaluates they are 0.34 % higher. The tests check both by closed forms.)
//!
//! # The strut constant
//! pyNA's code has 2.753e-4 for the strut power, its documentation
//! 2.735e-4 (spec §8.8, unverified which Part 2 prints). The difference is
//! 0.03 dB of strut noise. 2.753e-4 is used: it is the value behind pyNA's
//! agreement with ANOPP, and an earlier code written independently of
//! pyNA (TU Delft student project daansnijders/DSE-23, 2019, "noise
//! constants from ANOPP method") has 2.753e-4 too, so the documentation's
//! 2.735e-4 reads as a transposition. The STCA agreement itself cannot
//! decide it: those spectra are at azimuth 0, where the strut directivity
//! 3 sin²θ sin²φ is zero.
//!
//! # No flow, no noise
//! At M∞ = 0 every component is zero (no NaN or infinity: S and δ* are not
//! evaluated). The deck module writes zero as its floor level.
//!
//! # Powers of the Strouhal number
//! The deck module evaluates S^p (trailing edge, slats, flaps) as
//! k^p · f^p, S = f k, with f^p once per band for the run
//! ([`BandPowers`], [`ComponentAt::msp_star_band`]): one `powf` per
//! component and angle instead of one per band (AFM's instructions on the
//! STCA deck halved). The two forms are equal but for rounding: ≤ 2.9e-15
//! relative over every component, 10 Hz–20 kHz (tested), ≤ 2.5e-14 dB in
//! the STCA decks' levels, EPNL unchanged to its printed digits.

use std::f64::consts::PI;

/// Flight state at one source time (ANP's airframe parameters, manual 4.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightState {
    /// M∞ (0 ≤ M∞ < 1).
    pub mach: f64,
    /// c∞, m/s.
    pub sound_speed_m_s: f64,
    /// ρ∞, kg/m³.
    pub density_kg_m3: f64,
    /// μ∞, kg/(m s).
    pub viscosity_kg_m_s: f64,
    /// Flap deflection δ_f, degrees.
    pub flap_deg: f64,
    /// Landing-gear position I_lg (0 up, 1 down); gear noise is scaled by it.
    pub gear_down: f64,
}

/// A lifting surface (wing, horizontal or vertical tail).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    pub area_m2: f64,
    pub span_m: f64,
    /// Aerodynamically clean (cruise configuration): the lower constant K.
    pub clean: bool,
}

/// Trailing-edge flaps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flaps {
    pub area_m2: f64,
    pub span_m: f64,
    /// 1, 2 or 3.
    pub slots: u32,
}

/// One kind of landing gear (nose or main): `count` gears alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gear {
    pub tyre_diameter_m: f64,
    pub strut_length_m: f64,
    /// Wheels per gear: 1, 2 or 4.
    pub wheels: u32,
    /// Number of such gears N.
    pub count: f64,
}

/// The airframe: wing span b_w is the reference length of every component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airframe {
    pub wing: Surface,
    pub horizontal_tail: Surface,
    pub vertical_tail: Surface,
    pub delta_wing: bool,
    pub flaps: Flaps,
    pub nose_gear: Gear,
    pub main_gear: Gear,
}

/// The components of the method, by their ANOPP/pyNA names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Component {
    /// `wing`: wing trailing edge.
    Wing,
    /// `tail_h`: horizontal-tail trailing edge.
    HorizontalTail,
    /// `tail_v`: vertical-tail trailing edge.
    VerticalTail,
    /// `les`: leading-edge slats.
    Slats,
    /// `tef`: trailing-edge flaps.
    Flaps,
    /// `nose_gear`.
    NoseGear,
    /// `main_gear`.
    MainGear,
}

impl Component {
    pub const ALL: [Component; 7] = [
        Component::Wing,
        Component::HorizontalTail,
        Component::VerticalTail,
        Component::Slats,
        Component::Flaps,
        Component::NoseGear,
        Component::MainGear,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Component::Wing => "wing",
            Component::HorizontalTail => "tail_h",
            Component::VerticalTail => "tail_v",
            Component::Slats => "les",
            Component::Flaps => "tef",
            Component::NoseGear => "nose_gear",
            Component::MainGear => "main_gear",
        }
    }
    /// A component by name; `lg` (pyNA's and the STCA `comp_lst` name)
    /// means both gears and is expanded by the caller.
    pub fn from_name(s: &str) -> Option<Component> {
        Component::ALL.into_iter().find(|c| c.name() == s)
    }
}

/// The trailing-edge spectrum variants (eqs 10–12, ANOPP's pairing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrailingEdgeSpectrum {
    /// 0.485 (10S)⁴((10S)^1.5 + 0.5)⁻⁴.
    Conventional,
    /// 0.613 (10S)⁴((10S)^1.35 + 0.5)⁻⁴.
    Delta,
}

impl TrailingEdgeSpectrum {
    /// (amplitude a, exponent p) of a (10S)⁴((10S)^p + 0.5)⁻⁴.
    pub fn constants(self) -> (f64, f64) {
        match self {
            TrailingEdgeSpectrum::Conventional => (0.485, 1.5),
            TrailingEdgeSpectrum::Delta => (0.613, 1.35),
        }
    }
}

/// a x⁴ (x^p + 0.5)⁻⁴: the trailing-edge and slat spectral shape.
fn te_shape(a: f64, p: f64, x: f64) -> f64 {
    te_shape_with(a, x, || x.powf(p))
}

/// a x⁴ (x^p + 0.5)⁻⁴ with x^p from `xp`.
fn te_shape_with(a: f64, x: f64, xp: impl FnOnce() -> f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    a * x.powi(4) / (xp() + 0.5).powi(4)
}

/// Trailing-edge spectral function F(S) (eqs 10–12).
pub fn trailing_edge_spectrum(kind: TrailingEdgeSpectrum, s: f64) -> f64 {
    let (a, p) = kind.constants();
    te_shape(a, p, 10.0 * s)
}

/// Slat spectral function, the slat term and the added trailing-edge term
/// (eq 13): (F₁, F₂).
pub fn slat_spectra(s: f64) -> (f64, f64) {
    (
        te_shape(0.613, 1.5, 10.0 * s),
        te_shape(0.613, 1.5, 2.19 * s),
    )
}

/// Flap spectral function (eqs 17–18), continuous pieces.
pub fn flap_spectrum(slots: u32, s: f64) -> f64 {
    flap_spectrum_with(slots, s, || {
        s.powf(if slots <= 2 { -0.55 } else { -0.0625 })
    })
}

/// [`flap_spectrum`] with the middle piece's power of S from `sp`.
fn flap_spectrum_with(slots: u32, s: f64, sp: impl FnOnce() -> f64) -> f64 {
    if s <= 0.0 {
        return 0.0;
    }
    if slots <= 2 {
        if s < 2.0 {
            0.0480 * s
        } else if s <= 20.0 {
            0.1406 * sp()
        } else {
            216.49 * s.powi(-3)
        }
    } else if s < 2.0 {
        0.0257 * s
    } else if s <= 75.0 {
        0.0536 * sp()
    } else {
        17078.0 * s.powi(-3)
    }
}

/// Wheel spectral function (eqs 21, 27).
pub fn wheel_spectrum(wheels: u32, s: f64) -> f64 {
    let s2 = s * s;
    if wheels == 4 {
        0.0577 * s2 * (1.0 + 0.25 * s2).powf(-1.5)
    } else {
        13.59 * s2 * (12.5 + s2).powf(-2.25)
    }
}

/// Strut spectral function (eqs 22, 28).
pub fn strut_spectrum(wheels: u32, s: f64) -> f64 {
    let s2 = s * s;
    if wheels == 4 {
        1.28 * s * s2 * (1.06 + s2).powi(-3)
    } else {
        5.32 * s2 / (30.0 + s2 * s2 * s2 * s2)
    }
}

/// Trailing-edge boundary-layer thickness δ* re the span (eq 5).
pub fn boundary_layer_thickness(surface: &Surface, f: &FlightState) -> f64 {
    let re = f.density_kg_m3 * f.mach * f.sound_speed_m_s * surface.area_m2
        / (f.viscosity_kg_m_s * surface.span_m);
    0.37 * surface.area_m2 / (surface.span_m * surface.span_m) * re.powf(-0.2)
}

/// Trailing-edge power constant K (eq 7).
pub fn trailing_edge_constant(clean: bool) -> f64 {
    if clean {
        7.075e-6
    } else {
        4.464e-5
    }
}

/// Flap power constant (eqs 14–15).
pub fn flap_constant(slots: u32) -> f64 {
    if slots <= 2 {
        2.787e-4
    } else {
        3.509e-4
    }
}

/// Wheel power constant (eqs 20, 25).
pub fn wheel_constant(wheels: u32) -> f64 {
    if wheels == 4 {
        3.414e-4
    } else {
        4.349e-4
    }
}

/// Strut power constant (eqs 20, 26); see the module notes on its value.
pub const STRUT_CONSTANT: f64 = 2.753e-4;

/// Nondimensional ⟨p²⟩* of one component at frequency `f_hz`, polar angle
/// θ and azimuth φ (degrees), at r_s* = `radius_m`/b_w (eq 1). Zero at
/// M∞ = 0.
pub fn component_msp_star(
    c: Component,
    a: &Airframe,
    f: &FlightState,
    f_hz: f64,
    theta_deg: f64,
    phi_deg: f64,
    radius_m: f64,
) -> f64 {
    ComponentAt::new(c, a, f, theta_deg, phi_deg, radius_m).msp_star(f_hz)
}

/// The spectral part of one component: ⟨p²⟩* = `scale` × F(S) / `den`,
/// S = f L (1 − M cos θ)/(M c).
#[derive(Debug, Clone, Copy)]
enum Spectral {
    /// Silent (M∞ = 0); ⟨p²⟩* = 0.
    Silent,
    /// Nothing radiated at these settings: `0 / den`.
    Zero,
    TrailingEdge(TrailingEdgeSpectrum),
    Slats,
    Flaps(u32),
    /// (wheels, wheel power × directivity, strut power × directivity).
    Gear(u32, f64, f64),
}

/// One component at fixed flight state and angles, as a function of
/// frequency ([`component_msp_star`] is `ComponentAt::new(…).msp_star(f)`):
/// what does not depend on the frequency is worked out once, in the same
/// operations, so every frequency gives the same bits either way.
#[derive(Debug, Clone, Copy)]
pub struct ComponentAt {
    spectral: Spectral,
    /// L of the Strouhal number.
    length: f64,
    doppler: f64,
    /// M c.
    mc: f64,
    /// Power × directivity (× gear count and state for the gear).
    scale: f64,
    /// 4π r_s*² (1 − M cos θ)⁴.
    den: f64,
    /// The spectral shape's powers of the Strouhal number S = f k as k's
    /// part (which of [`STROUHAL_EXPONENTS`], and c·k raised to it, for up
    /// to two terms), f's part being a [`BandPowers`] entry: see
    /// [`ComponentAt::msp_star_band`].
    k_pow: Option<(usize, [f64; 2])>,
}

/// The exponents the spectral shapes raise S (or 10 S, 2.19 S) to:
/// trailing edge conventional and delta (and slats), flaps of one or two
/// slots and of three (eqs 10–13, 17–18).
pub const STROUHAL_EXPONENTS: [f64; 4] = [1.5, 1.35, -0.55, -0.0625];

/// f^p of a set of band frequencies for each of [`STROUHAL_EXPONENTS`],
/// worked out once for a run.
#[derive(Debug, Clone)]
pub struct BandPowers {
    centres: Vec<f64>,
    pow: [Vec<f64>; 4],
}

impl BandPowers {
    pub fn new(centres_hz: &[f64]) -> BandPowers {
        BandPowers {
            centres: centres_hz.to_vec(),
            pow: STROUHAL_EXPONENTS.map(|p| centres_hz.iter().map(|f| f.powf(p)).collect()),
        }
    }
}

impl ComponentAt {
    pub fn new(
        c: Component,
        a: &Airframe,
        f: &FlightState,
        theta_deg: f64,
        phi_deg: f64,
        radius_m: f64,
    ) -> ComponentAt {
        let m = f.mach;
        let mut at = ComponentAt {
            spectral: Spectral::Silent,
            length: 0.0,
            doppler: 0.0,
            mc: 0.0,
            scale: 0.0,
            den: 0.0,
            k_pow: None,
        };
        if m <= 0.0 {
            return at;
        }
        let bw = a.wing.span_m;
        let (th, ph) = (theta_deg.to_radians(), phi_deg.to_radians());
        let doppler = 1.0 - m * th.cos();
        at.doppler = doppler;
        at.mc = m * f.sound_speed_m_s;
        let (sin_t, cos_half) = (th.sin(), (0.5 * th).cos());
        let te_dir = 4.0 * ph.cos().powi(2) * cos_half * cos_half;
        let (spectral, length, scale) = match c {
            Component::Wing | Component::HorizontalTail | Component::VerticalTail => {
                let (surf, kind, dir) = match c {
                    Component::Wing => (&a.wing, wing_kind(a.delta_wing), te_dir),
                    Component::HorizontalTail => (
                        &a.horizontal_tail,
                        TrailingEdgeSpectrum::Conventional,
                        te_dir,
                    ),
                    _ => (
                        &a.vertical_tail,
                        wing_kind(a.delta_wing),
                        4.0 * ph.sin().powi(2) * cos_half * cos_half,
                    ),
                };
                let delta = boundary_layer_thickness(surf, f);
                let power = trailing_edge_constant(surf.clean)
                    * m.powi(5)
                    * delta
                    * (surf.span_m / bw).powi(2);
                (
                    Spectral::TrailingEdge(kind),
                    delta * surf.span_m,
                    power * dir,
                )
            }
            Component::Slats => {
                let delta = boundary_layer_thickness(&a.wing, f);
                let power = 4.464e-5 * m.powi(5) * delta;
                (Spectral::Slats, delta * bw, power * te_dir)
            }
            Component::Flaps => {
                let df = f.flap_deg.to_radians();
                let power = flap_constant(a.flaps.slots) * m.powi(6) * a.flaps.area_m2 / (bw * bw)
                    * df.sin().powi(2);
                let dir = 3.0 * (df.sin() * th.cos() + df.cos() * sin_t * ph.cos()).powi(2);
                if power == 0.0 {
                    (Spectral::Zero, 0.0, 0.0)
                } else {
                    (
                        Spectral::Flaps(a.flaps.slots),
                        a.flaps.area_m2 / a.flaps.span_m,
                        power * dir,
                    )
                }
            }
            Component::NoseGear | Component::MainGear => {
                let g = if c == Component::NoseGear {
                    &a.nose_gear
                } else {
                    &a.main_gear
                };
                if f.gear_down <= 0.0 || g.count <= 0.0 {
                    (Spectral::Zero, 0.0, 0.0)
                } else {
                    let d = g.tyre_diameter_m;
                    let scale = m.powi(6) * (d / bw).powi(2);
                    let wheel = wheel_constant(g.wheels) * scale * f64::from(g.wheels);
                    let strut = STRUT_CONSTANT * scale * (g.strut_length_m / d);
                    let (d_wheel, d_strut) =
                        (1.5 * sin_t * sin_t, 3.0 * (sin_t * ph.sin()).powi(2));
                    (
                        Spectral::Gear(g.wheels, wheel * d_wheel, strut * d_strut),
                        d,
                        f.gear_down * g.count,
                    )
                }
            }
        };
        let rs = radius_m / bw;
        at.spectral = spectral;
        at.length = length;
        at.scale = scale;
        at.den = 4.0 * PI * rs * rs * doppler.powi(4);
        // S = f k: the powers of k once here, those of f once per run.
        let k = length * doppler / at.mc;
        at.k_pow = match spectral {
            Spectral::TrailingEdge(kind) => {
                let (i, p) = match kind {
                    TrailingEdgeSpectrum::Conventional => (0, 1.5),
                    TrailingEdgeSpectrum::Delta => (1, 1.35),
                };
                Some((i, [(10.0 * k).powf(p), 0.0]))
            }
            Spectral::Slats => Some((0, [(10.0 * k).powf(1.5), (2.19 * k).powf(1.5)])),
            Spectral::Flaps(slots) if slots <= 2 => Some((2, [k.powf(-0.55), 0.0])),
            Spectral::Flaps(_) => Some((3, [k.powf(-0.0625), 0.0])),
            _ => None,
        };
        at
    }

    /// [`ComponentAt::msp_star`] at band `j` of `powers`: each power of
    /// S = f k as k^p f^p, the two factors known beforehand (equal to the
    /// power of the product to a few ulp: the bits differ from msp_star's,
    /// the values by ≤ 1e-14 relative; tested). The gear's shapes are not
    /// powers of S and take msp_star's path.
    pub fn msp_star_band(&self, powers: &BandPowers, j: usize) -> f64 {
        let f_hz = powers.centres[j];
        let Some((i, kp)) = self.k_pow else {
            return self.msp_star(f_hz);
        };
        let fp = powers.pow[i][j];
        let s = f_hz * self.length * self.doppler / self.mc;
        let power_dir_spec = match self.spectral {
            Spectral::TrailingEdge(kind) => {
                self.scale * te_shape_with(kind.constants().0, 10.0 * s, || kp[0] * fp)
            }
            Spectral::Slats => {
                let f1 = te_shape_with(0.613, 10.0 * s, || kp[0] * fp);
                let f2 = te_shape_with(0.613, 2.19 * s, || kp[1] * fp);
                self.scale * (f1 + f2)
            }
            Spectral::Flaps(slots) => self.scale * flap_spectrum_with(slots, s, || kp[0] * fp),
            _ => return self.msp_star(f_hz),
        };
        power_dir_spec / self.den
    }

    /// ⟨p²⟩* at frequency `f_hz`.
    pub fn msp_star(&self, f_hz: f64) -> f64 {
        // S = f L (1 − M cos θ)/(M c) for a length L.
        let strouhal = |l: f64| f_hz * l * self.doppler / self.mc;
        let power_dir_spec = match self.spectral {
            Spectral::Silent => return 0.0,
            Spectral::Zero => 0.0,
            Spectral::TrailingEdge(kind) => {
                self.scale * trailing_edge_spectrum(kind, strouhal(self.length))
            }
            Spectral::Slats => {
                let (f1, f2) = slat_spectra(strouhal(self.length));
                self.scale * (f1 + f2)
            }
            Spectral::Flaps(slots) => self.scale * flap_spectrum(slots, strouhal(self.length)),
            Spectral::Gear(wheels, wheel, strut) => {
                let s = strouhal(self.length);
                self.scale * (wheel * wheel_spectrum(wheels, s) + strut * strut_spectrum(wheels, s))
            }
        };
        power_dir_spec / self.den
    }
}

fn wing_kind(delta: bool) -> TrailingEdgeSpectrum {
    if delta {
        TrailingEdgeSpectrum::Delta
    } else {
        TrailingEdgeSpectrum::Conventional
    }
}

/// Dimensional ⟨p²⟩ (Pa²) from ⟨p²⟩*: × (ρ∞c∞²)².
pub fn msp_pa2(msp_star: f64, f: &FlightState) -> f64 {
    let q = f.density_kg_m3 * f.sound_speed_m_s * f.sound_speed_m_s;
    msp_star * q * q
}

#[cfg(test)]
mod tests;
