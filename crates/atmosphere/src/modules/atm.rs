//! ATM as a deck module: parameters of manual 2.1 Table I, the optional
//! `profile` table, the `atmosphere` output table.

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use crate::{atmosphere, isa_levels, AtmosphereInput, Level};

pub struct Atm;

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "altitude",
        ParamKind::RealList(Dim::Length),
        ParamDefault::Optional,
        "input altitudes H_i, increasing, the first at ground level",
    )
    .range(-300.0, 10000.0, Severity::Warn),
    ParamSpec::new(
        "temperature",
        ParamKind::RealList(Dim::Temperature),
        ParamDefault::Optional,
        "temperatures T(H_i), one per altitude (default 288.15 K with one level)",
    )
    .range(200.0, 300.0, Severity::Warn),
    ParamSpec::new(
        "relative_humidity",
        ParamKind::RealList(Dim::Percent),
        ParamDefault::Optional,
        "relative humidity rh(H_i), one per altitude or a single value for all (default 70 %)",
    )
    .range(0.0, 100.0, Severity::Error),
    ParamSpec::new(
        "ground_altitude",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "ground-level altitude H_1 (default: the lowest input altitude, or 0 m)",
    )
    .range(-300.0, 10000.0, Severity::Warn),
    ParamSpec::new(
        "ground_pressure",
        ParamKind::Real(Dim::Pressure),
        ParamDefault::Real(101325.0),
        "ground-level pressure p_1",
    )
    .range(90000.0, 110000.0, Severity::Warn),
    ParamSpec::new(
        "delta_h",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(100.0),
        "output altitude increment ΔH",
    )
    .range(1.0, 100.0, Severity::Error),
    ParamSpec::new(
        "isa_delta_t",
        ParamKind::Real(Dim::Temperature),
        ParamDefault::Optional,
        "ISA + ΔT: standard lapse profile shifted by ΔT (instead of altitude/temperature)",
    )
    .range(-60.0, 60.0, Severity::Error),
    ParamSpec::new(
        "preset",
        ParamKind::Choice(&["icao-annex16"]),
        ParamDefault::Optional,
        "a reference atmosphere instead of levels: \"icao-annex16\", the noise-certification reference day (101.325 kPa, 25 °C, 70 % relative humidity, no wind), homogeneous",
    ),
    ParamSpec::new(
        "isa_top",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(10000.0),
        "top of the ISA + ΔT profile",
    )
    .range(-300.0, 11000.0, Severity::Error),
];

const INPUTS: &[TableSlot] = &[TableSlot::optional(
    "profile",
    "atmosphere_profile",
    "input levels as a table: altitude_m, temperature_k, relative_humidity_pct",
)];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "atmosphere",
    "atmosphere",
    "altitude_m, pressure_pa, density_kg_m3, temperature_k, humidity_pct_mole, sound_speed_m_s, \
     mean_sound_speed_m_s, viscosity_kg_m_s, conductivity_w_m_k, impedance_kg_m2_s",
)];

/// Input levels from the parameters (and the profile table, if bound).
pub fn input_from_params(
    p: &Params,
    profile: Option<&anopp_core::Table>,
) -> Result<AtmosphereInput> {
    if let Some(preset) = p.opt_text("preset")? {
        return preset_input(p, preset, profile);
    }
    let rh_list = p.real_list("relative_humidity")?.map(<[f64]>::to_vec);
    let given_levels = p.is_given("altitude") || p.is_given("temperature");
    let mut levels: Vec<Level>;
    if let Some(dt) = p.opt_real("isa_delta_t")? {
        if given_levels || profile.is_some() {
            return Err(Error::input(format!(
                "{}: give either isa_delta_t or an altitude/temperature profile, not both",
                p.where_("isa_delta_t")
            )));
        }
        let ground = p.opt_real("ground_altitude")?.unwrap_or(0.0);
        let rh = match rh_list.as_deref() {
            None => 70.0,
            Some([x]) => *x,
            Some(_) => {
                return Err(Error::input(format!(
                    "{}: with isa_delta_t give one relative humidity",
                    p.where_("relative_humidity")
                )))
            }
        };
        let top = p.real("isa_top")?;
        if top <= ground {
            return Err(Error::input(format!(
                "{}: isa_top must be above the ground altitude",
                p.where_("isa_top")
            )));
        }
        levels = isa_levels(dt, ground, top, rh);
    } else if let Some(t) = profile {
        if given_levels {
            return Err(Error::input(format!(
                "{}: ATM has both a profile table and altitude/temperature keys",
                p.module
            )));
        }
        let h = t.real("altitude_m")?;
        let temp = t.real("temperature_k")?;
        let rh = if t.has("relative_humidity_pct") {
            t.real("relative_humidity_pct")?.to_vec()
        } else {
            vec![70.0; h.len()]
        };
        levels = (0..h.len())
            .map(|i| Level {
                altitude_m: h[i],
                temperature_k: temp[i],
                relative_humidity_pct: rh[i],
            })
            .collect();
        for (i, l) in levels.iter().enumerate() {
            if !(0.0..=100.0).contains(&l.relative_humidity_pct) {
                return Err(Error::input(format!(
                    "{}: {}: relative humidity {} % outside 0 … 100 %",
                    t.origin,
                    t.row_label(i),
                    l.relative_humidity_pct
                )));
            }
        }
    } else {
        let alt = p.real_list("altitude")?.map(<[f64]>::to_vec);
        let temp = p.real_list("temperature")?.map(<[f64]>::to_vec);
        let (alt, temp) = match (alt, temp) {
            (Some(a), Some(t)) => (a, t),
            (None, None) => (
                vec![p.opt_real("ground_altitude")?.unwrap_or(0.0)],
                vec![288.15],
            ),
            (None, Some(_)) => {
                return Err(Error::input(format!(
                    "{}: temperature given without altitude",
                    p.where_("temperature")
                )))
            }
            (Some(_), None) => {
                return Err(Error::input(format!(
                    "{}: altitude given without temperature",
                    p.where_("altitude")
                )))
            }
        };
        if alt.len() != temp.len() {
            return Err(Error::input(format!(
                "{}: {} temperatures for {} altitudes",
                p.where_("temperature"),
                temp.len(),
                alt.len()
            )));
        }
        let rh = match rh_list {
            None => vec![70.0; alt.len()],
            Some(v) if v.len() == 1 => vec![v[0]; alt.len()],
            Some(v) if v.len() == alt.len() => v,
            Some(v) => {
                return Err(Error::input(format!(
                    "{}: {} values for {} altitudes (give one, or one per altitude)",
                    p.where_("relative_humidity"),
                    v.len(),
                    alt.len()
                )))
            }
        };
        levels = (0..alt.len())
            .map(|i| Level {
                altitude_m: alt[i],
                temperature_k: temp[i],
                relative_humidity_pct: rh[i],
            })
            .collect();
    }
    levels.sort_by(|a, b| a.altitude_m.total_cmp(&b.altitude_m));
    let ground = p
        .opt_real("ground_altitude")?
        .unwrap_or(levels[0].altitude_m);
    let input = AtmosphereInput {
        ground_altitude_m: ground,
        ground_pressure_pa: p.real("ground_pressure")?,
        delta_h_m: p.real("delta_h")?,
        levels,
    };
    input.validate().map_err(|e| {
        let key = if p.is_given("altitude") {
            "altitude"
        } else {
            "ground_altitude"
        };
        Error::input(format!(
            "{}: {}",
            p.where_(key),
            e.message.trim_start_matches("ATM: ")
        ))
    })?;
    Ok(input)
}

/// The ICAO Annex 16 reference day: sea-level pressure 101 325 Pa, 25 °C
/// (ISA + 10 K), 70 % relative humidity, no wind (ATM has no wind).
pub const ANNEX16_TEMPERATURE_K: f64 = 298.15;
pub const ANNEX16_RELATIVE_HUMIDITY_PCT: f64 = 70.0;
pub const ANNEX16_PRESSURE_PA: f64 = 101_325.0;

/// Keys a preset replaces; giving one with `preset` is an error.
const PRESET_REPLACES: &[&str] = &[
    "altitude",
    "temperature",
    "relative_humidity",
    "ground_altitude",
    "ground_pressure",
    "isa_delta_t",
];

fn preset_input(
    p: &Params,
    preset: &str,
    profile: Option<&anopp_core::Table>,
) -> Result<AtmosphereInput> {
    if let Some(k) = PRESET_REPLACES.iter().find(|k| p.is_given(k)) {
        return Err(Error::input(format!(
            "{}: `preset = \"{preset}\"` sets the atmosphere; remove `{k}` (or the preset)",
            p.where_(k)
        )));
    }
    if profile.is_some() {
        return Err(Error::input(format!(
            "{}: ATM has both a preset and a profile table",
            p.where_("preset")
        )));
    }
    // Only "icao-annex16" exists (the Choice is checked when the deck is read).
    let input = AtmosphereInput {
        ground_altitude_m: 0.0,
        ground_pressure_pa: ANNEX16_PRESSURE_PA,
        delta_h_m: p.real("delta_h")?,
        levels: vec![Level {
            altitude_m: 0.0,
            temperature_k: ANNEX16_TEMPERATURE_K,
            relative_humidity_pct: ANNEX16_RELATIVE_HUMIDITY_PCT,
        }],
    };
    input.validate()?;
    Ok(input)
}

impl Module for Atm {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "ATM",
            title: "Atmospheric Module",
            section: "2.1",
            summary: "Ambient properties against altitude at ΔH steps from ground level: one input level gives a \
             constant atmosphere, several the hydrostatic model (eqs 4-26). Includes mean sound speed for \
             vertical transmission (eq 16) and absolute humidity (eq 17). `isa_delta_t` builds the \
             standard lapse profile shifted by ΔT, integrated hydrostatically from `ground_pressure`. \
             `preset = \"icao-annex16\"` is the noise-certification reference day of ICAO Annex 16 \
             Vol. I (sea level, 101.325 kPa, 25 °C = ISA + 10 K, 70 % relative humidity, no wind) as a \
             homogeneous atmosphere (one level: the same temperature and humidity at all heights, the \
             reference for sound attenuation); pair it with ABS `method = \"sae-arp-866a\"`, the \
             attenuation equations 14 CFR 36 App. A §A36.7.2 prescribes. For ISA + 10 K with the \
             standard lapse instead, use isa_delta_t = 10 and relative_humidity = 70. Source: 14 CFR 36 \
             App. B §B36.7(a)(5) (the Stage 3-5 reference day, the Annex 16 one): \"2116 psf \
             (1013.25 hPa)\", \"77 °F (25 °C, i.e. ISA + 10 °C)\", \"70 per cent\", \"zero wind\", \
             homogeneous for absorption.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        // The profile table is not known at check time; validate the keys.
        if p.is_given("altitude")
            || p.is_given("temperature")
            || p.is_given("isa_delta_t")
            || p.is_given("preset")
        {
            input_from_params(p, None)?;
        }
        Ok(Vec::new())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let profile = ctx.try_input("profile")?;
        let input = input_from_params(ctx.params, profile)?;
        for l in &input.levels {
            if !(200.0..=300.0).contains(&l.temperature_k) {
                ctx.warn(format!(
                    "temperature {:.2} K at {} m is outside the manual's range 200 … 300 K",
                    l.temperature_k, l.altitude_m
                ));
            }
        }
        let atm = atmosphere(&input)?;
        ctx.output("atmosphere", atm.to_table())
    }
}
