//! TNP as a deck module (manual 4.3, eqs 1-6).
//!
//! Input `turbine_state` (engine-state table, see [`crate::modules`]):
//! entrance `entrance_mass_flow_{kg_s|star}`, `rotational_speed_{hz|star}`,
//! `entrance_total_temperature_{k|star}`; exit `exit_area_{m2|star}`,
//! `fuel_air_ratio`, `exit_total_pressure_{pa|star}`,
//! `exit_total_temperature_{k|star}`, optional `exit_mass_flow_{kg_s|star}`
//! (default: the entrance mass flow; the manual's exit-state list is
//! damaged in the OCR, eq 3 needs ṁ_j).
//!
//! Output `turbine_parameters`: `time_s`, `fuel_air_ratio`, `mass_flow_kg_s`,
//! `mass_flow_star` (entrance, re ρ_inf c_inf A_e, eq 2),
//! `rotational_speed_hz`, `rotational_speed_star` (re c_inf/D, eq 1),
//! `entrance_total_temperature_k`, `entrance_total_temperature_star`,
//! `exit_static_temperature_k`, `exit_static_temperature_star` (re T_inf,
//! eq 4 or eqs 5-6), extras `exit_mach`, `exit_gamma`, then
//! `humidity_pct_mole`, `aircraft_mach`, `ambient_sound_speed_m_s`,
//! `ambient_density_kg_m3`.
//!
//! Parameters: `method` ("constant" specific heats, default, or
//! "variable"), `reference_area` A_e (0.01 … 10 m², default π/4),
//! `diameter` D (turbine rotor diameter, required, 0.1 … 10 m advisory),
//! `humidity` (used when the source variables have no humidity column,
//! 0 … 10 % mole, default 0).
//!
//! A turbine exit flow above the choking value is an input error naming
//! the source time; temperatures must lie in the gas table's 100 … 2000 K.

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::{Column, Dim, Result, Table};

use super::{
    at_row, check_state_input, read_state_inputs, Columns, EngineState, Quantity, Referred,
    HUMIDITY, REFERENCE_AREA, SOURCE_VARIABLES,
};
use crate::jnp::GammaMethod;
use crate::thermo::T_REF;
use crate::tnp::{turbine_parameters, TurbineState};

/// The TNP deck module.
pub struct Tnp;

pub(crate) const METHODS: &[&str] = &["constant", "variable"];

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "method",
        ParamKind::Choice(METHODS),
        ParamDefault::Text("constant"),
        "exit static temperature with constant specific heats (eqs 3-4) or variable specific heats (eqs 5-6)",
    ),
    REFERENCE_AREA,
    ParamSpec::new(
        "diameter",
        ParamKind::Real(Dim::Length),
        ParamDefault::Required,
        "turbine rotor diameter D, the length rotational speed is referred to",
    )
    .range(0.1, 10.0, Severity::Warn),
    HUMIDITY,
];

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "turbine_state",
        "turbine_state",
        "turbine entrance/exit flow state by power_setting, mach: entrance_mass_flow_{kg_s|star}, rotational_speed_{hz|star}, entrance_total_temperature_{k|star}, exit_area_{m2|star}, fuel_air_ratio, exit_total_pressure_{pa|star}, exit_total_temperature_{k|star} [, exit_mass_flow_{kg_s|star}]",
    ),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "turbine_parameters",
    "turbine_parameters",
    "time_s, fuel_air_ratio, mass_flow_kg_s, mass_flow_star, rotational_speed_hz, rotational_speed_star, entrance_total_temperature_k, entrance_total_temperature_star, exit_static_temperature_k, exit_static_temperature_star, exit_mach, exit_gamma, humidity_pct_mole, aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3",
)];

pub(crate) fn method(name: &str) -> GammaMethod {
    if name == "variable" {
        GammaMethod::Variable
    } else {
        GammaMethod::Constant
    }
}

/// The quantities TNP reads from its turbine-state table (run and
/// check): the required ones, and the optional exit mass flow.
fn turbine_state(st: &EngineState) -> Result<([Quantity; 7], Option<Quantity>)> {
    let required = [
        st.require("entrance_mass_flow", Dim::MassFlow)?,
        st.require("rotational_speed", Dim::Frequency)?,
        st.require("entrance_total_temperature", Dim::Temperature)?,
        st.require("exit_area", Dim::Area)?,
        st.require("fuel_air_ratio", Dim::None)?,
        st.require("exit_total_pressure", Dim::Pressure)?,
        st.require("exit_total_temperature", Dim::Temperature)?,
    ];
    Ok((required, st.quantity("exit_mass_flow", Dim::MassFlow)?))
}

impl Module for Tnp {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "TNP",
            title: "Turbine Noise Parameters Module",
            section: "4.3",
            summary: "Turbine parameters at each source time: the turbine entrance/exit state (a table by power \
             setting and flight Mach number) is interpolated bilinearly at the source variables' \
             (π, M_inf); mass flow and rotational speed are referred (eqs 1-2, ÷√1.4); the exit \
             static temperature follows from the exit flow function with constant specific heats \
             (eqs 3-4) or variable specific heats (eqs 5-6, gas properties of 7.1 for the fuel-to-air \
             ratio and humidity). Choked exit flow is an error.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        check_state_input(role, t, p.real("humidity")?, "turbine_state", turbine_state)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let area = p.real("reference_area")?;
        let diameter = p.real("diameter")?;
        let gm = method(p.text("method")?);
        let (sv, st) = read_state_inputs(ctx, p.real("humidity")?, "turbine_state")?;
        let ([m_in, speed, t_in, a_out, fuel, p_out, t_out], m_out) = turbine_state(&st)?;
        let mut cols = Columns::new(&[
            ("fuel_air_ratio", Dim::None),
            ("mass_flow", Dim::MassFlow),
            ("mass_flow_star", Dim::None),
            ("rotational_speed", Dim::Frequency),
            ("rotational_speed_star", Dim::None),
            ("entrance_total_temperature", Dim::Temperature),
            ("entrance_total_temperature_star", Dim::None),
            ("exit_static_temperature", Dim::Temperature),
            ("exit_static_temperature_star", Dim::None),
            ("exit_mach", Dim::None),
            ("exit_gamma", Dim::None),
        ]);
        for i in 0..sv.len() {
            let x = st.coords(&sv, i)?;
            let (t_inf, p_inf) = (sv.temperature[i], sv.pressure[i]);
            let m_ref = sv.mass_flow_ref(i, area);
            let n_ref = sv.speed_ref(i, diameter);
            let mi = m_in.si(&x, m_ref);
            let mj = m_out.as_ref().map_or(mi, |q| q.si(&x, m_ref));
            let n = speed.si(&x, n_ref);
            let ti = t_in.si(&x, t_inf);
            let s = TurbineState {
                entrance_mass_flow_star: mi / m_ref,
                rotational_speed_star: n / n_ref,
                entrance_total_temperature_star: ti / t_inf,
                exit_area_star: a_out.si(&x, area) / area,
                fuel_air_ratio: fuel.si(&x, 1.0),
                exit_mass_flow_star: mj / m_ref,
                exit_total_pressure_star: p_out.si(&x, p_inf) / p_inf,
                exit_total_temperature_star: t_out.si(&x, t_inf) / t_inf,
            };
            let r = turbine_parameters(&s, sv.humidity[i], t_inf / T_REF, gm)
                .map_err(|e| at_row("TNP", &sv, i, e))?;
            cols.push(
                "TNP",
                &sv,
                i,
                &[
                    r.fuel_air_ratio,
                    mi,
                    r.mass_flow_star,
                    n,
                    r.rotational_speed_star,
                    ti,
                    r.entrance_total_temperature_star,
                    r.exit_static_temperature_star * t_inf,
                    r.exit_static_temperature_star,
                    r.exit_mach,
                    r.exit_gamma,
                ],
            )?;
        }
        if let Some(w) = st.range_warning(&sv)? {
            ctx.warn(w);
        }
        let mut t = cols.into_table(&sv);
        t.columns.insert(
            t.columns.len() - 3,
            Column::real("humidity", Dim::PercentMole, sv.humidity.clone()),
        );
        ctx.output("turbine_parameters", t)
    }
}
