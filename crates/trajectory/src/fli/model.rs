//! The FLI model: forces and rates of the equations of motion, the
//! controls check and the source-variables rows.

use super::tables::invalid_table;
use super::*;

pub(super) struct Model<'a> {
    pub(super) p: &'a FliInputs,
    pub(super) tab: &'a FliTables,
    pub(super) amb: &'a dyn Ambient,
    pub(super) eps: f64,
}

/// State y = [V, θ, x, h, m*].
impl Model<'_> {
    pub(super) fn air(&self, h: f64) -> Result<AmbientState, TrajectoryError> {
        ambient_at(self.amb, self.p.runway_altitude_m + h)
    }
    pub(super) fn gear_down(&self, t: f64) -> bool {
        match self.p.gear_retraction_time_s {
            None => true,
            Some(tg) => t < tg,
        }
    }
    /// Forces (eqs (3)–(7)) and rates (eqs (1), (2), (8)–(10)).
    pub(super) fn eval(
        &self,
        t: f64,
        y: &State,
        ground: bool,
        gear_down: bool,
    ) -> Result<(FliForces, State), TrajectoryError> {
        let p = self.p;
        let (v, th, h) = (y[0], y[1], y[3]);
        let m = y[4] * p.reference_mass_kg;
        let air = self.air(h)?;
        let (rho, c) = (air.density_kg_m3, air.sound_speed_m_s);
        let (a_deg, flap, power) = self.tab.controls.at(t);
        let alpha = a_deg * DEG;
        let mach = v.max(0.0) / c;
        let (ma, mf, te) = self.tab.engine.eval(power, mach);
        let n = p.n_engines as f64;
        let thrust = n * rho * c * c * p.engine_area_m2 * (ma + mf) * te; // eqs (4), (5)
        let fuel = n * rho * c * p.engine_area_m2 * mf; // eq (8)
        let hb = (h / p.span_m).max(0.0);
        let (cl, cd0) = self.tab.aero.coefficients(a_deg, flap, hb);
        let cd = cd0
            + match (&self.tab.gear_drag, gear_down) {
                (Some(g), true) => g.cd(cl),
                _ => 0.0,
            };
        let q = 0.5 * rho * v * v * p.wing_area_m2;
        let (lift, drag) = (q * cl, q * cd); // eqs (6), (7)
        let w = m * G_R;
        let ae = alpha + self.eps;
        let (ts, tc) = (thrust * ae.sin(), thrust * ae.cos());
        let dm = -fuel / p.reference_mass_kg;
        let (fg, rates) = if ground {
            let fg = (w - lift - ts).max(0.0); // eq (3)
            let mut dv = (tc - p.rolling_friction * fg - drag) / m; // eq (2), θ = 0
            if v <= 0.0 && dv < 0.0 {
                dv = 0.0;
            }
            (fg, [dv, 0.0, v, 0.0, dm])
        } else {
            let dv = (tc - w * th.sin() - drag) / m; // eq (2)
            let dth = (lift + ts - w * th.cos()) / (m * v); // eq (1)
            (0.0, [dv, dth, v * th.cos(), v * th.sin(), dm]) // eqs (9), (10)
        };
        Ok((
            FliForces {
                thrust_n: thrust,
                lift_n: lift,
                drag_n: drag,
                ground_force_n: fg,
                fuel_flow_kg_s: fuel,
                cl,
                cd,
            },
            rates,
        ))
    }
    /// F_g of eq (3) before clamping (positive: pressed onto the runway).
    pub(super) fn ground_force_raw(
        &self,
        t: f64,
        y: &State,
        gear_down: bool,
    ) -> Result<f64, TrajectoryError> {
        let (f, _) = self.eval(t, y, true, gear_down)?;
        let (a_deg, _, _) = self.tab.controls.at(t);
        let m = y[4] * self.p.reference_mass_kg;
        Ok(m * G_R - f.lift_n - f.thrust_n * (a_deg * DEG + self.eps).sin())
    }
}

pub(super) fn axis_range(axis: &[f64]) -> (f64, f64) {
    (axis[0], axis[axis.len() - 1])
}

/// Check that the control values lie within the table axes they index.
pub(super) fn check_controls(tab: &FliTables) -> Result<(), TrajectoryError> {
    let c = &tab.controls;
    let checks: [(&str, &[f64], &[f64], &str); 3] = [
        (
            "alpha_deg",
            &c.alpha_deg,
            tab.aero.alpha_axis_deg(),
            "aero α",
        ),
        (
            "flap_deg",
            &c.flap_deg,
            tab.aero.flap_axis_deg(),
            "aero δ_f",
        ),
        (
            "power_setting",
            &c.power_v,
            tab.engine.power_axis(),
            "engine power",
        ),
    ];
    for (col, vals, axis, what) in checks {
        if axis.len() < 2 {
            continue;
        }
        let (lo, hi) = axis_range(axis);
        let tol = 1e-9 * (hi - lo).abs().max(1.0);
        if let Some(i) = vals.iter().position(|v| *v < lo - tol || *v > hi + tol) {
            return Err(invalid_table(
                "controls",
                format!(
                    "{col} = {} at t = {} s is outside the {what} axis [{lo}, {hi}]",
                    vals[i], c.time_s[i]
                ),
            ));
        }
    }
    Ok(())
}

/// Own Source Variables recorder (ΔV criterion of 2.3).
pub(super) struct Rows {
    pub(super) rows: Vec<SourceState>,
    pub(super) v_row: f64,
    pub(super) relative: f64,
}

impl Rows {
    pub(super) fn row(
        t: f64,
        v: f64,
        power: f64,
        flap: f64,
        gear: bool,
        a: &AmbientState,
    ) -> SourceState {
        SourceState {
            time_s: t,
            mach: v / a.sound_speed_m_s,
            power_setting: power,
            flap_deg: flap,
            gear_down: if gear { 1.0 } else { 0.0 },
            density_kg_m3: a.density_kg_m3,
            sound_speed_m_s: a.sound_speed_m_s,
            viscosity_kg_m_s: a.viscosity_kg_m_s,
            humidity_pct_mole: a.humidity_pct_mole,
        }
    }
    pub(super) fn force(&mut self, r: SourceState, v: f64) {
        if let Some(l) = self.rows.last() {
            if (l.time_s - r.time_s).abs() <= 1e-9 {
                self.rows.pop();
            }
        }
        self.rows.push(r);
        self.v_row = v;
    }
    pub(super) fn ambient_changed(&self, r: &SourceState) -> bool {
        let Some(l) = self.rows.last() else {
            return true;
        };
        let rel = |a: f64, b: f64| (a - b).abs() > self.relative * b.abs();
        rel(r.density_kg_m3, l.density_kg_m3)
            || rel(r.sound_speed_m_s, l.sound_speed_m_s)
            || rel(r.viscosity_kg_m_s, l.viscosity_kg_m_s)
            || (r.humidity_pct_mole - l.humidity_pct_mole).abs()
                > (self.relative * l.humidity_pct_mole.abs()).max(1e-6)
    }
}

impl Model<'_> {
    /// The initial state and whether it is on the ground roll (on the
    /// runway, not climbing, with the ground carrying weight); in the air
    /// the speed must be positive.
    pub(super) fn initial_state(&self) -> Result<(State, bool), TrajectoryError> {
        let p = self.p;
        let t1 = p.initial_time_s;
        let mut y: State = [
            p.initial_speed_m_s,
            p.initial_flight_path_angle_deg * DEG,
            p.initial_x_m,
            p.initial_altitude_m,
            p.initial_mass_kg / p.reference_mass_kg,
        ];
        let mut ground = p.initial_altitude_m == 0.0 && y[1] <= 0.0;
        if ground {
            y[1] = 0.0;
            if self.ground_force_raw(t1, &y, self.gear_down(t1))? <= 0.0 {
                ground = false;
            }
        }
        if !ground && y[0] <= 0.0 {
            return Err(TrajectoryError::invalid(
                "initial_speed_m_s",
                "must be > 0 when the aircraft starts in the air",
            ));
        }
        Ok((y, ground))
    }

    /// Time breakpoints inside the flight, sorted: control times and the
    /// gear retraction.
    pub(super) fn breakpoints(&self) -> Vec<f64> {
        let p = self.p;
        let t1 = p.initial_time_s;
        let mut breaks: Vec<f64> = self
            .tab
            .controls
            .times()
            .iter()
            .copied()
            .filter(|&tc| tc > t1 + 1e-9 && tc < p.final_time_s - 1e-9)
            .collect();
        if let Some(tg) = p.gear_retraction_time_s {
            if tg > t1 + 1e-9 && tg < p.final_time_s - 1e-9 {
                breaks.push(tg);
            }
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
        breaks
    }

    /// Lift-off (the ground force vanishes) or touchdown (the height
    /// reaches the runway: vertical momentum absorbed by the gear, on the
    /// ground roll while the ground carries weight); whether on the ground.
    pub(super) fn contact_change(
        &self,
        t: f64,
        y: &mut State,
        ground: bool,
        lift_off: &mut Option<f64>,
    ) -> Result<bool, TrajectoryError> {
        if ground {
            lift_off.get_or_insert(t);
            Ok(false)
        } else {
            y[3] = 0.0;
            y[1] = 0.0;
            Ok(self.ground_force_raw(t, y, self.gear_down(t))? > 0.0)
        }
    }
}

/// The final limits V_n, x_n, h_n as events: sign s so that s·(q − q_n)
/// goes from < 0 to ≥ 0 when the limit is reached from the initial value
/// (0: the limit is the initial value and never ends the flight).
pub(super) struct FinalLimits {
    s_v: f64,
    s_x: f64,
    s_h: f64,
}

impl FinalLimits {
    pub(super) fn from(p: &FliInputs, y: &State) -> Self {
        let sgn = |q1: f64, qn: f64| -> f64 {
            if qn > q1 {
                1.0
            } else if qn < q1 {
                -1.0
            } else {
                0.0
            }
        };
        FinalLimits {
            s_v: sgn(y[0], p.final_speed_m_s),
            s_x: sgn(y[2], p.final_x_m),
            s_h: sgn(y[3], p.final_altitude_m),
        }
    }

    /// The event functions at state `s` (each goes from < 0 to ≥ 0 when it
    /// happens): 0 V limit, 1 x limit, 2 h limit, 3 lift-off (on the
    /// ground) or touchdown, 4 a speed change of ΔV from the last source
    /// row's `v_row`.
    pub(super) fn events(
        &self,
        model: &Model,
        tt: f64,
        s: &State,
        on_ground: bool,
        gear: bool,
        v_row: f64,
    ) -> Result<[f64; 5], TrajectoryError> {
        let p = model.p;
        let dv2 = p.delta_v_m_s * p.delta_v_m_s;
        let lim = |sg: f64, q: f64, qn: f64| if sg == 0.0 { -1.0 } else { sg * (q - qn) };
        let contact = if on_ground {
            -model.ground_force_raw(tt, s, gear)?
        } else {
            -s[3]
        };
        Ok([
            lim(self.s_v, s[0], p.final_speed_m_s),
            lim(self.s_x, s[2], p.final_x_m),
            lim(self.s_h, s[3], p.final_altitude_m),
            contact,
            (s[0] - v_row).powi(2) - dv2,
        ])
    }
}
