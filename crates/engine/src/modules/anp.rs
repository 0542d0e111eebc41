//! ANP as a deck module (manual 4.5).
//!
//! Input `source_variables` with `time_s`, `mach`, `density_kg_m3`,
//! `sound_speed_m_s`, and, where available, `gear_down` (I_lg: 0 up,
//! 1 down), `flap_deg` (δ_f), `viscosity_kg_m_s` (μ_inf). Missing gear or
//! flap columns are taken from the parameters `landing_gear` / `flap`
//! (an error if neither is given); a missing viscosity from Sutherland's
//! law at T_inf (`temperature_k`, else c_inf²/(1.4 R)).
//!
//! Output `airframe_parameters`: `time_s`, `landing_gear`, `flap_deg`,
//! `ambient_viscosity_kg_m_s`, `aircraft_mach`, `ambient_sound_speed_m_s`,
//! `ambient_density_kg_m3`: the input values, checked (I_lg in 0 … 1,
//! M_inf in 0 … 1, δ_f in −90 … 90 deg).

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::{schema, Dim, Error, Result, Table};

use super::{at_row, Columns, SourceVariables};
use crate::anp::{airframe_parameters, sutherland_viscosity, AirframeParameters};

/// The ANP deck module.
pub struct Anp;

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "landing_gear",
        ParamKind::Real(Dim::None),
        ParamDefault::Optional,
        "landing-gear position I_lg (0 up, 1 down) when the source variables have no gear_down column",
    )
    .range(0.0, 1.0, Severity::Error),
    ParamSpec::new(
        "flap",
        ParamKind::Real(Dim::Angle),
        ParamDefault::Optional,
        "flap setting δ_f when the source variables have no flap_deg column",
    )
    .range(-90.0, 90.0, Severity::Error),
];

const INPUTS: &[TableSlot] = &[TableSlot::required(
    "source_variables",
    "source_variables",
    "engine variable table: time_s, mach, density_kg_m3, sound_speed_m_s [, gear_down, flap_deg, viscosity_kg_m_s, temperature_k]",
)];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "airframe_parameters",
    "airframe_parameters",
    "time_s, landing_gear, flap_deg, ambient_viscosity_kg_m_s, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3",
)];

/// The gear and flap columns of ANP's source-variables table, or the
/// keys that stand for them (run and check).
fn gear_and_flap(table: &Table, p: &Params, rows: usize) -> Result<[Vec<f64>; 2]> {
    let column_or = |name: &str, key: &str| -> Result<Vec<f64>> {
        if table.has(name) {
            Ok(table.real(name)?.to_vec())
        } else if let Some(v) = p.opt_real(key)? {
            Ok(vec![v; rows])
        } else {
            Err(Error::input(format!(
                "{}: no column `{name}`; give it, or the ANP key `{key}`",
                table.origin
            )))
        }
    };
    Ok([
        column_or("gear_down", "landing_gear")?,
        column_or(schema::FLAP_DEG, "flap")?,
    ])
}

impl Module for Anp {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "ANP",
            title: "Airframe Noise Parameters Module",
            section: "4.5",
            summary:
                "The time parameters of the airframe noise methods, taken from the source variables: \
             landing-gear position, flap setting, aircraft Mach number and the ambient speed of sound, \
             density and viscosity (values as input, checked; gear and flap from parameters when the \
             table lacks them, viscosity from Sutherland's law).",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        if role == "source_variables" {
            let sv = SourceVariables::read(t, 0.0)?;
            gear_and_flap(t, p, sv.len())?;
            if t.has(schema::VISCOSITY_KG_M_S) {
                t.real(schema::VISCOSITY_KG_M_S)?;
            }
        }
        Ok(())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let table = ctx.input("source_variables")?;
        let sv = SourceVariables::read(table, 0.0)?;
        let [gear, flap] = gear_and_flap(table, p, sv.len())?;
        let viscosity: Vec<f64> = if table.has(schema::VISCOSITY_KG_M_S) {
            table.real(schema::VISCOSITY_KG_M_S)?.to_vec()
        } else {
            sv.temperature
                .iter()
                .enumerate()
                .map(|(i, t)| sutherland_viscosity(*t).map_err(|e| at_row("ANP", &sv, i, e)))
                .collect::<Result<_>>()?
        };
        let mut cols = Columns::new(&[
            ("landing_gear", Dim::None),
            ("flap", Dim::Angle),
            ("ambient_viscosity", Dim::Viscosity),
        ]);
        for i in 0..sv.len() {
            let a = airframe_parameters(AirframeParameters {
                landing_gear: gear[i],
                mach: sv.mach[i],
                flap_deg: flap[i],
                sound_speed_m_s: sv.sound_speed[i],
                density_kg_m3: sv.density[i],
                viscosity_kg_m_s: viscosity[i],
            })
            .map_err(|e| at_row("ANP", &sv, i, e))?;
            cols.push(
                "ANP",
                &sv,
                i,
                &[a.landing_gear, a.flap_deg, a.viscosity_kg_m_s],
            )?;
        }
        let t = cols.into_table(&sv);
        ctx.output("airframe_parameters", t)
    }
}
