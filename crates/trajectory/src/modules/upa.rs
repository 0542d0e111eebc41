//! UPA — User Path: a flight path given as a table (usually LOADed from
//! CSV) turned into the same `flight_path` and `source_variables` tables
//! as SFO, JTO, JLD and FLI write (issue 6: "a LOAD of a user flight path
//! must be able to stand in for any of the four modules").
//!
//! # Input table (role `path`, default table `user_path`)
//!
//! Columns in SI under their SI names (LOAD converts `x_ft`, `speed_kt`, …
//! and maps other headers with `columns = { … }`):
//!
//! | column | required | meaning; when absent |
//! |---|---|---|
//! | `time_s` | yes | strictly increasing |
//! | `x_m` | yes | along the runway, direction of flight |
//! | `altitude_m` or `z_m` | one of them | height above the runway (= −z); both: must agree |
//! | `y_m` | no | lateral, positive right; 0 |
//! | `speed_m_s` | no | airspeed (≥ 0); from the positions, \|(ẋ, ẏ, ḣ)\| |
//! | `flight_path_angle_deg` | no | climb angle γ; atan2(ḣ, √(ẋ² + ẏ²)) |
//! | `alpha_deg` | no | angle of attack; −`wind_theta_deg`, else `body_theta_deg` − γ, else the `alpha` parameter |
//! | `body_psi_deg`, `body_theta_deg`, `body_phi_deg` | no | ψ_b = heading atan2(ẏ, ẋ), θ_b = γ + α, φ_b = 0 |
//! | `wind_psi_deg`, `wind_theta_deg`, `wind_phi_deg` | no | relative to the body: 0, −α, 0 |
//! | `power_setting` | no | the `power_setting` parameter |
//! | `flap_deg` | no | the `flap` parameter |
//! | `gear_down` | no | 1 down, 0 up; the `gear_down` parameter |
//!
//! Rates ẋ, ẏ, ḣ are second-order finite differences in time: central
//! (three-point, for unequal spacing) at interior rows and one-sided
//! three-point at the ends (two-point with only two rows). They are exact
//! for positions quadratic in time (constant velocity or uniform
//! acceleration along a straight line). The heading where the horizontal
//! speed is zero is the previous row's (0 at the start).
//!
//! # Output
//!
//! `flight_path` and `source_variables` with exactly the columns of
//! [`crate::modules`]; Mach = V / c at `runway_altitude` + height (ATM's
//! atmosphere, end rows held outside it, with a warning). The
//! `source_variables` rows follow the rule of the other modules
//! ([`crate::SourceUpdate`]): a row at the first time, whenever flap or gear
//! change, the power setting moves by more than `delta_power`, the Mach
//! number by more than `delta_mach` or an ambient property by more than
//! `ambient_update` from the last row, and at the last time; the rows are
//! at the input times.
//!
//! # Parameters
//!
//! | key | default | range |
//! |---|---|---|
//! | power_setting | 100 | finite (without a `power_setting` column) |
//! | flap | 0 deg | −90 … 90 deg (without a `flap_deg` column) |
//! | gear_down | true | (without a `gear_down` column) |
//! | alpha | 0 deg | −90 … 90 deg (without any α information) |
//! | runway_altitude | atmosphere ground | −500 … 10000 m (advisory) |
//! | delta_mach | 0.05 | 0 … 1 |
//! | ambient_update | 1 % | 0 … 100 % |
//! | delta_power | 1 % | 0 … 100 % |

use anopp_core::field;
use anopp_core::fill::{self, Field};
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use crate::modules::{
    check_inputs, output_path, read_atmosphere, runway_altitude, source_update,
    source_update_fields, warn_outside_atmosphere, ATMOSPHERE_IN, OUTPUTS, RUNWAY_ALTITUDE,
};
use crate::source::{Recorder, Sample};
use crate::{
    ambient_at, check_path_finite, Ambient, FlightPoint, SourceUpdate, Trajectory, TrajectoryError,
};

use anopp_core::constants::DEG;

/// A user flight path, column by column (SI; angles in degrees). Optional
/// columns are `None` when absent.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UserPathInput {
    /// Time, s (strictly increasing).
    pub time_s: Vec<f64>,
    /// Longitudinal position, m.
    pub x_m: Vec<f64>,
    /// Lateral position, m (absent: 0).
    pub y_m: Option<Vec<f64>>,
    /// Height above the runway, m.
    pub altitude_m: Vec<f64>,
    /// Airspeed, m/s (absent: from the positions).
    pub speed_m_s: Option<Vec<f64>>,
    /// Flight-path angle γ, deg (absent: from the velocity direction).
    pub flight_path_angle_deg: Option<Vec<f64>>,
    /// Angle of attack α, deg.
    pub alpha_deg: Option<Vec<f64>>,
    /// Body Euler angles ψ_b, θ_b, φ_b, deg.
    pub body_psi_deg: Option<Vec<f64>>,
    /// θ_b, deg.
    pub body_theta_deg: Option<Vec<f64>>,
    /// φ_b, deg.
    pub body_phi_deg: Option<Vec<f64>>,
    /// Wind Euler angles relative to the body ψ_wb, θ_wb, φ_wb, deg.
    pub wind_psi_deg: Option<Vec<f64>>,
    /// θ_wb, deg.
    pub wind_theta_deg: Option<Vec<f64>>,
    /// φ_wb, deg.
    pub wind_phi_deg: Option<Vec<f64>>,
    /// Engine power setting.
    pub power_setting: Option<Vec<f64>>,
    /// Flap setting, deg.
    pub flap_deg: Option<Vec<f64>>,
    /// Gear position, 1 down / 0 up.
    pub gear_down: Option<Vec<f64>>,
}

/// Constant settings and criteria of a user path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UserPathOptions {
    /// Power setting without a `power_setting` column (default 100).
    pub power_setting: f64,
    /// Flap setting without a `flap_deg` column, deg (default 0).
    pub flap_deg: f64,
    /// Gear position without a `gear_down` column (default down).
    pub gear_down: bool,
    /// α without α information in the table, deg (default 0).
    pub alpha_deg: f64,
    /// Runway altitude above the atmosphere's reference level, m.
    pub runway_altitude_m: f64,
    /// Source Variables Table criteria.
    pub source_update: SourceUpdate,
}

impl Default for UserPathOptions {
    fn default() -> Self {
        UserPathOptions {
            power_setting: 100.0,
            flap_deg: 0.0,
            gear_down: true,
            alpha_deg: 0.0,
            runway_altitude_m: 0.0,
            source_update: SourceUpdate::default(),
        }
    }
}

impl UserPathOptions {
    /// Check every option is finite and in its declared range.
    pub fn validate(&self) -> std::result::Result<(), TrajectoryError> {
        crate::check_declared(UPA_FIELDS, self)?;
        self.source_update.validate()
    }
}

fn bad(reason: String) -> TrajectoryError {
    TrajectoryError::InvalidTable {
        name: "user_path",
        reason,
    }
}

impl UserPathInput {
    /// The columns given, by name, required ones first.
    fn columns(&self) -> Vec<(&'static str, &[f64])> {
        let mut v: Vec<(&'static str, &[f64])> = vec![
            (schema::TIME_S, &self.time_s),
            (schema::X_M, &self.x_m),
            (schema::ALTITUDE_M, &self.altitude_m),
        ];
        let opt: [(&'static str, &Option<Vec<f64>>); 13] = [
            (schema::Y_M, &self.y_m),
            (schema::SPEED_M_S, &self.speed_m_s),
            (schema::FLIGHT_PATH_ANGLE_DEG, &self.flight_path_angle_deg),
            (schema::ALPHA_DEG, &self.alpha_deg),
            (schema::BODY_PSI_DEG, &self.body_psi_deg),
            (schema::BODY_THETA_DEG, &self.body_theta_deg),
            (schema::BODY_PHI_DEG, &self.body_phi_deg),
            (schema::WIND_PSI_DEG, &self.wind_psi_deg),
            (schema::WIND_THETA_DEG, &self.wind_theta_deg),
            (schema::WIND_PHI_DEG, &self.wind_phi_deg),
            (schema::POWER_SETTING, &self.power_setting),
            (schema::FLAP_DEG, &self.flap_deg),
            (schema::GEAR_DOWN, &self.gear_down),
        ];
        for (n, c) in opt {
            if let Some(c) = c {
                v.push((n, c));
            }
        }
        v
    }

    /// Check the table: equal lengths, finite values, increasing time,
    /// speeds ≥ 0, gear 0 or 1, angles within ±360°; enough rows to derive
    /// rates. `row` names row i in messages (e.g. its file line).
    pub fn validate_with(
        &self,
        row: &dyn Fn(usize) -> String,
    ) -> std::result::Result<(), TrajectoryError> {
        let n = self.time_s.len();
        if n == 0 {
            return Err(bad("the table has no rows".into()));
        }
        let cols = self.columns();
        for (name, c) in &cols {
            if c.len() != n {
                return Err(bad(format!(
                    "column `{name}` has {} rows, `time_s` {n}",
                    c.len()
                )));
            }
            if let Some(i) = c.iter().position(|v| !v.is_finite()) {
                return Err(bad(format!("{}: `{name}` is not a finite number", row(i))));
            }
            if name.ends_with("_deg") {
                if let Some(i) = c.iter().position(|v| v.abs() > 360.0) {
                    return Err(bad(format!(
                        "{}: `{name}` = {} is outside -360 … 360 deg",
                        row(i),
                        c[i]
                    )));
                }
            }
        }
        if let Some(i) = (1..n).find(|&i| self.time_s[i] <= self.time_s[i - 1]) {
            return Err(bad(format!(
                "{}: time_s = {} does not increase (previous row {})",
                row(i),
                self.time_s[i],
                self.time_s[i - 1]
            )));
        }
        if let Some(v) = &self.speed_m_s {
            if let Some(i) = v.iter().position(|&s| s < 0.0) {
                return Err(bad(format!("{}: speed_m_s = {} is negative", row(i), v[i])));
            }
        }
        if let Some(g) = &self.gear_down {
            if let Some(i) = g.iter().position(|&s| s != 0.0 && s != 1.0) {
                return Err(bad(format!(
                    "{}: gear_down = {} must be 1 (down) or 0 (up)",
                    row(i),
                    g[i]
                )));
            }
        }
        if let Some(f) = &self.flap_deg {
            if let Some(i) = f.iter().position(|&s| s.abs() > 90.0) {
                return Err(bad(format!(
                    "{}: flap_deg = {} is outside -90 … 90 deg",
                    row(i),
                    f[i]
                )));
            }
        }
        let derive = self.speed_m_s.is_none()
            || self.flight_path_angle_deg.is_none()
            || self.body_psi_deg.is_none();
        if derive && n < 2 {
            return Err(bad(
                "one row only: speed_m_s, flight_path_angle_deg and body_psi_deg are needed \
                 (they cannot be derived from a single position)"
                    .into(),
            ));
        }
        Ok(())
    }

    /// [`UserPathInput::validate_with`] with rows numbered from 1.
    pub fn validate(&self) -> std::result::Result<(), TrajectoryError> {
        self.validate_with(&|i| format!("row {}", i + 1))
    }
}

/// Second-order finite-difference derivative df/dt at every row (central
/// three-point inside, one-sided three-point at the ends; two-point with
/// two rows; 0 with one row).
fn derivative(t: &[f64], f: &[f64]) -> Vec<f64> {
    let n = t.len();
    match n {
        0 => Vec::new(),
        1 => vec![0.0],
        2 => {
            let d = (f[1] - f[0]) / (t[1] - t[0]);
            vec![d, d]
        }
        _ => (0..n)
            .map(|i| {
                let (i0, i1, i2) = if i == 0 {
                    (0, 1, 2)
                } else if i == n - 1 {
                    (n - 3, n - 2, n - 1)
                } else {
                    (i - 1, i, i + 1)
                };
                // Derivative at t[i] of the quadratic through the three
                // points (Lagrange form).
                let (a, b, c) = (t[i0], t[i1], t[i2]);
                let x = t[i];
                let l0 = ((x - b) + (x - c)) / ((a - b) * (a - c));
                let l1 = ((x - a) + (x - c)) / ((b - a) * (b - c));
                let l2 = ((x - a) + (x - b)) / ((c - a) * (c - b));
                l0 * f[i0] + l1 * f[i1] + l2 * f[i2]
            })
            .collect(),
    }
}

/// Build the Flight-Path and Source Variables Tables of a user path.
pub fn user_path(
    input: &UserPathInput,
    options: &UserPathOptions,
    ambient: &dyn Ambient,
) -> std::result::Result<Trajectory, TrajectoryError> {
    input.validate()?;
    options.validate()?;
    let n = input.time_s.len();
    let t = &input.time_s;
    let zeros = vec![0.0; n];
    let y = input.y_m.as_deref().unwrap_or(&zeros);
    let h = &input.altitude_m;
    let (vx, vy, vh) = (
        derivative(t, &input.x_m),
        derivative(t, y),
        derivative(t, h),
    );
    let col = |c: &Option<Vec<f64>>, i: usize| c.as_ref().map(|v| v[i]);
    let mut rec = Recorder::new(options.source_update);
    let mut points = Vec::with_capacity(n);
    let mut heading = 0.0;
    for i in 0..n {
        let horiz = vx[i].hypot(vy[i]);
        let v_pos = horiz.hypot(vh[i]);
        let speed = col(&input.speed_m_s, i).unwrap_or(v_pos);
        let gamma = match col(&input.flight_path_angle_deg, i) {
            Some(g) => g * DEG,
            None if v_pos > 1e-9 => vh[i].atan2(horiz),
            None => 0.0,
        };
        if horiz > 1e-9 {
            heading = vy[i].atan2(vx[i]);
        }
        let psi_b = col(&input.body_psi_deg, i).map_or(heading, |a| a * DEG);
        let alpha = match (
            col(&input.alpha_deg, i),
            col(&input.wind_theta_deg, i),
            col(&input.body_theta_deg, i),
        ) {
            (Some(a), _, _) => a * DEG,
            (None, Some(w), _) => -w * DEG,
            (None, None, Some(b)) => b * DEG - gamma,
            (None, None, None) => options.alpha_deg * DEG,
        };
        let amb = ambient_at(ambient, options.runway_altitude_m + h[i])?;
        let point = FlightPoint {
            time_s: t[i],
            x_m: input.x_m[i],
            y_m: y[i],
            z_m: -h[i],
            altitude_m: h[i],
            body_psi_rad: psi_b,
            body_theta_rad: col(&input.body_theta_deg, i).map_or(gamma + alpha, |a| a * DEG),
            body_phi_rad: col(&input.body_phi_deg, i).map_or(0.0, |a| a * DEG),
            wind_psi_rad: col(&input.wind_psi_deg, i).map_or(0.0, |a| a * DEG),
            wind_theta_rad: col(&input.wind_theta_deg, i).map_or(-alpha, |a| a * DEG),
            wind_phi_rad: col(&input.wind_phi_deg, i).map_or(0.0, |a| a * DEG),
            speed_m_s: speed,
            flight_path_angle_rad: gamma,
            heading_rad: heading,
            alpha_rad: alpha,
            mach: speed / amb.sound_speed_m_s,
        };
        points.push(point);
        let s = Sample {
            time_s: t[i],
            speed_m_s: speed,
            power: col(&input.power_setting, i).unwrap_or(options.power_setting),
            flap_deg: col(&input.flap_deg, i).unwrap_or(options.flap_deg),
            gear_down: col(&input.gear_down, i).map_or(options.gear_down, |g| g >= 0.5),
            amb,
        };
        if i == 0 {
            rec.force(s);
        } else {
            rec.offer(s);
        }
    }
    let path = Trajectory {
        points,
        source: rec.finish(),
    };
    check_path_finite(&path)?;
    Ok(path)
}

// ---------------------------------------------------------------------------
// Deck module
// ---------------------------------------------------------------------------

/// UPA — User Path (not an ANOPP module: the deck form of "a LOAD of a user
/// flight path"). See the [module docs](self) for the columns, derived
/// quantities and parameters.
pub struct Upa;

/// UPA's own fields; [`UPA_FIELDS`] adds the source-update criteria.
const UPA_OWN_FIELDS: &[Field<UserPathOptions>] = &[
    field!(
        UserPathOptions,
        power_setting,
        ParamSpec::new(
            "power_setting",
            ParamKind::Real(Dim::None),
            ParamDefault::Real(100.0),
            "constant engine power setting Π where the path has no power_setting column",
        )
    ),
    field!(
        UserPathOptions,
        flap_deg,
        ParamSpec::new(
            "flap",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "constant flap setting δ_f where the path has no flap_deg column",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    field!(
        UserPathOptions,
        gear_down,
        flag,
        ParamSpec::new(
            "gear_down",
            ParamKind::Bool,
            ParamDefault::Bool(true),
            "constant landing-gear position (true down) where the path has no gear_down column",
        )
    ),
    field!(
        UserPathOptions,
        alpha_deg,
        ParamSpec::new(
            "alpha",
            ParamKind::Real(Dim::Angle),
            ParamDefault::Real(0.0),
            "constant angle of attack α where the path has no alpha_deg, wind_theta_deg or \
             body_theta_deg column",
        )
        .range(-90.0, 90.0, Severity::Error)
    ),
    field!(UserPathOptions, runway_altitude_m, RUNWAY_ALTITUDE),
];
pub(crate) const UPA_FIELDS: &[Field<UserPathOptions>] =
    &fill::join::<_, 8>(&[UPA_OWN_FIELDS, &source_update_fields::<_, 3>()]);

const UPA_PARAMS: &[ParamSpec] = &fill::specs::<UserPathOptions, 8>(UPA_FIELDS);

const UPA_INPUTS: &[TableSlot] = &[
    TableSlot::required(
        "path",
        "user_path",
        "the user's path (LOAD): time_s, x_m, altitude_m or z_m; optional y_m, speed_m_s, \
         flight_path_angle_deg, alpha_deg, body_psi/theta/phi_deg, wind_psi/theta/phi_deg, \
         power_setting, flap_deg, gear_down (1/0)",
    ),
    ATMOSPHERE_IN,
];

/// The columns UPA reads (others are ignored with a warning).
const KNOWN: &[&str] = &[
    schema::TIME_S,
    schema::X_M,
    schema::Y_M,
    schema::Z_M,
    schema::ALTITUDE_M,
    schema::SPEED_M_S,
    schema::FLIGHT_PATH_ANGLE_DEG,
    schema::ALPHA_DEG,
    schema::BODY_PSI_DEG,
    schema::BODY_THETA_DEG,
    schema::BODY_PHI_DEG,
    schema::WIND_PSI_DEG,
    schema::WIND_THETA_DEG,
    schema::WIND_PHI_DEG,
    schema::POWER_SETTING,
    schema::FLAP_DEG,
    schema::GEAR_DOWN,
];

/// Options from validated parameters (`zref`: runway altitude).
fn upa_options(p: &Params, zref: f64) -> Result<UserPathOptions> {
    let mut o = UserPathOptions {
        runway_altitude_m: zref,
        source_update: source_update(p, true)?,
        ..UserPathOptions::default()
    };
    fill::fill(p, UPA_FIELDS, &mut o)?;
    o.validate().map_err(|e| map_err(p, e))?;
    Ok(o)
}

fn map_err(p: &Params, e: TrajectoryError) -> Error {
    match &e {
        TrajectoryError::InvalidTable { reason, .. } => {
            Error::input(format!("{}: input `path`: {reason}", p.module))
        }
        _ => crate::modules::map_err(p, UPA_FIELDS, e),
    }
}

/// The user path of a table (columns as in the [module docs](self)).
pub fn user_path_input(t: &Table) -> Result<UserPathInput> {
    let origin = if t.origin.is_empty() {
        "input `path`".to_string()
    } else {
        format!("input `path` ({})", t.origin)
    };
    let need = |n: &str| -> Result<Vec<f64>> {
        if !t.has(n) {
            let names: Vec<String> = t.columns.iter().map(|c| c.name()).collect();
            return Err(Error::input(format!(
                "{origin}: no column `{n}`; UPA needs time_s, x_m and altitude_m (or z_m) \
                 (columns are: {})",
                names.join(", ")
            )));
        }
        Ok(t.real(n).map_err(|e| e.context(&origin))?.to_vec())
    };
    let opt = |n: &str| -> Result<Option<Vec<f64>>> {
        if t.has(n) {
            Ok(Some(t.real(n).map_err(|e| e.context(&origin))?.to_vec()))
        } else {
            Ok(None)
        }
    };
    let time_s = need(schema::TIME_S)?;
    let x_m = need(schema::X_M)?;
    let altitude_m = match (opt(schema::ALTITUDE_M)?, opt(schema::Z_M)?) {
        (Some(h), None) => h,
        (None, Some(z)) => z.iter().map(|v| -v).collect(),
        (Some(h), Some(z)) => {
            if let Some(i) = (0..h.len().min(z.len()))
                .find(|&i| (h[i] + z[i]).abs() > 1e-6 * h[i].abs().max(1.0))
            {
                return Err(Error::input(format!(
                    "{origin}: {}: altitude_m = {} and z_m = {} disagree (altitude = −z)",
                    t.row_label(i),
                    h[i],
                    z[i]
                )));
            }
            h
        }
        (None, None) => need(schema::ALTITUDE_M)?,
    };
    let input = UserPathInput {
        time_s,
        x_m,
        y_m: opt(schema::Y_M)?,
        altitude_m,
        speed_m_s: opt(schema::SPEED_M_S)?,
        flight_path_angle_deg: opt(schema::FLIGHT_PATH_ANGLE_DEG)?,
        alpha_deg: opt(schema::ALPHA_DEG)?,
        body_psi_deg: opt(schema::BODY_PSI_DEG)?,
        body_theta_deg: opt(schema::BODY_THETA_DEG)?,
        body_phi_deg: opt(schema::BODY_PHI_DEG)?,
        wind_psi_deg: opt(schema::WIND_PSI_DEG)?,
        wind_theta_deg: opt(schema::WIND_THETA_DEG)?,
        wind_phi_deg: opt(schema::WIND_PHI_DEG)?,
        power_setting: opt(schema::POWER_SETTING)?,
        flap_deg: opt(schema::FLAP_DEG)?,
        gear_down: opt(schema::GEAR_DOWN)?,
    };
    input
        .validate_with(&|i| t.row_label(i))
        .map_err(|e| match e {
            TrajectoryError::InvalidTable { reason, .. } => {
                Error::input(format!("{origin}: {reason}"))
            }
            other => Error::input(format!("{origin}: {other}")),
        })?;
    Ok(input)
}

impl Module for Upa {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "UPA",
            title: "User Path",
            section: "2.3-2.6",
            summary: "A user's flight path (input table `path`, default `user_path`, usually LOADed from CSV: \
             time_s, x_m, altitude_m or z_m; optional y_m, speed_m_s, flight_path_angle_deg, \
             alpha_deg, body_*_deg, wind_*_deg, power_setting, flap_deg, gear_down) turned into the \
             flight_path and source_variables tables SFO/JTO/JLD/FLI write. Speed from the positions \
             (second-order central differences) when absent, flight-path angle from the velocity \
             direction, heading atan2(ẏ, ẋ), body pitch γ + α and wind pitch −α when the Euler angles \
             are absent; Mach and ambient from the atmosphere at runway_altitude + height. \
             power_setting, flap, gear_down and alpha are constants for absent columns. \
             source_variables rows by the rule of the other modules (configuration change, \
             delta_power, delta_mach, ambient_update) at the input times. Not an ANOPP module.",
            params: UPA_PARAMS,
            inputs: UPA_INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        check_inputs(p, upa_options)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let atm = read_atmosphere(ctx)?;
        let zref = runway_altitude(p, &atm)?;
        let options = upa_options(p, zref)?;
        let table = ctx.input("path")?;
        let input = user_path_input(table).map_err(|e| e.context(&ctx.label))?;
        let mut warnings = Vec::new();
        for (key, column) in [
            ("power_setting", &input.power_setting),
            ("flap", &input.flap_deg),
            ("gear_down", &input.gear_down),
            ("alpha", &input.alpha_deg),
        ] {
            if column.is_some() && p.is_given(key) {
                warnings.push(format!(
                    "{}: the path has a column for it; the column is used",
                    p.where_(key)
                ));
            }
        }
        let ignored: Vec<String> = table
            .columns
            .iter()
            .map(|c| c.name())
            .filter(|n| !KNOWN.contains(&n.as_str()))
            .collect();
        if !ignored.is_empty() {
            warnings.push(format!(
                "input `path` ({}): columns not used by UPA: {}",
                table.origin,
                ignored.join(", ")
            ));
        }
        let path = user_path(&input, &options, &atm).map_err(|e| map_err(p, e))?;
        for w in warnings {
            ctx.warn(w);
        }
        warn_outside_atmosphere(ctx, &path, &atm, zref);
        output_path(ctx, &path)
    }
}
