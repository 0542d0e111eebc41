//! Issue 17: planning reads the LOADed files and checks the tables bound
//! to each entry on the thread pool, each as soon as what it needs is
//! there, so a later entry's check can finish before an earlier one's.
//! The error reported is still the first in deck order, the same from
//! `check` and from `run` at any --jobs. Each deck has two errors, one
//! behind a large file (slow to read and check) and one quick to find,
//! in either order.

mod common;
use common::*;
use std::path::Path;

/// Spectra SUM cannot read (`level_db`, not `spl_db`), `rows` rows of
/// them: a file that takes a while to read.
fn bad_spectra(rows: usize) -> String {
    let mut s = String::from("observer,time_s,band_hz,level_db\n");
    for i in 0..rows {
        s.push_str(&format!("a,{}.5,1000,80\n", i));
    }
    s
}

/// A CSV whose last row is short, after `rows` good ones: LOAD's read of
/// it fails at its end.
fn ragged(rows: usize) -> String {
    let mut s = String::from("a,b\n");
    for i in 0..rows {
        s.push_str(&format!("{i},1\n"));
    }
    s.push_str("7\n");
    s
}

const SUM_BAD: &str =
    "[[execute]]\nmodule = \"LOAD\"\nfile = \"spec.csv\"\noutput = \"s1\"\n\n[[execute]]\nmodule = \"SUM\"\ninputs = { spectra = [\"s1\"] }\n\n";
const CER_BAD: &str = "[[execute]]\nmodule = \"LOAD\"\nfile = \"ep.csv\"\noutput = \"e1\"\n\n[[execute]]\nmodule = \"CER\"\ninputs = { epnl = [\"e1\"] }\nmass = 50000.0\nengines = 2\n\n";
const RAGGED: &str = "[[execute]]\nmodule = \"LOAD\"\nfile = \"ragged.csv\"\noutput = \"r\"\n\n";
const UNKNOWN: &str = "[[execute]]\nmodule = \"NOPE\"\n\n";

/// The error lines of a failed command.
/// `check` and `run` at --jobs 1 and 2 (a few times each: the order in
/// which the checks finish varies) all fail with exit 2 and one and the
/// same error, which contains every string of `expect` and none of
/// `not`.
fn first_error_is(dir: &Path, deck: &str, expect: &[&str], not: &[&str]) {
    let d = write_deck(dir, "deck.toml", deck);
    let d = d.to_str().unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let want = input_error(&["check", d], "check");
    for e in expect {
        assert!(want.contains(e), "`{e}` not in: {want}");
    }
    for e in not {
        assert!(!want.contains(e), "`{e}` in: {want}");
    }
    for jobs in ["1", "2"] {
        for _ in 0..3 {
            let got = input_error(
                &["run", d, "--quiet", "--jobs", jobs, "--out", out],
                &format!("--jobs {jobs}"),
            );
            assert_eq!(got, want, "--jobs {jobs}");
        }
    }
}

fn setup(name: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    std::fs::write(dir.join("spec.csv"), bad_spectra(20_000)).unwrap();
    std::fs::write(dir.join("ep.csv"), "observer,epnl\nflyover,90\n").unwrap();
    std::fs::write(dir.join("ragged.csv"), ragged(20_000)).unwrap();
    dir
}

/// Two bad LOADed inputs in different steps: SUM's (entry 2, a large
/// file), then CER's (entry 4, a small one).
#[test]
fn two_bad_loaded_inputs_report_the_first_in_deck_order() {
    let dir = setup("plan-order-checks");
    first_error_is(
        &dir,
        &format!("{SUM_BAD}{CER_BAD}"),
        &["entry 2 (SUM)", "spec.csv", "spl_db"],
        &["ep.csv", "CER"],
    );
    // And the other way round.
    first_error_is(
        &dir,
        &format!("{CER_BAD}{SUM_BAD}"),
        &["entry 2 (CER)", "ep.csv", "epnl_epndb"],
        &["spec.csv", "SUM"],
    );
}

/// A bad LOADed input before a file that cannot be read, and a file that
/// cannot be read (at its last line) before a bad LOADed input.
#[test]
fn a_failed_check_and_a_failed_read_report_the_first_in_deck_order() {
    let dir = setup("plan-order-read");
    first_error_is(
        &dir,
        &format!("{SUM_BAD}{RAGGED}"),
        &["entry 2 (SUM)", "spec.csv"],
        &["ragged.csv"],
    );
    first_error_is(
        &dir,
        &format!("{RAGGED}{CER_BAD}"),
        &["ragged.csv:20002", "expected 2 fields"],
        &["ep.csv"],
    );
}

/// A deck error the binding pass finds at once (an unknown module) after
/// a bad LOADed input is reported after it; one before a bad file first.
#[test]
fn a_deck_error_and_a_failed_check_report_the_first_in_deck_order() {
    let dir = setup("plan-order-deck");
    first_error_is(
        &dir,
        &format!("{SUM_BAD}{UNKNOWN}"),
        &["entry 2 (SUM)", "spec.csv"],
        &["NOPE"],
    );
    first_error_is(
        &dir,
        &format!("{CER_BAD}{UNKNOWN}{RAGGED}"),
        &["entry 2 (CER)", "ep.csv"],
        &["NOPE", "ragged.csv"],
    );
    first_error_is(
        &dir,
        &format!("{UNKNOWN}{RAGGED}{SUM_BAD}"),
        &["unknown module `NOPE`"],
        &["ragged.csv", "spec.csv"],
    );
}
