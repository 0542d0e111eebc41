//! Tests of the fan physics against closed forms and stated values.

use super::*;
use anopp_core::bands::{band_range, noy_bands};

const METHODS: [Method; 3] = [Method::Heidmann, Method::GeLargeFan, Method::AlliedSignal];

fn sea_level(dt: f64, m: f64) -> FanOperating {
    FanOperating {
        temperature_rise_k: dt,
        mass_flow_kg_s: m,
        rotational_speed_hz: 50.0,
        flight_mach: 0.0,
        sound_speed_m_s: C_SL,
        density_kg_m3: RHO_SL,
    }
}

#[test]
fn base_term_is_zero_for_one_rankine_one_lbm_per_s_at_one_metre() {
    // The unit convention: ΔT₀ = 1 °R, ṁ₀ = 1 lbm/s, r₀ = 1 m.
    let op = sea_level(5.0 / 9.0, 0.45359237);
    let t = base_term_db(&op, 1.0, AmbientScaling::Anopp).unwrap();
    assert!(t.abs() < 1e-12, "{t}");
    // The same state in SI reference units would be 8.5 dB lower.
    let si = 10.0 * ((5.0f64 / 9.0).powi(2) * 0.45359237).log10();
    assert!((si + 8.5).abs() < 0.05, "{si}");
    // 20 log ΔT, 10 log ṁ, −20 log r.
    let op2 = sea_level(10.0 / 9.0, 10.0 * 0.45359237);
    let t2 = base_term_db(&op2, 0.5, AmbientScaling::Anopp).unwrap();
    let want = 20.0 * 2f64.log10() + 10.0 + 20.0 * 2f64.log10();
    assert!((t2 - want).abs() < 1e-12);
    assert!(base_term_db(&sea_level(0.0, 1.0), 1.0, AmbientScaling::Anopp).is_none());
}

#[test]
fn ambient_scaling_is_the_square_of_rho_c_squared() {
    let mut op = sea_level(10.0, 10.0);
    let sl = base_term_db(&op, 1.0, AmbientScaling::Anopp).unwrap();
    op.density_kg_m3 = RHO_SL / 2.0;
    op.sound_speed_m_s = C_SL * 2.0;
    // ρc² doubles: +20 log10 2 = 6.02 dB; none without scaling.
    let alt = base_term_db(&op, 1.0, AmbientScaling::Anopp).unwrap();
    assert!((alt - sl - 20.0 * 2f64.log10()).abs() < 1e-12);
    let none = base_term_db(&op, 1.0, AmbientScaling::None).unwrap();
    assert!((none - sl).abs() < 1e-12);
}

#[test]
fn doppler_factor_is_forty_log() {
    assert!((doppler_db(0.2, 0.0) + 40.0 * 0.8f64.log10()).abs() < 1e-12);
    assert!(doppler_db(0.2, 90.0).abs() < 1e-12);
}

fn assert_continuous(name: &str, f: impl Fn(f64) -> f64, lo: f64, hi: f64) {
    // No jump larger than the slope allows: sample finely and require
    // neighbouring values to differ by < 0.05 dB at step 1e-4.
    let n = ((hi - lo) / 1e-4) as usize;
    let mut prev = f(lo);
    for i in 1..=n {
        let x = lo + i as f64 * 1e-4;
        let y = f(x);
        assert!(
            (y - prev).abs() < 0.05,
            "{name}: jump {} dB at {x}",
            y - prev
        );
        prev = y;
    }
}

#[test]
fn every_piecewise_term_is_continuous_in_tip_mach() {
    for m in METHODS {
        for m_d in [0.9, 1.0, 1.68] {
            assert_continuous("F1 IB", |x| f1_inlet_broadband(m, x, m_d), 0.3, 2.0);
            assert_continuous("F1 DB", |x| f1_discharge_broadband(m, x, m_d), 0.3, 2.0);
            for form in [InletToneForm::Tm1975, InletToneForm::Tm1979] {
                assert_continuous("F1 IT", |x| f1_inlet_tones(m, form, x, m_d), 0.3, 2.0);
            }
            assert_continuous("F1 DT", |x| f1_discharge_tones(m, x, m_d), 0.3, 2.0);
        }
        for k in 1..=3 {
            assert_continuous("F1 CT", |x| f1_combination(m, k, x), 1.0001, 2.0);
            assert_continuous("F3 CT", |x| f3_combination(m, k, 10f64.powf(x)), -2.0, 1.5);
        }
        for path in [Path::Inlet, Path::Discharge] {
            assert_continuous("F3 BB", |x| f3_broadband(m, path, x * 100.0), 0.1, 1.8);
            assert_continuous("F3 T", |x| f3_tones(m, path, x * 100.0), 0.0, 1.8);
        }
        assert_continuous(
            "BB shape",
            |x| broadband_shape_db(m, 10f64.powf(x)),
            -1.0,
            1.5,
        );
    }
}

#[test]
fn heidmann_combination_breaks_are_where_the_lines_meet() {
    // The breaks pyNA's Krejsa variant tabulates: 1.146, 1.322, 1.61.
    for (k, br) in [(1, 1.146), (2, 1.322), (3, 1.61)] {
        let a = f1_combination(Method::Heidmann, k, br - 1e-9);
        let b = f1_combination(Method::Heidmann, k, br + 1e-9);
        assert!((a - b).abs() < 0.01, "K = {k}: {a} vs {b}");
    }
}

#[test]
fn inlet_tone_forms_differ_by_twenty_log_md_only_on_the_falling_branch() {
    let (m_d, m_r) = (1.68, 1.6);
    let a = f1_inlet_tones(Method::Heidmann, InletToneForm::Tm1975, m_r, m_d);
    let b = f1_inlet_tones(Method::Heidmann, InletToneForm::Tm1979, m_r, m_d);
    // 1979: min(60.5 + 20 lg 1.68 + 50 lg(1.6/0.72), 59.5 + 80 lg(1.68/1.6)).
    let want = (60.5 + 20.0 * 1.68f64.log10() + 50.0 * (1.6f64 / 0.72).log10())
        .min(59.5 + 80.0 * (1.68f64 / 1.6).log10());
    assert!((b - want).abs() < 1e-12);
    assert!(a >= b);
    // Subsonic design: both forms are the same.
    let c = f1_inlet_tones(Method::Heidmann, InletToneForm::Tm1975, 0.9, 0.95);
    let d = f1_inlet_tones(Method::Heidmann, InletToneForm::Tm1979, 0.9, 0.95);
    assert_eq!(c, d);
}

#[test]
fn broadband_shape_energy_matches_the_gaussian_integral() {
    // Σ over 1/3-octave bands of 10^(shape/10) → ∫ d(ln f)/Δ(ln f) of a
    // Gaussian in ln f of σ = ln 2.2 (Heidmann) or σ = ln 2.2/√0.7
    // below and ln 2.2/2 above the peak (AlliedSignal).
    let dl = 0.1 * std::f64::consts::LN_10;
    let s = 2.2f64.ln();
    let root = (2.0 * std::f64::consts::PI).sqrt();
    for (m, want) in [
        (Method::Heidmann, s * root / dl),
        (
            Method::AlliedSignal,
            0.5 * (s / 0.7f64.sqrt() + s / 2.0) * root / dl,
        ),
    ] {
        let f_b = 1000.0;
        let sum: f64 = (-60..=60)
            .map(|n| 10f64.powf(0.1 * broadband_shape_db(m, 10f64.powf(n as f64 / 10.0) / f_b)))
            .sum();
        assert!((sum / want - 1.0).abs() < 1e-3, "{m:?}: {sum} vs {want}");
        // The peak band is 0 dB: the level L is the peak band level.
        assert_eq!(
            broadband_shape_db(m, if m == Method::AlliedSignal { 2.0 } else { 2.5 }),
            0.0
        );
    }
    // Heidmann: 9.34 dB more power than the peak band.
    assert!((10.0 * (s * root / dl).log10() - 9.34).abs() < 0.01);
}

#[test]
fn cut_off_rule() {
    // B = 25, V = 60: 1 − V/B = −1.4; M_t = 0.8 → δ = 0.57 < 1.05: cut off.
    assert!(is_cut_off(CutoffRule::Heidmann, 0.8, 25, 60));
    // V = 48: 1 − V/B = −0.92; δ = 0.87 → cut off; at M_t = 0.98, δ = 1.065 → cut on.
    assert!(is_cut_off(CutoffRule::Heidmann, 0.8, 25, 48));
    assert!(!is_cut_off(CutoffRule::Heidmann, 0.98, 25, 48));
    // Supersonic tip: never cut off.
    assert!(!is_cut_off(CutoffRule::Heidmann, 1.2, 25, 60));
    // Few vanes (V < B): 1 − V/B = 0.6, δ = 1.33 → cut on.
    assert!(!is_cut_off(CutoffRule::Heidmann, 0.8, 25, 10));
    assert!(!is_cut_off(CutoffRule::Never, 0.8, 25, 60));
    // Cut off lowers the fundamental by 8 dB, not the harmonics.
    for m in METHODS {
        assert_eq!(harmonic_drop_db(m, Path::Inlet, 1, true, false, 0.9), 8.0);
        assert_eq!(harmonic_drop_db(m, Path::Inlet, 1, false, false, 0.9), 0.0);
        assert_eq!(
            harmonic_drop_db(m, Path::Inlet, 3, true, false, 0.9),
            harmonic_drop_db(m, Path::Inlet, 3, false, false, 0.9)
        );
    }
}

fn design() -> FanDesign {
    FanDesign {
        blades: 25,
        vanes: 48,
        rss_percent: 300.0,
        design_tip_mach: 1.68,
        inlet_guide_vanes: false,
        inlet_distortion: false,
        diameter_m: 1.1055,
        inlet_area_m2: 0.8737,
    }
}

/// The fan at a shaft speed giving M_t (sea level, static).
fn at_tip_mach(m_t: f64) -> FanOperating {
    let d = design();
    FanOperating {
        temperature_rise_k: 60.0,
        mass_flow_kg_s: 150.0,
        rotational_speed_hz: m_t * C_SL / (std::f64::consts::PI * d.diameter_m),
        flight_mach: 0.0,
        sound_speed_m_s: C_SL,
        density_kg_m3: RHO_SL,
    }
}

#[test]
fn combination_tones_only_above_unit_relative_tip_mach() {
    let d = design();
    let o = FanOptions::default();
    let bands = noy_bands();
    // Find M_t with M_r just below and just above 1.
    for (m_t, expect) in [(0.3, false), (0.8, false), (1.2, true)] {
        let op = at_tip_mach(m_t);
        let (_, _, m_r) = tip_machs(&op, &d);
        let (s, _) = fan_noise(&op, &d, &o, 40.0, 1.0, &bands);
        let any = s.combination_tones.iter().any(|x| *x > 0.0);
        assert_eq!(any, m_r > 1.0, "M_r = {m_r}");
        assert_eq!(m_r > 1.0, expect, "M_r = {m_r}");
    }
    assert!(combination_db(Method::Heidmann, 1.0, 40.0, 0.5, false).is_none());
    assert!(combination_db(Method::Heidmann, 1.0 + 1e-9, 40.0, 0.5, false).is_some());
    let mut off = o;
    off.combination_tones = false;
    let (s, _) = fan_noise(&at_tip_mach(1.2), &d, &off, 40.0, 1.0, &bands);
    assert!(s.combination_tones.iter().all(|x| *x == 0.0));
}

#[test]
fn tones_are_kept_whole_in_the_band_that_contains_them() {
    let bands = band_range(50.0, 10000.0).unwrap();
    for f in [63.0, 891.25, 1000.0, 1122.0, 3000.0] {
        let w = tone_band_weights(f, &bands, 1.0);
        assert_eq!(w.len(), 1, "{f}");
        let (lo, hi) = bands[w[0].0].edges_hz();
        assert!(f >= lo && f < hi);
        assert_eq!(w[0].1, 1.0);
    }
    // Outside the bands: lost from the band spectrum.
    assert!(tone_band_weights(20000.0, &bands, 1.0).is_empty());
    // A triangular filter (w = 0) is not energy-conserving: a tone at
    // the exact centre 1000 Hz has weight 1 in its band and, in the band
    // above (ratio 10^−0.1 > F1 = 0.78250188), (10^−0.1 − F1)/(1 − F1).
    let b1000 = Band::from_number(30).unwrap();
    let w = tone_band_weights(b1000.centre_hz, &bands, 0.0);
    let above = (10f64.powf(-0.1) - 0.78250188) / (1.0 - 0.78250188);
    assert_eq!(w.len(), 2);
    assert!((w.iter().map(|x| x.1).sum::<f64>() - 1.0 - above).abs() < 1e-12);
}

#[test]
fn tone_spectrum_holds_the_tone_energy_and_the_harmonics_fall() {
    let d = design();
    let o = FanOptions {
        tones: Method::AlliedSignal,
        ..Default::default()
    };
    let bands = band_range(10.0, 20000.0).unwrap();
    let op = at_tip_mach(1.2);
    let (s, tones) = fan_noise(&op, &d, &o, 30.0, 1.0, &bands);
    let inlet: Vec<&Tone> = tones.iter().filter(|t| t.path == Path::Inlet).collect();
    assert_eq!(inlet.len(), 10);
    let in_bands: f64 = inlet
        .iter()
        .filter(|t| t.frequency_hz < bands.last().unwrap().edges_hz().1)
        .map(|t| t.msp_pa2)
        .sum();
    let total: f64 = s.inlet_tones.iter().sum();
    assert!((total / in_bands - 1.0).abs() < 1e-12);
    // AlliedSignal: second harmonic 9.2 dB, third 10.8 dB below the first.
    let db = |t: &Tone| 10.0 * t.msp_pa2.log10();
    assert!((db(inlet[0]) - db(inlet[1]) - 9.2).abs() < 1e-9);
    assert!((db(inlet[0]) - db(inlet[2]) - 10.8).abs() < 1e-9);
    // Frequencies are h · B N (static).
    assert!((inlet[2].frequency_hz - 3.0 * 25.0 * op.rotational_speed_hz).abs() < 1e-9);
}

#[test]
fn level_at_a_stated_state_sums_the_terms() {
    // Heidmann inlet broadband at its peak band, θ = 20° (F3 = 0),
    // M_r ≤ 0.9, M_d ≤ 1, RSS = 300 % (F2 = 0): L = T + 58.5, so the
    // peak-band SPL at 1 m for ΔT = 1 °R, ṁ = 1 lbm/s is 58.5 dB.
    let mut d = design();
    d.design_tip_mach = 0.95;
    let mut op = sea_level(5.0 / 9.0, 0.45359237);
    op.rotational_speed_hz = 0.5 * C_SL / (std::f64::consts::PI * d.diameter_m);
    let (_, _, m_r) = tip_machs(&op, &d);
    assert!(m_r < 0.9);
    let f_b = 25.0 * op.rotational_speed_hz;
    // A band centred on 2.5 f_b: build one from the exact centre.
    let n = (10.0 * (2.5 * f_b).log10()).round() as i32;
    let band = Band::from_number(n).unwrap();
    let (s, _) = fan_noise(&op, &d, &FanOptions::default(), 20.0, 1.0, &[band]);
    let spl = 10.0 * (s.inlet_broadband[0] / (P_REF_PA * P_REF_PA)).log10();
    let want = 58.5 + broadband_shape_db(Method::Heidmann, band.centre_hz / f_b);
    assert!((spl - want).abs() < 1e-9, "{spl} vs {want}");
}

#[test]
fn ge_clean_up_lowers_the_first_two_inlet_harmonics_of_clean_inflow() {
    let mut d = design();
    let bands = noy_bands();
    let op = at_tip_mach(1.2);
    let fundamental = |d: &FanDesign, cleanup: FlightCleanup, h: usize| {
        let o = FanOptions {
            tones: Method::GeLargeFan,
            cleanup,
            ..Default::default()
        };
        let (_, tones) = fan_noise(&op, d, &o, 30.0, 1.0, &bands);
        let t = tones
            .iter()
            .find(|t| t.path == Path::Inlet && t.harmonic == h)
            .unwrap();
        10.0 * t.msp_pa2.log10()
    };
    // Takeoff table at 30°: 5.5 dB (h = 1), 5.3 dB (h = 2), none above.
    let none = fundamental(&d, FlightCleanup::None, 1);
    assert!((none - fundamental(&d, FlightCleanup::Takeoff, 1) - 5.5).abs() < 1e-9);
    let none2 = fundamental(&d, FlightCleanup::None, 2);
    assert!((none2 - fundamental(&d, FlightCleanup::Takeoff, 2) - 5.3).abs() < 1e-9);
    let none3 = fundamental(&d, FlightCleanup::None, 3);
    assert!((none3 - fundamental(&d, FlightCleanup::Takeoff, 3)).abs() < 1e-9);
    // Distorted inflow: no clean-up, and the increment equal to the
    // fundamental's level (+3.01 dB at h = 1; GE's inlet F2 is 0 either way).
    d.inlet_distortion = true;
    let dist = fundamental(&d, FlightCleanup::Takeoff, 1);
    assert!((dist - none - 10.0 * 2f64.log10()).abs() < 1e-9);
    assert_eq!(dist, fundamental(&d, FlightCleanup::Approach, 1));
}

#[test]
fn distortion_and_igv_raise_levels_as_stated() {
    assert!(
        (f2_broadband(Method::Heidmann, Path::Inlet, 300.0, true) - 5.0 * 3f64.log10()).abs()
            < 1e-12
    );
    assert!(
        (f2_tones(Method::Heidmann, Path::Inlet, 300.0, true) - 10.0 * 3f64.log10()).abs() < 1e-12
    );
    assert_eq!(
        f2_broadband(Method::GeLargeFan, Path::Inlet, 50.0, true),
        0.0
    );
    assert_eq!(igv_db(Path::Discharge, true, true), 6.0);
    assert_eq!(igv_db(Path::Discharge, false, true), 3.0);
    assert_eq!(igv_db(Path::Inlet, true, true), 0.0);
    assert_eq!(cleanup_db(FlightCleanup::Takeoff, 1, 0.0), 4.8);
    assert_eq!(cleanup_db(FlightCleanup::Takeoff, 3, 0.0), 0.0);
    assert_eq!(cleanup_db(FlightCleanup::None, 1, 0.0), 0.0);
}

#[test]
fn tone_filter_finds_every_band_whose_edges_hold_the_tone() {
    // The searches against trying every band (the definition), at band
    // edges, centres and between, over the whole band range.
    let bands = band_range(10.0, 20000.0).unwrap();
    let filter = ToneFilter::new(&bands, 1.0);
    let mut freqs: Vec<f64> = (0..4000).map(|k| 8.0 * 1.0019f64.powi(k)).collect();
    for b in &bands {
        let (lo, hi) = b.edges_hz();
        freqs.extend([
            lo,
            hi,
            b.centre_hz,
            lo.next_down(),
            hi.next_down(),
            hi.next_up(),
        ]);
    }
    freqs.extend([0.0, -1.0, f64::NAN, f64::INFINITY]);
    for f in freqs {
        let want: Vec<(usize, f64)> = bands
            .iter()
            .enumerate()
            .filter(|(_, b)| {
                let (lo, hi) = b.edges_hz();
                f.is_finite() && f > 0.0 && f >= lo && f < hi
            })
            .map(|(i, _)| (i, 1.0))
            .collect();
        let mut got = Vec::new();
        filter.for_each(f, |i, w| got.push((i, w)));
        assert_eq!(got, want, "{f}");
    }
}

/// The spectra as products of powers (10^(L/10) · 10^(shape/10), and each
/// harmonic's drop worked out per source time) equal 10^((L + …)/10)
/// evaluated directly, to rounding, for the three tone methods.
#[test]
fn powers_as_products_give_the_direct_levels_to_rounding() {
    let d = design();
    let bands = band_range(10.0, 20000.0).unwrap();
    let mut worst = 0.0f64;
    for (tones, m_t, mach) in [
        (Method::AlliedSignal, 1.2, 0.25),
        (Method::Heidmann, 0.8, 0.0),
        (Method::GeLargeFan, 1.1, 0.2),
    ] {
        let o = FanOptions {
            tones,
            ..Default::default()
        };
        let mut op = at_tip_mach(m_t);
        op.flight_mach = mach;
        let at = FanAtTime::new(&op, &d, &o, 1.0);
        let filter = ToneFilter::new(&bands, o.tone_filter_width);
        let (mut s, mut tl) = (FanSpectra::default(), Vec::new());
        let (m_t, _, m_r) = tip_machs(&op, &d);
        let cut = is_cut_off(o.cutoff, m_t, d.blades, d.vanes);
        for theta in [10.0, 50.0, 90.0, 130.0, 170.0] {
            at.spectra(theta, &bands, &filter, &mut s, &mut tl);
            let t = at.base.unwrap() + doppler_db(mach, theta);
            let f_b =
                d.blades as f64 * op.rotational_speed_hz / (1.0 - mach * theta.to_radians().cos());
            let l_ib = t + at.ib.0 + at.ib.1 + f3_broadband(o.broadband, Path::Inlet, theta);
            let mut rel = |a: f64, b: f64| worst = worst.max((a / b - 1.0).abs());
            for (j, band) in bands.iter().enumerate() {
                let direct = msp(l_ib + broadband_shape_db(o.broadband, band.centre_hz / f_b));
                rel(s.inlet_broadband[j], direct);
            }
            let l_it = t + at.it.0 + at.it.1 + f3_tones(tones, Path::Inlet, theta);
            for tone in tl.iter().filter(|x| x.path == Path::Inlet) {
                let h = tone.harmonic;
                let tcs = if tones == Method::GeLargeFan {
                    cleanup_db(o.cleanup, h, theta)
                } else {
                    0.0
                };
                let drop = harmonic_drop_db(tones, Path::Inlet, h, cut, false, m_r);
                rel(tone.msp_pa2, msp(l_it - drop - tcs));
            }
        }
    }
    assert!(worst < 1e-14, "largest relative difference {worst:e}");
}
