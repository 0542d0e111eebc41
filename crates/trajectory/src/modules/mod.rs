//! SFO, JTO and JLD as deck modules (manual sections 2.6, 2.4 and 2.5).
//!
//! Every module reads the atmosphere table (input role `atmosphere`,
//! default table `atmosphere`, from ATM or a LOAD) and writes two tables:
//!
//! * `flight_path` (role `flight_path`): `time_s, x_m, y_m, z_m,
//!   altitude_m, body_psi_deg, body_theta_deg, body_phi_deg, wind_psi_deg,
//!   wind_theta_deg, wind_phi_deg, speed_m_s, flight_path_angle_deg, mach`.
//!   x, y, z are Earth-fixed flight axes (x along the runway in the direction
//!   of flight, y right, z down, NOTES 2.2); `altitude_m = −z` is the height
//!   above the runway; the wind-axis angles are relative to the body
//!   (ψ_wb = φ_wb = 0, θ_wb = −α).
//! * `source_variables` (role `source_variables`): `time_s, mach,
//!   power_setting, flap_deg, gear_down` (1 down, 0 up), `density_kg_m3,
//!   sound_speed_m_s, viscosity_kg_m_s, humidity_pct_mole` at the aircraft.
//!   A row at each segment/stage start, at every configuration change, when
//!   the Mach number moves by more than `delta_mach` (ΔM, default 0.05, the
//!   manual's SFO value, also used for JTO and JLD) or an ambient property
//!   by more than `ambient_update` percent (default 1 %) from the last row,
//!   when the power setting moves by more than `delta_power` percent of
//!   the last row's value (default 1 %; JTO, JLD and UPA, where the power
//!   varies continuously: the cutback, the trimmed approach, a user
//!   column), and at the final time.
//!
//! **Altitudes.** ATM altitudes are above the reference level (sea level);
//! the path's altitude is height above the runway. The atmosphere is
//! evaluated at `runway_altitude` + height, `runway_altitude` defaulting
//! to the atmosphere's ground level (its first row). Outside the
//! atmosphere table the end rows are held (with a warning).
//!
//! **Aerodynamic and engine tables** (JTO, JLD) are input tables, usually
//! LOADed from CSV in long form (one row per grid point, any row order, a
//! complete rectangular grid):
//!
//! * role `lift_drag` (default table `lift_drag`): `alpha_deg, flap_deg,
//!   cl, cd` — C_L(α, δ_f) and C_D(α, δ_f), bilinear;
//! * role `gear_drag` (default `gear_drag`): `cl, cd_gear` — C_D,Lg(C_L),
//!   linear;
//! * role `engine_thrust` (default `engine_thrust`): `power_setting, mach,
//!   thrust_n` — net thrust per engine T_e(Π, M), bilinear.
//!
//! Outside a table's axes the end values are held; the solvers that invert
//! a table only search inside it (see [`crate::tables`]).
//!
//! The manual has no Table I for 2.4–2.6: the defaults and ranges below are
//! this implementation's, listed by `anopp explain`; aircraft-defining
//! quantities (weight, wing area, engines, speeds) have no default.

use anopp_core::field;
use anopp_core::fill::{self, Field};
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::units::Dim;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

use crate::{
    fly_segment, jet_landing, jet_takeoff, Ambient, AmbientState, FlightPoint, GearDragTable,
    GearReset, Grid2, JldInputs, JldSegment, JtoCutback, JtoInputs, JtoTables, JtoTurn,
    LiftDragTable, SfoFinalAltitude, SfoOptions, SfoSegment, SfoState, SourceState, SourceUpdate,
    Table1, ThrustTable, Trajectory, TrajectoryError,
};

/// ATM's atmosphere as the trajectory methods' ambient model: altitude above
/// the atmosphere's reference level, linear between rows, end rows held.
pub mod fli;
pub mod jld;
pub mod jto;
pub mod sfo;
pub mod upa;

pub use jld::{jld_inputs, Jld};
pub use jto::{jto_inputs, Jto};
pub use sfo::Sfo;

impl Ambient for Atmosphere {
    fn at_altitude(&self, altitude_m: f64) -> AmbientState {
        Atmosphere::at_altitude(self, altitude_m)
    }
}

// ---------------------------------------------------------------------------
// Shared pieces
// ---------------------------------------------------------------------------

pub(crate) const ATMOSPHERE_IN: TableSlot = TableSlot::required(
    "atmosphere",
    "atmosphere",
    "ATM output (altitude_m above the reference level, density_kg_m3, sound_speed_m_s, \
     viscosity_kg_m_s, humidity_pct_mole, …)",
);
const LIFT_DRAG_IN: TableSlot = TableSlot::required(
    "lift_drag",
    "lift_drag",
    "C_L, C_D(α, δ_f) in long form: alpha_deg, flap_deg, cl, cd (complete grid, any row order)",
);
const GEAR_DRAG_IN: TableSlot = TableSlot::required(
    "gear_drag",
    "gear_drag",
    "landing-gear drag C_D,Lg(C_L): cl, cd_gear",
);
const THRUST_IN: TableSlot = TableSlot::required(
    "engine_thrust",
    "engine_thrust",
    "net thrust per engine T_e(Π, M) in long form: power_setting, mach, thrust_n (complete grid)",
);

pub(crate) const OUTPUTS: &[TableSlot] = &[
    TableSlot::required(
        "flight_path",
        "flight_path",
        "time_s, x_m, y_m, z_m, altitude_m (= −z, above the runway), body_psi_deg, body_theta_deg, \
         body_phi_deg, wind_psi_deg, wind_theta_deg, wind_phi_deg (relative to the body), speed_m_s, \
         flight_path_angle_deg, mach",
    ),
    TableSlot::required(
        "source_variables",
        "source_variables",
        "time_s, mach, power_setting, flap_deg, gear_down (1/0), density_kg_m3, sound_speed_m_s, \
         viscosity_kg_m_s, humidity_pct_mole",
    ),
];

pub(crate) const RUNWAY_ALTITUDE: ParamSpec = ParamSpec::new(
    "runway_altitude",
    ParamKind::Real(Dim::Length),
    ParamDefault::Optional,
    "runway altitude above the atmosphere's reference level z_ref (default: the atmosphere's \
     ground level, its first row)",
)
.range(-500.0, 10000.0, Severity::Warn);
/// The wing area of JTO and JLD (FLI's has a default).
/// Parameters JTO and JLD share, declared once.
pub(crate) const WEIGHT: ParamSpec = ParamSpec::new(
    "weight",
    ParamKind::Real(Dim::Force),
    ParamDefault::Required,
    "aircraft weight W (constant over the procedure)",
)
.range(1.0, 1e8, Severity::Error);
pub(crate) const N_ENGINES: ParamSpec = ParamSpec::new(
    "n_engines",
    ParamKind::Int,
    ParamDefault::Required,
    "number of engines N_eng (thrust = N_eng · T_e)",
)
.range(1.0, 16.0, Severity::Error);
pub(crate) const ENGINE_INCLINATION: ParamSpec = ParamSpec::new(
    "engine_inclination",
    ParamKind::Real(Dim::Angle),
    ParamDefault::Real(0.0),
    "engine inclination angle ε to the body axis (thrust at α + ε to the flight path)",
)
.range(-30.0, 30.0, Severity::Error);
pub(crate) const WING_AREA: ParamSpec = ParamSpec::new(
    "wing_area",
    ParamKind::Real(Dim::Area),
    ParamDefault::Required,
    "wing reference area A_w",
)
.range(0.01, 10000.0, Severity::Error);
pub(crate) const DT: ParamSpec = ParamSpec::new(
    "dt",
    ParamKind::Real(Dim::Time),
    ParamDefault::Real(0.5),
    "output time increment Δt",
)
.range(1e-3, 100.0, Severity::Error);
/// Step control of the integrated paths (JTO, FLI).
pub(crate) const TOLERANCE: ParamSpec = ParamSpec::new(
    "tolerance",
    ParamKind::Real(Dim::None),
    ParamDefault::Real(1e-6),
    "integration error tolerance ε_tol (relative local error per step)",
)
.range(1e-12, 1e-2, Severity::Error);
pub(crate) const MIN_STEP: ParamSpec = ParamSpec::new(
    "min_step",
    ParamKind::Real(Dim::Time),
    ParamDefault::Real(1e-4),
    "minimum integration step ξ_min",
)
.range(1e-9, 10.0, Severity::Error);
pub(crate) const MAX_STEP: ParamSpec = ParamSpec::new(
    "max_step",
    ParamKind::Real(Dim::Time),
    ParamDefault::Real(0.5),
    "maximum integration step ξ_max (steps never exceed dt)",
)
.range(1e-9, 10.0, Severity::Error);
pub(crate) const DELTA_MACH: ParamSpec = ParamSpec::new(
    "delta_mach",
    ParamKind::Real(Dim::None),
    ParamDefault::Real(0.05),
    "Mach-number update criterion ΔM of the source_variables table",
)
.range(0.0, 1.0, Severity::Error);
pub(crate) const AMBIENT_UPDATE: ParamSpec = ParamSpec::new(
    "ambient_update",
    ParamKind::Real(Dim::Percent),
    ParamDefault::Real(1.0),
    "relative change of density, sound speed, viscosity or humidity that starts a new \
     source_variables row (0 = every change, the manual's literal rule)",
)
.range(0.0, 100.0, Severity::Error);

pub(crate) const DELTA_POWER: ParamSpec = ParamSpec::new(
    "delta_power",
    ParamKind::Real(Dim::Percent),
    ParamDefault::Real(1.0),
    "relative change of the power setting (percent of the last row's |Π|) that starts a new \
     source_variables row (0 = every change)",
)
.range(0.0, 100.0, Severity::Error);

/// The fields of the update criteria that [`source_update`] reads, for a
/// module's field list: `N = 3`, or `N = 2` without `delta_power` (SFO,
/// whose power does not change). Their names are those
/// `SourceUpdate::validate` reports.
pub(crate) const fn source_update_fields<T, const N: usize>() -> [Field<T>; N] {
    let all = [
        Field::adapter("source_update.delta_mach", DELTA_MACH),
        Field::adapter("source_update.ambient_relative", AMBIENT_UPDATE),
        Field::adapter("source_update.delta_power", DELTA_POWER),
    ];
    let mut out = [all[0]; N];
    let mut i = 0;
    while i < N {
        out[i] = all[i];
        i += 1;
    }
    out
}

/// Update criteria from `delta_mach`, `ambient_update` and, for a module
/// that declares `DELTA_POWER` (`power`), `delta_power` (otherwise the
/// default 1 %: SFO's power does not change).
pub(crate) fn source_update(p: &Params, power: bool) -> Result<SourceUpdate> {
    let delta_power = if power {
        p.real("delta_power")? / 100.0
    } else {
        SourceUpdate::default().delta_power
    };
    Ok(SourceUpdate {
        delta_mach: p.real("delta_mach")?,
        ambient_relative: p.real("ambient_update")? / 100.0,
        delta_power,
    })
}

pub(crate) fn read_atmosphere(ctx: &Context) -> Result<Atmosphere> {
    let t = ctx.input("atmosphere")?;
    Atmosphere::from_table(t).map_err(|e| e.context(format!("{}: input `atmosphere`", ctx.label)))
}

/// `check` of JTO, JLD, FLI and UPA: their inputs built as `run` builds
/// them, at the given runway altitude or 0 (the atmosphere, whose ground
/// level is the default, is not read at check time).
pub(crate) fn check_inputs<T>(
    p: &Params,
    inputs: fn(&Params, f64) -> Result<T>,
) -> Result<Vec<String>> {
    inputs(p, p.opt_real("runway_altitude")?.unwrap_or(0.0))?;
    Ok(Vec::new())
}

pub(crate) fn runway_altitude(p: &Params, atm: &Atmosphere) -> Result<f64> {
    Ok(p.opt_real("runway_altitude")?
        .unwrap_or_else(|| atm.ground_altitude_m()))
}

/// Warn when the path leaves the altitude range of the atmosphere table.
pub(crate) fn warn_outside_atmosphere(
    ctx: &mut Context,
    path: &Trajectory,
    atm: &Atmosphere,
    zref: f64,
) {
    let (lo, hi) = (atm.altitude_m[0], atm.altitude_m[atm.altitude_m.len() - 1]);
    let top = path
        .points
        .iter()
        .map(|p| p.altitude_m + zref)
        .fold(f64::NEG_INFINITY, f64::max);
    let bottom = path
        .points
        .iter()
        .map(|p| p.altitude_m + zref)
        .fold(f64::INFINITY, f64::min);
    if atm.altitude_m.len() > 1 && (top > hi + 1e-6 || bottom < lo - 1e-6) {
        ctx.warn(format!(
            "the path reaches altitudes {bottom:.1} … {top:.1} m, outside the atmosphere table \
             ({lo} … {hi} m); its end rows are held"
        ));
    }
}

/// Map a trajectory error to an anopp error: a named parameter becomes an
/// input error at the deck key its declaration binds to the field;
/// procedures that cannot be flown are run errors.
pub(crate) fn map_err<T>(p: &Params, fields: &[Field<T>], e: TrajectoryError) -> Error {
    map_err_with(p, |name| fill::key_of(fields, name), e)
}

/// [`map_err`] with the field → deck key lookup given (SFO's depends on
/// the keys given).
pub(crate) fn map_err_with(
    p: &Params,
    key_of: impl Fn(&str) -> Option<&'static str>,
    e: TrajectoryError,
) -> Error {
    match &e {
        TrajectoryError::InvalidParameter { name, reason } => match key_of(name) {
            Some(key) => Error::input(format!("{}: {reason}", p.where_(key))),
            None => Error::input(format!("{}: {name}: {reason}", p.module)),
        },
        TrajectoryError::InvalidTable { .. } | TrajectoryError::BadAmbient { .. } => {
            Error::input(format!("{}: {e}", p.module))
        }
        TrajectoryError::RotationBelowStall { .. } => {
            Error::run(format!("{}: {e}", p.where_("rotation_speed")))
        }
        TrajectoryError::ClimbNotAttainable { .. } => {
            Error::run(format!("{}: {e}", p.where_("climb_angle")))
        }
        TrajectoryError::ClimbConditionFailed { name, reason } => match key_of(name) {
            Some(key) => Error::run(format!("{}: {reason}", p.where_(key))),
            None => Error::run(format!("{}: {reason}", p.module)),
        },
        TrajectoryError::Infeasible(_) | TrajectoryError::NonFinite(_) => {
            Error::run(format!("{}: {e}", p.module))
        }
    }
}

/// The `flight_path` and `source_variables` tables of a path.
pub fn path_tables(path: &Trajectory) -> (Table, Table) {
    (
        FlightPoint::table(&path.points),
        SourceState::table(&path.source),
    )
}

/// Rebuild a [`Trajectory`] from `flight_path` and `source_variables`
/// tables (as written by these modules, or LOADed with the same columns).
/// Heading is taken as ψ_b and α as −θ_wb.
pub fn path_from_tables(flight_path: &Table, source: &Table) -> Result<Trajectory> {
    Ok(Trajectory {
        points: FlightPoint::rows_of(flight_path)?,
        source: SourceState::rows_of(source)?,
    })
}

pub(crate) fn output_path(ctx: &mut Context, path: &Trajectory) -> Result<()> {
    let (fp, sv) = path_tables(path);
    ctx.output("flight_path", fp)?;
    ctx.output("source_variables", sv)
}

/// Sorted distinct values of an axis column.
pub(crate) fn axis_of(v: &[f64]) -> Vec<f64> {
    let mut a = v.to_vec();
    a.sort_by(f64::total_cmp);
    a.dedup();
    a
}

/// Axes of a grid and its value columns.
pub(crate) type AxesAndValues = (Vec<Vec<f64>>, Vec<Vec<f64>>);

/// A complete rectangular grid in `axes.len()` dimensions from a long-form
/// table: the axes and, per value column, the values row-major (last axis
/// fastest).
pub(crate) fn long_grid_nd(
    t: &Table,
    role: &str,
    axes: &[&str],
    values: &[&str],
) -> Result<AxesAndValues> {
    let ctx = |e: Error| e.context(format!("input `{role}`"));
    let cols: Vec<(&str, &[f64])> = axes
        .iter()
        .chain(values)
        .map(|n| t.real(n).map(|c| (*n, c)).map_err(ctx))
        .collect::<Result<_>>()?;
    if t.rows() == 0 {
        return Err(Error::input(format!(
            "input `{role}` ({}): the table is empty",
            t.origin
        )));
    }
    for (name, col) in &cols {
        if let Some(i) = col.iter().position(|v| !v.is_finite()) {
            return Err(Error::input(format!(
                "input `{role}` ({}): {}: `{name}` is not a finite number",
                t.origin,
                t.row_label(i)
            )));
        }
    }
    let na = axes.len();
    let ax: Vec<Vec<f64>> = cols[..na].iter().map(|(_, c)| axis_of(c)).collect();
    let total: usize = ax.iter().map(Vec::len).product();
    let mut out = vec![vec![f64::NAN; total]; values.len()];
    let mut seen: Vec<Option<usize>> = vec![None; total];
    for r in 0..t.rows() {
        let mut k = 0usize;
        for (d, a) in ax.iter().enumerate() {
            k = k * a.len() + anopp_core::grid::node_index(a, cols[d].1[r]);
        }
        if let Some(first) = seen[k] {
            let at: Vec<String> = (0..na)
                .map(|d| format!("{} = {}", axes[d], cols[d].1[r]))
                .collect();
            return Err(Error::input(format!(
                "input `{role}` ({}): {} repeats the grid point {} of {}",
                t.origin,
                t.row_label(r),
                at.join(", "),
                t.row_label(first)
            )));
        }
        seen[k] = Some(r);
        for (c, o) in out.iter_mut().enumerate() {
            o[k] = cols[na + c].1[r];
        }
    }
    if let Some(mut k) = seen.iter().position(Option::is_none) {
        let mut idx = vec![0usize; na];
        for d in (0..na).rev() {
            idx[d] = k % ax[d].len();
            k /= ax[d].len();
        }
        let at: Vec<String> = (0..na)
            .map(|d| format!("{} = {}", axes[d], ax[d][idx[d]]))
            .collect();
        return Err(Error::input(format!(
            "input `{role}` ({}): the grid is incomplete: no row for {} ({total} points needed, {} \
             rows given)",
            t.origin,
            at.join(", "),
            t.rows()
        )));
    }
    Ok((ax, out))
}

/// x axis, y axis and the value columns (row-major in x) of a grid.
type LongGrid = (Vec<f64>, Vec<f64>, Vec<Vec<f64>>);

/// A complete rectangular 2-D grid from a long-form table.
fn long_grid(t: &Table, role: &str, xn: &str, yn: &str, vn: &[&str]) -> Result<LongGrid> {
    let (mut axes, values) = long_grid_nd(t, role, &[xn, yn], vn)?;
    let ys = axes.pop().unwrap_or_default();
    let xs = axes.pop().unwrap_or_default();
    Ok((xs, ys, values))
}

/// Read the three aerodynamic / engine tables of JTO and JLD.
pub fn jto_tables_from(lift_drag: &Table, gear_drag: &Table, thrust: &Table) -> Result<JtoTables> {
    let tab_err = |role: &str, t: &Table, e: TrajectoryError| {
        Error::input(format!("input `{role}` ({}): {e}", t.origin))
    };
    let (alpha, flap, mut v) = long_grid(
        lift_drag,
        "lift_drag",
        schema::ALPHA_DEG,
        schema::FLAP_DEG,
        &["cl", "cd"],
    )?;
    let cd = v.pop().unwrap_or_default();
    let cl = v.pop().unwrap_or_default();
    let aero =
        LiftDragTable::new(alpha, flap, cl, cd).map_err(|e| tab_err("lift_drag", lift_drag, e))?;

    let gear = gear_drag_table(gear_drag)?;

    let (power, mach, mut v) = long_grid(
        thrust,
        "engine_thrust",
        schema::POWER_SETTING,
        schema::MACH,
        &["thrust_n"],
    )?;
    let th = v.pop().unwrap_or_default();
    let thrust_t =
        ThrustTable(Grid2::new(power, mach, th).map_err(|e| tab_err("engine_thrust", thrust, e))?);
    Ok(JtoTables {
        aero,
        gear_drag: gear,
        thrust: thrust_t,
    })
}

fn read_jto_tables(ctx: &Context) -> Result<JtoTables> {
    jto_tables_from(
        ctx.input("lift_drag")?,
        ctx.input("gear_drag")?,
        ctx.input("engine_thrust")?,
    )
    .map_err(|e| e.context(&ctx.label))
}

/// The landing-gear drag table (input `gear_drag`: `cl`, `cd_gear`), sorted
/// by C_L, a repeated C_L refused naming both rows (JTO, JLD and FLI).
pub(crate) fn gear_drag_table(gear_drag: &Table) -> Result<GearDragTable> {
    let ctx = |e: Error| e.context("input `gear_drag`");
    let gcl = gear_drag.real("cl").map_err(ctx)?;
    let gcd = gear_drag.real("cd_gear").map_err(ctx)?;
    let mut rows: Vec<(f64, f64, usize)> = gcl
        .iter()
        .zip(gcd)
        .enumerate()
        .map(|(i, (a, b))| (*a, *b, i))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in rows.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(Error::input(format!(
                "input `gear_drag` ({}): {} repeats cl = {} of {}",
                gear_drag.origin,
                gear_drag.row_label(w[1].2.max(w[0].2)),
                w[0].0,
                gear_drag.row_label(w[1].2.min(w[0].2))
            )));
        }
    }
    Table1::new(
        rows.iter().map(|r| r.0).collect(),
        rows.iter().map(|r| r.1).collect(),
    )
    .map(GearDragTable)
    .map_err(|e| Error::input(format!("input `gear_drag` ({}): {e}", gear_drag.origin)))
}
