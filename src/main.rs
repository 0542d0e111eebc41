//! `anopp`: the command-line tool. Thin layer over the library crates:
//! parse the CLI, load decks, plan, run, write.
//!
//! Exit status: 0 success; 1 a run failed (or `compare` found differences);
//! 2 bad usage, a bad deck or unreadable input.

mod compare;
mod deck;
mod executive;
mod output;
mod shard;
mod summary;
mod sweep;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use rayon::prelude::*;

use anopp_core::module::{ParamDefault, ParamKind};
use anopp_core::{Error, ErrorKind};

#[derive(Parser)]
#[command(
    name = "anopp",
    version,
    about = "Aircraft Noise Prediction Program (ANOPP Level III) in Rust"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one or more decks; each writes its tables as CSV into its own folder.
    Run {
        #[arg(required = true, value_name = "DECK")]
        decks: Vec<PathBuf>,
        /// Output folder (one deck), or parent folder of one folder per deck (several).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Print only errors.
        #[arg(long, short)]
        quiet: bool,
        /// Also write an SVG per observer: PNLT against time with PNLTM and the
        /// 10-dB-down window, and the spectrum at PNLTM (plots/).
        #[arg(long)]
        plot: bool,
        /// Compute only part K of N (K = 1 … N) of a sweep or a footprint,
        /// with a shard manifest; join the parts with `anopp merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Join the folders of a sharded run into the unsharded run's tables.
    Merge {
        #[arg(required = true, value_name = "PART_DIR")]
        parts: Vec<PathBuf>,
        /// Folder for the joined tables.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Parse and validate decks without running anything.
    Check {
        #[arg(required = true, value_name = "DECK")]
        decks: Vec<PathBuf>,
    },
    /// List the modules a deck can use.
    Modules,
    /// Show a module's parameters (units, defaults, ranges) and tables.
    Explain { module: String },
    /// Compare two output folders or two CSV tables.
    Compare {
        a: PathBuf,
        b: PathBuf,
        /// Relative tolerance.
        #[arg(long, default_value_t = 1e-9)]
        rtol: f64,
        /// Absolute tolerance.
        #[arg(long, default_value_t = 1e-12)]
        atol: f64,
    },
}

fn exit_code(kind: ErrorKind) -> u8 {
    match kind {
        ErrorKind::Input => 2,
        ErrorKind::Run => 1,
    }
}

/// Default output folder: beside the deck, `<stem>_out`.
fn default_out(deck: &Path) -> PathBuf {
    let stem = deck
        .file_stem()
        .map_or("deck".into(), |s| s.to_string_lossy().to_string());
    deck.parent()
        .unwrap_or(Path::new("."))
        .join(format!("{stem}_out"))
}

fn run_one(
    deck_path: &Path,
    out: &Path,
    threads: usize,
    quiet: bool,
    plot: bool,
    shard: Option<(usize, usize)>,
    exit_after: bool,
) -> Result<(usize, usize, usize, String), Error> {
    let d = deck::load(deck_path)?;
    if let Some(s) = sweep::parse(&d)? {
        let (n, w, failed) = sweep::run(&d, &s, out, threads, quiet, shard)?;
        if failed > 0 {
            return Err(Error::run(format!(
                "{}: {failed} of the sweep's cases failed (see sweep_cases.csv; {n} table(s) in {})",
                deck_path.display(),
                out.display()
            )));
        }
        return Ok((n, 0, w, String::new()));
    }
    if let Some((k, n)) = shard {
        if !d
            .entries
            .iter()
            .any(|e| e.module.eq_ignore_ascii_case("FPT"))
        {
            return Err(Error::input(format!(
                "{}: --shard {k}/{n}: only sweeps ([[sweep]]) and footprints (FPT) can be sharded",
                deck_path.display()
            )));
        }
        footprint::shard::set_mode(footprint::shard::Mode::Part { k, n });
    }
    let plan = executive::plan(d)?;
    // Clear an earlier run's tables before computing, so a failure cannot
    // leave stale tables that look like this run's.
    output::clear_previous(out)?;
    let mut warn = |w: &str| {
        if !quiet {
            eprintln!("{w}");
        }
    };
    // A progress bar only for one deck at a time, on a terminal.
    let progress = !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr());
    let result = executive::execute(&plan, threads, progress, Some(out), &mut warn)?;
    let discard = |e: Error| {
        for (_, tmp) in &result.staged {
            let _ = std::fs::remove_file(tmp);
        }
        e
    };
    let mut extra = result.files.clone();
    if plot || plan.deck.plot {
        extra.extend(output::plots(&result.store).map_err(discard)?);
    }
    let written = output::write_outputs(
        &plan,
        &result.store,
        out,
        &result.warnings,
        &extra,
        &result.staged,
    )
    .map_err(discard)?;
    if let Some((k, n)) = shard {
        let parts: Vec<String> = result
            .files
            .iter()
            .map(|(f, _)| f.clone())
            .filter(|f| f.ends_with("_part.csv"))
            .collect();
        shard::write_manifest(out, &plan.deck, "footprint", k, n, 0..0, &parts)?;
    }
    // What the caller prints after the tables are written (unless
    // --quiet), in deck order: the modules' notes (CER's certification
    // summary: not warnings, so not counted nor in the manifest), then the
    // EPNL of every written epnl table, per observer and component.
    let mut summary: String = result.notes.iter().map(|n| format!("{n}\n")).collect();
    summary.extend(
        plan.written
            .iter()
            .filter_map(|n| summary::epnl_summary(n, result.store.get(n)?)),
    );
    // Tables are the CSV files; plots, maps and GeoJSON are other files.
    let tables = written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .count();
    let counts = (
        tables,
        written.len() - tables,
        result.warnings.len(),
        summary,
    );
    if exit_after {
        // The process ends after this deck: its tables go back to the OS
        // at once instead of being freed row by row (2 % of a whole-
        // aircraft run's instructions).
        std::mem::forget(result);
        std::mem::forget(plan);
    }
    Ok(counts)
}

/// glibc's allocator gives every block above its mmap threshold (128 KiB
/// at first, adjusted as blocks are freed) pages of its own and returns
/// them on free: a module's tables, built and dropped step after step,
/// then touch fresh pages each time, and the page faults were a quarter of
/// a whole-aircraft run's CPU time. Above 64 MiB only, and trimming from
/// 128 MiB, the freed memory is reused instead (task-clock 102 → 81 ms on
/// the STCA total deck; benches/README.md).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn tune_allocator() {
    // SAFETY: mallopt only sets allocator parameters; called before any
    // other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 64 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 128 << 20);
    }
}
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn tune_allocator() {}

fn main() -> ExitCode {
    tune_allocator();
    // Module panics are caught by the executive and reported as a failed
    // run; keep the default hook's backtrace off the user's terminal.
    // ANOPP_BACKTRACE=1 keeps it, for developers hunting the bug.
    if std::env::var_os("ANOPP_BACKTRACE").is_none() {
        std::panic::set_hook(Box::new(|_| {}));
    }
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            decks,
            out,
            jobs,
            quiet,
            plot,
            shard,
        } => {
            let shard = match shard.as_deref().map(shard::parse_spec).transpose() {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let threads =
                jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            if threads == 0 {
                eprintln!("error: --jobs must be at least 1");
                return ExitCode::from(2);
            }
            if let Err(e) = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build_global()
            {
                eprintln!("error: cannot start worker threads: {e}");
                return ExitCode::from(1);
            }
            let outs: Vec<PathBuf> = decks
                .iter()
                .map(|d| match (&out, decks.len()) {
                    (Some(o), 1) => o.clone(),
                    (Some(o), _) => o.join(d.file_stem().unwrap_or_default()),
                    (None, _) => default_out(d),
                })
                .collect();
            let mut seen = std::collections::BTreeSet::new();
            for o in &outs {
                if !seen.insert(o.clone()) {
                    eprintln!(
                        "error: two decks would write to the same folder {}",
                        o.display()
                    );
                    return ExitCode::from(2);
                }
            }
            let results: Vec<_> = decks
                .par_iter()
                .zip(outs.par_iter())
                .map(|(d, o)| {
                    (
                        d,
                        o,
                        run_one(d, o, threads, quiet, plot, shard, decks.len() == 1),
                    )
                })
                .collect();
            let mut code = 0u8;
            for (d, o, r) in results {
                match r {
                    Ok((n, files, w, summary)) => {
                        if !quiet {
                            eprint!("{summary}");
                            eprintln!(
                                "ok      {}: {n} table(s){} in {}{}",
                                d.display(),
                                if files > 0 {
                                    format!(" and {files} other file(s)")
                                } else {
                                    String::new()
                                },
                                o.display(),
                                if w > 0 {
                                    format!(", {w} warning(s)")
                                } else {
                                    String::new()
                                }
                            );
                        }
                    }
                    Err(e) => {
                        eprintln!("error: {e}");
                        eprintln!("failed  {}", d.display());
                        code = code.max(exit_code(e.kind));
                    }
                }
            }
            ExitCode::from(code)
        }
        Command::Check { decks } => {
            let mut code = 0u8;
            for d in &decks {
                let mut cases = None;
                match deck::load(d).and_then(|d| {
                    if let Some(s) = sweep::parse(&d)? {
                        sweep::plan_cases(&d, &s, 0..s.count())?;
                        cases = Some(s.count());
                    }
                    executive::plan(d)
                }) {
                    Ok(plan) => {
                        for w in &plan.warnings {
                            eprintln!("{w}");
                        }
                        println!(
                            "ok      {}: {} entries{}",
                            d.display(),
                            plan.steps.len(),
                            cases.map_or(String::new(), |n| format!(", a sweep of {n} cases"))
                        );
                    }
                    Err(e) => {
                        eprintln!("error: {e}");
                        code = code.max(exit_code(e.kind));
                    }
                }
            }
            ExitCode::from(code)
        }
        Command::Merge { parts, out } => match shard::merge(&parts, &out) {
            Ok(n) => {
                eprintln!(
                    "ok      merged {} part(s): {n} table(s) in {}",
                    parts.len(),
                    out.display()
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(exit_code(e.kind))
            }
        },
        Command::Modules => {
            for m in executive::registry() {
                println!("{:<5} {:<6} {}", m.code(), m.section(), m.title());
            }
            ExitCode::SUCCESS
        }
        Command::Explain { module } => match executive::find_module(&module) {
            _ if module.eq_ignore_ascii_case("units") => {
                print!("{}", units_help());
                ExitCode::SUCCESS
            }
            Some(m) => {
                print!("{}", explain(m));
                if m.code() == "LOAD" {
                    print!("\n{}", units_help());
                }
                ExitCode::SUCCESS
            }
            None => {
                let codes: Vec<&str> = executive::registry().iter().map(|m| m.code()).collect();
                eprintln!(
                    "error: unknown module `{module}` (available: {}; `anopp explain units` lists the unit suffixes)",
                    codes.join(", ")
                );
                ExitCode::from(2)
            }
        },
        Command::Compare { a, b, rtol, atol } => {
            if !(rtol >= 0.0 && atol >= 0.0) {
                eprintln!("error: tolerances must be non-negative");
                return ExitCode::from(2);
            }
            match compare::compare(&a, &b, rtol, atol) {
                Ok(r) => {
                    for p in &r.problems {
                        println!("{p}");
                    }
                    for d in r.differences.iter().take(20) {
                        let row = if d.row.is_empty() {
                            String::new()
                        } else {
                            format!(" ({})", d.row)
                        };
                        let how = if d.categorical {
                            "changed".to_string()
                        } else {
                            format!("{:.3}× tolerance", d.excess)
                        };
                        println!(
                            "{}:{}{row} column {}: {} vs {} ({how})",
                            d.file, d.line, d.column, d.a, d.b
                        );
                    }
                    if r.differences.len() > 20 {
                        println!("… and {} more differences", r.differences.len() - 20);
                    }
                    println!(
                        "{}: {} file(s), {} cell(s) compared, {} outside tolerance (rtol {rtol}, atol {atol})",
                        if r.ok() { "same" } else { "different" },
                        r.compared_files,
                        r.compared_cells,
                        r.differences.len()
                    );
                    ExitCode::from(if r.ok() { 0 } else { 1 })
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
    }
}

/// Every unit suffix a CSV column name or a LOAD `unit` may carry.
fn units_help() -> String {
    use std::fmt::Write;
    let mut s = String::from(
        "Unit suffixes accepted in CSV column names (`altitude_ft`) and in LOAD's \
         `unit = \"...\"`;\nvalues are converted to SI on reading. Tables are written \
         in the deck's units (SI or US).\n\n",
    );
    let _ = writeln!(s, "  {:<12} {:<24} SI value", "suffix", "quantity");
    for u in anopp_core::units::all_units() {
        let si = u.dim.suffix(anopp_core::UnitSystem::Si);
        let rule = if u.offset != 0.0 {
            format!(
                "{} × x + {} {si}",
                anopp_core::csvio::format_number_digits(u.scale, Some(10)),
                anopp_core::csvio::format_number_digits(u.offset, Some(10))
            )
        } else {
            format!(
                "{} × x {si}",
                anopp_core::csvio::format_number_digits(u.scale, Some(10))
            )
        };
        let _ = writeln!(
            s,
            "  {:<12} {:<24} {rule}",
            u.suffix,
            format!("{:?}", u.dim)
        );
    }
    let _ = writeln!(
        s,
        "\nA name whose last part is none of these is a dimensionless column (`mach`, \
         `observer`); an unknown `unit = \"...\"` is an error."
    );
    s
}

fn explain(m: &dyn anopp_core::Module) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "{} - {} (manual {})\n", m.code(), m.title(), m.section());
    let _ = writeln!(s, "{}\n", m.summary());
    let _ = writeln!(s, "Parameters (deck units: SI, with U.S. in parentheses):");
    if m.params().is_empty() {
        let _ = writeln!(s, "  (none: {} is set by its input tables alone)", m.code());
    }
    for p in m.params() {
        let kind = match p.kind {
            ParamKind::Real(d) => format!("number, {}", d.describe()),
            ParamKind::RealList(d) => format!("list of numbers, {}", d.describe()),
            ParamKind::Int => "integer".into(),
            ParamKind::Bool => "true/false".into(),
            ParamKind::Choice(c) => format!("one of {}", c.join(" | ")),
            ParamKind::Text => "text".into(),
            ParamKind::TextList => "list of text".into(),
            ParamKind::Any => "structured".into(),
        };
        let def = match p.default {
            ParamDefault::Required => "required".to_string(),
            ParamDefault::Optional => "optional".to_string(),
            ParamDefault::Real(x) => format!("default {}", anopp_core::csvio::format_number(x)),
            ParamDefault::Int(i) => format!("default {i}"),
            ParamDefault::Bool(b) => format!("default {b}"),
            ParamDefault::Text(t) => format!("default \"{t}\""),
        };
        let bounds = |word: &str, (lo, hi): (f64, f64), outside: &str| {
            let f = anopp_core::csvio::format_number;
            format!(", {word} {} … {} ({outside})", f(lo), f(hi))
        };
        let range = p
            .range
            .map(|r| {
                let outside = match p.severity {
                    anopp_core::Severity::Error => "error outside",
                    anopp_core::Severity::Warn => "warning outside",
                };
                bounds("range", r, outside)
            })
            .unwrap_or_default();
        let limits = p
            .limits
            .map(|l| bounds("limits", l, "error outside"))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "  {:<20} {kind}; {def}{range}{limits}\n  {:<20} {}",
            p.key, "", p.doc
        );
    }
    let slots = |title: &str, list: &[anopp_core::TableSlot], s: &mut String| {
        let _ = writeln!(s, "{title}");
        if list.is_empty() {
            let _ = writeln!(s, "  (none)");
        }
        for t in list {
            let _ = writeln!(
                s,
                "  {:<20} table `{}`{}: {}",
                t.role,
                if t.default_name.is_empty() {
                    "(named by output)"
                } else {
                    t.default_name
                },
                if t.required { "" } else { " (optional)" },
                t.doc
            );
        }
    };
    slots("Input tables:", m.inputs(), &mut s);
    slots("Output tables:", m.outputs(), &mut s);
    s
}
