//! The flight path (manual 2.2–2.6): its table's row, [`FlightPoint`],
//! which the trajectory methods (SFO/JTO/JLD/FLI/UPA) compute and write
//! with [`FlightPoint::table`]; the path as GEO (manual 2.2) and FPT read
//! it, [`FlightPath`]; and the checks of a flight-path table made where the
//! path enters the data base (produced, or LOADed), so that a bad path is
//! reported with its row and time in the deck's units before anything is
//! propagated, not deep inside PRO.
//!
//! The path's frame is GEO's (manual 2.2): z positive down from the ground
//! plane, so the ground is z = 0 (altitude 0); a point with altitude below
//! −1 mm is under the ground. Time must increase strictly.

use crate::csvio::format_number_digits;
use crate::error::{Error, Result};
use crate::schema;
use crate::table::Table;
use crate::units::{Dim, UnitSystem};

/// One row of the flight-path table: the aircraft's state at one time as
/// a trajectory method computes it (the row form a [`FlightPath`] is read
/// from). Besides GEO's columns it carries the flight kinematics the
/// trajectory writes (speed, flight-path angle, Mach number) and the
/// heading and angle of attack the methods work in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightPoint {
    /// Flight time, s.
    pub time_s: f64,
    /// Longitudinal position (along the runway, direction of flight), m.
    pub x_m: f64,
    /// Lateral position (positive to the right), m.
    pub y_m: f64,
    /// Vertical position, positive down, m (z = −altitude).
    pub z_m: f64,
    /// Height above the runway, m (= −z).
    pub altitude_m: f64,
    /// Body-axis Euler angle ψ_b (heading), rad.
    pub body_psi_rad: f64,
    /// Body-axis Euler angle θ_b (pitch), rad.
    pub body_theta_rad: f64,
    /// Body-axis Euler angle φ_b (bank), rad.
    pub body_phi_rad: f64,
    /// Wind-axis Euler angle relative to the body ψ_wb (= 0, no sideslip), rad.
    pub wind_psi_rad: f64,
    /// Wind-axis Euler angle relative to the body θ_wb (= −α), rad.
    pub wind_theta_rad: f64,
    /// Wind-axis Euler angle relative to the body φ_wb (= 0), rad.
    pub wind_phi_rad: f64,
    /// Airspeed (= ground speed, still air), m/s.
    pub speed_m_s: f64,
    /// Flight-path (climb) angle θ_w, positive climbing, rad.
    pub flight_path_angle_rad: f64,
    /// Flight-path heading ψ_w, rad (0 along +x, positive towards +y).
    pub heading_rad: f64,
    /// Angle of attack α, rad.
    pub alpha_rad: f64,
    /// Flight Mach number V/c.
    pub mach: f64,
}

impl FlightPoint {
    /// The `flight_path` table of these rows: `time_s, x_m, y_m, z_m,
    /// altitude_m`, the body and wind-axis Euler angles in degrees,
    /// `speed_m_s, flight_path_angle_deg, mach`.
    pub fn table(points: &[FlightPoint]) -> Table {
        let col = |name: &str, dim: Dim, f: fn(&FlightPoint) -> f64| {
            schema::real_column(name, dim, points.iter().map(f).collect())
        };
        let deg = |name: &str, f: fn(&FlightPoint) -> f64| {
            schema::real_column(
                name,
                Dim::Angle,
                points.iter().map(|p| f(p).to_degrees()).collect(),
            )
        };
        Table::new("")
            .with(col(schema::TIME_S, Dim::Time, |p| p.time_s))
            .with(col(schema::X_M, Dim::Length, |p| p.x_m))
            .with(col(schema::Y_M, Dim::Length, |p| p.y_m))
            .with(col(schema::Z_M, Dim::Length, |p| p.z_m))
            .with(col(schema::ALTITUDE_M, Dim::Length, |p| p.altitude_m))
            .with(deg(schema::BODY_PSI_DEG, |p| p.body_psi_rad))
            .with(deg(schema::BODY_THETA_DEG, |p| p.body_theta_rad))
            .with(deg(schema::BODY_PHI_DEG, |p| p.body_phi_rad))
            .with(deg(schema::WIND_PSI_DEG, |p| p.wind_psi_rad))
            .with(deg(schema::WIND_THETA_DEG, |p| p.wind_theta_rad))
            .with(deg(schema::WIND_PHI_DEG, |p| p.wind_phi_rad))
            .with(col(schema::SPEED_M_S, Dim::Velocity, |p| p.speed_m_s))
            .with(deg(schema::FLIGHT_PATH_ANGLE_DEG, |p| {
                p.flight_path_angle_rad
            }))
            .with(col(schema::MACH, Dim::None, |p| p.mach))
    }

    /// The rows of a table with every column [`FlightPoint::table`]
    /// writes (a path to continue): heading is taken as ψ_b and α as −θ_wb.
    pub fn rows_of(t: &Table) -> Result<Vec<FlightPoint>> {
        let f = |n: &str| t.real(n);
        let (time, x, y, z, h) = (
            f(schema::TIME_S)?,
            f(schema::X_M)?,
            f(schema::Y_M)?,
            f(schema::Z_M)?,
            f(schema::ALTITUDE_M)?,
        );
        let (bpsi, bth, bphi) = (
            f(schema::BODY_PSI_DEG)?,
            f(schema::BODY_THETA_DEG)?,
            f(schema::BODY_PHI_DEG)?,
        );
        let (wpsi, wth, wphi) = (
            f(schema::WIND_PSI_DEG)?,
            f(schema::WIND_THETA_DEG)?,
            f(schema::WIND_PHI_DEG)?,
        );
        let (v, gam, mach) = (
            f(schema::SPEED_M_S)?,
            f(schema::FLIGHT_PATH_ANGLE_DEG)?,
            f(schema::MACH)?,
        );
        Ok((0..t.rows())
            .map(|i| FlightPoint {
                time_s: time[i],
                x_m: x[i],
                y_m: y[i],
                z_m: z[i],
                altitude_m: h[i],
                body_psi_rad: bpsi[i].to_radians(),
                body_theta_rad: bth[i].to_radians(),
                body_phi_rad: bphi[i].to_radians(),
                wind_psi_rad: wpsi[i].to_radians(),
                wind_theta_rad: wth[i].to_radians(),
                wind_phi_rad: wphi[i].to_radians(),
                speed_m_s: v[i],
                flight_path_angle_rad: gam[i].to_radians(),
                heading_rad: bpsi[i].to_radians(),
                alpha_rad: -wth[i].to_radians(),
                mach: mach[i],
            })
            .collect())
    }
}

/// The flight path as GEO and FPT use it: time and position (flight axes,
/// z down) and the orientation of body and wind axes, interpolated
/// linearly in time. Read from a flight-path table by
/// [`FlightPath::from_table`], which fills what a LOADed path leaves out
/// (y, attitude); the columns of [`FlightPoint`] it does not need are
/// not kept.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightPath {
    pub time_s: Vec<f64>,
    pub pos: Vec<[f64; 3]>,
    /// Body Euler angles (ψ, θ, φ), rad.
    pub body: Vec<[f64; 3]>,
    /// Wind-axis Euler angles relative to the body, rad.
    pub wind: Vec<[f64; 3]>,
}

impl FlightPath {
    /// The path of a flight-path table: `time_s`, `x_m`, `z_m` or
    /// `altitude_m`; optional `y_m` (else 0), body and wind-axis Euler
    /// angles in degrees (else 0), or `alpha_deg` and
    /// `flight_path_angle_deg` for the pitch (θ_b = γ + α, θ_wb = −α).
    pub fn from_table(t: &Table) -> Result<FlightPath> {
        let time = t.real(schema::TIME_S)?.to_vec();
        let n = time.len();
        if n < 2 {
            return Err(Error::input(format!(
                "{}: a flight path needs at least two rows",
                t.origin
            )));
        }
        if let Some(i) = time.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(Error::input(format!(
                "{}: time_s must increase strictly ({} at {})",
                t.origin,
                time[i + 1],
                t.row_label(i + 1)
            )));
        }
        let x = t.real(schema::X_M)?;
        let y = if t.has(schema::Y_M) {
            t.real(schema::Y_M)?.to_vec()
        } else {
            vec![0.0; n]
        };
        let z: Vec<f64> = if t.has(schema::Z_M) {
            t.real(schema::Z_M)?.to_vec()
        } else if t.has(schema::ALTITUDE_M) {
            t.real(schema::ALTITUDE_M)?.iter().map(|h| -h).collect()
        } else {
            return Err(Error::input(format!(
                "{}: the flight path needs z_m or altitude_m",
                t.origin
            )));
        };
        let col = |name: &str| -> Result<Vec<f64>> {
            Ok(if t.has(name) {
                t.real(name)?.iter().map(|d| d.to_radians()).collect()
            } else {
                vec![0.0; n]
            })
        };
        let (bpsi, bphi, wpsi, wphi) = (
            col(schema::BODY_PSI_DEG)?,
            col(schema::BODY_PHI_DEG)?,
            col(schema::WIND_PSI_DEG)?,
            col(schema::WIND_PHI_DEG)?,
        );
        let (btheta, wtheta) = if t.has(schema::BODY_THETA_DEG) {
            (col(schema::BODY_THETA_DEG)?, col(schema::WIND_THETA_DEG)?)
        } else if t.has(schema::ALPHA_DEG) && t.has(schema::FLIGHT_PATH_ANGLE_DEG) {
            let a = col(schema::ALPHA_DEG)?;
            let g = col(schema::FLIGHT_PATH_ANGLE_DEG)?;
            (
                (0..n).map(|i| g[i] + a[i]).collect(),
                a.iter().map(|a| -a).collect(),
            )
        } else {
            (vec![0.0; n], col(schema::WIND_THETA_DEG)?)
        };
        Ok(FlightPath {
            time_s: time,
            pos: (0..n).map(|i| [x[i], y[i], z[i]]).collect(),
            body: (0..n).map(|i| [bpsi[i], btheta[i], bphi[i]]).collect(),
            wind: (0..n).map(|i| [wpsi[i], wtheta[i], wphi[i]]).collect(),
        })
    }

    /// Position and orientations at time t (linear, held at the ends).
    pub fn at(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        self.at_near(t, &std::cell::Cell::new(0))
    }

    /// [`FlightPath::at`] trying the row of the previous lookup first
    /// (`row`, updated): the same numbers, without a search when t stays in
    /// that interval.
    pub fn at_near(&self, t: f64, row: &std::cell::Cell<usize>) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (i, w) = crate::grid::bracket_near(&self.time_s, t, row.get());
        row.set(i);
        let lerp = |a: &[f64; 3], b: &[f64; 3]| [0, 1, 2].map(|k| a[k] + w * (b[k] - a[k]));
        (
            lerp(&self.pos[i], &self.pos[i + 1]),
            lerp(&self.body[i], &self.body[i + 1]),
            lerp(&self.wind[i], &self.wind[i + 1]),
        )
    }
}

/// Tolerance below the ground plane (m): rounding of a path on the runway.
const GROUND_TOLERANCE_M: f64 = 1e-3;

/// Check a flight-path table: `time_s`, `x_m` and `z_m` or `altitude_m`
/// numeric, at least two rows, time strictly increasing, no point below
/// the ground. Messages name the table, the row (file line when LOADed)
/// and the time and height in `units`.
pub fn check_flight_path(t: &Table, units: UnitSystem) -> Result<()> {
    let show = |dim: Dim, v: f64| {
        format!(
            "{} {}",
            format_number_digits(dim.from_si(v, units), Some(6)),
            dim.suffix(units)
        )
    };
    let time = t.real(schema::TIME_S)?;
    t.real(schema::X_M)?;
    if time.len() < 2 {
        return Err(Error::input(format!(
            "{}: a flight path needs at least two rows, found {}",
            t.origin,
            time.len()
        )));
    }
    if let Some(i) = time.windows(2).position(|w| !(w[1] > w[0])) {
        return Err(Error::input(format!(
            "{}: time_s must increase strictly: {} at {} follows {}",
            t.origin,
            show(Dim::Time, time[i + 1]),
            t.row_label(i + 1),
            show(Dim::Time, time[i])
        )));
    }
    let altitude: Vec<f64> = if t.has(schema::Z_M) {
        t.real(schema::Z_M)?.iter().map(|z| -z).collect()
    } else if t.has(schema::ALTITUDE_M) {
        t.real(schema::ALTITUDE_M)?.to_vec()
    } else {
        return Err(Error::input(format!(
            "{}: a flight path needs a z_m or altitude_m column",
            t.origin
        )));
    };
    let below: Vec<usize> = (0..altitude.len())
        .filter(|&i| altitude[i] < -GROUND_TOLERANCE_M)
        .collect();
    if let Some(&i) = below.first() {
        let lowest = below
            .iter()
            .copied()
            .min_by(|&a, &b| altitude[a].total_cmp(&altitude[b]))
            .unwrap_or(i);
        return Err(Error::input(format!(
            "{}: the flight path is below the ground at {} of {} rows, first at {} (time {}, altitude {}), lowest {} at time {}",
            t.origin,
            below.len(),
            altitude.len(),
            t.row_label(i),
            show(Dim::Time, time[i]),
            show(Dim::Length, altitude[i]),
            show(Dim::Length, altitude[lowest]),
            show(Dim::Time, time[lowest]),
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Column;

    fn path(alt: Vec<f64>) -> Table {
        let n = alt.len();
        Table::new("p.csv")
            .with(Column::real(
                "time",
                Dim::Time,
                (0..n).map(|i| i as f64).collect(),
            ))
            .with(Column::real("x", Dim::Length, vec![0.0; n]))
            .with(Column::real("altitude", Dim::Length, alt))
    }

    #[test]
    fn below_ground_names_row_time_and_deck_units() {
        check_flight_path(&path(vec![0.0, 10.0, -0.0005]), UnitSystem::Si).unwrap();
        let mut t = path(vec![0.0, -3.048, -30.48]);
        t.row_lines = Some(vec![2, 3, 4]);
        let e = check_flight_path(&t, UnitSystem::Us).unwrap_err();
        assert!(
            e.message.contains("2 of 3 rows")
                && e.message.contains("line 3 (time 1 s, altitude -10 ft)")
                && e.message.contains("lowest -100 ft at time 2 s"),
            "{}",
            e.message
        );
    }

    /// GEO's reading (manual 2.2): altitude is −z, α and γ give body pitch
    /// γ + α and wind pitch −α, and the path is linear between rows and
    /// held beyond them.
    #[test]
    fn reader_derives_pitch_and_interpolates_linearly() {
        let t = path(vec![100.0, 200.0])
            .with(Column::real("alpha", Dim::Angle, vec![4.0, 6.0]))
            .with(Column::real(
                "flight_path_angle",
                Dim::Angle,
                vec![3.0, 3.0],
            ));
        let p = FlightPath::from_table(&t).unwrap();
        assert_eq!(p.pos, vec![[0.0, 0.0, -100.0], [0.0, 0.0, -200.0]]);
        assert_eq!(p.body[0][1], 7f64.to_radians());
        assert_eq!(p.wind[1][1], -6f64.to_radians());
        let (pos, body, _) = p.at(0.25);
        assert_eq!(pos[2], -125.0);
        assert!((body[1] - 7.5f64.to_radians()).abs() < 1e-15);
        assert_eq!(p.at(5.0).0[2], -200.0);
        assert_eq!(p.at(-1.0).0[2], -100.0);
    }

    /// The table the trajectory methods write reads back row for row (the
    /// angles to within the degree round trip) and, as GEO reads it, with
    /// the same positions and attitudes.
    #[test]
    fn written_table_reads_back() {
        let pt = |t: f64, x: f64, h: f64, a: f64| FlightPoint {
            time_s: t,
            x_m: x,
            y_m: 5.0,
            z_m: -h,
            altitude_m: h,
            body_psi_rad: 0.1,
            body_theta_rad: 0.05 + a,
            body_phi_rad: 0.2,
            wind_psi_rad: 0.0,
            wind_theta_rad: -a,
            wind_phi_rad: 0.0,
            speed_m_s: 80.0,
            flight_path_angle_rad: 0.05,
            heading_rad: 0.1,
            alpha_rad: a,
            mach: 80.0 / 340.294,
        };
        let points = [pt(0.0, 0.0, 0.0, 0.1), pt(1.0, 80.0, 4.0, 0.12)];
        let t = FlightPoint::table(&points);
        let back = FlightPoint::rows_of(&t).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * (1.0 + b.abs());
        for (b, p) in back.iter().zip(&points) {
            assert_eq!((b.time_s, b.x_m, b.z_m), (p.time_s, p.x_m, p.z_m));
            assert_eq!(
                (b.altitude_m, b.speed_m_s, b.mach),
                (p.altitude_m, p.speed_m_s, p.mach)
            );
            for (u, v) in [
                (b.body_theta_rad, p.body_theta_rad),
                (b.alpha_rad, p.alpha_rad),
                (b.heading_rad, p.heading_rad),
                (b.flight_path_angle_rad, p.flight_path_angle_rad),
            ] {
                assert!(close(u, v), "{u} {v}");
            }
        }
        let path = FlightPath::from_table(&t).unwrap();
        assert_eq!(path.time_s, vec![0.0, 1.0]);
        assert_eq!(path.pos[1], [80.0, 5.0, -4.0]);
        assert!(close(path.body[1][1], 0.17) && close(path.wind[1][1], -0.12));
        assert!(close(path.body[0][2], 0.2));
    }

    #[test]
    fn time_must_increase() {
        let mut t = path(vec![0.0, 1.0, 2.0]);
        t.columns[0] = Column::real("time", Dim::Time, vec![0.0, 1.0, 1.0]);
        let e = check_flight_path(&t, UnitSystem::Si).unwrap_err();
        assert!(e.message.contains("row 3"), "{}", e.message);
    }
}
