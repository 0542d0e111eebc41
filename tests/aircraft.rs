//! The whole STCA aircraft, every source predicted (issue 15):
//! decks/validation/stca_aircraft.toml (departure, lateral and flyover) and
//! decks/validation/stca_approach.toml (approach observer). Checked here:
//! the jet and core components inside the whole-aircraft deck against NASA
//! ANOPP's EPNL (expected/epnl.csv, copied into the repo), the total as the
//! energy sum of the components at every reception time, the inlet
//! shielding acting on `fan_inlet` only, and bytes independent of the
//! thread count. Run with `--nocapture` for the EPNL table of every
//! component at the three observers.

mod common;
use common::*;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const COMPONENTS: [&str; 5] = ["jet", "core", "fan_inlet", "fan_discharge", "airframe"];

/// A deck's text with its `data/` paths made absolute, for a scratch copy.
fn deck_text(name: &str) -> String {
    let data = root().join("decks/validation/data");
    std::fs::read_to_string(deck_path(&format!("validation/{name}")))
        .unwrap()
        .replace("\"data/", &format!("\"{}/", data.display()))
}

fn run_deck(deck: &Path, name: &str, jobs: &str) -> PathBuf {
    let out = scratch(name);
    let o = anopp(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        jobs,
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    out
}

/// (observer, component) → EPNL, in file order checked by the caller.
fn epnl(out: &Path) -> BTreeMap<(String, String), f64> {
    let (h, rows) = read_csv(&out.join("epnl.csv"));
    assert_eq!(h[..3], ["observer", "component", "epnl_epndb"]);
    rows.iter()
        .map(|r| ((r[0].clone(), r[1].clone()), r[2].parse().unwrap()))
        .collect()
}

/// (observer, component, time) → OASPL from levels.csv.
fn oaspl(out: &Path) -> BTreeMap<(String, String, String), f64> {
    let (h, rows) = read_csv(&out.join("levels.csv"));
    assert_eq!(h[..4], ["observer", "component", "time_s", "oaspl_db"]);
    rows.iter()
        .map(|r| {
            (
                (r[0].clone(), r[1].clone(), r[2].clone()),
                r[3].parse().unwrap(),
            )
        })
        .collect()
}

/// Every component and the total at every observer; the total is the
/// energy sum of the components wherever all of them have a level at that
/// reception time (OASPL is the energy sum of the bands, so it must add
/// exactly as the spectra do), and never below any component.
fn check_components_and_total(out: &Path, observers: &[&str]) {
    let e = epnl(out);
    assert_eq!(e.len(), observers.len() * 6, "{e:?}");
    let levels = oaspl(out);
    for obs in observers {
        let total = e[&(obs.to_string(), "total".to_string())];
        for c in COMPONENTS {
            let v = e[&(obs.to_string(), c.to_string())];
            assert!(
                v.is_finite() && total >= v,
                "{obs} {c}: {v} > total {total}"
            );
        }
        let (mut aligned, mut times) = (0, 0);
        for ((o, c, t), l) in &levels {
            if o != obs || c != "total" {
                continue;
            }
            times += 1;
            let parts: Vec<f64> = COMPONENTS
                .iter()
                .filter_map(|c| levels.get(&(o.clone(), c.to_string(), t.clone())))
                .copied()
                .collect();
            if parts.len() < COMPONENTS.len() {
                continue;
            }
            let sum: f64 = parts.iter().map(|x| 10f64.powf(x / 10.0)).sum();
            assert!(
                (l - 10.0 * sum.log10()).abs() < 1e-9,
                "{o} t = {t}: total {l} vs energy sum {}",
                10.0 * sum.log10()
            );
            assert!(parts.iter().all(|p| *l >= *p));
            aligned += 1;
        }
        // Every component is propagated on the same GEO grid from the same
        // trajectory rows, so every reception time of the total aligns.
        assert!(
            aligned > 50 && aligned == times,
            "{obs}: {aligned} of {times} times aligned"
        );
    }
}

/// ANOPP's EPNL recomputed from its own PNLT history (expected/epnl.csv,
/// column 4: the reference tests/stca.rs and tests/sources_jet_core.rs use).
fn anopp_epnl(source: &str, observer: &str) -> f64 {
    let (_, rows) = read_csv(&root().join("decks/validation/data/stca/expected/epnl.csv"));
    rows.iter()
        .find(|r| r[0] == source && r[1] == observer)
        .map(|r| r[3].parse().unwrap())
        .unwrap()
}

fn print_table(title: &str, e: &BTreeMap<(String, String), f64>, observers: &[&str]) {
    let mut s = format!("{title}\n  observer  ");
    for c in COMPONENTS.iter().chain(&["total"]) {
        s.push_str(&format!("{c:>14}"));
    }
    for obs in observers {
        s.push_str(&format!("\n  {obs:9} "));
        for c in COMPONENTS.iter().chain(&["total"]) {
            s.push_str(&format!("{:14.2}", e[&(obs.to_string(), c.to_string())]));
        }
    }
    eprintln!("{s}");
}

#[test]
fn stca_departure_whole_aircraft() {
    let out = run_deck(
        &deck_path("validation/stca_aircraft.toml"),
        "aircraft-departure",
        "2",
    );
    let observers = ["lateral", "flyover"];
    check_components_and_total(&out, &observers);
    let e = epnl(&out);
    print_table(
        "STCA departure, whole aircraft, EPNL (EPNdB):",
        &e,
        &observers,
    );
    // Jet and core inside the whole-aircraft deck: within 0.1 EPNdB of
    // NASA ANOPP (issue 15's target, as the single-source decks).
    for source in ["jet", "core"] {
        for obs in observers {
            let (ours, anopp) = (
                e[&(obs.to_string(), source.to_string())],
                anopp_epnl(source, obs),
            );
            eprintln!(
                "  {source:4} {obs:8} {ours:.3} vs ANOPP {anopp:.2} ({:+.3})",
                ours - anopp
            );
            assert!(
                (ours - anopp).abs() <= 0.1,
                "{source} {obs}: {ours} vs ANOPP {anopp}"
            );
        }
    }
}

#[test]
fn stca_approach_whole_aircraft() {
    let out = run_deck(
        &deck_path("validation/stca_approach.toml"),
        "aircraft-approach",
        "2",
    );
    check_components_and_total(&out, &["approach"]);
    print_table(
        "STCA approach, whole aircraft, EPNL (EPNdB):",
        &epnl(&out),
        &["approach"],
    );
    // The 10-dB-down window of every component lies inside the record.
    let (h, rows) = read_csv(&out.join("epnl.csv"));
    let ic = h.iter().position(|c| c == "complete").unwrap();
    assert!(rows.iter().all(|r| r[ic] == "true"), "{rows:?}");
}

#[test]
fn inlet_shielding_acts_on_fan_inlet_only() {
    // The same deck without the shielding binding: fan_inlet gets louder at
    // both observers, every other component keeps its levels to the byte.
    let text = deck_text("stca_aircraft.toml");
    let bound = ", shielding = [\"fan_inlet_shielding_lateral\", \"fan_inlet_shielding_flyover\"]";
    assert!(text.contains(bound));
    let dir = scratch("aircraft-unshielded");
    let shielded = run_deck(&write_deck(&dir, "shielded.toml", &text), "shielded", "2");
    let bare = run_deck(
        &write_deck(&dir, "bare.toml", &text.replace(bound, "")),
        "unshielded",
        "2",
    );
    let (a, b) = (oaspl(&shielded), oaspl(&bare));
    assert_eq!(a.len(), b.len());
    let mut louder = 0;
    for (k, v) in &a {
        match k.1.as_str() {
            "fan_inlet" => {
                assert!(b[k] >= *v - 1e-12, "{k:?}");
                if b[k] > v + 0.1 {
                    louder += 1;
                }
            }
            "total" => assert!(b[k] >= *v - 1e-12, "{k:?}"),
            _ => assert_eq!(b[k].to_bits(), v.to_bits(), "{k:?}"),
        }
    }
    assert!(louder > 100, "{louder}");
    let (ea, eb) = (epnl(&shielded), epnl(&bare));
    for obs in ["lateral", "flyover"] {
        let k = (obs.to_string(), "fan_inlet".to_string());
        assert!(eb[&k] > ea[&k] + 1.0, "{obs}: {} vs {}", eb[&k], ea[&k]);
    }
}

#[test]
fn whole_aircraft_decks_are_bit_identical_across_thread_counts() {
    for deck in ["stca_aircraft.toml", "stca_approach.toml"] {
        let path = deck_path(&format!("validation/{deck}"));
        let outs: Vec<_> = ["1", "2"]
            .iter()
            .map(|j| {
                let out = run_deck(&path, &format!("aircraft-jobs-{j}"), j);
                ["levels", "epnl"].map(|t| std::fs::read(out.join(format!("{t}.csv"))).unwrap())
            })
            .collect();
        assert!(outs[0] == outs[1], "{deck}");
    }
}

#[test]
fn total_only_deck_gives_the_per_component_total() {
    // decks/validation/stca_aircraft_total.toml propagates the sum of the
    // four unshielded sources in one PRO run and the shielded fan inlet in
    // another. Spreading, absorption and ground effect are linear in p²,
    // but PRO's subband split (eqs 5-12) shapes each band by its
    // neighbours' levels, so splitting the sum is not summing the splits:
    // the totals differ by about 0.005 EPNdB (0.0053 lateral, 0.0040
    // flyover, 2026-12-15). Stated tolerance: 0.01 EPNdB. The fan inlet
    // run is the per-component deck's, to the bit.
    let each = epnl(&run_deck(
        &deck_path("validation/stca_aircraft.toml"),
        "aircraft-each",
        "2",
    ));
    let total_deck = deck_path("validation/stca_aircraft_total.toml");
    let outs: Vec<PathBuf> = ["1", "2"]
        .iter()
        .map(|j| run_deck(&total_deck, &format!("aircraft-total-jobs-{j}"), j))
        .collect();
    let bytes: Vec<Vec<u8>> = outs
        .iter()
        .map(|o| std::fs::read(o.join("epnl.csv")).unwrap())
        .collect();
    assert!(bytes[0] == bytes[1], "total deck: bytes depend on --jobs");
    let total = epnl(&outs[1]);
    let components: Vec<&str> = total.keys().map(|k| k.1.as_str()).collect();
    assert!(
        components
            .iter()
            .all(|c| ["unshielded", "fan_inlet", "total"].contains(c)),
        "{components:?}"
    );
    for obs in ["lateral", "flyover"] {
        let k = |c: &str| (obs.to_string(), c.to_string());
        let (a, b) = (total[&k("total")], each[&k("total")]);
        eprintln!(
            "  {obs:8} total-only {a:.4} vs per component {b:.4} ({:+.4})",
            a - b
        );
        assert!((a - b).abs() <= 0.01, "{obs}: {a} vs {b}");
        assert_eq!(
            total[&k("fan_inlet")].to_bits(),
            each[&k("fan_inlet")].to_bits(),
            "{obs}"
        );
    }
}

/// Source tables pass between the source modules, SUP and PRO in mean-square
/// pressure (issue 17: no dB round trip per grid point). The total-only
/// deck's EPNL and PNLTM against the same propagation of its five source
/// tables written in dB and LOADed back, the form they had in the run
/// before: equal within 1e-9 dB (rounding of lg and 10^x only).
#[test]
fn source_tables_in_msp_match_their_db_round_trip() {
    const TABLES: [&str; 5] = [
        "jet_source_suppressed",
        "core_source_suppressed",
        "fan_inlet_source",
        "fan_discharge_source",
        "airframe_source",
    ];
    let text = deck_text("stca_aircraft_total.toml");
    let dir = scratch("total_msp_vs_db_decks");
    let list: Vec<String> = TABLES.iter().map(|t| format!("\"{t}\"")).collect();
    let a = text.replace(
        "tables = [\"epnl\"]",
        &format!("tables = [\"epnl\", {}]", list.join(", ")),
    );
    assert_ne!(a, text);
    let out_a = run_deck(&write_deck(&dir, "a.toml", &a), "total_msp", "2");
    // The same deck propagating the written (dB) tables instead.
    let mut loads = String::new();
    for t in TABLES {
        let file = out_a.join(format!("{t}.csv"));
        let head = std::fs::read_to_string(&file).unwrap();
        assert!(head.lines().next().unwrap().contains("spl_db"), "{t}");
        loads.push_str(&format!(
            "[[execute]]\nmodule = \"LOAD\"\nfile = \"{}\"\noutput = \"{t}_db\"\n\n",
            file.display()
        ));
    }
    let marker = "# ---- propagation";
    assert!(text.contains(marker));
    let mut b = text.replace(marker, &format!("{loads}{marker}"));
    for t in TABLES {
        b = b
            .replace(&format!("\"{t}\"]"), &format!("\"{t}_db\"]"))
            .replace(&format!("\"{t}\","), &format!("\"{t}_db\","))
            .replace(
                &format!("source = \"{t}\""),
                &format!("source = \"{t}_db\""),
            );
    }
    assert!(b.contains("source = \"fan_inlet_source_db\""));
    assert!(b.contains("\"jet_source_suppressed_db\", \"core_source_suppressed_db\", \"fan_discharge_source_db\", \"airframe_source_db\"]"));
    let out_b = run_deck(&write_deck(&dir, "b.toml", &b), "total_db", "2");
    let (ea, eb) = (epnl(&out_a), epnl(&out_b));
    assert_eq!(ea.len(), 6);
    assert_eq!(ea.keys().collect::<Vec<_>>(), eb.keys().collect::<Vec<_>>());
    for (k, v) in &ea {
        assert!((v - eb[k]).abs() < 1e-9, "{k:?}: {v} against {}", eb[k]);
    }
    let pnltm = |out: &Path| column(&out.join("epnl.csv"), "pnltm_tpndb");
    for (x, y) in pnltm(&out_a).iter().zip(pnltm(&out_b)) {
        assert!((x - y).abs() < 1e-9, "PNLTM {x} against {y}");
    }
}
