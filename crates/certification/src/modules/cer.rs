//! CER: certification levels, limits, margins and each chapter's verdict
//! from the EPNLs of a deck (ICAO Annex 16 Vol. I Chapters 3, 4, 14).
//!
//! # Inputs
//! - `epnl` (one or more tables from EFF: `observer, epnl_epndb` [,
//!   `component`, `complete`]). A table with a `component` column (EPNL per
//!   noise component, SUM → LEV → EFF) contributes only the rows of the
//!   component named by `component` (default `total`, the whole aircraft);
//!   a table without that component is an error. The flyover and approach levels are those of the
//!   observers named by `flyover` and `approach`; the lateral level is the
//!   maximum over the observers whose name starts with `lateral` (the
//!   lateral search line, e.g. from CPT), found by
//!   [`crate::points::lateral_maximum`] per side (sign of y) and taken from
//!   the higher side.
//! - `observers` (optional, one or more tables: `observer, x_m, y_m`, e.g.
//!   CPT's): the observers' positions; needed when there are several
//!   lateral observers.
//!
//! # Outputs
//! - `certification`: one row per chapter and point: `point, epnl_epndb,
//!   limit_epndb, margin_epndb, chapter, observer, x_m, y_m` (margin =
//!   limit − EPNL; `x_m, y_m` 0 when no observers table gives them).
//! - `compliance`: one row per chapter: `chapter, far36_stage, points,
//!   cumulative_margin_epndb, required_cumulative_epndb, result, notes`
//!   (`result` is `pass`, `fail`, or `incomplete` when a point has no
//!   level; `notes` says why, `;`-separated).
//! - `lateral_search`: one row per side searched: `side, stations,
//!   from_x_m, to_x_m, max_observer, max_x_m, max_epnl_epndb,
//!   resolution_m, peak_x_m, peak_epnl_epndb, bracketed, near_max_from_x_m,
//!   near_max_to_x_m`. The certification
//!   level is the highest *computed* EPNL (`max_epnl_epndb`); `peak_*` is
//!   the vertex of the parabola through it and its neighbours, an estimate
//!   of how much a finer line would add; `resolution_m` is half the station
//!   spacing there. `bracketed = false` (maximum at an end of the line) is
//!   also a warning: extend the line. `near_max_*` are the first and
//!   last stations within 0.5 EPNdB of the maximum: a wide stretch means the
//!   line's maximum is a plateau and its position is defined only that
//!   well, whatever the station spacing.
//!
//! A one-screen summary goes to stderr after the run's tables are written,
//! as a note of the run (`Context::note`), not a warning: `--quiet`
//! silences it, the run's summary line does not count it and the
//! manifest's `warning_messages` do not list it. The same text is written
//! as `certification_summary.txt` (listed in the manifest's files).
//!
//! - `takeoff_path` (optional: `time_s, altitude_m, flight_path_angle_deg,
//!   power_setting`, or without `power_setting` and a `takeoff_power`
//!   table `time_s, power_setting` such as JTO's `source_variables`, each
//!   row's value held until the next): checked by [`crate::procedure::check_takeoff`]
//!   (cutback not below the Annex's height for the number of engines;
//!   climb gradient ≥ 4 % from 5 s after the cutback); what it finds is a
//!   warning and a line of the summary, and the cutback is reported.
//! - `approach_path` (optional: `x_m, altitude_m`): its height over the
//!   approach observer (reference 120 m) and descent angle there (3° ±
//!   0.5°), by [`crate::procedure::check_approach`]; needs the approach
//!   observer's position.
//!
//! Parameters: `mass` (maximum takeoff mass, 1 kg … 1e6 kg; limits of
//! [`crate::limits`]), `engines` (1 … 8), `flyover`, `approach`,
//! `lateral` (observer names / prefix), `component` (default `total`),
//! `chapters` (default all three).
//! Rules: [`crate::compliance`].

use anopp_core::schema;
use std::collections::BTreeMap;

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::table::{Column, Table};
use anopp_core::units::{Dim, UnitSystem};
use anopp_core::{Error, Result};

use crate::compliance::verdict;
use crate::limits::{limit, Chapter, Point};
use crate::points::{lateral_maximum, LateralMaximum};

pub struct Cer;

const CHAPTERS: &[&str] = &["3", "4", "14"];

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "mass",
        ParamKind::Real(Dim::Mass),
        ParamDefault::Required,
        "maximum takeoff mass of the aeroplane",
    )
    .range(1.0, 1.0e6, Severity::Error),
    ParamSpec::new(
        "engines",
        ParamKind::Int,
        ParamDefault::Required,
        "number of engines (the flyover limit and the cutback height depend on it)",
    )
    .range(1.0, 8.0, Severity::Error),
    ParamSpec::new(
        "flyover",
        ParamKind::Text,
        ParamDefault::Text("flyover"),
        "observer whose EPNL is the flyover level",
    ),
    ParamSpec::new(
        "approach",
        ParamKind::Text,
        ParamDefault::Text("approach"),
        "observer whose EPNL is the approach level",
    ),
    ParamSpec::new(
        "lateral",
        ParamKind::Text,
        ParamDefault::Text("lateral"),
        "prefix of the lateral observers (the search line); the level is their maximum",
    ),
    ParamSpec::new(
        "component",
        ParamKind::Text,
        ParamDefault::Text("total"),
        "the component whose EPNL is judged, in an epnl table with a `component` column (SUM → LEV → EFF); tables without the column are taken whole",
    ),
    ParamSpec::new(
        "chapters",
        ParamKind::TextList,
        ParamDefault::Optional,
        "Annex 16 chapters to judge, of \"3\", \"4\", \"14\" (default all three)",
    ),
];

const INPUTS: &[TableSlot] = &[
    TableSlot::required(
        "epnl",
        "epnl",
        "observer, epnl_epndb [, component, complete] (EFF; several tables allowed; with a `component` column only the rows of `component` are used)",
    ),
    TableSlot::optional(
        "observers",
        "observers",
        "observer, x_m, y_m (positions, e.g. CPT's; several tables allowed)",
    ),
    TableSlot::optional(
        "takeoff_path",
        "takeoff_path",
        "time_s, altitude_m, flight_path_angle_deg [, power_setting]: the takeoff path, checked against the reference procedure (cutback height, 4 % climb gradient after cutback)",
    ),
    TableSlot::optional(
        "approach_path",
        "approach_path",
        "x_m, altitude_m: the approach path, checked over the approach point (height, 3° ± 0.5°)",
    ),
    TableSlot::optional(
        "takeoff_power",
        "takeoff_power",
        "time_s, power_setting (e.g. JTO's source_variables) when the takeoff path has no power_setting column",
    ),
];

const OUTPUTS: &[TableSlot] = &[
    TableSlot::required(
        "certification",
        "certification",
        "point, epnl_epndb, limit_epndb, margin_epndb, chapter, observer, x_m, y_m",
    ),
    TableSlot::required(
        "compliance",
        "compliance",
        "chapter, far36_stage, points, cumulative_margin_epndb, required_cumulative_epndb, result, notes",
    ),
    TableSlot::required(
        "lateral_search",
        "lateral_search",
        "side, stations, from_x_m, to_x_m, max_observer, max_x_m, max_epnl_epndb, resolution_m, peak_x_m, peak_epnl_epndb, bracketed, near_max_from_x_m, near_max_to_x_m",
    ),
];

fn chapters(p: &Params) -> Result<Vec<Chapter>> {
    let Some(list) = p.text_list("chapters")? else {
        return Ok(Chapter::ALL.to_vec());
    };
    let mut out = Vec::new();
    for c in list {
        let ch = match c.trim_start_matches("chapter-") {
            "3" => Chapter::Ch3,
            "4" => Chapter::Ch4,
            "14" => Chapter::Ch14,
            other => {
                return Err(Error::input(format!(
                    "{}: expected chapters of {}, found \"{other}\"",
                    p.where_("chapters"),
                    CHAPTERS.join(", ")
                )))
            }
        };
        if !out.contains(&ch) {
            out.push(ch);
        }
    }
    if out.is_empty() {
        return Err(Error::input(format!(
            "{}: no chapter given",
            p.where_("chapters")
        )));
    }
    Ok(out)
}

fn required_cumulative(ch: Chapter) -> f64 {
    match ch {
        Chapter::Ch3 => 0.0,
        Chapter::Ch4 => 10.0,
        Chapter::Ch14 => 17.0,
    }
}

/// A level used for a point: the observer, its position, its EPNL.
#[derive(Debug, Clone)]
struct Level {
    observer: String,
    x: f64,
    y: f64,
    epnl: f64,
}

struct SideSearch {
    side: &'static str,
    names: Vec<String>,
    from: f64,
    to: f64,
    max: LateralMaximum,
}

impl Module for Cer {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "CER",
            title: "certification levels, limits and margins (ICAO Annex 16 Vol. I Ch. 3, 4, 14)",
            section: "9.1",
            summary: "Takes the EPNLs computed in the deck at the three reference points (flyover and approach by observer name, lateral as the maximum along the observers named lateral…, per side, with its position and resolution) and writes `certification` (point, epnl_epndb, limit_epndb, margin_epndb, chapter, observer, x_m, y_m: margin = limit − EPNL), `compliance` (per chapter: cumulative margin, pass/fail/incomplete and why) and `lateral_search`, and a summary on stderr. From per-component EPNL tables (a `component` column: SUM → LEV → EFF) it judges the rows of `component` (default `total`, the whole aircraft). Limits of Annex 16 Vol. I Ch. 3 (= FAR 36 Stage 3; Ch. 4 uses them) from the anchor points (lateral 94 at ≤ 35 t to 103 at ≥ 400 t; approach 98 at ≤ 35 t to 105 at ≥ 280 t; flyover 89 up to 48.125 / 28.615 / 20.234 t for ≤ 2 / 3 / ≥ 4 engines, +4 per doubling to 101 / 104 / 106 at ≥ 385 t), Ch. 14 (= Stage 5) with the low-mass lines below 8.618 t. Rules: Ch. 3 trade-offs (one or two points over, ≤ 2 each, ≤ 3 in sum, offset elsewhere); Ch. 4 no point over, cumulative ≥ 10, any two ≥ 2; Ch. 14 every point ≥ 1 below, cumulative ≥ 17. Levels unrounded. Sources: 14 CFR 36 App. B (current eCFR): Stage 3 anchors §B36.5(c) (harmonised with the Annex), trade-offs §B36.6, reference points §B36.3, reference day §B36.7(a)(5) (1013.25 hPa, 25 °C, 70 %, zero wind, homogeneous), approach speed V_REF + 10 kt §B36.7(c)(2); Stage 4 (70 FR 38741) and Stage 5 (82 FR 46123) cumulative rules; Ch. 14's per-point rule (≥ 1 below) from pyNA, confirmed by the FAA's Stage 5 NPRM (81 FR 1923: \"at least 1 EPNdB less than the maximum permitted noise levels for Chapter 3 airplanes\"), which also confirms the 8 618 kg knee; microphones at 1.2 m per 14 CFR 36 §A36.3.5.2. Still unverified (searched, not found; 14 CFR 36 §B36.5(d)-(e) incorporate Annex 16 §4.4 and §14.4 by reference without restating them): Ch. 4's no-exceedance and any-two-points rules, the values of Ch. 14's lines below 8.618 t (pyNA only) (details: the certification crate docs, limits.rs and compliance.rs). The summary on stderr is a note, not a warning: printed after the tables are written (not with --quiet), not counted as a warning nor listed in the manifest; the same text is `certification_summary.txt`.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        chapters(p)?;
        Ok(Vec::new())
    }
    /// A LOADed table bound to an input: the columns run reads from it
    /// (`takeoff_power` is read only when the takeoff path lacks
    /// `power_setting`, so it is left to run).
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        match role {
            "observers" => {
                t.text(schema::OBSERVER)?;
                t.real(schema::X_M)?;
                t.real(schema::Y_M)?;
            }
            "epnl" => {
                if t.has("component") {
                    t.text("component")?;
                }
                t.text(schema::OBSERVER)?;
                t.real(schema::EPNL_EPNDB)?;
                if t.has("complete") {
                    t.text("complete")?;
                }
            }
            "takeoff_path" => {
                t.real(schema::TIME_S)?;
                if t.has("power_setting") {
                    t.real("power_setting")?;
                }
                t.real(schema::ALTITUDE_M)?;
                t.real("flight_path_angle_deg")?;
            }
            "approach_path" => {
                t.real(schema::X_M)?;
                t.real(schema::ALTITUDE_M)?;
            }
            _ => {}
        }
        Ok(())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let mass_t = p.real("mass")? / 1000.0;
        let engines = p.int("engines")? as u32;
        let chapters = chapters(p)?;
        let mut warnings = Vec::new();

        // Positions.
        let mut pos: BTreeMap<String, (f64, f64)> = BTreeMap::new();
        if ctx.try_input("observers")?.is_some() {
            for (_, t) in ctx.inputs("observers")? {
                let names = t.text(schema::OBSERVER)?;
                let (x, y) = (t.real(schema::X_M)?, t.real(schema::Y_M)?);
                for i in 0..t.rows() {
                    pos.insert(names[i].clone(), (x[i], y[i]));
                }
            }
        }
        // Levels, in the order of the tables.
        let mut levels: Vec<Level> = Vec::new();
        let component = p.text("component")?;
        for (name, t) in ctx.inputs("epnl")? {
            // Per-component EPNL (SUM → LEV → EFF): certification judges one
            // component, the aircraft's `total` unless the deck says otherwise.
            let picked;
            let t = if t.has("component") {
                let comp = t.text("component")?;
                if !comp.iter().any(|c| c == component) {
                    let mut found = comp.clone();
                    found.sort();
                    found.dedup();
                    return Err(Error::input(format!(
                        "{}: table `{name}` has a `component` column without `{component}` (found {}); set `component` to the one to judge",
                        p.where_("component"),
                        found.join(", ")
                    )));
                }
                let keep: Vec<bool> = comp.iter().map(|c| c == component).collect();
                picked = t.filter_rows(&keep);
                &picked
            } else {
                t
            };
            let obs = t.text(schema::OBSERVER)?;
            let e = t.real(schema::EPNL_EPNDB)?;
            let complete = t.opt_text("complete")?;
            for i in 0..t.rows() {
                if levels.iter().any(|l| l.observer == obs[i]) {
                    return Err(Error::input(format!(
                        "{}: observer `{}` has an EPNL in more than one input table (second in `{name}`)",
                        ctx.label, obs[i]
                    )));
                }
                if let Some(c) = &complete {
                    if c[i] == "false" {
                        warnings.push(format!(
                            "observer {}: its EPNL is incomplete (a 10-dB-down point outside the record; table `{name}`)",
                            obs[i]
                        ));
                    }
                }
                let (x, y) = pos.get(&obs[i]).copied().unwrap_or((0.0, 0.0));
                levels.push(Level {
                    observer: obs[i].clone(),
                    x,
                    y,
                    epnl: e[i],
                });
            }
        }

        let by_name = |n: &str| levels.iter().find(|l| l.observer == n).cloned();
        let flyover = by_name(p.text("flyover")?);
        let approach = by_name(p.text("approach")?);

        // Lateral search, per side.
        let prefix = p.text("lateral")?;
        let lat: Vec<&Level> = levels
            .iter()
            .filter(|l| l.observer.starts_with(prefix))
            .collect();
        if lat.len() > 1 {
            if let Some(l) = lat.iter().find(|l| !pos.contains_key(&l.observer)) {
                return Err(Error::input(format!(
                    "{}: {} lateral observers, but no position for `{}`: bind an `observers` table (observer, x_m, y_m), e.g. CPT's",
                    ctx.label,
                    lat.len(),
                    l.observer
                )));
            }
        }
        let mut searches: Vec<SideSearch> = Vec::new();
        for (side, keep) in [("left", true), ("right", false)] {
            let mut on: Vec<&&Level> = lat.iter().filter(|l| (l.y >= 0.0) == keep).collect();
            if on.is_empty() {
                continue;
            }
            on.sort_by(|a, b| a.x.total_cmp(&b.x));
            let x: Vec<f64> = on.iter().map(|l| l.x).collect();
            let e: Vec<f64> = on.iter().map(|l| l.epnl).collect();
            let max = lateral_maximum(&x, &e)
                .map_err(|e| Error::input(format!("{}: {side} side: {}", ctx.label, e.message)))?;
            if !max.bracketed && on.len() > 1 {
                warnings.push(format!(
                    "the lateral maximum ({side}) is at the end of the searched line (x = {} m): the true maximum may lie beyond; extend the line",
                    max.x_m
                ));
            }
            searches.push(SideSearch {
                side,
                names: on.iter().map(|l| l.observer.clone()).collect(),
                from: x[0],
                to: x[x.len() - 1],
                max,
            });
        }
        let best = searches
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.max.epnl.total_cmp(&b.1.max.epnl).then(b.0.cmp(&a.0)))
            .map(|(_, s)| s);
        let lateral = best.and_then(|s| by_name(&s.names[s.max.index]));

        let found: [Option<Level>; 3] = [lateral, flyover, approach];
        for (i, f) in found.iter().enumerate() {
            if f.is_none() {
                warnings.push(format!(
                    "no {} level (no observer {}): the verdicts are incomplete",
                    Point::ALL[i].name(),
                    match Point::ALL[i] {
                        Point::Lateral => format!("named {prefix}…"),
                        Point::Flyover => format!("`{}`", p.text("flyover")?),
                        Point::Approach => format!("`{}`", p.text("approach")?),
                    }
                ));
            }
        }

        // Tables.
        let mut cert = CertRows::default();
        let mut comp = CompRows::default();
        for &ch in &chapters {
            let mut missing = Vec::new();
            for (i, pt) in Point::ALL.iter().enumerate() {
                match &found[i] {
                    Some(l) => {
                        let lim = limit(ch, *pt, mass_t, engines);
                        cert.push(*pt, ch, l, lim);
                    }
                    None => missing.push(pt.name()),
                }
            }
            if missing.is_empty() {
                let e = [0, 1, 2].map(|i| found[i].as_ref().map_or(0.0, |l| l.epnl));
                let v = verdict(ch, e, mass_t, engines);
                comp.push(
                    ch,
                    3,
                    v.cumulative_margin,
                    if v.pass { "pass" } else { "fail" },
                    v.notes.join("; "),
                );
            } else {
                let sum: f64 = (0..3)
                    .filter_map(|i| {
                        found[i]
                            .as_ref()
                            .map(|l| limit(ch, Point::ALL[i], mass_t, engines) - l.epnl)
                    })
                    .sum();
                comp.push(
                    ch,
                    3 - missing.len(),
                    sum,
                    "incomplete",
                    format!("no level at {}", missing.join(", ")),
                );
            }
        }
        let mut ls = LatRows::default();
        for s in &searches {
            ls.push(s);
        }

        // The takeoff procedure.
        let mut procedure_lines = Vec::new();
        if let Some(t) = ctx.try_input("takeoff_path")? {
            let time = t.real(schema::TIME_S)?;
            // The thrust setting: a column of the path, or JTO's
            // `source_variables` (rows start where it changes: hold each).
            let power: Vec<f64> = if t.has("power_setting") {
                t.real("power_setting")?.to_vec()
            } else if let Some(sv) = ctx.try_input("takeoff_power")? {
                let (ts, ps) = (sv.real(schema::TIME_S)?, sv.real("power_setting")?);
                if ps.is_empty() {
                    // (Checked here: indexing an empty table used to panic.)
                    return Err(Error::input(format!(
                        "{}: the takeoff_power table has no rows",
                        ctx.label
                    )));
                }
                time.iter()
                    .map(|&x| ps[anopp_core::grid::step_index(ts, x).min(ps.len() - 1)])
                    .collect()
            } else {
                return Err(Error::input(format!(
                    "{}: {} has no `power_setting` column; add one or bind `takeoff_power` (time_s, power_setting, e.g. JTO's source_variables)",
                    ctx.label, t.origin
                )));
            };
            let check = crate::procedure::check_takeoff(
                time,
                t.real(schema::ALTITUDE_M)?,
                t.real("flight_path_angle_deg")?,
                &power,
                engines,
            )
            .map_err(|e| Error::input(format!("{}: {}", t.origin, e.message)))?;
            let min = crate::procedure::min_cutback_height_m(engines);
            let len = |x: f64| Dim::Length.from_si(x, ctx.units);
            let lu = Dim::Length.suffix(ctx.units);
            procedure_lines.push(match check.cutback {
                Some((tc, h)) => format!(
                    "  takeoff path: cutback at t = {tc:.2} s, {:.0} {lu} (minimum {:.0} {lu} for {engines} engine(s)); {}",
                    len(h),
                    len(min),
                    if check.problems.is_empty() { "procedure checks pass" } else { "PROCEDURE CHECKS FAIL" }
                ),
                None => "  takeoff path: no cutback (full power throughout)".to_string(),
            });
            for pr in check.problems {
                warnings.push(format!("takeoff path: {pr}"));
                procedure_lines.push(format!("    {pr}"));
            }
        }

        // The approach path over the approach point.
        if let Some(t) = ctx.try_input("approach_path")? {
            let name = p.text("approach")?;
            let (px, _) = pos.get(name).copied().ok_or_else(|| {
                Error::input(format!(
                    "{}: checking the approach path needs the position of observer `{name}`: bind an `observers` table (e.g. CPT's)",
                    ctx.label
                ))
            })?;
            let c = crate::procedure::check_approach(
                t.real(schema::X_M)?,
                t.real(schema::ALTITUDE_M)?,
                px,
            )
            .map_err(|e| Error::input(format!("{}: {}", t.origin, e.message)))?;
            let len = |x: f64| Dim::Length.from_si(x, ctx.units);
            let lu = Dim::Length.suffix(ctx.units);
            procedure_lines.push(format!(
                "  approach path: {:.2}° over the approach point, {:.1} {lu} above it (reference: 3°, 120 m); {}",
                c.glide_deg,
                len(c.height_over_point_m),
                if c.problems.is_empty() { "procedure checks pass" } else { "PROCEDURE CHECKS FAIL" }
            ));
            for pr in c.problems {
                warnings.push(format!("approach path: {pr}"));
                procedure_lines.push(format!("    {pr}"));
            }
        }

        let mut summary = summary_lines(
            mass_t, engines, &found, &searches, &chapters, &comp, ctx.units, &ctx.label,
        );
        summary.extend(procedure_lines);
        for w in warnings {
            ctx.warn(w);
        }
        // The summary is not a warning: a note (printed on stderr after the
        // tables are written, unless --quiet; not counted as a warning nor
        // in the manifest), and the same text as `certification_summary.txt`
        // beside the tables.
        let text = summary.join("\n");
        ctx.file("certification_summary.txt", format!("{text}\n"));
        ctx.note(text);
        let label = ctx.label.clone();
        ctx.output("certification", cert.table(&label))?;
        ctx.output("compliance", comp.table(&label))?;
        ctx.output("lateral_search", ls.table(&label))
    }
}

#[derive(Default)]
struct CertRows {
    point: Vec<String>,
    epnl: Vec<f64>,
    limit: Vec<f64>,
    margin: Vec<f64>,
    chapter: Vec<String>,
    observer: Vec<String>,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl CertRows {
    fn push(&mut self, pt: Point, ch: Chapter, l: &Level, lim: f64) {
        self.point.push(pt.name().into());
        self.epnl.push(l.epnl);
        self.limit.push(lim);
        self.margin.push(lim - l.epnl);
        self.chapter.push(ch.name().into());
        self.observer.push(l.observer.clone());
        self.x.push(l.x);
        self.y.push(l.y);
    }
    fn table(self, origin: &str) -> Table {
        let epn = Dim::EffectivePerceivedNoise;
        Table::new(origin)
            .with(Column::text("point", self.point))
            .with(Column::real("epnl", epn, self.epnl))
            .with(Column::real("limit", epn, self.limit))
            .with(Column::real("margin", epn, self.margin))
            .with(Column::text("chapter", self.chapter))
            .with(Column::text("observer", self.observer))
            .with(Column::real("x", Dim::Length, self.x))
            .with(Column::real("y", Dim::Length, self.y))
    }
}

#[derive(Default)]
struct CompRows {
    chapter: Vec<Chapter>,
    points: Vec<f64>,
    cumulative: Vec<f64>,
    result: Vec<String>,
    notes: Vec<String>,
}

impl CompRows {
    fn push(&mut self, ch: Chapter, n: usize, cum: f64, result: &str, notes: String) {
        self.chapter.push(ch);
        self.points.push(n as f64);
        self.cumulative.push(cum);
        self.result.push(result.into());
        self.notes.push(notes);
    }
    fn table(&self, origin: &str) -> Table {
        let epn = Dim::EffectivePerceivedNoise;
        Table::new(origin)
            .with(Column::text(
                "chapter",
                self.chapter
                    .iter()
                    .map(|c| c.name().to_string())
                    .collect::<Vec<String>>(),
            ))
            .with(Column::text(
                "far36_stage",
                self.chapter
                    .iter()
                    .map(|c| c.far36_stage().to_string())
                    .collect::<Vec<String>>(),
            ))
            .with(Column::real("points", Dim::None, self.points.clone()))
            .with(Column::real(
                "cumulative_margin",
                epn,
                self.cumulative.clone(),
            ))
            .with(Column::real(
                "required_cumulative",
                epn,
                self.chapter
                    .iter()
                    .map(|c| required_cumulative(*c))
                    .collect(),
            ))
            .with(Column::text("result", self.result.clone()))
            .with(Column::text("notes", self.notes.clone()))
    }
}

#[derive(Default)]
struct LatRows {
    side: Vec<String>,
    stations: Vec<f64>,
    from: Vec<f64>,
    to: Vec<f64>,
    observer: Vec<String>,
    x: Vec<f64>,
    epnl: Vec<f64>,
    resolution: Vec<f64>,
    peak_x: Vec<f64>,
    peak_epnl: Vec<f64>,
    bracketed: Vec<String>,
    near_from: Vec<f64>,
    near_to: Vec<f64>,
}

impl LatRows {
    fn push(&mut self, s: &SideSearch) {
        self.side.push(s.side.into());
        self.stations.push(s.names.len() as f64);
        self.from.push(s.from);
        self.to.push(s.to);
        self.observer.push(s.names[s.max.index].clone());
        self.x.push(s.max.x_m);
        self.epnl.push(s.max.epnl);
        self.resolution.push(s.max.resolution_m);
        self.peak_x.push(s.max.peak_x_m);
        self.peak_epnl.push(s.max.peak_epnl);
        self.bracketed.push(s.max.bracketed.to_string());
        self.near_from.push(s.max.near_from_x_m);
        self.near_to.push(s.max.near_to_x_m);
    }
    fn table(self, origin: &str) -> Table {
        let epn = Dim::EffectivePerceivedNoise;
        let len = Dim::Length;
        Table::new(origin)
            .with(Column::text("side", self.side))
            .with(Column::real("stations", Dim::None, self.stations))
            .with(Column::real("from_x", len, self.from))
            .with(Column::real("to_x", len, self.to))
            .with(Column::text("max_observer", self.observer))
            .with(Column::real("max_x", len, self.x))
            .with(Column::real("max_epnl", epn, self.epnl))
            .with(Column::real("resolution", len, self.resolution))
            .with(Column::real("peak_x", len, self.peak_x))
            .with(Column::real("peak_epnl", epn, self.peak_epnl))
            .with(Column::text("bracketed", self.bracketed))
            .with(Column::real("near_max_from_x", len, self.near_from))
            .with(Column::real("near_max_to_x", len, self.near_to))
    }
}

#[allow(clippy::too_many_arguments)]
fn summary_lines(
    mass_t: f64,
    engines: u32,
    found: &[Option<Level>; 3],
    searches: &[SideSearch],
    chapters: &[Chapter],
    comp: &CompRows,
    units: UnitSystem,
    label: &str,
) -> Vec<String> {
    let len = |x: f64| Dim::Length.from_si(x, units);
    let lu = Dim::Length.suffix(units);
    let mu = Dim::Mass.suffix(units);
    let mut out = vec![format!(
        "{label}: certification summary, MTOM {} {mu}, {engines} engine(s), ICAO Annex 16 Vol. I",
        anopp_core::csvio::format_number_digits(Dim::Mass.from_si(mass_t * 1000.0, units), Some(6))
    )];
    out.push(format!(
        "  {:<9} {:>8} {:>8} {:>8} {:>8} {:>8}  observer",
        "point", "EPNL", "Ch3/4", "margin", "Ch14", "margin"
    ));
    for (i, f) in found.iter().enumerate() {
        let pt = Point::ALL[i];
        match f {
            Some(l) => {
                let l3 = limit(Chapter::Ch3, pt, mass_t, engines);
                let l14 = limit(Chapter::Ch14, pt, mass_t, engines);
                out.push(format!(
                    "  {:<9} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2}  {} ({:.0}, {:.0}) {lu}",
                    pt.name(),
                    l.epnl,
                    l3,
                    l3 - l.epnl,
                    l14,
                    l14 - l.epnl,
                    l.observer,
                    len(l.x),
                    len(l.y)
                ));
            }
            None => out.push(format!(
                "  {:<9} {:>8}  (no level computed)",
                pt.name(),
                "—"
            )),
        }
    }
    for s in searches {
        out.push(format!(
            "  lateral search ({}): {} stations, x = {:.0} … {:.0} {lu}; maximum at x = {:.0} {lu} (± {:.0} {lu}){}; parabola vertex x = {:.0} {lu}, {:.2} EPNdB; within 0.5 EPNdB of it from x = {:.0} to {:.0} {lu}",
            s.side,
            s.names.len(),
            len(s.from),
            len(s.to),
            len(s.max.x_m),
            len(s.max.resolution_m),
            if s.max.bracketed { "" } else { " AT THE END OF THE LINE" },
            len(s.max.peak_x_m),
            s.max.peak_epnl,
            len(s.max.near_from_x_m),
            len(s.max.near_to_x_m)
        ));
    }
    for (i, ch) in chapters.iter().enumerate() {
        out.push(format!(
            "  {:<10} ({}): cumulative margin {:>6.2} EPNdB (needs ≥ {:>2}) {}{}",
            ch.name(),
            ch.far36_stage(),
            comp.cumulative[i],
            required_cumulative(*ch),
            comp.result[i].to_uppercase(),
            if comp.notes[i].is_empty() {
                String::new()
            } else {
                format!(": {}", comp.notes[i])
            }
        ));
    }
    out
}
