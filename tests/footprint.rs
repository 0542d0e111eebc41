//! Footprints (FPT) through the binary: grids, symmetry, contours with
//! areas, the reflection cache against direct evaluation, determinism.

mod common;
use common::*;
use std::path::PathBuf;

/// The STCA footprint deck on a small grid, with extra FPT keys.
fn deck(name: &str, grid: &str, extra: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    let text = std::fs::read_to_string(root().join("decks/examples/stca_footprint.toml"))
        .unwrap()
        .replace(
            "\"../validation/data/",
            &format!("\"{}/decks/validation/data/", root().display()),
        );
    // Replace the grid of the example with the test's.
    let start = text.find("x_min = ").unwrap();
    let end = text.find("height = ").unwrap();
    let text = format!("{}{grid}\n{}", &text[..start], &text[end..]).replace(
        "contour_sel = [80.0, 90.0]",
        &format!("contour_sel = [80.0, 90.0]\n{extra}"),
    );
    let deck = write_deck(&dir, "fp.toml", &text);
    (deck, dir.join("out"))
}

fn run(deck: &std::path::Path, out: &std::path::Path, jobs: &str) -> std::process::Output {
    anopp(&[
        "run",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        jobs,
    ])
}

const GRID: &str =
    "x_min = 2000.0\nx_max = 10000.0\nx_points = 5\ny_min = -1500.0\ny_max = 1500.0\ny_points = 3";

#[test]
fn footprint_table_symmetry_and_contours() {
    let (deck, out) = deck("fp-basic", GRID, "");
    let o = run(&deck, &out, "2");
    assert!(o.status.success(), "{}", stderr(&o));
    // No progress bar when stderr is not a terminal.
    assert!(!stderr(&o).contains("observers,"), "{}", stderr(&o));
    let f = out.join("footprint.csv");
    let (h, rows) = read_csv(&f);
    assert_eq!(
        h,
        [
            "observer",
            "x_m",
            "y_m",
            "height_m",
            "epnl_epndb",
            "sel_dba",
            "lamax_dba",
            "pnltm_tpndb",
            "complete",
            "mirrored"
        ]
    );
    assert_eq!(rows.len(), 15);
    assert_eq!(rows[0][0], "x0_y0");
    // The STCA path has no lateral motion: the y = −1500 row is the mirror
    // of the y = +1500 row, copied and flagged.
    for i in 0..5 {
        let (neg, pos) = (&rows[i], &rows[10 + i]);
        assert_eq!(neg[9], "true");
        assert_eq!(pos[9], "false");
        assert_eq!(&neg[4..8], &pos[4..8]);
    }
    // EPNL falls off to the side of the track at equal x.
    let epnl = column(&f, "epnl_epndb");
    for i in 0..5 {
        assert!(epnl[5 + i] > epnl[10 + i], "column {i}");
    }
    // Contours and areas exist for the requested levels; bigger areas for
    // lower levels.
    let areas = out.join("contour_areas.csv");
    let (_, arows) = read_csv(&areas);
    let epnl_areas: Vec<f64> = arows
        .iter()
        .filter(|r| r[0] == "epnl")
        .map(|r| r[2].parse().unwrap())
        .collect();
    assert_eq!(epnl_areas.len(), 3);
    assert!(epnl_areas[0] >= epnl_areas[1] && epnl_areas[1] >= epnl_areas[2]);
    assert!(out.join("footprint_map.svg").exists());
    assert!(out.join("footprint_contours_epnl.geojson").exists());
    let manifest = std::fs::read_to_string(out.join("anopp-manifest.toml")).unwrap();
    assert!(
        manifest.contains("footprint_map.svg")
            && manifest.contains("footprint_contours_sel.geojson")
    );
}

#[test]
fn one_sided_grid_is_mirrored_for_areas() {
    let one =
        "x_min = 2000.0\nx_max = 10000.0\nx_points = 5\ny_min = 0.0\ny_max = 1500.0\ny_points = 2";
    let two = "x_min = 2000.0\nx_max = 10000.0\nx_points = 5\ny_min = -1500.0\ny_max = 1500.0\ny_points = 3";
    let area = |grid: &str, name: &str| -> Vec<(String, f64)> {
        let (deck, out) = deck(name, grid, "");
        let o = run(&deck, &out, "2");
        assert!(o.status.success(), "{}", stderr(&o));
        let (_, rows) = read_csv(&out.join("contour_areas.csv"));
        rows.iter()
            .map(|r| (r[3].clone(), r[2].parse().unwrap()))
            .collect()
    };
    let (a1, a2) = (area(one, "fp-one"), area(two, "fp-two"));
    for ((s1, x1), (s2, x2)) in a1.iter().zip(&a2) {
        assert_eq!(s1, "two-sided (mirrored)");
        assert_eq!(s2, "as gridded");
        // Same field, same cells: the mirrored one-sided grid encloses the
        // same area as the two-sided grid.
        assert!((x1 - x2).abs() <= 1e-9 * x2.max(1.0), "{x1} vs {x2}");
    }
}

/// The example's region (x 2.5–9 km, y 0–2 km), coarsely.
const EXAMPLE_GRID: &str =
    "x_min = 2500.0\nx_max = 9000.0\nx_points = 5\ny_min = 0.0\ny_max = 2000.0\ny_points = 3";

fn largest_differences(a: &std::path::Path, b: &std::path::Path) -> Vec<(&'static str, f64)> {
    ["epnl_epndb", "sel_dba", "lamax_dba", "pnltm_tpndb"]
        .into_iter()
        .map(|col| {
            let (x, y) = (
                column(&a.join("footprint.csv"), col),
                column(&b.join("footprint.csv"), col),
            );
            assert_eq!(x.len(), y.len());
            let worst = x
                .iter()
                .zip(&y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            (col, worst)
        })
        .collect()
}

/// Issue 17: the footprint's fast path (reflection cache, vector math, SEL's
/// tail interpolated every 4th reception time) against the exact way (every
/// reception time, eq 18 evaluated directly with libm) at every observer.
#[test]
fn fast_footprint_is_within_0_02_db_of_the_exact_computation() {
    let (d1, o1) = deck("fp-fast", EXAMPLE_GRID, "");
    let (d2, o2) = deck(
        "fp-exact",
        EXAMPLE_GRID,
        "ground_method = \"direct\"\ntail_stride = 1",
    );
    assert!(run(&d1, &o1, "2").status.success());
    assert!(run(&d2, &o2, "2").status.success());
    for (col, worst) in largest_differences(&o1, &o2) {
        eprintln!("fast vs exact: largest |Δ {col}| {worst:.5} dB");
        assert!(worst < 0.02, "{col}: {worst}");
    }
}

/// The tail is interpolated only outside the 10-dB-down window and away
/// from the A-weighted peak: EPNL, PNLTM and L_Amax are those of every
/// reception time computed (the same kernel), to rounding.
#[test]
fn tail_stride_leaves_epnl_pnltm_and_lamax_alone() {
    let (d1, o1) = deck("fp-stride4", EXAMPLE_GRID, "tail_stride = 4");
    let (d2, o2) = deck("fp-stride1", EXAMPLE_GRID, "tail_stride = 1");
    assert!(run(&d1, &o1, "1").status.success());
    assert!(run(&d2, &o2, "1").status.success());
    for (col, worst) in largest_differences(&o1, &o2) {
        eprintln!("stride 4 vs 1: largest |Δ {col}| {worst:.6} dB");
        let bound = if col == "sel_dba" { 0.02 } else { 1e-9 };
        assert!(worst <= bound, "{col}: {worst}");
    }
}

#[test]
fn reflection_cache_changes_epnl_by_less_than_0_02() {
    let (d1, o1) = deck("fp-cache", GRID, "ground_method = \"cache\"");
    let (d2, o2) = deck("fp-direct", GRID, "ground_method = \"direct\"");
    assert!(run(&d1, &o1, "2").status.success());
    assert!(run(&d2, &o2, "2").status.success());
    let mut worst: f64 = 0.0;
    for col in ["epnl_epndb", "sel_dba", "lamax_dba", "pnltm_tpndb"] {
        let (a, b) = (
            column(&o1.join("footprint.csv"), col),
            column(&o2.join("footprint.csv"), col),
        );
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs());
        }
    }
    eprintln!("cache vs direct: largest difference in EPNL/SEL/LAmax/PNLTM {worst:.4} dB");
    assert!(worst < 0.02, "{worst}");
}

#[test]
fn footprint_bytes_do_not_depend_on_the_thread_count() {
    let mut outs = Vec::new();
    for jobs in ["1", "2", "8"] {
        let (deck, out) = deck(&format!("fp-jobs-{jobs}"), GRID, "");
        let o = run(&deck, &out, jobs);
        assert!(o.status.success(), "{}", stderr(&o));
        let names = files(&out);
        let bytes: Vec<Vec<u8>> = names
            .iter()
            .filter(|n| !n.ends_with(".toml"))
            .map(|n| std::fs::read(out.join(n)).unwrap())
            .collect();
        outs.push((names, bytes));
    }
    assert!(outs.windows(2).all(|w| w[0] == w[1]));
}

/// The AVX2 forms of the fast path (chosen at run time) and the baseline
/// ones give the same bytes, so the outputs do not depend on the CPU.
#[test]
fn footprint_bytes_do_not_depend_on_avx2() {
    let mut outs = Vec::new();
    for no_avx2 in [false, true] {
        let (deck, out) = deck(&format!("fp-avx2-{no_avx2}"), EXAMPLE_GRID, "");
        let mut cmd = std::process::Command::new(bin());
        cmd.args([
            "run",
            deck.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(root());
        if no_avx2 {
            cmd.env("ANOPP_NO_AVX2", "1");
        } else {
            cmd.env_remove("ANOPP_NO_AVX2");
        }
        let o = cmd.output().expect("run anopp");
        assert!(o.status.success(), "{}", stderr(&o));
        let names = files(&out);
        let bytes: Vec<Vec<u8>> = names
            .iter()
            .filter(|n| !n.ends_with(".toml"))
            .map(|n| std::fs::read(out.join(n)).unwrap())
            .collect();
        outs.push((names, bytes));
    }
    assert!(outs[0] == outs[1]);
}

#[test]
fn bad_footprint_requests_are_input_errors() {
    let (deck, out) = deck(
        "fp-bad",
        "centre_x = 5000.0\nradii = [1000.0]\nangles = [0.0, 90.0]",
        "",
    );
    // Contours need a rectangular grid.
    let o = run(&deck, &out, "1");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("contours need a rectangular grid"),
        "{}",
        stderr(&o)
    );
    assert!(!out.join("footprint.csv").exists());
}

#[test]
fn spectra_are_written_only_when_asked_and_match_pro() {
    let (deck, out) = deck(
        "fp-spectra",
        GRID,
        "write_spectra = true\nground_method = \"direct\"",
    );
    let o = run(&deck, &out, "2");
    assert!(o.status.success(), "{}", stderr(&o));
    let f = out.join("footprint_spectra.csv");
    let (h, rows) = read_csv(&f);
    assert_eq!(
        h,
        ["observer", "time_s", "band_hz", "frequency_hz", "spl_db"]
    );
    // 10 computed observers (the 5 mirrored ones are not repeated), 24 bands.
    let names: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names.len(), 10);
    assert_eq!(rows.len() % 24, 0);
    assert!(!out.join("footprint_spectra.csv.tmp").exists());
    assert!(std::fs::read_to_string(out.join("anopp-manifest.toml"))
        .unwrap()
        .contains("footprint_spectra.csv"));
    // The same observer through GEO + PRO gives the same spectra.
    let dir = scratch("fp-spectra-pro");
    let text = std::fs::read_to_string(root().join("decks/examples/stca_footprint.toml"))
        .unwrap()
        .replace(
            "\"../validation/data/",
            &format!("\"{}/decks/validation/data/", root().display()),
        );
    let cut = text.find("[[execute]]\nmodule = \"FPT\"").unwrap();
    let text = format!(
        "{}[[execute]]\nmodule = \"GEO\"\nobservers = [{{ name = \"x2_y1\", x = 6000.0, y = 0.0, height = 1.2192 }}]\n\n\
         [[execute]]\nmodule = \"PRO\"\ninputs = {{ source = [\"jet\", \"core\"] }}\nsource_radius = 0.3048\nflow_resistance = 149975.0\n\n\
         [deck.output]\ntables = [\"received_spectra\"]\n",
        &text[..cut]
    );
    let deck2 = write_deck(&dir, "p.toml", &text);
    let o = anopp(&["run", deck2.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pro = column(&dir.join("p_out/received_spectra.csv"), "spl_db");
    let fpt: Vec<f64> = rows
        .iter()
        .filter(|r| r[0] == "x2_y1")
        .map(|r| r[4].parse().unwrap())
        .collect();
    assert_eq!(pro.len(), fpt.len());
    // Same code path, same numbers.
    assert_eq!(pro, fpt);
}

/// Open contours and incomplete windows are said: `closed` in
/// contour_areas, "(open)" and crosses on the map, a map per metric with its
/// unit, legend lines that differ per level (issue 11).
#[test]
fn open_contours_and_incomplete_windows_are_marked() {
    // A grid that runs past the end of the path (x 12.15 km) and off the
    // loud region: every contour there is open.
    let grid =
        "x_min = 4000.0\nx_max = 16000.0\nx_points = 5\ny_min = 0.0\ny_max = 600.0\ny_points = 2";
    let (deck, out) = deck("fp-open", grid, "");
    let o = run(&deck, &out, "2");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("contour(s) are open"), "{}", stderr(&o));
    let (h, rows) = read_csv(&out.join("contour_areas.csv"));
    let ci = h.iter().position(|c| c == "closed").expect("closed column");
    let ii = h.iter().position(|c| c == "incomplete_inside").unwrap();
    let (fh, frows) = read_csv(&out.join("footprint.csv"));
    let comp = fh.iter().position(|c| c == "complete").unwrap();
    let epnl = fh.iter().position(|c| c == "epnl_epndb").unwrap();
    for r in &rows {
        let level: f64 = r[1].parse().unwrap();
        // Independent count: observers at or above the level whose window
        // is incomplete (each one-sided row counts twice when mirrored).
        let inside: usize = frows
            .iter()
            .filter(|f| {
                f[comp] == "false" && r[0] == "epnl" && f[epnl].parse::<f64>().unwrap() >= level
            })
            .map(|f| if f[2] == "0" { 1 } else { 2 })
            .sum();
        if r[0] == "epnl" {
            assert_eq!(r[ii].parse::<f64>().unwrap() as usize, inside, "{r:?}");
        }
        if r[ii] != "0" {
            assert_eq!(r[ci], "false", "{r:?}");
        }
    }
    assert!(rows.iter().any(|r| r[ci] == "false"), "{rows:?}");
    let svg = std::fs::read_to_string(out.join("footprint_map.svg")).unwrap();
    assert!(svg.contains("Field (EPNdB)"), "colour legend without unit");
    if frows.iter().any(|f| f[comp] == "false") {
        assert!(
            svg.contains("id=\"incomplete-windows\"")
                && svg.contains("incomplete 10-dB-down window")
        );
    }
    assert!(svg.contains("(open)"));
    // The legend lines differ from level to level.
    let styles: Vec<&str> = svg
        .lines()
        .filter(|l| l.contains("legend-contour-line"))
        .map(|l| &l[l.find("stroke-width").unwrap()..])
        .collect();
    assert_eq!(styles.len(), 3);
    assert!(
        styles[0] != styles[1] && styles[1] != styles[2] && styles[0] != styles[2],
        "{styles:?}"
    );
    // SEL contours were asked for too: their own map, in dBA.
    let sel = std::fs::read_to_string(out.join("footprint_map_sel.svg")).unwrap();
    assert!(sel.contains("SEL footprint") && sel.contains("Field (dBA)"));
}

/// FPT gathers its tables as PRO does (one chain, issue 12): the GRA table
/// is needed only when ground effects are on, as PRO documents.
#[test]
fn fpt_needs_the_ground_table_only_when_ground_effects_are_on() {
    let (deck, out) = deck("fp-chain", GRID, "ground_method = \"table\"");
    let text = std::fs::read_to_string(&deck).unwrap();
    assert!(text.contains("effects = \"both\""));
    // Effects on, no GRA table bound: refused, naming the table.
    let o = run(&deck, &out, "1");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("ground_effects"), "{}", stderr(&o));
    // Effects off: no GRA table is needed (FPT used to demand one).
    std::fs::write(
        &deck,
        text.replace("effects = \"both\"", "effects = \"none\""),
    )
    .unwrap();
    let o = run(&deck, &out, "1");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("footprint.csv").exists());
}

/// FPT takes GEO's source systems (`sources`): a named system with no
/// offset gives the body system's footprint, and a lateral offset turns the
/// mirror symmetry off (issue 12: FPT took body and wind only).
#[test]
fn fpt_uses_geo_source_systems() {
    let (d0, o0) = deck("fp-sys-body", GRID, "");
    let (d1, o1) = deck(
        "fp-sys-named",
        GRID,
        "sources = [{ name = \"engine\" }]\nsource_system = \"engine\"",
    );
    let (d2, o2) = deck(
        "fp-sys-offset",
        GRID,
        "sources = [{ name = \"engine\", dy = 5.0 }]\nsource_system = \"engine\"",
    );
    for (d, o) in [(&d0, &o0), (&d1, &o1), (&d2, &o2)] {
        let r = run(d, o, "2");
        assert!(r.status.success(), "{}", stderr(&r));
    }
    let read = |o: &std::path::Path| std::fs::read_to_string(o.join("footprint.csv")).unwrap();
    assert_eq!(read(&o0), read(&o1));
    let offset = read(&o2);
    assert!(
        !offset.contains(",true\n"),
        "no observer mirrored with a lateral offset"
    );
    assert!(read(&o0).contains(",true\n"), "the body system mirrors");
    assert_ne!(
        column(&o0.join("footprint.csv"), "epnl_epndb"),
        column(&o2.join("footprint.csv"), "epnl_epndb")
    );
    let (d3, o3) = deck("fp-sys-unknown", GRID, "source_system = \"nacelle\"");
    let r = run(&d3, &o3, "1");
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(
        stderr(&r).contains("no source system `nacelle` (systems: body, wind)"),
        "{}",
        stderr(&r)
    );
}
