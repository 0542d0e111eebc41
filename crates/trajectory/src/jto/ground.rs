//! JTO from brake release to steady climb: the checks before brake
//! release, the ground roll, rotation (eq 30), lift-off (eq 24) and climb
//! conditions 1–3 (eqs 31/32), integrated by eqs (17)–(20) with step
//! control; stage changes located by bisection of the step.

use anopp_core::constants::DEG;

use super::model::{Model, Phase};
use crate::rk::{advance, locate_event, rk4, RateError, State, StepControl};
use crate::source::{Recorder, Sample};
use crate::{make_point, AmbientState, FlightPoint, TrajectoryError};

impl Model<'_> {
    /// α_i and α_max inside the lift_drag table's α range.
    pub(super) fn check_alpha_in_table(&self) -> Result<(), TrajectoryError> {
        let p = self.p;
        let (a_lo, a_hi) = self.alpha_bounds();
        for (name, a) in [
            ("initial_alpha_deg", p.initial_alpha_deg),
            ("max_alpha_deg", p.max_alpha_deg),
        ] {
            if a * DEG < a_lo - 1e-12 || a * DEG > a_hi + 1e-12 {
                return Err(TrajectoryError::invalid(
                    name,
                    format!(
                        "{a} deg is outside the aero table's alpha range [{}, {}] deg",
                        a_lo / DEG,
                        a_hi / DEG
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Rotation above the stall speed at brake-release conditions.
    pub(super) fn check_above_stall(&self, air0: &AmbientState) -> Result<(), TrajectoryError> {
        let p = self.p;
        let cl_max = self.tab.aero.cl_max(p.flap_deg);
        if cl_max <= 0.0 {
            return Err(TrajectoryError::Infeasible(format!(
                "the lift table has no positive C_L at flap {} deg; the aircraft cannot lift off",
                p.flap_deg
            )));
        }
        let v_stall = (2.0 * p.weight_n / (air0.density_kg_m3 * p.wing_area_m2 * cl_max)).sqrt();
        if p.rotation_speed_m_s <= v_stall {
            return Err(TrajectoryError::RotationBelowStall {
                rotation_speed_m_s: p.rotation_speed_m_s,
                stall_speed_m_s: v_stall,
                cl_max,
            });
        }
        Ok(())
    }

    /// The climb angle attainable in steady flight at V_climb.
    pub(super) fn check_attainable(&self, air: &AmbientState) -> Result<(), TrajectoryError> {
        let (model, p) = (self, self.p);
        let gamma_c = p.climb_angle_deg * DEG;
        let vc = p.climb_speed_m_s;
        let t = model.total_thrust(p.power_setting, vc, air.sound_speed_m_s);
        match model.steady(vc, air, t, 0.0, p.initial_alpha_deg * DEG) {
            None => Err(TrajectoryError::Infeasible(format!(
                "no steady flight is possible at the climb speed {vc} m/s with power {} (thrust {t:.1} N)",
                p.power_setting
            ))),
            Some((_, g)) if g < gamma_c - 1e-9 => Err(TrajectoryError::ClimbNotAttainable {
                requested_deg: p.climb_angle_deg,
                climb_speed_m_s: vc,
                attainable_deg: g / DEG,
            }),
            Some(_) => Ok(()),
        }
    }

    /// The aircraft must accelerate from rest.
    pub(super) fn check_accelerates(&self, air0: &AmbientState) -> Result<(), TrajectoryError> {
        let (model, p) = (self, self.p);
        let t0 = model.total_thrust(p.power_setting, 0.0, air0.sound_speed_m_s);
        let f = model.forces(0.0, p.initial_alpha_deg * DEG, air0, t0, 1.0);
        let fg = model
            .ground_force_raw(&f, p.initial_alpha_deg * DEG)
            .max(0.0);
        if model.eq17(&f, p.initial_alpha_deg * DEG, 0.0, fg) <= 0.0 {
            return Err(TrajectoryError::Infeasible(
                "thrust does not overcome rolling friction at brake release".into(),
            ));
        }
        Ok(())
    }
}

/// The takeoff as flown so far: the state y = [V, θ_w, x, h, α] at time
/// `t`, the recorded points and source rows.
pub(super) struct Flight<'a> {
    pub(super) model: &'a Model<'a>,
    pub(super) rec: Recorder,
    pub(super) points: Vec<FlightPoint>,
    pub(super) t: f64,
    pub(super) y: State,
    /// Lift-off time (start of climb).
    pub(super) t_climb: Option<f64>,
    pub(super) gear_up: bool,
    /// Index of the next output time t_i + kΔt.
    pub(super) k_out: u64,
}

impl<'a> Flight<'a> {
    /// At rest at brake release, the first point and source row recorded.
    pub(super) fn at_brake_release(model: &'a Model<'a>) -> Result<Self, TrajectoryError> {
        let p = model.p;
        let mut fl = Flight {
            model,
            rec: Recorder::new(p.source_update),
            points: Vec::new(),
            t: p.initial_time_s,
            y: [
                0.0,
                0.0,
                p.initial_x_m,
                p.initial_altitude_m,
                p.initial_alpha_deg * DEG,
            ],
            t_climb: None,
            gear_up: false,
            k_out: 1,
        };
        let (t, y) = (fl.t, fl.y);
        let (s, c) = fl.sample(t, &y, p.power_setting, true)?;
        fl.rec.force(s);
        fl.points.push(fl.point(t, &y, c, 0.0, 0.0, 0.0));
        Ok(fl)
    }

    pub(super) fn out_time(&self, k: u64) -> f64 {
        self.model.p.initial_time_s + k as f64 * self.model.p.dt_s
    }

    /// The source-variables sample at state `y` and the sound speed there.
    pub(super) fn sample(
        &self,
        t: f64,
        y: &State,
        power: f64,
        gear_down: bool,
    ) -> Result<(Sample, f64), TrajectoryError> {
        let air = self.model.air(y[3])?;
        Ok((
            Sample {
                time_s: t,
                speed_m_s: y[0],
                power,
                flap_deg: self.model.p.flap_deg,
                gear_down,
                amb: air,
            },
            air.sound_speed_m_s,
        ))
    }

    /// The flight-path point at state `y` (heading ψ, bank φ, lateral x_y).
    pub(super) fn point(
        &self,
        t: f64,
        y: &State,
        c: f64,
        psi: f64,
        phi: f64,
        x_y: f64,
    ) -> FlightPoint {
        make_point(t, y[2], x_y, y[3], y[0], y[1], psi, phi, y[4], c)
    }

    /// Ground roll, rotation and climb conditions 1–3, from brake release
    /// until V_climb and θ_climb are both reached (false) or a limit ends
    /// the procedure (true).
    pub(super) fn integrated_stages(&mut self) -> Result<bool, TrajectoryError> {
        let model = self.model;
        let p = model.p;
        let h0 = p.initial_altitude_m;
        let alpha_max = p.max_alpha_deg * DEG;
        let rate_error = RateError::default();
        let set_err = |e: TrajectoryError| rate_error.set(e);

        let (mut t, mut y) = (self.t, self.y);
        let mut phase = Phase::Ground;
        let mut t_climb: Option<f64> = None;
        let mut gear_up = false;
        let mut rotation_done = false;
        let mut k_out = self.k_out;
        let mut h_step = p.max_step_s.min(p.dt_s);
        let control = StepControl {
            min_step_s: p.min_step_s,
            max_step_s: p.max_step_s,
            tolerance: p.tolerance,
        };
        let mut iterations: u64 = 0;
        let mut finished = false;
        while !finished {
            iterations += 1;
            if iterations > 20_000_000 {
                return Err(TrajectoryError::Infeasible(
                    "integration did not finish within 2e7 steps".into(),
                ));
            }
            // α rate for this step (held over the step).
            let rate = match phase {
                Phase::Ground => 0.0,
                Phase::Rotation => rotation_alpha_rate(model, y[4]),
                Phase::Climb1 => {
                    let f = stage_rates(model, &set_err, phase, 0.0, y[4], t_climb);
                    let d = f(t, &y);
                    rate_error.check()?;
                    climb1_alpha_rate(model, d[0], y[4], &mut rotation_done)
                }
                _ => 0.0,
            };
            // progress checks for conditions 2 and 3
            if matches!(phase, Phase::Climb2 | Phase::Climb3) {
                let f = stage_rates(model, &set_err, phase, 0.0, y[4], t_climb);
                let d = f(t, &y);
                rate_error.check()?;
                let stuck = if phase == Phase::Climb2 {
                    d[1] <= 1e-7
                } else {
                    d[0] <= 1e-6
                };
                if stuck {
                    let air = model.air(y[3])?;
                    model.check_attainable(&air)?;
                    return Err(TrajectoryError::Infeasible(format!(
                        "climb condition {} makes no progress at t = {t:.3} s (V = {:.2} m/s, climb angle {:.3} deg)",
                        if phase == Phase::Climb2 { 2 } else { 3 },
                        y[0],
                        y[1] / DEG
                    )));
                }
            }

            let hlim = step_limit(model, t, self.out_time(k_out), t_climb, rate, y[4]);
            let h_try = h_step.min(hlim);
            let mut f = stage_rates(model, &set_err, phase, rate, y[4], t_climb);
            let (st, next) = advance(&mut f, t, &y, h_try, h_step, control);
            rate_error.check()?;
            h_step = next;
            let mut h_used = st.h;
            let mut y1 = st.y;

            let e0 = stage_events(model, phase, t_climb, t, &y)?;
            let e1 = stage_events(model, phase, t_climb, t + h_used, &y1)?;
            let mut fired: Option<usize> = None;
            let crossed: Vec<usize> = (0..e0.len())
                .filter(|&i| e0[i] < 0.0 && e1[i] >= 0.0)
                .collect();
            if !crossed.is_empty() {
                // earliest crossing by bisection of the step length
                let mut best_h = h_used;
                let mut best_i = crossed[0];
                for &i in &crossed {
                    let hi = locate_event(&mut f, t, &y, h_used, |tt, ym| {
                        Ok::<_, TrajectoryError>(
                            stage_events(model, phase, t_climb, tt, ym)?[i] >= 0.0,
                        )
                    })?;
                    if hi < best_h || (hi == best_h && i < best_i) {
                        best_h = hi;
                        best_i = i;
                    }
                }
                if best_h < h_used {
                    h_used = best_h;
                    y1 = rk4(&mut f, t, &y, h_used);
                }
                rate_error.check()?;
                fired = Some(best_i);
            }
            algebraic_alpha(model, &mut y1, t + h_used, phase, t_climb)?;
            if y1.iter().any(|v| !v.is_finite()) {
                return Err(TrajectoryError::NonFinite(format!("JTO state at t = {t}")));
            }
            t += h_used;
            y = y1;
            if matches!(phase, Phase::Ground | Phase::Rotation) && y[4] > alpha_max {
                y[4] = alpha_max;
            }

            // airborne sanity
            if t_climb.is_some() && y[3] < h0 - 1e-6 {
                return Err(TrajectoryError::Infeasible(format!(
                    "the aircraft sinks back to the runway at t = {t:.3} s"
                )));
            }
            if matches!(phase, Phase::Ground | Phase::Rotation) {
                let f = stage_rates(model, &set_err, phase, 0.0, y[4], t_climb);
                let d = f(t, &y);
                if d[0] <= 0.0 && fired.is_none() {
                    return Err(TrajectoryError::Infeasible(format!(
                        "the aircraft stops accelerating on the runway at t = {t:.3} s, V = {:.2} m/s, before lift-off",
                        y[0]
                    )));
                }
            }

            // gear retraction (3 s after lift-off)
            if let Some(tc) = t_climb {
                if !gear_up && t >= tc + 3.0 - 1e-9 {
                    gear_up = true;
                    let (s, _) = self.sample(t, &y, p.power_setting, false)?;
                    self.rec.force(s);
                }
            }

            // output
            let at_output = (t - self.out_time(k_out)).abs() <= 1e-9 * t.abs().max(1.0);
            if at_output {
                let (s, c) = self.sample(t, &y, p.power_setting, !gear_up)?;
                self.rec.offer(s);
                self.points.push(self.point(t, &y, c, 0.0, 0.0, 0.0));
                k_out += 1;
            }

            if let Some(i) = fired {
                match stage_change(model, phase, i, t, &mut y, &mut t_climb, &mut rotation_done)? {
                    After::Finished => finished = true,
                    After::Stage(next) => phase = next,
                    After::SteadyClimb => break,
                }
            }
            if t >= p.max_time_s - 1e-9 {
                finished = true;
            }
        }
        self.t = t;
        self.y = y;
        self.t_climb = t_climb;
        self.gear_up = gear_up;
        self.k_out = k_out;
        Ok(finished)
    }
}

/// α rate during rotation (eq 30): α̇ until α_max.
fn rotation_alpha_rate(model: &Model, alpha: f64) -> f64 {
    let p = model.p;
    if alpha < p.max_alpha_deg * DEG - 1e-12 {
        p.rotation_rate_deg_s * DEG
    } else {
        0.0
    }
}

/// α rate in climb condition 1 from dV/dt (`dv`): rotation continues to
/// α_max unless the aircraft decelerates ("overrotation"), when α falls at
/// 1 deg/s (not below the table); once stopped, rotation does not resume.
fn climb1_alpha_rate(model: &Model, dv: f64, alpha: f64, rotation_done: &mut bool) -> f64 {
    let p = model.p;
    let (a_lo, _) = model.alpha_bounds();
    if dv < 0.0 {
        *rotation_done = true;
        if alpha > a_lo + 1e-12 {
            -DEG
        } else {
            0.0
        }
    } else if !*rotation_done && alpha < p.max_alpha_deg * DEG - 1e-12 {
        p.rotation_rate_deg_s * DEG
    } else {
        *rotation_done = true;
        0.0
    }
}

/// The longest step from `t`: to the next output time `t_out`, t_max, the
/// gear-drag blend times (3 and 6 s after lift-off) and the α limit the
/// held rate reaches.
fn step_limit(
    model: &Model,
    t: f64,
    t_out: f64,
    t_climb: Option<f64>,
    rate: f64,
    alpha: f64,
) -> f64 {
    let p = model.p;
    let (a_lo, _) = model.alpha_bounds();
    let alpha_max = p.max_alpha_deg * DEG;
    let mut hlim = (t_out - t).min(p.max_time_s - t);
    if let Some(tc) = t_climb {
        for k in [3.0, 6.0] {
            if tc + k > t + 1e-9 {
                hlim = hlim.min(tc + k - t);
            }
        }
    }
    if rate > 0.0 {
        hlim = hlim.min((alpha_max - alpha) / rate);
    } else if rate < 0.0 {
        hlim = hlim.min((alpha - a_lo) / -rate);
    }
    hlim.max(1e-12)
}

/// What follows a stage change.
enum After {
    /// x_max or z_max: the procedure ends.
    Finished,
    Stage(Phase),
    /// V_climb and θ_climb are both reached.
    SteadyClimb,
}

/// The stage after event `i` of `phase` ([`stage_events`]) fired at `t`:
/// on the ground roll V_rot starts rotation and lift-off (eq 24) starts
/// climb condition 1; from it V_climb leads to condition 2 (eq 31) and
/// θ_climb to condition 3 (eq 32); the other of the two then ends the
/// climb conditions.
fn stage_change(
    model: &Model,
    phase: Phase,
    i: usize,
    t: f64,
    y: &mut State,
    t_climb: &mut Option<f64>,
    rotation_done: &mut bool,
) -> Result<After, TrajectoryError> {
    const N_LIMITS: usize = 2;
    let p = model.p;
    let (vc, gamma_c) = (p.climb_speed_m_s, p.climb_angle_deg * DEG);
    let alpha_max = p.max_alpha_deg * DEG;
    if i < N_LIMITS {
        return Ok(After::Finished);
    }
    let mut lift_off = |y: &State| {
        *t_climb = Some(t);
        *rotation_done = y[4] >= alpha_max - 1e-12;
        After::Stage(Phase::Climb1)
    };
    Ok(match phase {
        Phase::Ground if i == N_LIMITS => lift_off(y),
        Phase::Ground => {
            y[0] = y[0].max(p.rotation_speed_m_s);
            After::Stage(Phase::Rotation)
        }
        Phase::Rotation => lift_off(y),
        Phase::Climb1 => {
            let next = if i == N_LIMITS {
                y[0] = vc;
                Phase::Climb2
            } else {
                y[1] = gamma_c;
                Phase::Climb3
            };
            algebraic_alpha(model, y, t, next, *t_climb)?;
            After::Stage(next)
        }
        Phase::Climb2 => {
            y[1] = gamma_c;
            After::SteadyClimb
        }
        Phase::Climb3 => {
            y[0] = vc;
            After::SteadyClimb
        }
    })
}

/// Right-hand side of eqs (17)–(20) in `phase` with the α rate `rate` held
/// (conditions 2 and 3 solve α instead, from `alpha_guess`); an error is
/// left in `set_err` and zero rates returned.
fn stage_rates<'m>(
    model: &'m Model<'m>,
    set_err: &'m impl Fn(TrajectoryError),
    phase: Phase,
    rate: f64,
    alpha_guess: f64,
    t_climb: Option<f64>,
) -> impl Fn(f64, &State) -> State + 'm {
    move |tt: f64, s: &State| -> State {
        let (v, g, h, a) = (s[0], s[1], s[3], s[4]);
        let air = match model.air(h) {
            Ok(a) => a,
            Err(e) => {
                set_err(e);
                return [0.0; 5];
            }
        };
        let thrust = model.total_thrust(model.p.power_setting, v.max(0.0), air.sound_speed_m_s);
        let gf = Model::gear_factor(tt, t_climb);
        match phase {
            Phase::Ground | Phase::Rotation => {
                let f = model.forces(v, a, &air, thrust, gf);
                let fg = model.ground_force_raw(&f, a).max(0.0);
                [model.eq17(&f, a, 0.0, fg) / model.m, 0.0, v, 0.0, rate]
            }
            Phase::Climb1 => {
                let f = model.forces(v, a, &air, thrust, gf);
                [
                    model.eq17(&f, a, g, 0.0) / model.m,
                    model.eq18(&f, a, g, 0.0) / (model.m * v),
                    v * g.cos(),
                    v * g.sin(),
                    rate,
                ]
            }
            Phase::Climb2 | Phase::Climb3 => {
                let solved = model.solve_alpha(
                    |al| {
                        let f = model.forces(v, al, &air, thrust, gf);
                        Some(if phase == Phase::Climb2 {
                            model.eq17(&f, al, g, 0.0) // eq (31)
                        } else {
                            model.eq18(&f, al, g, 0.0) // eq (32)
                        })
                    },
                    alpha_guess,
                );
                let Some(al) = solved else {
                    set_err(model.climb_condition_error(phase == Phase::Climb2, tt, v, g, h, gf));
                    return [0.0; 5];
                };
                let f = model.forces(v, al, &air, thrust, gf);
                let (dv, dg) = if phase == Phase::Climb2 {
                    (0.0, model.eq18(&f, al, g, 0.0) / (model.m * v))
                } else {
                    (model.eq17(&f, al, g, 0.0) / model.m, 0.0)
                };
                [dv, dg, v * g.cos(), v * g.sin(), 0.0]
            }
        }
    }
}

/// α of climb conditions 2 and 3 (eqs 31/32) at `yy`, in place.
fn algebraic_alpha(
    model: &Model,
    yy: &mut State,
    tt: f64,
    phase: Phase,
    t_climb: Option<f64>,
) -> Result<(), TrajectoryError> {
    if matches!(phase, Phase::Climb2 | Phase::Climb3) {
        let air = model.air(yy[3])?;
        let thrust = model.total_thrust(model.p.power_setting, yy[0], air.sound_speed_m_s);
        let gf = Model::gear_factor(tt, t_climb);
        let (v, g) = (yy[0], yy[1]);
        let a = model
            .solve_alpha(
                |al| {
                    let f = model.forces(v, al, &air, thrust, gf);
                    Some(if phase == Phase::Climb2 {
                        model.eq17(&f, al, g, 0.0)
                    } else {
                        model.eq18(&f, al, g, 0.0)
                    })
                },
                yy[4],
            )
            .ok_or_else(|| {
                model.climb_condition_error(phase == Phase::Climb2, tt, v, g, yy[3], gf)
            })?;
        yy[4] = a;
    }
    Ok(())
}

/// The stage-change functions of `phase` (each goes from < 0 to ≥ 0 when
/// its event happens): x_max and z_max, then lift-off (eq 24) and V_rot on
/// the runway, V_climb and θ_climb in the climb conditions.
fn stage_events(
    model: &Model,
    phase: Phase,
    t_climb: Option<f64>,
    tt: f64,
    yy: &State,
) -> Result<Vec<f64>, TrajectoryError> {
    let mut ev = vec![yy[2] - model.p.max_x_m, yy[3] - model.p.max_altitude_m];
    match phase {
        Phase::Ground | Phase::Rotation => {
            let air = model.air(yy[3])?;
            let thrust = model.total_thrust(model.p.power_setting, yy[0], air.sound_speed_m_s);
            let f = model.forces(yy[0], yy[4], &air, thrust, Model::gear_factor(tt, t_climb));
            ev.push(-model.ground_force_raw(&f, yy[4]));
            if phase == Phase::Ground {
                ev.push(yy[0] - model.p.rotation_speed_m_s);
            }
        }
        Phase::Climb1 => {
            ev.push(yy[0] - model.p.climb_speed_m_s);
            ev.push(yy[1] - model.p.climb_angle_deg * DEG);
        }
        Phase::Climb2 => ev.push(yy[1] - model.p.climb_angle_deg * DEG),
        Phase::Climb3 => ev.push(yy[0] - model.p.climb_speed_m_s),
    }
    Ok(ev)
}
