//! Deck modules of the source-noise methods (manual chapter 8), one file
//! per module code, as in `crates/engine`.
//!
//! # Source times, ambient and engine state (SGLJET, SHKJET, GECOR)
//!
//! The engine modules read a parameter table keyed by `time_s`: the output
//! of JNP or CNP (manual 4.2, 4.4), or an engine state LOADed along the
//! flight path. Each quantity is given dimensionless as in the manual
//! (`<name>_star`) or dimensional with its unit (`<name>_k`, `_m_s`, …,
//! converted by LOAD); when both are present (JNP and CNP write both) the
//! `_star` column is used.
//!
//! The ambient state at each source time comes from an optional
//! `source_variables` table (the engine modules' "engine variable table":
//! `time_s`, `mach`, `density_kg_m3`, `sound_speed_m_s` [,
//! `temperature_k`, `pressure_pa`]); its rows are then the source times and
//! the parameter table is interpolated linearly in `time_s` at them (held
//! at its ends, with a warning). Without it the source times are the
//! parameter table's rows and the ambient is its own `aircraft_mach`,
//! `ambient_density_kg_m3`, `ambient_sound_speed_m_s` columns (as JNP and
//! CNP write them) [, `ambient_temperature_k`, `ambient_pressure_pa`].
//! T∞ defaults to c∞²/(γR) and p∞ to ρ∞RT∞ (γ = 1.4, R = R̄/M of manual 2.1
//! Table II).

pub mod afm;
pub mod fan;
pub mod gecor;
pub mod sgljet;
pub mod shkjet;

use anopp_core::bands::{band_range, Band};
use anopp_core::grid::interp1;
use anopp_core::module::{
    concat_params, Context, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::source_variables::{AmbientColumns, SourceVariables};
use anopp_core::units::{column_name, UnitSystem};
use anopp_core::{Column, Dim, Error, Result, Table};

use crate::SourceSpectra;

/// SPL written for a zero mean-square pressure (never reached by the
/// methods here, whose spectra are positive everywhere).
pub(crate) const FLOOR_DB: f64 = -200.0;

pub(crate) const SOURCE_VARIABLES: TableSlot = TableSlot::optional(
    "source_variables",
    "source_variables",
    "source times and ambient: time_s, mach, density_kg_m3, sound_speed_m_s [, temperature_k, pressure_pa]; when given, the parameter table is interpolated in time_s at these times",
);

pub(crate) const REFERENCE_AREA: ParamSpec = ParamSpec::reference_area(
    "engine reference area A_e of the dimensionless inputs (manual 4.4 Table I: 0.01 … 10 m², default π/4); dimensional results do not depend on it",
);

pub(crate) const ENGINES: ParamSpec = ParamSpec::new(
    "engines",
    ParamKind::Int,
    ParamDefault::Int(1),
    "number of engines; the table is for all of them together (levels + 10 log10 N)",
)
.range(1.0, 16.0, Severity::Error);

pub(crate) const SOURCE_RADIUS: ParamSpec = ParamSpec::new(
    "source_radius",
    ParamKind::Real(Dim::Length),
    ParamDefault::Real(1.0),
    "source radius r_s the levels refer to (written as source_radius_m; PRO's source_radius must agree)",
)
.range(0.01, 100.0, Severity::Error);

pub(crate) const LOWEST_BAND: ParamSpec = ParamSpec::new(
    "lowest_band",
    ParamKind::Real(Dim::Frequency),
    ParamDefault::Real(50.0),
    "lowest 1/3-octave band, nominal Hz (10 … 20000)",
)
.range(10.0, 20000.0, Severity::Error);

pub(crate) const HIGHEST_BAND: ParamSpec = ParamSpec::new(
    "highest_band",
    ParamKind::Real(Dim::Frequency),
    ParamDefault::Real(10000.0),
    "highest 1/3-octave band, nominal Hz (10 … 20000)",
)
.range(10.0, 20000.0, Severity::Error);

pub(crate) const BAND_FREQUENCIES: ParamSpec = ParamSpec::new(
    "band_frequencies",
    ParamKind::Choice(&["exact", "nominal"]),
    ParamDefault::Text("exact"),
    "frequency each band is evaluated at: exact centre 10^(n/10) Hz or its nominal label (what NASA ANOPP's STCA spectra follow)",
);

pub(crate) const THETAS: ParamSpec = ParamSpec::new(
    "thetas",
    ParamKind::RealList(Dim::Angle),
    ParamDefault::Optional,
    "polar angles θ from the inlet axis, degrees, increasing, within 0 … 180 (default 0, 10, …, 180)",
)
.range(0.0, 180.0, Severity::Error);

pub(crate) const NORMALISED: ParamSpec = ParamSpec::new(
    "normalised",
    ParamKind::Bool,
    ParamDefault::Bool(false),
    "also write msp_star: ANOPP's ⟨p²⟩* of one engine re (ρ∞c∞²)² at r_s* = r_s/√A_e, for checking against the manual",
);

/// The jet inclination δ of SGLJET and SHKJET; `doc` names the factor it
/// enters.
pub(crate) const fn jet_inclination(doc: &'static str) -> ParamSpec {
    ParamSpec::new(
        "inclination",
        ParamKind::Real(Dim::Angle),
        ParamDefault::Real(0.0),
        doc,
    )
    .range(-90.0, 90.0, Severity::Error)
}

/// The fully expanded jet area and total temperature, as SGLJET and
/// SHKJET read them from JNP's output.
pub(crate) const JET_AREA: Quantity = ("area_fe", Dim::Area, Reference::Area);
pub(crate) const JET_TOTAL_TEMPERATURE: Quantity = (
    "total_temperature",
    Dim::Temperature,
    Reference::Temperature,
);

/// An engine-state module's parameters (SGLJET, SHKJET, GECOR): the
/// reference area, engines and source radius, then its `own`, then the
/// band and angle parameters; `N` is `own.len() + 8`.
pub(crate) const fn engine_source_params<const N: usize>(own: &[ParamSpec]) -> [ParamSpec; N] {
    concat_params::<N>(&[
        &[REFERENCE_AREA, ENGINES, SOURCE_RADIUS],
        own,
        &[
            LOWEST_BAND,
            HIGHEST_BAND,
            BAND_FREQUENCIES,
            THETAS,
            NORMALISED,
        ],
    ])
}

/// The output of the engine-state modules (see [`SpectraOut::table`]).
pub(crate) const SOURCE_NOISE_OUT: &[TableSlot] = &[TableSlot::required(
    "source_noise",
    "source_noise",
    "source_time_s, band_hz, theta_deg, spl_db, source_radius_m [, msp_star]",
)];

/// The bands [`LOWEST_BAND`] … [`HIGHEST_BAND`] of a source module.
pub(crate) fn bands(p: &Params) -> Result<Vec<Band>> {
    let (lo, hi) = (p.real("lowest_band")?, p.real("highest_band")?);
    match band_range(lo, hi) {
        Some(b) if !b.is_empty() => Ok(b),
        _ => Err(Error::input(format!(
            "{}: bands {lo} … {hi} Hz: expected nominal 1/3-octave labels with lowest_band ≤ highest_band",
            p.where_("lowest_band")
        ))),
    }
}

/// A list of angles `key` when given: non-empty and strictly increasing
/// (the declaration's range bounds each angle).
pub(crate) fn angles(p: &Params, key: &str) -> Result<Option<Vec<f64>>> {
    let Some(v) = p.real_list(key)? else {
        return Ok(None);
    };
    if v.is_empty() || v.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::input(format!(
            "{}: expected a non-empty list of strictly increasing angles, found {v:?}",
            p.where_(key)
        )));
    }
    Ok(Some(v.to_vec()))
}

/// [`THETAS`], by default 0°, 10°, …, 180°.
pub(crate) fn thetas(p: &Params) -> Result<Vec<f64>> {
    Ok(angles(p, "thetas")?.unwrap_or_else(|| (0..=18).map(|k| 10.0 * k as f64).collect()))
}

/// The band, angle and radius parameters every source module shares.
pub(crate) struct Axes {
    pub bands: Vec<Band>,
    /// Frequency each band is evaluated at, Hz.
    pub freqs_hz: Vec<f64>,
    pub thetas_deg: Vec<f64>,
    pub radius_m: f64,
    pub engines: f64,
    pub area_m2: f64,
    pub normalised: bool,
}

impl Axes {
    pub fn read(p: &Params) -> Result<Axes> {
        let bands = bands(p)?;
        let nominal = p.text("band_frequencies")? == "nominal";
        let freqs_hz = bands
            .iter()
            .map(|b| if nominal { b.nominal_hz } else { b.centre_hz })
            .collect();
        let thetas_deg = thetas(p)?;
        Ok(Axes {
            bands,
            freqs_hz,
            thetas_deg,
            radius_m: p.real("source_radius")?,
            engines: p.int("engines")? as f64,
            area_m2: p.real("reference_area")?,
            normalised: p.bool("normalised")?,
        })
    }

    /// Check the common parameters without tables (`anopp check`).
    pub fn check(p: &Params) -> Result<Vec<String>> {
        Axes::read(p).map(|_| Vec::new())
    }

    /// r_s* = r_s/√A_e.
    pub fn radius_star(&self) -> f64 {
        self.radius_m / self.area_m2.sqrt()
    }

    /// The band frequencies made dimensionless, f* = f √A_e / c∞.
    pub fn freqs_star(&self, sound_speed: f64) -> Vec<f64> {
        self.freqs_hz
            .iter()
            .map(|f| f * self.area_m2.sqrt() / sound_speed)
            .collect()
    }
}

/// What a dimensional parameter-table value is divided by to make it
/// dimensionless (the manual's `*` quantities).
#[derive(Clone, Copy)]
pub(crate) enum Reference {
    One,
    SoundSpeed,
    Density,
    Temperature,
    Pressure,
    Area,
    /// ρ∞ c∞ A_e.
    MassFlow,
}

/// A quantity run reads from a parameter table with [`StateAtTimes::stars`].
pub(crate) type Quantity = (&'static str, Dim, Reference);

impl Reference {
    fn at(self, amb: &SourceVariables, ax: &Axes, i: usize) -> f64 {
        match self {
            Reference::One => 1.0,
            Reference::SoundSpeed => amb.sound_speed[i],
            Reference::Density => amb.density[i],
            Reference::Temperature => amb.temperature[i],
            Reference::Pressure => amb.pressure[i],
            Reference::Area => ax.area_m2,
            Reference::MassFlow => amb.density[i] * amb.sound_speed[i] * ax.area_m2,
        }
    }
}

/// `check_input` of the engine-state modules: `source_variables` and the
/// parameter table bound to `state_role`.
pub(crate) fn check_source_input(
    role: &str,
    t: &Table,
    state_role: &str,
    quantities: &[Quantity],
) -> Result<()> {
    match role {
        "source_variables" => read_ambient(Some(t), t).map(|_| ()),
        r if r == state_role => check_state(t, quantities),
        _ => Ok(()),
    }
}

/// The parameter table bound to `state_role`, the source times and ambient,
/// and the table read at those times.
pub(crate) fn read_state<'a>(
    ctx: &Context<'a>,
    state_role: &str,
) -> Result<(&'a Table, SourceVariables, StateAtTimes<'a>)> {
    let table = ctx.input(state_role)?;
    let amb = read_ambient(ctx.try_input("source_variables")?, table)?;
    let st = StateAtTimes::new(table, &amb)?;
    Ok((table, amb, st))
}

/// The spectra being filled, with `msp_star` when asked.
pub(crate) struct SpectraOut {
    spectra: SourceSpectra,
    star: Option<Vec<f64>>,
    /// Per source time, what ⟨p²⟩* is multiplied by: the number of
    /// engines times (ρ∞c∞²)² (Pa²).
    scale: Vec<f64>,
}

impl SpectraOut {
    pub fn new(ax: &Axes, amb: &SourceVariables) -> SpectraOut {
        SpectraOut {
            spectra: SourceSpectra::zeros(
                amb.time.clone(),
                ax.bands.clone(),
                ax.thetas_deg.clone(),
                vec![],
                ax.radius_m,
            ),
            star: ax.normalised.then(Vec::new),
            scale: (0..amb.len())
                .map(|i| ax.engines * pressure_scale(amb, i).powi(2))
                .collect(),
        }
    }

    /// Source time `i`, angle `k`: ⟨p²⟩* by band.
    pub fn set(&mut self, i: usize, k: usize, msp_star: &[f64]) {
        let scale = self.scale[i];
        for (b, x) in msp_star.iter().enumerate() {
            self.spectra.msp_pa2[[i, b, k, 0]] = x * scale;
        }
    }

    /// After every angle of source time `i`: its `msp_star` in the table's
    /// row order (time, band, θ).
    pub fn end_time(&mut self, i: usize) {
        let scale = self.scale[i];
        if let Some(v) = self.star.as_mut() {
            let (_, bands, thetas, _) = self.spectra.msp_pa2.dim();
            for b in 0..bands {
                for k in 0..thetas {
                    v.push(self.spectra.msp_pa2[[i, b, k, 0]] / scale);
                }
            }
        }
    }

    /// The source-noise table of module `code`.
    pub fn table(self, code: &str) -> Result<Table> {
        source_table(code, self.spectra, self.star)
    }
}

/// Source times and the ambient at each: a bound `source_variables`
/// table, else the parameter table's own ambient columns (JNP/CNP output),
/// read by `anopp_core`'s one reader; the methods here also need the
/// times to increase and the flight to be subsonic.
pub(crate) fn read_ambient(sv: Option<&Table>, state: &Table) -> Result<SourceVariables> {
    let (t, names) = match sv {
        Some(t) => (t, AmbientColumns::TABLE),
        None => (state, AmbientColumns::ENGINE_OUTPUT),
    };
    let hint = if sv.is_none() {
        " (bind a `source_variables` table, or give JNP/CNP output)"
    } else {
        ""
    };
    let amb = SourceVariables::read_columns(t, names, hint, 0.0)?;
    if let Some(i) = amb.time.windows(2).position(|w| !(w[1] > w[0])) {
        return Err(Error::input(format!(
            "{}: {}: time_s = {} does not increase",
            t.origin,
            t.row_label(i + 1),
            amb.time[i + 1]
        )));
    }
    if let Some(i) = amb.mach.iter().position(|m| !(0.0..1.0).contains(m)) {
        return Err(Error::input(format!(
            "{}: {}: `{}` = {}: expected 0 ≤ M∞ < 1",
            t.origin,
            t.row_label(i),
            names.mach,
            amb.mach[i]
        )));
    }
    Ok(amb)
}

fn finite_column(t: &Table, name: &str, positive: bool) -> Result<Vec<f64>> {
    Ok(t.finite_real(name, positive)?.to_vec())
}

/// ρ∞c∞²: the pressure that ⟨p²⟩* is referred to (squared).
fn pressure_scale(amb: &SourceVariables, i: usize) -> f64 {
    amb.density[i] * amb.sound_speed[i] * amb.sound_speed[i]
}

/// A parameter table read at the source times.
pub(crate) struct StateAtTimes<'a> {
    table: &'a Table,
    /// Parameter-table times when they differ from the source times
    /// (then interpolated), else None.
    times: Option<Vec<f64>>,
    /// Source times outside the parameter table's time range.
    pub outside: usize,
}

/// The column that holds quantity `base` of a parameter table, and
/// whether it is dimensionless (`_star`, or plain for a dimensionless
/// quantity) rather than in SI units.
fn quantity_column(table: &Table, base: &str, dim: Dim) -> Result<(String, bool)> {
    let star = format!("{base}_star");
    let dimensional = column_name(base, dim, UnitSystem::Si);
    if table.has(&star) {
        Ok((star, true))
    } else if dim == Dim::None && table.has(base) {
        Ok((base.to_string(), true))
    } else if dim != Dim::None && table.has(&dimensional) {
        Ok((dimensional, false))
    } else {
        Err(Error::input(format!(
            "{}: no column `{star}`{} (columns are: {})",
            table.origin,
            if dim != Dim::None {
                format!(" or `{dimensional}`")
            } else {
                String::new()
            },
            table
                .columns
                .iter()
                .map(Column::name)
                .collect::<Vec<_>>()
                .join(", ")
        )))
    }
}

/// Check-time reading of a parameter table (`anopp check` on a LOADed
/// table): its rows, increasing `time_s`, and a finite column for every
/// quantity the module reads with [`StateAtTimes::stars`].
pub(crate) fn check_state(table: &Table, quantities: &[Quantity]) -> Result<()> {
    let amb = SourceVariables::default();
    StateAtTimes::new(table, &amb)?;
    for &(base, dim, _) in quantities {
        let (name, _) = quantity_column(table, base, dim)?;
        finite_column(table, &name, false)?;
    }
    Ok(())
}

impl<'a> StateAtTimes<'a> {
    pub fn new(table: &'a Table, amb: &SourceVariables) -> Result<Self> {
        if table.rows() == 0 {
            return Err(Error::input(format!(
                "{}: the table has no rows",
                table.origin
            )));
        }
        let t = finite_column(table, schema::TIME_S, false)?;
        if let Some(i) = t.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(Error::input(format!(
                "{}: {}: time_s = {} does not increase",
                table.origin,
                table.row_label(i + 1),
                t[i + 1]
            )));
        }
        if t == amb.time {
            return Ok(StateAtTimes {
                table,
                times: None,
                outside: 0,
            });
        }
        let (lo, hi) = (t[0], t[t.len() - 1]);
        let outside = amb.time.iter().filter(|&&x| x < lo || x > hi).count();
        Ok(StateAtTimes {
            table,
            times: Some(t),
            outside,
        })
    }

    /// Every quantity of `quantities` at every source time, dimensionless
    /// (see [`StateAtTimes::star`]).
    pub fn stars<const N: usize>(
        &self,
        amb: &SourceVariables,
        ax: &Axes,
        quantities: &[Quantity; N],
    ) -> Result<[Vec<f64>; N]> {
        let mut out: [Vec<f64>; N] = std::array::from_fn(|_| Vec::new());
        for (o, &(base, dim, r)) in out.iter_mut().zip(quantities) {
            *o = self.star(amb, base, dim, |i| r.at(amb, ax, i))?;
        }
        Ok(out)
    }

    pub fn has(&self, base: &str, dim: Dim) -> bool {
        self.table.has(&format!("{base}_star"))
            || self.table.has(&column_name(base, dim, UnitSystem::Si))
    }

    /// Quantity `base` at every source time, dimensionless: the `_star`
    /// column, else the dimensional column divided by `reference(i)` (for a
    /// dimensionless quantity also a plain `base` column).
    pub fn star(
        &self,
        amb: &SourceVariables,
        base: &str,
        dim: Dim,
        reference: impl Fn(usize) -> f64,
    ) -> Result<Vec<f64>> {
        let (name, is_star) = quantity_column(self.table, base, dim)?;
        let v = finite_column(self.table, &name, false)?;
        let at: Vec<f64> = match &self.times {
            None => v,
            Some(t) => amb.time.iter().map(|&x| interp1(t, &v, x)).collect(),
        };
        Ok(at
            .into_iter()
            .enumerate()
            .map(|(i, x)| if is_star { x } else { x / reference(i) })
            .collect())
    }

    /// The warning for source times outside the parameter table, if any.
    pub fn warning(&self, amb: &SourceVariables) -> Option<String> {
        (self.outside > 0).then(|| {
            let t = self.times.as_deref().unwrap_or(&[]);
            format!(
                "{} of {} source times of {} lie outside time_s {} … {} of {}; its values are held at its ends",
                self.outside,
                amb.len(),
                amb.origin,
                t.first().copied().unwrap_or(f64::NAN),
                t.last().copied().unwrap_or(f64::NAN),
                self.table.origin
            )
        })
    }
}

/// Write the spectra (+ `msp_star` when asked) as the source-noise table.
pub(crate) fn source_table(
    code: &str,
    spectra: SourceSpectra,
    msp_star: Option<Vec<f64>>,
) -> Result<Table> {
    let mut t = spectra.into_table(code, FLOOR_DB)?;
    if let Some(v) = msp_star {
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(Error::run(format!("{code}: ⟨p²⟩* came out as {x}")));
        }
        t.push(Column::real("msp_star", Dim::None, v));
    }
    Ok(t)
}
