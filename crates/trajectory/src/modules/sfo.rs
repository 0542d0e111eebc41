//! SFO — Steady Flyover Module (manual 2.6) as a deck module; the physics
//! is in [`crate::sfo`], the shared tables and keys in [`super`].

use super::*;

/// SFO — Steady Flyover Module, manual 2.6.
///
/// One deck entry flies one straight segment at constant velocity or uniform
/// acceleration (eqs (1)–(19), with eqs (13)–(17) reconstructed as in the
/// [`crate::sfo`] docs): d from eqs (7)–(10), a = (V_f² − V_i²)/(2d)
/// (eq 6), t = 2d/(V_i + V_f) (eq 11), heading ψ_w = atan2(Δy, Δx)
/// (eq 12), climb angle θ_w = atan2(Δh, √(Δx² + Δy²)) (eq 13), final
/// height by ZOPT: `final_altitude` (ZOPT 1) or `climb_angle` (ZOPT 2,
/// eq 14: Δh = √(Δx² + Δy²) tan θ_w); neither means level flight. Points at
/// t_i + kΔt and exactly at the segment end. Hover: V_i = V_f = 0, no
/// motion, for `final_time` − t_i or `duration` seconds.
///
/// `append = true` continues the path in the input tables `previous_path`
/// and `previous_source` (default `flight_path`, `source_variables`, i.e.
/// the previous SFO's outputs): their final time, x, y, altitude, speed and
/// gear position are this segment's initial conditions, and the outputs are
/// the whole path, the join stored once (with this segment's attitude and
/// configuration). Without append the initial conditions are the `initial_*`
/// parameters (all default 0; gear down), which are an error with append.
///
/// Parameters (deck units; ranges are this implementation's, the manual
/// has no Table I for 2.6):
///
/// | key | default | range |
/// |---|---|---|
/// | append | false | |
/// | initial_time, initial_x, initial_y | 0 | finite |
/// | initial_altitude | 0 m | 0 … 20000 m |
/// | initial_speed | 0 m/s | 0 … 1000 m/s |
/// | final_x, final_y | initial x, y | finite |
/// | final_speed | the initial speed | 0 … 1000 m/s |
/// | final_altitude (ZOPT 1) | the initial altitude | 0 … 20000 m |
/// | climb_angle (ZOPT 2) | — | −89 … 89 deg |
/// | final_time / duration | hover only | |
/// | power_setting | 100 | finite |
/// | flap | 0 deg | −90 … 90 deg |
/// | alpha | 0 deg | −90 … 90 deg |
/// | gear_down | previous (append) or true | |
/// | gear_reset_time | none | ≥ 0, within the segment |
/// | gear_reset_to | the opposite of the position at the start | "up", "down" |
/// | dt | 0.5 s | 0.001 … 100 s |
/// | runway_altitude | atmosphere ground | −500 … 10000 m (advisory) |
/// | delta_mach | 0.05 | 0 … 1 |
/// | ambient_update | 1 % | 0 … 100 % |
pub struct Sfo;

/// SFO's own fields; [`SFO_FIELDS`] adds the source-update criteria.
const SFO_OWN_FIELDS: &[Field<SfoSegment>] = &[
    Field::adapter(
        "append",
        ParamSpec::new(
            "append",
            ParamKind::Bool,
            ParamDefault::Bool(false),
            "continue the path of the `previous_path`/`previous_source` tables (APPEND): its \
             final conditions are this segment's initial conditions",
        ),
    ),
    Field::adapter(
        "time_s",
        ParamSpec::new(
            "initial_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Optional,
            "initial time t_i (default 0; not with append)",
        ),
    ),
    Field::adapter(
        "x_m",
        ParamSpec::new(
            "initial_x",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "initial longitudinal position x_i (default 0; not with append)",
        ),
    ),
    Field::adapter(
        "y_m",
        ParamSpec::new(
            "initial_y",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "initial lateral position y_i, positive right (default 0; not with append)",
        ),
    ),
    Field::adapter(
        "altitude_m",
        ParamSpec::new(
            "initial_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "initial height above the runway −z_i (default 0; not with append)",
        )
        .range(0.0, 20000.0, Severity::Error),
    ),
    Field::adapter(
        "speed_m_s",
        ParamSpec::new(
            "initial_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Optional,
            "initial speed V_i (default 0; not with append)",
        )
        .range(0.0, 1000.0, Severity::Error),
    ),
    Field::adapter(
        "final_x_m",
        ParamSpec::new(
            "final_x",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "final longitudinal position x_f (default: the initial x)",
        ),
    ),
    Field::adapter(
        "final_y_m",
        ParamSpec::new(
            "final_y",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "final lateral position y_f (default: the initial y)",
        ),
    ),
    Field::adapter(
        "final_speed_m_s",
        ParamSpec::new(
            "final_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Optional,
            "final speed V_f (default: the initial speed, constant velocity)",
        )
        .range(0.0, 1000.0, Severity::Error),
    ),
    Field::adapter(
        "final_altitude.altitude_m",
        ParamSpec::new(
            "final_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Optional,
            "ZOPT 1: final height above the runway −z_f (default: level flight)",
        )
        .range(0.0, 20000.0, Severity::Error),
    ),
    Field::adapter(
        "final_altitude.climb_angle_deg",
        ParamSpec::new(
            "climb_angle",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Optional,
            "ZOPT 2: climb angle θ_w, positive climbing; final height by eq (14)",
        )
        .range(-89.0, 89.0, Severity::Error),
    ),
    Field::adapter(
        "final_time_s",
        ParamSpec::new(
            "final_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Optional,
            "hover (V_i = V_f = 0) only: final time t_f",
        ),
    ),
    Field::adapter(
        "duration",
        ParamSpec::new(
            "duration",
            ParamKind::Real(Dim::Time),
            ParamDefault::Optional,
            "hover (V_i = V_f = 0) only: segment duration, instead of final_time",
        )
        .range(1e-6, 1e6, Severity::Error),
    ),
    field!(
        SfoSegment,
        power_setting,
        ParamSpec::new(
            "power_setting",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(100.0),
            "engine power setting Π (percent maximum thrust)",
        )
    ),
    field!(
        SfoSegment,
        flap_deg,
        ParamSpec::new(
            "flap",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "flap setting δ_f",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    field!(
        SfoSegment,
        alpha_deg,
        ParamSpec::new(
            "alpha",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "angle of attack α (θ_b = θ_w + α, eq 15)",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    Field::adapter(
        "gear_down",
        ParamSpec::new(
            "gear_down",
            ParamKind::Bool,
            ParamDefault::Optional,
            "landing-gear position L_Lg at the start of the segment (default: the previous path's \
             with append, else down)",
        ),
    ),
    Field::adapter(
        "gear_reset.time_s",
        ParamSpec::new(
            "gear_reset_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Optional,
            "landing-gear reset time t_Lg after the start of the segment",
        )
        .range(0.0, 1e6, Severity::Error),
    ),
    Field::adapter(
        "gear_reset_to",
        ParamSpec::new(
            "gear_reset_to",
            ParamKind::Choice(&["up", "down"]),
            ParamDefault::Optional,
            "gear position after the reset (default: the opposite of the position at the start)",
        ),
    ),
    Field::adapter("dt_s", DT),
    Field::adapter("runway_altitude_m", RUNWAY_ALTITUDE),
];
pub(crate) const SFO_FIELDS: &[Field<SfoSegment>] =
    &fill::join::<_, 23>(&[SFO_OWN_FIELDS, &source_update_fields::<_, 2>()]);

const SFO_PARAMS: &[ParamSpec] = &fill::specs::<SfoSegment, 23>(SFO_FIELDS);

const SFO_INPUTS: &[TableSlot] = &[
    ATMOSPHERE_IN,
    TableSlot::optional(
        "previous_path",
        "flight_path",
        "with append = true: the path to continue (flight_path columns)",
    ),
    TableSlot::optional(
        "previous_source",
        "source_variables",
        "with append = true: its source variables (source_variables columns)",
    ),
];

const SFO_INITIAL_KEYS: &[&str] = &[
    "initial_time",
    "initial_x",
    "initial_y",
    "initial_altitude",
    "initial_speed",
];

impl Sfo {
    fn check_keys(p: &Params) -> Result<()> {
        if p.bool("append")? {
            if let Some(k) = SFO_INITIAL_KEYS.iter().find(|k| p.is_given(k)) {
                return Err(Error::input(format!(
                    "{}: with append = true the initial conditions are the final conditions of the \
                     previous path; remove `{k}`",
                    p.where_(k)
                )));
            }
        }
        if p.is_given("final_altitude") && p.is_given("climb_angle") {
            return Err(Error::input(format!(
                "{}: give either final_altitude (ZOPT 1) or climb_angle (ZOPT 2), not both",
                p.where_("climb_angle")
            )));
        }
        if p.is_given("final_time") && p.is_given("duration") {
            return Err(Error::input(format!(
                "{}: give either final_time or duration, not both",
                p.where_("duration")
            )));
        }
        if p.is_given("gear_reset_to") && !p.is_given("gear_reset_time") {
            return Err(Error::input(format!(
                "{}: gear_reset_to needs gear_reset_time",
                p.where_("gear_reset_to")
            )));
        }
        Ok(())
    }

    /// Initial conditions: from the previous path (append) or the parameters.
    fn initial(ctx: &Context) -> Result<(SfoState, Option<Trajectory>)> {
        let p = ctx.params;
        if !p.bool("append")? {
            let r = |k: &str| -> Result<f64> { Ok(p.opt_real(k)?.unwrap_or(0.0)) };
            let state = SfoState {
                time_s: r("initial_time")?,
                speed_m_s: r("initial_speed")?,
                x_m: r("initial_x")?,
                y_m: r("initial_y")?,
                altitude_m: r("initial_altitude")?,
                gear_down: true,
                step: 0,
            };
            return Ok((state, None));
        }
        let missing = |role: &str, name: &str| {
            Error::input(format!(
                "{}: append = true but there is no table `{name}` (input `{role}`) to continue; run \
                 a flight-path module first or name the tables with inputs = {{ previous_path = \
                 \"...\", previous_source = \"...\" }}",
                p.where_("append")
            ))
        };
        let fp = ctx
            .try_input("previous_path")?
            .ok_or_else(|| missing("previous_path", "flight_path"))?;
        let sv = ctx
            .try_input("previous_source")?
            .ok_or_else(|| missing("previous_source", "source_variables"))?;
        let prev = path_from_tables(fp, sv).map_err(|e| e.context(p.where_("append")))?;
        let (Some(last), Some(last_src)) = (prev.points.last(), prev.source.last()) else {
            return Err(Error::input(format!(
                "{}: the previous path ({}) is empty",
                p.where_("append"),
                fp.origin
            )));
        };
        let state = SfoState {
            time_s: last.time_s,
            speed_m_s: last.speed_m_s,
            x_m: last.x_m,
            y_m: last.y_m,
            altitude_m: last.altitude_m,
            gear_down: last_src.gear_down >= 0.5,
            step: 0,
        };
        if let Err(e) = state.validate() {
            return Err(Error::input(format!(
                "{}: the final conditions of the previous path ({}) cannot start a segment: {e}",
                p.where_("append"),
                fp.origin
            )));
        }
        Ok((state, Some(prev)))
    }
}

impl Module for Sfo {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "SFO",
            title: "Steady Flyover Module",
            section: "2.6",
            summary: "One straight flight-path segment per entry at constant velocity or uniform acceleration \
             (eqs 1-19; eqs 13-17 reconstructed): a = (V_f² − V_i²)/2d (eq 6), t = 2d/(V_i + V_f) \
             (eq 11). Final height by final_altitude (ZOPT 1) or climb_angle (ZOPT 2, eq 14); neither \
             is level flight. Hover when V_i = V_f = 0 (final_time or duration). append = true \
             continues the previous path (tables flight_path/source_variables): its final time, \
             position, altitude, speed and gear are the initial conditions, and the outputs hold the \
             whole path. Gear reset at gear_reset_time. Mach and ambient from the atmosphere table at \
             runway_altitude + height. Points at t_i + kΔt and at the segment end; source_variables \
             rows by ΔM (delta_mach) and ambient_update. No Table I in the manual: defaults and ranges \
             are this implementation's.",
            params: SFO_PARAMS,
            inputs: SFO_INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        Sfo::check_keys(p)?;
        Ok(Vec::new())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        Sfo::check_keys(p)?;
        let atm = read_atmosphere(ctx)?;
        let zref = runway_altitude(p, &atm)?;
        let (mut initial, prev) = Sfo::initial(ctx)?;
        if p.is_given("gear_down") {
            initial.gear_down = p.bool("gear_down")?;
        }
        let final_speed = p.opt_real("final_speed")?.unwrap_or(initial.speed_m_s);
        let final_altitude = match (p.opt_real("final_altitude")?, p.opt_real("climb_angle")?) {
            (_, Some(a)) => SfoFinalAltitude::ClimbAngle { climb_angle_deg: a },
            (Some(h), None) => SfoFinalAltitude::Altitude { altitude_m: h },
            (None, None) => SfoFinalAltitude::Altitude {
                altitude_m: initial.altitude_m,
            },
        };
        let hover = initial.speed_m_s == 0.0 && final_speed == 0.0;
        let final_time = match (p.opt_real("final_time")?, p.opt_real("duration")?) {
            (Some(t), _) => t,
            (None, Some(d)) => initial.time_s + d,
            (None, None) if hover => {
                return Err(Error::input(format!(
                    "{}: hover segment (initial and final speed 0): give final_time or duration",
                    ctx.label
                )))
            }
            (None, None) => 0.0,
        };
        let mut warnings = Vec::new();
        if !hover {
            for k in ["final_time", "duration"] {
                if p.is_given(k) {
                    warnings.push(format!(
                        "{}: used only for hover (V_i = V_f = 0); ignored",
                        p.where_(k)
                    ));
                }
            }
        }
        let gear_reset = match p.opt_real("gear_reset_time")? {
            None => None,
            Some(t) => Some(GearReset {
                time_s: t,
                gear_down: match p.opt_text("gear_reset_to")? {
                    Some("down") => true,
                    Some(_) => false,
                    None => !initial.gear_down,
                },
            }),
        };
        let mut segment = SfoSegment {
            final_speed_m_s: final_speed,
            final_x_m: p.opt_real("final_x")?.unwrap_or(initial.x_m),
            final_y_m: p.opt_real("final_y")?.unwrap_or(initial.y_m),
            final_altitude,
            final_time_s: final_time,
            gear_down_initial: Some(initial.gear_down),
            gear_reset,
            source_update: source_update(p, false)?,
            ..SfoSegment::default()
        };
        fill::fill(p, SFO_FIELDS, &mut segment)?;
        let options = SfoOptions {
            dt_s: p.real("dt")?,
            runway_altitude_m: zref,
        };
        // The segment's final time comes from `duration` when that is given.
        let duration = p.is_given("duration");
        let keys = |name: &str| match name {
            "final_time_s" if duration => Some("duration"),
            _ => fill::key_of(SFO_FIELDS, name),
        };
        let (seg_path, _) = fly_segment(&initial, &segment, &atm, &options)
            .map_err(|e| map_err_with(p, keys, e))?;
        let path = match prev {
            None => seg_path,
            Some(mut prev) => {
                prev.append(seg_path)
                    .map_err(|e| map_err_with(p, keys, e))?;
                prev
            }
        };
        for w in warnings {
            ctx.warn(w);
        }
        warn_outside_atmosphere(ctx, &path, &atm, zref);
        output_path(ctx, &path)
    }
}
