//! FNP as a deck module (manual 4.1).
//!
//! Input `fan_state` (engine-state table, see [`crate::modules`]):
//! `entrance_mass_flow_{kg_s|star}`, `rotational_speed_{hz|star}`,
//! `entrance_total_temperature_{k|star}`, `exit_total_temperature_{k|star}`,
//! optional `exit_mass_flow_{kg_s|star}` (default: the entrance mass flow,
//! the fan's through-flow). Instead of the two total temperatures,
//! `temperature_rise_{k|star}` (ΔT, re T_inf) may be given directly.
//!
//! Output `fan_parameters`: `time_s`, `entrance_mass_flow_kg_s`,
//! `entrance_mass_flow_star` (re ρ_inf c_inf A_e, eq 1), `exit_mass_flow_kg_s`,
//! `exit_mass_flow_star`, `rotational_speed_hz`, `rotational_speed_star`
//! (re c_inf/D, eq 2), `temperature_rise_k`, `temperature_rise_star` (re
//! T_inf, eq 3), `aircraft_mach`, `ambient_sound_speed_m_s`,
//! `ambient_density_kg_m3`.
//!
//! Parameters: `reference_area` A_e (0.01 … 10 m², default π/4, manual
//! 4.4 Table I; 4.1 has no Table I), `diameter` D (fan diameter, required,
//! 0.1 … 10 m, advisory), `humidity` (unused by FNP; not declared).

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::{Dim, Error, Result, Table};

use super::{
    at_row, check_state_input, read_state_inputs, Columns, EngineState, Quantity, Referred,
    REFERENCE_AREA, SOURCE_VARIABLES,
};
use crate::fnp::{fan_parameters, FanState};
use crate::referred::referred;

/// The FNP deck module.
pub struct Fnp;

const PARAMS: &[ParamSpec] = &[
    REFERENCE_AREA,
    ParamSpec::new(
        "diameter",
        ParamKind::Real(Dim::Length),
        ParamDefault::Required,
        "fan diameter D, the length rotational speed is referred to",
    )
    .range(0.1, 10.0, Severity::Warn),
];

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "fan_state",
        "fan_state",
        "fan entrance and exit flow state by power_setting, mach: entrance_mass_flow_{kg_s|star}, rotational_speed_{hz|star}, entrance_total_temperature_{k|star}, exit_total_temperature_{k|star} (or temperature_rise_{k|star}) [, exit_mass_flow_{kg_s|star}]",
    ),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "fan_parameters",
    "fan_parameters",
    "time_s, entrance_mass_flow_kg_s, entrance_mass_flow_star, exit_mass_flow_kg_s, exit_mass_flow_star, rotational_speed_hz, rotational_speed_star, temperature_rise_k, temperature_rise_star, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3",
)];

/// The quantities FNP reads from its fan-state table (run and check).
#[allow(clippy::type_complexity)]
fn fan_state(
    st: &EngineState,
) -> Result<(
    Quantity,
    Option<Quantity>,
    Quantity,
    Option<Quantity>,
    Option<Quantity>,
    Option<Quantity>,
)> {
    let m_in = st.require("entrance_mass_flow", Dim::MassFlow)?;
    let m_out = st.quantity("exit_mass_flow", Dim::MassFlow)?;
    let speed = st.require("rotational_speed", Dim::Frequency)?;
    let rise = st.quantity("temperature_rise", Dim::Temperature)?;
    let (t_in, t_out) = match rise {
        Some(_) => (None, None),
        None => (
            Some(st.require("entrance_total_temperature", Dim::Temperature)?),
            Some(st.require("exit_total_temperature", Dim::Temperature)?),
        ),
    };
    Ok((m_in, m_out, speed, rise, t_in, t_out))
}

impl Module for Fnp {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "FNP",
            title: "Fan Noise Parameters Module",
            section: "4.1",
            summary:
                "Fan parameters of Heidmann's method at each source time: the fan entrance/exit state \
             (a table by power setting and flight Mach number, dimensional or dimensionless) is \
             interpolated bilinearly at the source variables' (π, M_inf); mass flows and rotational \
             speed are referred to ρ_inf c_inf A_e and c_inf/D (eqs 1-2, ÷√1.4) and the total \
             temperature rise is T_t,j − T_t,i (eq 3). Outputs are dimensional, with the \
             dimensionless values beside them (_star).",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        check_state_input(role, t, 0.0, "fan_state", fan_state)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let area = p.real("reference_area")?;
        let diameter = p.real("diameter")?;
        let (sv, st) = read_state_inputs(ctx, 0.0, "fan_state")?;
        let (m_in, m_out, speed, rise, t_in, t_out) = fan_state(&st)?;
        let mut cols = Columns::new(&[
            ("entrance_mass_flow", Dim::MassFlow),
            ("entrance_mass_flow_star", Dim::None),
            ("exit_mass_flow", Dim::MassFlow),
            ("exit_mass_flow_star", Dim::None),
            ("rotational_speed", Dim::Frequency),
            ("rotational_speed_star", Dim::None),
            ("temperature_rise", Dim::Temperature),
            ("temperature_rise_star", Dim::None),
        ]);
        let mut cooling = 0usize;
        for i in 0..sv.len() {
            let x = st.coords(&sv, i)?;
            let t_inf = sv.temperature[i];
            let m_ref = sv.mass_flow_ref(i, area);
            let mi = m_in.si(&x, m_ref);
            let mj = m_out.as_ref().map_or(mi, |q| q.si(&x, m_ref));
            let n = speed.si(&x, sv.speed_ref(i, diameter));
            let err = |e| at_row("FNP", &sv, i, e);
            let (mi_s, mj_s, n_s, dt_s) = match (&t_in, &t_out, &rise) {
                (Some(a), Some(b), None) => {
                    let f = fan_parameters(&FanState {
                        entrance_mass_flow_star: mi / m_ref,
                        exit_mass_flow_star: mj / m_ref,
                        rotational_speed_star: n / sv.speed_ref(i, diameter),
                        entrance_total_temperature_star: a.si(&x, t_inf) / t_inf,
                        exit_total_temperature_star: b.si(&x, t_inf) / t_inf,
                    })
                    .map_err(err)?;
                    (
                        f.entrance_mass_flow_star,
                        f.exit_mass_flow_star,
                        f.rotational_speed_star,
                        f.temperature_rise_star,
                    )
                }
                (None, None, Some(r)) => (
                    referred("entrance_mass_flow_star", mi / m_ref).map_err(err)?,
                    referred("exit_mass_flow_star", mj / m_ref).map_err(err)?,
                    referred("rotational_speed_star", n / sv.speed_ref(i, diameter))
                        .map_err(err)?,
                    r.si(&x, t_inf) / t_inf,
                ),
                _ => {
                    return Err(Error::run(
                        "FNP: internal error: neither temperatures nor temperature rise",
                    ))
                }
            };
            if dt_s < 0.0 {
                cooling += 1;
            }
            cols.push(
                "FNP",
                &sv,
                i,
                &[mi, mi_s, mj, mj_s, n, n_s, dt_s * t_inf, dt_s],
            )?;
        }
        if let Some(w) = st.range_warning(&sv)? {
            ctx.warn(w);
        }
        if cooling > 0 {
            ctx.warn(format!(
                "{cooling} source times have a negative temperature rise across the fan"
            ));
        }
        ctx.output("fan_parameters", cols.into_table(&sv))
    }
}
