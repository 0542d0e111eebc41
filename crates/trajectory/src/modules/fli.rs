//! FLI as a deck module (manual section 2.3).
//!
//! Same output tables as SFO/JTO/JLD ([`crate::modules`]): `flight_path`
//! (`time_s, x_m, y_m, z_m, altitude_m, body_psi_deg, body_theta_deg,
//! body_phi_deg, wind_psi_deg, wind_theta_deg, wind_phi_deg, speed_m_s,
//! flight_path_angle_deg, mach`) and `source_variables` (`time_s, mach,
//! power_setting, flap_deg, gear_down, density_kg_m3, sound_speed_m_s,
//! viscosity_kg_m_s, humidity_pct_mole`).

use anopp_core::field;
use anopp_core::fill::{self, Field};
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::units::Dim;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

use crate::fli::{
    flight_dynamics, FliAeroTable, FliControls, FliEngineTable, FliInputs, FliTables,
};
use crate::{path_tables, TrajectoryError};

/// FLI — Flight Dynamics Module, manual 2.3.
///
/// Two-degree-of-freedom trajectory (eqs (1)–(10), equivalently the
/// dimensionless eqs (11)–(17)) flown under the control-variable table
/// α(t), δ_f(t), π_e(t) and the landing-gear retraction time, with ground
/// roll (eq (3), friction τ), lift-off, ground effect through h/b, the
/// engine table in the manual's dimensionless form (thrust eqs (4)/(5)),
/// and mass decreasing by the fuel flow (eqs (8)/(14)). Fourth-order
/// Runge–Kutta with step-doubling error control (`tolerance`, `min_step`,
/// `max_step`), output every `dt`. The run ends at `final_time` or when the
/// speed, distance or height reaches `final_speed`, `final_x` or
/// `final_altitude` (from the side of its initial value). Body pitch
/// θ_b = α + θ (eq (24)), wind angle relative to the body −α (eq (25)).
/// Source variables: a row at the start, at every control time, at gear
/// retraction, whenever the speed has changed by `delta_v` (ΔV) since the
/// last row, when an ambient property changes by `ambient_update`, and at
/// the end. Equations, reconstructions of the damaged eqs (10), (12), (14)
/// and the choices made: [`crate::fli`].
///
/// Input tables (long form, LOADed from CSV, any row order, complete grids):
///
/// * `controls` (role `controls`): `time_s, alpha_deg, flap_deg,
///   power_setting`, strictly increasing time; linear between rows, held
///   outside. α, δ_f and π must lie inside the aero and engine axes.
/// * `lift_drag` (role `lift_drag`): `alpha_deg, flap_deg, cl, cd` and
///   optionally `height_span` (h/b, ground effect; without it no ground
///   effect). Trilinear, clamped (above the largest h/b its values are held).
/// * `gear_drag` (role `gear_drag`, optional): `cl, cd_gear`; absent: no
///   gear drag.
/// * `engine_performance` (role `engine_performance`): `power_setting,
///   mach, air_flow, fuel_flow, specific_thrust` per engine, dimensionless:
///   ṁ_a* and ṁ_f* re ρ_a c_a A_e, t_e* re c_a (2.3 Input).
/// * `atmosphere` (ATM output).
///
/// Parameters, defaults from Table I of 2.3 (ranges are this
/// implementation's):
///
/// | key | Table I | default | range |
/// |---|---|---|---|
/// | delta_v | ΔV | 30 m/s | 0.01 … 1000 m/s |
/// | wing_area | A_w | 100 m² | 0.01 … 10000 m² |
/// | engine_area | A_e | π/4 m² | 1e-4 … 100 m² |
/// | span | b | 20 m | 0.1 … 200 m |
/// | reference_mass | m_0 | 10000 kg | 1 … 1e7 kg |
/// | n_engines | N | 1 | 1 … 16 |
/// | runway_altitude | h_0 | atmosphere ground | −500 … 10000 m (advisory) |
/// | rolling_friction | τ | 0.01 | 0 … 1 |
/// | engine_inclination | ε_e | 0 deg | −30 … 30 deg |
/// | initial_mass | m_1 | 10000 kg | 1 … 1e7 kg |
/// | initial_time | t_1 | 0 s | |
/// | initial_speed | V_1 | 0 m/s | 0 … 1000 m/s |
/// | initial_x | x_1 | 0 m | |
/// | initial_y | y_1 | 0 m | |
/// | initial_altitude | h_1 (above the runway) | 0 m | 0 … 20000 m |
/// | initial_flight_path_angle | θ_1 | 0 deg | −89 … 89 deg |
/// | final_time | t_n | 100 s | > initial_time |
/// | final_speed | V_n | 125 m/s | 0 … 1000 m/s |
/// | final_x | x_n | 10000 m | |
/// | final_altitude | h_n (above the runway) | 10000 m | 0 … 30000 m |
/// | gear_retraction_time | t_Lg | none (gear down) | |
/// | dt | | 0.5 s | 0.001 … 100 s |
/// | tolerance | | 1e-6 | 1e-12 … 1e-2 |
/// | min_step | | 1e-4 s | 1e-9 … 10 s |
/// | max_step | | 0.5 s | 1e-9 … 10 s |
/// | ambient_update | | 1 % | 0 … 100 % |
pub struct Fli;

pub(crate) const FLI_FIELDS: &[Field<FliInputs>] = &[
    field!(
        FliInputs,
        delta_v_m_s,
        ParamSpec::new(
            "delta_v",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Real(30.0),
            "ΔV: a source_variables row whenever the speed has changed by this much since \
             the last row (Table I)",
        )
        .range(0.01, 1000.0, Severity::Error)
    ),
    field!(
        FliInputs,
        wing_area_m2,
        ParamSpec::new(
            "wing_area",
            ParamKind::Real(Dim::Area),
            ParamDefault::Real(100.0),
            "wing reference area A_w",
        )
        .range(0.01, 10000.0, Severity::Error)
    ),
    field!(
        FliInputs,
        engine_area_m2,
        ParamSpec::new(
            "engine_area",
            ParamKind::Real(Dim::Area),
            ParamDefault::Real(std::f64::consts::FRAC_PI_4),
            "engine inlet-face reference area A_e (reference of the dimensionless engine flows)",
        )
        .range(1e-4, 100.0, Severity::Error)
    ),
    field!(
        FliInputs,
        span_m,
        ParamSpec::new(
            "span",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(20.0),
            "wing span b (ground-effect argument h/b)",
        )
        .range(0.1, 200.0, Severity::Error)
    ),
    field!(
        FliInputs,
        reference_mass_kg,
        ParamSpec::new(
            "reference_mass",
            ParamKind::Real(Dim::Mass),
            ParamDefault::Real(10000.0),
            "reference mass m_0 of the dimensionless equations (scale of the mass state)",
        )
        .range(1.0, 1e7, Severity::Error)
    ),
    field!(
        FliInputs,
        n_engines,
        count,
        ParamSpec::new(
            "n_engines",
            ParamKind::Int,
            ParamDefault::Int(1),
            "number of engines N (identical, same power setting)",
        )
        .range(1.0, 16.0, Severity::Error)
    ),
    field!(
        FliInputs,
        runway_altitude_m,
        crate::modules::RUNWAY_ALTITUDE
    ),
    field!(
        FliInputs,
        rolling_friction,
        ParamSpec::new(
            "rolling_friction",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(0.01),
            "rolling friction coefficient τ on the runway",
        )
        .range(0.0, 1.0, Severity::Error)
    ),
    field!(
        FliInputs,
        engine_inclination_deg,
        crate::modules::ENGINE_INCLINATION
    ),
    field!(
        FliInputs,
        initial_mass_kg,
        ParamSpec::new(
            "initial_mass",
            ParamKind::Real(Dim::Mass),
            ParamDefault::Real(10000.0),
            "initial aircraft mass m_1",
        )
        .range(1.0, 1e7, Severity::Error)
    ),
    field!(
        FliInputs,
        initial_time_s,
        ParamSpec::new(
            "initial_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Real(0.0),
            "initial time t_1",
        )
    ),
    field!(
        FliInputs,
        initial_speed_m_s,
        ParamSpec::new(
            "initial_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Real(0.0),
            "initial speed V_1 (> 0 when starting in the air)",
        )
        .range(0.0, 1000.0, Severity::Error)
    ),
    field!(
        FliInputs,
        initial_x_m,
        ParamSpec::new(
            "initial_x",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(0.0),
            "initial longitudinal position x_1",
        )
    ),
    field!(
        FliInputs,
        initial_y_m,
        ParamSpec::new(
            "initial_y",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(0.0),
            "lateral position y_1 (constant)",
        )
    ),
    field!(
        FliInputs,
        initial_altitude_m,
        ParamSpec::new(
            "initial_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(0.0),
            "initial height above the runway h_1 (0 with initial_flight_path_angle <= 0: on the \
             runway)",
        )
        .range(0.0, 20000.0, Severity::Error)
    ),
    field!(
        FliInputs,
        initial_flight_path_angle_deg,
        ParamSpec::new(
            "initial_flight_path_angle",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "initial flight-path angle θ_1, positive climbing",
        )
        .range(-89.0, 89.0, Severity::Error)
    ),
    field!(
        FliInputs,
        final_time_s,
        ParamSpec::new(
            "final_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Real(100.0),
            "final time t_n",
        )
    ),
    field!(
        FliInputs,
        final_speed_m_s,
        ParamSpec::new(
            "final_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Real(125.0),
            "final speed limit V_n: the run ends when V reaches it from the side of V_1 (not used \
             when equal to V_1)",
        )
        .range(0.0, 1000.0, Severity::Error)
    ),
    field!(
        FliInputs,
        final_x_m,
        ParamSpec::new(
            "final_x",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(10000.0),
            "final distance limit x_n (from the side of x_1)",
        )
    ),
    field!(
        FliInputs,
        final_altitude_m,
        ParamSpec::new(
            "final_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(10000.0),
            "final height limit h_n above the runway (from the side of h_1)",
        )
        .range(0.0, 30000.0, Severity::Error)
    ),
    Field::group(
        "gear_retraction_time_s",
        ParamSpec::new(
            "gear_retraction_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Optional,
            "landing-gear retraction time t_Lg (absent: the gear stays down; at or before \
             initial_time: up from the start)",
        ),
        |s: &FliInputs| s.gear_retraction_time_s,
    ),
    field!(FliInputs, dt_s, crate::modules::DT),
    field!(FliInputs, tolerance, crate::modules::TOLERANCE),
    field!(FliInputs, min_step_s, crate::modules::MIN_STEP),
    field!(FliInputs, max_step_s, crate::modules::MAX_STEP),
    Field::adapter("ambient_relative", crate::modules::AMBIENT_UPDATE),
];

const FLI_PARAMS: &[ParamSpec] = &fill::specs::<FliInputs, 26>(FLI_FIELDS);

const FLI_INPUTS: &[TableSlot] = &[
    TableSlot::required(
        "atmosphere",
        "atmosphere",
        "ATM output (altitude_m above the reference level, density_kg_m3, sound_speed_m_s, \
         viscosity_kg_m_s, humidity_pct_mole, …)",
    ),
    TableSlot::required(
        "controls",
        "controls",
        "control variables: time_s, alpha_deg, flap_deg, power_setting (linear in time, held \
         outside)",
    ),
    TableSlot::required(
        "lift_drag",
        "lift_drag",
        "C_L, C_D(α, δ_f[, h/b]) in long form: alpha_deg, flap_deg, [height_span,] cl, cd \
         (complete grid, any row order)",
    ),
    TableSlot::optional(
        "gear_drag",
        "gear_drag",
        "landing-gear drag C_D,Lg(C_L): cl, cd_gear (absent: no gear drag)",
    ),
    TableSlot::required(
        "engine_performance",
        "engine_performance",
        "per engine, dimensionless: power_setting, mach, air_flow (ṁ_a* re ρ_a c_a A_e), \
         fuel_flow (ṁ_f* re ρ_a c_a A_e), specific_thrust (t_e* re c_a) (complete grid)",
    ),
];

fn map_err(p: &Params, e: TrajectoryError) -> Error {
    match &e {
        TrajectoryError::InvalidTable { name, .. } => {
            let role = name.split('.').next().unwrap_or(name);
            let role = match role {
                "aero" => "lift_drag",
                "engine" => "engine_performance",
                r => r,
            };
            Error::input(format!("{}: input `{role}`: {e}", p.module))
        }
        _ => crate::modules::map_err(p, FLI_FIELDS, e),
    }
}

/// FLI inputs from validated parameters (`zref`: runway altitude h_0).
pub fn fli_inputs(p: &Params, zref: f64) -> Result<FliInputs> {
    let mut inputs = FliInputs {
        gear_retraction_time_s: p.opt_real("gear_retraction_time")?,
        runway_altitude_m: zref,
        ambient_relative: p.real("ambient_update")? / 100.0,
        ..FliInputs::default()
    };
    fill::fill(p, FLI_FIELDS, &mut inputs)?;
    inputs.validate().map_err(|e| map_err(p, e))?;
    Ok(inputs)
}

/// Read the FLI tables (controls, lift_drag, optional gear_drag,
/// engine_performance) from deck tables.
pub fn fli_tables_from(
    controls: &Table,
    lift_drag: &Table,
    gear_drag: Option<&Table>,
    engine: &Table,
) -> Result<FliTables> {
    let tab_err = |role: &str, t: &Table, e: TrajectoryError| {
        Error::input(format!("input `{role}` ({}): {e}", t.origin))
    };
    // controls
    let c = |n: &str| {
        controls
            .real(n)
            .map(<[f64]>::to_vec)
            .map_err(|e| e.context("input `controls`"))
    };
    let (ct, ca, cf, cp) = (
        c(schema::TIME_S)?,
        c(schema::ALPHA_DEG)?,
        c(schema::FLAP_DEG)?,
        c(schema::POWER_SETTING)?,
    );
    if ct.is_empty() {
        return Err(Error::input(format!(
            "input `controls` ({}): the table is empty",
            controls.origin
        )));
    }
    if let Some(i) = (1..ct.len()).find(|&i| !(ct[i] > ct[i - 1])) {
        return Err(Error::input(format!(
            "input `controls` ({}): {}: time_s = {} does not increase (previous row {})",
            controls.origin,
            controls.row_label(i),
            ct[i],
            ct[i - 1]
        )));
    }
    let controls_t =
        FliControls::new(ct, ca, cf, cp).map_err(|e| tab_err("controls", controls, e))?;

    // aero
    let ground_effect = lift_drag.has("height_span");
    let axes: &[&str] = if ground_effect {
        &[schema::ALPHA_DEG, schema::FLAP_DEG, "height_span"]
    } else {
        &[schema::ALPHA_DEG, schema::FLAP_DEG]
    };
    let (mut ax, mut v) =
        crate::modules::long_grid_nd(lift_drag, "lift_drag", axes, &["cl", "cd"])?;
    let cd = v.pop().unwrap_or_default();
    let cl = v.pop().unwrap_or_default();
    let hb = if ground_effect {
        ax.pop().unwrap_or_default()
    } else {
        vec![0.0]
    };
    let flap = ax.pop().unwrap_or_default();
    let alpha = ax.pop().unwrap_or_default();
    let aero = FliAeroTable::new(alpha, flap, hb, cl, cd)
        .map_err(|e| tab_err("lift_drag", lift_drag, e))?;

    // gear drag
    let gear = gear_drag.map(crate::modules::gear_drag_table).transpose()?;

    // engine
    let (mut ax, mut v) = crate::modules::long_grid_nd(
        engine,
        "engine_performance",
        &[schema::POWER_SETTING, schema::MACH],
        &["air_flow", "fuel_flow", "specific_thrust"],
    )?;
    let te = v.pop().unwrap_or_default();
    let mf = v.pop().unwrap_or_default();
    let ma = v.pop().unwrap_or_default();
    let mach = ax.pop().unwrap_or_default();
    let power = ax.pop().unwrap_or_default();
    let engine_t = FliEngineTable::new(power, mach, ma, mf, te)
        .map_err(|e| tab_err("engine_performance", engine, e))?;
    Ok(FliTables {
        aero,
        gear_drag: gear,
        engine: engine_t,
        controls: controls_t,
    })
}

impl Module for Fli {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "FLI",
            title: "Flight Dynamics Module",
            section: "2.3",
            summary:
                "Two-degree-of-freedom flight dynamics (eqs 1-10, dimensionless eqs 11-17) under the \
             control table `controls` (time_s, alpha_deg, flap_deg, power_setting; linear in time) and \
             gear_retraction_time: ground roll with friction τ (eq 3), lift-off when the ground force \
             vanishes, lift/drag from lift_drag (alpha_deg, flap_deg, optional height_span h/b for \
             ground effect, cl, cd) plus gear_drag (cl, cd_gear, optional), thrust from the \
             dimensionless engine_performance table (power_setting, mach, air_flow, fuel_flow, \
             specific_thrust; eqs 4/5), mass decreasing by the fuel flow (eqs 8/14). RK4 with \
             step-doubling error control, output every dt; ends at final_time or when speed, x or \
             height reaches final_speed, final_x, final_altitude. source_variables rows at the control \
             times, gear retraction and every ΔV (delta_v) of speed change. Defaults from Table I of \
             2.3; eqs (10), (12), (14) reconstructed (see the crate docs).",
            params: FLI_PARAMS,
            inputs: FLI_INPUTS,
            outputs: super::OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        crate::modules::check_inputs(p, fli_inputs)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let atm = Atmosphere::from_table(ctx.input("atmosphere")?)
            .map_err(|e| e.context(format!("{}: input `atmosphere`", ctx.label)))?;
        let zref = p
            .opt_real("runway_altitude")?
            .unwrap_or_else(|| atm.ground_altitude_m());
        let inputs = fli_inputs(p, zref)?;
        let tables = fli_tables_from(
            ctx.input("controls")?,
            ctx.input("lift_drag")?,
            ctx.try_input("gear_drag")?,
            ctx.input("engine_performance")?,
        )
        .map_err(|e| e.context(&ctx.label))?;
        let result = flight_dynamics(&inputs, &tables, &atm).map_err(|e| map_err(p, e))?;
        let path = result.path;
        crate::modules::warn_outside_atmosphere(ctx, &path, &atm, zref);
        let (fp, sv) = path_tables(&path);
        ctx.output("flight_path", fp)?;
        ctx.output("source_variables", sv)
    }
}
