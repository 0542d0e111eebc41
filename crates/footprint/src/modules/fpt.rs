//! FPT's deck adapter: its parameters (its own, GEO's window, PRO's, LEV's
//! and EFF's), tables, `check` and `run` (observers in parallel, shards,
//! the streamed spectra, the outputs). The footprint itself (layout,
//! per-observer chain, contours) is in the crate root; see its docs.

use std::sync::atomic::{AtomicUsize, Ordering};

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::table::{Column, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};
use propagation::geo::{geometry_options, FlightPath};
use propagation::pro::{pro_settings, OutsideStats, PRO_PARAMS};
use rayon::prelude::*;

use crate::{contour_tables, layout, shard, symmetric_path, Chain, Metrics};

pub struct Fpt;

const OWN_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "x_min",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "rectangular grid: first x",
    ),
    ParamSpec::new(
        "x_max",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "rectangular grid: last x",
    ),
    ParamSpec::new(
        "x_points",
        ParamKind::Int,
        ParamDefault::Int(11),
        "rectangular grid: points in x",
    )
    .range(1.0, 100000.0, Severity::Error),
    ParamSpec::new(
        "y_min",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "rectangular grid: first y",
    ),
    ParamSpec::new(
        "y_max",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "rectangular grid: last y",
    ),
    ParamSpec::new(
        "y_points",
        ParamKind::Int,
        ParamDefault::Int(11),
        "rectangular grid: points in y",
    )
    .range(1.0, 100000.0, Severity::Error),
    ParamSpec::new(
        "height",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(1.2),
        "observer height above ground (grids)",
    )
    .range(0.0, 100.0, Severity::Warn),
    ParamSpec::new(
        "centre_x",
        ParamKind::Real(Dim::Length),
        ParamDefault::Optional,
        "polar grid: centre x",
    ),
    ParamSpec::new(
        "centre_y",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(0.0),
        "polar grid: centre y",
    ),
    ParamSpec::new(
        "radii",
        ParamKind::RealList(Dim::Length),
        ParamDefault::Optional,
        "polar grid: radii",
    ),
    ParamSpec::new(
        "angles",
        ParamKind::RealList(Dim::Angle),
        ParamDefault::Optional,
        "polar grid: angles from +x towards +y",
    ),
    ParamSpec::new(
        "symmetry",
        ParamKind::Choice(&["auto", "none"]),
        ParamDefault::Text("auto"),
        "mirror about the track when the path has no lateral motion",
    ),
    ParamSpec::new(
        "tail_stride",
        ParamKind::Int,
        ParamDefault::Int(4),
        "outside each observer's 10-dB-down window and its A-weighted peak, compute every n-th reception time and interpolate L_A between them (SEL's tail); 1 computes every time",
    )
    .range(1.0, 16.0, Severity::Error),
    ParamSpec::new(
        "write_spectra",
        ParamKind::Bool,
        ParamDefault::Bool(false),
        "also write footprint_spectra.csv (every computed observer's received spectra, streamed)",
    ),
    ParamSpec::new(
        "contour_epnl",
        ParamKind::RealList(Dim::EffectivePerceivedNoise),
        ParamDefault::Optional,
        "EPNL contour levels",
    ),
    ParamSpec::new(
        "contour_sel",
        ParamKind::RealList(Dim::DecibelA),
        ParamDefault::Optional,
        "SEL contour levels",
    ),
    ParamSpec::new(
        "contour_lamax",
        ParamKind::RealList(Dim::DecibelA),
        ParamDefault::Optional,
        "L_Amax contour levels",
    ),
    ParamSpec::new(
        "contour_pnltm",
        ParamKind::RealList(Dim::TonePerceivedNoise),
        ParamDefault::Optional,
        "PNLTM contour levels",
    ),
];

/// FPT's keys: its own, GEO's window, PRO's, LEV's and EFF's.
/// Footprints cache the reflection coefficient by default: the ground
/// effect is most of their cost (tests/footprint.rs measures the EPNL
/// change against direct evaluation).
const FPT_PRO_PARAMS: [ParamSpec; PRO_PARAMS.len()] =
    anopp_core::module::with_default(PRO_PARAMS, "ground_method", ParamDefault::Text("cache"));
const ALL_PARAMS: [ParamSpec;
    OWN_PARAMS.len()
        + 1
        + propagation::geo::WINDOW_PARAMS.len()
        + PRO_PARAMS.len()
        + levels::modules::LEV_PARAMS.len()
        + levels::modules::EFF_PARAMS.len()] = anopp_core::module::concat_params(&[
    OWN_PARAMS,
    &[propagation::modules::geo::SOURCES_PARAM],
    &propagation::geo::WINDOW_PARAMS,
    &FPT_PRO_PARAMS,
    levels::modules::LEV_PARAMS,
    levels::modules::EFF_PARAMS,
]);

const INPUTS: &[TableSlot] = &[
    TableSlot::required("flight_path", "flight_path", "as GEO reads it"),
    TableSlot::required("atmosphere", "atmosphere", "ATM output"),
    TableSlot::required(
        "source",
        "source_noise",
        "source noise tables as PRO reads them (several are summed)",
    ),
    TableSlot::optional(
        "absorption",
        "absorption",
        "ABS output (when absorption is on)",
    ),
    TableSlot::optional(
        "ground_effects",
        "ground_effects",
        "GRA output (ground_method = \"table\")",
    ),
    TableSlot::optional(
        "observers",
        "observers",
        "observer, x_m, y_m, height_m (instead of a grid)",
    ),
];
const OUTPUTS: &[TableSlot] = &[
    TableSlot::required(
        "footprint",
        "footprint",
        "observer, x_m, y_m, height_m, epnl_epndb, sel_dba, lamax_dba, pnltm_tpndb, complete, mirrored",
    ),
    TableSlot::required("contours", "contours", "metric, level, polyline, point, x_m, y_m"),
    TableSlot::required("contour_areas", "contour_areas", "metric, level, area_m2, sides"),
];

/// The progress bar's rate: whole observers per second.
fn rate_text(per_sec: f64) -> String {
    format!("{per_sec:.0}/s")
}

impl Module for Fpt {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "FPT",
            title: "Noise Footprint Module (anopp)",
            section: "2.2, 5.1, 6.1, 6.2",
            summary: "EPNL, SEL, L_Amax and PNLTM at every observer of a rectangular or polar grid (or an observers \
             table), computed per observer in parallel by the GEO, PRO, LEV and EFF methods without keeping \
             spectra; mirror symmetry about the track when the path has no lateral motion; contour lines \
             (marching squares) with the area enclosed by each level as tables, GeoJSON and an SVG map.",
            params: &ALL_PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        anopp_core::limits::check_rows(
            p.int("x_points")? as f64 * p.int("y_points")? as f64,
            "the footprint grid (x_points × y_points)",
            &p.where_("y_points"),
        )?;
        pro_settings(p, None)?;
        geometry_options(p)?;
        levels::modules::tone_method(p)?;
        levels::modules::eff_options(p)?;
        Ok(Vec::new())
    }
    /// LOADed inputs read as run reads them (the chain's as PRO's).
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        match role {
            "observers" => layout(p, Some(t)).map(|_| ()),
            "flight_path" => FlightPath::from_table(t).map(|_| ()),
            _ => propagation::chain::check_chain_input(role, t, p),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let lay = layout(p, ctx.try_input("observers")?)?;
        let path = FlightPath::from_table(ctx.input("flight_path")?)?;
        // The chain's tables and settings, gathered as PRO gathers them.
        let propagation::chain::Propagation {
            settings: mut pro,
            atmosphere: atm,
            absorption,
            sources,
        } = propagation::chain::propagation_inputs(ctx)?;
        if let Some(o) = lay.observers.first() {
            propagation::pro::build_reflection_cache(&mut pro, &sources[0].bands, &atm, o.height_m);
        }
        let geo = geometry_options(p)?;
        // GEO's systems: body, wind and the deck's `sources` list.
        let system_name = p.text("source_system")?;
        let systems = propagation::modules::geo::systems_from_params(p)?;
        let names: Vec<&str> = systems.iter().map(|s| s.name.as_str()).collect();
        let system = systems
            .iter()
            .find(|s| s.name == system_name)
            .cloned()
            .ok_or_else(|| {
                Error::input(format!(
                    "{}: no source system `{system_name}` (systems: {})",
                    p.where_("source_system"),
                    names.join(", ")
                ))
            })?;
        let chain = Chain {
            path: &path,
            atm: &atm,
            sources: &sources,
            absorption: absorption.as_ref(),
            pro: &pro,
            geo: &geo,
            system: &system,
            tone: levels::modules::tone_method(p)?,
            eff: &levels::modules::eff_options(p)?,
            bands: levels::PreparedBands::new(
                &sources[0]
                    .bands
                    .iter()
                    .map(|b| b.nominal_hz)
                    .collect::<Vec<f64>>(),
            )
            .map_err(|e| Error::run(format!("{}: {e}", ctx.label)))?,
            centres: sources[0].bands.iter().map(|b| b.centre_hz).collect(),
            tail_stride: p.int("tail_stride")? as usize,
        };
        let n = lay.observers.len();
        // Mirror images: observer k copies observer src[k].
        let symmetric = p.text("symmetry")? == "auto"
            && symmetric_path(&path)
            && crate::symmetric_system(&system);
        let mut source_of: Vec<usize> = (0..n).collect();
        if symmetric {
            for (src, o) in source_of.iter_mut().zip(&lay.observers) {
                if o.y_m < 0.0 {
                    if let Some(m) = lay.observers.iter().position(|q| {
                        (q.x_m - o.x_m).abs() < 1e-9
                            && (q.y_m + o.y_m).abs() < 1e-9
                            && (q.height_m - o.height_m).abs() < 1e-12
                    }) {
                        *src = m;
                    }
                }
            }
        }
        let todo: Vec<usize> = (0..n).filter(|&k| source_of[k] == k).collect();
        // Sharded runs (shard.rs): compute one part, or take merged metrics.
        let part_name = format!(
            "{}_part.csv",
            ctx.output_names
                .get("footprint")
                .map_or("footprint", String::as_str)
        );
        let (todo, given, part) =
            shard::select(todo, &part_name, &ctx.label, p.bool("write_spectra")?)?;
        let bar = if ctx.progress && todo.len() > 1 {
            let b = indicatif::ProgressBar::new(todo.len() as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{prefix} [{bar:30}] {pos}/{len} observers, {rate}, ETA {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                // Whole observers per second: the default shows four decimals.
                .with_key(
                    "rate",
                    |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = write!(w, "{}", rate_text(s.per_sec()));
                    },
                ),
            );
            b.set_prefix("FPT");
            Some(b)
        } else {
            None
        };
        let done = AtomicUsize::new(0);
        // Spectra, when asked for, are streamed to a temporary file in the
        // output folder chunk by chunk (observer order), never all in memory.
        let want_spectra = p.bool("write_spectra")?;
        let mut spectra_file = None;
        if want_spectra {
            let dir = ctx.out_dir.clone().ok_or_else(|| {
                Error::run(format!(
                    "{}: write_spectra needs an output folder",
                    ctx.label
                ))
            })?;
            std::fs::create_dir_all(&dir).map_err(|e| {
                Error::run(format!(
                    "{}: cannot create output folder: {e}",
                    dir.display()
                ))
            })?;
            let tmp = dir.join("footprint_spectra.csv.tmp");
            let f = std::fs::File::create(&tmp)
                .map_err(|e| Error::run(format!("{}: cannot write: {e}", tmp.display())))?;
            let mut w = std::io::BufWriter::new(f);
            use std::io::Write;
            // Time, frequency and dB carry the same units in SI and US decks.
            w.write_all(b"observer,time_s,band_hz,frequency_hz,spl_db\n")
                .map_err(|e| Error::run(format!("{}: {e}", tmp.display())))?;
            ctx.staged
                .push(("footprint_spectra.csv".to_string(), tmp.clone()));
            spectra_file = Some((w, tmp));
        }
        let chunk = if want_spectra {
            8 * ctx.threads.max(1)
        } else {
            todo.len().max(1)
        };
        let mut computed: Vec<Result<Metrics>> = Vec::with_capacity(todo.len());
        // Source-table lookups outside the tables' ranges, over all
        // computed observers (observer order: deterministic).
        let mut outside = vec![OutsideStats::default(); sources.len()];
        for part in todo.chunks(chunk) {
            let results: Vec<Result<(Metrics, String, Vec<OutsideStats>)>> = part
                .par_iter()
                .map(|&k| {
                    let m = chain.metrics(&lay.observers[k], want_spectra);
                    done.fetch_add(1, Ordering::Relaxed);
                    if let Some(b) = &bar {
                        b.inc(1);
                    }
                    m
                })
                .collect();
            for r in results {
                match r {
                    Ok((m, text, out)) => {
                        for (a, b) in outside.iter_mut().zip(&out) {
                            a.merge(b);
                        }
                        if let Some((w, tmp)) = spectra_file.as_mut() {
                            use std::io::Write;
                            w.write_all(text.as_bytes())
                                .map_err(|e| Error::run(format!("{}: {e}", tmp.display())))?;
                        }
                        computed.push(Ok(m));
                    }
                    Err(e) => computed.push(Err(e)),
                }
            }
        }
        if let Some((mut w, tmp)) = spectra_file {
            use std::io::Write;
            w.flush()
                .map_err(|e| Error::run(format!("{}: {e}", tmp.display())))?;
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        let mut metrics: Vec<Option<Metrics>> = vec![None; n];
        for (&k, m) in todo.iter().zip(computed) {
            metrics[k] = Some(m?);
        }
        for (&k, m) in &given {
            metrics[k] = Some(*m);
        }
        if part {
            return shard::write_part(ctx, &lay.observers, &todo, &metrics, &part_name);
        }
        let metrics: Vec<Metrics> = (0..n)
            .map(|k| metrics[source_of[k]].expect("computed"))
            .collect();
        if let Some(w) = propagation::pro::outside_policy(p, &sources, &outside)? {
            ctx.warn(w);
        }
        let incomplete = metrics.iter().filter(|m| !m.complete).count();
        if incomplete > 0 {
            ctx.warn(format!(
                "{incomplete} of {n} observers have a 10-dB-down window cut off by the flight path (complete = false)"
            ));
        }
        let obs = &lay.observers;
        let col = |f: &dyn Fn(&Metrics) -> f64| metrics.iter().map(f).collect::<Vec<f64>>();
        let table = Table::new("")
            .with(Column::text(
                "observer",
                obs.iter().map(|o| o.name.clone()).collect::<Vec<String>>(),
            ))
            .with(Column::real(
                "x",
                Dim::Length,
                obs.iter().map(|o| o.x_m).collect(),
            ))
            .with(Column::real(
                "y",
                Dim::Length,
                obs.iter().map(|o| o.y_m).collect(),
            ))
            .with(Column::real(
                "height",
                Dim::Length,
                obs.iter().map(|o| o.height_m).collect(),
            ))
            .with(Column::real(
                "epnl",
                Dim::EffectivePerceivedNoise,
                col(&|m| m.epnl),
            ))
            .with(Column::real("sel", Dim::DecibelA, col(&|m| m.sel)))
            .with(Column::real("lamax", Dim::DecibelA, col(&|m| m.lamax)))
            .with(Column::real(
                "pnltm",
                Dim::TonePerceivedNoise,
                col(&|m| m.pnltm),
            ))
            .with(Column::text(
                "complete",
                metrics
                    .iter()
                    .map(|m| m.complete.to_string())
                    .collect::<Vec<String>>(),
            ))
            .with(Column::text(
                "mirrored",
                (0..n)
                    .map(|k| (source_of[k] != k).to_string())
                    .collect::<Vec<String>>(),
            ));
        ctx.output("footprint", table)?;

        // Contours on a rectangular grid.
        let (ct, at) = contour_tables(p, &lay, &metrics, symmetric, &path, ctx)?;
        ctx.output("contours", ct)?;
        ctx.output("contour_areas", at)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_progress_rate_has_no_decimals() {
        assert_eq!(super::rate_text(12.345_678), "12/s");
        assert_eq!(super::rate_text(0.4), "0/s");
    }
}
