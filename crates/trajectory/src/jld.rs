//! Jet Landing (JLD) Module — manual section 2.5.
//!
//! Multi-segment approach at constant speed and flight-path angle per
//! segment, touchdown and ground rollout with optional thrust reversing.
//!
//! # Equations
//!
//! * Eqs (8)/(9): the origin of x is the runway threshold (end of runway
//!   crossed at height z_H); the start of the approach is
//!   x_i = Σ (z_n − z_(n+1)) / tan θ_w,n with z_(N+1) = z_H (θ_w,n < 0, so
//!   x_i < 0).
//! * Eqs (12)/(13): α solves C_L(α, δ_f) = W cos θ_w / (½ρV²A_w) (smallest
//!   root in the table's α range; an error names the C_L,max available when
//!   the approach speed is too low).
//! * Eq (14): total thrust T = W[cos θ_w + (L/D) sin θ_w] /
//!   [(L/D) cos(α+ε) + sin(α+ε)], with D including the gear drag C_D,Lg(C_L)
//!   when the gear is down (eq (5)); the power setting reported is the inverse
//!   of the engine table for T/N_eng at the flight Mach number. α, T and Π are
//!   re-evaluated at every output time for the local density and sound speed.
//! * Eqs (15)/(16): positions advance at constant V along θ_w (evaluated in
//!   closed form at each output time).
//! * The last segment continues below z_H at the same angle and speed to
//!   touchdown at height 0, x_td = z_H / tan|θ_w,N| (the manual's figure 2;
//!   no flare is modelled).
//! * Eqs (17)/(18): after touchdown, θ_w = 0 and
//!   dV/dt = [−τF_g − D + T cos(α+ε)]/m with F_g = W − L − T sin(α+ε)
//!   (eq (3), ≥ 0) and the ground angle of attack α_g. The manual's explicit
//!   Euler step is replaced by fourth-order Runge-Kutta with 20 substeps per
//!   output Δt (a consistent, more accurate integration of the same
//!   equation). The rollout ends when V falls to V_f (located by bisection).
//! * Thrust reversing: T = N_eng·T_e(Π_RV, M) for Π_RV ≥ 0 and
//!   −N_eng·T_e(|Π_RV|, M) for Π_RV < 0 (the manual's negative Π_RV means
//!   reverse thrust at power |Π_RV|).
//! * Eqs (19)/(20): θ_b = α + θ_w, θ_wb = −α, ψ_b = φ_b = 0.
//!
//! # Configuration (choices where the manual is silent)
//!
//! Above z_Lg the aircraft flies with the approach flap setting
//! (`approach_flap_deg`, an addition of this crate, default 0) and gear up;
//! at and below z_Lg with the landing flap setting δ_f and gear down. The
//! speed changes instantaneously at segment joins (the manual's segments have
//! constant speed). A source row is written at each segment start, at the
//! z_Lg crossing and at touchdown, and otherwise by the [`SourceUpdate`]
//! criteria (ΔM, ambient, and the power criterion `delta_power`, default
//! 1 % of the last row's power: the trimmed power follows the density
//! continuously, so without it every output time would be a row) at the
//! output times; Mach, power and ambient are sampled at the output times.
//!
//! The manual gives no Table I for JLD; defaults and ranges are this
//! crate's.

use crate::jto::JtoTables;
use crate::rk::{rk4, State};
use crate::source::{Recorder, Sample};
use crate::{
    ambient_at, check_declared, check_path_finite, make_point, Ambient, AmbientState, SourceUpdate,
    Trajectory, TrajectoryError, G_R,
};

use anopp_core::constants::DEG;

/// One row of the Landing Profile Table (outermost segment first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JldSegment {
    /// Height above the runway at the start of the segment z_n, m (> z_H,
    /// decreasing from segment to segment).
    pub start_altitude_m: f64,
    /// Flight-path angle θ_w,n, deg (negative down; −30 … −0.1).
    pub flight_path_angle_deg: f64,
    /// Approach speed V_n, m/s (> 0).
    pub speed_m_s: f64,
}

/// JLD input parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct JldInputs {
    /// Landing Profile Table (≥ 1 segment; the manual allows up to five,
    /// this crate any number).
    pub segments: Vec<JldSegment>,
    /// Threshold crossing height z_H, m (≥ 0, below the last segment start;
    /// default 15.24 = 50 ft).
    pub threshold_altitude_m: f64,
    /// Height for flap and gear extension z_Lg, m (≥ 0; default 300).
    pub gear_altitude_m: f64,
    /// Landing flap setting δ_f, deg (default 30).
    pub landing_flap_deg: f64,
    /// Flap setting above z_Lg, deg (default 0; not in the manual).
    pub approach_flap_deg: f64,
    /// Thrust-reverser power setting Π_RV (negative = reverse; default 0).
    pub reverse_power: f64,
    /// Final rollout speed V_f, m/s (≥ 0, below the touchdown speed; default
    /// 10).
    pub final_speed_m_s: f64,
    /// Angle of attack on the ground during rollout, deg (default 0).
    pub ground_alpha_deg: f64,
    /// Aircraft weight W, N (> 0; default 98066.5).
    pub weight_n: f64,
    /// Wing reference area A_w, m² (> 0; default 100).
    pub wing_area_m2: f64,
    /// Number of engines N_eng (1 … 16; default 1).
    pub n_engines: u32,
    /// Engine inclination angle ε, deg (−30 … 30; default 0).
    pub engine_inclination_deg: f64,
    /// Rolling friction coefficient τ (0 … 1; default 0.02; braking can be
    /// represented by a larger value).
    pub rolling_friction: f64,
    /// Time at the start of the approach, s (default 0).
    pub initial_time_s: f64,
    /// Output time increment Δt, s (> 0; default 0.5).
    pub dt_s: f64,
    /// Runway altitude above the reference level of the atmosphere, m
    /// (default 0).
    pub runway_altitude_m: f64,
    /// Source Variables Table criteria.
    pub source_update: SourceUpdate,
}

impl Default for JldInputs {
    fn default() -> Self {
        JldInputs {
            segments: vec![JldSegment {
                start_altitude_m: 600.0,
                flight_path_angle_deg: -3.0,
                speed_m_s: 70.0,
            }],
            threshold_altitude_m: 15.24,
            gear_altitude_m: 300.0,
            landing_flap_deg: 30.0,
            approach_flap_deg: 0.0,
            reverse_power: 0.0,
            final_speed_m_s: 10.0,
            ground_alpha_deg: 0.0,
            weight_n: 10000.0 * G_R,
            wing_area_m2: 100.0,
            n_engines: 1,
            engine_inclination_deg: 0.0,
            rolling_friction: 0.02,
            initial_time_s: 0.0,
            dt_s: 0.5,
            runway_altitude_m: 0.0,
            source_update: SourceUpdate::default(),
        }
    }
}

impl JldInputs {
    /// Check every parameter, each segment's values included, is finite
    /// and in its declared range (the deck declaration,
    /// [`crate::modules::jld`]), and the relations between them.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        if self.segments.is_empty() {
            return Err(TrajectoryError::invalid(
                "segments",
                "at least one segment is needed",
            ));
        }
        check_declared(crate::modules::jld::JLD_FIELDS, self)?;
        let mut prev = f64::INFINITY;
        for s in &self.segments {
            if s.start_altitude_m >= prev || s.start_altitude_m <= self.threshold_altitude_m {
                return Err(TrajectoryError::invalid(
                    "segments.start_altitude_m",
                    "segment start heights must decrease and stay above threshold_altitude_m",
                ));
            }
            prev = s.start_altitude_m;
        }
        let v_td = self.segments[self.segments.len() - 1].speed_m_s;
        if self.final_speed_m_s >= v_td {
            return Err(TrajectoryError::invalid(
                "final_speed_m_s",
                format!("must be below the touchdown speed {v_td} m/s"),
            ));
        }
        self.source_update.validate()
    }
}

/// Straight airborne piece.
struct Piece {
    t0: f64,
    t1: f64,
    x0: f64,
    h0: f64,
    v: f64,
    gamma: f64,
}

/// The approach's straight pieces from the Landing Profile Table, eqs
/// (8)/(9), with the touchdown time and x.
struct Approach {
    pieces: Vec<Piece>,
    t_td: f64,
    x_td: f64,
}

/// Fly the JLD approach and rollout.
pub fn jet_landing(
    inputs: &JldInputs,
    tables: &JtoTables,
    ambient: &dyn Ambient,
) -> Result<Trajectory, TrajectoryError> {
    inputs.validate()?;
    let geometry = approach_geometry(inputs);
    let mut rec = Recorder::new(inputs.source_update);
    let (mut points, k) = fly_approach(inputs, tables, ambient, &geometry, &mut rec)?;
    rollout(inputs, tables, ambient, &geometry, &mut rec, &mut points, k)?;
    let path = Trajectory {
        points,
        source: rec.finish(),
    };
    check_path_finite(&path)?;
    Ok(path)
}

/// Geometry of the approach segments, eqs (8)/(9).
fn approach_geometry(p: &JldInputs) -> Approach {
    let zh = p.threshold_altitude_m;
    let mut x = 0.0;
    let nseg = p.segments.len();
    for (i, s) in p.segments.iter().enumerate() {
        let z_next = if i + 1 < nseg {
            p.segments[i + 1].start_altitude_m
        } else {
            zh
        };
        x += (s.start_altitude_m - z_next) / (s.flight_path_angle_deg * DEG).tan();
    }
    let mut pieces = Vec::new();
    let mut t = p.initial_time_s;
    for (i, s) in p.segments.iter().enumerate() {
        let z_next = if i + 1 < nseg {
            p.segments[i + 1].start_altitude_m
        } else {
            0.0 // last segment continues through z_H to touchdown
        };
        let g = s.flight_path_angle_deg * DEG;
        let dur = (s.start_altitude_m - z_next) / (s.speed_m_s * (-g).sin());
        pieces.push(Piece {
            t0: t,
            t1: t + dur,
            x0: x,
            h0: s.start_altitude_m,
            v: s.speed_m_s,
            gamma: g,
        });
        x += (s.start_altitude_m - z_next) / (-g).tan();
        t += dur;
    }
    // Each piece moves +Δz/|tan θ| from x_i (< 0); the last one ends at
    // touchdown, x = z_H/|tan θ_N|.
    let t_td = t;
    let x_td = x;

    Approach { pieces, t_td, x_td }
}

/// Configuration at height h: landing flap and gear down at and below
/// `gear_altitude`, approach flap above.
fn config(p: &JldInputs, h: f64) -> (f64, bool) {
    if h <= p.gear_altitude_m {
        (p.landing_flap_deg, true)
    } else {
        (p.approach_flap_deg, false)
    }
}

/// Trim of eqs (13)/(14) → (α, power) on a piece of speed v and angle g at
/// height h.
fn trim(
    p: &JldInputs,
    tables: &JtoTables,
    v: f64,
    g: f64,
    h: f64,
    amb: &AmbientState,
) -> Result<(f64, f64), TrajectoryError> {
    let n = p.n_engines as f64;
    let w = p.weight_n;
    let eps = p.engine_inclination_deg * DEG;
    let (flap, gear) = config(p, h);
    let q = 0.5 * amb.density_kg_m3 * v * v * p.wing_area_m2;
    let cl = w * g.cos() / q; // eq (13)
    let a_deg = tables.aero.alpha_for_cl(flap, cl).ok_or_else(|| {
        TrajectoryError::Infeasible(format!(
            "approach at {v} m/s needs C_L = {cl:.4} at flap {flap} deg; the table's C_L,max is {:.4}",
            tables.aero.cl_max(flap)
        ))
    })?;
    let cd = tables.aero.cd(a_deg, flap) + if gear { tables.gear_drag.cd(cl) } else { 0.0 };
    if cd <= 0.0 {
        return Err(TrajectoryError::Infeasible(format!(
            "drag coefficient {cd} is not positive at alpha {a_deg} deg"
        )));
    }
    let r = cl / cd;
    let ae = a_deg * DEG + eps;
    let thrust = w * (g.cos() + r * g.sin()) / (r * ae.cos() + ae.sin()); // eq (14)
    let mach = v / amb.sound_speed_m_s;
    let power = tables
        .thrust
        .power_for_thrust(mach, thrust / n)
        .ok_or_else(|| {
            let (lo, hi) = tables.thrust.thrust_range(mach);
            TrajectoryError::Infeasible(format!(
                "approach at {v} m/s, {:.2} deg needs {:.1} N per engine; the engine table gives {lo:.1} … {hi:.1} N",
                g / DEG,
                thrust / n
            ))
        })?;
    Ok((a_deg * DEG, power))
}

/// The airborne approach sampled at the output steps (and, forced, at the
/// segment starts and the gear altitude) up to touchdown; the output-step
/// counter where it stops.
fn fly_approach(
    p: &JldInputs,
    tables: &JtoTables,
    ambient: &dyn Ambient,
    geometry: &Approach,
    rec: &mut Recorder,
) -> Result<(Vec<crate::FlightPoint>, u64), TrajectoryError> {
    let (pieces, t_td, x_td) = (&geometry.pieces, geometry.t_td, geometry.x_td);
    let air = |h: f64| ambient_at(ambient, p.runway_altitude_m + h);
    let mut points = Vec::new();
    let airborne_state = |tt: f64| -> (usize, f64, f64) {
        let i = pieces
            .iter()
            .position(|pc| tt < pc.t1)
            .unwrap_or(pieces.len() - 1);
        let pc = &pieces[i];
        let tau = (tt - pc.t0).clamp(0.0, pc.t1 - pc.t0);
        let s = pc.v * tau;
        let (xx, hh) = if tt >= pc.t1 && i + 1 == pieces.len() {
            (x_td, 0.0)
        } else {
            (pc.x0 + s * pc.gamma.cos(), pc.h0 + s * pc.gamma.sin())
        };
        (i, xx, hh.max(0.0))
    };
    let airborne_sample =
        |tt: f64, force: bool, rec: &mut Recorder| -> Result<crate::FlightPoint, TrajectoryError> {
            let (i, xx, hh) = airborne_state(tt);
            let pc = &pieces[i];
            let amb = air(hh)?;
            let (alpha, power) = trim(p, tables, pc.v, pc.gamma, hh, &amb)?;
            let (flap, gear) = config(p, hh);
            let s = Sample {
                time_s: tt,
                speed_m_s: pc.v,
                power,
                flap_deg: flap,
                gear_down: gear,
                amb,
            };
            if force {
                rec.force(s);
            } else {
                rec.offer(s);
            }
            Ok(make_point(
                tt,
                xx,
                0.0,
                hh,
                pc.v,
                pc.gamma,
                0.0,
                0.0,
                alpha,
                amb.sound_speed_m_s,
            ))
        };

    // Event times during the approach: segment starts and z_Lg crossing.
    let mut events: Vec<f64> = pieces.iter().map(|pc| pc.t0).collect();
    for pc in pieces {
        let h1 = pc.h0 + pc.v * (pc.t1 - pc.t0) * pc.gamma.sin();
        if pc.h0 > p.gear_altitude_m && h1 <= p.gear_altitude_m {
            events.push(pc.t0 + (pc.h0 - p.gear_altitude_m) / (pc.v * (-pc.gamma).sin()));
        }
    }
    events.sort_by(|a, b| a.total_cmp(b));
    let mut ev_i = 0;
    let mut k: u64 = 0;
    loop {
        let tt = p.initial_time_s + k as f64 * p.dt_s;
        if tt >= t_td - 1e-9 {
            break;
        }
        while ev_i < events.len() && events[ev_i] <= tt + 1e-9 {
            if (events[ev_i] - tt).abs() > 1e-9 {
                airborne_sample(events[ev_i], true, rec)?;
            }
            ev_i += 1;
        }
        let forced = events.iter().any(|e| (e - tt).abs() <= 1e-9);
        points.push(airborne_sample(tt, forced, rec)?);
        k += 1;
        if k > 10_000_000 {
            return Err(TrajectoryError::invalid(
                "dt_s",
                "more than 1e7 output steps",
            ));
        }
    }
    while ev_i < events.len() {
        if events[ev_i] < t_td - 1e-9 {
            airborne_sample(events[ev_i], true, rec)?;
        }
        ev_i += 1;
    }

    Ok((points, k))
}

/// Rollout from touchdown (eqs 17/18) with rolling friction and thrust at
/// `reverse_power`, to `final_speed`; output steps continue from `k`.
fn rollout(
    p: &JldInputs,
    tables: &JtoTables,
    ambient: &dyn Ambient,
    geometry: &Approach,
    rec: &mut Recorder,
    points: &mut Vec<crate::FlightPoint>,
    mut k: u64,
) -> Result<(), TrajectoryError> {
    let (pieces, t_td, x_td) = (&geometry.pieces, geometry.t_td, geometry.x_td);
    let n = p.n_engines as f64;
    let w = p.weight_n;
    let m = w / G_R;
    let eps = p.engine_inclination_deg * DEG;
    let air = |h: f64| ambient_at(ambient, p.runway_altitude_m + h);
    let alpha_g = p.ground_alpha_deg * DEG;
    let flap_g = p.landing_flap_deg;
    let amb0 = air(0.0)?;
    let thrust_of = |v: f64| -> f64 {
        let mach = v.max(0.0) / amb0.sound_speed_m_s;
        if p.reverse_power < 0.0 {
            -n * tables.thrust.thrust(-p.reverse_power, mach)
        } else {
            n * tables.thrust.thrust(p.reverse_power, mach)
        }
    };
    let decel = |v: f64| -> f64 {
        let q = 0.5 * amb0.density_kg_m3 * v * v * p.wing_area_m2;
        let cl = tables.aero.cl(p.ground_alpha_deg, flap_g);
        let cd = tables.aero.cd(p.ground_alpha_deg, flap_g) + tables.gear_drag.cd(cl);
        let th = thrust_of(v);
        let fg = (w - q * cl - th * (alpha_g + eps).sin()).max(0.0); // eq (3)
        (-p.rolling_friction * fg - q * cd + th * (alpha_g + eps).cos()) / m // eq (18)
    };
    let mut rhs = |_t: f64, s: &State| -> State { [decel(s[0]), 0.0, s[0], 0.0, 0.0] };
    let v_td = pieces[pieces.len() - 1].v;
    if decel(v_td) >= 0.0 {
        return Err(TrajectoryError::Infeasible(format!(
            "the aircraft does not decelerate after touchdown at {v_td} m/s (reverse power {})",
            p.reverse_power
        )));
    }
    let ground_sample = |tt: f64, s: &State, force: bool, rec: &mut Recorder| {
        let smp = Sample {
            time_s: tt,
            speed_m_s: s[0],
            power: p.reverse_power,
            flap_deg: flap_g,
            gear_down: true,
            amb: amb0,
        };
        if force {
            rec.force(smp);
        } else {
            rec.offer(smp);
        }
        make_point(
            tt,
            s[2],
            0.0,
            0.0,
            s[0],
            0.0,
            0.0,
            0.0,
            alpha_g,
            amb0.sound_speed_m_s,
        )
    };
    let mut y: State = [v_td, 0.0, x_td, 0.0, 0.0];
    let mut tt = t_td;
    let td_point = ground_sample(tt, &y, true, rec);
    if points
        .last()
        .map(|q: &crate::FlightPoint| (q.time_s - tt).abs() > 1e-9)
        .unwrap_or(true)
    {
        points.push(td_point);
    }
    let vf = p.final_speed_m_s;
    let mut guard = 0u64;
    loop {
        guard += 1;
        if guard > 10_000_000 {
            return Err(TrajectoryError::Infeasible("rollout does not end".into()));
        }
        let t_next = p.initial_time_s + k as f64 * p.dt_s;
        let h = t_next - tt;
        if h <= 1e-9 {
            k += 1;
            continue;
        }
        let sub = 20;
        let mut y1 = y;
        let mut ended = false;
        let mut t_end = t_next;
        for j in 0..sub {
            let hs = h / sub as f64;
            let t0 = tt + j as f64 * hs;
            let y_try = rk4(&mut rhs, t0, &y1, hs);
            if y_try[0] <= vf {
                // bisection for V = V_f
                let (mut lo, mut hi) = (0.0, hs);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if rk4(&mut rhs, t0, &y1, mid)[0] <= vf {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                y1 = rk4(&mut rhs, t0, &y1, hi);
                y1[0] = vf;
                t_end = t0 + hi;
                ended = true;
                break;
            }
            y1 = y_try;
        }
        if y1.iter().any(|v| !v.is_finite()) {
            return Err(TrajectoryError::NonFinite("JLD rollout".into()));
        }
        y = y1;
        tt = t_end;
        if ended {
            if (tt - points.last().map(|q| q.time_s).unwrap_or(f64::NEG_INFINITY)).abs() > 1e-9 {
                points.push(ground_sample(tt, &y, false, rec));
            }
            break;
        }
        points.push(ground_sample(tt, &y, false, rec));
        k += 1;
    }

    Ok(())
}
