//! Flight-path physics of ANOPP (NASA TM-83199 Part 1, sections 2.3–2.6).
//!
//! Every method produces the same two outputs, bundled in [`Trajectory`]:
//!
//! * the **Flight-Path Table** ([`FlightPoint`], `anopp_core`'s row of
//!   the table GEO reads): time, aircraft position in
//!   Earth-fixed flight axes (x along the runway in the direction of flight,
//!   y to the right, z down; `altitude_m = -z` is the height above the
//!   runway), body-axis Euler angles and wind-axis Euler angles relative to
//!   the body (all in radians);
//! * the **Source Variables Table** ([`SourceState`], `anopp_core`'s row
//!   of the table the engine and source modules read): source time, Mach
//!   number, engine power setting, flap setting, landing-gear position and
//!   the ambient density, sound speed, viscosity and absolute humidity at the
//!   aircraft, with a new row whenever one of them changes by more than its
//!   update criterion ([`SourceUpdate`]).
//!
//! Methods:
//!
//! * [`sfo`] — Steady Flyover (section 2.6): kinematic straight segments.
//! * [`jto`] — Jet Takeoff (section 2.4): ground roll, rotation, climb,
//!   cutback and steady turn from the equations of motion.
//! * [`jld`] — Jet Landing (section 2.5): multi-segment approach and rollout.
//! * [`fli`] — Flight Dynamics (section 2.3): 2-DOF integration under
//!   control tables α(t), δ_f(t), π_e(t), with ground effect and fuel burn.
//! * [`modules::upa`] — a user's own path (table / CSV) completed into the
//!   same two tables (deck module UPA).
//!
//! The atmosphere is supplied through the [`Ambient`] trait (altitude above
//! the reference level, i.e. runway altitude plus height above the runway).
//! Aerodynamic and engine data are supplied as the simple tables of
//! [`tables`].
//!
//! Axes follow `spec/NOTES.md` (section 2.2): Earth-fixed flight axes, x along
//! the runway in the direction of flight, y right, z down. Gravity is
//! g_r = 9.80665 m/s² (NOTES.md, Table II of 2.1).

pub mod fli;
pub mod jld;
pub mod jto;
pub mod modules;
mod rk;
pub mod sfo;
mod source;
pub mod tables;

pub use fli::{
    flight_dynamics, FliAeroTable, FliControls, FliEnd, FliEngineTable, FliForces, FliInputs,
    FliResult, FliState, FliTables,
};
pub use jld::{jet_landing, JldInputs, JldSegment};
pub use jto::{jet_takeoff, JtoCutback, JtoInputs, JtoTables, JtoTurn};
pub use modules::fli::{fli_inputs, fli_tables_from, Fli};
pub use modules::upa::{user_path, user_path_input, Upa, UserPathInput, UserPathOptions};
pub use modules::{path_from_tables, path_tables, Jld, Jto, Sfo};
pub use sfo::{
    fly_segment, fly_segments, GearReset, SfoFinalAltitude, SfoOptions, SfoSegment, SfoState,
};
pub use tables::{GearDragTable, Grid2, LiftDragTable, Table1, ThrustTable};

/// Standard gravitational acceleration g_r, m/s² (NOTES.md 2.1 Table II).
pub const G_R: f64 = 9.80665;

/// Ambient atmospheric state at one altitude: ATM's type (one definition
/// for the workspace, issue 12). The trajectory methods read its
/// temperature, pressure, density, sound speed, viscosity and humidity.
pub use atmosphere::AmbientState;

/// Source of ambient properties as a function of altitude.
pub trait Ambient {
    /// Ambient state at `altitude_m` above the reference level of the
    /// atmosphere (usually sea level). The trajectory methods call it with
    /// runway altitude + height of the aircraft above the runway
    /// (SFO eq (19)).
    fn at_altitude(&self, altitude_m: f64) -> AmbientState;
}

/// An atmosphere that is the same at all altitudes (for tests and simple
/// studies).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformAmbient(pub AmbientState);

impl UniformAmbient {
    /// The sea-level reference state of NOTES.md 2.1 Table II with the given
    /// absolute humidity.
    pub fn sea_level(humidity_pct_mole: f64) -> Self {
        use anopp_core::constants::{C_R, K_R, MU_R, P_R, RHO_R, T_R};
        UniformAmbient(AmbientState {
            altitude_m: 0.0,
            temperature_k: T_R,
            pressure_pa: P_R,
            density_kg_m3: RHO_R,
            sound_speed_m_s: C_R,
            mean_sound_speed_m_s: C_R,
            viscosity_kg_m_s: MU_R,
            conductivity_w_m_k: K_R,
            impedance_kg_m2_s: RHO_R * C_R,
            humidity_pct_mole,
        })
    }
}

impl Ambient for UniformAmbient {
    fn at_altitude(&self, _altitude_m: f64) -> AmbientState {
        self.0
    }
}

/// One row of the Flight-Path Table (defined with the table's reader and
/// writer in `anopp_core`, which GEO and FPT read it with).
pub use anopp_core::flight_path::FlightPoint;

/// One row of the Source Variables Table (defined with the table's reader
/// and writer in `anopp_core`, which the engine and source-noise modules
/// read it with).
pub use anopp_core::source_variables::SourceState;

/// What every method computes: the rows of its two output tables, the
/// flight path and the source variables. Not `anopp_core`'s
/// [`anopp_core::FlightPath`] (GEO's interpolable path, read from the
/// first table): a trajectory also carries the second table, and its rows
/// are built and appended to one at a time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Flight-Path Table, increasing time.
    pub points: Vec<FlightPoint>,
    /// Source Variables Table, increasing source time. The last row is always
    /// at the final time of the path.
    pub source: Vec<SourceState>,
}

impl Trajectory {
    /// Append `other` (which must start where `self` ends, as with the SFO
    /// APPEND flag). A point or source row of `other` at the same time as the
    /// last one of `self` replaces it (the join is stored once, with the
    /// attitude and configuration of the new segment).
    pub fn append(&mut self, other: Trajectory) -> Result<(), TrajectoryError> {
        const EPS: f64 = 1e-9;
        if let (Some(last), Some(first)) = (self.points.last(), other.points.first()) {
            if first.time_s < last.time_s - EPS {
                return Err(TrajectoryError::invalid(
                    "append",
                    format!(
                        "appended path starts at t = {} s, before the end of the existing path (t = {} s)",
                        first.time_s, last.time_s
                    ),
                ));
            }
            if (first.time_s - last.time_s).abs() <= EPS {
                self.points.pop();
            }
        }
        if let (Some(last), Some(first)) = (self.source.last(), other.source.first()) {
            if (first.time_s - last.time_s).abs() <= EPS {
                self.source.pop();
            }
        }
        self.points.extend(other.points);
        self.source.extend(other.source);
        Ok(())
    }
}

/// Update criteria of the Source Variables Table.
///
/// A new row is written at the start of every segment or stage, whenever the
/// flap setting or gear position changes, whenever the power setting differs
/// from the last row by more than the fraction `delta_power` of the last
/// row's |Π| (any change from Π = 0), whenever the Mach number differs from
/// the last row by more than `delta_mach`, and whenever density, sound speed
/// or viscosity differ from the last row by more than the fraction
/// `ambient_relative` (humidity: by more than `ambient_relative` times its
/// last value, or 1e-6 % mole absolute).
///
/// The manual (2.6) adds a row "whenever one of the eight quantities changes
/// value"; with `ambient_relative = 0`, `delta_mach = 0` and
/// `delta_power = 0` that literal rule is obtained. The default 1 % ambient
/// criterion keeps the table small in a real atmosphere (1 % in ρc is
/// 0.04 dB); the default 1 % power criterion stops a trimmed approach (JLD),
/// whose power follows the density continuously, from writing a row at
/// every output time (1 % of the power setting is a few tenths of a dB of
/// engine noise at most).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceUpdate {
    /// Mach number update criterion ΔM (≥ 0). Default 0.05 (SFO 2.6: "Generally
    /// ΔM = 0.05 is adequate"). Used by SFO, JTO and JLD.
    pub delta_mach: f64,
    /// Relative change of ambient properties that starts a new row (≥ 0).
    /// Default 0.01.
    pub ambient_relative: f64,
    /// Relative change of the power setting that starts a new row (≥ 0;
    /// fraction of the last row's |Π|). Default 0.01 (1 %). Used where the
    /// power varies continuously: JLD (trimmed approach), JTO (cutback),
    /// UPA (a `power_setting` column).
    pub delta_power: f64,
}

impl Default for SourceUpdate {
    fn default() -> Self {
        SourceUpdate {
            delta_mach: 0.05,
            ambient_relative: 0.01,
            delta_power: 0.01,
        }
    }
}

impl SourceUpdate {
    /// Check the criteria are finite and non-negative.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        check_nonneg("source_update.delta_mach", self.delta_mach)?;
        check_nonneg("source_update.ambient_relative", self.ambient_relative)?;
        check_nonneg("source_update.delta_power", self.delta_power)
    }
}

/// Errors of the trajectory methods.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// A parameter is out of its valid range.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// Parameter name (field name of the input struct).
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A table is malformed.
    #[error("invalid table `{name}`: {reason}")]
    InvalidTable {
        /// Table name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The ambient model returned a non-physical state.
    #[error("ambient state at altitude {altitude_m} m is not physical: {reason}")]
    BadAmbient {
        /// Altitude asked for, m above the reference level.
        altitude_m: f64,
        /// What is wrong.
        reason: String,
    },
    /// JTO: rotation speed not above the stall speed.
    #[error("rotation speed {rotation_speed_m_s:.3} m/s is not above the stall speed {stall_speed_m_s:.3} m/s (C_L,max = {cl_max:.4} at the take-off flap setting)")]
    RotationBelowStall {
        /// Requested rotation speed, m/s.
        rotation_speed_m_s: f64,
        /// Stall speed sqrt(2W/(ρ A_w C_L,max)), m/s.
        stall_speed_m_s: f64,
        /// Maximum lift coefficient of the table at the flap setting.
        cl_max: f64,
    },
    /// JTO: the requested climb angle cannot be flown.
    #[error("climb angle {requested_deg:.3} deg is not attainable at the climb speed {climb_speed_m_s:.3} m/s; the steady climb angle attainable there is {attainable_deg:.3} deg")]
    ClimbNotAttainable {
        /// Requested climb angle, deg.
        requested_deg: f64,
        /// Climb speed, m/s.
        climb_speed_m_s: f64,
        /// Steady-state climb angle attainable at that speed, deg.
        attainable_deg: f64,
    },
    /// JTO: climb condition 2 or 3 cannot be held — no angle of attack in
    /// the lift/drag table solves eq (31) (dV/dt = 0 at V_climb) or eq (32)
    /// (dθ_w/dt = 0 at θ_climb). `name` is the input field most directly
    /// responsible (`climb_speed_m_s` or `climb_angle_deg`); the reason says
    /// which condition failed and what is attainable.
    #[error("{reason}")]
    ClimbConditionFailed {
        /// Input field (of [`JtoInputs`]) to change.
        name: &'static str,
        /// What failed and what is attainable.
        reason: String,
    },
    /// The procedure cannot be flown for another reason.
    #[error("procedure cannot be flown: {0}")]
    Infeasible(String),
    /// A computation produced a non-finite value.
    #[error("non-finite value in {0}")]
    NonFinite(String),
}

impl TrajectoryError {
    /// [`TrajectoryError::InvalidParameter`] of the field `name`.
    pub fn invalid(name: &'static str, reason: impl Into<String>) -> Self {
        TrajectoryError::InvalidParameter {
            name,
            reason: reason.into(),
        }
    }
}

/// A settings struct against the ranges its deck declaration states
/// (`anopp_core::fill::check`), for callers that build it in code.
pub(crate) fn check_declared<T>(
    fields: &[anopp_core::fill::Field<T>],
    s: &T,
) -> Result<(), TrajectoryError> {
    anopp_core::fill::check(fields, s)
        .map_err(|(name, reason)| TrajectoryError::InvalidParameter { name, reason })
}

pub(crate) fn check_finite(name: &'static str, v: f64) -> Result<(), TrajectoryError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(TrajectoryError::invalid(
            name,
            format!("must be finite, got {v}"),
        ))
    }
}

pub(crate) fn check_nonneg(name: &'static str, v: f64) -> Result<(), TrajectoryError> {
    check_finite(name, v)?;
    if v < 0.0 {
        return Err(TrajectoryError::invalid(
            name,
            format!("must be >= 0, got {v}"),
        ));
    }
    Ok(())
}

pub(crate) fn check_pos(name: &'static str, v: f64) -> Result<(), TrajectoryError> {
    check_finite(name, v)?;
    if v <= 0.0 {
        return Err(TrajectoryError::invalid(
            name,
            format!("must be > 0, got {v}"),
        ));
    }
    Ok(())
}

pub(crate) fn check_range(
    name: &'static str,
    v: f64,
    lo: f64,
    hi: f64,
) -> Result<(), TrajectoryError> {
    check_finite(name, v)?;
    if v < lo || v > hi {
        return Err(TrajectoryError::invalid(
            name,
            format!("must be in [{lo}, {hi}], got {v}"),
        ));
    }
    Ok(())
}

/// Query the ambient model and check the result is physical.
pub(crate) fn ambient_at(
    ambient: &dyn Ambient,
    altitude_m: f64,
) -> Result<AmbientState, TrajectoryError> {
    let s = ambient.at_altitude(altitude_m);
    let bad = |reason: &str| TrajectoryError::BadAmbient {
        altitude_m,
        reason: reason.to_string(),
    };
    let all = [
        s.temperature_k,
        s.pressure_pa,
        s.density_kg_m3,
        s.sound_speed_m_s,
        s.viscosity_kg_m_s,
        s.humidity_pct_mole,
    ];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(bad("non-finite value"));
    }
    if s.density_kg_m3 <= 0.0 || s.sound_speed_m_s <= 0.0 {
        return Err(bad("density and sound speed must be > 0"));
    }
    if s.viscosity_kg_m_s < 0.0 || s.humidity_pct_mole < 0.0 {
        return Err(bad("viscosity and humidity must be >= 0"));
    }
    Ok(s)
}

/// Build a flight point from the kinematic state and attitude (β = 0):
/// θ_b = θ_w + α, ψ_b = ψ_w, φ_b = φ_w (JTO eqs (1)–(3)); relative wind
/// angles (0, −α, 0) (JTO eqs (4)–(6), SFO eq (17), JLD eq (20)).
#[allow(clippy::too_many_arguments)]
pub(crate) fn make_point(
    time_s: f64,
    x_m: f64,
    y_m: f64,
    altitude_m: f64,
    speed_m_s: f64,
    gamma_rad: f64,
    heading_rad: f64,
    bank_rad: f64,
    alpha_rad: f64,
    sound_speed_m_s: f64,
) -> FlightPoint {
    FlightPoint {
        time_s,
        x_m,
        y_m,
        z_m: -altitude_m,
        altitude_m,
        body_psi_rad: heading_rad,
        body_theta_rad: gamma_rad + alpha_rad,
        body_phi_rad: bank_rad,
        wind_psi_rad: 0.0,
        wind_theta_rad: -alpha_rad,
        wind_phi_rad: 0.0,
        speed_m_s,
        flight_path_angle_rad: gamma_rad,
        heading_rad,
        alpha_rad,
        mach: speed_m_s / sound_speed_m_s,
    }
}

pub(crate) fn check_path_finite(path: &Trajectory) -> Result<(), TrajectoryError> {
    for p in &path.points {
        let v = [
            p.time_s,
            p.x_m,
            p.y_m,
            p.z_m,
            p.body_psi_rad,
            p.body_theta_rad,
            p.body_phi_rad,
            p.wind_theta_rad,
            p.speed_m_s,
            p.mach,
        ];
        if v.iter().any(|x| !x.is_finite()) {
            return Err(TrajectoryError::NonFinite(format!(
                "flight point at t = {} s",
                p.time_s
            )));
        }
    }
    for s in &path.source {
        let v = [s.time_s, s.mach, s.power_setting, s.flap_deg];
        if v.iter().any(|x| !x.is_finite()) {
            return Err(TrajectoryError::NonFinite(format!(
                "source row at t = {} s",
                s.time_s
            )));
        }
    }
    Ok(())
}
