//! CNP as a deck module (manual 4.2).
//!
//! Input `core_state` (engine-state table, see [`crate::modules`]):
//! `entrance_mass_flow_{kg_s|star}`, `entrance_total_pressure_{pa|star}`,
//! `entrance_total_temperature_{k|star}`, `exit_total_temperature_{k|star}`
//! (combustor entrance and exit).
//!
//! Output `core_parameters`: `time_s`, `entrance_mass_flow_kg_s`,
//! `entrance_mass_flow_star` (re ρ_inf c_inf A_e, eq 1),
//! `entrance_total_pressure_pa`, `entrance_total_pressure_star` (re p_inf),
//! `entrance_total_temperature_k`, `entrance_total_temperature_star`,
//! `exit_total_temperature_k`, `exit_total_temperature_star` (re T_inf),
//! `aircraft_mach`, `ambient_sound_speed_m_s`, `ambient_density_kg_m3`.
//!
//! Parameter: `reference_area` A_e (0.01 … 10 m², default π/4; 4.2 has no
//! Table I, the range is that of 4.4).

use anopp_core::module::{Context, Module, ModuleInfo, ParamSpec, Params, TableSlot};
use anopp_core::{Dim, Result, Table};

use super::{
    at_row, check_state_input, read_state_inputs, Columns, EngineState, Quantity, Referred,
    REFERENCE_AREA, SOURCE_VARIABLES,
};
use crate::cnp::{core_parameters, CoreState};

/// The CNP deck module.
pub struct Cnp;

const PARAMS: &[ParamSpec] = &[REFERENCE_AREA];

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "core_state",
        "core_state",
        "combustor entrance/exit flow state by power_setting, mach: entrance_mass_flow_{kg_s|star}, entrance_total_pressure_{pa|star}, entrance_total_temperature_{k|star}, exit_total_temperature_{k|star}",
    ),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "core_parameters",
    "core_parameters",
    "time_s, entrance_mass_flow_kg_s, entrance_mass_flow_star, entrance_total_pressure_pa, entrance_total_pressure_star, entrance_total_temperature_k, entrance_total_temperature_star, exit_total_temperature_k, exit_total_temperature_star, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3",
)];

/// The quantities CNP reads from its core-state table (run and check).
fn core_state(st: &EngineState) -> Result<[Quantity; 4]> {
    Ok([
        st.require("entrance_mass_flow", Dim::MassFlow)?,
        st.require("entrance_total_pressure", Dim::Pressure)?,
        st.require("entrance_total_temperature", Dim::Temperature)?,
        st.require("exit_total_temperature", Dim::Temperature)?,
    ])
}

impl Module for Cnp {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "CNP",
            title: "Core Noise Parameters Module",
            section: "4.2",
            summary:
                "Combustor parameters of the core noise method at each source time: the combustor \
             entrance/exit state (a table by power setting and flight Mach number, dimensional or \
             dimensionless) is interpolated bilinearly at the source variables' (π, M_inf); the \
             entrance mass flow is referred to ρ_inf c_inf A_e (eq 1, ÷√1.4); entrance total \
             pressure and temperature and exit total temperature pass through.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        check_state_input(role, t, 0.0, "core_state", core_state)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let area = ctx.params.real("reference_area")?;
        let (sv, st) = read_state_inputs(ctx, 0.0, "core_state")?;
        let [m_in, p_in, t_in, t_out] = core_state(&st)?;
        let mut cols = Columns::new(&[
            ("entrance_mass_flow", Dim::MassFlow),
            ("entrance_mass_flow_star", Dim::None),
            ("entrance_total_pressure", Dim::Pressure),
            ("entrance_total_pressure_star", Dim::None),
            ("entrance_total_temperature", Dim::Temperature),
            ("entrance_total_temperature_star", Dim::None),
            ("exit_total_temperature", Dim::Temperature),
            ("exit_total_temperature_star", Dim::None),
        ]);
        for i in 0..sv.len() {
            let x = st.coords(&sv, i)?;
            let (t_inf, p_inf) = (sv.temperature[i], sv.pressure[i]);
            let m_ref = sv.mass_flow_ref(i, area);
            let m = m_in.si(&x, m_ref);
            let pt = p_in.si(&x, p_inf);
            let ti = t_in.si(&x, t_inf);
            let tj = t_out.si(&x, t_inf);
            let c = core_parameters(&CoreState {
                entrance_mass_flow_star: m / m_ref,
                entrance_total_pressure_star: pt / p_inf,
                entrance_total_temperature_star: ti / t_inf,
                exit_total_temperature_star: tj / t_inf,
            })
            .map_err(|e| at_row("CNP", &sv, i, e))?;
            cols.push(
                "CNP",
                &sv,
                i,
                &[
                    m,
                    c.entrance_mass_flow_star,
                    pt,
                    c.entrance_total_pressure_star,
                    ti,
                    c.entrance_total_temperature_star,
                    tj,
                    c.exit_total_temperature_star,
                ],
            )?;
        }
        if let Some(w) = st.range_warning(&sv)? {
            ctx.warn(w);
        }
        ctx.output("core_parameters", cols.into_table(&sv))
    }
}
