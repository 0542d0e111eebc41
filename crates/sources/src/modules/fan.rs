//! FAN as a deck module: Heidmann fan noise (manual 8.1) with the GE
//! large-fan and AlliedSignal revisions; the physics is [`crate::fan`].
//!
//! Input `fan` (default table `fan_parameters`, FNP's output or a LOADed
//! table of the same columns, one row per source time): `time_s`,
//! `entrance_mass_flow_kg_s` (ṁ), `rotational_speed_hz` (N, rev/s),
//! `temperature_rise_k` (ΔT across the fan), `aircraft_mach` (M∞),
//! `ambient_sound_speed_m_s` (c∞), `ambient_density_kg_m3` (ρ∞).
//!
//! Outputs, source tables in PRO's form (`source_time_s, band_hz,
//! theta_deg, spl_db, source_radius_m`; all engines together, lossless at
//! `source_radius`): `fan_inlet` (inlet broadband + inlet tones +
//! combination tones), `fan_discharge` (discharge broadband + discharge
//! tones), and each component alone: `fan_inlet_broadband`,
//! `fan_inlet_tones`, `fan_discharge_broadband`, `fan_discharge_tones`,
//! `fan_combination_tones`. `fan_tones`: the rotor–stator tones at their
//! own frequencies (`source_time_s, theta_deg, path` (inlet/discharge),
//! `harmonic, frequency_hz, spl_db`), before band assignment: PRO's
//! optional `tones` input carries them at their own frequencies to the
//! observers and adds each to the band that contains it
//! (`propagation::tones`; with `fan_inlet_broadband` /
//! `fan_discharge_broadband` as PRO's `source` and `tone_path = "inlet"` /
//! `"discharge"`, so that the tones are not counted twice). The frequencies
//! are h·B N/(1 − M∞ cos θ), the tone heard at polar angle θ, so PRO shifts
//! them no further. SUP does not act on this table: liner suppression of
//! the tones is only in the band tables.

use super::{bands, thetas, ENGINES, HIGHEST_BAND, LOWEST_BAND, SOURCE_RADIUS, THETAS};
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::{Column, Dim, Error, Result, Table};

use crate::fan::{
    tip_machs, AmbientScaling, CutoffRule, FanAtTime, FanDesign, FanOperating, FanOptions,
    FanSpectra, FlightCleanup, InletToneForm, Method, Path, ToneFilter,
};
use crate::spectrum::{SourceSpectra, P_REF_PA};

/// The FAN deck module.
pub struct Fan;

const METHODS: &[&str] = &["heidmann", "ge-large-fan", "allied-signal"];

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new("diameter", ParamKind::Real(Dim::Length), ParamDefault::Required, "fan tip diameter D")
        .range(0.1, 10.0, Severity::Warn),
    ParamSpec::new("inlet_area", ParamKind::Real(Dim::Area), ParamDefault::Required, "fan inlet (face) area A_f, for the axial Mach number M_x = ṁ/(ρ∞c∞A_f)")
        .range(0.005, 80.0, Severity::Warn),
    ParamSpec::new("blades", ParamKind::Int, ParamDefault::Required, "rotor blade number B")
        .range(2.0, 200.0, Severity::Error),
    ParamSpec::new("vanes", ParamKind::Int, ParamDefault::Required, "stator vane number V")
        .range(1.0, 400.0, Severity::Error),
    ParamSpec::new("rotor_stator_spacing", ParamKind::Real(Dim::Percent), ParamDefault::Required, "rotor–stator spacing RSS, % of rotor chord")
        .range(10.0, 1000.0, Severity::Warn),
    ParamSpec::new("design_tip_mach", ParamKind::Real(Dim::None), ParamDefault::Required, "design relative tip Mach number M_d")
        .range(0.3, 2.5, Severity::Warn),
    ParamSpec::new("inlet_guide_vanes", ParamKind::Bool, ParamDefault::Bool(false), "inlet guide vanes: +3 dB discharge broadband, +6 dB discharge tones, harmonics fall 3(h+1) dB, −5 dB combination tones"),
    ParamSpec::new("inlet_distortion", ParamKind::Bool, ParamDefault::Bool(false), "inlet flow distortion: RSS capped at 100 % in F2 (not GE), and an inlet-tone increment falling 10 dB per harmonic (GE: no flight clean-up)"),
    ParamSpec::new("broadband_method", ParamKind::Choice(METHODS), ParamDefault::Text("heidmann"), "broadband constants: Heidmann 1975/79, GE large fan (CR-195480), AlliedSignal (CR-198300)"),
    ParamSpec::new("tone_method", ParamKind::Choice(METHODS), ParamDefault::Text("heidmann"), "rotor–stator and combination tone constants"),
    ParamSpec::new("inlet_tone_form", ParamKind::Choice(&["1979", "1975"]), ParamDefault::Text("1979"), "Heidmann inlet-tone F1 for M_d > 1: the 1979 revision (default) or the 1975 form with 20 log10 M_d in the second branch"),
    ParamSpec::new("flight_cleanup", ParamKind::Choice(&["none", "takeoff", "approach"]), ParamDefault::Text("takeoff"), "GE flight clean-up (TCS) table subtracted from the first two inlet tone harmonics (GE tones, clean inflow: inlet_distortion = false)"),
    ParamSpec::new("cutoff", ParamKind::Choice(&["heidmann", "none"]), ParamDefault::Text("heidmann"), "cut-off rule of the fundamental: δ = |M_t/(1 − V/B)| < 1.05 and M_t < 1 lowers it 8 dB; or never cut off"),
    ParamSpec::new("harmonics", ParamKind::Int, ParamDefault::Int(10), "number of rotor–stator tone harmonics")
        .range(1.0, 50.0, Severity::Error),
    ParamSpec::new("combination_tones", ParamKind::Bool, ParamDefault::Bool(true), "combination tones (M_r > 1 only)"),
    ParamSpec::new("tone_filter_width", ParamKind::Real(Dim::None), ParamDefault::Real(1.0), "w of ANOPP's trapezoidal tone-to-band filter: 1 puts a tone whole in its band, 0 is triangular")
        .range(0.0, 1.0, Severity::Error),
    ParamSpec::new("ambient_scaling", ParamKind::Choice(&["anopp", "none"]), ParamDefault::Text("anopp"), "scale levels by (ρ∞c∞²/ρ_sl c_sl²)² (ANOPP) or not"),
    ENGINES,
    SOURCE_RADIUS,
    THETAS,
    LOWEST_BAND,
    HIGHEST_BAND,
];

const INPUTS: &[TableSlot] = &[TableSlot::required(
    "fan",
    "fan_parameters",
    "time_s, entrance_mass_flow_kg_s, rotational_speed_hz, temperature_rise_k, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3 (FNP output)",
)];

const SOURCE_FORM: &str = "source_time_s, band_hz, theta_deg, spl_db, source_radius_m";

const OUTPUTS: &[TableSlot] = &[
    TableSlot::required("inlet", "fan_inlet", "inlet broadband + inlet tones + combination tones: source_time_s, band_hz, theta_deg, spl_db, source_radius_m"),
    TableSlot::required("discharge", "fan_discharge", "discharge broadband + discharge tones: source_time_s, band_hz, theta_deg, spl_db, source_radius_m"),
    TableSlot::required("inlet_broadband", "fan_inlet_broadband", SOURCE_FORM),
    TableSlot::required("inlet_tones", "fan_inlet_tones", SOURCE_FORM),
    TableSlot::required("discharge_broadband", "fan_discharge_broadband", SOURCE_FORM),
    TableSlot::required("discharge_tones", "fan_discharge_tones", SOURCE_FORM),
    TableSlot::required("combination_tones", "fan_combination_tones", SOURCE_FORM),
    TableSlot::required("tones", "fan_tones", "source_time_s, theta_deg, path, harmonic, frequency_hz, spl_db: each rotor–stator tone at its frequency"),
];

/// SPL of a table where nothing radiates (PRO's floor).
const FLOOR_DB: f64 = -100.0;

fn method(p: &Params, key: &str) -> Result<Method> {
    Ok(match p.text(key)? {
        "ge-large-fan" => Method::GeLargeFan,
        "allied-signal" => Method::AlliedSignal,
        _ => Method::Heidmann,
    })
}

fn options(p: &Params) -> Result<FanOptions> {
    Ok(FanOptions {
        broadband: method(p, "broadband_method")?,
        tones: method(p, "tone_method")?,
        inlet_tone_form: match p.text("inlet_tone_form")? {
            "1975" => InletToneForm::Tm1975,
            _ => InletToneForm::Tm1979,
        },
        cleanup: match p.text("flight_cleanup")? {
            "none" => FlightCleanup::None,
            "approach" => FlightCleanup::Approach,
            _ => FlightCleanup::Takeoff,
        },
        cutoff: match p.text("cutoff")? {
            "none" => CutoffRule::Never,
            _ => CutoffRule::Heidmann,
        },
        harmonics: p.int("harmonics")? as usize,
        combination_tones: p.bool("combination_tones")?,
        tone_filter_width: p.real("tone_filter_width")?,
        ambient: match p.text("ambient_scaling")? {
            "none" => AmbientScaling::None,
            _ => AmbientScaling::Anopp,
        },
    })
}

fn design(p: &Params) -> Result<FanDesign> {
    Ok(FanDesign {
        blades: p.int("blades")? as u32,
        vanes: p.int("vanes")? as u32,
        rss_percent: p.real("rotor_stator_spacing")?,
        design_tip_mach: p.real("design_tip_mach")?,
        inlet_guide_vanes: p.bool("inlet_guide_vanes")?,
        inlet_distortion: p.bool("inlet_distortion")?,
        diameter_m: p.real("diameter")?,
        inlet_area_m2: p.real("inlet_area")?,
    })
}

/// The columns of the fan input, checked finite (and positive where the
/// physics divides by them).
fn column<'a>(t: &'a Table, name: &str, positive: bool) -> Result<&'a [f64]> {
    let v = t.real(name)?;
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() || (positive && x <= 0.0) || x < 0.0 {
            return Err(Error::input(format!(
                "{}: {}: `{name}` = {x}: expected a finite number{}",
                t.origin,
                t.row_label(i),
                if positive { " > 0" } else { " ≥ 0" }
            )));
        }
    }
    Ok(v)
}

/// The operating columns FAN reads from its `fan` table, row by row:
/// time, mass flow, rotational speed, temperature rise, flight Mach, sound
/// speed, density (run and check).
#[allow(clippy::type_complexity)]
fn fan_columns(t: &Table) -> Result<(Vec<f64>, [&[f64]; 6])> {
    if t.rows() == 0 {
        return Err(Error::input(format!(
            "{}: the fan table has no rows",
            t.origin
        )));
    }
    let time = column(t, schema::TIME_S, false)?.to_vec();
    let m_dot = column(t, "entrance_mass_flow_kg_s", false)?;
    let n = column(t, "rotational_speed_hz", false)?;
    let dt = t.real("temperature_rise_k")?;
    if let Some(i) = dt.iter().position(|x| !x.is_finite()) {
        return Err(Error::input(format!(
            "{}: {}: `temperature_rise_k` = {}: expected a finite number",
            t.origin,
            t.row_label(i),
            dt[i]
        )));
    }
    let mach = column(t, "aircraft_mach", false)?;
    let c = column(t, "ambient_sound_speed_m_s", true)?;
    let rho = column(t, "ambient_density_kg_m3", true)?;
    if let Some(i) = mach.iter().position(|m| *m >= 1.0) {
        return Err(Error::input(format!(
            "{}: {}: `aircraft_mach` = {}: the fan method needs M∞ < 1",
            t.origin,
            t.row_label(i),
            mach[i]
        )));
    }
    if time.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::input(format!(
            "{}: `time_s` must increase from row to row",
            t.origin
        )));
    }
    Ok((time, [m_dot, n, dt, mach, c, rho]))
}

impl Module for Fan {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "FAN",
            title: "Fan Noise Module (Heidmann; GE, AlliedSignal revisions)",
            section: "8.1",
            summary: "Fan noise by Heidmann's method (TM X-71763; Part 2 §8.1) at each source time and polar \
             angle: inlet and discharge broadband, inlet and discharge rotor–stator tones and \
             combination tones, L = T + F1(M_r, M_d) + F2(RSS) + F3(θ) + C(IGV) with the base term \
             T = 10 log10[(ΔT/1 °R)² (ṁ/1 lbm/s)/(r_s/1 m)²] − 40 log10(1 − M∞cos θ) + 20 log10[ρ∞c∞²/ρ_sl c_sl²] \
             (ANOPP's units and ambient scaling; `sources::fan` gives the evidence), broadband \
             shape FLOG(f/f_b), tones at h·f_b (f_b = BN/(1 − M∞cos θ)) with the cut-off rule and \
             harmonic fall-off, each put whole in the band containing it (ANOPP's trapezoidal \
             filter, w = 1). Constants per component family by `broadband_method` and `tone_method`: \
             Heidmann (1979 inlet-tone form by default), GE large fan (NASA CR-195480, with flight \
             clean-up tables), AlliedSignal (NASA CR-198300); all as tabulated in the MIT-licensed \
             pyNA code (no primary report was readable), with the departures listed in \
             `sources::fan`: Heidmann's combination-tone breaks where its lines meet (1.146, 1.322, \
             1.61, not pyNA's discontinuous 1.14, 1.25), combination tones on the inlet only, \
             Krejsa's variant left out (report not identified). Derived: M_t = πND/c∞, \
             M_x = ṁ/(ρ∞c∞A_f), M_r = √(M_t² + M_x²). Levels lossless at `source_radius`, for \
             `engines` engines; outside 0…180° or the band range nothing is computed. A source \
             time with ΔT ≤ 0 or ṁ = 0 radiates nothing (−100 dB). The GE flight clean-up is \
             applied to clean inflow (no inlet distortion), as pyNA's comments describe the method \
             (its code applies it only with distortion); the AlliedSignal discharge-broadband directivity has 0 dB at θ = 0° as tabulated there. \
             Evidence for the units and the scaling: on the STCA takeoff (deck \
             decks/validation/stca_fan_source.toml) the fan-discharge EPNL comes out +0.25 / +0.18 \
             EPNdB from NASA ANOPP's (lateral / flyover), +0.58 / +0.94 without the ambient scaling, \
             and SI reference units would put it about 8.5 EPNdB low.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        bands(p)?;
        thetas(p)?;
        // The advisory ranges warn; these would make a logarithm or a
        // Mach number meaningless.
        for key in [
            "diameter",
            "inlet_area",
            "rotor_stator_spacing",
            "design_tip_mach",
            "source_radius",
        ] {
            let x = p.real(key)?;
            if x <= 0.0 {
                return Err(Error::input(format!(
                    "{}: expected a number > 0, found {x}",
                    p.where_(key)
                )));
            }
        }
        Ok(Vec::new())
    }
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        match role {
            "fan" => fan_columns(t).map(|_| ()),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let (o, d, bands, thetas) = (options(p)?, design(p)?, bands(p)?, thetas(p)?);
        let radius = p.real("source_radius")?;
        let engines = p.int("engines")? as f64;
        let t = ctx.input("fan")?;
        let (time, [m_dot, n, dt, mach, c, rho]) = fan_columns(t)?;
        // Seven tables of the size of the source grid: only those read
        // afterwards are made (a deck usually reads inlet and discharge),
        // the sums as each grid point is found (no component kept for them).
        let roles = [
            "inlet",
            "discharge",
            "inlet_broadband",
            "inlet_tones",
            "discharge_broadband",
            "discharge_tones",
            "combination_tones",
        ];
        let mut out: Vec<Option<SourceSpectra>> = roles
            .iter()
            .map(|r| {
                ctx.wants(r).then(|| {
                    SourceSpectra::zeros(
                        time.clone(),
                        bands.clone(),
                        thetas.clone(),
                        vec![],
                        radius,
                    )
                })
            })
            .collect();
        let (mut tt, mut tth, mut tpath, mut th, mut tf, mut tl) = (
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
        );
        let mut silent = 0usize;
        let mut supersonic = 0usize;
        let want_tones = ctx.wants("tones");
        let filter = ToneFilter::new(&bands, o.tone_filter_width);
        let (mut s, mut tones) = (FanSpectra::default(), Vec::new());
        for i in 0..time.len() {
            let op = FanOperating {
                temperature_rise_k: dt[i],
                mass_flow_kg_s: m_dot[i],
                rotational_speed_hz: n[i],
                flight_mach: mach[i],
                sound_speed_m_s: c[i],
                density_kg_m3: rho[i],
            };
            if !(dt[i] > 0.0 && m_dot[i] > 0.0) {
                silent += 1;
            }
            if tip_machs(&op, &d).2 > 1.0 {
                supersonic += 1;
            }
            let at = FanAtTime::new(&op, &d, &o, radius);
            for (k, &theta) in thetas.iter().enumerate() {
                at.spectra(theta, &bands, &filter, &mut s, &mut tones);
                for j in 0..bands.len() {
                    let ib = engines * s.inlet_broadband[j];
                    let it = engines * s.inlet_tones[j];
                    let db = engines * s.discharge_broadband[j];
                    let dt = engines * s.discharge_tones[j];
                    let ct = engines * s.combination_tones[j];
                    // In the order of the components' energy sums.
                    let values = [ib + it + ct, db + dt, ib, it, db, dt, ct];
                    for (o, v) in out.iter_mut().zip(values) {
                        if let Some(o) = o {
                            o.msp_pa2[[i, j, k, 0]] = v;
                        }
                    }
                }
                for tone in tones.iter().filter(|_| want_tones) {
                    let msp = engines * tone.msp_pa2;
                    tt.push(time[i]);
                    tth.push(theta);
                    tpath.push(match tone.path {
                        Path::Inlet => "inlet".to_string(),
                        Path::Discharge => "discharge".to_string(),
                    });
                    th.push(tone.harmonic as f64);
                    tf.push(tone.frequency_hz);
                    tl.push(if msp > 0.0 {
                        (10.0 * (msp / (P_REF_PA * P_REF_PA)).log10()).max(FLOOR_DB)
                    } else {
                        FLOOR_DB
                    });
                }
            }
        }
        if silent > 0 {
            ctx.warn(format!(
                "FAN: {silent} source times have ΔT ≤ 0 or ṁ = 0 and radiate nothing"
            ));
        }
        if supersonic > 0 && o.combination_tones {
            ctx.warn(format!(
                "FAN: {supersonic} source times have a supersonic relative tip (combination tones included)"
            ));
        }
        let label = ctx.label.clone();
        for (role, spectra) in roles.into_iter().zip(out) {
            if let Some(spectra) = spectra {
                ctx.output(role, spectra.into_table(&label, FLOOR_DB)?)?;
            }
        }
        if !want_tones {
            return Ok(());
        }
        let tones = Table::new("")
            .with(Column::real("source_time", Dim::Time, tt))
            .with(Column::real("theta", Dim::Angle, tth))
            .with(Column::text("path", tpath))
            .with(Column::real("harmonic", Dim::None, th))
            .with(Column::real("frequency", Dim::Frequency, tf))
            .with(Column::real("spl", Dim::Decibel, tl));
        ctx.output("tones", tones)
    }
}
