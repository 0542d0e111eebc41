//! Issue 11: `anopp check` reads every LOADed table bound to a module's
//! input as the module's `run` reads it (`Module::check_input`), so a
//! deck whose LOADed input lacks a required column fails `check` exactly
//! as it fails `run`: exit 2 from both, the same message, naming the file
//! and the column. Each case takes a shipped deck, points its `file`
//! keys at the shipped data, and breaks one column, either in a copy of
//! the CSV's header or in the deck's LOAD `columns` map.

mod common;
use common::*;
use std::path::{Path, PathBuf};

/// One way to break a deck's input.
enum Break<'a> {
    /// Rename header cell `from` to `to` in a copy of the CSV `file`
    /// (as the deck names it).
    Header {
        file: &'a str,
        from: &'a str,
        to: &'a str,
    },
    /// Replace `from` by `to` in the deck text (a LOAD `columns` map).
    Deck { from: &'a str, to: &'a str },
}

/// The shipped deck `rel` (under `decks/`) in a scratch folder, its
/// `file = "…"` keys made absolute, broken as `how` says.
fn broken_deck(rel: &str, how: &Break) -> (PathBuf, String) {
    let deck = root().join("decks").join(rel);
    let dir = deck.parent().unwrap().to_path_buf();
    let scratch = scratch("check-inputs");
    let mut text = std::fs::read_to_string(&deck).unwrap();
    let mut broken_file = String::new();
    let mut out = String::new();
    for line in text.lines() {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix("file = \"") {
            let (file, tail) = rest.split_once('"').unwrap();
            let src = dir.join(file);
            let path = match how {
                Break::Header { file: f, from, to } if *f == file => {
                    let csv = std::fs::read_to_string(&src).unwrap();
                    let (head, body) = csv.split_once('\n').unwrap();
                    let cells: Vec<&str> = head.trim_end_matches('\r').split(',').collect();
                    assert!(cells.contains(from), "{file} has no column {from}");
                    let head: Vec<&str> = cells
                        .iter()
                        .map(|c| if c == from { *to } else { *c })
                        .collect();
                    let name = Path::new(file).file_name().unwrap().to_str().unwrap();
                    let dst = scratch.join(name);
                    std::fs::write(&dst, format!("{}\n{body}", head.join(","))).unwrap();
                    broken_file = name.to_string();
                    dst
                }
                _ => src,
            };
            out.push_str(&format!("file = \"{}\"{tail}\n", path.display()));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    text = out;
    match how {
        Break::Header { file, .. } => {
            assert!(!broken_file.is_empty(), "{rel} does not LOAD {file}")
        }
        Break::Deck { from, to } => {
            assert!(text.contains(from), "{rel} has no `{from}`");
            text = text.replacen(from, to, 1);
            broken_file = Path::new(rel)
                .file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .to_string();
        }
    }
    let name = Path::new(rel).file_name().unwrap().to_str().unwrap();
    (write_deck(&scratch, name, &text), broken_file)
}

/// The error lines of a failed command (warnings and run's closing
/// `failed <deck>` line set aside).
/// `check` and `run` of the broken deck both exit 2 with the same
/// message, which names `file` (the broken CSV, or the deck for a broken
/// `columns` map) and every string of `expect`.
fn fails_alike(rel: &str, how: Break, expect: &[&str]) {
    let (deck, file) = broken_deck(rel, &how);
    let d = deck.to_str().unwrap();
    let c = input_error(&["check", d], &format!("{rel}: check"));
    let r = input_error(&["run", d, "--quiet"], &format!("{rel}: run"));
    assert_eq!(c, r, "{rel}: check and run disagree");
    for e in expect {
        assert!(c.contains(e), "{rel}: `{e}` not in: {c}");
    }
    if matches!(how, Break::Header { .. }) {
        assert!(
            c.contains(&file),
            "{rel}: the file {file} is not named: {c}"
        );
    }
    assert!(!c.contains("panick"), "{c}");
}

#[test]
fn fnp_fan_state() {
    fails_alike(
        "validation/fnp_example.toml",
        Break::Header {
            file: "data/engine/fan_state.csv",
            from: "rotational_speed_hz",
            to: "rotor_speed_hz",
        },
        &["rotational_speed", "FNP"],
    );
}

#[test]
fn cnp_core_state() {
    fails_alike(
        "validation/cnp_example.toml",
        Break::Header {
            file: "data/engine/core_state.csv",
            from: "entrance_total_pressure_star",
            to: "entrance_pressure_star",
        },
        &["entrance_total_pressure", "CNP"],
    );
}

#[test]
fn tnp_turbine_state() {
    fails_alike(
        "validation/tnp_example.toml",
        Break::Header {
            file: "data/engine/turbine_state.csv",
            from: "exit_area_m2",
            to: "exit_size_m2",
        },
        &["exit_area", "TNP"],
    );
}

#[test]
fn jnp_jet_state() {
    fails_alike(
        "validation/jnp_stca.toml",
        Break::Header {
            file: "data/engine/stca_jet_state.csv",
            from: "primary_total_pressure_pa",
            to: "primary_pressure_pa",
        },
        &["primary_total_pressure", "JNP"],
    );
}

#[test]
fn flo_states() {
    fails_alike(
        "validation/gas_utilities.toml",
        Break::Header {
            file: "data/engine/flow_states.csv",
            from: "area_m2",
            to: "size_m2",
        },
        &["area_m2", "FLO"],
    );
}

#[test]
fn anp_source_variables() {
    fails_alike(
        "validation/stca_airframe_source.toml",
        Break::Deck {
            from: "gear_down = ",
            to: "gear_position = ",
        },
        &["gear_down", "ANP"],
    );
}

#[test]
fn lev_measured_spectra() {
    fails_alike(
        "validation/lev_table4.toml",
        Break::Header {
            file: "data/lev/table_iv_spectrum.csv",
            from: "spl_db",
            to: "level_db",
        },
        &["spl_db", "LEV"],
    );
}

#[test]
fn eff_pnlt_history() {
    fails_alike(
        "validation/eff_anopp_history.toml",
        Break::Deck {
            from: "pnlt_tpndb = ",
            to: "tone_tpndb = ",
        },
        &["pnlt", "EFF"],
    );
}

#[test]
fn sgljet_jet_parameters() {
    fails_alike(
        "validation/stca_jet_source.toml",
        Break::Deck {
            from: "velocity_m_s = ",
            to: "speed_m_s = ",
        },
        &["velocity", "SGLJET"],
    );
}

#[test]
fn gecor_core_parameters() {
    fails_alike(
        "validation/stca_core_source.toml",
        Break::Deck {
            from: "entrance_total_pressure_pa = ",
            to: "entrance_pressure_pa = ",
        },
        &["entrance_total_pressure", "GECOR"],
    );
}

#[test]
fn sup_suppression_table() {
    fails_alike(
        "validation/stca_jet_source.toml",
        Break::Header {
            file: "data/stca_sources/suppression_ts_above_0.8.csv",
            from: "suppression_db",
            to: "reduction_db",
        },
        &["SUP"],
    );
}

#[test]
fn fan_operating_table() {
    fails_alike(
        "validation/stca_fan_source.toml",
        Break::Header {
            file: "data/stca/fan_state_takeoff.csv",
            from: "rotational_speed_hz",
            to: "rotor_speed_hz",
        },
        &["rotational_speed_hz", "FAN"],
    );
}

/// Every shipped deck still passes `check`.
#[test]
fn shipped_decks_pass_check() {
    let mut failed = Vec::new();
    for folder in ["examples", "validation"] {
        let mut decks: Vec<PathBuf> = std::fs::read_dir(root().join("decks").join(folder))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        decks.sort();
        for d in decks {
            let o = anopp(&["check", d.to_str().unwrap()]);
            if !o.status.success() {
                failed.push(format!("{}: {}", d.display(), stderr(&o)));
            }
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// `check` and `run` of a deck written in a scratch folder beside its
/// CSV files (name, text) both exit 2 with the same message, naming the
/// broken file and every string of `expect`.
fn small_deck_fails_alike(dir: &Path, deck: &str, files: &[(&str, &str)], expect: &[&str]) {
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let d = write_deck(dir, "deck.toml", deck);
    let d = d.to_str().unwrap();
    let c = input_error(&["check", d], "check");
    let r = input_error(&["run", d, "--quiet"], "run");
    assert_eq!(c, r, "check and run disagree");
    for e in expect {
        assert!(c.contains(e), "`{e}` not in: {c}");
    }
}

/// ATM's own atmosphere table (a run of the binary), with its
/// `temperature_k` header renamed.
fn atmosphere_without_temperature(dir: &Path) -> String {
    let d = write_deck(dir, "atm.toml", "[[execute]]\nmodule = \"ATM\"\n");
    let o = anopp(&["run", d.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("atm_out/atmosphere.csv")).unwrap();
    let (head, body) = csv.split_once('\n').unwrap();
    assert!(head.split(',').any(|c| c == "temperature_k"), "{head}");
    format!("{}\n{body}", head.replace("temperature_k", "temp_k"))
}

#[test]
fn abs_and_gra_atmosphere() {
    for module in ["ABS", "GRA"] {
        let dir = scratch("check-inputs-atm");
        let atm = atmosphere_without_temperature(&dir);
        small_deck_fails_alike(
            &dir,
            &format!(
                "[[execute]]\nmodule = \"LOAD\"\nfile = \"atm_bad.csv\"\noutput = \"atmosphere\"\n\n[[execute]]\nmodule = \"{module}\"\n"
            ),
            &[("atm_bad.csv", &atm)],
            &["atm_bad.csv", "temperature_k", "temp_k", module],
        );
    }
}

#[test]
fn sum_spectra() {
    small_deck_fails_alike(
        &scratch("check-inputs-sum"),
        "[[execute]]\nmodule = \"LOAD\"\nfile = \"spec.csv\"\noutput = \"s1\"\n\n[[execute]]\nmodule = \"SUM\"\ninputs = { spectra = [\"s1\"] }\n",
        &[("spec.csv", "observer,time_s,band_hz,level_db\na,0,1000,80\n")],
        &["spec.csv", "spl_db", "level_db", "SUM"],
    );
}

#[test]
fn exp_footprints() {
    small_deck_fails_alike(
        &scratch("check-inputs-exp"),
        "[[execute]]\nmodule = \"LOAD\"\nfile = \"fp.csv\"\noutput = \"f1\"\n\n[[execute]]\nmodule = \"EXP\"\ninputs = { footprints = [\"f1\"] }\noperations = [{ footprint = \"f1\", aircraft = \"x\", day = 1 }]\n",
        &[(
            "fp.csv",
            "observer,x_m,y_m,height_m,sel_db,lamax_dba\na,0,0,1.2,80,70\n",
        )],
        &["fp.csv", "sel_dba", "EXP"],
    );
}

#[test]
fn cer_epnl() {
    small_deck_fails_alike(
        &scratch("check-inputs-cer"),
        "[[execute]]\nmodule = \"LOAD\"\nfile = \"ep.csv\"\noutput = \"e1\"\n\n[[execute]]\nmodule = \"CER\"\ninputs = { epnl = [\"e1\"] }\nmass = 50000.0\nengines = 2\n",
        &[("ep.csv", "observer,epnl\nflyover,90\n")],
        &["ep.csv", "epnl_epndb", "CER"],
    );
}

/// SHKJET on the jet table of the SGLJET deck, which has no jet Mach
/// number column: SHKJET's first required quantity.
#[test]
fn shkjet_jet_parameters() {
    fails_alike(
        "validation/stca_jet_source.toml",
        Break::Deck {
            from: "module = \"SGLJET\"",
            to: "module = \"SHKJET\"",
        },
        &["mach", "SHKJET"],
    );
}

/// ABS with `file`: the user's absorption table is opened at `check` as
/// `run` opens it (a missing or malformed file fails both alike).
#[test]
fn abs_user_table_file() {
    let dir = scratch("check-abs-file");
    let deck = "[[execute]]\nmodule = \"ABS\"\nfile = \"absorption.csv\"\n";
    small_deck_fails_alike(&dir, deck, &[], &["absorption.csv"]);
    small_deck_fails_alike(
        &dir,
        deck,
        &[("absorption.csv", "altitude,50\n0,abc\n")],
        &["absorption.csv"],
    );
}
