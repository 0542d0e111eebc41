//! LEV as a deck module (manual 6.1); see [`super`] for the tables.

use anopp_core::schema;
use rayon::prelude::*;
use std::collections::BTreeMap;

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::table::{Column, Labels, LabelsBuilder, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use super::P_REF2;
use crate::spectrum::PreparedBands;
use crate::tone::ToneMethod;

pub struct Lev;

/// LEV's parameters (shared with the footprint module).
pub const LEV_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "tone_correction",
        ParamKind::Choice(&["icao-annex16", "anopp-1982"]),
        ParamDefault::Text("icao-annex16"),
        "PNLT tone correction: ICAO Annex 16 Vol. I App. 2 (default, certification practice) or the manual's 1982 second-difference method",
    ),
    ParamSpec::new(
        "ignore_tones_below",
        ParamKind::Real(Dim::Frequency),
        ParamDefault::Real(0.0),
        "Annex 16: disregard tone corrections of bands with nominal frequency below this (800 Hz as Annex 16 allows; ANOPP's STCA run behaves as 1000 Hz)",
    )
    .range(0.0, 10000.0, Severity::Error),
];

const LEV_INPUTS: &[TableSlot] = &[TableSlot::required(
    "spectra",
    "received_spectra",
    "observer, time_s, band_hz, spl_db (several tables are summed on energy)",
)];
const LEV_OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "levels",
    "levels",
    "observer, time_s, oaspl_db, la_dba, ld_dbd, pnl_pndb, pnlt_tpndb, tone_correction_db, tone_band_hz",
)];

/// The tone method of LEV's parameters.
pub fn tone_method(p: &Params) -> Result<ToneMethod> {
    Ok(match p.text("tone_correction")? {
        "anopp-1982" => {
            if p.real("ignore_tones_below")? > 0.0 {
                return Err(Error::input(format!(
                    "{}: applies to the Annex 16 method only",
                    p.where_("ignore_tones_below")
                )));
            }
            ToneMethod::Anopp1982
        }
        _ => ToneMethod::IcaoAnnex16 {
            ignore_below_hz: p.real("ignore_tones_below")?,
        },
    })
}

/// Observer names of a table: a text column, or numbers written as text.
pub(super) fn observers(t: &Table) -> Result<Vec<String>> {
    t.text(schema::OBSERVER)
}

/// Key of a time value: its bits (times are copied, never recomputed).
fn time_key(t: f64) -> u64 {
    (t + 0.0).to_bits()
}

/// The `component` column of a table, if any; several tables must agree
/// on having one.
fn components_of(tables: &[&Table]) -> Result<Option<Vec<Labels>>> {
    let with: Vec<bool> = tables.iter().map(|t| t.has(schema::COMPONENT)).collect();
    if with.iter().all(|w| !w) {
        return Ok(None);
    }
    if let Some(i) = with.iter().position(|w| !w) {
        let j = with.iter().position(|w| *w).unwrap_or(0);
        return Err(Error::input(format!(
            "{} has no `component` column, but {} has: give every table its component (PRO `component`)",
            tables[i].origin, tables[j].origin
        )));
    }
    tables
        .iter()
        .map(|t| t.labels(schema::COMPONENT))
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// Index of `name` in `order`, appended when new.
fn index_of(order: &mut Vec<String>, name: &str) -> usize {
    match order.iter().position(|o| o == name) {
        Some(i) => i,
        None => {
            order.push(name.to_string());
            order.len() - 1
        }
    }
}

/// Levels of every (observer, \[component,\] time) spectrum of the summed
/// tables.
pub fn levels_table(tables: &[&Table], method: ToneMethod) -> Result<Table> {
    let mut observer_order: Vec<String> = Vec::new();
    let mut component_order: Vec<String> = Vec::new();
    let components = components_of(tables)?;
    // (observer index, component index, time) -> band number -> mean-square
    // pressure (Pa²).
    let mut spectra: BTreeMap<(usize, usize, u64), BTreeMap<i32, f64>> = BTreeMap::new();
    let mut times: BTreeMap<u64, f64> = BTreeMap::new();
    for (ti, t) in tables.iter().enumerate() {
        let obs = t.labels(schema::OBSERVER)?;
        let comp = components.as_ref().map(|c| &c[ti]);
        let time = t.real(schema::TIME_S)?;
        let band = t.real(schema::BAND_HZ)?;
        let msp = super::BandMsp::of(t)?;
        // Rows come in runs of one spectrum: the previous row's band
        // number, names and spectrum are reused while they repeat.
        let mut last_band = super::BandNumbers::new();
        let mut last_names: Option<(usize, usize, usize)> = None; // (row, oi, ci)
        let mut run_key = None;
        let mut last_time = u64::MAX;
        let mut run: Vec<(i32, f64)> = Vec::new();
        let mut flush = |key: Option<(usize, usize, u64)>, run: &mut Vec<(i32, f64)>| {
            if let Some(key) = key {
                let m: &mut BTreeMap<i32, f64> = spectra.entry(key).or_default();
                if m.is_empty() && run.windows(2).all(|w| w[0].0 < w[1].0) {
                    // A new spectrum with its bands in order (the usual
                    // case), built at once, each value 0 + v as below.
                    *m = run.drain(..).map(|(n, v)| (n, 0.0 + v)).collect();
                } else {
                    for (n, v) in run.drain(..) {
                        *m.entry(n).or_insert(0.0) += v;
                    }
                }
            }
        };
        for r in 0..t.rows() {
            let n = super::row_band_number(t, band, r, &mut last_band)?;
            let (oi, ci) = match last_names {
                Some((q, oi, ci)) if obs[q] == obs[r] && comp.is_none_or(|c| c[q] == c[r]) => {
                    (oi, ci)
                }
                _ => {
                    let oi = index_of(&mut observer_order, &obs[r]);
                    let ci = match comp {
                        Some(c) => index_of(&mut component_order, &c[r]),
                        None => 0,
                    };
                    (oi, ci)
                }
            };
            last_names = Some((r, oi, ci));
            let key = (oi, ci, time_key(time[r]));
            if run_key != Some(key) {
                flush(run_key, &mut run);
                run_key = Some(key);
            }
            if time[r].to_bits() != last_time {
                times.insert(key.2, time[r]);
                last_time = time[r].to_bits();
            }
            run.push((n, msp.at(r)));
        }
        flush(run_key, &mut run);
    }
    let n = spectra.len();
    let mut cols: [Vec<f64>; 8] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut names = LabelsBuilder::with_capacity(n);
    let mut comp_names = LabelsBuilder::with_capacity(n);
    // BTreeMap order is (observer, component, time bits); positive times
    // sort by bits, so sort times numerically per observer explicitly.
    let mut keys: Vec<(usize, usize, u64)> = spectra.keys().copied().collect();
    keys.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.cmp(&b.1))
            .then(times[&a.2].total_cmp(&times[&b.2]))
    });
    // Each spectrum's levels, on the run's workers in chunks of the
    // histories; each chunk prepares its band set itself (the first error
    // in key order is the one a single pass gives: a band set's first
    // spectrum is checked in full wherever it falls).
    let level_rows = |keys: &[(usize, usize, u64)]| -> Result<Vec<[f64; 8]>> {
        let mut prepared: Option<PreparedBands> = None;
        keys.iter()
            .map(|key| {
                let bands_map = &spectra[key];
                let bands_hz: Vec<f64> = bands_map
                    .keys()
                    .map(|&n| crate::bands::nominal_of(n).unwrap_or(0.0))
                    .collect();
                let energy: Vec<f64> = bands_map.values().map(|&ms| ms / P_REF2).collect();
                let time = times[&key.2];
                // The band set is checked and prepared once while it
                // repeats (it does for every spectrum of a history).
                let lv = match &prepared {
                    Some(p) if p.bands_hz() == bands_hz.as_slice() => {
                        p.levels_of_energies(&energy, method)
                    }
                    _ => PreparedBands::new(&bands_hz).and_then(|p| {
                        prepared.insert(p).levels_of_energies(&energy, method)
                    }),
                }
                .map_err(|e| {
                    Error::input(format!(
                        "observer {}, time {time} s: {e}",
                        observer_order[key.0]
                    ))
                })?;
                let row = [
                    time,
                    lv.oaspl_db,
                    lv.la_dba,
                    lv.ld_dbd,
                    lv.pnl_pndb,
                    lv.pnlt_tpndb,
                    lv.tone_correction_db,
                    lv.tone_band_hz.unwrap_or(0.0),
                ];
                if let Some(i) = row.iter().position(|x| !x.is_finite()) {
                    let what = [
                        "time",
                        "OASPL",
                        "L_A",
                        "L_D",
                        "PNL",
                        "PNLT",
                        "C",
                        "tone band",
                    ][i];
                    return Err(Error::input(format!(
                        "observer {}, time {time} s: {what} is not finite (a spectrum with no energy in the bands it needs)",
                        observer_order[key.0]
                    )));
                }
                Ok(row)
            })
            .collect()
    };
    let chunk = keys
        .len()
        .div_ceil(4 * rayon::current_num_threads())
        .max(64);
    let chunks: Vec<Result<Vec<[f64; 8]>>> = keys.par_chunks(chunk).map(level_rows).collect();
    for (rows, keys) in chunks.into_iter().zip(keys.chunks(chunk)) {
        for (row, key) in rows?.into_iter().zip(keys) {
            for (c, v) in cols.iter_mut().zip(row) {
                c.push(v);
            }
            names.push(&observer_order[key.0]);
            if components.is_some() {
                comp_names.push(&component_order[key.1]);
            }
        }
    }
    let [time, oaspl, la, ld, pnl, pnlt, c, tb] = cols;
    let mut out = Table::new("").with(Column::text("observer", names.finish()));
    if components.is_some() {
        out.push(Column::text("component", comp_names.finish()));
    }
    Ok(out
        .with(Column::real("time", Dim::Time, time))
        .with(Column::real("oaspl", Dim::Decibel, oaspl))
        .with(Column::real("la", Dim::DecibelA, la))
        .with(Column::real("ld", Dim::DecibelD, ld))
        .with(Column::real("pnl", Dim::PerceivedNoise, pnl))
        .with(Column::real("pnlt", Dim::TonePerceivedNoise, pnlt))
        .with(Column::real("tone_correction", Dim::Decibel, c))
        .with(Column::real("tone_band", Dim::Frequency, tb)))
}

impl Module for Lev {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "LEV",
            title: "Noise Levels Module",
            section: "6.1",
            summary: "OASPL (eq 1), A- and D-weighted levels (Tables I-II, bands 50 Hz-12.5 kHz), PNL from the noy \
             formula as corrected in NOTES over the 24 bands 50 Hz-10 kHz (eqs 5-7), and PNLT with the \
             ICAO Annex 16 tone correction (default) or the manual's 1982 second-difference method (eqs \
             8-14, Table IV). Input spectra may come from PRO or from measured data LOADed from CSV; \
             several tables are summed on energy first. Tones are corrected in the band that holds them \
             (PRO's `tones` input puts a source's narrow-band tones in the band of their received \
             frequency). Spectra with a `component` column (PRO `component`, \
             SUM) keep their components apart: levels per observer, component and time.",
            params: LEV_PARAMS,
            inputs: LEV_INPUTS,
            outputs: LEV_OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        tone_method(p)?;
        Ok(Vec::new())
    }
    /// A LOADed spectra table (measured spectra) is read as run reads it.
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        match role {
            "spectra" => levels_table(&[t], tone_method(p)?).map(|_| ()),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let method = tone_method(ctx.params)?;
        let inputs = ctx.inputs("spectra")?;
        let tables: Vec<&Table> = inputs.iter().map(|(_, t)| *t).collect();
        if tables.iter().all(|t| t.rows() == 0) {
            ctx.warn("the received spectra have no rows: the levels table is empty");
        }
        let out = levels_table(&tables, method)?;
        ctx.output("levels", out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spectra passed in ⟨p²⟩ with a dB floor (PRO's, SUM's tables) give
    /// the levels of the same spectra in dB at that floor, to rounding: a
    /// band below the floor counts as the floor, in the energy sums and in
    /// the tone procedure alike.
    #[test]
    fn spectra_in_msp_give_the_levels_of_the_spectra_in_db() {
        let bands: Vec<f64> = crate::NOY_BANDS_HZ.to_vec();
        let n = bands.len();
        let mut spl = Vec::new();
        for s in 0..3 {
            for i in 0..n {
                // Levels falling 10 dB a band to below the −100 dB floor,
                // there in a zigzag that would read as tones were it not
                // floored.
                let zigzag = if i > 16 && i % 2 == 0 { -40.0 } else { 0.0 };
                let l = 70.0 - 3.0 * s as f64 - 10.0 * i as f64 + zigzag;
                spl.push(l);
            }
        }
        let floor = -100.0;
        let p2 = P_REF2;
        let times: Vec<f64> = (0..3).flat_map(|s| vec![s as f64 * 0.5; n]).collect();
        let b: Vec<f64> = (0..3).flat_map(|_| bands.clone()).collect();
        let obs = Labels::repeat("x", 3 * n);
        let in_db = Table::new("db")
            .with(Column::text("observer", obs.clone()))
            .with(Column::real("time", Dim::Time, times.clone()))
            .with(Column::real("band", Dim::Frequency, b.clone()))
            .with(Column::real(
                "spl",
                Dim::Decibel,
                spl.iter().map(|l| l.max(floor)).collect(),
            ));
        let mut in_msp = Table::new("msp")
            .with(Column::text("observer", obs))
            .with(Column::real("time", Dim::Time, times))
            .with(Column::real("band", Dim::Frequency, b))
            .with(Column::real(
                "msp",
                Dim::MeanSquarePressure,
                spl.iter().map(|l| p2 * 10f64.powf(l / 10.0)).collect(),
            ));
        in_msp.shown_in_db = Some(floor);
        let method = ToneMethod::default();
        let a = levels_table(&[&in_db], method).unwrap();
        let m = levels_table(&[&in_msp], method).unwrap();
        assert_eq!(a.rows(), 3);
        for c in [
            "oaspl_db",
            "la_dba",
            "ld_dbd",
            "pnl_pndb",
            "pnlt_tpndb",
            "tone_correction_db",
        ] {
            for (x, y) in a.real(c).unwrap().iter().zip(m.real(c).unwrap()) {
                assert!((x - y).abs() < 1e-11, "{c}: {x} vs {y}");
            }
        }
        assert_eq!(
            a.real("tone_band_hz").unwrap(),
            m.real("tone_band_hz").unwrap()
        );
        // A negative mean-square pressure names its row.
        if let anopp_core::ColumnData::Real(v) = &mut in_msp.columns[3].data {
            v.make_mut()[4] = -1.0;
        }
        let e = levels_table(&[&in_msp], method).unwrap_err().message;
        assert!(e.contains("row 5: `msp_pa2` = -1"), "{e}");
    }
}
