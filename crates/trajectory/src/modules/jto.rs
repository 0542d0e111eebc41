//! JTO — Jet Takeoff Module (manual 2.4) as a deck module; the physics is
//! in [`crate::jto`], the shared tables and keys in [`super`].

use super::*;

/// JTO — Jet Takeoff Module, manual 2.4.
///
/// Ground roll from brake release, rotation at `rotation_speed` at
/// `rotation_rate` up to `max_alpha` (eq 30), lift-off when the ground force
/// of eq (24) vanishes, gear retraction 3 s after lift-off with the drag
/// blend of eq (26), the four climb conditions (α from eqs (31)/(32)),
/// steady climb (eq 33), optional cutback (eqs 42–44) and steady turn
/// (eqs 45–52), ending at `max_x`, `max_altitude` or `max_time`
/// (eqs 39–41). Eqs (17)–(20) by fourth-order Runge-Kutta with step control
/// (ε_tol `tolerance`, ξ_min `min_step`, ξ_max `max_step`); output every
/// `dt`. Details and departures: [`crate::jto`].
///
/// Tables: `lift_drag` (alpha_deg, flap_deg, cl, cd), `gear_drag`
/// (cl, cd_gear), `engine_thrust` (power_setting, mach, thrust_n per engine),
/// `atmosphere`.
///
/// Errors: a rotation speed below the stall speed, or a climb angle not
/// attainable at the climb speed, are run errors that give the stall speed
/// or the attainable angle.
///
/// Parameters (no Table I in the manual; where FLI's Table I, 2.3, has the
/// quantity its default is used): weight, wing_area, n_engines,
/// rotation_speed, climb_speed required; others as listed by
/// `anopp explain JTO` and in `JTO_PARAMS`. The cutback is flown when
/// `cutback_altitude` is given, the turn when `turn_altitude` is given.
pub struct Jto;

/// JTO's own fields; [`JTO_FIELDS`] adds the source-update criteria.
const JTO_OWN_FIELDS: &[Field<JtoInputs>] = &[
    field!(JtoInputs, weight_n, WEIGHT),
    field!(JtoInputs, wing_area_m2, WING_AREA),
    field!(JtoInputs, n_engines, count, N_ENGINES),
    field!(JtoInputs, engine_inclination_deg, ENGINE_INCLINATION),
    field!(
        JtoInputs,
        rotation_speed_m_s,
        ParamSpec::new(
            "rotation_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Required,
            "rotation speed V_rot (above the stall speed)",
        )
        .range(1.0, 400.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        climb_speed_m_s,
        ParamSpec::new(
            "climb_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Required,
            "desired climb speed V_climb (above V_rot)",
        )
        .range(1.0, 400.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        climb_angle_deg,
        ParamSpec::new(
            "climb_angle",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(2.3),
            "desired climb angle θ_climb (must be attainable at V_climb)",
        )
        .range(1e-6, 30.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        power_setting,
        ParamSpec::new(
            "power_setting",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(100.0),
            "engine power setting Π (units of the engine_thrust table)",
        )
    ),
    field!(
        JtoInputs,
        flap_deg,
        ParamSpec::new(
            "flap",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "takeoff flap setting δ_f (constant)",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        rotation_rate_deg_s,
        ParamSpec::new(
            "rotation_rate",
            ParamKind::Real(Dim::AngularRate),
            ParamDefault::Real(3.0),
            "rotation rate α̇",
        )
        .range(1e-6, 10.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        initial_alpha_deg,
        ParamSpec::new(
            "initial_alpha",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "angle of attack α_i on the ground roll (within the lift_drag table)",
        )
        .range(-30.0, 30.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        max_alpha_deg,
        ParamSpec::new(
            "max_alpha",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(12.0),
            "maximum angle of attack during rotation α_max (≥ α_i, within the lift_drag table)",
        )
        .range(-30.0, 30.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        rolling_friction,
        ParamSpec::new(
            "rolling_friction",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(0.01),
            "rolling friction coefficient τ",
        )
        .range(0.0, 1.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        initial_time_s,
        ParamSpec::new(
            "initial_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Real(0.0),
            "time at brake release t_i",
        )
    ),
    field!(
        JtoInputs,
        initial_x_m,
        ParamSpec::new(
            "initial_x",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(0.0),
            "position of brake release x_i",
        )
    ),
    field!(
        JtoInputs,
        initial_altitude_m,
        ParamSpec::new(
            "initial_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(0.0),
            "height of the source above the runway on the ground roll z_i (the manual recommends \
             > 0)",
        )
        .range(0.0, 100.0, Severity::Error)
    ),
    field!(
        JtoInputs,
        max_time_s,
        ParamSpec::new(
            "max_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Real(100.0),
            "end of the procedure t_max (eq 41)",
        )
    ),
    field!(
        JtoInputs,
        max_x_m,
        ParamSpec::new(
            "max_x",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(10000.0),
            "end of the procedure x_max (eq 39)",
        )
    ),
    field!(
        JtoInputs,
        max_altitude_m,
        ParamSpec::new(
            "max_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(10000.0),
            "end of the procedure z_max, height above the runway (eq 40)",
        )
    ),
    Field::group(
        "cutback.altitude_m",
        ParamSpec::new(
            "cutback_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "cutback at this height z_cutback (CUTBACK = TRUE when given)",
        )
        .range(0.0, 20000.0, Severity::Error),
        |s: &JtoInputs| s.cutback.map(|g| g.altitude_m),
    ),
    Field::group(
        "cutback.climb_angle_deg",
        ParamSpec::new(
            "cutback_climb_angle",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(3.0),
            "climb angle after cutback θ_cutback (eq 42)",
        )
        .range(-10.0, 30.0, Severity::Error),
        |s: &JtoInputs| s.cutback.map(|g| g.climb_angle_deg),
    ),
    Field::group(
        "cutback.duration_s",
        ParamSpec::new(
            "cutback_duration",
            ParamKind::Real(Dim::Time),
            ParamDefault::Real(5.0),
            "time to complete the cutback Δt_cutback",
        )
        .range(1e-3, 600.0, Severity::Error),
        |s: &JtoInputs| s.cutback.map(|g| g.duration_s),
    ),
    Field::group(
        "turn.altitude_m",
        ParamSpec::new(
            "turn_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "steady turn from this height z_bank (BANK = TRUE when given)",
        )
        .range(0.0, 20000.0, Severity::Error),
        |s: &JtoInputs| s.turn.map(|g| g.altitude_m),
    ),
    Field::group(
        "turn.rate_deg_s",
        ParamSpec::new(
            "turn_rate",
            ParamKind::Real(Dim::AngularRate),
            ParamDefault::Real(1.5),
            "turn rate Ω, positive right (eq 45)",
        )
        .range(-10.0, 10.0, Severity::Error),
        |s: &JtoInputs| s.turn.map(|g| g.rate_deg_s),
    ),
    Field::group(
        "turn.final_heading_deg",
        ParamSpec::new(
            "turn_final_heading",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(90.0),
            "final heading ψ_bank (same sign as turn_rate; eq 52)",
        )
        .range(-360.0, 360.0, Severity::Error),
        |s: &JtoInputs| s.turn.map(|g| g.final_heading_deg),
    ),
    field!(JtoInputs, dt_s, DT),
    field!(JtoInputs, tolerance, TOLERANCE),
    field!(JtoInputs, min_step_s, MIN_STEP),
    field!(JtoInputs, max_step_s, MAX_STEP),
    field!(JtoInputs, runway_altitude_m, RUNWAY_ALTITUDE),
];
pub(crate) const JTO_FIELDS: &[Field<JtoInputs>] =
    &fill::join::<_, 33>(&[JTO_OWN_FIELDS, &source_update_fields::<_, 3>()]);

const JTO_PARAMS: &[ParamSpec] = &fill::specs::<JtoInputs, 33>(JTO_FIELDS);

const JTO_INPUTS: &[TableSlot] = &[ATMOSPHERE_IN, LIFT_DRAG_IN, GEAR_DRAG_IN, THRUST_IN];

/// JTO inputs from validated parameters (`zref`: runway altitude).
pub fn jto_inputs(p: &Params, zref: f64) -> Result<JtoInputs> {
    let cutback = match p.opt_real("cutback_altitude")? {
        None => None,
        Some(h) => Some(JtoCutback {
            altitude_m: h,
            climb_angle_deg: p.real("cutback_climb_angle")?,
            duration_s: p.real("cutback_duration")?,
        }),
    };
    let turn = match p.opt_real("turn_altitude")? {
        None => None,
        Some(h) => Some(JtoTurn {
            altitude_m: h,
            rate_deg_s: p.real("turn_rate")?,
            final_heading_deg: p.real("turn_final_heading")?,
        }),
    };
    let mut inputs = JtoInputs {
        turn,
        cutback,
        runway_altitude_m: zref,
        source_update: source_update(p, true)?,
        ..JtoInputs::default()
    };
    fill::fill(p, JTO_FIELDS, &mut inputs)?;
    inputs.validate().map_err(|e| map_err(p, JTO_FIELDS, e))?;
    Ok(inputs)
}

impl Module for Jto {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "JTO",
            title: "Jet Takeoff Module",
            section: "2.4",
            summary:
                "Jet takeoff from the 2-DOF equations of motion (eqs 17-20, RK4 with step control to \
             tolerance between min_step and max_step): ground roll from brake release, rotation at \
             rotation_speed at rotation_rate to max_alpha, lift-off when the ground force (eq 24) \
             vanishes, gear up 3 s after lift-off with the drag blend of eq (26), the four climb \
             conditions (eqs 31/32), steady climb (eq 33), optional cutback (cutback_altitude, eqs \
             42-44) and steady turn (turn_altitude, eqs 45-52), ending at max_x, max_altitude or \
             max_time. Tables lift_drag (alpha_deg, flap_deg, cl, cd), gear_drag (cl, cd_gear), \
             engine_thrust (power_setting, mach, thrust_n per engine), atmosphere. Rotation below \
             stall or an unattainable climb angle are errors giving what is attainable. No Table I \
             in the manual: defaults and ranges are this implementation's.",
            params: JTO_PARAMS,
            inputs: JTO_INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        check_inputs(p, jto_inputs)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let atm = read_atmosphere(ctx)?;
        let zref = runway_altitude(p, &atm)?;
        let inputs = jto_inputs(p, zref)?;
        let tables = read_jto_tables(ctx)?;
        let path = jet_takeoff(&inputs, &tables, &atm).map_err(|e| map_err(p, JTO_FIELDS, e))?;
        warn_outside_atmosphere(ctx, &path, &atm, zref);
        output_path(ctx, &path)
    }
}
