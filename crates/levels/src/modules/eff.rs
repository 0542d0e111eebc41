//! EFF as a deck module (manual 6.2); see [`super`] for the tables.

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema;
use anopp_core::table::{Column, Labels, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use crate::eff::{effective_noise, EffOptions, TenDbWindow};

use super::lev::observers;

pub struct Eff;

/// EFF's parameters (shared with the footprint module).
pub const EFF_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "bandsharing",
        ParamKind::Bool,
        ParamDefault::Bool(false),
        "Annex 16 bandsharing adjustment of PNLTM (needs tone_correction_db in the levels table)",
    ),
    ParamSpec::new(
        "window",
        ParamKind::Choice(&["first-last", "contiguous"]),
        ParamDefault::Text("first-last"),
        "10-dB-down limits: first and last samples within 10 dB of PNLTM (Annex 16 wording, default), or the unbroken run around PNLTM (NOTES 6.2)",
    ),
    ParamSpec::new("down", ParamKind::Real(Dim::Decibel), ParamDefault::Real(10.0), "dB below PNLTM bounding the window")
        .range(1.0, 30.0, Severity::Error),
    ParamSpec::new(
        "reference_duration",
        ParamKind::Real(Dim::Time),
        ParamDefault::Real(10.0),
        "reference duration T0 of the EPNL sum",
    )
    .range(0.1, 100.0, Severity::Error),
];
const EFF_INPUTS: &[TableSlot] = &[TableSlot::required(
    "levels",
    "levels",
    "observer, time_s, pnlt_tpndb [, la_dba, tone_correction_db]",
)];
const EFF_OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "epnl",
    "epnl",
    "observer, epnl_epndb, pnltm_tpndb, t_pnltm_s, t_10db_start_s, t_10db_end_s, duration_correction_db, sel_dba, lamax_dba, pnlt_initial_tpndb, pnlt_final_tpndb, complete",
)];

/// The `epnl` table of a `levels` table; warnings are returned.
pub fn epnl_table(t: &Table, opts: &EffOptions) -> Result<(Table, Vec<String>)> {
    let obs = observers(t)?;
    let time = t.real(schema::TIME_S)?;
    let pnlt = t.real(schema::PNLT_TPNDB)?;
    let la = t.opt_real(schema::LA_DBA)?;
    let tc = t.opt_real(schema::TONE_CORRECTION_DB)?;
    if opts.bandsharing && tc.is_none() {
        return Err(Error::input(format!(
            "{}: bandsharing needs a `tone_correction_db` column",
            t.origin
        )));
    }
    let comp = t.opt_text(schema::COMPONENT)?;
    // (observer, component) pairs in order of first appearance.
    let key = |i: usize| (obs[i].as_str(), comp.as_ref().map_or("", |c| c[i].as_str()));
    let mut order: Vec<(&str, &str)> = Vec::new();
    for i in 0..obs.len() {
        if !order.contains(&key(i)) {
            order.push(key(i));
        }
    }
    let mut warnings = Vec::new();
    let mut c: [Vec<f64>; 10] = Default::default();
    let mut complete = Vec::new();
    for &(o, k) in &order {
        let label = if comp.is_some() {
            format!("observer {o}, component {k}")
        } else {
            format!("observer {o}")
        };
        let mut rows: Vec<usize> = (0..obs.len()).filter(|&i| key(i) == (o, k)).collect();
        rows.sort_by(|&a, &b| time[a].total_cmp(&time[b]));
        let ts: Vec<f64> = rows.iter().map(|&i| time[i]).collect();
        let ps: Vec<f64> = rows.iter().map(|&i| pnlt[i]).collect();
        let ls: Vec<f64> = la.map_or(Vec::new(), |l| rows.iter().map(|&i| l[i]).collect());
        let cs: Option<Vec<f64>> = tc.map(|v| rows.iter().map(|&i| v[i]).collect());
        let e = effective_noise(&ts, &ps, &ls, opts, cs.as_deref())
            .map_err(|e| Error::input(format!("{}: {label}: {e}", t.origin)))?;
        for w in &e.warnings {
            warnings.push(format!("{label}: {w}"));
        }
        let row = [
            e.epnl_epndb,
            e.pnltm_tpndb,
            e.t_pnltm_s,
            e.t_10db_start_s,
            e.t_10db_end_s,
            e.duration_correction_db,
            e.sel_dba.unwrap_or(0.0),
            e.lamax_dba.unwrap_or(0.0),
            e.pnlt_initial,
            e.pnlt_final,
        ];
        for (col, v) in c.iter_mut().zip(row) {
            col.push(v);
        }
        complete.push(e.complete.to_string());
    }
    let [epnl, pnltm, tm, t0, t1, d, sel, lamax, pi, pf] = c;
    let mut out = Table::new("").with(Column::text(
        "observer",
        order.iter().map(|(o, _)| *o).collect::<Labels>(),
    ));
    if comp.is_some() {
        out.push(Column::text(
            "component",
            order.iter().map(|(_, k)| *k).collect::<Labels>(),
        ));
    }
    let mut out = out
        .with(Column::real("epnl", Dim::EffectivePerceivedNoise, epnl))
        .with(Column::real("pnltm", Dim::TonePerceivedNoise, pnltm))
        .with(Column::real("t_pnltm", Dim::Time, tm))
        .with(Column::real("t_10db_start", Dim::Time, t0))
        .with(Column::real("t_10db_end", Dim::Time, t1))
        .with(Column::real("duration_correction", Dim::Decibel, d));
    if la.is_some() {
        out.push(Column::real("sel", Dim::DecibelA, sel));
        out.push(Column::real("lamax", Dim::DecibelA, lamax));
    } else {
        warnings.push(format!(
            "{}: no la_dba column: SEL and L_Amax are not written",
            t.origin
        ));
    }
    out.push(Column::real("pnlt_initial", Dim::TonePerceivedNoise, pi));
    out.push(Column::real("pnlt_final", Dim::TonePerceivedNoise, pf));
    out.push(Column::text("complete", complete));
    Ok((out, warnings))
}

/// EFF options from its parameters.
pub fn eff_options(p: &Params) -> Result<EffOptions> {
    Ok(EffOptions {
        bandsharing: p.bool("bandsharing")?,
        window: if p.text("window")? == "contiguous" {
            TenDbWindow::Contiguous
        } else {
            TenDbWindow::FirstLast
        },
        down_db: p.real("down")?,
        reference_duration_s: p.real("reference_duration")?,
        max_step_s: None,
    })
}

impl Module for Eff {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "EFF",
            title: "Effective Noise Module",
            section: "6.2",
            summary: "EPNL by the ICAO Annex 16 sum EPNL = 10 log10((1/T0) Σ 10^(PNLT/10) Δt) over the 10-dB-down \
             window (NOTES 6.2; T0 = 10 s), with PNLTM and its time, the window limits, the duration \
             correction EPNL - PNLTM, SEL and L_Amax from the L_A history, and the initial and final PNLT \
             (the manual's quality check). Uneven time steps weight each sample by half the interval to its \
             neighbours. A window cut off by the record is flagged (complete = false) and warned about. \
             Levels with a `component` column give one row per observer and component.",
            params: EFF_PARAMS,
            inputs: EFF_INPUTS,
            outputs: EFF_OUTPUTS,
        }
    }
    /// A LOADed levels table (a measured PNLT history) is read as run
    /// reads it.
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        match role {
            "levels" => epnl_table(t, &eff_options(p)?).map(|_| ()),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let opts = eff_options(ctx.params)?;
        let t = ctx.input("levels")?;
        if t.rows() == 0 {
            ctx.warn(format!("{}: no rows: the epnl table is empty", t.origin));
        }
        let (out, warnings) = epnl_table(t, &opts)?;
        for w in warnings {
            ctx.warn(w);
        }
        ctx.output("epnl", out)
    }
}
