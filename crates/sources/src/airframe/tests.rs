use super::*;

/// Σ over 1/3-octave bands of F(S₀ 10^(k/10)), k over ±80 bands.
fn band_sum(f: impl Fn(f64) -> f64, s0: f64) -> f64 {
    (-80..=80)
        .map(|k| f(s0 * 10f64.powf(k as f64 / 10.0)))
        .sum()
}

/// Γ by the Lanczos approximation (g = 7), enough for closed forms.
fn gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    let x = x - 1.0;
    let t = x + 7.5;
    let mut a = C[0];
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

/// ∫ a x⁴(x^p + ½)⁻⁴ d(ln x) in closed form: (a/p) ½^(4/p − 4)
/// B(4/p, 4 − 4/p).
fn te_integral(a: f64, p: f64) -> f64 {
    let (u, v) = (4.0 / p, 4.0 - 4.0 / p);
    a / p * 0.5f64.powf(u - 4.0) * gamma(u) * gamma(v) / gamma(u + v)
}

/// Width of a base-10 1/3-octave band in ln f, and of a base-2 one.
const LN_BAND: f64 = std::f64::consts::LN_10 / 10.0;
const LN_BAND2: f64 = std::f64::consts::LN_2 / 3.0;

#[test]
fn trailing_edge_band_sums_follow_anopps_pairing() {
    // spec §8.8 prints the sums per base-2 third octave: ANOPP's delta
    // 0.613/1.35 → 1.273, conventional 0.485/1.5 → 0.790; Fink's
    // pairings 0.613/1.5 → 0.998 and 0.485/1.35 → 1.007. The closed
    // form reproduces all four; the band sum over base-10 bands (what
    // the module evaluates) is the integral over ln 10/10.
    for (a, p, spec_sum) in [
        (0.613, 1.35, 1.273),
        (0.485, 1.5, 0.790),
        (0.613, 1.5, 0.998),
        (0.485, 1.35, 1.007),
    ] {
        let integral = te_integral(a, p);
        assert!((integral / LN_BAND2 - spec_sum).abs() < 1e-3, "{a} {p}");
        for s0 in [0.01, 0.0137, 0.0172] {
            let sum = band_sum(|s| te_shape(a, p, 10.0 * s), s0);
            assert!(
                (sum * LN_BAND / integral - 1.0).abs() < 1e-6,
                "{a} {p} {sum}"
            );
        }
    }
    // The module's two spectra are ANOPP's pairing.
    let d = band_sum(
        |s| trailing_edge_spectrum(TrailingEdgeSpectrum::Delta, s),
        0.01,
    );
    let c = band_sum(
        |s| trailing_edge_spectrum(TrailingEdgeSpectrum::Conventional, s),
        0.01,
    );
    assert!((d * LN_BAND / LN_BAND2 - 1.273).abs() < 1e-3);
    assert!((c * LN_BAND / LN_BAND2 - 0.790).abs() < 1e-3);
}

#[test]
fn spectral_peaks_at_their_closed_form_strouhal_numbers() {
    // d/dx of x⁴(x^p + ½)⁻⁴ = 0 at x^p = ½/(p − 1).
    let peak = |f: &dyn Fn(f64) -> f64, expect: f64| {
        let (mut best, mut sbest) = (0.0, 0.0);
        for k in 0..200_000 {
            let s = 1e-3 * 10f64.powf(k as f64 * 5e-5);
            if f(s) > best {
                best = f(s);
                sbest = s;
            }
        }
        assert!((sbest / expect - 1.0).abs() < 2e-4, "{sbest} vs {expect}");
    };
    peak(
        &|s| trailing_edge_spectrum(TrailingEdgeSpectrum::Conventional, s),
        0.1,
    );
    peak(
        &|s| trailing_edge_spectrum(TrailingEdgeSpectrum::Delta, s),
        0.1 * (0.5f64 / 0.35).powf(1.0 / 1.35),
    );
    peak(&|s| slat_spectra(s).1, 1.0 / 2.19);
    peak(&|s| wheel_spectrum(2, s), 10f64.sqrt()); // S² = 10
    peak(&|s| strut_spectrum(2, s), 10f64.powf(0.125)); // S⁸ = 10
    peak(&|s| wheel_spectrum(4, s), 8f64.sqrt()); // S² = 8
    peak(&|s| strut_spectrum(4, s), 1.06f64.sqrt()); // S² = 1.06
    peak(&|s| flap_spectrum(2, s), 2.0);
    peak(&|s| flap_spectrum(3, s), 2.0);
}

#[test]
fn other_spectra_are_normalised() {
    // spec §8.8 (per base-2 third octave): slat F₂ 0.998, flaps 0.997
    // (1–2 slots) and 1.001 (3 slots), gear 1.00. Closed-form integrals
    // over ln S, then the base-10 band sums against them.
    let slat = te_integral(0.613, 1.5);
    assert!((slat / LN_BAND2 - 0.998).abs() < 1e-3);
    let flap2 = 0.048 * 2.0
        + 0.1406 / 0.55 * (2f64.powf(-0.55) - 20f64.powf(-0.55))
        + 216.49 / 3.0 * 20f64.powi(-3);
    let flap3 = 0.0257 * 2.0
        + 0.0536 / 0.0625 * (2f64.powf(-0.0625) - 75f64.powf(-0.0625))
        + 17078.0 / 3.0 * 75f64.powi(-3);
    assert!((flap2 / LN_BAND2 - 0.997).abs() < 1e-3);
    assert!((flap3 / LN_BAND2 - 1.001).abs() < 1e-3);
    // 13.59 S²(12.5 + S²)^−2.25: ∫ d(ln S) = 13.59/2 · 12.5^−1.25/1.25.
    let wheel2 = 13.59 / 2.0 * 12.5f64.powf(-1.25) / 1.25;
    // 5.32 S²/(30 + S⁸): u = S⁸, ∫ = 5.32/8 · 30^(1/4 − 1) B(1/4, 3/4).
    let strut2 = 5.32 / 8.0 * 30f64.powf(-0.75) * PI / (PI / 4.0).sin();
    // 0.0577 S²(1 + S²/4)^−1.5: u = S²/4, ∫ = 0.0577/2 · 4 · B(1, 1/2).
    let wheel4 = 0.0577 / 2.0 * 4.0 * 2.0;
    // 1.28 S³(1.06 + S²)⁻³: u = S², ∫ = 1.28/2 · 1.06^−1.5 B(3/2, 3/2).
    let strut4 = 1.28 / 2.0 * 1.06f64.powf(-1.5) * PI / 8.0;
    for v in [wheel2, strut2, wheel4, strut4] {
        assert!((v / LN_BAND2 - 1.0).abs() < 5e-3, "{}", v / LN_BAND2);
    }
    for s0 in [0.05, 0.063, 0.079] {
        let close = |f: &dyn Fn(f64) -> f64, integral: f64, tol: f64| {
            let sum = band_sum(f, s0);
            assert!(
                (sum * LN_BAND / integral - 1.0).abs() < tol,
                "{sum} {integral}"
            );
        };
        close(&|s| slat_spectra(s).1, slat, 1e-6);
        close(&|s| slat_spectra(s).0, slat, 1e-6);
        // The flap spectra have kinks, so band sums of the piecewise
        // power laws differ from the integral (0.35 % for 1–2 slots).
        close(&|s| flap_spectrum(2, s), flap2, 5e-3);
        close(&|s| flap_spectrum(3, s), flap3, 5e-3);
        close(&|s| wheel_spectrum(2, s), wheel2, 1e-5);
        close(&|s| strut_spectrum(2, s), strut2, 1e-4);
        close(&|s| wheel_spectrum(4, s), wheel4, 1e-5);
        close(&|s| strut_spectrum(4, s), strut4, 1e-5);
    }
}

#[test]
fn flap_pieces_join_continuously() {
    let below = |slots, s: f64| flap_spectrum(slots, s * (1.0 - 1e-12));
    // 1–2 slots: exact to the printed digits (0.096 at 2, 0.02706 at 20).
    assert!((below(2, 2.0) / flap_spectrum(2, 2.0) - 1.0).abs() < 5e-4);
    assert!((flap_spectrum(2, 20.0) / flap_spectrum(2, 20.0 * (1.0 + 1e-12)) - 1.0).abs() < 5e-4);
    // 3 slots: 0.1 % at S = 2, 1.1 % at S = 75 (the printed constants).
    assert!((below(3, 2.0) / flap_spectrum(3, 2.0) - 1.0).abs() < 2e-3);
    assert!((flap_spectrum(3, 75.0) / flap_spectrum(3, 75.0 * (1.0 + 1e-12)) - 1.0).abs() < 0.012);
}

fn stca() -> Airframe {
    // shared/validation/stca/inputs/aircraft.json
    Airframe {
        wing: Surface {
            area_m2: 150.41,
            span_m: 20.51304,
            clean: true,
        },
        horizontal_tail: Surface {
            area_m2: 20.16,
            span_m: 5.6388,
            clean: false,
        },
        vertical_tail: Surface {
            area_m2: 21.3677,
            span_m: 4.7244,
            clean: true,
        },
        delta_wing: true,
        flaps: Flaps {
            area_m2: 11.1484,
            span_m: 6.096,
            slots: 1,
        },
        nose_gear: Gear {
            tyre_diameter_m: 0.82296,
            strut_length_m: 1.8288,
            wheels: 2,
            count: 1.0,
        },
        main_gear: Gear {
            tyre_diameter_m: 0.9144,
            strut_length_m: 2.286,
            wheels: 4,
            count: 2.0,
        },
    }
}

fn state(mach: f64) -> FlightState {
    FlightState {
        mach,
        sound_speed_m_s: 346.16,
        density_kg_m3: 1.1854,
        viscosity_kg_m_s: 1.84e-5,
        flap_deg: 10.0,
        gear_down: 1.0,
    }
}

/// Sphere average of D: ∫∫ D sin θ dθ dφ / 4π by the midpoint rule.
fn sphere_mean(d: impl Fn(f64, f64) -> f64) -> f64 {
    let (nt, np) = (400, 400);
    let mut s = 0.0;
    for i in 0..nt {
        let th = (i as f64 + 0.5) * PI / nt as f64;
        for j in 0..np {
            let ph = (j as f64 + 0.5) * 2.0 * PI / np as f64;
            s += d(th, ph) * th.sin();
        }
    }
    s * (PI / nt as f64) * (2.0 * PI / np as f64) / (4.0 * PI)
}

#[test]
fn directivities_average_to_one_over_the_sphere() {
    // The printed forms (eqs 8, 16, 23, 24); the component function is
    // tied to them by the next test.
    let te = sphere_mean(|t, p| 4.0 * p.cos().powi(2) * (0.5 * t).cos().powi(2));
    let vt = sphere_mean(|t, p| 4.0 * p.sin().powi(2) * (0.5 * t).cos().powi(2));
    let wheel = sphere_mean(|t, _| 1.5 * t.sin().powi(2));
    let strut = sphere_mean(|t, p| 3.0 * (t.sin() * p.sin()).powi(2));
    for df in [0.0f64, 10.0, 40.0] {
        let d = df.to_radians();
        let flap =
            sphere_mean(|t, p| 3.0 * (d.sin() * t.cos() + d.cos() * t.sin() * p.cos()).powi(2));
        assert!((flap - 1.0).abs() < 1e-4, "{flap}");
    }
    for v in [te, vt, wheel, strut] {
        assert!((v - 1.0).abs() < 1e-4, "{v}");
    }
}

#[test]
fn component_function_carries_the_printed_directivity() {
    // Ratios at one band between angles isolate D/(1 − M cos θ)⁴ × F(S(θ));
    // at φ = 90° the wing is silent and the vertical tail loudest.
    let (a, f) = (stca(), state(0.25));
    let at = |c, th, ph| component_msp_star(c, &a, &f, 1000.0, th, ph, 0.3048);
    assert!(at(Component::Wing, 90.0, 90.0) < 1e-25 * at(Component::Wing, 90.0, 0.0));
    assert!(
        at(Component::VerticalTail, 90.0, 0.0) < 1e-25 * at(Component::VerticalTail, 90.0, 90.0)
    );
    assert!(at(Component::VerticalTail, 90.0, 90.0) > 0.0);
    // Strut silent below the aircraft, wheels not.
    let mut g = a;
    g.main_gear.wheels = 2;
    let below = component_msp_star(Component::MainGear, &g, &f, 200.0, 90.0, 0.0, 1.0);
    let side = component_msp_star(Component::MainGear, &g, &f, 200.0, 90.0, 90.0, 1.0);
    assert!(side > below && below > 0.0);
    // At θ = 90° the convective factor is 1 and S has no Doppler term:
    // the wing value is the closed form of eq (1).
    let delta = boundary_layer_thickness(&a.wing, &f);
    let s = 1000.0 * delta * a.wing.span_m / (0.25 * f.sound_speed_m_s);
    let rs = 0.3048 / a.wing.span_m;
    let expect = 7.075e-6
        * 0.25f64.powi(5)
        * delta
        * 4.0
        * 0.5
        * trailing_edge_spectrum(TrailingEdgeSpectrum::Delta, s)
        / (4.0 * PI * rs * rs);
    let got = at(Component::Wing, 90.0, 0.0);
    assert!((got / expect - 1.0).abs() < 1e-12);
}

#[test]
fn no_flow_no_noise_and_small_mach_stays_finite() {
    let a = stca();
    for c in Component::ALL {
        for th in [0.0, 10.0, 90.0, 170.0, 180.0] {
            let z = component_msp_star(c, &a, &state(0.0), 1000.0, th, 0.0, 0.3048);
            assert_eq!(z, 0.0);
            for m in [1e-9, 1e-4, 0.003] {
                for fr in [50.0, 10000.0] {
                    let v = component_msp_star(c, &a, &state(m), fr, th, 30.0, 0.3048);
                    assert!(v.is_finite() && v >= 0.0, "{c:?} {m} {v}");
                }
            }
        }
    }
    // Gear up: no gear noise; flaps at 0°: no flap noise.
    let mut f = state(0.25);
    f.gear_down = 0.0;
    f.flap_deg = 0.0;
    for c in [Component::NoseGear, Component::MainGear, Component::Flaps] {
        assert_eq!(component_msp_star(c, &a, &f, 500.0, 60.0, 20.0, 1.0), 0.0);
    }
}

#[test]
fn power_laws_in_mach_number() {
    // At fixed Strouhal number (f ∝ M), θ = 90°: trailing edges scale as
    // M⁵ δ* ∝ M^4.8 (δ* ∝ M^−0.2, and S ∝ f δ*/M so f ∝ M^1.2 keeps it),
    // flaps and gear as M⁶.
    let a = stca();
    let ratio = |c, m2: f64, fexp: f64| {
        let v1 = component_msp_star(c, &a, &state(0.1), 1000.0, 90.0, 30.0, 1.0);
        let f2 = 1000.0 * (m2 / 0.1).powf(fexp);
        let v2 = component_msp_star(c, &a, &state(m2), f2, 90.0, 30.0, 1.0);
        (v2 / v1).log10() / (m2 / 0.1).log10()
    };
    assert!((ratio(Component::Wing, 0.3, 1.2) - 4.8).abs() < 1e-9);
    assert!((ratio(Component::Slats, 0.3, 1.2) - 4.8).abs() < 1e-9);
    assert!((ratio(Component::Flaps, 0.3, 1.0) - 6.0).abs() < 1e-9);
    assert!((ratio(Component::MainGear, 0.3, 1.0) - 6.0).abs() < 1e-9);
}

#[test]
fn not_clean_is_eight_db_louder() {
    let mut a = stca();
    let f = state(0.25);
    let clean = component_msp_star(Component::Wing, &a, &f, 800.0, 40.0, 0.0, 1.0);
    a.wing.clean = false;
    let dirty = component_msp_star(Component::Wing, &a, &f, 800.0, 40.0, 0.0, 1.0);
    assert!((10.0 * (dirty / clean).log10() - 8.00).abs() < 0.01);
}

/// The band path (S^p as k^p f^p) is the direct evaluation to rounding,
/// for every component, both wing kinds, flaps of 1 and 3 slots, over the
/// bands 10 Hz – 20 kHz, speeds and angles where S crosses every piece.
#[test]
fn band_powers_give_the_direct_values_to_rounding() {
    let centres: Vec<f64> = (10..=43).map(|n| 10f64.powf(n as f64 / 10.0)).collect();
    let powers = BandPowers::new(&centres);
    let mut worst = 0.0f64;
    for (delta, slots) in [(true, 1), (false, 3)] {
        let mut a = stca();
        a.delta_wing = delta;
        a.flaps.slots = slots;
        for mach in [0.0, 0.05, 0.2, 0.35] {
            for theta in [5.0, 45.0, 90.0, 140.0, 175.0] {
                for c in Component::ALL {
                    let at = ComponentAt::new(c, &a, &state(mach), theta, 30.0, 0.3048);
                    for (j, &f) in centres.iter().enumerate() {
                        let (direct, band) = (at.msp_star(f), at.msp_star_band(&powers, j));
                        assert!(direct.is_finite() && band.is_finite());
                        if direct == 0.0 {
                            assert_eq!(band, 0.0, "{c:?} M {mach} θ {theta} f {f}");
                        } else {
                            worst = worst.max((band / direct - 1.0).abs());
                        }
                    }
                }
            }
        }
    }
    assert!(worst < 1e-14, "largest relative difference {worst:e}");
}
