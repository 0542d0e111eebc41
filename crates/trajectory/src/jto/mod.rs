//! Jet Takeoff (JTO) Module — manual section 2.4.
//!
//! Ground roll from brake release, rotation, lift-off, climb (the four climb
//! conditions), optional cutback and optional steady turn, from the
//! two-degree-of-freedom equations of motion in wind axes with zero wind,
//! level runway, no ground effect and constant weight.
//!
//! # Equations
//!
//! * Eqs (17)–(20): dV/dt = [T cos(α+ε) − τF_g − D − W sin θ_w]/m,
//!   dθ_w/dt = [T sin(α+ε) + F_g + L − W cos θ_w]/(mV), dx/dt = V cos θ_w,
//!   dz/dt = −V sin θ_w; T = N_eng · T_e(Π, M) from the [`ThrustTable`].
//!   Integrated by fourth-order Runge-Kutta with step-doubling control: each
//!   step ξ satisfies ξ ≤ Δt, ξ_min ≤ ξ ≤ ξ_max (eqs (21)–(23)) and a local
//!   error estimate |y_(ξ/2,ξ/2) − y_ξ|/15 ≤ ε_tol · max(1, |y|) per component
//!   (V in m/s, θ_w and α in rad, x and height in m). At ξ_min the step is
//!   accepted whatever the estimate. Steps land exactly on the output times
//!   t_i + kΔt, on the gear-drag blend times and on the limits of the
//!   rotation; stage changes (V_rot, lift-off, V_climb, θ_climb, x_max, z_max)
//!   are located by bisection of the step to round-off.
//! * Eq (24): ground force F_g = W − L − T sin(α+ε) on the runway, 0 after
//!   lift-off; lift-off is when it vanishes.
//! * Eqs (25)–(27): L = ½ρV²A_w C_L(α, δ_f); D = ½ρV²A_w [C_D(α, δ_f) +
//!   k(Δt_climb) C_D,Lg(C_L)], k = 1 before 3 s after lift-off,
//!   cos((Δt_climb − 3)π/6) from 3 to 6 s, 0 after. The gear is reported up
//!   (Source Variables Table) from 3 s after lift-off.
//! * Eq (30): α increases at α̇ from V_rot until α_max.
//! * Climb condition 1 (V < V_climb, θ_w < θ_climb): rotation continues to
//!   α_max unless dV/dt < 0 ("overrotation"), when α decreases at 1 deg/s
//!   until dV/dt ≥ 0. The α rate is chosen at the start of each integration
//!   step and held over it (so ξ_max bounds the control lag). After the first
//!   overrotation the rotation is considered complete (α is not increased
//!   again), which avoids chattering.
//! * Condition 2 (V = V_climb first): α from eq (31) (dV/dt = 0), θ_w from
//!   eq (18).
//! * Condition 3 (θ_climb first): α from eq (32) (dθ_w/dt = 0), V from eq (17).
//! * Condition 4 (both reached): steady climb. α and θ_w solve eqs (17) and
//!   (18) = 0 together: θ_w(α) from eqs (33)/(34) and α from eq (32) with that
//!   θ_w. The steady solution is re-solved at every output time for the
//!   local density and thrust (constant V_climb, power Π), and the position
//!   advanced by eqs (37)/(38). The equilibrium residuals of eqs (35)/(36) are
//!   zero to the root-finding precision (≈1e-9 W).
//! * Cutback (eqs (42)–(44)): when the height reaches z_cutback in the steady
//!   climb (or at the start of the steady climb if already above it), the
//!   thrust falls linearly over Δt_cutback from its value to T_cutback of
//!   eq (42), α and V held; θ_w from eq (33) with the new thrust; then α,
//!   T_cutback and θ_cutback are held. The power setting reported is the
//!   inverse of the engine table for the thrust per engine.
//! * Steady turn (eqs (45)–(51)): in the steady climb (not during cutback),
//!   once the height reaches z_bank, ψ_w advances at Ω until the final
//!   heading ψ_bank (eq (52)); bank φ_w = atan(VΩ/g) (eq (48)); position by
//!   the exact arc of eqs (49)–(51). α and θ_w are held during the turn.
//! * Termination (eqs (39)–(41)): x ≥ x_max, height ≥ z_max or t ≥ t_max.
//! * Attitude: θ_b = θ_w + α, ψ_b = ψ_w, φ_b = φ_w; relative wind angles
//!   (0, −α, 0) (eqs (1)–(6)).
//!
//! # Feasibility checks (errors)
//!
//! * V_rot must exceed the stall speed √(2W/(ρA_w C_L,max(δ_f)))
//!   ([`TrajectoryError::RotationBelowStall`]).
//! * θ_climb must not exceed the steady climb angle attainable at V_climb
//!   with gear up at the initial height ([`TrajectoryError::ClimbNotAttainable`]
//!   reports the attainable angle); the same check is repeated in flight
//!   when condition 2 or 3 stops making progress.
//! * The aircraft must accelerate on the runway, α roots of eqs (31)/(32)
//!   must exist within the table, the cutback thrust must be below the
//!   current thrust, and the aircraft must not sink back to the runway.
//!
//! # Source Variables Table
//!
//! Rows at brake release, at gear retraction, at the end of the cutback
//! (the held cutback power), and whenever the ΔM / ambient / power criteria
//! of [`SourceUpdate`] are exceeded (the power changes only during the
//! cutback: a row when it has moved by more than `delta_power`, default 1 %,
//! from the last row), sampled at the output times; the last row is at the
//! final time.
//!
//! # Climb conditions that cannot be held
//!
//! When no angle of attack inside the lift/drag table solves eq (31)
//! (condition 2: hold V_climb) or eq (32) (condition 3: hold θ_climb),
//! [`TrajectoryError::ClimbConditionFailed`] names the condition, the input
//! to change (`climb_speed_m_s` or `climb_angle_deg`), the range of the
//! force balance over the table's α range, and what is attainable: the
//! speeds at which the current climb angle can be held (condition 2) or
//! the climb angle held (condition 3), scanned 1 … 400 m/s in 0.5 m/s steps,
//! and for condition 2 the climb angles at which V_climb can be held, for
//! condition 3 the C_L range of the table.
//!
//! # Inputs
//!
//! The manual gives no Table I for JTO; the defaults below are this crate's
//! (where FLI Table I, 2.3, has the same parameter its default is used).
//! Heights are positive up (height above the runway).

mod climb;
mod ground;
mod model;

use anopp_core::constants::DEG;

use crate::tables::{GearDragTable, LiftDragTable, ThrustTable};
use crate::{
    check_declared, check_path_finite, Ambient, SourceUpdate, Trajectory, TrajectoryError, G_R,
};
use ground::Flight;
use model::Model;

/// Steady turn parameters (BANK = TRUE).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JtoTurn {
    /// Turn altitude z_bank (height above the runway), m (≥ 0).
    pub altitude_m: f64,
    /// Turn rate Ω, deg/s (non-zero, |Ω| ≤ 10; positive = right turn).
    pub rate_deg_s: f64,
    /// Final flight-path heading ψ_bank, deg (same sign as Ω, |ψ| ≤ 360).
    pub final_heading_deg: f64,
}

/// Cutback parameters (CUTBACK = TRUE).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JtoCutback {
    /// Cutback altitude z_cutback (height above the runway), m (≥ 0).
    pub altitude_m: f64,
    /// Cutback climb angle θ_cutback, deg (−10 … 30).
    pub climb_angle_deg: f64,
    /// Time to complete cutback Δt_cutback, s (> 0).
    pub duration_s: f64,
}

/// JTO input parameters (manual 2.4 *Input*).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JtoInputs {
    /// Wing reference area A_w, m² (> 0; default 100).
    pub wing_area_m2: f64,
    /// Number of engines N_eng (1 … 16; default 1).
    pub n_engines: u32,
    /// Aircraft weight W (maximum takeoff weight), N (> 0; default 98066.5).
    pub weight_n: f64,
    /// Engine inclination angle ε, deg (−30 … 30; default 0).
    pub engine_inclination_deg: f64,
    /// Initial time t_i, s (default 0).
    pub initial_time_s: f64,
    /// Initial longitudinal position x_i, m (default 0).
    pub initial_x_m: f64,
    /// Initial height above the runway z_i, m (≥ 0; default 0; the manual
    /// recommends > 0 to keep observers off the source).
    pub initial_altitude_m: f64,
    /// Initial angle of attack α_i, deg (within the aero table; default 0).
    pub initial_alpha_deg: f64,
    /// Flap setting δ_f (constant during the takeoff), deg (default 0).
    pub flap_deg: f64,
    /// Maximum time t_max, s (> t_i; default 100).
    pub max_time_s: f64,
    /// Maximum distance x_max, m (> x_i; default 10000).
    pub max_x_m: f64,
    /// Maximum height z_max, m (> z_i; default 10000).
    pub max_altitude_m: f64,
    /// Desired climb speed V_climb, m/s (> V_rot; no default — must be set).
    pub climb_speed_m_s: f64,
    /// Rotation speed V_rot, m/s (> stall speed; no default — must be set).
    pub rotation_speed_m_s: f64,
    /// Desired climb angle θ_climb, deg (0 < θ ≤ 30; default 2.3).
    pub climb_angle_deg: f64,
    /// Engine power setting Π (units of the engine table; default 100).
    pub power_setting: f64,
    /// Rotation rate α̇, deg/s (> 0, ≤ 10; default 3).
    pub rotation_rate_deg_s: f64,
    /// Maximum angle of attack during rotation α_max, deg (≥ α_i, within
    /// the aero table; default 12).
    pub max_alpha_deg: f64,
    /// Rolling friction coefficient τ (0 … 1; default 0.01).
    pub rolling_friction: f64,
    /// Optional steady turn.
    pub turn: Option<JtoTurn>,
    /// Optional cutback.
    pub cutback: Option<JtoCutback>,
    /// Output time increment Δt, s (> 0; default 0.5).
    pub dt_s: f64,
    /// Error tolerance ε_tol (relative local error per step, 1e-12 … 1e-2;
    /// default 1e-6).
    pub tolerance: f64,
    /// Minimum integration step ξ_min, s (> 0; default 1e-4).
    pub min_step_s: f64,
    /// Maximum integration step ξ_max, s (≥ ξ_min; default 0.5; steps never
    /// exceed Δt).
    pub max_step_s: f64,
    /// Runway altitude above the reference level of the atmosphere, m
    /// (default 0).
    pub runway_altitude_m: f64,
    /// Source Variables Table criteria (ΔM default 0.05).
    pub source_update: SourceUpdate,
}

impl Default for JtoInputs {
    fn default() -> Self {
        JtoInputs {
            wing_area_m2: 100.0,
            n_engines: 1,
            weight_n: 10000.0 * G_R,
            engine_inclination_deg: 0.0,
            initial_time_s: 0.0,
            initial_x_m: 0.0,
            initial_altitude_m: 0.0,
            initial_alpha_deg: 0.0,
            flap_deg: 0.0,
            max_time_s: 100.0,
            max_x_m: 10000.0,
            max_altitude_m: 10000.0,
            climb_speed_m_s: 0.0,
            rotation_speed_m_s: 0.0,
            climb_angle_deg: 2.3,
            power_setting: 100.0,
            rotation_rate_deg_s: 3.0,
            max_alpha_deg: 12.0,
            rolling_friction: 0.01,
            turn: None,
            cutback: None,
            dt_s: 0.5,
            tolerance: 1e-6,
            min_step_s: 1e-4,
            max_step_s: 0.5,
            runway_altitude_m: 0.0,
            source_update: SourceUpdate::default(),
        }
    }
}

impl JtoInputs {
    /// Check every parameter is finite and in its declared range (the
    /// deck declaration, [`crate::modules::jto`]), and the relations
    /// between them.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        check_declared(crate::modules::jto::JTO_FIELDS, self)?;
        let invalid =
            |name: &'static str, reason: String| Err(TrajectoryError::invalid(name, reason));
        if self.max_time_s <= self.initial_time_s {
            return invalid("max_time_s", "must exceed initial_time_s".into());
        }
        if self.max_x_m <= self.initial_x_m {
            return invalid("max_x_m", "must exceed initial_x_m".into());
        }
        if self.max_altitude_m <= self.initial_altitude_m {
            return invalid("max_altitude_m", "must exceed initial_altitude_m".into());
        }
        if self.climb_speed_m_s <= self.rotation_speed_m_s {
            return invalid(
                "climb_speed_m_s",
                format!(
                    "must exceed rotation_speed_m_s ({} m/s), got {}",
                    self.rotation_speed_m_s, self.climb_speed_m_s
                ),
            );
        }
        if self.max_alpha_deg < self.initial_alpha_deg {
            return invalid("max_alpha_deg", "must be >= initial_alpha_deg".into());
        }
        if let Some(t) = self.turn {
            if t.rate_deg_s == 0.0 {
                return invalid("turn.rate_deg_s", "must be non-zero".into());
            }
            if t.final_heading_deg * t.rate_deg_s <= 0.0 {
                return invalid(
                    "turn.final_heading_deg",
                    "must be non-zero and of the same sign as the turn rate (initial heading is 0)"
                        .into(),
                );
            }
        }
        if self.max_step_s < self.min_step_s {
            return invalid("max_step_s", "must be >= min_step_s".into());
        }
        if (self.max_time_s - self.initial_time_s) / self.dt_s > 1e7 {
            return invalid("dt_s", "more than 1e7 output steps".into());
        }
        self.source_update.validate()
    }
}

/// The three JTO tables.
#[derive(Debug, Clone, PartialEq)]
pub struct JtoTables {
    /// C_L(α, δ_f), C_D(α, δ_f).
    pub aero: LiftDragTable,
    /// C_D,Lg(C_L).
    pub gear_drag: GearDragTable,
    /// T_e(Π, M), net thrust per engine, N.
    pub thrust: ThrustTable,
}

/// Fly the JTO takeoff procedure: the checks before brake release, then
/// the integrated stages (ground roll, rotation, climb conditions 1–3) and,
/// unless a limit ends the procedure first, the steady climb with its
/// optional cutback and turn.
pub fn jet_takeoff(
    inputs: &JtoInputs,
    tables: &JtoTables,
    ambient: &dyn Ambient,
) -> Result<Trajectory, TrajectoryError> {
    inputs.validate()?;
    let p = inputs;
    let model = Model {
        p,
        tab: tables,
        amb: ambient,
        m: p.weight_n / G_R,
        w: p.weight_n,
        eps: p.engine_inclination_deg * DEG,
    };
    model.check_alpha_in_table()?;
    let air0 = model.air(p.initial_altitude_m)?;
    model.check_above_stall(&air0)?;
    model.check_attainable(&air0)?;
    model.check_accelerates(&air0)?;

    let mut fl = Flight::at_brake_release(&model)?;
    let finished = fl.integrated_stages()?;
    if !finished {
        fl.steady_climb()?;
    } else if fl
        .points
        .last()
        .map(|q| (q.time_s - fl.t).abs() > 1e-9)
        .unwrap_or(true)
    {
        let (t, y) = (fl.t, fl.y);
        let (s, c) = fl.sample(t, &y, p.power_setting, !fl.gear_up)?;
        fl.rec.offer(s);
        fl.points.push(fl.point(t, &y, c, 0.0, 0.0, 0.0));
    }

    let path = Trajectory {
        points: fl.points,
        source: fl.rec.finish(),
    };
    check_path_finite(&path)?;
    Ok(path)
}
