//! SUM: the received spectra of an aircraft's noise components added at
//! each observer (energy sum), the whole-aircraft `total` appended.
//!
//! # Input `spectra` (several tables)
//! Received spectra as PRO writes them: `observer, [component,] time_s,
//! band_hz, [frequency_hz,] spl_db`, or with `msp_pa2` in place of
//! `spl_db` (PRO's own output inside a run: ⟨p²⟩, read at least at the
//! table's dB floor, `Table::shown_in_db`). A table's component is its
//! `component` column (PRO's `component` key) or, without one, the table's
//! name. Each (observer, component, time, band) must appear once.
//!
//! # Method
//! For each observer, the reception-time grid of the total is the union of
//! the components' reception times (one grid when every component was
//! propagated on the same GEO geometry, as usual). At each grid time every
//! component contributes its mean-square pressure per band: its own value
//! where it has that time, linear interpolation in mean-square pressure
//! between its two neighbouring times inside its record, nothing outside
//! it (a warning counts those times: the component's record, bounded by
//! GEO's ΔdB window, ends there). The total is the sum, band by band; a band
//! missing from a component contributes nothing; a band with no energy is
//! written as −100 dB (PRO's floor).
//!
//! # Output `received_spectra`
//! `observer, component, time_s, band_hz, frequency_hz, spl_db` (held as
//! `msp_pa2` with PRO's −100 dB floor inside the run, for LEV): every
//! component's rows (component order of first appearance, then observer,
//! time, band), then the `total` rows (name set by `total`). The table
//! goes to LEV and EFF, which keep the components apart. Deterministic: no
//! dependence on thread count; the total does not depend on the order of
//! the components (an energy sum, formed in the order of the component
//! names).

use anopp_core::schema;
use rayon::prelude::*;
use std::collections::BTreeMap;

use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, TableSlot,
};
use anopp_core::table::{Column, LabelsBuilder, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};

use crate::bands::nominal_of;
use crate::sum::{total_history, ComponentSpectra, History, Spectrum, SPL_FLOOR_DB};

/// Read received-spectra tables into components (`names[i]` is the
/// component of table i when it has no `component` column).
pub fn read_components(tables: &[(&str, &Table)]) -> Result<ComponentSpectra> {
    let mut cs = ComponentSpectra::default();
    // (component, observer) -> time bits -> (time, spectrum).
    let mut maps: BTreeMap<(usize, usize), BTreeMap<u64, (f64, Spectrum)>> = BTreeMap::new();
    let index = |order: &mut Vec<String>, s: &str| match order.iter().position(|o| o == s) {
        Some(i) => i,
        None => {
            order.push(s.to_string());
            order.len() - 1
        }
    };
    for (name, t) in tables {
        let obs = t.labels(schema::OBSERVER)?;
        let comp = t.opt_labels(schema::COMPONENT)?;
        let comp_of = |r: usize| comp.as_ref().map_or(*name, |c| &c[r]);
        let (time, band, msp) = (
            t.real(schema::TIME_S)?,
            t.real(schema::BAND_HZ)?,
            super::BandMsp::of(t)?,
        );
        // Rows come in runs of one spectrum: the previous row's band
        // number, names and spectrum are reused while they repeat.
        let mut last_band = super::BandNumbers::new();
        let mut last_key: Option<(usize, (usize, usize), u64)> = None; // (row, key, time bits)
        let mut at: Option<&mut (f64, Spectrum)> = None;
        for r in 0..t.rows() {
            let n = super::row_band_number(t, band, r, &mut last_band)?;
            if !time[r].is_finite() {
                return Err(Error::input(format!(
                    "{}: {}: time must be finite",
                    t.origin,
                    t.row_label(r)
                )));
            }
            let key = match last_key {
                Some((q, key, _)) if obs[q] == obs[r] && comp_of(q) == comp_of(r) => key,
                _ => (
                    index(&mut cs.components, comp_of(r)),
                    index(&mut cs.observers, &obs[r]),
                ),
            };
            let tk = (time[r] + 0.0).to_bits();
            let same = matches!(last_key, Some((_, k, b)) if k == key && b == tk);
            last_key = Some((r, key, tk));
            if !same || at.is_none() {
                at = Some(
                    maps.entry(key)
                        .or_default()
                        .entry(tk)
                        .or_insert_with(|| (time[r], BTreeMap::new())),
                );
            }
            let Some(at) = at.as_mut() else { continue };
            if at.1.insert(n, msp.at(r)).is_some() {
                return Err(Error::input(format!(
                    "{}: {}: observer {}, component {}, t = {} s, {} Hz appears twice (two tables of one component?)",
                    t.origin,
                    t.row_label(r),
                    &obs[r],
                    comp_of(r),
                    time[r],
                    band[r]
                )));
            }
        }
    }
    cs.histories = vec![vec![Vec::new(); cs.observers.len()]; cs.components.len()];
    for ((c, o), m) in maps {
        let mut h: History = m.into_values().collect();
        h.sort_by(|a, b| a.0.total_cmp(&b.0));
        cs.histories[c][o] = h;
    }
    Ok(cs)
}

pub struct Sum;

const PARAMS: &[ParamSpec] = &[ParamSpec::new(
    "total",
    ParamKind::Text,
    ParamDefault::Text("total"),
    "component name of the sum",
)];
const INPUTS: &[TableSlot] = &[TableSlot::required(
    "spectra",
    "received_spectra",
    "received spectra of the components (PRO output, with `component` or named after the table)",
)];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "received_spectra",
    "received_spectra",
    "observer, component, time_s, band_hz, frequency_hz, spl_db: the components and their total",
)];

fn total_name(p: &Params) -> Result<&str> {
    let t = p.text("total")?;
    if t.is_empty()
        || !t
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
    {
        return Err(Error::input(format!(
            "{}: \"{t}\": a component name is letters, digits, `_`, `-` or `.`",
            p.where_("total")
        )));
    }
    Ok(t)
}

/// The real columns of the output; the names are added per history.
#[derive(Default)]
struct Rows {
    t: Vec<f64>,
    b: Vec<f64>,
    f: Vec<f64>,
    l: Vec<f64>,
}

/// Nominal and exact frequency of band number `n`, worked out once per
/// band (tabulated for the band numbers of 1/3-octave bands in use).
fn band_frequencies(n: i32) -> (f64, f64) {
    static TABLE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    let t = TABLE.get_or_init(|| {
        (0..64)
            .map(|n| (nominal_of(n).unwrap_or(0.0), 10f64.powf(n as f64 / 10.0)))
            .collect()
    });
    match usize::try_from(n).ok().and_then(|i| t.get(i)) {
        Some(&bf) => bf,
        None => (nominal_of(n).unwrap_or(0.0), 10f64.powf(n as f64 / 10.0)),
    }
}

impl Rows {
    fn with_capacity(n: usize) -> Rows {
        Rows {
            t: Vec::with_capacity(n),
            b: Vec::with_capacity(n),
            f: Vec::with_capacity(n),
            l: Vec::with_capacity(n),
        }
    }
    fn append(&mut self, mut other: Rows) {
        self.t.append(&mut other.t);
        self.b.append(&mut other.b);
        self.f.append(&mut other.f);
        self.l.append(&mut other.l);
    }
    fn push(&mut self, h: &History) {
        for (t, spec) in h {
            for (&n, &v) in spec {
                self.t.push(*t);
                let (b, f) = band_frequencies(n);
                self.b.push(b);
                self.f.push(f);
                self.l.push(v);
            }
        }
    }
}

impl Module for Sum {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "SUM",
            title: "Component Summation (anopp)",
            section: "(anopp)",
            summary: "Adds the received spectra of an aircraft's noise components (PRO runs with `component`, or tables \
             named after their component) at each observer: on the union of the components' reception times, \
             each component's mean-square pressure per band (linear in p² between its times, nothing outside its \
             record, with a warning), summed on energy. Writes the components and the `total` in one table with a \
             `component` column for LEV and EFF (levels and EPNL per observer and component).",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        total_name(p)?;
        Ok(Vec::new())
    }
    /// A LOADed spectra table is read as run reads it (alone: the checks
    /// across tables are run's).
    fn check_input(&self, role: &str, t: &Table, _p: &Params) -> Result<()> {
        match role {
            "spectra" => read_components(&[("spectra", t)]).map(|_| ()),
            _ => Ok(()),
        }
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let total = total_name(ctx.params)?.to_string();
        let inputs = ctx.inputs("spectra")?;
        let cs = read_components(&inputs)?;
        if cs.components.contains(&total) {
            return Err(Error::input(format!(
                "{}: an input already has a component named \"{total}\"; name the sum otherwise (`total`)",
                ctx.params.where_("total")
            )));
        }
        // Summed in the order of the component names, so that the total's
        // bits do not depend on the order the tables are given in.
        let mut by_name: Vec<usize> = (0..cs.components.len()).collect();
        by_name.sort_by(|&a, &b| cs.components[a].cmp(&cs.components[b]));
        // Each observer's total, then every (component, observer) history
        // and the totals as rows: independent, so on the run's workers,
        // joined in this order.
        let totals: Vec<(History, Vec<usize>)> = (0..cs.observers.len())
            .into_par_iter()
            .map(|o| {
                let hs: Vec<&History> = by_name.iter().map(|&c| &cs.histories[c][o]).collect();
                total_history(&hs)
            })
            .collect();
        let mut warnings = Vec::new();
        for (name, (h, outside)) in cs.observers.iter().zip(&totals) {
            for (k, n) in outside.iter().enumerate() {
                if *n > 0 {
                    warnings.push(format!(
                        "observer {name}: component {} has no spectrum at {n} of the {} reception times of the total (outside its record; taken as silent)",
                        cs.components[by_name[k]],
                        h.len()
                    ));
                }
            }
        }
        let histories: Vec<(&str, &str, &History)> = cs
            .histories
            .iter()
            .enumerate()
            .flat_map(|(c, per_obs)| per_obs.iter().enumerate().map(move |(o, h)| (o, c, h)))
            .map(|(o, c, h)| (cs.observers[o].as_str(), cs.components[c].as_str(), h))
            .chain(
                cs.observers
                    .iter()
                    .zip(&totals)
                    .map(|(name, (h, _))| (name.as_str(), total.as_str(), h)),
            )
            .collect();
        let parts: Vec<Rows> = histories
            .par_iter()
            .map(|(_, _, h)| {
                let mut r = Rows::with_capacity(h.iter().map(|(_, s)| s.len()).sum());
                r.push(h);
                r
            })
            .collect();
        let n: usize = parts.iter().map(|p| p.t.len()).sum();
        let mut rows = Rows::with_capacity(n);
        let mut obs = LabelsBuilder::with_capacity(n);
        let mut comp = LabelsBuilder::with_capacity(n);
        for (p, (o, c, _)) in parts.into_iter().zip(&histories) {
            obs.push_n(o, p.t.len());
            comp.push_n(c, p.t.len());
            rows.append(p);
        }
        for w in warnings {
            ctx.warn(w);
        }
        let table = Table::new("")
            .with(Column::text("observer", obs.finish()))
            .with(Column::text("component", comp.finish()))
            .with(Column::real("time", Dim::Time, rows.t))
            .with(Column::real("band", Dim::Frequency, rows.b))
            .with(Column::real("frequency", Dim::Frequency, rows.f))
            .with(Column::real("msp", Dim::MeanSquarePressure, rows.l));
        // In ⟨p²⟩ for LEV, shown as spl_db at the floor (as PRO's).
        let mut table = table;
        table.shown_in_db = Some(SPL_FLOOR_DB);
        ctx.output("received_spectra", table)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hist(times: &[f64], level: f64) -> History {
        times
            .iter()
            .map(|&t| (t, BTreeMap::from([(30, 10f64.powf(level / 10.0))])))
            .collect()
    }

    #[test]
    fn identical_components_add_three_db_and_order_does_not_matter() {
        let a = hist(&[0.0, 0.5, 1.0], 80.0);
        let (t, out) = total_history(&[&a, &a]);
        assert_eq!(out, [0, 0]);
        for (_, s) in &t {
            assert!((10.0 * s[&30].log10() - 80.0 - 10.0 * 2f64.log10()).abs() < 1e-12);
        }
        let b = hist(&[0.0, 0.5, 1.0], 70.0);
        assert_eq!(total_history(&[&a, &b]).0, total_history(&[&b, &a]).0);
    }

    fn table(obs: &[&str], comp: Option<&[&str]>, t: &[f64], band: &[f64]) -> Table {
        let n = obs.len();
        let mut out = Table::new("test").with(Column::text(
            "observer",
            obs.iter().map(|s| s.to_string()).collect::<Vec<String>>(),
        ));
        if let Some(c) = comp {
            out.push(Column::text(
                "component",
                c.iter().map(|s| s.to_string()).collect::<Vec<String>>(),
            ));
        }
        out.with(Column::real("time", Dim::Time, t.to_vec()))
            .with(Column::real("band", Dim::Frequency, band.to_vec()))
            .with(Column::real("spl", Dim::Decibel, vec![60.0; n]))
    }

    #[test]
    fn components_come_from_the_column_or_the_table_name() {
        let a = table(&["x", "x"], None, &[0.0, 0.0], &[50.0, 63.0]);
        let b = table(&["x"], Some(&["fan"]), &[0.0], &[50.0]);
        let cs = read_components(&[("jet_received", &a), ("b", &b)]).unwrap();
        assert_eq!(cs.components, ["jet_received", "fan"]);
        assert_eq!(cs.histories[0][0][0].1.len(), 2);
        // One (observer, component, time, band) twice is an error.
        let e = read_components(&[("a", &a), ("a", &a)]).unwrap_err();
        assert!(e.message.contains("appears twice"), "{}", e.message);
        // Not a band.
        let c = table(&["x"], None, &[0.0], &[55.5]);
        let e = read_components(&[("c", &c)]).unwrap_err();
        assert!(e.message.contains("not a 1/3-octave band"), "{}", e.message);
    }

    /// A table in ⟨p²⟩ with a dB floor (PRO's) is read as the same table
    /// in dB at that floor: p_ref² 10^(L/10) per band, at least the floor's.
    #[test]
    fn spectra_in_msp_are_read_as_the_spectra_in_db() {
        let p2 = super::super::P_REF2;
        let levels = [60.0, -100.0, -250.0];
        let mut db = table(&["x"; 3], None, &[0.0; 3], &[50.0, 63.0, 80.0]);
        db.columns[3] = Column::real("spl", Dim::Decibel, vec![60.0, -100.0, -100.0]);
        let mut msp = db.clone();
        msp.columns[3] = Column::real(
            "msp",
            Dim::MeanSquarePressure,
            levels.iter().map(|l| p2 * 10f64.powf(l / 10.0)).collect(),
        );
        msp.shown_in_db = Some(SPL_FLOOR_DB);
        let a = read_components(&[("c", &db)]).unwrap();
        let b = read_components(&[("c", &msp)]).unwrap();
        let (sa, sb) = (&a.histories[0][0][0].1, &b.histories[0][0][0].1);
        assert_eq!(sa.len(), 3);
        for (n, x) in sa {
            assert!((x - sb[n]).abs() <= 1e-12 * x, "band {n}: {x} vs {}", sb[n]);
        }
        assert!((sa[&17] - p2 * 1e6).abs() < 1e-12 * p2 * 1e6);
    }

    #[test]
    fn offset_grids_interpolate_in_energy_and_are_silent_outside() {
        let a = hist(&[0.0, 1.0, 2.0], 60.0);
        let mut b = hist(&[0.5, 1.5], 0.0);
        b[1].1.insert(30, 3.0);
        let (t, out) = total_history(&[&a, &b]);
        let times: Vec<f64> = t.iter().map(|x| x.0).collect();
        assert_eq!(times, [0.0, 0.5, 1.0, 1.5, 2.0]);
        // b is silent at 0 and 2 (outside its record), and halfway at 1.0.
        assert_eq!(out, [0, 2]);
        assert_eq!(t[0].1[&30], 1e6);
        assert!((t[2].1[&30] - (1e6 + 2.0)).abs() < 1e-9);
        assert_eq!(t[4].1[&30], 1e6);
    }
}
