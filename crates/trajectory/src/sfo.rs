//! Steady Flyover (SFO) Module — manual section 2.6.
//!
//! Kinematic flight path: constant velocity or uniform acceleration along a
//! rectilinear segment, no aircraft or engine performance data. A path of
//! several segments is built by flying them in order, the final conditions of
//! one segment being the initial conditions of the next (the APPEND flag):
//! [`fly_segments`] does that for a slice of segments; [`fly_segment`] flies
//! one segment (APPEND = FALSE) and returns its final conditions ([`SfoState`])
//! so a caller can continue, joining paths with [`crate::Trajectory::append`].
//!
//! # Equations
//!
//! * Eqs (7)–(10): d = √(Δx² + Δy² + Δz²).
//! * Eq (6): a = (V_f² − V_i²) / (2d).
//! * Eq (11): t = 2d/(V_i + V_f); for the hover case V_i = V_f = 0,
//!   t = t_f − t_i and the aircraft must not move (d = 0).
//! * Eq (12): ψ_w = atan2(Δy, Δx) (quadrant-correct form of tan⁻¹(Δy/Δx)).
//! * Eqs (13)/(14) (ZOPT): see *Reconstructions* below.
//! * Eqs (1)–(3), (5): positions and speed along the segment. Because the
//!   recursion of eqs (1)–(3) with eq (5) is exact for uniform acceleration,
//!   it is evaluated in closed form, s(τ) = V_i τ + ½ a τ², V(τ) = V_i + a τ,
//!   at τ = kΔt; this avoids round-off accumulation over many steps.
//! * Eqs (15)–(17): θ_b = θ_w + α, ψ_b = ψ_w, φ_b = 0; wind angles relative
//!   to the body (0, −α, 0).
//! * Eqs (18)/(19): M = V / c(H), with H = z_ref + height above the runway
//!   (the [`crate::Ambient`] takes dimensional altitude, so the
//!   nondimensionalisation of eq (19) is not needed).
//!
//! # Reconstructions (damaged OCR)
//!
//! Eqs (13)–(17) are damaged in the OCR. They are reconstructed from the
//! kinematics of a straight segment and from the JTO relations (2.4 eqs
//! (1)–(6)) that the SFO figure 1 shows:
//!
//! * eq (13): θ_w = atan2(Δh, √(Δx² + Δy²)), Δh = h_f − h_i the change of
//!   height (positive climbing). The manual's tan⁻¹(Δz/Δx) is the same when
//!   Δy = 0; with lateral motion the horizontal distance is the correct
//!   denominator.
//! * eq (14) (ZOPT = 2): Δh = √(Δx² + Δy²) · tan θ_w.
//! * eq (15): θ_b = θ_w + α; eq (16): ψ_b = ψ_w; eq (17): θ_wb = −α.
//!
//! # Departures
//!
//! * The final partial time step is included: the Flight-Path Table has
//!   points at t_i + kΔt and always a last point exactly at the segment end
//!   t_i + t, so the actual final conditions equal the requested ones and
//!   segment joins are exact. (The manual stops at the integer part of eq (4)
//!   and reports the "actual" final conditions.)
//! * The step number J of the manual is kept in [`SfoState::step`] only for
//!   bookkeeping; it does not affect the path.
//! * The landing-gear reset time must lie inside the segment.
//!
//! # Inputs, units, valid ranges
//!
//! The manual gives no Table I for SFO; the ranges below are this crate's.
//! Heights are input positive up (height above the runway, as the manual
//! inputs z) and stored as z = −height in the output.

use crate::source::{Recorder, Sample};
use crate::{
    ambient_at, check_finite, check_nonneg, check_path_finite, check_pos, check_range, make_point,
    Ambient, SourceUpdate, Trajectory, TrajectoryError,
};

/// Flight conditions at the start (or end) of a segment — the manual's
/// Initial / Final Condition Parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SfoState {
    /// Time t, s (any finite value; default 0).
    pub time_s: f64,
    /// Speed V, m/s (≥ 0; default 0).
    pub speed_m_s: f64,
    /// Longitudinal position x, m (default 0).
    pub x_m: f64,
    /// Lateral position y, m (default 0).
    pub y_m: f64,
    /// Height above the runway, m (= −z; ≥ 0; default 0).
    pub altitude_m: f64,
    /// Landing-gear position L_Lg (true = down; default true).
    pub gear_down: bool,
    /// Step number J (bookkeeping; default 0).
    pub step: u64,
}

impl Default for SfoState {
    fn default() -> Self {
        SfoState {
            time_s: 0.0,
            speed_m_s: 0.0,
            x_m: 0.0,
            y_m: 0.0,
            altitude_m: 0.0,
            gear_down: true,
            step: 0,
        }
    }
}

impl SfoState {
    /// Check every field is finite and in range.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        check_finite("time_s", self.time_s)?;
        check_nonneg("speed_m_s", self.speed_m_s)?;
        check_finite("x_m", self.x_m)?;
        check_finite("y_m", self.y_m)?;
        check_nonneg("altitude_m", self.altitude_m)
    }
}

/// Final height option ZOPT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SfoFinalAltitude {
    /// ZOPT = 1: final height above the runway z_f, m (≥ 0).
    Altitude {
        /// Height above the runway, m.
        altitude_m: f64,
    },
    /// ZOPT = 2: climb angle θ_w, deg (−89 … 89; positive climbing); the
    /// final height follows from eq (14).
    ClimbAngle {
        /// Climb angle, deg.
        climb_angle_deg: f64,
    },
}

/// Landing-gear reset: the gear moves to `gear_down` at `time_s` after the
/// start of the segment (the manual's t_Lg with the new L_Lg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearReset {
    /// Reset time t_Lg measured from the start of the segment, s (0 … segment
    /// duration).
    pub time_s: f64,
    /// New gear position (true = down).
    pub gear_down: bool,
}

/// One SFO flight-path segment (one execution of the module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SfoSegment {
    /// Final speed V_f, m/s (≥ 0).
    pub final_speed_m_s: f64,
    /// Final longitudinal position x_f, m.
    pub final_x_m: f64,
    /// Final lateral position y_f, m.
    pub final_y_m: f64,
    /// Final height (ZOPT = 1) or climb angle (ZOPT = 2).
    pub final_altitude: SfoFinalAltitude,
    /// Final time t_f, s: used only in the hover case V_i = V_f = 0 (eq (11)),
    /// where it must exceed the initial time. Ignored otherwise.
    pub final_time_s: f64,
    /// Engine power setting Π (percent maximum thrust; any finite value).
    pub power_setting: f64,
    /// Flap setting δ_f, deg (−90 … 90).
    pub flap_deg: f64,
    /// Angle of attack α, deg (−90 … 90).
    pub alpha_deg: f64,
    /// Initial gear position L_Lg,i for this segment; `None` continues the
    /// position at the end of the previous segment.
    pub gear_down_initial: Option<bool>,
    /// Optional gear reset (t_Lg and new position).
    pub gear_reset: Option<GearReset>,
    /// Source Variables Table update criteria (ΔM default 0.05).
    pub source_update: SourceUpdate,
}

impl Default for SfoSegment {
    fn default() -> Self {
        SfoSegment {
            final_speed_m_s: 0.0,
            final_x_m: 0.0,
            final_y_m: 0.0,
            final_altitude: SfoFinalAltitude::Altitude { altitude_m: 0.0 },
            final_time_s: 0.0,
            power_setting: 100.0,
            flap_deg: 0.0,
            alpha_deg: 0.0,
            gear_down_initial: None,
            gear_reset: None,
            source_update: SourceUpdate::default(),
        }
    }
}

impl SfoSegment {
    /// Check every field is finite and in range.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        check_nonneg("final_speed_m_s", self.final_speed_m_s)?;
        check_finite("final_x_m", self.final_x_m)?;
        check_finite("final_y_m", self.final_y_m)?;
        check_finite("final_time_s", self.final_time_s)?;
        match self.final_altitude {
            SfoFinalAltitude::Altitude { altitude_m } => {
                check_nonneg("final_altitude.altitude_m", altitude_m)?
            }
            SfoFinalAltitude::ClimbAngle { climb_angle_deg } => check_range(
                "final_altitude.climb_angle_deg",
                climb_angle_deg,
                -89.0,
                89.0,
            )?,
        }
        check_finite("power_setting", self.power_setting)?;
        check_range("flap_deg", self.flap_deg, -90.0, 90.0)?;
        check_range("alpha_deg", self.alpha_deg, -90.0, 90.0)?;
        if let Some(g) = self.gear_reset {
            check_nonneg("gear_reset.time_s", g.time_s)?;
        }
        self.source_update.validate()
    }
}

/// Module-level SFO parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SfoOptions {
    /// Time step increment Δt, s (> 0; default 0.5).
    pub dt_s: f64,
    /// Altitude of the runway above the reference level of the atmosphere
    /// z_ref, m (default 0).
    pub runway_altitude_m: f64,
}

impl Default for SfoOptions {
    fn default() -> Self {
        SfoOptions {
            dt_s: 0.5,
            runway_altitude_m: 0.0,
        }
    }
}

impl SfoOptions {
    /// Check the options.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        check_pos("dt_s", self.dt_s)?;
        check_finite("runway_altitude_m", self.runway_altitude_m)
    }
}

/// Fly one segment from `initial` (APPEND = FALSE). Returns the segment's
/// Flight-Path and Source Variables tables and the final conditions, which
/// are the initial conditions of a following segment.
pub fn fly_segment(
    initial: &SfoState,
    segment: &SfoSegment,
    ambient: &dyn Ambient,
    options: &SfoOptions,
) -> Result<(Trajectory, SfoState), TrajectoryError> {
    initial.validate()?;
    segment.validate()?;
    options.validate()?;

    let vi = initial.speed_m_s;
    let vf = segment.final_speed_m_s;
    let dx = segment.final_x_m - initial.x_m; // eq (8)
    let dy = segment.final_y_m - initial.y_m; // eq (9)
    let horiz = dx.hypot(dy);
    let hf = match segment.final_altitude {
        SfoFinalAltitude::Altitude { altitude_m } => altitude_m,
        SfoFinalAltitude::ClimbAngle { climb_angle_deg } => {
            // eq (14), reconstructed
            let h = initial.altitude_m + horiz * climb_angle_deg.to_radians().tan();
            if h < 0.0 {
                return Err(TrajectoryError::invalid(
                    "final_altitude.climb_angle_deg",
                    format!(
                        "descent at {climb_angle_deg} deg over {horiz} m goes below the runway (final height {h} m)"
                    ),
                ));
            }
            h
        }
    };
    let dh = hf - initial.altitude_m; // −Δz, eq (10)
    let d = (dx * dx + dy * dy + dh * dh).sqrt(); // eq (7)

    // Unit direction (cos θ cos ψ, cos θ sin ψ, sin θ) in (x, y, height).
    let (psi_w, theta_w) = if d > 0.0 {
        (dy.atan2(dx), dh.atan2(horiz)) // eqs (12), (13)
    } else {
        (0.0, 0.0)
    };

    // Segment time, eq (11), and acceleration, eq (6).
    let hover = vi == 0.0 && vf == 0.0;
    let (duration, accel) = if hover {
        if d > 0.0 {
            return Err(TrajectoryError::invalid(
                "final_speed_m_s",
                format!(
                    "initial and final speeds are zero (hover) but the segment moves the aircraft by {d} m"
                ),
            ));
        }
        let t = segment.final_time_s - initial.time_s;
        if t <= 0.0 {
            return Err(TrajectoryError::invalid(
                "final_time_s",
                format!(
                    "hover segment needs a final time after the initial time {} s, got {} s",
                    initial.time_s, segment.final_time_s
                ),
            ));
        }
        (t, 0.0)
    } else {
        if d == 0.0 {
            return Err(TrajectoryError::invalid(
                "final_x_m",
                "segment has zero length but non-zero speed; use V_i = V_f = 0 for hover",
            ));
        }
        (2.0 * d / (vi + vf), (vf * vf - vi * vi) / (2.0 * d))
    };

    let gear0 = segment.gear_down_initial.unwrap_or(initial.gear_down);
    if let Some(g) = segment.gear_reset {
        if g.time_s > duration * (1.0 + 1e-12) {
            return Err(TrajectoryError::invalid(
                "gear_reset.time_s",
                format!(
                    "reset time {} s is after the end of the segment ({} s long)",
                    g.time_s, duration
                ),
            ));
        }
    }
    let gear_at = |tau: f64| match segment.gear_reset {
        Some(g) if tau >= g.time_s => g.gear_down,
        _ => gear0,
    };

    let (ux, uy, uh) = (
        theta_w.cos() * psi_w.cos(),
        theta_w.cos() * psi_w.sin(),
        theta_w.sin(),
    );
    let alpha = segment.alpha_deg.to_radians();
    let dt = options.dt_s;

    // Sample times τ: kΔt, plus the exact end.
    let n_full = (duration / dt + 1e-9).floor();
    if !(n_full <= anopp_core::limits::MAX_ROWS as f64) {
        return Err(TrajectoryError::invalid(
            "dt_s",
            format!(
                "segment of {duration} s needs more than {} steps of {dt} s (anopp_core::limits)",
                anopp_core::limits::MAX_ROWS
            ),
        ));
    }
    let n_full = n_full as u64;
    let mut taus: Vec<f64> = (0..=n_full).map(|k| k as f64 * dt).collect();
    let tail = duration - n_full as f64 * dt;
    if tail > 1e-9 * duration.max(1.0) {
        taus.push(duration);
    } else if let Some(last) = taus.last_mut() {
        *last = duration;
    }

    let state_at = |tau: f64| -> (f64, f64, f64, f64) {
        // (x, y, h, V)
        if tau >= duration {
            return (segment.final_x_m, segment.final_y_m, hf, vf);
        }
        let s = vi * tau + 0.5 * accel * tau * tau; // eqs (1)-(3), (5)
        let v = (vi + accel * tau).max(0.0);
        (
            initial.x_m + s * ux,
            initial.y_m + s * uy,
            initial.altitude_m + s * uh,
            v,
        )
    };

    let zref = options.runway_altitude_m;
    let mut points = Vec::with_capacity(taus.len());
    let mut rec = Recorder::new(segment.source_update);
    let sample = |tau: f64, h: f64, v: f64| -> Result<Sample, TrajectoryError> {
        Ok(Sample {
            time_s: initial.time_s + tau,
            speed_m_s: v,
            power: segment.power_setting,
            flap_deg: segment.flap_deg,
            gear_down: gear_at(tau),
            amb: ambient_at(ambient, zref + h)?,
        })
    };

    let gear_tau = segment.gear_reset.map(|g| g.time_s);
    let mut gear_done = gear_tau.is_none();
    for (k, &tau) in taus.iter().enumerate() {
        // Gear reset row at its exact time (before the point that follows it).
        if !gear_done {
            if let Some(tg) = gear_tau {
                if tg <= tau {
                    let (_, _, h, v) = state_at(tg);
                    rec.force(sample(tg, h, v)?);
                    gear_done = true;
                }
            }
        }
        let (x, y, h, v) = state_at(tau);
        let s = sample(tau, h, v)?;
        if k == 0 {
            rec.force(s);
        } else {
            rec.offer(s);
        }
        points.push(make_point(
            initial.time_s + tau,
            x,
            y,
            h,
            v,
            theta_w,
            psi_w,
            0.0,
            alpha,
            s.amb.sound_speed_m_s,
        ));
    }
    let path = Trajectory {
        points,
        source: rec.finish(),
    };
    check_path_finite(&path)?;
    let final_state = SfoState {
        time_s: initial.time_s + duration,
        speed_m_s: vf,
        x_m: segment.final_x_m,
        y_m: segment.final_y_m,
        altitude_m: hf,
        gear_down: gear_at(duration),
        step: initial.step + (taus.len() as u64 - 1),
    };
    Ok((path, final_state))
}

/// Fly `segments` in order from `initial` (APPEND = TRUE for every segment
/// after the first): the final conditions of each segment are the initial
/// conditions of the next, and the tables are concatenated with the join
/// stored once.
pub fn fly_segments(
    initial: &SfoState,
    segments: &[SfoSegment],
    ambient: &dyn Ambient,
    options: &SfoOptions,
) -> Result<Trajectory, TrajectoryError> {
    if segments.is_empty() {
        return Err(TrajectoryError::invalid(
            "segments",
            "at least one segment is needed",
        ));
    }
    let mut state = *initial;
    let mut path = Trajectory::default();
    for seg in segments {
        let (p, s) = fly_segment(&state, seg, ambient, options)?;
        path.append(p)?;
        state = s;
    }
    Ok(path)
}
