mod common;
use anopp_core::table::{Column, Table};
use anopp_core::units::Dim;
use common::{attr_of, check_well_formed};
use report::axis::coord;
use report::{observer_data, observer_plots, spectrum_axes, time_axes, Scale};

const OBS1: &str = "MIC 1";
const OBS2: &str = "A&B <2>";

/// A flyover for OBS1 (t = 0 … 20 s, peak at 10 s) and a single sample for
/// OBS2.
fn levels() -> Table {
    let mut obs = Vec::new();
    let mut t = Vec::new();
    let mut pnlt = Vec::new();
    let mut pnl = Vec::new();
    let mut la = Vec::new();
    let mut tone = Vec::new();
    for i in 0..=40 {
        let ti = 0.5 * i as f64;
        let p = 100.0 - 0.2 * (ti - 10.0) * (ti - 10.0);
        obs.push(OBS1.to_string());
        t.push(ti);
        pnlt.push(p);
        pnl.push(p - 1.5);
        la.push(p - 13.0);
        tone.push(if i == 20 { 2500.0 } else { 0.0 });
    }
    obs.push(OBS2.to_string());
    t.push(3.0);
    pnlt.push(80.0);
    pnl.push(79.0);
    la.push(67.0);
    tone.push(0.0);
    Table::new("levels.csv")
        .with(Column::text("observer", obs))
        .with(Column::real("time", Dim::Time, t))
        .with(Column::real(
            "oaspl",
            Dim::Decibel,
            la.iter().map(|x| x + 5.0).collect(),
        ))
        .with(Column::real("la", Dim::DecibelA, la.clone()))
        .with(Column::real("ld", Dim::DecibelD, la))
        .with(Column::real("pnl", Dim::PerceivedNoise, pnl))
        .with(Column::real("pnlt", Dim::TonePerceivedNoise, pnlt))
        .with(Column::real(
            "tone_correction",
            Dim::Decibel,
            tone.iter()
                .map(|&f| if f > 0.0 { 1.5 } else { 0.0 })
                .collect(),
        ))
        .with(Column::real("tone_band", Dim::Frequency, tone))
}

fn epnl() -> Table {
    Table::new("epnl")
        .with(Column::text("observer", vec![OBS1.into(), OBS2.into()]))
        .with(Column::real(
            "epnl",
            Dim::EffectivePerceivedNoise,
            vec![95.34, 72.0],
        ))
        .with(Column::real(
            "pnltm",
            Dim::TonePerceivedNoise,
            vec![100.0, 80.0],
        ))
        .with(Column::real("t_pnltm", Dim::Time, vec![10.0, 3.0]))
        .with(Column::real("t_10db_start", Dim::Time, vec![3.0, 3.0]))
        .with(Column::real("t_10db_end", Dim::Time, vec![17.0, 3.0]))
        .with(Column::real(
            "duration_correction",
            Dim::Decibel,
            vec![-2.1, -8.0],
        ))
        .with(Column::real(
            "pnlt_initial",
            Dim::TonePerceivedNoise,
            vec![80.0, 80.0],
        ))
        .with(Column::real(
            "pnlt_final",
            Dim::TonePerceivedNoise,
            vec![80.0, 80.0],
        ))
        .with(Column::text(
            "complete",
            vec!["true".into(), "false".into()],
        ))
}

/// Spectra of OBS1 at 9.5, 10 and 10.5 s, bands 50 Hz … 10 kHz.
fn spectra() -> Table {
    let mut obs = Vec::new();
    let mut t = Vec::new();
    let mut band = Vec::new();
    let mut freq = Vec::new();
    let mut spl = Vec::new();
    for &ti in &[9.5, 10.0, 10.5] {
        for b in anopp_core::bands::noy_bands() {
            obs.push(OBS1.to_string());
            t.push(ti);
            band.push(b.nominal_hz);
            freq.push(b.centre_hz);
            let tone = if b.nominal_hz == 2500.0 { 8.0 } else { 0.0 };
            spl.push(85.0 - 0.5 * (b.n as f64 - 30.0).abs() + tone + (ti - 10.0));
        }
    }
    Table::new("spectra")
        .with(Column::text("observer", obs))
        .with(Column::real("time", Dim::Time, t))
        .with(Column::real("band", Dim::Frequency, band))
        .with(Column::real("frequency", Dim::Frequency, freq))
        .with(Column::real("spl", Dim::Decibel, spl))
}

/// Minimal well-formedness check: balanced, properly nested tags, quoted
/// attributes, and only known entities in text.
#[test]
fn same_input_same_bytes() {
    let (l, e, s) = (levels(), epnl(), spectra());
    let a = observer_plots(&l, &e, Some(&s)).unwrap();
    let b = observer_plots(&l.clone(), &e.clone(), Some(&s.clone())).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.len(), 2);
    assert_eq!(a[0].observer, OBS1);
    assert_eq!(a[1].observer, OBS2);
}

#[test]
fn well_formed_with_names_and_epnl() {
    let plots = observer_plots(&levels(), &epnl(), Some(&spectra())).unwrap();
    for p in &plots {
        check_well_formed(&p.svg);
    }
    assert!(plots[0]
        .svg
        .contains("Observer MIC 1 \u{2014} EPNL 95.3 EPNdB"));
    assert!(plots[0].svg.contains("PNLTM 100.0 TPNdB at 10.00 s"));
    assert!(plots[0].svg.contains("3.00 s</text>"));
    assert!(plots[0].svg.contains("17.00 s</text>"));
    // Names are escaped.
    assert!(plots[1].svg.contains("Observer A&amp;B &lt;2&gt;"));
    assert!(plots[1]
        .svg
        .contains("EPNL 72.0 EPNdB (10-dB-down window incomplete)"));
    check_well_formed(&observer_plots(&levels(), &epnl(), None).unwrap()[1].svg);
}

#[test]
fn pnltm_marker_and_window_follow_the_axis_transform() {
    let (l, e, s) = (levels(), epnl(), spectra());
    let data = observer_data(&l, &e, Some(&s)).unwrap();
    let plots = observer_plots(&l, &e, Some(&s)).unwrap();
    let (xa, ya) = time_axes(&data[0]);
    // Times 0…20 s with a 2 s step; levels 80…100 dB widened to 10-dB steps.
    assert_eq!((xa.lo, xa.hi, xa.scale), (0.0, 20.0, Scale::Linear));
    assert_eq!((xa.px_lo, xa.px_hi), (70.0, 790.0));
    assert!(ya.px_lo > ya.px_hi, "levels plot upwards");
    assert!(ya.lo <= 77.0 && ya.hi > 100.0);
    let svg = &plots[0].svg;
    // Independent of the transform code: 70 + 10/20 · 720.
    assert_eq!(attr_of(svg, "pnltm-marker", "cx"), "430.00");
    assert_eq!(attr_of(svg, "pnltm-marker", "cx"), coord(xa.map(10.0)));
    assert_eq!(attr_of(svg, "pnltm-marker", "cy"), coord(ya.map(100.0)));
    // Window from 3 s to 17 s: x = 70 + 3/20 · 720 = 178, width 504.
    assert_eq!(attr_of(svg, "ten-db-window", "x"), "178.00");
    assert_eq!(attr_of(svg, "ten-db-window", "width"), "504.00");
    assert_eq!(attr_of(svg, "ten-db-end", "x1"), coord(xa.map(17.0)));
    assert_eq!(attr_of(svg, "pnltm-minus-10", "y1"), coord(ya.map(90.0)));
    // First PNLT point is (0 s, 80 TPNdB).
    let pts = attr_of(svg, "series-pnlt", "points");
    let first = pts.split(' ').next().unwrap();
    assert_eq!(first, format!("70.00,{}", coord(ya.map(80.0))));
    assert_eq!(pts.split(' ').count(), 41);
}

#[test]
fn spectrum_at_pnltm_with_tone_band() {
    let (l, e, s) = (levels(), epnl(), spectra());
    let data = observer_data(&l, &e, Some(&s)).unwrap();
    let sp = data[0].spectrum.clone().unwrap().unwrap();
    assert_eq!(sp.time_s, 10.0);
    assert_eq!(sp.bands.len(), 24);
    assert_eq!(data[0].tone_band_hz, Some(2500.0));
    let (fa, la) = spectrum_axes(&data[0]).unwrap();
    assert_eq!(fa.scale, Scale::Log10);
    let (lo50, _) = anopp_core::bands::Band::from_hz(50.0).unwrap().edges_hz();
    let (_, hi10k) = anopp_core::bands::Band::from_hz(10000.0)
        .unwrap()
        .edges_hz();
    assert_eq!((fa.lo, fa.hi), (lo50, hi10k));
    assert!(la.lo < 79.0 && la.hi >= 93.0);
    let svg = &observer_plots(&l, &e, Some(&s)).unwrap()[0].svg;
    assert!(svg.contains("1/3-octave spectrum at PNLTM (t = 10.00 s)"));
    // Tone marker at the exact centre of the 2.5 kHz band (n = 34) on the log axis.
    let c = 10f64.powf(3.4);
    assert_eq!(attr_of(svg, "tone-marker", "x1"), coord(fa.map(c)));
    assert!(svg.contains("tone band 2500 Hz"));
    // The tone band's bar reaches its level (85 − 2 + 8 = 91 dB).
    assert_eq!(attr_of(svg, "tone-band", "y"), coord(la.map(91.0)));
    // Nominal labels of octave bands.
    for lab in [">63<", ">125<", ">1k<", ">8k<"] {
        assert!(svg.contains(lab), "missing band label {lab}");
    }
    assert_eq!(svg.matches("class=\"band\"").count(), 24);
}

#[test]
fn nearest_spectrum_when_no_exact_time() {
    let (l, mut e, s) = (levels(), epnl(), spectra());
    // PNLTM at 10.6 s: the 10.5 s spectrum is the nearest.
    if let anopp_core::table::ColumnData::Real(v) = &mut e.columns[3].data {
        v.make_mut()[0] = 10.6;
    }
    let data = observer_data(&l, &e, Some(&s)).unwrap();
    assert_eq!(
        data[0].spectrum.as_ref().unwrap().as_ref().unwrap().time_s,
        10.5
    );
    let svg = &observer_plots(&l, &e, Some(&s)).unwrap()[0].svg;
    assert!(svg.contains("at t = 10.50 s (nearest to t(PNLTM) = 10.60 s)"));
}

#[test]
fn single_sample_and_missing_spectrum_are_handled() {
    let (l, e, s) = (levels(), epnl(), spectra());
    let plots = observer_plots(&l, &e, Some(&s)).unwrap();
    let svg = &plots[1].svg;
    check_well_formed(svg);
    assert!(svg.contains("id=\"no-spectrum\""));
    assert!(svg.contains("class=\"series-pnlt-point\""));
    let d = &observer_data(&l, &e, Some(&s)).unwrap()[1];
    let (xa, ya) = time_axes(d);
    assert!(xa.lo < 3.0 && xa.hi > 3.0, "a single time is padded");
    assert!(ya.lo <= 67.0 && ya.hi > 80.0);
    assert_eq!(attr_of(svg, "pnltm-marker", "cx"), coord(xa.map(3.0)));
    assert!(spectrum_axes(d).is_none());
    // Without a spectra table there is no bottom panel at all.
    let plots = observer_plots(&l, &e, None).unwrap();
    assert!(plots[0].svg.contains("height=\"440.00\""));
    assert!(!plots[0].svg.contains("spectrum-panel"));
}

#[test]
fn missing_columns_are_named() {
    let mut l = levels();
    l.columns
        .retain(|c| c.name() != "time_s" && c.name() != "pnlt_tpndb");
    let err = observer_plots(&l, &epnl(), None).unwrap_err();
    assert!(
        err.message.contains("levels table (levels.csv)"),
        "{}",
        err.message
    );
    assert!(err.message.contains("`time_s`"), "{}", err.message);
    assert!(err.message.contains("`pnlt_tpndb`"), "{}", err.message);

    let mut e = epnl();
    e.columns.retain(|c| c.name() != "t_pnltm_s");
    let err = observer_plots(&levels(), &e, None).unwrap_err();
    assert!(err.message.contains("epnl table"), "{}", err.message);
    assert!(err.message.contains("`t_pnltm_s`"), "{}", err.message);

    let mut s = spectra();
    s.columns.retain(|c| c.name() != "spl_db");
    let err = observer_plots(&levels(), &epnl(), Some(&s)).unwrap_err();
    assert!(
        err.message.contains("received_spectra table"),
        "{}",
        err.message
    );
    assert!(err.message.contains("`spl_db`"), "{}", err.message);

    // Optional columns may be absent.
    let mut e = epnl();
    e.columns
        .retain(|c| !matches!(c.name().as_str(), "complete" | "duration_correction_db"));
    let mut l = levels();
    l.columns
        .retain(|c| !matches!(c.name().as_str(), "pnl_pndb" | "la_dba" | "tone_band_hz"));
    let plots = observer_plots(&l, &e, Some(&spectra())).unwrap();
    check_well_formed(&plots[0].svg);
    assert!(!plots[0].svg.contains("series-pnl\""));
    assert!(!plots[0].svg.contains("tone-marker"));
}

#[test]
fn bad_data_is_an_error_not_a_panic() {
    // Observer in epnl without levels rows.
    let mut l = levels();
    l = l.filter_rows(&(0..l.rows()).map(|i| i < 41).collect::<Vec<_>>());
    let err = observer_plots(&l, &epnl(), None).unwrap_err();
    assert!(err.message.contains("A&B <2>") && err.message.contains("levels table"));

    // Non-finite level.
    let mut l = levels();
    for c in &mut l.columns {
        if c.name() == "pnlt_tpndb" {
            if let anopp_core::table::ColumnData::Real(v) = &mut c.data {
                v.make_mut()[5] = f64::NAN;
            }
        }
    }
    let err = observer_plots(&l, &epnl(), None).unwrap_err();
    assert!(err.message.contains("pnlt_tpndb") && err.message.contains("row 6"));

    // Not a 1/3-octave band.
    let mut s = spectra();
    if let anopp_core::table::ColumnData::Real(v) = &mut s.columns[2].data {
        v.make_mut()[30] = 1100.0;
    }
    let err = observer_plots(&levels(), &epnl(), Some(&s)).unwrap_err();
    assert!(err.message.contains("MIC 1") && err.message.contains("1100"));

    // Empty tables give no plots.
    let empty_l = levels().filter_rows(&[false; 42]);
    let empty_e = epnl().filter_rows(&[false, false]);
    assert!(observer_plots(&empty_l, &empty_e, None).unwrap().is_empty());
}
