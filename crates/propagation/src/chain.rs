//! The propagation chain's set-up as a library path (issue 12): the tables
//! and settings PRO needs, gathered once from a module's context, so that
//! PRO's module and FPT (and the certification, exposure and sweep features
//! to come) read them the same way and a change here reaches every use.
//!
//! What it gathers, with the rules PRO documents (manual 5.1):
//! - the GRA table `ground_effects`, needed only when `ground_method =
//!   "table"` and `effects` is not `none` (FPT used to demand it whenever
//!   `ground_method = "table"`);
//! - PRO's settings from the module's parameters ([`pro_settings`]);
//! - ATM's `atmosphere`;
//! - ABS's `absorption`, needed when absorption is on;
//! - every `source` table, read by the one source-table reader;
//! - the source radius r_s, from the parameter or the tables' column.
//!
//! GEO → PRO → LEV → EFF then runs per observer in the caller: PRO from
//! the `geometry` table, FPT from its own geometry of each grid observer.

use anopp_core::module::{Context, Params};
use anopp_core::{Error, Result, Table};
use atmosphere::Atmosphere;

use crate::pro::{pro_settings, AbsorptionTable, ProSettings, SourceTable};
use crate::source_range::resolve_source_radius;

/// What the propagation of a source to an observer needs besides the
/// geometry.
pub struct Propagation {
    pub settings: ProSettings,
    pub atmosphere: Atmosphere,
    pub absorption: Option<AbsorptionTable>,
    pub sources: Vec<SourceTable>,
}

/// Gather the tables and settings of the chain from `ctx` (its parameters
/// are PRO's: `effects`, `ground_method`, `source_radius`, …).
/// Check-time reading of a LOADed table bound to one of the chain's
/// inputs, as [`propagation_inputs`] reads it (PRO's and FPT's
/// `check_input`). The absorption table is read against the atmosphere's
/// ground altitude, and the sources together: those are left to run and
/// to the planner's source check.
pub fn check_chain_input(role: &str, t: &Table, p: &Params) -> Result<()> {
    match role {
        "atmosphere" => Atmosphere::from_table(t).map(|_| ()),
        "ground_effects" if p.text("ground_method")? == "table" && p.text("effects")? != "none" => {
            crate::modules::gra::ground_table_from_table(t).map(|_| ())
        }
        _ => Ok(()),
    }
}

pub fn propagation_inputs(ctx: &Context) -> Result<Propagation> {
    let p = ctx.params;
    let ground_table = if p.text("ground_method")? == "table" && p.text("effects")? != "none" {
        let t = ctx.try_input("ground_effects")?.ok_or_else(|| {
            Error::input(format!(
                "{}: ground_method = \"table\" needs the GRA table `ground_effects`",
                ctx.label
            ))
        })?;
        Some(crate::modules::gra::ground_table_from_table(t)?)
    } else {
        None
    };
    let mut settings = pro_settings(p, ground_table)?;
    let atmosphere = Atmosphere::from_table(ctx.input("atmosphere")?)?;
    let absorption = if settings.effects.absorption {
        let t = ctx.try_input("absorption")?.ok_or_else(|| {
            Error::input(format!(
                "{}: absorption is on: run ABS first (or LOAD its table), or set effects",
                ctx.label
            ))
        })?;
        Some(AbsorptionTable::from_table(
            t,
            atmosphere.ground_altitude_m(),
        )?)
    } else {
        None
    };
    // The tables are read in parallel (the whole aircraft's run has four
    // of 85 000 rows); the first error in the inputs' order is reported.
    use rayon::prelude::*;
    let sources: Vec<SourceTable> = ctx
        .inputs("source")?
        .par_iter()
        .map(|(_, t)| SourceTable::from_table(t))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_>>()?;
    settings.source_radius_m = resolve_source_radius(&sources, p)?;
    Ok(Propagation {
        settings,
        atmosphere,
        absorption,
        sources,
    })
}
