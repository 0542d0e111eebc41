//! Interpolated data tables used by JTO, JLD (and FLI).
//!
//! * [`Table1`]: piecewise-linear y(x).
//! * [`Grid2`]: bilinear f(x, y) on a rectangular grid.
//! * [`LiftDragTable`]: C_L(α, δ_f) and C_D(α, δ_f) (Aerodynamic Lift and Drag
//!   Coefficient Table, JTO 2.4 / JLD 2.5), α and δ_f in degrees.
//! * [`GearDragTable`]: C_D,Lg(C_L) (Landing Gear Drag Coefficient Table).
//! * [`ThrustTable`]: net thrust per engine T_e(Π, M), N (Engine Performance
//!   Table).
//!
//! **Clamping.** Outside the range of an axis the argument is clamped to the
//! nearest end of the axis (constant extrapolation); no extrapolation is ever
//! done. The solvers that invert a table (α for a required C_L, Π for a
//! required thrust, α from eqs (31)/(32) of JTO) search only inside the
//! table's range and return an error naming what is attainable when no
//! solution lies inside it.
//!
//! Axes must be strictly increasing and finite, with at least one point
//! (a single point means the quantity is constant along that axis). The
//! check and the bracketing are `anopp_core::grid`'s, the one lookup; a NaN
//! argument gives a NaN value (it used to give the first node's).

use crate::TrajectoryError;

use anopp_core::grid::{axis_defect, blend, bracket};

/// A table axis through `anopp_core::grid`'s one check (every trajectory
/// table, FLI's included).
pub(crate) fn check_axis(name: &'static str, axis: &[f64]) -> Result<(), TrajectoryError> {
    match axis_defect(axis) {
        Some(reason) => Err(TrajectoryError::InvalidTable {
            name,
            reason: reason.into(),
        }),
        None => Ok(()),
    }
}

/// Piecewise-linear table y(x), clamped at the ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    xs: Vec<f64>,
    ys: Vec<f64>,
}

impl Table1 {
    /// Build from strictly increasing `xs` and values `ys` of the same length.
    pub fn new(xs: Vec<f64>, ys: Vec<f64>) -> Result<Self, TrajectoryError> {
        check_axis("Table1.xs", &xs)?;
        if ys.len() != xs.len() || ys.iter().any(|v| !v.is_finite()) {
            return Err(TrajectoryError::InvalidTable {
                name: "Table1.ys",
                reason: "must have one finite value per x".into(),
            });
        }
        Ok(Table1 { xs, ys })
    }
    /// A table with the same value everywhere.
    pub fn constant(v: f64) -> Result<Self, TrajectoryError> {
        Table1::new(vec![0.0], vec![v])
    }
    /// Interpolated value (clamped outside the axis).
    pub fn eval(&self, x: f64) -> f64 {
        if self.xs.len() == 1 {
            return self.ys[0];
        }
        let (i, w) = bracket(&self.xs, x);
        blend(self.ys[i], self.ys[i + 1], w)
    }
}

/// Bilinear table f(x, y) on a rectangular grid, clamped at the edges.
/// `values[i * ys.len() + j]` is `f(xs[i], ys[j])`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2 {
    xs: Vec<f64>,
    ys: Vec<f64>,
    values: Vec<f64>,
}

impl Grid2 {
    /// Build a grid; `values` is row-major in x (`values[i*ny + j]`).
    pub fn new(xs: Vec<f64>, ys: Vec<f64>, values: Vec<f64>) -> Result<Self, TrajectoryError> {
        check_axis("Grid2.xs", &xs)?;
        check_axis("Grid2.ys", &ys)?;
        if values.len() != xs.len() * ys.len() || values.iter().any(|v| !v.is_finite()) {
            return Err(TrajectoryError::InvalidTable {
                name: "Grid2.values",
                reason: format!(
                    "need {} finite values ({} x {}), got {}",
                    xs.len() * ys.len(),
                    xs.len(),
                    ys.len(),
                    values.len()
                ),
            });
        }
        Ok(Grid2 { xs, ys, values })
    }
    /// A grid with the same value everywhere.
    pub fn constant(v: f64) -> Result<Self, TrajectoryError> {
        Grid2::new(vec![0.0], vec![0.0], vec![v])
    }
    /// First axis.
    pub fn xs(&self) -> &[f64] {
        &self.xs
    }
    /// Second axis.
    pub fn ys(&self) -> &[f64] {
        &self.ys
    }
    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.ys.len() + j]
    }
    /// Bilinear value (arguments clamped to the grid).
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        let (i, wx) = bracket(&self.xs, x);
        let (j, wy) = bracket(&self.ys, y);
        let i1 = (i + 1).min(self.xs.len() - 1);
        let j1 = (j + 1).min(self.ys.len() - 1);
        let f00 = self.at(i, j);
        let f01 = self.at(i, j1);
        let f10 = self.at(i1, j);
        let f11 = self.at(i1, j1);
        blend(blend(f00, f01, wy), blend(f10, f11, wy), wx)
    }
    /// Smallest x in `[xs[0], xs[last]]` with f(x, y) = target (f is
    /// piecewise linear in x at fixed y, so the inverse is exact), or `None`.
    pub fn solve_x(&self, y: f64, target: f64) -> Option<f64> {
        let n = self.xs.len();
        if n == 1 {
            return if (self.eval(self.xs[0], y) - target).abs() <= 1e-12 * target.abs().max(1.0) {
                Some(self.xs[0])
            } else {
                None
            };
        }
        for i in 0..n - 1 {
            let a = self.eval(self.xs[i], y) - target;
            let b = self.eval(self.xs[i + 1], y) - target;
            if a == 0.0 {
                return Some(self.xs[i]);
            }
            if a * b <= 0.0 {
                let w = a / (a - b);
                return Some(self.xs[i] + w * (self.xs[i + 1] - self.xs[i]));
            }
        }
        None
    }
    /// Minimum and maximum of f(·, y) over the x axis (attained at nodes).
    pub fn range_x(&self, y: f64) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for &x in &self.xs {
            let v = self.eval(x, y);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (lo, hi)
    }
}

/// Aerodynamic Lift and Drag Coefficient Table C_L(α, δ_f), C_D(α, δ_f),
/// α and δ_f in degrees. Bilinear, clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftDragTable {
    cl: Grid2,
    cd: Grid2,
}

impl LiftDragTable {
    /// `cl[i*nflap + j]`, `cd[i*nflap + j]` at `(alpha_deg[i], flap_deg[j])`.
    pub fn new(
        alpha_deg: Vec<f64>,
        flap_deg: Vec<f64>,
        cl: Vec<f64>,
        cd: Vec<f64>,
    ) -> Result<Self, TrajectoryError> {
        Ok(LiftDragTable {
            cl: Grid2::new(alpha_deg.clone(), flap_deg.clone(), cl)?,
            cd: Grid2::new(alpha_deg, flap_deg, cd)?,
        })
    }
    /// Lift coefficient.
    pub fn cl(&self, alpha_deg: f64, flap_deg: f64) -> f64 {
        self.cl.eval(alpha_deg, flap_deg)
    }
    /// Drag coefficient (without landing gear).
    pub fn cd(&self, alpha_deg: f64, flap_deg: f64) -> f64 {
        self.cd.eval(alpha_deg, flap_deg)
    }
    /// Range of the α axis, deg.
    pub fn alpha_range_deg(&self) -> (f64, f64) {
        let a = self.cl.xs();
        (a[0], a[a.len() - 1])
    }
    /// α axis nodes, deg.
    pub fn alpha_nodes_deg(&self) -> &[f64] {
        self.cl.xs()
    }
    /// Maximum C_L over the α range at the flap setting.
    pub fn cl_max(&self, flap_deg: f64) -> f64 {
        self.cl.range_x(flap_deg).1
    }
    /// Smallest α (deg) in the table range giving `cl` at `flap_deg`.
    pub fn alpha_for_cl(&self, flap_deg: f64, cl: f64) -> Option<f64> {
        self.cl.solve_x(flap_deg, cl)
    }
}

/// Landing Gear Drag Coefficient Table C_D,Lg(C_L). Linear, clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct GearDragTable(pub Table1);

impl GearDragTable {
    /// Gear drag coefficient at lift coefficient `cl`.
    pub fn cd(&self, cl: f64) -> f64 {
        self.0.eval(cl)
    }
}

/// Engine Performance Table: net thrust per engine T_e(Π, M), N, with Π the
/// power setting (any consistent unit, e.g. percent of maximum thrust) and M
/// the flight Mach number. Bilinear, clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustTable(pub Grid2);

impl ThrustTable {
    /// Net thrust per engine, N.
    pub fn thrust(&self, power: f64, mach: f64) -> f64 {
        self.0.eval(power, mach)
    }
    /// Smallest power setting in the table range giving `thrust_n` per engine
    /// at `mach`, or `None`.
    pub fn power_for_thrust(&self, mach: f64, thrust_n: f64) -> Option<f64> {
        self.0.solve_x(mach, thrust_n)
    }
    /// (min, max) thrust per engine over the power axis at `mach`.
    pub fn thrust_range(&self, mach: f64) -> (f64, f64) {
        self.0.range_x(mach)
    }
}
