//! Benchmarks of issue 8 (run with `cargo bench`; see benches/README.md).
//! Whole-process timings run the release binary on the real decks.

use std::process::Command;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use propagation::ground::{reflection_geometry_from_elevation, GroundEffect, Surface};
use propagation::ground_cache::ReflectionCache;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_deck(deck: &str, jobs: &str, out: &std::path::Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_anopp"))
        .args([
            "run",
            deck,
            "--quiet",
            "--jobs",
            jobs,
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(root())
        .status()
        .expect("run anopp");
    assert!(status.success(), "{deck}");
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = root().join("target").join("bench-scratch").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stca_jet_deck(c: &mut Criterion) {
    let out = scratch("stca_jet");
    c.bench_function("stca_jet_deck_whole_process", |b| {
        b.iter(|| run_deck("decks/validation/stca_jet.toml", "2", &out))
    });
}

/// The STCA whole aircraft, whole process (issue 17 targets: per-component
/// deck ≤ 250 ms, total only ≤ 50 ms).
fn stca_aircraft_decks(c: &mut Criterion) {
    let out = scratch("stca_aircraft");
    let mut g = c.benchmark_group("stca_aircraft");
    g.sample_size(20);
    for (name, deck) in [
        (
            "per_component_whole_process",
            "decks/validation/stca_aircraft.toml",
        ),
        (
            "total_only_whole_process",
            "decks/validation/stca_aircraft_total.toml",
        ),
    ] {
        g.bench_function(name, |b| b.iter(|| run_deck(deck, "2", &out)));
    }
    g.finish();
}

/// The 81 × 41 STCA footprint example at 1 and 2 threads (targets: at most
/// 1.5 s at 2 threads (issue 17), at least 1.8× from 1 to 2).
fn footprint(c: &mut Criterion) {
    let out = scratch("footprint");
    let mut g = c.benchmark_group("footprint_81x41");
    g.sample_size(10).measurement_time(Duration::from_secs(100));
    for jobs in ["2", "1"] {
        g.bench_function(format!("jobs_{jobs}"), |b| {
            b.iter(|| run_deck("decks/examples/stca_footprint.toml", jobs, &out))
        });
    }
    g.finish();
}

/// A 21 × 9 footprint: with the 81 × 41 one, cost against observers.
fn small_footprint(c: &mut Criterion) {
    let deck = root()
        .join("target")
        .join("bench-scratch")
        .join("fp_small.toml");
    std::fs::create_dir_all(deck.parent().unwrap()).unwrap();
    let text = std::fs::read_to_string(root().join("decks/examples/stca_footprint.toml"))
        .unwrap()
        .replace(
            "\"../validation/data/",
            &format!("\"{}/decks/validation/data/", root().display()),
        )
        .replace("x_points = 81", "x_points = 21")
        .replace("y_points = 41", "y_points = 9");
    std::fs::write(&deck, text).unwrap();
    let out = scratch("fp_small");
    let mut g = c.benchmark_group("footprint_21x9");
    g.sample_size(10);
    g.bench_function("jobs_2", |b| {
        b.iter(|| run_deck(deck.to_str().unwrap(), "2", &out))
    });
    g.finish();
}

/// The per-subband kernel: absorption and ground effect for one subband of
/// one reception time, direct and through the reflection cache.
fn kernel(c: &mut Criterion) {
    let ground = GroundEffect {
        surface: Surface::DelanyBazley {
            flow_resistance_kg_s_m3: 149_975.0,
        },
        incoherence: 0.01,
        subbands: 5,
        air_density_kg_m3: 1.184,
    };
    let geo = reflection_geometry_from_elevation(1500.0, 12f64.to_radians(), 1.2192).unwrap();
    let c_air = 346.1;
    let freqs: Vec<f64> = (17..=40)
        .flat_map(|n| {
            let f = 10f64.powf(n as f64 / 10.0);
            (-2..=2).map(move |h| f * 10f64.powf(h as f64 / 50.0))
        })
        .collect();
    let cache = ReflectionCache::new(&ground, c_air, &freqs);
    let alpha = 0.004; // dB/m
    c.bench_function("subband_kernel_direct_120_subbands", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &f in &freqs {
                let att = (-alpha * geo.r_direct_m * std::f64::consts::LN_10 / 10.0).exp();
                s += att * ground.subband_factor_for(f, &geo, c_air).unwrap();
            }
            std::hint::black_box(s)
        })
    });
    c.bench_function("subband_kernel_cached_120_subbands", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for j in 0..freqs.len() {
                let att = (-alpha * geo.r_direct_m * std::f64::consts::LN_10 / 10.0).exp();
                s += att * cache.factor(j, &geo).unwrap();
            }
            std::hint::black_box(s)
        })
    });
}

criterion_group!(
    benches,
    kernel,
    stca_jet_deck,
    stca_aircraft_decks,
    small_footprint,
    footprint
);
criterion_main!(benches);
