//! AFM as a deck module: Fink airframe noise (manual 8.8), the physics in
//! [`crate::airframe`].
//!
//! # Input `airframe_parameters`
//! One row per source time: ANP's output (manual 4.5: `time_s`,
//! `aircraft_mach`, `ambient_sound_speed_m_s`, `ambient_density_kg_m3`,
//! `ambient_viscosity_kg_m_s`, `landing_gear`, `flap_deg`) or the same
//! flight state under a trajectory's names (`mach`, `sound_speed_m_s`,
//! `density_kg_m3`, `viscosity_kg_m_s`, `gear_down`, `flap_deg`). Missing
//! gear or flap columns are taken from the keys `landing_gear` / `flap`.
//! M∞ must be in [0, 1), I_lg in [0, 1], δ_f in [−90°, 90°].
//!
//! # Geometry (deck keys, in the deck's units)
//! Wing `wing_area`, `wing_span` (b_w, the reference length), `wing_clean`,
//! `delta_wing`; horizontal tail `htail_*`, vertical tail `vtail_*`
//! (`_area`, `_span`, `_clean`); flaps `flap_area`, `flap_span`,
//! `flap_slots` (1–3); gears `nose_gear_*`, `main_gear_*` (`_diameter` tyre
//! diameter, `_strut_length`, `_wheels` 1, 2 or 4, `_count` number of such
//! gears). Only the geometry of the chosen components is needed.
//!
//! # Components
//! `components` lists what is summed into the one output table: `wing`,
//! `tail_h`, `tail_v`, `les` (slats), `tef` (flaps), `nose_gear`,
//! `main_gear`, and `lg` for both gears (the STCA `comp_lst` names). For a
//! component as its own table, run AFM again with that component alone.
//!
//! # Calibration (optional input `calibration`)
//! `band_hz, theta_deg, factor`: linear factors on mean-square pressure by
//! band and polar angle (as the STCA case's `airframe_hsr_calibration.csv`),
//! linear in θ between the table's angles and held at its ends; every
//! output band must be in the table. Applied to the components listed in
//! `calibrate` only (default none; a bound table with no `calibrate` is
//! not applied, with a warning). Not part of Fink's method.
//!
//! # Output `airframe_noise`
//! `source_time_s, band_hz, theta_deg, [phi_deg,] spl_db, source_radius_m`
//! ([`crate::SourceSpectra`]): lossless SPL at radius `source_radius`
//! (default 0.3048 m, ANOPP's 1 ft), bands `lowest_band`…`highest_band` (default
//! 50 Hz – 10 kHz) evaluated at the exact centres 10^(n/10), polar angles
//! `thetas` (default 10°, 20°, …, 170°). With `azimuths` the table carries
//! `phi_deg` at those azimuths and their mirror images −φ (the method is
//! even in φ; GEO's φ runs from −180° to 180°, and PRO holds the edge
//! value beyond a table's range, so give azimuths up to 180° to cover
//! observers above the aircraft); without, the spectra are those at the
//! single azimuth `azimuth` (default 0°, below the aircraft), for every
//! observer: ANOPP's STCA airframe spectra are of that form. A time with
//! no noise (M∞ = 0, flaps at 0°, gear up) is written as −100 dB.

use anopp_core::bands::Band;
use anopp_core::grid::interp1;
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::{Dim, Error, Result, Table};

use super::{angles, bands, HIGHEST_BAND, LOWEST_BAND};
use crate::airframe::{
    msp_pa2, Airframe, BandPowers, Component, ComponentAt, Flaps, FlightState, Gear, Surface,
};
use crate::SourceSpectra;

/// The AFM deck module.
pub struct Afm;

/// Level written where a component makes no noise, dB (as PRO's floor).
pub const FLOOR_DB: f64 = -100.0;

const fn len(key: &'static str, doc: &'static str) -> ParamSpec {
    ParamSpec::new(
        key,
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        doc,
    )
    .range(0.01, 200.0, Severity::Error)
}
const fn area(key: &'static str, doc: &'static str) -> ParamSpec {
    ParamSpec::new(key, ParamKind::Real(Dim::Area), ParamDefault::Optional, doc).range(
        0.01,
        5000.0,
        Severity::Error,
    )
}
const fn flag(key: &'static str, default: bool, doc: &'static str) -> ParamSpec {
    ParamSpec::new(key, ParamKind::Bool, ParamDefault::Bool(default), doc)
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "components",
        ParamKind::TextList,
        ParamDefault::Required,
        "components summed into the output: wing, tail_h, tail_v, les, tef, nose_gear, main_gear, lg (both gears)",
    ),
    ParamSpec::new(
        "calibrate",
        ParamKind::TextList,
        ParamDefault::Optional,
        "components the `calibration` table applies to (default none; the table is needed when any is named)",
    ),
    area("wing_area", "wing area S_w"),
    ParamSpec::new(
        "wing_span",
        ParamKind::Real(Dim::Length),
        ParamDefault::Required,
        "wing span b_w (reference length of every component)",
    )
    .range(0.01, 200.0, Severity::Error),
    flag("wing_clean", true, "wing aerodynamically clean (K = 7.075e-6; else 4.464e-5, +8 dB)"),
    flag("delta_wing", false, "delta wing: trailing-edge spectrum 0.613/1.35 (ANOPP), else 0.485/1.5"),
    area("htail_area", "horizontal-tail area"),
    len("htail_span", "horizontal-tail span"),
    flag("htail_clean", true, "horizontal tail aerodynamically clean"),
    area("vtail_area", "vertical-tail area"),
    len("vtail_span", "vertical-tail span (height)"),
    flag("vtail_clean", true, "vertical tail aerodynamically clean"),
    area("flap_area", "trailing-edge flap area S_f"),
    len("flap_span", "trailing-edge flap span b_f"),
    ParamSpec::new("flap_slots", ParamKind::Int, ParamDefault::Int(1), "number of flap slots: 1, 2 or 3")
        .range(1.0, 3.0, Severity::Error),
    len("nose_gear_diameter", "nose-gear tyre diameter d"),
    len("nose_gear_strut_length", "nose-gear strut length l"),
    ParamSpec::new("nose_gear_wheels", ParamKind::Int, ParamDefault::Int(2), "wheels per nose gear: 1, 2 or 4")
        .range(1.0, 4.0, Severity::Error),
    ParamSpec::new("nose_gear_count", ParamKind::Real(Dim::None), ParamDefault::Real(1.0), "number of nose gears N_ng")
        .range(0.0, 10.0, Severity::Error),
    len("main_gear_diameter", "main-gear tyre diameter d"),
    len("main_gear_strut_length", "main-gear strut length l"),
    ParamSpec::new("main_gear_wheels", ParamKind::Int, ParamDefault::Int(4), "wheels per main gear: 1, 2 or 4")
        .range(1.0, 4.0, Severity::Error),
    ParamSpec::new("main_gear_count", ParamKind::Real(Dim::None), ParamDefault::Real(2.0), "number of main gears N_mg")
        .range(0.0, 10.0, Severity::Error),
    ParamSpec::new(
        "landing_gear",
        ParamKind::Real(Dim::None),
        ParamDefault::Optional,
        "landing-gear position I_lg (0 up, 1 down) when the input has no gear column",
    )
    .range(0.0, 1.0, Severity::Error),
    ParamSpec::new(
        "flap",
        ParamKind::Real(Dim::Angle),
        ParamDefault::Optional,
        "flap deflection δ_f when the input has no flap_deg column",
    )
    .range(-90.0, 90.0, Severity::Error),
    ParamSpec::new(
        "thetas",
        ParamKind::RealList(Dim::Angle),
        ParamDefault::Optional,
        "polar angles θ of the output, increasing (default 10, 20, …, 170 deg)",
    )
    .range(0.0, 180.0, Severity::Error),
    ParamSpec::new(
        "azimuths",
        ParamKind::RealList(Dim::Angle),
        ParamDefault::Optional,
        "azimuths φ of the output, increasing (0 = below the aircraft), written with their mirror images −φ; the table then has phi_deg",
    )
    .range(-180.0, 180.0, Severity::Error),
    ParamSpec::new(
        "azimuth",
        ParamKind::Real(Dim::Angle),
        ParamDefault::Real(0.0),
        "the one azimuth φ the spectra are evaluated at when `azimuths` is not given",
    )
    .range(-180.0, 180.0, Severity::Error),
    LOWEST_BAND,
    HIGHEST_BAND,
    ParamSpec::new(
        "source_radius",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(0.3048),
        "source radius r_s the levels refer to",
    )
    .range(0.01, 100.0, Severity::Error),
];

const INPUTS: &[TableSlot] = &[
    TableSlot::required(
        "airframe_parameters",
        "airframe_parameters",
        "ANP output (time_s, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3, ambient_viscosity_kg_m_s, landing_gear, flap_deg) or a flight state (time_s, mach, sound_speed_m_s, density_kg_m3, viscosity_kg_m_s [, gear_down, flap_deg])",
    ),
    TableSlot::optional(
        "calibration",
        "airframe_calibration",
        "band_hz, theta_deg, factor: linear factors on ⟨p²⟩ applied to the `calibrate` components",
    ),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "airframe_noise",
    "airframe_noise",
    "source_time_s, band_hz, theta_deg, [phi_deg,] spl_db, source_radius_m",
)];

/// The chosen components, `lg` expanded, in [`Component::ALL`] order.
fn component_list(p: &Params, key: &str) -> Result<Option<Vec<Component>>> {
    let Some(names) = p.text_list(key)? else {
        return Ok(None);
    };
    let mut out = Vec::new();
    for n in names {
        let add: Vec<Component> = if n == "lg" {
            vec![Component::NoseGear, Component::MainGear]
        } else {
            vec![Component::from_name(n).ok_or_else(|| {
                Error::input(format!(
                    "{}: unknown component \"{n}\" (components: wing, tail_h, tail_v, les, tef, nose_gear, main_gear, lg)",
                    p.where_(key)
                ))
            })?]
        };
        for c in add {
            if out.contains(&c) {
                return Err(Error::input(format!(
                    "{}: component \"{}\" is named twice",
                    p.where_(key),
                    c.name()
                )));
            }
            out.push(c);
        }
    }
    out.sort();
    Ok(Some(out))
}

/// Geometry keys each component needs.
fn needs(c: Component) -> &'static [&'static str] {
    match c {
        Component::Wing | Component::Slats => &["wing_area"],
        Component::HorizontalTail => &["htail_area", "htail_span"],
        Component::VerticalTail => &["vtail_area", "vtail_span"],
        Component::Flaps => &["flap_area", "flap_span"],
        Component::NoseGear => &["nose_gear_diameter", "nose_gear_strut_length"],
        Component::MainGear => &["main_gear_diameter", "main_gear_strut_length"],
    }
}

fn wheels(p: &Params, key: &str) -> Result<u32> {
    match p.int(key)? {
        w @ (1 | 2 | 4) => Ok(w as u32),
        w => Err(Error::input(format!(
            "{}: {w} wheels: the method has 1-, 2- and 4-wheel gears",
            p.where_(key)
        ))),
    }
}

/// The geometry of the chosen components (0 for what is not needed).
fn airframe(p: &Params, comps: &[Component]) -> Result<Airframe> {
    let mut missing = vec![];
    for c in comps {
        for k in needs(*c) {
            if !p.is_given(k) && !missing.contains(k) {
                missing.push(k);
            }
        }
    }
    if !missing.is_empty() {
        return Err(Error::input(format!(
            "{}: AFM needs {} for components {}",
            p.where_("components"),
            missing
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", "),
            comps
                .iter()
                .map(|c| c.name())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let r = |k: &str| -> Result<f64> { Ok(p.opt_real(k)?.unwrap_or(1.0)) };
    let surface = |a: &str, b: &str, clean: &str| -> Result<Surface> {
        Ok(Surface {
            area_m2: r(a)?,
            span_m: r(b)?,
            clean: p.bool(clean)?,
        })
    };
    let gear = |pre: &str| -> Result<Gear> {
        Ok(Gear {
            tyre_diameter_m: r(&format!("{pre}_diameter"))?,
            strut_length_m: r(&format!("{pre}_strut_length"))?,
            wheels: wheels(p, &format!("{pre}_wheels"))?,
            count: p.real(&format!("{pre}_count"))?,
        })
    };
    Ok(Airframe {
        wing: surface("wing_area", "wing_span", "wing_clean")?,
        horizontal_tail: surface("htail_area", "htail_span", "htail_clean")?,
        vertical_tail: surface("vtail_area", "vtail_span", "vtail_clean")?,
        delta_wing: p.bool("delta_wing")?,
        flaps: Flaps {
            area_m2: r("flap_area")?,
            span_m: r("flap_span")?,
            slots: p.int("flap_slots")? as u32,
        },
        nose_gear: gear("nose_gear")?,
        main_gear: gear("main_gear")?,
    })
}

struct Setup {
    comps: Vec<Component>,
    calibrate: Vec<Component>,
    airframe: Airframe,
    bands: Vec<Band>,
    thetas: Vec<f64>,
    phis: Option<Vec<f64>>,
    phi: f64,
}

fn setup(p: &Params) -> Result<Setup> {
    let comps = component_list(p, "components")?.unwrap_or_default();
    if comps.is_empty() {
        return Err(Error::input(format!(
            "{}: name at least one component",
            p.where_("components")
        )));
    }
    let calibrate = component_list(p, "calibrate")?.unwrap_or_default();
    if let Some(x) = calibrate.iter().find(|x| !comps.contains(x)) {
        return Err(Error::input(format!(
            "{}: \"{}\" is not among the chosen components",
            p.where_("calibrate"),
            x.name()
        )));
    }
    let airframe = airframe(p, &comps)?;
    let bands = bands(p)?;
    let thetas =
        angles(p, "thetas")?.unwrap_or_else(|| (1..=17).map(|k| 10.0 * k as f64).collect());
    Ok(Setup {
        comps,
        calibrate,
        airframe,
        bands,
        thetas,
        phis: angles(p, "azimuths")?.map(|v| mirrored(&v)),
        phi: p.real("azimuth")?,
    })
}

/// Azimuths and their mirror images −φ, increasing: every directivity of
/// the method is even in φ, and PRO holds a table's edge value beyond its
/// range, so an observer on the other side must find its own φ.
fn mirrored(v: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = v.iter().flat_map(|&x| [x, -x]).collect();
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    out.iter().map(|x| x + 0.0).collect()
}

/// The calibration factors by band (table order of `bands`): θ nodes and
/// factors.
fn calibration(t: &Table, bands: &[Band]) -> Result<Vec<(Vec<f64>, Vec<f64>)>> {
    let (b, th, fac) = (
        t.real(schema::BAND_HZ)?,
        t.real(schema::THETA_DEG)?,
        t.real("factor")?,
    );
    let mut out = vec![(Vec::new(), Vec::new()); bands.len()];
    for i in 0..t.rows() {
        if !(fac[i].is_finite() && fac[i] >= 0.0 && th[i].is_finite()) {
            return Err(Error::input(format!(
                "{}: {}: factor {} at θ = {}: factors must be finite and ≥ 0",
                t.origin,
                t.row_label(i),
                fac[i],
                th[i]
            )));
        }
        let band = Band::from_hz(b[i]).ok_or_else(|| {
            Error::input(format!(
                "{}: {}: {} Hz is not a 1/3-octave band",
                t.origin,
                t.row_label(i),
                b[i]
            ))
        })?;
        if let Some(k) = bands.iter().position(|x| x.n == band.n) {
            out[k].0.push(th[i]);
            out[k].1.push(fac[i]);
        }
    }
    for (k, (ths, facs)) in out.iter_mut().enumerate() {
        if ths.is_empty() {
            return Err(Error::input(format!(
                "{}: no factors for the {} Hz band",
                t.origin, bands[k].nominal_hz
            )));
        }
        let mut idx: Vec<usize> = (0..ths.len()).collect();
        idx.sort_by(|&a, &b| ths[a].total_cmp(&ths[b]));
        let sorted: Vec<f64> = idx.iter().map(|&i| ths[i]).collect();
        if sorted.windows(2).any(|w| w[1] == w[0]) {
            return Err(Error::input(format!(
                "{}: the {} Hz band repeats an angle",
                t.origin, bands[k].nominal_hz
            )));
        }
        *facs = idx.iter().map(|&i| facs[i]).collect();
        *ths = sorted;
    }
    Ok(out)
}

/// One input column under ANP's name or the flight-state name.
fn column<'a>(t: &Table, names: &[&'a str]) -> Option<&'a str> {
    names.iter().copied().find(|n| t.has(n))
}

/// The flight state of every row of the input.
fn flight_states(t: &Table, p: &Params) -> Result<Vec<(f64, FlightState)>> {
    if t.rows() == 0 {
        return Err(Error::input(format!("{}: no rows", t.origin)));
    }
    let need = |names: &[&str]| -> Result<&[f64]> {
        let n = column(t, names).ok_or_else(|| {
            Error::input(format!(
                "{}: no column {} (columns are: {})",
                t.origin,
                names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(" or "),
                t.columns
                    .iter()
                    .map(|c| c.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        t.real(n)
    };
    let or_key = |names: &[&str], key: &str| -> Result<Vec<f64>> {
        match column(t, names) {
            Some(n) => Ok(t.real(n)?.to_vec()),
            None => match p.opt_real(key)? {
                Some(v) => Ok(vec![v; t.rows()]),
                None => Err(Error::input(format!(
                    "{}: no column `{}`; give it, or the AFM key `{key}`",
                    t.origin, names[0]
                ))),
            },
        }
    };
    let time = need(&["time_s"])?;
    let mach = need(&["aircraft_mach", "mach"])?;
    let c = need(&["ambient_sound_speed_m_s", "sound_speed_m_s"])?;
    let rho = need(&["ambient_density_kg_m3", "density_kg_m3"])?;
    let mu = need(&["ambient_viscosity_kg_m_s", "viscosity_kg_m_s"]).map_err(|e| {
        Error::input(format!(
            "{} (ANP computes the viscosity from the temperature: run it first)",
            e.message
        ))
    })?;
    let gear = or_key(&["landing_gear", "gear_down"], "landing_gear")?;
    let flap = or_key(&["flap_deg"], "flap")?;
    let mut out = Vec::with_capacity(t.rows());
    for i in 0..t.rows() {
        let bad = |what: &str, v: f64| {
            Error::input(format!(
                "{}: {} (t = {} s): {what} = {v}",
                t.origin,
                t.row_label(i),
                time[i]
            ))
        };
        if !time[i].is_finite() || (i > 0 && time[i] <= time[i - 1]) {
            return Err(bad("time (must increase)", time[i]));
        }
        if !(mach[i] >= 0.0 && mach[i] < 1.0) {
            return Err(bad("Mach number M∞ (must be in [0, 1))", mach[i]));
        }
        for (what, v) in [
            ("sound speed", c[i]),
            ("density", rho[i]),
            ("viscosity", mu[i]),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(bad(&format!("{what} (must be > 0)"), v));
            }
        }
        if !(0.0..=1.0).contains(&gear[i]) {
            return Err(bad("landing-gear position (must be in [0, 1])", gear[i]));
        }
        if !(-90.0..=90.0).contains(&flap[i]) {
            return Err(bad(
                "flap deflection in degrees (must be in [-90, 90])",
                flap[i],
            ));
        }
        out.push((
            time[i],
            FlightState {
                mach: mach[i],
                sound_speed_m_s: c[i],
                density_kg_m3: rho[i],
                viscosity_kg_m_s: mu[i],
                flap_deg: flap[i],
                gear_down: gear[i],
            },
        ));
    }
    Ok(out)
}

impl Module for Afm {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "AFM",
            title: "Airframe Noise Module (Fink)",
            section: "8.8",
            summary: "Fink's airframe noise, the sum of the chosen components: wing, horizontal- and vertical-tail trailing edges \
             (eqs 5-12; K = 7.075e-6 clean, 4.464e-5 not clean; trailing-edge spectrum as NASA's ANOPP pairs it: \
             delta wing 0.613(10S)^4((10S)^1.35+0.5)^-4, conventional 0.485(10S)^4((10S)^1.5+0.5)^-4, the reverse of \
             Fink's report, so these two are not normalised (band sums about 1.27 and 0.79); horizontal tail always \
             conventional), leading-edge slats (eqs 4, 13), trailing-edge flaps of 1-2 or 3 slots (eqs 14-19), nose and \
             main gear of 1, 2 or 4 wheels (eqs 20-29, strut constant 2.753e-4 as in pyNA's code, its docs print \
             2.735e-4; gear noise scaled by I_lg). <p²>* = Π* D F/(4π r_s*² (1 − M cos θ)^4), r_s* = r_s/b_w, × (ρc²)². \
             θ from the flight direction, φ = 0 below. No noise at M = 0 (written −100 dB). An optional calibration \
             table (band, θ, linear factor) applies to the `calibrate` components. Input: ANP's airframe parameters \
             or a trajectory's flight state; geometry as keys. Output in the source-table form PRO reads, with phi_deg \
             when `azimuths` is given. Departures and sources: crates/sources/src/airframe/mod.rs.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        setup(p)?;
        Ok(Vec::new())
    }
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        match role {
            "airframe_parameters" => flight_states(t, p).map(|_| ()),
            "calibration" => {
                // Read only when applied, as in run.
                let s = setup(p)?;
                if s.calibrate.is_empty() {
                    Ok(())
                } else {
                    calibration(t, &s.bands).map(|_| ())
                }
            }
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let s = setup(p)?;
        let states = flight_states(ctx.input("airframe_parameters")?, p)?;
        let table = ctx.try_input("calibration")?;
        let cal = match (table, s.calibrate.is_empty()) {
            (Some(t), false) => Some(calibration(t, &s.bands)?),
            (None, false) => {
                return Err(Error::input(format!(
                    "{}: names components to calibrate, but no `calibration` table is bound",
                    p.where_("calibrate")
                )))
            }
            (Some(t), true) => {
                if !p.is_given("calibrate") {
                    ctx.warn(format!(
                        "{}: a calibration table is bound, but `calibrate` names no components: not applied (say `calibrate = []` to silence this)",
                        t.origin
                    ));
                }
                None
            }
            (None, true) => None,
        };
        let radius = p.real("source_radius")?;
        let phis = s.phis.clone().unwrap_or_else(|| vec![s.phi]);
        let mut out = SourceSpectra::zeros(
            states.iter().map(|(t, _)| *t).collect(),
            s.bands.clone(),
            s.thetas.clone(),
            s.phis.clone().unwrap_or_default(),
            radius,
        );
        // Each component at a source time and angle once, then its spectrum
        // band by band (the same values as component by component per cell).
        // The calibration factor by angle and band (the same at every
        // source time), and whether each component takes it.
        let factors: Option<Vec<Vec<f64>>> = cal.as_ref().map(|c| {
            s.thetas
                .iter()
                .map(|&th| c.iter().map(|(x, y)| interp1(x, y, th)).collect())
                .collect()
        });
        let calibrated: Vec<bool> = s
            .comps
            .iter()
            .map(|c| cal.is_some() && s.calibrate.contains(c))
            .collect();
        let mut at = Vec::with_capacity(s.comps.len());
        let centres: Vec<f64> = s.bands.iter().map(|b| b.centre_hz).collect();
        let powers = BandPowers::new(&centres);
        for (it, (_, f)) in states.iter().enumerate() {
            for (ith, &th) in s.thetas.iter().enumerate() {
                for (iph, &ph) in phis.iter().enumerate() {
                    at.clear();
                    at.extend(
                        s.comps.iter().zip(&calibrated).map(|(&c, &k)| {
                            (k, ComponentAt::new(c, &s.airframe, f, th, ph, radius))
                        }),
                    );
                    for ib in 0..s.bands.len() {
                        let factor = factors.as_ref().map_or(1.0, |fs| fs[ith][ib]);
                        let mut sum = 0.0;
                        for (calibrated, component) in &at {
                            let v = component.msp_star_band(&powers, ib);
                            sum += if *calibrated { v * factor } else { v };
                        }
                        out.msp_pa2[[it, ib, ith, iph]] = msp_pa2(sum, f);
                    }
                }
            }
        }
        let table = out.into_table(&ctx.label, FLOOR_DB)?;
        ctx.output("airframe_noise", table)
    }
}
