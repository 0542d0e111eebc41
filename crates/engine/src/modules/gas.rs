//! The thermodynamic utilities of manual 7.1 as deck modules.
//!
//! `GAS` writes the gas-properties table `gas_properties` for each
//! fuel-to-air ratio f (0 … 0.06767) at absolute humidity h_a: the mixture's
//! gas constant R*/R_air (eqs 1–5), and at each temperature c_p/R, γ, the
//! enthalpy h* = h/(R T_inf) (eq 11) and entropy function φ* = φ/R (eq 16),
//! from Table V as corrected in NOTES (c_p integrated exactly, `curve.rs`).
//! Temperatures default to the Table V grid, 100 … 2000 K.
//!
//! `FLO` is the flow-variables utility (eqs 18–31): for each row of a
//! `flow_states` table (`mass_flow_kg_s, total_pressure_pa,
//! total_temperature_k, area_m2`, optional `fuel_air_ratio`) it writes
//! `flow_variables` (`mach, static_pressure_pa, static_temperature_k,
//! velocity_m_s, density_kg_m3, gamma`) with constant γ (eqs 18–22) or
//! variable γ from the gas table (eqs 23–31); the subsonic root is found by
//! bracketing, and a mass flow above the choking value of eq (18) is an
//! error naming the row, never a supersonic or wrong root.

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::table::Table;
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use super::Columns;
use crate::flow::{flow_constant_gamma_si, flow_variable_gamma_si};
use crate::thermo::{table_v_t_ratios, GasMixture, FUEL_AIR_RATIO_MAX, T_REF};

pub struct Gas;
pub struct Flo;

/// The humidity of GAS's and FLO's gas mixture.
const MIXTURE_HUMIDITY: ParamSpec = ParamSpec::new(
    "humidity",
    ParamKind::Real(Dim::PercentMole),
    ParamDefault::Real(0.0),
    "absolute humidity h_a",
)
.range(0.0, 10.0, Severity::Error);

const GAS_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "fuel_air_ratio",
        ParamKind::RealList(Dim::None),
        ParamDefault::Optional,
        "fuel-to-air ratios f (default [0])",
    )
    .range(0.0, FUEL_AIR_RATIO_MAX, Severity::Error),
    MIXTURE_HUMIDITY,
    ParamSpec::new(
        "ambient_temperature",
        ParamKind::Real(Dim::Temperature),
        ParamDefault::Real(288.15),
        "T_inf, the reference of h* (eq 11)",
    )
    .range(200.0, 350.0, Severity::Warn),
    ParamSpec::new(
        "temperatures",
        ParamKind::RealList(Dim::Temperature),
        ParamDefault::Optional,
        "temperatures of the table (default: the Table V grid, 100 … 2000 K)",
    )
    .range(100.0, 2000.0, Severity::Error),
];

const GAS_OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "gas_properties",
    "gas_properties",
    "fuel_air_ratio, humidity_pct_mole, temperature_k, gas_constant_ratio, cp_over_r, gamma, enthalpy_star, entropy_function_star",
)];

fn thermo_err(e: crate::ThermoError) -> Error {
    Error::input(e.to_string())
}

impl Module for Gas {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "GAS",
            title: "Gas Properties (thermodynamic utility)",
            section: "7.1",
            summary: "Gas-properties table of manual 7.1 for fuel-air mixtures: R*/R_air (eqs 1-5) and, against \
             temperature, c_p/R, γ, h* (eq 11) and φ* (eq 16) from Table V as corrected in NOTES.",
            params: GAS_PARAMS,
            inputs: &[],
            outputs: GAS_OUTPUTS,
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let fs = p
            .real_list("fuel_air_ratio")?
            .map_or(vec![0.0], <[f64]>::to_vec);
        let h = p.real("humidity")?;
        let t_inf = p.real("ambient_temperature")? / T_REF;
        let temps: Vec<f64> = match p.real_list("temperatures")? {
            Some(t) => t.to_vec(),
            None => table_v_t_ratios().iter().map(|x| x * T_REF).collect(),
        };
        let mut c = Columns::new(&[
            ("fuel_air_ratio", Dim::None),
            ("humidity", Dim::PercentMole),
            ("temperature", Dim::Temperature),
            ("gas_constant_ratio", Dim::None),
            ("cp_over_r", Dim::None),
            ("gamma", Dim::None),
            ("enthalpy_star", Dim::None),
            ("entropy_function_star", Dim::None),
        ]);
        for &f in &fs {
            let gas = GasMixture::new(f, h)
                .map_err(|e| thermo_err(e).context(p.where_("fuel_air_ratio")))?;
            for &t in &temps {
                let x = t / T_REF;
                let row = [
                    f,
                    h,
                    t,
                    gas.r_star,
                    gas.cp_star(x).map_err(thermo_err)? / gas.r_star,
                    gas.gamma(x).map_err(thermo_err)?,
                    gas.enthalpy_star(x / t_inf, t_inf).map_err(thermo_err)?,
                    gas.entropy_function_star(x / t_inf, t_inf)
                        .map_err(thermo_err)?,
                ];
                c.push_row(&row);
            }
        }
        ctx.output("gas_properties", c.table())
    }
}

const FLO_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "method",
        ParamKind::Choice(&["constant", "variable"]),
        ParamDefault::Text("constant"),
        "constant γ (eqs 18-22) or variable γ from the gas table (eqs 23-31)",
    ),
    ParamSpec::new(
        "gamma",
        ParamKind::Real(Dim::None),
        ParamDefault::Real(1.4),
        "γ for the constant-γ method",
    )
    .range(1.0001, 1.7, Severity::Error),
    MIXTURE_HUMIDITY,
];
const FLO_INPUTS: &[TableSlot] = &[TableSlot::required(
    "states",
    "flow_states",
    "mass_flow_kg_s, total_pressure_pa, total_temperature_k, area_m2 [, fuel_air_ratio]",
)];
const FLO_OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "flow_variables",
    "flow_variables",
    "mach, static_pressure_pa, static_temperature_k, velocity_m_s, density_kg_m3, gamma",
)];

/// FLO's state columns: mass flow, total pressure and temperature, area,
/// and the optional fuel-air ratio (run and check).
#[allow(clippy::type_complexity)]
fn flow_states(t: &Table) -> Result<([&[f64]; 4], Option<&[f64]>)> {
    let f = t.opt_real("fuel_air_ratio")?;
    Ok((
        [
            t.real("mass_flow_kg_s")?,
            t.real("total_pressure_pa")?,
            t.real("total_temperature_k")?,
            t.real("area_m2")?,
        ],
        f,
    ))
}

impl Module for Flo {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "FLO",
            title: "Flow Variables (thermodynamic utility)",
            section: "7.1",
            summary: "From mass flow, total pressure and total temperature through an area: Mach number, static \
             pressure and temperature, velocity and density, with constant γ (eqs 18-22) or variable γ \
             (eqs 23-31); subsonic root by bracketing, an error past the choking mass flow of eq (18).",
            params: FLO_PARAMS,
            inputs: FLO_INPUTS,
            outputs: FLO_OUTPUTS,
        }
    }
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        match role {
            "states" => flow_states(t).map(|_| ()),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let t = ctx.input("states")?;
        let ([m, pt, tt, a], f) = flow_states(t)?;
        let variable = p.text("method")? == "variable";
        let (gamma, h) = (p.real("gamma")?, p.real("humidity")?);
        let mut c = Columns::new(&[
            ("mach", Dim::None),
            ("static_pressure", Dim::Pressure),
            ("static_temperature", Dim::Temperature),
            ("velocity", Dim::Velocity),
            ("density", Dim::Density),
            ("gamma", Dim::None),
        ]);
        for r in 0..t.rows() {
            let gas = GasMixture::new(f.map_or(0.0, |f| f[r]), h)
                .map_err(|e| Error::input(format!("{}: {}: {e}", t.origin, t.row_label(r))))?;
            let s = if variable {
                flow_variable_gamma_si(m[r], pt[r], tt[r], a[r], &gas)
            } else {
                flow_constant_gamma_si(m[r], pt[r], tt[r], a[r], gamma, gas.gas_constant())
            }
            .map_err(|e| Error::input(format!("{}: {}: {e}", t.origin, t.row_label(r))))?;
            c.push_row(&[
                s.mach,
                s.p_static,
                s.t_static,
                s.velocity,
                s.density,
                s.gamma_static,
            ]);
        }
        ctx.output("flow_variables", c.table())
    }
}
