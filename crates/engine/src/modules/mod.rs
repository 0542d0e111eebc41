//! Deck modules FNP, CNP, TNP, JNP and ANP (manual chapter 4) and what they
//! share: reading the source-variables table (the manual's "engine
//! variable table") and interpolating engine-state tables at its source
//! times.
//!
//! # Source variables (input role `source_variables`)
//!
//! One row per source time: `time_s`, `mach` (aircraft Mach number M_inf),
//! `power_setting` (π; not needed by ANP), `density_kg_m3` (ρ_inf),
//! `sound_speed_m_s` (c_inf); optional `temperature_k` (T_inf, else
//! c_inf²/(1.4 R)), `pressure_pa` (p_inf, else ρ_inf R T_inf),
//! `humidity_pct_mole` (h_a, else the module's `humidity`),
//! `viscosity_kg_m_s`, `flap_deg`, `gear_down` (ANP). R = R̄/M =
//! 287.0531 J/(kg K) is the dry-air gas constant.
//!
//! All normalisations use T_inf and p_inf of the source time, with the
//! reference density p_inf/(R T_inf) and speed of sound √(1.4 R T_inf);
//! these equal the `density_kg_m3` and `sound_speed_m_s` columns when the
//! table is consistent (always so when `temperature_k`/`pressure_pa` are
//! absent). The ambient columns written out echo the input columns.
//! The table is read by `anopp_core`'s [`SourceVariables`], the one reader
//! the source-noise modules use too; `Referred` adds the references of
//! the referred engine variables.
//!
//! # Engine-state tables
//!
//! Long form, one row per grid point: `power_setting, mach, <state
//! columns>` (a full grid, bilinear interpolation, [`anopp_core::Grid`]);
//! without a `mach` column the state depends on π only; a table keyed by
//! `time_s` alone (no `power_setting`) is interpolated in source time
//! instead (engine state already computed along the flight path). Outside
//! the table the values are held at its edge (ANOPP table look-up) and a
//! warning says how many source times were outside.
//!
//! Each state quantity is given either dimensional, with its SI or U.S.
//! unit in the column name (`entrance_total_temperature_k`, `…_r`;
//! converted by LOAD), or dimensionless as in the manual with the suffix
//! `_star` (`entrance_total_temperature_star`, re T_inf). Dimensionless
//! values are taken as referred to the ambient of each source time (the
//! manual's convention); dimensional values are used as they are.
//!
//! | quantity | dimensional | dimensionless (`_star`) re |
//! |---|---|---|
//! | mass flow | `_kg_s` | A_e p_inf/√(R T_inf) |
//! | rotational speed | `_hz` (rev/s) | √(R T_inf)/D |
//! | total temperature | `_k` | T_inf |
//! | total pressure | `_pa` | p_inf |
//! | area | `_m2` | A_e |
//! | fuel-to-air ratio | (none) | — |

pub mod anp;
pub mod cnp;
pub mod fnp;
pub mod gas;
pub mod jnp;
pub mod tnp;

use anopp_core::module::{Context, ParamDefault, ParamKind, ParamSpec, Severity, TableSlot};
use anopp_core::schema;
use anopp_core::source_variables::AmbientColumns;
use anopp_core::{Column, Dim, Error, Grid, Result, SourceVariables, Table};

use crate::error::ThermoError;
use crate::thermo::R_AIR;

/// Ambient γ_inf of the referred variables.
pub(crate) const GAMMA_INF: f64 = 1.4;

/// The `reference_area` parameter (A_e, manual 4.4 Table I).
pub(crate) const REFERENCE_AREA: ParamSpec = ParamSpec::reference_area(
    "engine reference area A_e, the area dimensionless mass flows and areas are referred to (manual 4.4 Table I: 0.01 … 10 m², default π/4)",
);

/// The `humidity` parameter, used when the source variables have no
/// `humidity_pct_mole` column.
pub(crate) const HUMIDITY: ParamSpec = ParamSpec::new(
    "humidity",
    ParamKind::Real(Dim::PercentMole),
    ParamDefault::Real(0.0),
    "absolute humidity h_a when `source_variables` has no humidity_pct_mole column (the manual: may be neglected)",
)
.range(0.0, 10.0, Severity::Error);

/// The `source_variables` input slot.
pub(crate) const SOURCE_VARIABLES: TableSlot = TableSlot::required(
    "source_variables",
    "source_variables",
    "engine variable table: time_s, mach, power_setting, density_kg_m3, sound_speed_m_s [, temperature_k, pressure_pa, humidity_pct_mole]",
);

/// The references of the referred engine variables at each source time
/// (T∞ and p∞ of the source variables, `anopp_core`'s one reader).
pub(crate) trait Referred {
    fn mass_flow_ref(&self, i: usize, area: f64) -> f64;
    fn speed_ref(&self, i: usize, diameter: f64) -> f64;
    fn c_ref(&self, i: usize) -> f64;
    fn rho_ref(&self, i: usize) -> f64;
    fn ambient_columns(&self, out: &mut Table);
}

impl Referred for SourceVariables {
    /// A_e p_inf/√(R T_inf): the reference of the dimensionless mass flow
    /// of the engine-state tables.
    fn mass_flow_ref(&self, i: usize, area: f64) -> f64 {
        area * self.pressure[i] / (R_AIR * self.temperature[i]).sqrt()
    }

    /// √(R T_inf)/D: reference of the dimensionless rotational speed.
    fn speed_ref(&self, i: usize, diameter: f64) -> f64 {
        (R_AIR * self.temperature[i]).sqrt() / diameter
    }

    /// Reference speed of sound √(1.4 R T_inf).
    fn c_ref(&self, i: usize) -> f64 {
        (GAMMA_INF * R_AIR * self.temperature[i]).sqrt()
    }

    /// Reference density p_inf/(R T_inf).
    fn rho_ref(&self, i: usize) -> f64 {
        self.pressure[i] / (R_AIR * self.temperature[i])
    }

    /// The manual's "Ambient Conditions": aircraft_mach,
    /// ambient_sound_speed_m_s, ambient_density_kg_m3.
    fn ambient_columns(&self, out: &mut Table) {
        let names = AmbientColumns::ENGINE_OUTPUT;
        out.push(schema::real_column(
            names.mach,
            Dim::None,
            self.mach.clone(),
        ));
        out.push(schema::real_column(
            names.sound_speed,
            Dim::Velocity,
            self.sound_speed.clone(),
        ));
        out.push(schema::real_column(
            names.density,
            Dim::Density,
            self.density.clone(),
        ));
    }
}

/// The axes an engine-state table is keyed by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axes {
    PowerMach,
    Power,
    Time,
}

/// `check_input` of CNP, FNP, JNP and TNP: `source_variables` as `run`
/// reads it (with `humidity`), and the state table bound to `state_role`
/// by the module's own reader `read`.
pub(crate) fn check_state_input<T>(
    role: &str,
    t: &Table,
    humidity: f64,
    state_role: &str,
    read: impl FnOnce(&EngineState) -> Result<T>,
) -> Result<()> {
    match role {
        "source_variables" => SourceVariables::read(t, humidity).map(|_| ()),
        r if r == state_role => read(&EngineState::new(t)?).map(|_| ()),
        _ => Ok(()),
    }
}

/// The inputs of CNP, FNP, JNP and TNP: the source variables (with
/// `humidity`) and the state table bound to `state_role`.
pub(crate) fn read_state_inputs<'a>(
    ctx: &Context<'a>,
    humidity: f64,
    state_role: &str,
) -> Result<(SourceVariables, EngineState<'a>)> {
    let sv = SourceVariables::read(ctx.input("source_variables")?, humidity)?;
    let st = EngineState::new(ctx.input(state_role)?)?;
    Ok((sv, st))
}

/// An engine-state table: columns interpolated at the source times.
pub(crate) struct EngineState<'a> {
    table: &'a Table,
    axes: Axes,
}

/// One interpolated quantity of an engine-state table.
pub(crate) struct Quantity {
    grid: Grid,
    /// Given with a unit (used as is) rather than `_star`.
    pub dimensional: bool,
}

impl Quantity {
    /// The value at source time `i`, in SI: a `_star` value is multiplied by
    /// `reference`.
    pub fn si(&self, x: &[f64], reference: f64) -> f64 {
        let v = self.grid.at_clamped(x);
        if self.dimensional {
            v
        } else {
            v * reference
        }
    }
}

impl<'a> EngineState<'a> {
    pub fn new(table: &'a Table) -> Result<Self> {
        let axes = if table.has(schema::POWER_SETTING) {
            if table.has(schema::MACH) {
                Axes::PowerMach
            } else {
                Axes::Power
            }
        } else if table.has(schema::TIME_S) {
            Axes::Time
        } else {
            return Err(Error::input(format!(
                "{}: an engine-state table needs a `power_setting` column (with `mach`, or alone) or a `time_s` column",
                table.origin
            )));
        };
        if table.rows() == 0 {
            return Err(Error::input(format!(
                "{}: the engine-state table has no rows",
                table.origin
            )));
        }
        Ok(EngineState { table, axes })
    }

    fn axis_names(&self) -> &'static [&'static str] {
        match self.axes {
            Axes::PowerMach => &[schema::POWER_SETTING, schema::MACH],
            Axes::Power => &[schema::POWER_SETTING],
            Axes::Time => &[schema::TIME_S],
        }
    }

    /// Interpolation coordinates of source time `i`.
    pub fn coords(&self, sv: &SourceVariables, i: usize) -> Result<Vec<f64>> {
        let power = |i: usize| -> Result<f64> {
            match &sv.power {
                Some(p) => Ok(p[i]),
                None => Err(Error::input(format!(
                    "{}: no column `power_setting`, which the engine-state table {} is keyed by",
                    sv.origin, self.table.origin
                ))),
            }
        };
        Ok(match self.axes {
            Axes::PowerMach => vec![power(i)?, sv.mach[i]],
            Axes::Power => vec![power(i)?],
            Axes::Time => vec![sv.time[i]],
        })
    }

    fn grid(&self, column: &str) -> Result<Grid> {
        let v = self.table.real(column)?;
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::input(format!(
                "{}: {}: `{column}` = {}: must be finite",
                self.table.origin,
                self.table.row_label(i),
                v[i]
            )));
        }
        Grid::from_long(self.table, self.axis_names(), column)
    }

    /// Quantity `base` given as `base_<SI suffix of dim>` (dimensional) or
    /// `base_star`; for `Dim::None` as `base`. None when absent.
    pub fn quantity(&self, base: &str, dim: Dim) -> Result<Option<Quantity>> {
        let candidates: Vec<(String, bool)> = if dim == Dim::None {
            vec![(base.to_string(), true)]
        } else {
            vec![
                (
                    anopp_core::units::column_name(base, dim, anopp_core::UnitSystem::Si),
                    true,
                ),
                (format!("{base}_star"), false),
            ]
        };
        let found: Vec<&(String, bool)> = candidates
            .iter()
            .filter(|(c, _)| self.table.has(c))
            .collect();
        match found.as_slice() {
            [] => Ok(None),
            [(c, d)] => Ok(Some(Quantity {
                grid: self.grid(c)?,
                dimensional: *d,
            })),
            _ => Err(Error::input(format!(
                "{}: both `{}` and `{}` given; give one",
                self.table.origin, found[0].0, found[1].0
            ))),
        }
    }

    /// As [`Self::quantity`], but required.
    pub fn require(&self, base: &str, dim: Dim) -> Result<Quantity> {
        self.quantity(base, dim)?.ok_or_else(|| {
            let want = if dim == Dim::None {
                format!("`{base}`")
            } else {
                format!(
                    "`{}` or `{base}_star`",
                    anopp_core::units::column_name(base, dim, anopp_core::UnitSystem::Si)
                )
            };
            Error::input(format!(
                "{}: no column {want} (columns are: {})",
                self.table.origin,
                self.table
                    .columns
                    .iter()
                    .map(Column::name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
    }

    /// A warning when source times fall outside the table (values held at
    /// the edge), or None.
    pub fn range_warning(&self, sv: &SourceVariables) -> Result<Option<String>> {
        let names = self.axis_names();
        let mut ranges = Vec::new();
        for n in names {
            let v = self.table.real(n)?;
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            ranges.push((lo, hi));
        }
        let mut outside = 0usize;
        for i in 0..sv.len() {
            let x = self.coords(sv, i)?;
            if x.iter()
                .zip(&ranges)
                .any(|(x, (lo, hi))| *x < lo - 1e-12 * lo.abs() || *x > hi + 1e-12 * hi.abs())
            {
                outside += 1;
            }
        }
        Ok((outside > 0).then(|| {
            format!(
                "{outside} of {} source times lie outside the engine-state table {} ({}); values held at its edge",
                sv.len(),
                self.table.origin,
                names
                    .iter()
                    .zip(&ranges)
                    .map(|(n, (lo, hi))| format!("{n} {lo} … {hi}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }))
    }
}

/// A physics error at a source time, as an input error naming the row.
pub(crate) fn at_row(code: &str, sv: &SourceVariables, i: usize, e: ThermoError) -> Error {
    Error::input(format!("{code} at {}: {e}", sv.at(i)))
}

/// Fail on a non-finite value before it reaches a table.
pub(crate) fn finite(
    code: &str,
    what: &str,
    sv: &SourceVariables,
    i: usize,
    x: f64,
) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::run(format!(
            "{code} at {}: {what} came out as {x}",
            sv.at(i)
        )))
    }
}

/// Output columns filled row by row.
pub(crate) struct Columns {
    spec: Vec<(String, Dim)>,
    data: Vec<Vec<f64>>,
}

impl Columns {
    pub fn new(spec: &[(&str, Dim)]) -> Self {
        Columns {
            spec: spec.iter().map(|(n, d)| (n.to_string(), *d)).collect(),
            data: vec![Vec::new(); spec.len()],
        }
    }

    /// Append one row (values in SI, in the order of `spec`), refusing
    /// non-finite values.
    pub fn push(&mut self, code: &str, sv: &SourceVariables, i: usize, row: &[f64]) -> Result<()> {
        if row.len() != self.spec.len() {
            return Err(Error::run(format!(
                "{code}: internal error: {} values for {} columns",
                row.len(),
                self.spec.len()
            )));
        }
        for (k, &x) in row.iter().enumerate() {
            self.data[k].push(finite(code, &self.spec[k].0, sv, i, x)?);
        }
        Ok(())
    }

    /// Append one row of a table that is not by source time (GAS, FLO),
    /// values in the order of `spec`.
    pub fn push_row(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.spec.len());
        for (c, &x) in self.data.iter_mut().zip(row) {
            c.push(x);
        }
    }

    /// The table: `time_s`, these columns, then the ambient conditions.
    pub fn into_table(self, sv: &SourceVariables) -> Table {
        let mut t = Table::new("").with(Column::real("time", Dim::Time, sv.time.clone()));
        self.append_to(&mut t);
        sv.ambient_columns(&mut t);
        t
    }

    /// The table of these columns alone (rows by [`Columns::push_row`]).
    pub fn table(self) -> Table {
        let mut t = Table::new("");
        self.append_to(&mut t);
        t
    }

    fn append_to(self, t: &mut Table) {
        for ((name, dim), v) in self.spec.into_iter().zip(self.data) {
            t.push(Column::real(&name, dim, v));
        }
    }
}
