//! The FLI tables: aerodynamics and engine in dimensionless form (manual
//! 2.3 eqs (11)–(22)) and the control schedule.

use super::*;
use crate::tables::check_axis;

// ---------------------------------------------------------------------------
// Tables
// ---------------------------------------------------------------------------

pub(super) fn invalid_table(name: &'static str, reason: impl Into<String>) -> TrajectoryError {
    TrajectoryError::InvalidTable {
        name,
        reason: reason.into(),
    }
}

/// Aerodynamic Coefficient Table of FLI: C_L and C_D as functions of α
/// (deg), δ_f (deg) and the wing height-to-span ratio h/b (ground effect).
/// Trilinear, clamped at the edges; a single h/b node means no ground effect.
#[derive(Debug, Clone, PartialEq)]
pub struct FliAeroTable {
    pub(super) alpha_deg: Vec<f64>,
    pub(super) flap_deg: Vec<f64>,
    pub(super) height_span: Vec<f64>,
    pub(super) cl: Vec<Grid2>,
    pub(super) cd: Vec<Grid2>,
}

impl FliAeroTable {
    /// `cl[(i*nflap + j)*nhb + k]` and `cd[…]` at
    /// `(alpha_deg[i], flap_deg[j], height_span[k])`.
    pub fn new(
        alpha_deg: Vec<f64>,
        flap_deg: Vec<f64>,
        height_span: Vec<f64>,
        cl: Vec<f64>,
        cd: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        check_axis("aero.alpha_deg", &alpha_deg)?;
        check_axis("aero.flap_deg", &flap_deg)?;
        check_axis("aero.height_span", &height_span)?;
        if height_span[0] < 0.0 {
            return Err(invalid_table("aero.height_span", "h/b must be >= 0"));
        }
        let (na, nf, nh) = (alpha_deg.len(), flap_deg.len(), height_span.len());
        for (name, v) in [("aero.cl", &cl), ("aero.cd", &cd)] {
            if v.len() != na * nf * nh || v.iter().any(|x| !x.is_finite()) {
                return Err(invalid_table(
                    name,
                    format!(
                        "need {} finite values ({na} α × {nf} δ_f × {nh} h/b), got {}",
                        na * nf * nh,
                        v.len()
                    ),
                ));
            }
        }
        let slice = |v: &[f64], k: usize| -> Result<Grid2, TrajectoryError> {
            let mut s = Vec::with_capacity(na * nf);
            for i in 0..na {
                for j in 0..nf {
                    s.push(v[(i * nf + j) * nh + k]);
                }
            }
            Grid2::new(alpha_deg.clone(), flap_deg.clone(), s)
        };
        let mut gl = Vec::with_capacity(nh);
        let mut gd = Vec::with_capacity(nh);
        for k in 0..nh {
            gl.push(slice(&cl, k)?);
            gd.push(slice(&cd, k)?);
        }
        Ok(FliAeroTable {
            alpha_deg,
            flap_deg,
            height_span,
            cl: gl,
            cd: gd,
        })
    }

    /// A table without ground effect: `cl[i*nflap + j]`, `cd[…]`.
    pub fn without_ground_effect(
        alpha_deg: Vec<f64>,
        flap_deg: Vec<f64>,
        cl: Vec<f64>,
        cd: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        FliAeroTable::new(alpha_deg, flap_deg, vec![0.0], cl, cd)
    }

    /// (C_L, C_D) at α, δ_f (deg) and h/b (clamped to the table).
    pub fn coefficients(&self, alpha_deg: f64, flap_deg: f64, height_span: f64) -> (f64, f64) {
        use anopp_core::grid::{blend, bracket};
        let (k, w) = bracket(&self.height_span, height_span);
        let k1 = (k + 1).min(self.height_span.len() - 1);
        let l = blend(
            self.cl[k].eval(alpha_deg, flap_deg),
            self.cl[k1].eval(alpha_deg, flap_deg),
            w,
        );
        let d = blend(
            self.cd[k].eval(alpha_deg, flap_deg),
            self.cd[k1].eval(alpha_deg, flap_deg),
            w,
        );
        (l, d)
    }
    /// α axis, deg.
    pub fn alpha_axis_deg(&self) -> &[f64] {
        &self.alpha_deg
    }
    /// δ_f axis, deg.
    pub fn flap_axis_deg(&self) -> &[f64] {
        &self.flap_deg
    }
    /// h/b axis.
    pub fn height_span_axis(&self) -> &[f64] {
        &self.height_span
    }
}

/// Engine Performance Table of FLI in the manual's dimensionless form, per
/// engine, as functions of power setting π and flight Mach number M:
/// air flow ṁ_a* (re ρ_a c_a A_e), fuel flow ṁ_f* (re ρ_a c_a A_e) and
/// specific thrust t_e* (re c_a). Bilinear, clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct FliEngineTable {
    pub(super) air_flow: Grid2,
    pub(super) fuel_flow: Grid2,
    pub(super) specific_thrust: Grid2,
}

impl FliEngineTable {
    /// Values row-major in power: `v[i*nmach + j]` at `(power[i], mach[j])`.
    /// Air and fuel flows must be ≥ 0.
    pub fn new(
        power: Vec<f64>,
        mach: Vec<f64>,
        air_flow: Vec<f64>,
        fuel_flow: Vec<f64>,
        specific_thrust: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        check_axis("engine.power_setting", &power)?;
        check_axis("engine.mach", &mach)?;
        if mach[0] < 0.0 {
            return Err(invalid_table("engine.mach", "Mach numbers must be >= 0"));
        }
        for (name, v) in [
            ("engine.air_flow", &air_flow),
            ("engine.fuel_flow", &fuel_flow),
        ] {
            if v.iter().any(|x| *x < 0.0) {
                return Err(invalid_table(name, "flow rates must be >= 0"));
            }
        }
        let g = |v: Vec<f64>| Grid2::new(power.clone(), mach.clone(), v);
        Ok(FliEngineTable {
            air_flow: g(air_flow)?,
            fuel_flow: g(fuel_flow)?,
            specific_thrust: g(specific_thrust)?,
        })
    }
    /// (ṁ_a*, ṁ_f*, t_e*) at power setting π and Mach number M.
    pub fn eval(&self, power: f64, mach: f64) -> (f64, f64, f64) {
        (
            self.air_flow.eval(power, mach),
            self.fuel_flow.eval(power, mach),
            self.specific_thrust.eval(power, mach),
        )
    }
    /// Power-setting axis.
    pub fn power_axis(&self) -> &[f64] {
        self.air_flow.xs()
    }
}

/// Control Variable Table: α(t), δ_f(t), π_e(t), linear between rows, held
/// outside.
#[derive(Debug, Clone, PartialEq)]
pub struct FliControls {
    pub(super) time_s: Vec<f64>,
    pub(super) alpha: Table1,
    pub(super) flap: Table1,
    pub(super) power: Table1,
    pub(super) alpha_deg: Vec<f64>,
    pub(super) flap_deg: Vec<f64>,
    pub(super) power_v: Vec<f64>,
}

impl FliControls {
    /// Rows at strictly increasing `time_s` (at least one).
    pub fn new(
        time_s: Vec<f64>,
        alpha_deg: Vec<f64>,
        flap_deg: Vec<f64>,
        power: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        check_axis("controls.time_s", &time_s)?;
        let t1 = |v: &Vec<f64>, name: &'static str| {
            Table1::new(time_s.clone(), v.clone())
                .map_err(|_| invalid_table(name, "must have one finite value per control time"))
        };
        Ok(FliControls {
            alpha: t1(&alpha_deg, "controls.alpha_deg")?,
            flap: t1(&flap_deg, "controls.flap_deg")?,
            power: t1(&power, "controls.power_setting")?,
            time_s,
            alpha_deg,
            flap_deg,
            power_v: power,
        })
    }
    /// Constant controls.
    pub fn constant(alpha_deg: f64, flap_deg: f64, power: f64) -> Result<Self, TrajectoryError> {
        FliControls::new(vec![0.0], vec![alpha_deg], vec![flap_deg], vec![power])
    }
    /// (α deg, δ_f deg, π) at time t.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        (self.alpha.eval(t), self.flap.eval(t), self.power.eval(t))
    }
    /// Control times, s.
    pub fn times(&self) -> &[f64] {
        &self.time_s
    }
}

/// The FLI tables.
#[derive(Debug, Clone, PartialEq)]
pub struct FliTables {
    /// C_L, C_D(α, δ_f, h/b).
    pub aero: FliAeroTable,
    /// C_D,Lg(C_L); `None`: no gear drag.
    pub gear_drag: Option<GearDragTable>,
    /// ṁ_a*, ṁ_f*, t_e*(π, M).
    pub engine: FliEngineTable,
    /// α(t), δ_f(t), π_e(t).
    pub controls: FliControls,
}
