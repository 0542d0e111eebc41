//! JNP as a deck module (manual 4.4, eqs 1-10; physics in [`crate::jnp`]).
//!
//! Input `jet_state` (engine-state table, see [`crate::modules`]), per
//! stream `primary_` and, with `dual_stream = true`, `secondary_`:
//! `<s>_area_{m2|star}` (nozzle area A, re A_e), `<s>_mass_flow_{kg_s|star}`,
//! `<s>_total_pressure_{pa|star}` (must exceed p_inf),
//! `<s>_total_temperature_{k|star}`, optional `<s>_fuel_air_ratio`
//! (default 0, air; the manual lists it as an input).
//!
//! Output `jet_parameters`, for the fully expanded jet (p_s = p_inf):
//! `time_s`, then per stream (primary unprefixed, secondary prefixed
//! `secondary_`) `area_fe_m2`, `area_fe_star` (eq 7), `equivalent_diameter_m`,
//! `equivalent_diameter_star` (re √A_e, eq 8), `hydraulic_diameter_m`,
//! `hydraulic_diameter_star` (eqs 9-10), `mach`, `total_temperature_k`,
//! `total_temperature_star`, `static_temperature_k`,
//! `static_temperature_star`, `velocity_m_s`, `velocity_star` (re c_inf),
//! `density_kg_m3`, `density_star` (re ρ_inf), `gamma`; then
//! `aircraft_mach`, `ambient_sound_speed_m_s`, `ambient_density_kg_m3`.
//! The manual's separate primary/secondary/ambient tables are columns of
//! this one table.
//!
//! Parameters (Table I): `reference_area` A_e (0.01 … 10 m², default π/4),
//! `plug_area_star` A_p* (0 … 1, default 0), `method` ("constant" γ,
//! default, or "variable"), `dual_stream` (default false), `humidity`
//! (when the source variables have none; default 0).
//!
//! Departures (see [`crate::jnp`]): variable-γ Mach number from the energy
//! equation, √γ_inf in eq (7).

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::{Dim, Result, Table};

use super::tnp::{method, METHODS};
use super::{
    at_row, check_state_input, read_state_inputs, Columns, EngineState, Quantity, Referred,
    SourceVariables, HUMIDITY, REFERENCE_AREA, SOURCE_VARIABLES,
};
use crate::jnp::{
    jet_dual_stream, jet_single_stream, JetConditions, JetParameters, NozzleFlowState,
};
use crate::thermo::T_REF;

/// The JNP deck module.
pub struct Jnp;

const PARAMS: &[ParamSpec] = &[
    REFERENCE_AREA,
    ParamSpec::new(
        "plug_area_star",
        ParamKind::Real(Dim::None),
        ParamDefault::Real(0.0),
        "primary nozzle plug area A_p*, re A_e (manual 4.4 Table I: 0 … 1, default 0)",
    )
    .range(0.0, 1.0, Severity::Error),
    ParamSpec::new(
        "method",
        ParamKind::Choice(METHODS),
        ParamDefault::Text("constant"),
        "static state with constant γ (eqs 1-4) or variable γ (eqs 3-5, entropy function of 7.1)",
    ),
    ParamSpec::new(
        "dual_stream",
        ParamKind::Bool,
        ParamDefault::Bool(false),
        "dual-stream (coannular) jet: also read the secondary_ columns and write the secondary stream",
    ),
    HUMIDITY,
];

const INPUTS: &[TableSlot] = &[
    SOURCE_VARIABLES,
    TableSlot::required(
        "jet_state",
        "jet_state",
        "nozzle flow state by power_setting, mach: primary_area_{m2|star}, primary_mass_flow_{kg_s|star}, primary_total_pressure_{pa|star}, primary_total_temperature_{k|star} [, primary_fuel_air_ratio], and the same with secondary_ for a dual-stream jet",
    ),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "jet_parameters",
    "jet_parameters",
    "time_s, area_fe_m2, area_fe_star, equivalent_diameter_m, equivalent_diameter_star, hydraulic_diameter_m, hydraulic_diameter_star, mach, total_temperature_k, total_temperature_star, static_temperature_k, static_temperature_star, velocity_m_s, velocity_star, density_kg_m3, density_star, gamma [, the same prefixed secondary_], aircraft_mach, ambient_sound_speed_m_s, ambient_density_kg_m3",
)];

const STREAM_COLUMNS: &[(&str, Dim)] = &[
    ("area_fe", Dim::Area),
    ("area_fe_star", Dim::None),
    ("equivalent_diameter", Dim::Length),
    ("equivalent_diameter_star", Dim::None),
    ("hydraulic_diameter", Dim::Length),
    ("hydraulic_diameter_star", Dim::None),
    ("mach", Dim::None),
    ("total_temperature", Dim::Temperature),
    ("total_temperature_star", Dim::None),
    ("static_temperature", Dim::Temperature),
    ("static_temperature_star", Dim::None),
    ("velocity", Dim::Velocity),
    ("velocity_star", Dim::None),
    ("density", Dim::Density),
    ("density_star", Dim::None),
    ("gamma", Dim::None),
];

struct Stream {
    area: Quantity,
    mass_flow: Quantity,
    p_total: Quantity,
    t_total: Quantity,
    fuel: Option<Quantity>,
}

impl Stream {
    fn read(st: &EngineState, prefix: &str) -> Result<Stream> {
        Ok(Stream {
            area: st.require(&format!("{prefix}_area"), Dim::Area)?,
            mass_flow: st.require(&format!("{prefix}_mass_flow"), Dim::MassFlow)?,
            p_total: st.require(&format!("{prefix}_total_pressure"), Dim::Pressure)?,
            t_total: st.require(&format!("{prefix}_total_temperature"), Dim::Temperature)?,
            fuel: st.quantity(&format!("{prefix}_fuel_air_ratio"), Dim::None)?,
        })
    }

    fn state(&self, x: &[f64], sv: &SourceVariables, i: usize, area: f64) -> NozzleFlowState {
        let m_ref = sv.mass_flow_ref(i, area);
        NozzleFlowState {
            area_star: self.area.si(x, area) / area,
            fuel_air_ratio: self.fuel.as_ref().map_or(0.0, |f| f.si(x, 1.0)),
            mass_flow_star: self.mass_flow.si(x, m_ref) / m_ref,
            p_total_star: self.p_total.si(x, sv.pressure[i]) / sv.pressure[i],
            t_total_star: self.t_total.si(x, sv.temperature[i]) / sv.temperature[i],
        }
    }
}

/// Dimensional and dimensionless values of one stream, in STREAM_COLUMNS order.
fn row(j: &JetParameters, sv: &SourceVariables, i: usize, area: f64) -> [f64; 16] {
    let t_inf = sv.temperature[i];
    let l = area.sqrt();
    [
        j.area_fe_star * area,
        j.area_fe_star,
        j.equivalent_diameter_star * l,
        j.equivalent_diameter_star,
        j.hydraulic_diameter_star * l,
        j.hydraulic_diameter_star,
        j.mach,
        j.t_total_star * t_inf,
        j.t_total_star,
        j.t_static_star * t_inf,
        j.t_static_star,
        j.velocity_star * sv.c_ref(i),
        j.velocity_star,
        j.density_star * sv.rho_ref(i),
        j.density_star,
        j.gamma,
    ]
}

/// The streams JNP reads from its jet-state table (run and check).
fn streams(st: &EngineState, dual: bool) -> Result<(Stream, Option<Stream>)> {
    let primary = Stream::read(st, "primary")?;
    let secondary = if dual {
        Some(Stream::read(st, "secondary")?)
    } else {
        None
    };
    Ok((primary, secondary))
}

impl Module for Jnp {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "JNP",
            title: "Jet Noise Parameters Module",
            section: "4.4",
            summary:
                "Fully expanded jet parameters at each source time for a single-stream or dual-stream \
             (coannular) jet, with or without a plug: the nozzle flow state (a table by power setting \
             and flight Mach number, dimensional or dimensionless) is interpolated bilinearly at the \
             source variables' (π, M_inf); the jet expanded to ambient pressure gives Mach number, \
             static temperature, density and velocity (constant γ, eqs 1-4, or variable γ, eqs 3-5 \
             with the gas properties of 7.1), the fully expanded area (eq 7) and the equivalent and \
             hydraulic diameters of the actual nozzles (eqs 8-10).",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        check_state_input(role, t, p.real("humidity")?, "jet_state", |st| {
            streams(st, p.bool("dual_stream")?)
        })
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let area = p.real("reference_area")?;
        let dual = p.bool("dual_stream")?;
        let gm = method(p.text("method")?);
        let plug = p.real("plug_area_star")?;
        let (sv, st) = read_state_inputs(ctx, p.real("humidity")?, "jet_state")?;
        let (primary, secondary) = streams(&st, dual)?;
        let mut spec: Vec<(String, Dim)> = STREAM_COLUMNS
            .iter()
            .map(|(n, d)| (n.to_string(), *d))
            .collect();
        if dual {
            spec.extend(
                STREAM_COLUMNS
                    .iter()
                    .map(|(n, d)| (format!("secondary_{n}"), *d)),
            );
        }
        let spec_ref: Vec<(&str, Dim)> = spec.iter().map(|(n, d)| (n.as_str(), *d)).collect();
        let mut cols = Columns::new(&spec_ref);
        for i in 0..sv.len() {
            let x = st.coords(&sv, i)?;
            let cond = JetConditions {
                humidity: sv.humidity[i],
                t_inf_star: sv.temperature[i] / T_REF,
                plug_area_star: plug,
                method: gm,
            };
            let s1 = primary.state(&x, &sv, i, area);
            // name the stream that failed (the primary is checked first)
            let err = |stream: &str, e| at_row(&format!("JNP ({stream} stream)"), &sv, i, e);
            let mut values: Vec<f64> = Vec::with_capacity(spec.len());
            let j = jet_single_stream(&s1, &cond).map_err(|e| err("primary", e))?;
            match &secondary {
                None => {
                    values.extend(row(&j, &sv, i, area));
                }
                Some(sec) => {
                    let s2 = sec.state(&x, &sv, i, area);
                    let (j1, j2) =
                        jet_dual_stream(&s1, &s2, &cond).map_err(|e| err("secondary", e))?;
                    values.extend(row(&j1, &sv, i, area));
                    values.extend(row(&j2, &sv, i, area));
                }
            }
            cols.push("JNP", &sv, i, &values)?;
        }
        if let Some(w) = st.range_warning(&sv)? {
            ctx.warn(w);
        }
        ctx.output("jet_parameters", cols.into_table(&sv))
    }
}
