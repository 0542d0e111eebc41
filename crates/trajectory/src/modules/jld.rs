//! JLD — Jet Landing Module (manual 2.5) as a deck module; the physics is
//! in [`crate::jld`], the shared tables and keys in [`super`].

use super::*;

/// JLD — Jet Landing Module, manual 2.5.
///
/// Approach segments (Landing Profile Table: `segment_altitude`,
/// `segment_angle`, `segment_speed`, one value per segment, outermost
/// first; the manual allows five, any number is accepted) from x_i of
/// eqs (8)/(9) (x = 0 where the path crosses `threshold_altitude`), α from
/// C_L = W cos θ_w/(½ρV²A_w) by inversion of the lift_drag table
/// (eqs 12/13), total thrust from eq (14) and the power setting from the
/// engine_thrust table, landing flap and gear down at and below
/// `gear_altitude` (`approach_flap` above), touchdown at height 0 on the
/// last segment's line, rollout (eqs 17/18) with rolling friction and
/// thrust `reverse_power` (negative: reverse at |Π_RV|) to `final_speed`.
/// Details and departures: [`crate::jld`].
///
/// Tables as for JTO. Parameters: weight, wing_area, n_engines and the three
/// segment lists required; others as listed by `anopp explain JLD`.
pub struct Jld;

/// JLD's own fields; [`JLD_FIELDS`] adds the source-update criteria.
const JLD_OWN_FIELDS: &[Field<JldInputs>] = &[
    Field::list(
        "segments.start_altitude_m",
        ParamSpec::new(
            "segment_altitude",
            ParamKind::RealList(Dim::Length),
            ParamDefault::Required,
            "start height above the runway z_n of each approach segment, decreasing, above \
             threshold_altitude",
        )
        .range(0.0, 20000.0, Severity::Error),
        |s: &JldInputs| s.segments.iter().map(|g| g.start_altitude_m).collect(),
    ),
    Field::list(
        "segments.flight_path_angle_deg",
        ParamSpec::new(
            "segment_angle",
            ParamKind::RealList(Dim::Angle),
            ParamDefault::Required,
            "flight-path angle θ_w,n of each segment (negative, descending)",
        )
        .range(-30.0, -0.1, Severity::Error),
        |s: &JldInputs| s.segments.iter().map(|g| g.flight_path_angle_deg).collect(),
    ),
    Field::list(
        "segments.speed_m_s",
        ParamSpec::new(
            "segment_speed",
            ParamKind::RealList(Dim::Velocity),
            ParamDefault::Required,
            "approach speed V_n of each segment",
        )
        .range(1.0, 400.0, Severity::Error),
        |s: &JldInputs| s.segments.iter().map(|g| g.speed_m_s).collect(),
    ),
    field!(
        JldInputs,
        threshold_altitude_m,
        ParamSpec::new(
            "threshold_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(15.24),
            "threshold crossing height z_H (x = 0 there; 50 ft)",
        )
        .range(0.0, 100.0, Severity::Error)
    ),
    field!(
        JldInputs,
        gear_altitude_m,
        ParamSpec::new(
            "gear_altitude",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(300.0),
            "height z_Lg at which landing flap and gear are extended",
        )
        .range(0.0, 20000.0, Severity::Error)
    ),
    field!(
        JldInputs,
        landing_flap_deg,
        ParamSpec::new(
            "landing_flap",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(30.0),
            "landing flap setting δ_f (at and below gear_altitude, and on the rollout)",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    field!(
        JldInputs,
        approach_flap_deg,
        ParamSpec::new(
            "approach_flap",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "flap setting above gear_altitude (not in the manual)",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    field!(
        JldInputs,
        reverse_power,
        ParamSpec::new(
            "reverse_power",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(0.0),
            "thrust-reverser power setting Π_RV on the rollout (negative: reverse thrust at \
             |Π_RV|)",
        )
    ),
    field!(
        JldInputs,
        final_speed_m_s,
        ParamSpec::new(
            "final_speed",
            ParamKind::Real(Dim::Velocity),
            ParamDefault::Real(10.0),
            "rollout ends at this speed V_f (below the touchdown speed)",
        )
        .range(0.0, 400.0, Severity::Error)
    ),
    field!(
        JldInputs,
        ground_alpha_deg,
        ParamSpec::new(
            "ground_alpha",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "angle of attack on the rollout α_g",
        )
        .range(-30.0, 30.0, Severity::Error)
    ),
    field!(JldInputs, weight_n, WEIGHT),
    field!(JldInputs, wing_area_m2, WING_AREA),
    field!(JldInputs, n_engines, count, N_ENGINES),
    field!(JldInputs, engine_inclination_deg, ENGINE_INCLINATION),
    field!(
        JldInputs,
        rolling_friction,
        ParamSpec::new(
            "rolling_friction",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(0.02),
            "rolling friction coefficient τ on the rollout (braking: a larger value)",
        )
        .range(0.0, 1.0, Severity::Error)
    ),
    field!(
        JldInputs,
        initial_time_s,
        ParamSpec::new(
            "initial_time",
            ParamKind::Real(Dim::Time),
            ParamDefault::Real(0.0),
            "time at the start of the approach",
        )
    ),
    field!(JldInputs, dt_s, DT),
    field!(JldInputs, runway_altitude_m, RUNWAY_ALTITUDE),
];
pub(crate) const JLD_FIELDS: &[Field<JldInputs>] =
    &fill::join::<_, 21>(&[JLD_OWN_FIELDS, &source_update_fields::<_, 3>()]);

const JLD_PARAMS: &[ParamSpec] = &fill::specs::<JldInputs, 21>(JLD_FIELDS);

const JLD_INPUTS: &[TableSlot] = &[ATMOSPHERE_IN, LIFT_DRAG_IN, GEAR_DRAG_IN, THRUST_IN];

/// A JLD error at its deck key; an error about the segment list as a whole
/// is reported at `segment_altitude`, which sets their number.
fn jld_err(p: &Params, e: TrajectoryError) -> Error {
    map_err_with(
        p,
        |n| match n {
            "segments" => Some("segment_altitude"),
            _ => fill::key_of(JLD_FIELDS, n),
        },
        e,
    )
}

/// JLD inputs from validated parameters (`zref`: runway altitude).
pub fn jld_inputs(p: &Params, zref: f64) -> Result<JldInputs> {
    let list = |k: &str| -> Result<Vec<f64>> { Ok(p.real_list(k)?.unwrap_or(&[]).to_vec()) };
    let (h, a, v) = (
        list("segment_altitude")?,
        list("segment_angle")?,
        list("segment_speed")?,
    );
    if h.is_empty() {
        return Err(Error::input(format!(
            "{}: at least one approach segment is needed",
            p.where_("segment_altitude")
        )));
    }
    for (k, l) in [("segment_angle", &a), ("segment_speed", &v)] {
        if l.len() != h.len() {
            return Err(Error::input(format!(
                "{}: {} values for {} segments (one per segment_altitude)",
                p.where_(k),
                l.len(),
                h.len()
            )));
        }
    }
    let segments = (0..h.len())
        .map(|i| JldSegment {
            start_altitude_m: h[i],
            flight_path_angle_deg: a[i],
            speed_m_s: v[i],
        })
        .collect();
    let mut inputs = JldInputs {
        segments,
        runway_altitude_m: zref,
        source_update: source_update(p, true)?,
        ..JldInputs::default()
    };
    fill::fill(p, JLD_FIELDS, &mut inputs)?;
    inputs.validate().map_err(|e| jld_err(p, e))?;
    Ok(inputs)
}

impl Module for Jld {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "JLD",
            title: "Jet Landing Module",
            section: "2.5",
            summary: "Jet landing: approach segments at constant speed and flight-path angle (segment_altitude, \
             segment_angle, segment_speed; start x from eqs 8/9, x = 0 at the threshold), α by \
             inverting C_L = W cos θ/(½ρV²A_w) in the lift_drag table (eqs 12/13), thrust from eq (14) \
             and the power setting from engine_thrust, landing flap and gear at gear_altitude, \
             touchdown on the last segment's line, rollout (eqs 17/18) with rolling friction and \
             reverse_power to final_speed. Tables as for JTO. No Table I in the manual: defaults and \
             ranges are this implementation's.",
            params: JLD_PARAMS,
            inputs: JLD_INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        check_inputs(p, jld_inputs)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let atm = read_atmosphere(ctx)?;
        let zref = runway_altitude(p, &atm)?;
        let inputs = jld_inputs(p, zref)?;
        let tables = read_jto_tables(ctx)?;
        let path = jet_landing(&inputs, &tables, &atm).map_err(|e| jld_err(p, e))?;
        warn_outside_atmosphere(ctx, &path, &atm, zref);
        output_path(ctx, &path)
    }
}
