//! PRO as a deck module (manual 5.1): PRO's parameters and tables (the
//! inputs, options and output documented in `crate::pro`), the geometry
//! table read into path points per observer, `crate::pro` and
//! `crate::tones` per observer in parallel, and the `received_spectra`
//! table.

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema::{self, real_column};
use anopp_core::table::{Column, Labels, LabelsBuilder, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use super::gra;
use crate::ground::GroundTable;
use crate::pro::{
    build_reflection_cache, outside_policy, received_spectra_shielded, tally_outside, Effects,
    OutsideStats, PathPoint, ProSettings, SPL_FLOOR_DB,
};

pub struct Pro;

/// PRO's parameters, shared with the footprint module.
pub const PRO_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "effects",
        ParamKind::Choice(&["none", "absorption", "ground", "both"]),
        ParamDefault::Text("both"),
        "manual options 1-4: spreading only, + absorption, + ground effect, + both",
    ),
    ParamSpec::new("source_radius", ParamKind::Real(Dim::Length), ParamDefault::Optional, "source radius r_s of the source tables (default: their source_radius_m column; one of the two is required, and they must agree)")
        .range(0.1, 100.0, Severity::Warn),
    gra::SUBBANDS,
    gra::FLOW_RESISTANCE,
    gra::INCOHERENCE,
    gra::SURFACE,
    ParamSpec::new(
        "ground_method",
        ParamKind::Choice(&["direct", "table", "cache"]),
        ParamDefault::Text("direct"),
        "evaluate eq (18) directly, interpolate the GRA table (input `ground_effects`), or cache the reflection coefficient (footprints)",
    ),
    ParamSpec::new(
        "source_system",
        ParamKind::Text,
        ParamDefault::Text("body"),
        "source coordinate system of GEO whose angles index the source tables",
    ),
    ParamSpec::new(
        "interpolation",
        ParamKind::Choice(&["energy", "db"]),
        ParamDefault::Text("energy"),
        "source-table interpolation in mean-square pressure (ANOPP) or in dB",
    ),
    ParamSpec::new(
        "outside_source",
        ParamKind::Choice(&["hold", "error"]),
        ParamDefault::Text("hold"),
        "emission times and angles outside a source table's range: hold the edge values (with a warning giving counts and ranges) or refuse the run",
    ),
    ParamSpec::new(
        "band_frequencies",
        ParamKind::Choice(&["exact", "nominal"]),
        ParamDefault::Text("exact"),
        "band frequencies behind subbands, absorption and ground effect: exact centres 10^(n/10) (NOTES 5.1) or the nominal labels (what ANOPP's STCA results follow)",
    ),
    ParamSpec::new(
        "lateral_attenuation",
        ParamKind::Choice(&["none", "wing-mounted", "fuselage-mounted", "propeller"]),
        ParamDefault::Text("none"),
        "SAE AIR 5662 lateral attenuation with the engine-installation term for this installation (community-noise work; replaces the ground effect, so effects must be \"none\" or \"absorption\"); off for certification-point predictions",
    ),
    ParamSpec::new(
        "absorption_frequency",
        ParamKind::Choice(&["subband", "band"]),
        ParamDefault::Text("subband"),
        "absorption at each subband frequency (manual) or at the band centre",
    ),
    ParamSpec::new(
        "absorption_table_frequencies",
        ParamKind::Choice(&["band", "arp866a"]),
        ParamDefault::Text("band"),
        "frequencies the absorption table's values belong to when interpolated at subbands: the band frequencies, or for an SAE ARP 866A table its evaluation frequencies above 4 kHz (4500, 5600, 7100, 9000 Hz …: the lower band edges of its Table 2; what ANOPP's STCA results follow)",
    ),
];

const INPUTS: &[TableSlot] = &[
    TableSlot::required("source", "source_noise", "source_time_s, band_hz, theta_deg, [phi_deg,] spl_db or msp_pa2 (several tables are summed)"),
    TableSlot::required("geometry", "geometry", "GEO output"),
    TableSlot::required("atmosphere", "atmosphere", "ATM output"),
    TableSlot::optional("absorption", "absorption", "ABS output (needed when absorption is on)"),
    TableSlot::optional("ground_effects", "ground_effects", "GRA output (used with ground_method = \"table\")"),
    TableSlot::optional("tones", "tones", "source_time_s, theta_deg, [path,] harmonic, frequency_hz, spl_db or msp_pa2: narrow-band tone lines (FAN's `fan_tones`), each propagated at its own frequency and added to the received band that contains it (crate::tones); the `source` tables must not hold them too"),
    TableSlot::optional("shielding", "shielding", "observer, source_time_s, band_hz, attenuation_db: shielding per named observer, applied to the source at the emission time (crate::shielding; several tables allowed)"),
];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "received_spectra",
    "received_spectra",
    "observer, time_s, band_hz, frequency_hz, spl_db",
)];

/// PRO's `component` name, if given: letters, digits, `_`, `-` or `.`
/// (it is written unquoted into CSV and used as a label).
pub fn component_name(p: &Params) -> Result<Option<&str>> {
    match p.opt_text("component")? {
        Some(c)
            if c.is_empty()
                || !c
                    .chars()
                    .all(|ch| ch.is_alphanumeric() || matches!(ch, '_' | '-' | '.')) =>
        {
            Err(Error::input(format!(
                "{}: \"{c}\": a component name is letters, digits, `_`, `-` or `.`",
                p.where_("component")
            )))
        }
        c => Ok(c),
    }
}

/// Settings from PRO's parameters.
pub fn pro_settings(p: &Params, ground_table: Option<GroundTable>) -> Result<ProSettings> {
    let effects = match p.text("effects")? {
        "none" => Effects {
            absorption: false,
            ground: false,
        },
        "absorption" => Effects {
            absorption: true,
            ground: false,
        },
        "ground" => Effects {
            absorption: false,
            ground: true,
        },
        _ => Effects {
            absorption: true,
            ground: true,
        },
    };
    let ground = gra::ground_effect_from_params(p, 1.225)?;
    let lateral = crate::lateral::EngineInstallation::from_name(p.text("lateral_attenuation")?)?;
    if lateral.is_some() && effects.ground {
        return Err(Error::input(format!(
            "{}: SAE AIR 5662 lateral attenuation includes the ground's effect; with it set effects = \"absorption\" or \"none\" (effects is \"{}\")",
            p.where_("lateral_attenuation"),
            p.text("effects")?
        )));
    }
    Ok(ProSettings {
        effects,
        // Resolved against the source tables by `resolve_source_radius`;
        // NaN until then, so it can never silently default.
        source_radius_m: p.opt_real("source_radius")?.unwrap_or(f64::NAN),
        subbands: ground.subbands,
        ground,
        ground_table,
        interpolate_in_db: p.text("interpolation")? == "db",
        absorption_at_subbands: p.text("absorption_frequency")? == "subband",
        absorption_table_arp866a: p.text("absorption_table_frequencies")? == "arp866a",
        nominal_frequencies: p.text("band_frequencies")? == "nominal",
        use_cache: p.text("ground_method")? == "cache",
        reflection_cache: None,
        lateral,
    })
}

/// PRO's own keys: the shared ones plus `component` and `tone_path` (not FPT's).
const PRO_OWN_PARAMS: [ParamSpec; PRO_PARAMS.len() + 2] = anopp_core::module::concat_params(&[
    PRO_PARAMS,
    &[
        ParamSpec::new(
            "component",
            ParamKind::Text,
            ParamDefault::Optional,
            "name of the noise component propagated (e.g. \"jet\"): written as a `component` column",
        ),
        ParamSpec::new(
            "tone_path",
            ParamKind::Text,
            ParamDefault::Optional,
            "with a `tones` table: only its lines whose `path` is this (FAN: \"inlet\" or \"discharge\")",
        ),
    ],
]);

/// The numeric columns PRO reads from GEO's geometry table.
const GEOMETRY_COLUMNS: [&str; 7] = [
    schema::TIME_S,
    schema::EMISSION_TIME_S,
    schema::DISTANCE_M,
    schema::POLAR_DEG,
    schema::AZIMUTH_DEG,
    schema::ELEVATION_DEG,
    schema::OBSERVER_HEIGHT_M,
];

impl Module for Pro {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "PRO",
            title: "Propagation Module",
            section: "5.1",
            summary: "Carries source noise tables (mean-square pressure at radius r_s against source time, band, θ, φ; \
             several tables summed) to each observer: interpolation at the emission time and angles of GEO's \
             geometry, spherical spreading and impedance change (eq 2), subband split (eqs 5-12), atmospheric \
             absorption from the ABS table averaged between source and observer height (eqs 13-14), ground \
             effects of Chien-Soroka (eqs 15-21, direct or from the GRA table), recombination (eq 22). \
             With `component` the output names the noise component (a `component` column) for SUM, LEV, EFF. \
             With `tones` (FAN's `fan_tones`) each narrow-band tone is propagated at its own frequency \
             (spreading, absorption and ground effect at f; no further Doppler shift: FAN's frequencies \
             are those heard at θ) and added to the received band that contains it (n = ⌊10 lg f + ½⌋).",
            params: &PRO_OWN_PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        pro_settings(p, None)?;
        component_name(p)?;
        Ok(Vec::new())
    }
    /// LOADed inputs read as run reads them: the chain's, the geometry's
    /// columns, the shielding and tone tables.
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        match role {
            "geometry" => {
                t.text(schema::OBSERVER)?;
                t.text(schema::SOURCE)?;
                for n in GEOMETRY_COLUMNS {
                    t.real(n)?;
                }
                Ok(())
            }
            "shielding" => crate::shielding::Shielding::from_tables(&[t]).map(|_| ()),
            "tones" => crate::tones::ToneTable::from_table(t, p.opt_text("tone_path")?).map(|_| ()),
            _ => crate::chain::check_chain_input(role, t, p),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let crate::chain::Propagation {
            settings: mut s,
            atmosphere: atm,
            absorption,
            sources,
        } = crate::chain::propagation_inputs(ctx)?;
        let geometry = ctx.input("geometry")?;
        let system = p.text("source_system")?;
        let obs = geometry.labels(schema::OBSERVER)?;
        let src = geometry.labels(schema::SOURCE)?;
        let c: Vec<&[f64]> = GEOMETRY_COLUMNS
            .iter()
            .map(|n| geometry.real(n))
            .collect::<Result<_>>()?;
        let mut order: Vec<String> = Vec::new();
        let mut points: Vec<Vec<PathPoint>> = Vec::new();
        for i in 0..geometry.rows() {
            if &src[i] != system {
                continue;
            }
            let k = match order.iter().position(|o| *o == obs[i]) {
                Some(k) => k,
                None => {
                    order.push(obs[i].to_string());
                    points.push(Vec::new());
                    order.len() - 1
                }
            };
            points[k].push(PathPoint {
                reception_time_s: c[0][i],
                emission_time_s: c[1][i],
                distance_m: c[2][i],
                polar_deg: c[3][i],
                azimuth_deg: c[4][i],
                elevation_deg: c[5][i],
                observer_height_m: c[6][i],
            });
        }
        if order.is_empty() {
            let systems: Vec<String> = {
                let mut v = src.to_vec();
                v.dedup();
                v
            };
            return Err(Error::input(format!(
                "{}: the geometry has no rows for source system `{system}` (it has: {})",
                p.where_("source_system"),
                systems.join(", ")
            )));
        }
        // received_spectra: one row per geometry point and band.
        anopp_core::limits::check_rows(
            points.iter().map(Vec::len).sum::<usize>() as f64 * sources[0].bands.len() as f64,
            "received_spectra (geometry points × bands)",
            &format!("{}: PRO", ctx.label),
        )?;
        let mut outside = vec![OutsideStats::default(); sources.len()];
        for pts in &points {
            tally_outside(&sources, pts, &mut outside);
        }
        if let Some(w) = outside_policy(p, &sources, &outside)? {
            ctx.warn(w);
        }
        if let Some(first) = points.first().and_then(|p| p.first()) {
            build_reflection_cache(&mut s, &sources[0].bands, &atm, first.observer_height_m);
        }
        use rayon::prelude::*;
        let shielding = match ctx.try_input("shielding")? {
            Some(_) => {
                let tables: Vec<&Table> =
                    ctx.inputs("shielding")?.into_iter().map(|x| x.1).collect();
                let sh = crate::shielding::Shielding::from_tables(&tables)?;
                for (name, _) in &sh.observers {
                    if !order.contains(name) {
                        ctx.warn(format!(
                            "PRO: shielding for observer `{name}`, who is not in the geometry"
                        ));
                    }
                }
                // One warning however many observers (a lateral search
                // line has a hundred), naming the first few.
                let bare: Vec<&String> = order
                    .iter()
                    .filter(|o| sh.for_observer(o).is_none())
                    .collect();
                match bare.as_slice() {
                    [] => {}
                    [name] => ctx.warn(format!(
                        "PRO: no shielding for observer `{name}`: unshielded"
                    )),
                    names => {
                        let shown: Vec<String> =
                            names.iter().take(3).map(|n| format!("`{n}`")).collect();
                        let more = if names.len() > 3 { ", …" } else { "" };
                        ctx.warn(format!(
                            "PRO: no shielding for {} observers ({}{more}): unshielded",
                            names.len(),
                            shown.join(", ")
                        ))
                    }
                }
                Some(sh)
            }
            None => None,
        };
        let tones = match ctx.try_input("tones")? {
            Some(t) => Some(crate::tones::ToneTable::from_table(
                t,
                p.opt_text("tone_path")?,
            )?),
            None => {
                if let Some(path) = p.opt_text("tone_path")? {
                    ctx.warn(format!(
                        "{}: tone_path = \"{path}\" but no `tones` table is bound",
                        p.where_("tone_path")
                    ));
                }
                None
            }
        };
        let results: Vec<Result<(Vec<Vec<f64>>, usize)>> = order
            .par_iter()
            .zip(&points)
            .map(|(name, pts)| {
                let sh = shielding.as_ref().and_then(|x| x.for_observer(name));
                let mut spectra =
                    received_spectra_shielded(&sources, pts, &atm, absorption.as_ref(), &s, sh)?;
                let dropped = match &tones {
                    Some(tt) => crate::tones::add_received_tones(
                        &mut spectra,
                        tt,
                        &sources[0].bands,
                        pts,
                        &atm,
                        absorption.as_ref(),
                        &s,
                        sh,
                    )?,
                    None => 0,
                };
                Ok((spectra, dropped))
            })
            .collect();
        let bands = &sources[0].bands;
        let n = points.iter().map(Vec::len).sum::<usize>() * bands.len();
        let (mut on, mut t, mut b, mut f, mut l) = (
            LabelsBuilder::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        let mut dropped = 0;
        for (k, res) in results.into_iter().enumerate() {
            let (spectra, d) = res?;
            dropped += d;
            for (pt, spec) in points[k].iter().zip(spectra) {
                on.push_n(&order[k], bands.len());
                for (band, ms) in bands.iter().zip(spec) {
                    t.push(pt.reception_time_s);
                    b.push(band.nominal_hz);
                    f.push(band.centre_hz);
                    l.push(ms);
                }
            }
        }
        if dropped > 0 {
            ctx.warn(format!(
                "PRO: {dropped} received tone lines (point × line) lie outside the bands {}–{} Hz and are left out",
                bands[0].nominal_hz,
                bands[bands.len() - 1].nominal_hz
            ));
        }
        let n_rows = t.len();
        let mut table = Table::new("").with(Column::text(schema::OBSERVER, on.finish()));
        if let Some(c) = component_name(p)? {
            table.push(Column::text(schema::COMPONENT, Labels::repeat(c, n_rows)));
        }
        let table = table
            .with(real_column(schema::TIME_S, Dim::Time, t))
            .with(real_column(schema::BAND_HZ, Dim::Frequency, b))
            .with(real_column(schema::FREQUENCY_HZ, Dim::Frequency, f))
            .with(real_column(schema::MSP_PA2, Dim::MeanSquarePressure, l));
        // Passed on in ⟨p²⟩ (SUM and LEV add and weight it without a dB
        // round trip), shown as spl_db at PRO's floor wherever it leaves
        // the run.
        let mut table = table;
        table.shown_in_db = Some(SPL_FLOOR_DB);
        ctx.output("received_spectra", table)
    }
}
