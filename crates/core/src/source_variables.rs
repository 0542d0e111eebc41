//! The Source Variables Table (manual 2.3–2.6; the engine modules' "engine
//! variable table", chapter 4): the aircraft's configuration and the
//! ambient state at the aircraft at each source time. Its row,
//! [`SourceState`], is what the trajectory methods compute and write with
//! [`SourceState::table`]; [`SourceVariables`] is the table as the engine
//! and source-noise modules read it, with T∞ and p∞ completed.

use crate::constants::{GAMMA, M_AIR, R_BAR};
use crate::error::{Error, Result};
use crate::schema;
use crate::table::Table;
use crate::units::Dim;

/// Dry-air gas constant R = R̄/M, J/(kg K) (manual 2.1 Table II).
const R_AIR: f64 = R_BAR / M_AIR;

/// One row of the Source Variables Table: source time, flight Mach number,
/// engine power setting, flap setting, landing-gear position and the
/// ambient density, sound speed, viscosity and absolute humidity at the
/// aircraft. The row form a [`SourceVariables`] is read from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceState {
    /// Source time, s.
    pub time_s: f64,
    /// Flight Mach number.
    pub mach: f64,
    /// Engine power setting (units of the engine table; percent max thrust
    /// in the manual).
    pub power_setting: f64,
    /// Flap setting, deg.
    pub flap_deg: f64,
    /// Landing-gear position: 1 down, 0 up.
    pub gear_down: f64,
    /// Ambient density, kg/m³.
    pub density_kg_m3: f64,
    /// Ambient speed of sound, m/s.
    pub sound_speed_m_s: f64,
    /// Ambient dynamic viscosity, kg/(m·s).
    pub viscosity_kg_m_s: f64,
    /// Ambient absolute humidity, percent mole fraction.
    pub humidity_pct_mole: f64,
}

impl SourceState {
    /// The `source_variables` table of these rows: `time_s, mach,
    /// power_setting, flap_deg, gear_down, density_kg_m3,
    /// sound_speed_m_s, viscosity_kg_m_s, humidity_pct_mole`.
    pub fn table(rows: &[SourceState]) -> Table {
        let col = |name: &str, dim: Dim, f: fn(&SourceState) -> f64| {
            schema::real_column(name, dim, rows.iter().map(f).collect())
        };
        Table::new("")
            .with(col(schema::TIME_S, Dim::Time, |s| s.time_s))
            .with(col(schema::MACH, Dim::None, |s| s.mach))
            .with(col(schema::POWER_SETTING, Dim::None, |s| s.power_setting))
            .with(col(schema::FLAP_DEG, Dim::Angle, |s| s.flap_deg))
            .with(col(schema::GEAR_DOWN, Dim::None, |s| s.gear_down))
            .with(col(schema::DENSITY_KG_M3, Dim::Density, |s| {
                s.density_kg_m3
            }))
            .with(col(schema::SOUND_SPEED_M_S, Dim::Velocity, |s| {
                s.sound_speed_m_s
            }))
            .with(col(schema::VISCOSITY_KG_M_S, Dim::Viscosity, |s| {
                s.viscosity_kg_m_s
            }))
            .with(col(schema::HUMIDITY_PCT_MOLE, Dim::PercentMole, |s| {
                s.humidity_pct_mole
            }))
    }

    /// The rows of a table with every column [`SourceState::table`]
    /// writes (the source variables of a path to continue).
    pub fn rows_of(t: &Table) -> Result<Vec<SourceState>> {
        let s = |n: &str| t.real(n);
        let (time, mach, power, flap, gear) = (
            s(schema::TIME_S)?,
            s(schema::MACH)?,
            s(schema::POWER_SETTING)?,
            s(schema::FLAP_DEG)?,
            s(schema::GEAR_DOWN)?,
        );
        let (rho, c, mu, hum) = (
            s(schema::DENSITY_KG_M3)?,
            s(schema::SOUND_SPEED_M_S)?,
            s(schema::VISCOSITY_KG_M_S)?,
            s(schema::HUMIDITY_PCT_MOLE)?,
        );
        Ok((0..t.rows())
            .map(|i| SourceState {
                time_s: time[i],
                mach: mach[i],
                power_setting: power[i],
                flap_deg: flap[i],
                gear_down: gear[i],
                density_kg_m3: rho[i],
                sound_speed_m_s: c[i],
                viscosity_kg_m_s: mu[i],
                humidity_pct_mole: hum[i],
            })
            .collect())
    }
}

/// The names of the ambient columns a source-variables reading takes.
#[derive(Debug, Clone, Copy)]
pub struct AmbientColumns {
    pub mach: &'static str,
    pub density: &'static str,
    pub sound_speed: &'static str,
    pub temperature: &'static str,
    pub pressure: &'static str,
}

impl AmbientColumns {
    /// The source-variables table's own names.
    pub const TABLE: AmbientColumns = AmbientColumns {
        mach: schema::MACH,
        density: schema::DENSITY_KG_M3,
        sound_speed: schema::SOUND_SPEED_M_S,
        temperature: schema::TEMPERATURE_K,
        pressure: schema::PRESSURE_PA,
    };
    /// The "Ambient Conditions" an engine module writes beside its state
    /// (JNP, CNP, … outputs), read when no source-variables table is bound.
    pub const ENGINE_OUTPUT: AmbientColumns = AmbientColumns {
        mach: "aircraft_mach",
        density: "ambient_density_kg_m3",
        sound_speed: "ambient_sound_speed_m_s",
        temperature: "ambient_temperature_k",
        pressure: "ambient_pressure_pa",
    };
}

/// The source-variables table as the engine and source-noise modules read
/// it, by column, in SI: `time_s`, `mach` (M∞ ≥ 0), `density_kg_m3` and
/// `sound_speed_m_s` (> 0); optional `power_setting`, `humidity_pct_mole`
/// (else the reader's default), and `temperature_k` (T∞, else c∞²/(γR)) and `pressure_pa` (p∞, else
/// ρ∞RT∞), γ = 1.4, R = R̄/M (manual 2.1 Table II). Every value is finite.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SourceVariables {
    /// Where the rows come from, for messages.
    pub origin: String,
    /// Row labels ("line N") of the table the rows come from.
    labels: Vec<String>,
    pub time: Vec<f64>,
    pub mach: Vec<f64>,
    /// π, when the table has it.
    pub power: Option<Vec<f64>>,
    pub density: Vec<f64>,
    pub sound_speed: Vec<f64>,
    /// T∞, K.
    pub temperature: Vec<f64>,
    /// p∞, Pa.
    pub pressure: Vec<f64>,
    /// h_a, percent mole fraction: the column, or the default given to
    /// the reader.
    pub humidity: Vec<f64>,
}

impl SourceVariables {
    /// Read a source-variables table; `humidity` is h_a where it has no
    /// `humidity_pct_mole` column.
    pub fn read(t: &Table, humidity: f64) -> Result<SourceVariables> {
        Self::read_columns(t, AmbientColumns::TABLE, "", humidity)
    }

    /// Read the source times and ambient of `t` under the column names
    /// `names`; `hint` ends the message for missing columns.
    pub fn read_columns(
        t: &Table,
        names: AmbientColumns,
        hint: &str,
        humidity: f64,
    ) -> Result<SourceVariables> {
        let col = |name: &str, positive: bool| -> Result<Vec<f64>> {
            Ok(t.finite_real(name, positive)?.to_vec())
        };
        let opt = |name: &str, positive: bool| -> Result<Option<Vec<f64>>> {
            t.has(name).then(|| col(name, positive)).transpose()
        };
        if t.rows() == 0 {
            return Err(Error::input(format!(
                "{}: the table has no rows (source times)",
                t.origin
            )));
        }
        let missing: Vec<String> = [schema::TIME_S, names.mach, names.density, names.sound_speed]
            .into_iter()
            .filter(|n| !t.has(n))
            .map(|n| format!("`{n}`"))
            .collect();
        if !missing.is_empty() {
            return Err(Error::input(format!(
                "{}: no column {} for the source times and ambient (columns are: {}){hint}",
                t.origin,
                missing.join(", "),
                t.columns
                    .iter()
                    .map(|c| c.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let time = col(schema::TIME_S, false)?;
        let mach = col(names.mach, false)?;
        if let Some(i) = mach.iter().position(|m| *m < 0.0) {
            return Err(Error::input(format!(
                "{}: {}: `{}` = {}: must be >= 0",
                t.origin,
                t.row_label(i),
                names.mach,
                mach[i]
            )));
        }
        let power = opt(schema::POWER_SETTING, false)?;
        let density = col(names.density, true)?;
        let sound_speed = col(names.sound_speed, true)?;
        let temperature = match opt(names.temperature, true)? {
            Some(v) => v,
            None => sound_speed
                .iter()
                .map(|c| c * c / (GAMMA * R_AIR))
                .collect(),
        };
        let pressure = match opt(names.pressure, true)? {
            Some(v) => v,
            None => density
                .iter()
                .zip(&temperature)
                .map(|(r, t)| r * R_AIR * t)
                .collect(),
        };
        let humidity =
            opt(schema::HUMIDITY_PCT_MOLE, false)?.unwrap_or_else(|| vec![humidity; time.len()]);
        Ok(SourceVariables {
            origin: t.origin.clone(),
            labels: (0..t.rows()).map(|i| t.row_label(i)).collect(),
            time,
            mach,
            power,
            density,
            sound_speed,
            temperature,
            pressure,
            humidity,
        })
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// "line N" (or "row N") of source time `i` in its table.
    pub fn row_label(&self, i: usize) -> &str {
        &self.labels[i]
    }

    /// "table `x` line N (t = T s)" for messages.
    pub fn at(&self, i: usize) -> String {
        format!(
            "{} {} (t = {} s)",
            self.origin, self.labels[i], self.time[i]
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Column;

    fn rows() -> Vec<SourceState> {
        (0..3)
            .map(|i| SourceState {
                time_s: i as f64,
                mach: 0.2 + 0.01 * i as f64,
                power_setting: 90.0,
                flap_deg: 10.0,
                gear_down: 1.0,
                density_kg_m3: 1.225,
                sound_speed_m_s: 340.294,
                viscosity_kg_m_s: 1.789e-5,
                humidity_pct_mole: 1.0,
            })
            .collect()
    }

    /// The written table reads back row for row, and as the engine
    /// modules read it.
    #[test]
    fn table_round_trip() {
        let r = rows();
        let t = SourceState::table(&r);
        assert_eq!(SourceState::rows_of(&t).unwrap(), r);
        let sv = SourceVariables::read(&t, 0.0).unwrap();
        assert_eq!(sv.time, vec![0.0, 1.0, 2.0]);
        assert_eq!(sv.power, Some(vec![90.0; 3]));
        assert_eq!(sv.humidity, vec![1.0; 3]);
    }

    /// Sea level of NOTES 2.1 Table II: T = c²/(γR) = 288.15 K and
    /// p = ρRT = 101 325 Pa (the table's ρ and c are rounded).
    #[test]
    fn temperature_and_pressure_from_density_and_sound_speed() {
        let t = Table::new("sv")
            .with(Column::real("time", Dim::Time, vec![0.0]))
            .with(Column::real("mach", Dim::None, vec![0.0]))
            .with(Column::real("density", Dim::Density, vec![1.225]))
            .with(Column::real("sound_speed", Dim::Velocity, vec![340.294]));
        let sv = SourceVariables::read(&t, 0.5).unwrap();
        assert!(
            (sv.temperature[0] - 288.15).abs() < 1e-2,
            "{:?}",
            sv.temperature
        );
        assert!(
            (sv.pressure[0] - 101_325.0).abs() < 5.0,
            "{:?}",
            sv.pressure
        );
        assert_eq!(sv.power, None);
        assert_eq!(sv.humidity, vec![0.5]);
    }

    #[test]
    fn bad_tables_are_named() {
        let t = Table::new("sv")
            .with(Column::real("time", Dim::Time, vec![0.0, 1.0]))
            .with(Column::real("mach", Dim::None, vec![0.1, -0.1]));
        let e = SourceVariables::read(&t, 0.0).unwrap_err();
        assert!(
            e.message
                .contains("no column `density_kg_m3`, `sound_speed_m_s`"),
            "{}",
            e.message
        );
        let t = t
            .with(Column::real("density", Dim::Density, vec![1.2, 1.2]))
            .with(Column::real("sound_speed", Dim::Velocity, vec![340.0, 0.0]));
        let e = SourceVariables::read(&t, 0.0).unwrap_err();
        assert!(e.message.contains("row 2: `mach` = -0.1"), "{}", e.message);
        let e = SourceVariables::read(&Table::new("empty"), 0.0).unwrap_err();
        assert!(e.message.contains("no rows"), "{}", e.message);
    }
}
