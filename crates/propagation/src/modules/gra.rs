//! GRA as a deck module (manual 3.2): the four-dimensional `ground_effects`
//! table G(kΔr, cos θ, η, kr₂), and its reconstruction for propagation.
//!
//! Table I of 3.2 (recommended ranges; values outside give a warning, except
//! where the method itself breaks, which is an error):
//!
//! | key | symbol | range | default |
//! |---|---|---|---|
//! | `incoherence` | a | 0.001 – 0.1 | 0.01 |
//! | `sound_speed` | c | 300 – 400 m/s | 340.294 m/s (or the atmosphere's ground value) |
//! | `frequency_lower`, `frequency_upper` | f_ℓ, f_u | ≥ 13 Hz, ≤ 4000 Hz | 50, 2000 Hz |
//! | `subbands` | N_b | 1 – 9, odd | 5 |
//! | `dips` | N_d | 2 – 10 | 5 |
//! | `distance_lower`, `distance_upper` | r_ℓ, r_u | ≥ 10 m, ≤ 10 km | 10 m, 10 km |
//! | `angle_lower`, `angle_upper` | θ_ℓ, θ_u | ≥ 0°, ≤ 89° | 0°, 89° |
//! | `density` | ρ | 1.0 – 1.5 kg/m³ | 1.225 kg/m³ (or the atmosphere's ground value) |
//! | `flow_resistance` | σ | 1e5 – 5e5 kg/(s m³) | 2.5e5 kg/(s m³) |
//!
//! Grid (defaults 24 per π, 16, 16, 20 points): kΔr from 0 to 2πN_d in steps of π/`points_per_pi` (so the hard-
//! ground dips (2n−1)π are nodes); θ equally spaced, stored as ascending
//! cos θ, itself geometrically spaced (G changes fastest near grazing); η = 2πρf/σ and kr₂ geometrically spaced (interpolated in ln)
//! because they span decades. A hard surface has one entry on the last
//! three axes, as the manual says. Interpolation is multilinear, held at the
//! edges (beyond the last dip G is taken as constant, manual 3.2).

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::table::{Column, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use crate::ground::{GroundEffect, GroundTable, GroundTableAxes, GroundTableRanges, Surface};

pub struct Gra;

/// The ground surface of 3.2, declared once: GRA tabulates it, PRO
/// evaluates it directly (5.1), both from these keys.
pub(crate) const SURFACE: ParamSpec = ParamSpec::new(
    "surface",
    ParamKind::Choice(&["delany-bazley", "hard"]),
    ParamDefault::Text("delany-bazley"),
    "ground surface: Delany-Bazley impedance with flow resistance σ, or acoustically hard (eq 19)",
);
pub(crate) const FLOW_RESISTANCE: ParamSpec = ParamSpec::new(
    "flow_resistance",
    ParamKind::Real(Dim::FlowResistance),
    ParamDefault::Real(2.5e5),
    "specific flow resistance σ",
)
.range(1.0e5, 5.0e5, Severity::Warn);
pub(crate) const INCOHERENCE: ParamSpec = ParamSpec::new(
    "incoherence",
    ParamKind::Real(Dim::None),
    ParamDefault::Real(0.01),
    "incoherence constant a",
)
.range(0.001, 0.1, Severity::Warn);
pub(crate) const SUBBANDS: ParamSpec = ParamSpec::new(
    "subbands",
    ParamKind::Int,
    ParamDefault::Int(5),
    "subbands per 1/3-octave band N_b (odd)",
)
.range(1.0, 9.0, Severity::Error);

const PARAMS: &[ParamSpec] = &[
    SURFACE,
    FLOW_RESISTANCE,
    INCOHERENCE,
    SUBBANDS,
    ParamSpec::new("dips", ParamKind::Int, ParamDefault::Int(5), "ground dips resolved N_d").range(2.0, 10.0, Severity::Error),
    ParamSpec::new(
        "sound_speed",
        ParamKind::Real(Dim::Velocity),
        ParamDefault::Optional,
        "speed of sound at the observer c (default: the atmosphere's ground value, else 340.294 m/s)",
    )
    .range(300.0, 400.0, Severity::Warn),
    ParamSpec::new(
        "density",
        ParamKind::Real(Dim::Density),
        ParamDefault::Optional,
        "air density at the observer ρ (default: the atmosphere's ground value, else 1.225 kg/m³)",
    )
    .range(1.0, 1.5, Severity::Warn),
    ParamSpec::new("frequency_lower", ParamKind::Real(Dim::Frequency), ParamDefault::Real(50.0), "lower frequency limit f_ℓ")
        .range(13.0, 4000.0, Severity::Warn),
    ParamSpec::new("frequency_upper", ParamKind::Real(Dim::Frequency), ParamDefault::Real(2000.0), "upper frequency limit f_u")
        .range(13.0, 4000.0, Severity::Warn),
    ParamSpec::new("distance_lower", ParamKind::Real(Dim::Length), ParamDefault::Real(10.0), "lower distance limit r_ℓ")
        .range(10.0, 10000.0, Severity::Warn),
    ParamSpec::new("distance_upper", ParamKind::Real(Dim::Length), ParamDefault::Real(10000.0), "upper distance limit r_u")
        .range(10.0, 10000.0, Severity::Warn),
    ParamSpec::new("angle_lower", ParamKind::Real(Dim::Angle), ParamDefault::Real(0.0), "lower incidence angle θ_ℓ (from the normal)")
        .range(0.0, 89.0, Severity::Error),
    ParamSpec::new("angle_upper", ParamKind::Real(Dim::Angle), ParamDefault::Real(89.0), "upper incidence angle θ_u (from the normal)")
        .range(0.0, 89.0, Severity::Error),
    ParamSpec::new("points_per_pi", ParamKind::Int, ParamDefault::Int(24), "kΔr grid points per π").range(2.0, 64.0, Severity::Error),
    ParamSpec::new("frequency_points", ParamKind::Int, ParamDefault::Int(16), "η grid points").range(1.0, 200.0, Severity::Error),
    ParamSpec::new("distance_points", ParamKind::Int, ParamDefault::Int(16), "kr₂ grid points").range(1.0, 200.0, Severity::Error),
    ParamSpec::new("angle_points", ParamKind::Int, ParamDefault::Int(20), "cos θ grid points").range(1.0, 400.0, Severity::Error),
];

const INPUTS: &[TableSlot] = &[TableSlot::optional(
    "atmosphere",
    "atmosphere",
    "ground-level density and sound speed when `density`/`sound_speed` are not given",
)];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "ground_effects",
    "ground_effects",
    "k_delta_r, cos_theta, eta, k_r2, g_factor (dimensionless, manual 3.2)",
)];

/// The ground model of [`SURFACE`], [`FLOW_RESISTANCE`], [`INCOHERENCE`]
/// and [`SUBBANDS`] (with ρ given), for GRA and PRO.
pub fn ground_effect_from_params(p: &Params, density: f64) -> Result<GroundEffect> {
    let surface = match p.text("surface")? {
        "hard" => Surface::Hard,
        _ => Surface::DelanyBazley {
            flow_resistance_kg_s_m3: p.real("flow_resistance")?,
        },
    };
    let nb = p.int("subbands")?;
    if nb % 2 == 0 {
        return Err(Error::input(format!(
            "{}: N_b = {nb} must be odd (2m + 1 subbands)",
            p.where_("subbands")
        )));
    }
    let g = GroundEffect {
        surface,
        incoherence: p.real("incoherence")?,
        subbands: nb as usize,
        air_density_kg_m3: density,
    };
    g.validate().map_err(|e| {
        // Name the deck key (file:line:col) the complaint is about.
        let at = match &e {
            crate::ground::GroundError::InvalidParameter { name, .. }
            | crate::ground::GroundError::OutOfRecommendedRange { name, .. } => p.where_(name),
            _ => p.module.clone(),
        };
        Error::input(format!("{at}: {e}"))
    })?;
    Ok(g)
}

fn ranges_from_params(p: &Params, c: f64) -> Result<GroundTableRanges> {
    let pair = |lo: &str, hi: &str| -> Result<(f64, f64)> {
        let (a, b) = (p.real(lo)?, p.real(hi)?);
        if b < a {
            return Err(Error::input(format!(
                "{}: {hi} is below {lo}",
                p.where_(hi)
            )));
        }
        Ok((a, b))
    };
    Ok(GroundTableRanges {
        dips: p.int("dips")? as usize,
        points_per_pi: p.int("points_per_pi")? as usize,
        frequency_hz: pair("frequency_lower", "frequency_upper")?,
        frequency_points: p.int("frequency_points")? as usize,
        distance_m: pair("distance_lower", "distance_upper")?,
        k_r2_points: p.int("distance_points")? as usize,
        incidence_deg: pair("angle_lower", "angle_upper")?,
        incidence_points: p.int("angle_points")? as usize,
        sound_speed_m_s: c,
    })
}

/// The long-form `ground_effects` table of a generated grid.
pub fn ground_table_to_table(g: &GroundTable) -> Table {
    let ax = &g.axes;
    let n = g.values.len();
    let (mut k, mut c, mut e, mut r) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for &kv in &ax.k_dr {
        for &cv in &ax.cos_theta {
            for &ev in &ax.eta {
                for &rv in &ax.k_r2 {
                    k.push(kv);
                    c.push(cv);
                    e.push(ev);
                    r.push(rv);
                }
            }
        }
    }
    Table::new("")
        .with(Column::real(schema::K_DELTA_R, Dim::None, k))
        .with(Column::real(schema::COS_THETA, Dim::None, c))
        .with(Column::real(schema::ETA, Dim::None, e))
        .with(Column::real(schema::K_R2, Dim::None, r))
        .with(Column::real(schema::G_FACTOR, Dim::None, g.values.clone()))
}

/// Rebuild the interpolable grid from a `ground_effects` table (from GRA or
/// LOADed); every grid point must be present once.
pub fn ground_table_from_table(t: &Table) -> Result<GroundTable> {
    let grid = anopp_core::Grid::from_long(
        t,
        &[
            schema::K_DELTA_R,
            schema::COS_THETA,
            schema::ETA,
            schema::K_R2,
        ],
        schema::G_FACTOR,
    )?;
    let mut axes = grid.axes.into_iter();
    let mut next = || axes.next().unwrap_or_default();
    let axes = GroundTableAxes {
        k_dr: next(),
        cos_theta: next(),
        eta: next(),
        k_r2: next(),
    };
    if let Some(i) = grid.values.iter().position(|v| *v < 0.0) {
        return Err(Error::input(format!(
            "{}: negative ground-effects factor {}",
            t.origin, grid.values[i]
        )));
    }
    Ok(GroundTable {
        axes,
        values: grid.values,
    })
}

impl Module for Gra {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "GRA",
            title: "Ground Reflection and Attenuation Module",
            section: "3.2",
            summary: "Chien-Soroka spherical-wave ground reflection over a locally reacting surface with the \
             Delany-Bazley admittance (eqs 2-14), averaged over N_b subbands with incoherence a (eq 18), or a \
             hard surface (eq 19). Writes the ground-effects factor G tabulated against kΔr (N_d dips \
             resolved), cos θ, η = 2πρf/σ and kr₂. Propagation can evaluate G directly instead.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        ground_effect_from_params(p, 1.225)?;
        ranges_from_params(p, 340.294)?;
        Ok(Vec::new())
    }
    /// A LOADed atmosphere, read as run reads it.
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        if role == "atmosphere" {
            atmosphere::Atmosphere::from_table(t)?;
        }
        Ok(())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let ground = match ctx.try_input("atmosphere")? {
            Some(t) => Some(atmosphere::Atmosphere::from_table(t)?.at_altitude(f64::NEG_INFINITY)),
            None => None,
        };
        let rho = match p.opt_real("density")? {
            Some(r) => r,
            None => ground.map_or(1.225, |g| g.density_kg_m3),
        };
        let c = match p.opt_real("sound_speed")? {
            Some(c) => c,
            None => ground.map_or(340.294, |g| g.sound_speed_m_s),
        };
        let effect = ground_effect_from_params(p, rho)?;
        let ranges = ranges_from_params(p, c)?;
        let axes = GroundTableAxes::from_ranges(&effect, &ranges)
            .map_err(|e| Error::input(format!("GRA: {e}")))?;
        let table =
            GroundTable::generate(&effect, axes).map_err(|e| Error::run(format!("GRA: {e}")))?;
        ctx.output("ground_effects", ground_table_to_table(&table))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_round_trips_through_the_long_form() {
        let g = GroundEffect::default();
        let r = GroundTableRanges {
            frequency_points: 3,
            k_r2_points: 4,
            incidence_points: 5,
            dips: 2,
            ..GroundTableRanges::default()
        };
        let grid =
            GroundTable::generate(&g, GroundTableAxes::from_ranges(&g, &r).unwrap()).unwrap();
        let back = ground_table_from_table(&ground_table_to_table(&grid)).unwrap();
        assert_eq!(back.axes, grid.axes);
        assert_eq!(back.values, grid.values);
        // And the rebuilt table interpolates like the original.
        let x = (3.3, 0.4, grid.axes.eta[1] * 1.1, grid.axes.k_r2[2] * 0.9);
        assert_eq!(
            back.interpolate(x.0, x.1, x.2, x.3).unwrap(),
            grid.interpolate(x.0, x.1, x.2, x.3).unwrap()
        );
    }
}
