//! Per-observer data gathered from the `levels`, `epnl` and (optional)
//! `received_spectra` tables, validated so that rendering cannot fail.

use anopp_core::schema;
use std::collections::BTreeMap;

use anopp_core::bands::Band;
use anopp_core::table::Table;
use anopp_core::{Error, Result};

/// Time history of one observer, ascending in time.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    pub time_s: Vec<f64>,
    pub pnlt_tpndb: Vec<f64>,
    /// Empty when the `levels` table has no `pnl_pndb` column.
    pub pnl_pndb: Vec<f64>,
    /// Empty when the `levels` table has no `la_dba` column.
    pub la_dba: Vec<f64>,
    /// Empty when the `levels` table has no `tone_band_hz` column.
    pub tone_band_hz: Vec<f64>,
}

/// The `epnl` row of one observer.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub epnl_epndb: f64,
    pub pnltm_tpndb: f64,
    pub t_pnltm_s: f64,
    pub t_10db_start_s: f64,
    pub t_10db_end_s: f64,
    pub duration_correction_db: Option<f64>,
    pub sel_dba: Option<f64>,
    pub lamax_dba: Option<f64>,
    /// `None` when the table has no `complete` column.
    pub complete: Option<bool>,
}

/// One band of the spectrum at PNLTM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandLevel {
    pub band: Band,
    pub spl_db: f64,
}

/// The received spectrum nearest in time to PNLTM.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Time of the spectrum actually shown (the nearest to `t_pnltm_s`).
    pub time_s: f64,
    /// Ascending in band number.
    pub bands: Vec<BandLevel>,
}

/// Everything plotted for one observer.
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverData {
    pub observer: String,
    pub history: History,
    pub summary: Summary,
    /// `None` when no spectra table was given (no bottom panel).
    /// `Some(None)` when a table was given but holds no row for this
    /// observer (the panel says so).
    pub spectrum: Option<Option<Spectrum>>,
    /// Tone-corrected band at the time of PNLTM (0 or absent: none).
    pub tone_band_hz: Option<f64>,
    /// With components (tables with a `component` column): the component
    /// shown in full (`total`, else the last one), and the PNLT history
    /// and EPNL of each other component. Empty name and list otherwise.
    pub component: String,
    pub components: Vec<ComponentSeries>,
}

/// The PNLT history and EPNL of one noise component at one observer.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentSeries {
    pub name: String,
    pub epnl_epndb: f64,
    pub time_s: Vec<f64>,
    pub pnlt_tpndb: Vec<f64>,
}

/// Rows of `t` whose `component` is `name`.
fn of_component(kind: &str, t: &Table, name: &str) -> Result<Table> {
    let c = text(kind, t, schema::COMPONENT)?;
    let keep: Vec<bool> = c.iter().map(|x| x == name).collect();
    Ok(t.filter_rows(&keep))
}

/// Gather and check the data of every observer, in the order of the `epnl`
/// table. With components (a `component` column in `epnl`; then `levels`
/// needs one too), each observer's plot shows the `total` (or the last
/// component) in full and the other components' PNLT histories.
pub fn observer_data(
    levels: &Table,
    epnl: &Table,
    spectra: Option<&Table>,
) -> Result<Vec<ObserverData>> {
    if !epnl.has(schema::COMPONENT) {
        return observer_data_one(levels, epnl, spectra);
    }
    require("levels", levels, &[schema::COMPONENT])?;
    let mut order: Vec<String> = Vec::new();
    for c in text("epnl", epnl, schema::COMPONENT)? {
        if !order.contains(&c) {
            order.push(c);
        }
    }
    let main = if order.iter().any(|c| c == "total") {
        "total".to_string()
    } else {
        order.last().cloned().unwrap_or_default()
    };
    let sp = match spectra {
        Some(t) if t.has(schema::COMPONENT) => Some(of_component("received_spectra", t, &main)?),
        Some(t) => Some(t.clone()),
        None => None,
    };
    let mut out = observer_data_one(
        &of_component("levels", levels, &main)?,
        &of_component("epnl", epnl, &main)?,
        sp.as_ref(),
    )?;
    for d in &mut out {
        d.component = main.clone();
    }
    for c in order.iter().filter(|c| **c != main) {
        let data = observer_data_one(
            &of_component("levels", levels, c)?,
            &of_component("epnl", epnl, c)?,
            None,
        )?;
        for cd in data {
            if let Some(d) = out.iter_mut().find(|d| d.observer == cd.observer) {
                d.components.push(ComponentSeries {
                    name: c.clone(),
                    epnl_epndb: cd.summary.epnl_epndb,
                    time_s: cd.history.time_s,
                    pnlt_tpndb: cd.history.pnlt_tpndb,
                });
            }
        }
    }
    Ok(out)
}

/// "levels table" or "levels table (origin)", for messages.
fn label(kind: &str, t: &Table) -> String {
    if t.origin.is_empty() {
        format!("{kind} table")
    } else {
        format!("{kind} table ({})", t.origin)
    }
}

/// Fail naming every required column that is missing.
fn require(kind: &str, t: &Table, names: &[&str]) -> Result<()> {
    let missing: Vec<&str> = names.iter().copied().filter(|n| !t.has(n)).collect();
    if missing.is_empty() {
        return Ok(());
    }
    let have: Vec<String> = t.columns.iter().map(|c| c.name()).collect();
    Err(Error::input(format!(
        "{}: missing column{} {} (columns are: {})",
        label(kind, t),
        if missing.len() == 1 { "" } else { "s" },
        missing
            .iter()
            .map(|m| format!("`{m}`"))
            .collect::<Vec<_>>()
            .join(", "),
        if have.is_empty() {
            "none".to_string()
        } else {
            have.join(", ")
        }
    )))
}

/// A numeric column, checked for length and finiteness.
fn real<'a>(kind: &str, t: &'a Table, name: &str, rows: usize) -> Result<&'a [f64]> {
    let v = t.real(name).map_err(|e| e.context(label(kind, t)))?;
    if v.len() != rows {
        return Err(Error::input(format!(
            "{}: column `{name}` has {} rows, expected {rows}",
            label(kind, t),
            v.len()
        )));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(Error::input(format!(
            "{}: column `{name}` has the non-finite value {} at {}",
            label(kind, t),
            v[i],
            t.row_label(i)
        )));
    }
    Ok(v)
}

fn opt_real<'a>(kind: &str, t: &'a Table, name: &str, rows: usize) -> Result<Option<&'a [f64]>> {
    if t.has(name) {
        real(kind, t, name, rows).map(Some)
    } else {
        Ok(None)
    }
}

fn text(kind: &str, t: &Table, name: &str) -> Result<Vec<String>> {
    t.text(name).map_err(|e| e.context(label(kind, t)))
}

/// Index of the value of `times` nearest `t` (the earlier on a tie).
fn nearest(times: &[f64], t: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, &x) in times.iter().enumerate() {
        let d = (x - t).abs();
        let better = match best {
            None => true,
            Some((_, bd)) => d < bd,
        };
        if better {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}

fn pick(v: Option<&[f64]>, rows: &[usize]) -> Vec<f64> {
    v.map_or(Vec::new(), |v| rows.iter().map(|&i| v[i]).collect())
}

/// The data of every observer of tables without components.
fn observer_data_one(
    levels: &Table,
    epnl: &Table,
    spectra: Option<&Table>,
) -> Result<Vec<ObserverData>> {
    // --- levels ---
    require(
        "levels",
        levels,
        &[schema::OBSERVER, schema::TIME_S, schema::PNLT_TPNDB],
    )?;
    let lobs = text("levels", levels, schema::OBSERVER)?;
    let ln = lobs.len();
    let lt = real("levels", levels, schema::TIME_S, ln)?;
    let lpnlt = real("levels", levels, schema::PNLT_TPNDB, ln)?;
    let lpnl = opt_real("levels", levels, "pnl_pndb", ln)?;
    let lla = opt_real("levels", levels, schema::LA_DBA, ln)?;
    let ltone = opt_real("levels", levels, "tone_band_hz", ln)?;
    let mut level_rows: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (i, o) in lobs.iter().enumerate() {
        level_rows.entry(o.as_str()).or_default().push(i);
    }

    // --- epnl ---
    require(
        "epnl",
        epnl,
        &[
            schema::OBSERVER,
            schema::EPNL_EPNDB,
            "pnltm_tpndb",
            "t_pnltm_s",
            "t_10db_start_s",
            "t_10db_end_s",
        ],
    )?;
    let eobs = text("epnl", epnl, schema::OBSERVER)?;
    let en = eobs.len();
    let e_epnl = real("epnl", epnl, schema::EPNL_EPNDB, en)?;
    let e_pnltm = real("epnl", epnl, "pnltm_tpndb", en)?;
    let e_tm = real("epnl", epnl, "t_pnltm_s", en)?;
    let e_t0 = real("epnl", epnl, "t_10db_start_s", en)?;
    let e_t1 = real("epnl", epnl, "t_10db_end_s", en)?;
    let e_d = opt_real("epnl", epnl, "duration_correction_db", en)?;
    let e_sel = opt_real("epnl", epnl, "sel_dba", en)?;
    let e_lamax = opt_real("epnl", epnl, "lamax_dba", en)?;
    let e_complete = if epnl.has("complete") {
        let v = text("epnl", epnl, "complete")?;
        if v.len() != en {
            return Err(Error::input(format!(
                "{}: column `complete` has {} rows, expected {en}",
                label("epnl", epnl),
                v.len()
            )));
        }
        let mut out = Vec::with_capacity(en);
        for (i, s) in v.iter().enumerate() {
            out.push(match s.trim().to_ascii_lowercase().as_str() {
                "true" | "1" | "yes" => true,
                "false" | "0" | "no" => false,
                _ => {
                    return Err(Error::input(format!(
                        "{}: column `complete` must be true or false, found `{s}` at {}",
                        label("epnl", epnl),
                        epnl.row_label(i)
                    )))
                }
            });
        }
        Some(out)
    } else {
        None
    };
    for (i, o) in eobs.iter().enumerate() {
        if let Some(j) = eobs[..i].iter().position(|p| p == o) {
            return Err(Error::input(format!(
                "{}: observer `{o}` appears twice ({} and {})",
                label("epnl", epnl),
                epnl.row_label(j),
                epnl.row_label(i)
            )));
        }
        if !level_rows.contains_key(o.as_str()) {
            return Err(Error::input(format!(
                "{}: no rows for observer `{o}` (listed in the {})",
                label("levels", levels),
                label("epnl", epnl)
            )));
        }
    }
    if let Some(o) = lobs.iter().find(|o| !eobs.contains(o)) {
        return Err(Error::input(format!(
            "{}: no row for observer `{o}` (present in the {})",
            label("epnl", epnl),
            label("levels", levels)
        )));
    }

    // --- spectra (optional) ---
    struct Spectra<'a> {
        t: &'a Table,
        obs: Vec<String>,
        time: &'a [f64],
        band: &'a [f64],
        spl: &'a [f64],
    }
    let sp = match spectra {
        None => None,
        Some(t) => {
            require(
                "received_spectra",
                t,
                &[
                    schema::OBSERVER,
                    schema::TIME_S,
                    schema::BAND_HZ,
                    schema::SPL_DB,
                ],
            )?;
            let obs = text("received_spectra", t, schema::OBSERVER)?;
            let n = obs.len();
            Some(Spectra {
                t,
                time: real("received_spectra", t, schema::TIME_S, n)?,
                band: real("received_spectra", t, schema::BAND_HZ, n)?,
                spl: real("received_spectra", t, schema::SPL_DB, n)?,
                obs,
            })
        }
    };

    let mut out = Vec::with_capacity(en);
    for (ei, o) in eobs.iter().enumerate() {
        let mut rows = level_rows[o.as_str()].clone();
        rows.sort_by(|&a, &b| lt[a].total_cmp(&lt[b]));
        let history = History {
            time_s: pick(Some(lt), &rows),
            pnlt_tpndb: pick(Some(lpnlt), &rows),
            pnl_pndb: pick(lpnl, &rows),
            la_dba: pick(lla, &rows),
            tone_band_hz: pick(ltone, &rows),
        };
        let summary = Summary {
            epnl_epndb: e_epnl[ei],
            pnltm_tpndb: e_pnltm[ei],
            t_pnltm_s: e_tm[ei],
            t_10db_start_s: e_t0[ei],
            t_10db_end_s: e_t1[ei],
            duration_correction_db: e_d.map(|v| v[ei]),
            sel_dba: e_sel.map(|v| v[ei]),
            lamax_dba: e_lamax.map(|v| v[ei]),
            complete: e_complete.as_ref().map(|v| v[ei]),
        };
        let tone_band_hz = if history.tone_band_hz.is_empty() {
            None
        } else {
            nearest(&history.time_s, summary.t_pnltm_s).map(|i| history.tone_band_hz[i])
        };
        let spectrum = match &sp {
            None => None,
            Some(s) => {
                let mine: Vec<usize> = (0..s.obs.len()).filter(|&i| s.obs[i] == *o).collect();
                let times: Vec<f64> = mine.iter().map(|&i| s.time[i]).collect();
                match nearest(&times, summary.t_pnltm_s) {
                    None => Some(None),
                    Some(k) => {
                        let ts = times[k];
                        // Bands summed on energy, as LEV sums duplicates.
                        let mut by_band: BTreeMap<i32, (Band, f64)> = BTreeMap::new();
                        for &i in mine.iter().filter(|&&i| s.time[i] == ts) {
                            let b = Band::from_hz(s.band[i]).ok_or_else(|| {
                                Error::input(format!(
                                    "{}: observer `{o}`: {}: {} Hz is not a 1/3-octave band",
                                    label("received_spectra", s.t),
                                    s.t.row_label(i),
                                    s.band[i]
                                ))
                            })?;
                            let e = by_band.entry(b.n).or_insert((b, 0.0));
                            e.1 += 10f64.powf(s.spl[i] / 10.0);
                        }
                        let mut bands = Vec::with_capacity(by_band.len());
                        for (band, ms) in by_band.into_values() {
                            // An all-zero energy (SPL → −∞) is floored.
                            let spl_db = if ms > 0.0 { 10.0 * ms.log10() } else { -999.0 };
                            if !spl_db.is_finite() {
                                return Err(Error::input(format!(
                                    "{}: observer `{o}`: the {} Hz band level at t = {ts} s is out of range",
                                    label("received_spectra", s.t),
                                    band.nominal_hz
                                )));
                            }
                            bands.push(BandLevel { band, spl_db });
                        }
                        Some(Some(Spectrum { time_s: ts, bands }))
                    }
                }
            }
        };
        out.push(ObserverData {
            observer: o.clone(),
            history,
            summary,
            spectrum,
            tone_band_hz,
            component: String::new(),
            components: Vec::new(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_prefers_earlier_on_tie() {
        assert_eq!(nearest(&[0.0, 1.0, 2.0], 0.5), Some(0));
        assert_eq!(nearest(&[0.0, 1.0, 2.0], 1.6), Some(2));
        assert_eq!(nearest(&[], 1.0), None);
    }
}
