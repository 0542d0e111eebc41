//! Flight Dynamics Module (FLI) — manual section 2.3.
//!
//! Two-degree-of-freedom trajectory of a trimmed aircraft (all forces through
//! the centre of mass, no yaw or roll) flown under a control-variable table
//! α(t), δ_f(t), π_e(t) and a landing-gear retraction time t_Lg, with the
//! aerodynamic coefficients C_L, C_D(α, δ_f, h/b) (ground effect through h/b),
//! the landing-gear drag C_D,Lg(C_L), the engine performance in the manual's
//! dimensionless form ṁ_a*, ṁ_f*, t_e*(M, π), and the mass decreasing by the
//! fuel flow.
//!
//! # Equations (manual 2.3, by number)
//!
//! * Eq (1), normal to the path (airborne, F_g = 0):
//!   m V dθ/dt = L + N T_e sin(α + ε) − m g_r cos θ.
//! * Eq (2), along the path:
//!   m dV/dt = N T_e cos(α + ε) − τ F_g − m g_r sin θ − D.
//! * Eq (3), ground force on the runway (h = h_0, θ = 0):
//!   F_g = m g_r − L − N T_e sin(α + ε), zero in the air.
//! * Eqs (4), (5): T_e = ṁ_e c_a t_e*, ṁ_e = ṁ_a + ṁ_f, with the engine table
//!   dimensionless as in the manual's Input list: ṁ_a = ρ_a c_a A_e ṁ_a*,
//!   ṁ_f = ρ_a c_a A_e ṁ_f*, so T_e = ρ_a c_a² A_e (ṁ_a* + ṁ_f*) t_e*
//!   (the product of eqs (11)/(12) with ρ_a c_a² A_w).
//! * Eqs (6), (7): L = ½ρ_a V² A_w C_L(α, δ_f, h/b),
//!   D = ½ρ_a V² A_w [C_D(α, δ_f, h/b) + C_D,Lg(C_L)], the gear term only
//!   while the gear is down (t < t_Lg).
//! * Eq (8) / (14): dm/dt = −N ṁ_f = −N ρ_a c_a A_e ṁ_f*(M, π).
//! * Eqs (9), (10) / (16), (17): dx/dt = V cos θ, dh/dt = V sin θ
//!   (z = −h, dz/dt = −V sin θ).
//! * Eqs (24), (25): θ_b = α + θ, wind-axis angle relative to the body −α.
//!
//! # Reconstructions and choices
//!
//! * **Eq (10)** is printed dz/dt = −V cos θ; the dimensionless eq (17)
//!   (dz*/dt* = −M sin θ) and the geometry give dh/dt = V sin θ, used here.
//! * **Eq (14)** is printed dm/dt* on the left; with eq (22) it is dm*/dt*.
//! * **Eq (12)**: the friction term −τF_g* H(−z*) is taken to act on the
//!   runway only (eq (3): F_g = 0 for h > h_0); the drag there includes the
//!   gear drag of eq (7). Eq (11) omits F_g*; on the runway θ = 0 and
//!   dθ/dt = 0 are imposed instead (the ground reaction balances eq (1)).
//! * **Dimensional integration.** Eqs (11)–(17) are eqs (1)–(10) divided by
//!   ρ_a c_a² A_w (forces) with t* = ρ_a c_a A_w t/m_0 (eqs (18)–(22)). With a
//!   real atmosphere ρ_a and c_a change with height, so the dimensionless
//!   time and Mach number of eqs (11)–(12) are not a fixed scaling (and
//!   dM/dt ≠ (dV/dt)/c_a). The state integrated is therefore (V, θ, x, h,
//!   m* = m/m_0), eqs (1), (2), (8), (9), (10), with the engine table in the
//!   dimensionless form of the manual; the unit tests check that the rates
//!   equal those of eqs (11)–(17) at a fixed atmosphere. m_0 (Table I) is the
//!   scale of the mass state for the error control.
//! * **Ground.** The aircraft is on the runway when h_1 = 0 and θ_1 ≤ 0 and
//!   F_g of eq (3) is positive. It lifts off when F_g vanishes (located by
//!   bisection of the step) and flies eq (1); if it comes back down to h = 0
//!   it touches down (θ set to 0, the vertical momentum taken by the gear)
//!   and rolls again. On the runway V does not become negative: at V = 0 a
//!   net backward force holds the aircraft at rest (static friction).
//! * **Heights** are above the runway; `runway_altitude_m` is h_0 of
//!   Table I, the altitude of the runway above the atmosphere's reference
//!   level (eq (21)); ambient properties are taken at h_0 + h. The ground
//!   effect argument is h/b with h the height of the flight-path reference
//!   point above the runway.
//! * **Controls** are linear in time between the control-table rows and
//!   held before the first and after the last. All N engines are identical
//!   and share π_e(t) and ε.
//! * **Tables** are bilinear/trilinear and clamped at their edges
//!   ([`crate::tables`]): above the largest h/b of the aero table the
//!   coefficients of that h/b are held (out of ground effect). Control values
//!   of α, δ_f or π outside the axes of the aero or engine table are input
//!   errors (when the axis has more than one point).
//! * **Final limits** (Table I t_n, V_n, x_n, h_n): the run ends at t_n, or
//!   as soon as V, x or h reaches its limit from the side of its initial
//!   value (so V_n < V_1 ends a deceleration, h_n < h_1 a descent). A limit
//!   equal to the initial value is not used.
//! * **Integration**: fourth-order Runge–Kutta with step-doubling error
//!   control (the same integrator as JTO, eqs (21)–(23) of 2.4): local error
//!   ≤ ε_tol · max(1, |y|) per component, steps between ξ_min and ξ_max,
//!   never past the next output time t_1 + kΔt, control time or gear time.
//!   Lift-off, touchdown, the ΔV updates and the final limits are located by
//!   bisection of the step.
//!
//! # Errors
//!
//! Invalid parameters and tables are [`TrajectoryError::InvalidParameter`] /
//! [`TrajectoryError::InvalidTable`]. A flight the controls cannot sustain —
//! the speed falls to zero in the air, the fuel flow consumes the mass, the
//! integration does not finish — is [`TrajectoryError::Infeasible`] with the
//! time and state. "The speed falls to zero" is V < 1 m/s off the runway
//! (eq (1) is singular at V = 0; a tail slide is not a trimmed flight).
//!
//! # Source Variables Table
//!
//! The source-time set is "the input control time set augmented with each
//! time when the velocity changes by ΔV" (2.3 Method): a row at t_1, at every
//! control time inside the flight, at t_Lg, whenever |V − V_row| reaches ΔV
//! (located in the step), whenever an ambient property changes by more than
//! the fraction `ambient_relative` of its last row (checked at the output
//! times; the crate's convention for a real atmosphere), and at the final
//! time. Control values are linear between control times, so the rows at the
//! control times represent them exactly under linear interpolation.

use crate::rk::{advance, locate_event, rk4, RateError, State, StepControl};
use crate::tables::{GearDragTable, Grid2, Table1};
use crate::{
    ambient_at, check_declared, check_nonneg, check_path_finite, make_point, Ambient, AmbientState,
    FlightPoint, SourceState, Trajectory, TrajectoryError, G_R,
};

use anopp_core::constants::DEG;

mod model;
mod tables;

use model::*;
pub use tables::{FliAeroTable, FliControls, FliEngineTable, FliTables};

// ---------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------

/// FLI input parameters (manual 2.3 Input, defaults of Table I).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FliInputs {
    /// Velocity increment of the source-time set ΔV, m/s (> 0; Table I 30).
    pub delta_v_m_s: f64,
    /// Wing reference area A_w, m² (> 0; Table I 100).
    pub wing_area_m2: f64,
    /// Engine inlet reference area A_e, m² (> 0; Table I π/4).
    pub engine_area_m2: f64,
    /// Wing span b, m (> 0; Table I 20).
    pub span_m: f64,
    /// Reference mass m_0, kg (> 0; Table I 10000).
    pub reference_mass_kg: f64,
    /// Number of engines N (1 … 16; Table I 1).
    pub n_engines: u32,
    /// Rolling friction coefficient τ (0 … 1; Table I 0.01).
    pub rolling_friction: f64,
    /// Engine inclination ε_e, deg (−30 … 30; Table I 0).
    pub engine_inclination_deg: f64,
    /// Initial mass m_1, kg (> 0; Table I 10000).
    pub initial_mass_kg: f64,
    /// Initial time t_1, s (Table I 0).
    pub initial_time_s: f64,
    /// Initial speed V_1, m/s (≥ 0, > 0 in the air; Table I 0).
    pub initial_speed_m_s: f64,
    /// Initial x_1, m (Table I 0).
    pub initial_x_m: f64,
    /// Lateral position y_1 (constant), m (Table I 0).
    pub initial_y_m: f64,
    /// Initial height above the runway h_1, m (≥ 0; Table I 0).
    pub initial_altitude_m: f64,
    /// Initial flight-path angle θ_1, deg (−89 … 89; Table I 0).
    pub initial_flight_path_angle_deg: f64,
    /// Final time t_n, s (> t_1; Table I 100).
    pub final_time_s: f64,
    /// Final speed limit V_n, m/s (≥ 0; Table I 125).
    pub final_speed_m_s: f64,
    /// Final distance limit x_n, m (Table I 10000).
    pub final_x_m: f64,
    /// Final height limit h_n above the runway, m (≥ 0; Table I 10000).
    pub final_altitude_m: f64,
    /// Landing-gear retraction time t_Lg, s (`None`: gear stays down; at or
    /// before t_1: up from the start).
    pub gear_retraction_time_s: Option<f64>,
    /// Output time increment Δt, s (> 0; 0.5).
    pub dt_s: f64,
    /// Error tolerance ε_tol (1e-12 … 1e-2; 1e-6).
    pub tolerance: f64,
    /// Minimum step ξ_min, s (> 0; 1e-4).
    pub min_step_s: f64,
    /// Maximum step ξ_max, s (≥ ξ_min; 0.5).
    pub max_step_s: f64,
    /// Runway altitude h_0 above the atmosphere's reference level, m
    /// (Table I 0).
    pub runway_altitude_m: f64,
    /// Relative ambient change that starts a source row (≥ 0; 0.01).
    pub ambient_relative: f64,
}

impl Default for FliInputs {
    fn default() -> Self {
        FliInputs {
            delta_v_m_s: 30.0,
            wing_area_m2: 100.0,
            engine_area_m2: std::f64::consts::FRAC_PI_4,
            span_m: 20.0,
            reference_mass_kg: 10000.0,
            n_engines: 1,
            rolling_friction: 0.01,
            engine_inclination_deg: 0.0,
            initial_mass_kg: 10000.0,
            initial_time_s: 0.0,
            initial_speed_m_s: 0.0,
            initial_x_m: 0.0,
            initial_y_m: 0.0,
            initial_altitude_m: 0.0,
            initial_flight_path_angle_deg: 0.0,
            final_time_s: 100.0,
            final_speed_m_s: 125.0,
            final_x_m: 10000.0,
            final_altitude_m: 10000.0,
            gear_retraction_time_s: None,
            dt_s: 0.5,
            tolerance: 1e-6,
            min_step_s: 1e-4,
            max_step_s: 0.5,
            runway_altitude_m: 0.0,
            ambient_relative: 0.01,
        }
    }
}

impl FliInputs {
    /// Check every parameter is finite and in its declared range (the deck
    /// declaration, [`crate::modules::fli`]; the error names the field),
    /// and the relations between them.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        check_declared(crate::modules::fli::FLI_FIELDS, self)?;
        let invalid =
            |name: &'static str, reason: String| Err(TrajectoryError::invalid(name, reason));
        if self.final_time_s <= self.initial_time_s {
            return invalid(
                "final_time_s",
                format!(
                    "must exceed initial_time_s ({} s), got {}",
                    self.initial_time_s, self.final_time_s
                ),
            );
        }
        if self.max_step_s < self.min_step_s {
            return invalid(
                "max_step_s",
                format!("must be >= min_step_s ({} s)", self.min_step_s),
            );
        }
        if (self.final_time_s - self.initial_time_s) / self.dt_s > 1e7 {
            return invalid("dt_s", "more than 1e7 output steps".into());
        }
        if (self.final_time_s - self.initial_time_s) / self.min_step_s > 1e8 {
            return invalid(
                "min_step_s",
                "more than 1e8 minimum steps in the flight time".into(),
            );
        }
        check_nonneg("ambient_relative", self.ambient_relative)
    }
}

// ---------------------------------------------------------------------------
// Model
// ---------------------------------------------------------------------------

/// Forces and rates at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FliForces {
    /// Total thrust N·T_e, N.
    pub thrust_n: f64,
    /// Lift, N.
    pub lift_n: f64,
    /// Drag including gear drag, N.
    pub drag_n: f64,
    /// Ground force F_g of eq (3) (0 in the air), N.
    pub ground_force_n: f64,
    /// Total fuel flow N·ṁ_f, kg/s.
    pub fuel_flow_kg_s: f64,
    /// C_L.
    pub cl: f64,
    /// C_D including C_D,Lg.
    pub cd: f64,
}

/// State history at one output point (same times as the flight-path points).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FliState {
    /// Time, s.
    pub time_s: f64,
    /// Aircraft mass m, kg.
    pub mass_kg: f64,
    /// On the runway.
    pub on_ground: bool,
    /// Landing gear down.
    pub gear_down: bool,
    /// Forces at this point.
    pub forces: FliForces,
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FliEnd {
    /// t = t_n.
    Time,
    /// V reached V_n.
    Speed,
    /// x reached x_n.
    Distance,
    /// h reached h_n.
    Altitude,
}

/// Result of [`flight_dynamics`].
#[derive(Debug, Clone, PartialEq)]
pub struct FliResult {
    /// The flight-path and source-variables tables.
    pub path: Trajectory,
    /// Mass, forces and ground contact at each flight-path point.
    pub history: Vec<FliState>,
    /// Lift-off time, if the aircraft left the runway.
    pub lift_off_time_s: Option<f64>,
    /// Why the run ended.
    pub end: FliEnd,
}

/// Fly the FLI trajectory: integrate eqs (1)–(10) under the control table
/// from the initial conditions until a final limit is reached.
pub fn flight_dynamics(
    inputs: &FliInputs,
    tables: &FliTables,
    ambient: &dyn Ambient,
) -> Result<FliResult, TrajectoryError> {
    inputs.validate()?;
    check_controls(tables)?;
    let p = inputs;
    let model = Model {
        p,
        tab: tables,
        amb: ambient,
        eps: p.engine_inclination_deg * DEG,
    };
    let t1 = p.initial_time_s;
    let m0 = p.reference_mass_kg;
    let (mut y, mut ground) = model.initial_state()?;
    let mut lift_off: Option<f64> = if ground { None } else { Some(t1) };

    let limits = FinalLimits::from(p, &y);

    let rate_error = RateError::default();
    let set_err = |e: TrajectoryError| rate_error.set(e);

    let mut points: Vec<FlightPoint> = Vec::new();
    let mut history: Vec<FliState> = Vec::new();
    let mut rows = Rows {
        rows: Vec::new(),
        v_row: y[0],
        relative: p.ambient_relative,
    };
    let record = |t: f64,
                  y: &State,
                  ground: bool,
                  points: &mut Vec<FlightPoint>,
                  history: &mut Vec<FliState>|
     -> Result<(), TrajectoryError> {
        let gear = model.gear_down(t);
        let (f, _) = model.eval(t, y, ground, gear)?;
        let air = model.air(y[3])?;
        let (a_deg, _, _) = tables.controls.at(t);
        if let Some(last) = points.last() {
            if (last.time_s - t).abs() <= 1e-9 {
                points.pop();
                history.pop();
            }
        }
        points.push(make_point(
            t,
            y[2],
            p.initial_y_m,
            y[3],
            y[0],
            y[1],
            0.0,
            0.0,
            a_deg * DEG,
            air.sound_speed_m_s,
        ));
        history.push(FliState {
            time_s: t,
            mass_kg: y[4] * m0,
            on_ground: ground,
            gear_down: gear,
            forces: f,
        });
        Ok(())
    };
    let source_row = |t: f64, y: &State| -> Result<SourceState, TrajectoryError> {
        let air = model.air(y[3])?;
        let (_, flap, power) = tables.controls.at(t);
        Ok(Rows::row(t, y[0], power, flap, model.gear_down(t), &air))
    };

    record(t1, &y, ground, &mut points, &mut history)?;
    rows.force(source_row(t1, &y)?, y[0]);

    let breaks = model.breakpoints();
    let mut i_break = 0usize;

    let mut t = t1;
    let mut k_out: u64 = 1;
    let out_time = |k: u64| t1 + k as f64 * p.dt_s;
    let mut h_step = p.max_step_s.min(p.dt_s);
    let control = StepControl {
        min_step_s: p.min_step_s,
        max_step_s: p.max_step_s,
        tolerance: p.tolerance,
    };
    let v_min = 1.0;
    let end: FliEnd;
    let mut iterations: u64 = 0;

    loop {
        iterations += 1;
        if iterations > 50_000_000 {
            return Err(TrajectoryError::Infeasible(format!(
                "FLI integration did not finish within 5e7 steps (t = {t:.3} s)"
            )));
        }
        if t >= p.final_time_s - 1e-9 {
            end = FliEnd::Time;
            break;
        }
        let gear = model.gear_down(t);
        let next_break = breaks.get(i_break).copied().unwrap_or(f64::INFINITY);
        let hlim = (out_time(k_out) - t)
            .min(p.final_time_s - t)
            .min(next_break - t)
            .max(1e-12);
        let h_try = h_step.min(hlim);
        let g_now = ground;
        let mut f = |tt: f64, s: &State| -> State {
            match model.eval(tt, s, g_now, gear) {
                Ok((_, r)) => r,
                Err(e) => {
                    set_err(e);
                    [0.0; 5]
                }
            }
        };
        let (st, next) = advance(&mut f, t, &y, h_try, h_step, control);
        rate_error.check()?;
        h_step = next;
        let mut h_used = st.h;
        let mut y1 = st.y;

        // Events: values going from < 0 to >= 0.
        // 0: V limit, 1: x limit, 2: h limit, 3: lift-off / touchdown, 4: ΔV.
        let v_row = rows.v_row;
        let events = |tt: f64, s: &State| limits.events(&model, tt, s, g_now, gear, v_row);
        let e0 = events(t, &y)?;
        let e1 = events(t + h_used, &y1)?;
        let crossed: Vec<usize> = (0..5).filter(|&i| e0[i] < 0.0 && e1[i] >= 0.0).collect();
        let mut fired: Vec<usize> = Vec::new();
        if !crossed.is_empty() {
            let mut best_h = h_used;
            let mut hits: Vec<(usize, f64)> = Vec::new();
            for &i in &crossed {
                let hi =
                    locate_event(
                        &mut f,
                        t,
                        &y,
                        h_used,
                        |tt, ym| Ok(events(tt, ym)?[i] >= 0.0),
                    )?;
                hits.push((i, hi));
                best_h = best_h.min(hi);
            }
            if best_h < h_used {
                h_used = best_h;
                y1 = rk4(&mut f, t, &y, h_used);
            }
            rate_error.check()?;
            let tol = 1e-12 * h_used.max(1e-9);
            fired = hits
                .iter()
                .filter(|(_, hh)| *hh <= best_h + tol)
                .map(|(i, _)| *i)
                .collect();
        }
        if y1.iter().any(|v| !v.is_finite()) {
            return Err(TrajectoryError::NonFinite(format!(
                "FLI state at t = {:.6} s",
                t + h_used
            )));
        }
        t += h_used;
        // land exactly on the output, control and final times
        for c in [out_time(k_out), next_break, p.final_time_s] {
            if c.is_finite() && (t - c).abs() <= 1e-9 * c.abs().max(1.0) {
                t = c;
            }
        }
        y = y1;
        if ground {
            y[0] = y[0].max(0.0);
            y[1] = 0.0;
        }

        if fired.contains(&3) {
            ground = model.contact_change(t, &mut y, ground, &mut lift_off)?;
        }
        if !ground && y[0] <= v_min {
            return Err(TrajectoryError::Infeasible(format!(
                "the controls cannot be flown: the speed falls to zero in the air at t = {t:.3} s \
                 (height {:.1} m, flight-path angle {:.2} deg)",
                y[3],
                y[1] / DEG
            )));
        }
        if y[4] <= 1e-3 * p.initial_mass_kg / m0 {
            return Err(TrajectoryError::Infeasible(format!(
                "the fuel flow has consumed the aircraft mass by t = {t:.3} s"
            )));
        }
        if !ground && y[3] < 0.0 {
            y[3] = 0.0;
        }

        // Source rows at breakpoints and ΔV.
        let mut at_break = false;
        while i_break < breaks.len() && (t - breaks[i_break]).abs() <= 1e-9 * t.abs().max(1.0) {
            i_break += 1;
            at_break = true;
        }
        if at_break || fired.contains(&4) {
            rows.force(source_row(t, &y)?, y[0]);
        }
        // Outputs.
        let at_output = (t - out_time(k_out)).abs() <= 1e-9 * t.abs().max(1.0);
        if at_output {
            record(t, &y, ground, &mut points, &mut history)?;
            let r = source_row(t, &y)?;
            if rows.ambient_changed(&r) {
                rows.force(r, y[0]);
            }
            k_out += 1;
        }
        // Final limits.
        if let Some(&i) = fired.iter().find(|&&i| i < 3) {
            end = match i {
                0 => FliEnd::Speed,
                1 => FliEnd::Distance,
                _ => FliEnd::Altitude,
            };
            break;
        }
    }
    record(t, &y, ground, &mut points, &mut history)?;
    rows.force(source_row(t, &y)?, y[0]);
    let path = Trajectory {
        points,
        source: rows.rows,
    };
    check_path_finite(&path)?;
    Ok(FliResult {
        path,
        history,
        lift_off_time_s: lift_off,
        end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::UniformAmbient;

    /// The rates integrated equal the manual's dimensionless eqs (11)–(17)
    /// scaled back with eqs (18)–(22), at a fixed atmosphere.
    #[test]
    fn rates_match_dimensionless_equations() {
        let aero = FliAeroTable::new(
            vec![0.0, 10.0],
            vec![0.0],
            vec![0.0, 1.0],
            vec![0.3, 0.2, 1.3, 1.1],
            vec![0.03, 0.025, 0.09, 0.08],
        )
        .unwrap();
        let engine = FliEngineTable::new(
            vec![0.0, 100.0],
            vec![0.0, 1.0],
            vec![0.5, 0.4, 1.5, 1.2],
            vec![0.001, 0.001, 0.004, 0.003],
            vec![0.3, 0.2, 1.0, 0.8],
        )
        .unwrap();
        let tables = FliTables {
            aero,
            gear_drag: Some(GearDragTable(Table1::constant(0.02).unwrap())),
            engine,
            controls: FliControls::constant(5.0, 0.0, 80.0).unwrap(),
        };
        let p = FliInputs {
            n_engines: 2,
            engine_inclination_deg: 3.0,
            initial_mass_kg: 9000.0,
            ..Default::default()
        };
        let amb = UniformAmbient::sea_level(1.0);
        let model = Model {
            p: &p,
            tab: &tables,
            amb: &amb,
            eps: 3.0 * DEG,
        };
        let (rho, c) = (1.225, 340.294);
        let (aw, ae, m0) = (p.wing_area_m2, p.engine_area_m2, p.reference_mass_kg);
        let y: State = [80.0, 0.1, 0.0, 7.0, 0.9];
        let (_, r) = model.eval(0.0, &y, false, true).unwrap();
        // dimensionless
        let mach = y[0] / c;
        let ms = y[4];
        let w0 = m0 * G_R / (rho * c * c * aw); // eq (18)
        let (ma, mf, te) = tables.engine.eval(80.0, mach);
        let me = ma + mf; // eq (15)
        let (cl, cd0) = tables.aero.coefficients(5.0, 0.0, 7.0 / 20.0);
        let cd = cd0 + 0.02;
        let ae_ = (5.0f64 + 3.0) * DEG;
        let n = 2.0;
        let dth_dts = (n * me * ae / aw * te * ae_.sin() - ms * w0 * y[1].cos()
            + 0.5 * mach * mach * cl)
            / (mach * ms); // eq (11)
        let dm_dts =
            (n * me * ae / aw * te * ae_.cos() - 0.5 * mach * mach * cd - ms * w0 * y[1].sin())
                / ms; // eq (12)
        let dmass_dts = -n * ae / aw * mf; // eq (14)
        let dx_dts = mach * y[1].cos(); // eq (16)
        let dz_dts = -mach * y[1].sin(); // eq (17)
        let tscale = rho * c * aw / m0; // eq (19): dt*/dt
        let xscale = rho * aw / m0; // eq (20)
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        assert!(close(r[1], dth_dts * tscale));
        assert!(close(r[0], dm_dts * c * tscale));
        assert!(close(r[4], dmass_dts * tscale));
        assert!(close(r[2] * xscale, dx_dts * tscale));
        assert!(close(-r[3] * xscale, dz_dts * tscale)); // eq (21): z* ∝ h_0 − h
    }
}
