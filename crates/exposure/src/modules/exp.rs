//! EXP as a deck module: airport noise exposure of many operations on a
//! grid (physics in [`crate::metrics`]).
//!
//! Input `footprints`: one FPT `footprint` table per operation type (a
//! flight path with its sources, run by its own FPT entry on the same
//! observers; name them in `inputs = { footprints = [...] }`). Every table
//! must hold the same observers in the same order (x, y, height); their
//! `sel_dba` and `lamax_dba` columns are used.
//!
//! Parameter `operations`: a list of
//! `{ footprint = "<table>", aircraft = "<type>", day = n, evening = n, night = n }`
//! (numbers of events per period of the L_den day, default 0, ≥ 0,
//! fractional allowed as in an average day). `number_above` (dBA, default
//! 70: N70), `contour_<metric>` levels for `sel`, `laeq_day`,
//! `laeq_evening`, `laeq_night`, `lden`, `dnl` (dBA) and `n_above` (events).
//!
//! Outputs: `exposure` (observer, x, y, height, sel_dba, laeq_day_dba,
//! laeq_evening_dba, laeq_night_dba, lden_dba, dnl_dba, n_above);
//! `exposure_operations` (footprint, aircraft, day, evening, night: what was
//! summed); `exposure_contours` (metric, level, polyline, point, x, y) and
//! `exposure_contour_areas` (metric, level, area, open) by
//! [`report::contour`], the same contouring as FPT's. `open = true` when a
//! line of the level ends on the grid edge (or the level is below the whole
//! grid): the area is then only the part inside the grid, a lower bound —
//! widen the grid. Files `exposure_contours_<metric>.geojson` and
//! `exposure_map.svg` (the first requested metric in the order lden, dnl,
//! sel, laeq_day, laeq_evening, laeq_night, n_above).
//!
//! In a part of a sharded run (`--shard K/N`) the footprints are
//! placeholders and so are EXP's tables (one column `shard_part`, no rows);
//! `anopp merge` computes them from the merged footprints.
//!
//! Departures and limits: the operations' footprints are computed
//! separately by FPT (all its options apply); contours need a full
//! rectangular grid (FPT `x_*`/`y_*`; a one-sided grid is contoured as
//! gridded, not mirrored, since the operations of an airport are not
//! symmetric in general). DNL's periods differ from L_den's (see
//! [`crate::metrics`]). A footprint observer whose 10-dB-down window is cut
//! off by its flight path (`complete = false`) has an SEL that is a lower
//! bound; EXP warns with the count.

use std::collections::BTreeSet;

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::value::{closest, Value};
use anopp_core::{Column, Dim, Error, Result, Table};

use crate::metrics::{exposure, Counts, Event, Exposure};

pub struct Exp;

/// One operation type as the deck gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Operation {
    pub footprint: String,
    pub aircraft: String,
    pub counts: Counts,
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "operations",
        ParamKind::Any,
        ParamDefault::Required,
        "list of { footprint = \"<FPT footprint table>\", aircraft = \"<type>\", day = n, evening = n, night = n } (events per period; default 0)",
    ),
    ParamSpec::new(
        "number_above",
        ParamKind::Real(Dim::DecibelA),
        ParamDefault::Real(70.0),
        "threshold of the number-above count: events with L_Amax above it (N70)",
    )
    .range(0.0, 200.0, Severity::Error),
    ParamSpec::new("contour_sel", ParamKind::RealList(Dim::DecibelA), ParamDefault::Optional, "cumulative SEL contour levels"),
    ParamSpec::new("contour_laeq_day", ParamKind::RealList(Dim::DecibelA), ParamDefault::Optional, "L_Aeq,day (07-19 h) contour levels"),
    ParamSpec::new("contour_laeq_evening", ParamKind::RealList(Dim::DecibelA), ParamDefault::Optional, "L_Aeq,evening (19-23 h) contour levels"),
    ParamSpec::new("contour_laeq_night", ParamKind::RealList(Dim::DecibelA), ParamDefault::Optional, "L_Aeq,night (23-07 h) contour levels"),
    ParamSpec::new("contour_lden", ParamKind::RealList(Dim::DecibelA), ParamDefault::Optional, "L_den contour levels"),
    ParamSpec::new("contour_dnl", ParamKind::RealList(Dim::DecibelA), ParamDefault::Optional, "DNL contour levels"),
    ParamSpec::new("contour_n_above", ParamKind::RealList(Dim::None), ParamDefault::Optional, "number-above contour levels (events)"),
];

const INPUTS: &[TableSlot] = &[TableSlot::required(
    "footprints",
    "footprint",
    "FPT footprint tables, one per operation type, all on the same observers",
)];

const OUTPUTS: &[TableSlot] = &[
    TableSlot::required(
        "exposure",
        "exposure",
        "observer, x_m, y_m, height_m, sel_dba, laeq_day_dba, laeq_evening_dba, laeq_night_dba, lden_dba, dnl_dba, n_above",
    ),
    TableSlot::required("operations", "exposure_operations", "footprint, aircraft, day, evening, night"),
    TableSlot::required("contours", "exposure_contours", "metric, level, polyline, point, x_m, y_m"),
    TableSlot::required("contour_areas", "exposure_contour_areas", "metric, level, area_m2, open"),
];

type Metric = (&'static str, &'static str, fn(&Exposure) -> f64);
/// Metrics in output (and map-priority) order: name, contour key, value.
const METRICS: [Metric; 7] = [
    ("lden", "contour_lden", |e| e.lden_dba),
    ("dnl", "contour_dnl", |e| e.dnl_dba),
    ("sel", "contour_sel", |e| e.sel_dba),
    ("laeq_day", "contour_laeq_day", |e| e.laeq_day_dba),
    ("laeq_evening", "contour_laeq_evening", |e| {
        e.laeq_evening_dba
    }),
    ("laeq_night", "contour_laeq_night", |e| e.laeq_night_dba),
    ("n_above", "contour_n_above", |e| e.number_above),
];

/// The `operations` list, checked (no tables needed).
pub fn operations(p: &Params) -> Result<Vec<Operation>> {
    let Some(raw) = p.raw("operations")? else {
        return Err(Error::input(format!(
            "{}: required",
            p.where_("operations")
        )));
    };
    let Value::Array(items) = raw else {
        return Err(Error::input(format!(
            "{}: expected a list of {{ footprint = ..., aircraft = ..., day = ..., evening = ..., night = ... }}, found {}",
            p.where_("operations"),
            raw.type_name()
        )));
    };
    if items.is_empty() {
        return Err(Error::input(format!(
            "{}: the list is empty",
            p.where_("operations")
        )));
    }
    let keys = ["footprint", "aircraft", "day", "evening", "night"];
    let mut out = Vec::new();
    for (i, (item, loc)) in items.iter().enumerate() {
        let label = format!("{loc}: EXP operations[{}]", i + 1);
        let Value::Table(entries) = item else {
            return Err(Error::input(format!(
                "{label}: expected {{ footprint = ..., aircraft = ..., day = ..., evening = ..., night = ... }}, found {}",
                item.type_name()
            )));
        };
        for (k, _, kl) in entries {
            if !keys.contains(&k.as_str()) {
                let hint = closest(k, keys)
                    .map(|c| format!("; did you mean `{c}`?"))
                    .unwrap_or_else(|| format!("; expected {}", keys.join(", ")));
                return Err(Error::input(format!(
                    "{kl}: EXP operations[{}]: unknown key `{k}`{hint}",
                    i + 1
                )));
            }
        }
        let text = |k: &str| -> Result<String> {
            match item.get(k) {
                Some((Value::Str(s), _)) if !s.is_empty() => Ok(s.clone()),
                Some((v, l)) => Err(Error::input(format!(
                    "{l}: EXP operations[{}]: `{k}` must be a non-empty string, found {}",
                    i + 1,
                    v.type_name()
                ))),
                None => Err(Error::input(format!("{label}: `{k}` is required"))),
            }
        };
        let count = |k: &str| -> Result<f64> {
            match item.get(k) {
                None => Ok(0.0),
                Some((v, l)) => match v.as_f64() {
                    Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
                    _ => Err(Error::input(format!(
                        "{l}: EXP operations[{}]: `{k}` must be a number of events ≥ 0, found {}",
                        i + 1,
                        match v {
                            Value::Real(x) => x.to_string(),
                            Value::Int(x) => x.to_string(),
                            other => other.type_name().to_string(),
                        }
                    ))),
                },
            }
        };
        out.push(Operation {
            footprint: text("footprint")?,
            aircraft: text("aircraft")?,
            counts: Counts {
                day: count("day")?,
                evening: count("evening")?,
                night: count("night")?,
            },
        });
    }
    Ok(out)
}

/// The rectangular grid of an observer list in FPT's order (y outer, x
/// inner), if it is one.
fn grid_of(x: &[f64], y: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let mut xs: Vec<f64> = Vec::new();
    for &v in x {
        if !xs.contains(&v) {
            xs.push(v);
        }
    }
    let nx = xs.len();
    if nx < 2 || x.len().checked_rem(nx) != Some(0) {
        return None;
    }
    let ys: Vec<f64> = (0..x.len() / nx).map(|j| y[j * nx]).collect();
    let ok = (0..x.len()).all(|k| x[k] == xs[k % nx] && y[k] == ys[k / nx])
        && xs.windows(2).all(|w| w[1] > w[0])
        && ys.windows(2).all(|w| w[1] > w[0]);
    ok.then_some((xs, ys))
}

impl Module for Exp {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "EXP",
            title: "Airport Noise Exposure Module (anopp)",
            section: "(anopp)",
            summary: "Cumulative noise exposure of many operations on an FPT grid: each operation type is one FPT \
             footprint (a flight path with its sources) with its numbers of events in the day (07-19 h), \
             evening (19-23 h) and night (23-07 h). Per observer: cumulative SEL (energy sum), L_Aeq over \
             each period (ISO 1996-1), L_den (Directive 2002/49/EC Annex I: evening +5 dB, night +10 dB), \
             DNL (14 CFR Part 150 Appendix A: night +10 dB; evening events count as day) and the number of \
             events with L_Amax above number_above (N70). A period without events is written as -100 dB. \
             Contours with areas (flagged open where they leave the grid; the area is then a lower bound), \
             GeoJSON and an SVG map, as FPT makes them. All footprints must share the observers.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        operations(p)?;
        Ok(Vec::new())
    }
    /// A LOADed footprint: the columns run reads from every footprint
    /// (a shard's placeholder is left to run).
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        if role == "footprints" && !t.has("shard_part") {
            t.text("observer")?;
            for c in ["x_m", "y_m", "height_m"] {
                t.real(c)?;
            }
            if t.has("complete") {
                t.text("complete")?;
            }
            t.real("sel_dba")?;
            t.real("lamax_dba")?;
        }
        Ok(())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let ops = operations(p)?;
        let threshold = p.real("number_above")?;
        let tables = ctx.inputs("footprints")?;
        // A part of a sharded run (`anopp run --shard`, crates/footprint
        // shard.rs): the footprints are placeholders, and so are these
        // tables; `anopp merge` runs EXP on the merged footprints.
        if tables.iter().any(|(_, t)| t.has("shard_part")) {
            for role in ["exposure", "operations", "contours", "contour_areas"] {
                ctx.output(
                    role,
                    Table::new("").with(Column::text("shard_part", Vec::new())),
                )?;
            }
            return Ok(());
        }
        let names: Vec<&str> = tables.iter().map(|(n, _)| *n).collect();
        for (i, op) in ops.iter().enumerate() {
            if !names.contains(&op.footprint.as_str()) {
                return Err(Error::input(format!(
                    "{}: operations[{}] names footprint `{}`, which is not among the inputs ({}); add it to inputs = {{ footprints = [...] }}",
                    p.where_("operations"),
                    i + 1,
                    op.footprint,
                    names.join(", ")
                )));
            }
        }
        let used: BTreeSet<&str> = ops.iter().map(|o| o.footprint.as_str()).collect();
        for n in &names {
            if !used.contains(n) {
                ctx.warn(format!(
                    "footprint `{n}` is an input but no operation uses it"
                ));
            }
        }
        // The observers, the same in every footprint.
        let (_, first) = tables[0];
        let obs = first.text("observer")?;
        let (x, y, h) = (
            first.real("x_m")?,
            first.real("y_m")?,
            first.real("height_m")?,
        );
        let mut sel = Vec::new();
        let mut lamax = Vec::new();
        for (name, t) in &tables {
            let (tx, ty, th) = (t.real("x_m")?, t.real("y_m")?, t.real("height_m")?);
            if tx.len() != x.len() {
                return Err(Error::input(format!(
                    "{}: footprint `{name}` has {} observers, `{}` has {}: every operation must be run on the same grid",
                    ctx.label,
                    tx.len(),
                    tables[0].0,
                    x.len()
                )));
            }
            if let Some(k) = (0..x.len()).find(|&k| tx[k] != x[k] || ty[k] != y[k] || th[k] != h[k])
            {
                return Err(Error::input(format!(
                    "{}: footprint `{name}` observer {} is at ({}, {}, {}) m, in `{}` at ({}, {}, {}) m: every operation must be run on the same grid",
                    ctx.label,
                    k + 1,
                    tx[k],
                    ty[k],
                    th[k],
                    tables[0].0,
                    x[k],
                    y[k],
                    h[k]
                )));
            }
            if t.has("complete") {
                let cut = t
                    .text("complete")?
                    .iter()
                    .filter(|c| c.as_str() == "false")
                    .count();
                if cut > 0 {
                    ctx.warn(format!(
                        "footprint `{name}`: {cut} observers have a 10-dB-down window cut off by the flight path; their SEL is a lower bound"
                    ));
                }
            }
            sel.push(t.real("sel_dba")?.to_vec());
            lamax.push(t.real("lamax_dba")?.to_vec());
        }
        let index: Vec<usize> = ops
            .iter()
            .map(|o| names.iter().position(|n| *n == o.footprint).unwrap_or(0))
            .collect();
        let results: Vec<Exposure> = (0..x.len())
            .map(|k| {
                let events: Vec<Event> = ops
                    .iter()
                    .zip(&index)
                    .map(|(o, &t)| Event {
                        sel_dba: sel[t][k],
                        lamax_dba: lamax[t][k],
                        counts: o.counts,
                    })
                    .collect();
                exposure(&events, threshold)
            })
            .collect();
        let col = |f: fn(&Exposure) -> f64| results.iter().map(f).collect::<Vec<f64>>();
        let table = Table::new("")
            .with(Column::text("observer", obs))
            .with(Column::real("x", Dim::Length, x.to_vec()))
            .with(Column::real("y", Dim::Length, y.to_vec()))
            .with(Column::real("height", Dim::Length, h.to_vec()))
            .with(Column::real("sel", Dim::DecibelA, col(|e| e.sel_dba)))
            .with(Column::real(
                "laeq_day",
                Dim::DecibelA,
                col(|e| e.laeq_day_dba),
            ))
            .with(Column::real(
                "laeq_evening",
                Dim::DecibelA,
                col(|e| e.laeq_evening_dba),
            ))
            .with(Column::real(
                "laeq_night",
                Dim::DecibelA,
                col(|e| e.laeq_night_dba),
            ))
            .with(Column::real("lden", Dim::DecibelA, col(|e| e.lden_dba)))
            .with(Column::real("dnl", Dim::DecibelA, col(|e| e.dnl_dba)))
            .with(Column::real("n_above", Dim::None, col(|e| e.number_above)));
        ctx.output("exposure", table)?;
        let op_table = Table::new("")
            .with(Column::text(
                "footprint",
                ops.iter()
                    .map(|o| o.footprint.clone())
                    .collect::<Vec<String>>(),
            ))
            .with(Column::text(
                "aircraft",
                ops.iter()
                    .map(|o| o.aircraft.clone())
                    .collect::<Vec<String>>(),
            ))
            .with(Column::real(
                "day",
                Dim::None,
                ops.iter().map(|o| o.counts.day).collect(),
            ))
            .with(Column::real(
                "evening",
                Dim::None,
                ops.iter().map(|o| o.counts.evening).collect(),
            ))
            .with(Column::real(
                "night",
                Dim::None,
                ops.iter().map(|o| o.counts.night).collect(),
            ));
        ctx.output("operations", op_table)?;

        // Contours.
        let grid = grid_of(x, y);
        let mut points = report::ContourPoints::default();
        let (mut am, mut al, mut aa, mut ao) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut svg_done = false;
        for (metric, key, get) in METRICS {
            let Some(levels) = p.real_list(key)? else {
                continue;
            };
            let Some((xs, ys)) = &grid else {
                return Err(Error::input(format!(
                    "{}: contours need the footprints on a rectangular grid of at least 2 × 2 points (FPT x_*, y_*)",
                    p.where_(key)
                )));
            };
            let field = report::contour::GridField {
                xs: xs.clone(),
                ys: ys.clone(),
                values: results.iter().map(get).collect(),
            };
            let contours = report::contour::contours(&field, levels)?;
            for c in &contours {
                am.push(metric.to_string());
                al.push(c.level);
                aa.push(c.area);
                let open = (0..c.polylines.len()).any(|i| !c.is_closed(i))
                    || (c.polylines.is_empty() && c.area > 0.0);
                ao.push(open.to_string());
                points.push(metric, c);
            }
            ctx.file(
                format!("exposure_contours_{metric}.geojson"),
                report::contours_geojson(&contours, metric),
            );
            if !svg_done {
                ctx.file(
                    "exposure_map.svg",
                    report::map::footprint_svg(
                        &field,
                        &contours,
                        &[],
                        &format!("{} exposure", metric.to_uppercase()),
                    ),
                );
                svg_done = true;
            }
        }
        ctx.output("contours", points.table())?;
        ctx.output(
            "contour_areas",
            Table::new("")
                .with(Column::text("metric", am))
                .with(Column::real("level", Dim::None, al))
                .with(Column::real("area", Dim::Area, aa))
                .with(Column::text("open", ao)),
        )
    }
}
