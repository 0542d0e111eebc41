//! The executive: binds each deck entry to its module, validates its
//! parameters, binds its tables by name (ANOPP's data base), and runs the
//! entries in order. Planning does everything except computing, so
//! `anopp check` and `anopp run` reject exactly the same decks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anopp_core::module::{resolve_params, Context, Module, Params};
use anopp_core::value::closest;
use anopp_core::{Error, Result, Table};

use crate::deck::Deck;

/// Every module the deck can name, in manual order.
pub fn registry() -> Vec<&'static dyn Module> {
    vec![
        &anopp_core::modules::load::Load,
        &atmosphere::Atm,
        &propagation::Geo,
        &trajectory::Fli,
        &trajectory::Jto,
        &trajectory::Jld,
        &trajectory::Sfo,
        &trajectory::Upa,
        &propagation::Abs,
        &propagation::Gra,
        &engine::Fnp,
        &engine::Cnp,
        &engine::Tnp,
        &engine::Jnp,
        &engine::Anp,
        &sources::modules::fan::Fan,
        &sources::Afm,
        &propagation::Pro,
        &propagation::Sup,
        &levels::Lev,
        &levels::Eff,
        &levels::Sum,
        &footprint::Fpt,
        &exposure::Exp,
        &engine::Gas,
        &engine::Flo,
        &sources::modules::gecor::Gecor,
        &sources::modules::sgljet::Sgljet,
        &sources::modules::shkjet::Shkjet,
        &certification::Cpt,
        &certification::Cer,
    ]
}

pub fn find_module(code: &str) -> Option<&'static dyn Module> {
    registry()
        .into_iter()
        .find(|m| m.code().eq_ignore_ascii_case(code))
}

pub struct Step {
    pub module: &'static dyn Module,
    /// Where the deck's [[execute]] entry starts.
    pub location: anopp_core::Location,
    pub params: Params,
    pub label: String,
    pub input_names: BTreeMap<String, Vec<String>>,
    pub output_names: BTreeMap<String, String>,
    /// What `table_at_check` read at planning (LOAD's table), handed to run.
    pub prepared: Option<Table>,
}

pub struct Plan {
    pub deck: Deck,
    pub deck_dir: PathBuf,
    pub steps: Vec<Step>,
    /// Tables written at the end, in order of first production.
    pub written: Vec<String>,
    pub warnings: Vec<String>,
    /// Tables read from the store after the run besides `written` (a
    /// sweep's collected tables): never skipped as unused.
    pub keep: BTreeSet<String>,
}

pub fn plan(deck: Deck) -> Result<Plan> {
    let deck_dir = deck
        .path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let mut available: BTreeSet<String> = BTreeSet::new();
    let mut produced_order: Vec<String> = Vec::new();
    let mut default_written: Vec<String> = Vec::new();
    let mut steps = Vec::new();
    let mut warnings = Vec::new();
    let codes: Vec<&str> = registry().iter().map(|m| m.code()).collect();
    // Tables LOADed from files, read here as `run` reads them, so that
    // `check` opens and validates every input file and the tables bound to
    // roles with a known shape (a flight path) are checked before running.
    let mut loaded: BTreeMap<String, Table> = BTreeMap::new();
    // The files entries read at check (LOAD's, ABS's), read in parallel
    // first; each result is taken where the entry is planned, so errors
    // come in deck order as before (an entry whose parameters do not
    // resolve is read there, after its parameter error).
    let mut at_check: Vec<Option<Result<Option<Table>>>> = {
        use rayon::prelude::*;
        deck.entries
            .par_iter()
            .map(|e| {
                let module = find_module(&e.module)?;
                if !matches!(module.code(), "LOAD" | "ABS") {
                    return None;
                }
                let (params, _) =
                    resolve_params(module.code(), module.params(), &e.params, deck.units).ok()?;
                Some(module.table_at_check(&params, &deck_dir, deck.units))
            })
            .collect()
    };

    for (entry, e) in deck.entries.iter().enumerate() {
        let module = find_module(&e.module).ok_or_else(|| {
            let hint = closest(&e.module.to_uppercase(), codes.iter().copied())
                .map(|c| format!("; did you mean {c}?"))
                .unwrap_or_default();
            Error::input(format!(
                "{}: unknown module `{}`{hint} (available: {})",
                e.location,
                e.module,
                codes.join(", ")
            ))
        })?;
        let label = format!("entry {} ({})", e.index, module.code());
        // Every deck error names file:line:col; one a module raises without
        // a location gets that of its [[execute]] entry.
        let locate = |err: Error| {
            if has_location(&err.message) {
                err
            } else {
                err.context(format!("{}: {label}", e.location))
            }
        };
        let (params, w) = resolve_params(module.code(), module.params(), &e.params, deck.units)
            .map_err(locate)?;
        warnings.extend(w);
        warnings.extend(module.check(&params).map_err(locate)?);
        observer_names(&e.params)?;

        // Inputs.
        let mut input_names = BTreeMap::new();
        for (role, names, loc) in &e.inputs {
            if !module.inputs().iter().any(|s| s.role == role) {
                let roles: Vec<&str> = module.inputs().iter().map(|s| s.role).collect();
                let hint = closest(role, roles.iter().copied())
                    .map(|c| format!("; did you mean `{c}`?"))
                    .unwrap_or_else(|| {
                        if roles.is_empty() {
                            "; it reads no tables".to_string()
                        } else {
                            format!("; its inputs are {}", roles.join(", "))
                        }
                    });
                return Err(Error::input(format!(
                    "{loc}: {} has no input `{role}`{hint}",
                    module.code()
                )));
            }
            for n in names {
                if !available.contains(n) {
                    return Err(Error::input(format!(
                        "{loc}: {label}: input `{role}` names table `{n}`, which no earlier entry produces{}",
                        closest(n, available.iter().map(String::as_str))
                            .map(|c| format!(" (did you mean `{c}`?)"))
                            .unwrap_or_default()
                    )));
                }
            }
            input_names.insert(role.clone(), names.clone());
        }
        for slot in module.inputs() {
            if input_names.contains_key(slot.role) {
                continue;
            }
            if available.contains(slot.default_name) {
                input_names.insert(slot.role.to_string(), vec![slot.default_name.to_string()]);
            } else if slot.required {
                return Err(Error::input(format!(
                    "{}: {label} needs table `{}` (input `{}`: {}), which no earlier entry produces; \
                     run the module that makes it first, LOAD it, or name another table with inputs = {{ {} = \"...\" }}",
                    e.location, slot.default_name, slot.role, slot.doc, slot.role
                )));
            }
        }

        // Outputs.
        let mut output_names = BTreeMap::new();
        let slots = module.outputs();
        if let Some((name, loc)) = &e.output {
            if slots.len() != 1 {
                return Err(Error::input(format!(
                    "{loc}: {} writes {} tables; name them with outputs = {{ role = \"name\" }} (roles: {})",
                    module.code(),
                    slots.len(),
                    slots.iter().map(|s| s.role).collect::<Vec<_>>().join(", ")
                )));
            }
            named(name, loc)?;
            output_names.insert(slots[0].role.to_string(), name.clone());
        }
        for (role, name, loc) in &e.outputs {
            if !slots.iter().any(|s| s.role == role) {
                return Err(Error::input(format!(
                    "{loc}: {} has no output `{role}` (its outputs are {})",
                    module.code(),
                    slots.iter().map(|s| s.role).collect::<Vec<_>>().join(", ")
                )));
            }
            named(name, loc)?;
            output_names.insert(role.clone(), name.clone());
        }
        for slot in slots {
            if output_names.contains_key(slot.role) {
                continue;
            }
            let name = module.default_output_name(&params, slot)?;
            output_names.insert(slot.role.to_string(), name);
        }
        for (role, names) in &input_names {
            for n in names {
                if let Some(t) = loaded.get(n) {
                    check_input_table(role, t, deck.units).map_err(|err| {
                        err.context(format!("{}: {label}: input `{role}`", e.location))
                    })?;
                    // The module's own reading of the table, prefixed as a
                    // failed step is in `execute`, so check and run agree.
                    module.check_input(role, t, &params).map_err(|err| {
                        if has_location(&err.message) {
                            err
                        } else {
                            err.context(format!("{}: {label}", e.location))
                        }
                    })?;
                }
            }
            // A LOADed ATM profile: the levels ATM would build, and the
            // size of the atmosphere they give.
            if module.code() == "ATM" && role == "profile" {
                if let Some(t) = names.first().and_then(|n| loaded.get(n)) {
                    atmosphere::modules::atm::input_from_params(&params, Some(t))
                        .and_then(|input| atmosphere::atmosphere(&input).map(|_| ()))
                        .map_err(|err| {
                            if has_location(&err.message) {
                                err
                            } else {
                                err.context(format!("{}: {label}: input `{role}`", e.location))
                            }
                        })?;
                }
            }
            // Source tables known at check time: their grid and their
            // source radius against the module's `source_radius` key.
            if role == "source" && module.params().iter().any(|p| p.key == "source_radius") {
                if let Some(tables) = names
                    .iter()
                    .map(|n| loaded.get(n))
                    .collect::<Option<Vec<&Table>>>()
                {
                    let sources = tables
                        .into_iter()
                        .map(propagation::pro::SourceTable::from_table)
                        .collect::<Result<Vec<_>>>()
                        .map_err(|err| {
                            err.context(format!("{}: {label}: input `{role}`", e.location))
                        })?;
                    propagation::pro::resolve_source_radius(&sources, &params).map_err(|err| {
                        if has_location(&err.message) {
                            err
                        } else {
                            err.context(format!("{}: {label}", e.location))
                        }
                    })?;
                }
            }
        }
        check_loaded_inputs(module.code(), &input_names, &loaded, deck.units).map_err(|err| {
            if has_location(&err.message) {
                err
            } else {
                err.context(format!("{}: {label}", e.location))
            }
        })?;
        let prepared = match at_check[entry].take() {
            Some(read) => read?,
            None => module.table_at_check(&params, &deck_dir, deck.units)?,
        };
        if let Some(t) = &prepared {
            for name in output_names.values() {
                loaded.insert(name.clone(), t.clone());
            }
        } else {
            for name in output_names.values() {
                loaded.remove(name);
            }
        }
        let writes_by_default = module.writes_by_default(&params)?;
        for name in output_names.values() {
            if available.insert(name.clone()) {
                produced_order.push(name.clone());
            }
            if writes_by_default && !default_written.contains(name) {
                default_written.push(name.clone());
            }
        }
        steps.push(Step {
            module,
            location: e.location.clone(),
            params,
            label,
            input_names,
            output_names,
            prepared,
        });
    }

    let written = match &deck.output_tables {
        Some(list) => {
            for (n, at) in list {
                named(n, at)?;
                if !available.contains(n) {
                    return Err(Error::input(format!(
                        "{at}: [deck.output] tables names `{n}`, which no entry produces (tables: {}){}",
                        produced_order.join(", "),
                        closest(n, produced_order.iter().map(String::as_str))
                            .map(|c| format!("; did you mean `{c}`?"))
                            .unwrap_or_default()
                    )));
                }
            }
            list.iter().map(|(n, _)| n.clone()).collect()
        }
        None => default_written,
    };
    Ok(Plan {
        deck,
        deck_dir,
        steps,
        written,
        warnings,
        keep: BTreeSet::new(),
    })
}

/// Checks of an input table whose shape the role fixes, made where the
/// table enters the data base (LOADed: at check; produced: after its step).
fn check_input_table(role: &str, t: &Table, units: anopp_core::UnitSystem) -> Result<()> {
    match role {
        "flight_path" => anopp_core::flight_path::check_flight_path(t, units),
        _ => Ok(()),
    }
}

/// Observer names given in a deck (`observers = [{ name = … }]`) name the
/// plot files (`plots/<observer>.svg`): they must be plain names too, an
/// error at the name. Names that come from tables (data) are made
/// file-safe when the plots are written instead.
fn observer_names(given: &[(String, anopp_core::Value, anopp_core::Location)]) -> Result<()> {
    use anopp_core::Value;
    for (key, v, _) in given {
        if key != "observers" {
            continue;
        }
        if let Value::Array(items) = v {
            for (item, _) in items {
                if let Some((Value::Str(name), at)) = item.get("name") {
                    anopp_core::table::check_name(name).map_err(|why| {
                        Error::input(format!(
                            "{at}: bad observer name (it names the plot file plots/<name>.svg): {why}"
                        ))
                    })?;
                }
            }
        }
    }
    Ok(())
}

/// The aircraft and path tables of the path modules, read at check as the
/// module reads them, when every table it needs was LOADed.
fn check_loaded_inputs(
    code: &str,
    input_names: &BTreeMap<String, Vec<String>>,
    loaded: &BTreeMap<String, Table>,
    units: anopp_core::UnitSystem,
) -> Result<()> {
    let get = |role: &str| {
        input_names
            .get(role)
            .and_then(|n| n.first())
            .and_then(|n| loaded.get(n))
    };
    let at = |role: &str, e: Error| e.context(format!("input `{role}`"));
    match code {
        "JTO" | "JLD" => {
            if let (Some(ld), Some(gd), Some(th)) =
                (get("lift_drag"), get("gear_drag"), get("engine_thrust"))
            {
                trajectory::modules::jto_tables_from(ld, gd, th)?;
            }
        }
        "FLI" => {
            if let (Some(c), Some(ld), Some(en)) =
                (get("controls"), get("lift_drag"), get("engine_performance"))
            {
                let gear_named = input_names.contains_key("gear_drag");
                let gd = get("gear_drag");
                if !gear_named || gd.is_some() {
                    trajectory::fli_tables_from(c, ld, gd, en)?;
                }
            }
        }
        "UPA" => {
            if let Some(t) = get("path") {
                trajectory::modules::upa::user_path_input(t).map_err(|e| at("path", e))?;
                anopp_core::flight_path::check_flight_path(t, units).map_err(|e| at("path", e))?;
            }
        }
        _ => {}
    }
    Ok(())
}

/// Whether a message starts with `file:line:` (a line number follows the
/// first `:` after the file name).
pub fn has_location(message: &str) -> bool {
    message.split(": ").next().is_some_and(|head| {
        let mut parts = head.rsplitn(3, ':');
        let (col, line) = (parts.next(), parts.next());
        matches!((line, col), (Some(l), Some(c)) if !l.is_empty() && l.bytes().all(|b| b.is_ascii_digit()) && !c.is_empty() && c.bytes().all(|b| b.is_ascii_digit()))
    })
}

/// A table name from the deck must be a plain identifier (it becomes a
/// file name): see [`anopp_core::table::check_name`].
fn named(name: &str, at: &anopp_core::Location) -> Result<()> {
    anopp_core::table::check_name(name)
        .map_err(|why| Error::input(format!("{at}: bad table name: {why}")))
}

pub struct RunResult {
    /// The tables read after the run: the written ones, the plots' and a
    /// sweep's collected ones (`Plan::keep`); intermediate tables are
    /// dropped once nothing reads them.
    pub store: BTreeMap<String, Table>,
    pub warnings: Vec<String>,
    /// Modules' notes (`Context::note`), in step order: not warnings; the
    /// CLI prints them after the tables are written.
    pub notes: Vec<String>,
    /// Non-table files modules produced (name, text).
    pub files: Vec<(String, String)>,
    /// Files modules streamed to a temporary path (final name, path).
    pub staged: Vec<(String, PathBuf)>,
}

/// What one step left: its outputs, warnings, notes and files.
struct Outcome {
    outputs: Vec<(String, Table)>,
    warnings: Vec<String>,
    notes: Vec<String>,
    files: Vec<(String, String)>,
    staged: Vec<(String, PathBuf)>,
}

/// Each step's wave: one after the latest wave of the earlier steps it
/// depends on, those that produce a table it reads or a name it produces,
/// and those that read a name it produces (they must see the old table).
/// Steps of one wave read only tables of earlier waves.
fn waves(steps: &[Step]) -> Vec<usize> {
    let mut wave = vec![0usize; steps.len()];
    for (i, si) in steps.iter().enumerate() {
        let reads: BTreeSet<&str> = si
            .input_names
            .values()
            .flatten()
            .map(String::as_str)
            .collect();
        let writes: BTreeSet<&str> = si.output_names.values().map(String::as_str).collect();
        for (j, sj) in steps[..i].iter().enumerate() {
            let depends = sj
                .output_names
                .values()
                .any(|o| reads.contains(o.as_str()) || writes.contains(o.as_str()))
                || sj
                    .input_names
                    .values()
                    .flatten()
                    .any(|r| writes.contains(r.as_str()));
            if depends {
                wave[i] = wave[i].max(wave[j] + 1);
            }
        }
    }
    wave
}

/// Run one step on the store as it is (its inputs are there).
fn run_step(
    plan: &Plan,
    step: &Step,
    store: &BTreeMap<String, Table>,
    read_later: &BTreeSet<&str>,
    threads: usize,
    progress: bool,
    out_dir: Option<&Path>,
) -> std::result::Result<Outcome, (Error, Vec<(String, PathBuf)>)> {
    let mut ctx = Context {
        params: &step.params,
        units: plan.deck.units,
        deck_dir: &plan.deck_dir,
        label: format!("{}: {}", step.location, step.label),
        input_names: step.input_names.clone(),
        output_names: step.output_names.clone(),
        store,
        outputs: Vec::new(),
        warnings: Vec::new(),
        notes: Vec::new(),
        threads,
        files: Vec::new(),
        progress,
        out_dir: out_dir.map(std::path::Path::to_path_buf),
        staged: Vec::new(),
        prepared: step.prepared.as_ref(),
        unused_outputs: step
            .output_names
            .values()
            .filter(|n| !read_later.contains(n.as_str()))
            .cloned()
            .collect(),
    };
    // A panic inside a module is a bug, but it must still end as a
    // clean failed run with a message, never an abort with a trace.
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| step.module.run(&mut ctx)))
        .unwrap_or_else(|payload| {
            let what = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(Error::run(format!(
                "internal error in {} ({what}); please report it with the deck",
                step.module.code()
            )))
        });
    match ran {
        Ok(()) => Ok(Outcome {
            outputs: ctx.outputs,
            warnings: ctx.warnings,
            notes: ctx.notes,
            files: ctx.files,
            staged: ctx.staged,
        }),
        Err(e) => {
            let prefix = format!("{}: {}", step.location, step.label);
            let e = if e.message.starts_with(&prefix) || has_location(&e.message) {
                e
            } else {
                e.context(prefix)
            };
            Err((e, ctx.staged))
        }
    }
}

/// The checks of a step's output table as it enters the store.
fn check_output(plan: &Plan, step: &Step, name: &str, table: &Table) -> Result<()> {
    if let Err(e) = table.validate() {
        return Err(Error::run(format!(
            "{}: {} produced an invalid table `{name}`: {}",
            step.location, step.label, e.message
        )));
    }
    anopp_core::limits::check_table(
        table.rows(),
        table.columns.len(),
        &format!("table `{name}`"),
        &format!("{}: {}", step.location, step.label),
    )?;
    if let Some((role, _)) = step.output_names.iter().find(|(_, n)| *n == name) {
        check_input_table(role, table, plan.deck.units).map_err(|err| {
            err.context(format!(
                "{}: {}: output `{role}`",
                step.location, step.label
            ))
        })?;
    }
    Ok(())
}

/// Run the planned steps; tables stay in memory. Steps that do not depend
/// on each other (the source modules of an aircraft, the propagation of
/// its components) run at the same time, in waves (see [`waves`]); what a
/// run gives does not depend on it: every step sees the tables it would
/// see in deck order, warnings are given in deck order, and a failure is
/// that of the first failing step in deck order, as when run one by one.
pub fn execute(
    plan: &Plan,
    threads: usize,
    progress: bool,
    out_dir: Option<&Path>,
    on_warning: &mut dyn FnMut(&str),
) -> Result<RunResult> {
    use rayon::prelude::*;
    let mut store: BTreeMap<String, Table> = BTreeMap::new();
    let mut warnings = plan.warnings.clone();
    let mut notes: Vec<String> = Vec::new();
    let mut files: Vec<(String, String)> = Vec::new();
    let mut staged: Vec<(String, PathBuf)> = Vec::new();
    for w in &plan.warnings {
        on_warning(w);
    }
    let n = plan.steps.len();
    // Tables read after each step: by a later step, as written tables, by
    // the plots or by a sweep. Outputs outside it may be skipped.
    let mut read_later: Vec<BTreeSet<&str>> = vec![BTreeSet::new(); n];
    let finally: BTreeSet<&str> = plan
        .written
        .iter()
        .chain(&plan.keep)
        .map(String::as_str)
        .chain(["levels", "epnl", "received_spectra"])
        .collect();
    let mut after = finally.clone();
    for (i, step) in plan.steps.iter().enumerate().rev() {
        read_later[i] = after.clone();
        after.extend(step.input_names.values().flatten().map(String::as_str));
    }
    let wave = waves(&plan.steps);
    let n_waves = wave.iter().max().map_or(0, |w| w + 1);
    // Tables read after each wave; the others are dropped from the store,
    // so that their memory is reused by the next steps instead of new pages.
    let mut needed_after: Vec<BTreeSet<&str>> = vec![finally; n_waves];
    for (i, step) in plan.steps.iter().enumerate() {
        for needed in &mut needed_after[..wave[i]] {
            needed.extend(step.input_names.values().flatten().map(String::as_str));
        }
    }
    let mut done: Vec<Option<Outcome>> = (0..n).map(|_| None).collect();
    // The first failure in deck order: its step, its error, whether the
    // step's warnings are given (a table check fails after the step ran).
    let mut failed: Option<(usize, Error, bool)> = None;
    let mut given = 0; // steps whose warnings have been given
    for (w, needed) in needed_after.iter().enumerate() {
        let now: Vec<usize> = (0..n)
            .filter(|&i| wave[i] == w && failed.as_ref().is_none_or(|(f, _, _)| i < *f))
            .collect();
        let run = |&i: &usize| {
            let r = run_step(
                plan,
                &plan.steps[i],
                &store,
                &read_later[i],
                threads,
                progress,
                out_dir,
            );
            (i, r)
        };
        // A module that streams files or shows a progress bar (FPT) runs
        // alone: its file names are fixed, and it is parallel inside.
        let alone = now.iter().any(|&i| plan.steps[i].module.code() == "FPT");
        let ran: Vec<_> = if threads > 1 && now.len() > 1 && !alone {
            now.par_iter().map(run).collect()
        } else {
            now.iter().map(run).collect()
        };
        for (i, r) in ran {
            match r {
                Ok(outcome) => {
                    let step = &plan.steps[i];
                    let bad = outcome
                        .outputs
                        .iter()
                        .find_map(|(name, t)| check_output(plan, step, name, t).err());
                    staged.extend(outcome.staged.iter().cloned());
                    if let Some(e) = bad {
                        if failed.as_ref().is_none_or(|(f, _, _)| i < *f) {
                            failed = Some((i, e, true));
                        }
                    }
                    done[i] = Some(outcome);
                }
                Err((e, st)) => {
                    staged.extend(st);
                    if failed.as_ref().is_none_or(|(f, _, _)| i < *f) {
                        failed = Some((i, e, false));
                    }
                }
            }
        }
        // The tables of the wave, in deck order (a later step's table of
        // the same name replaces an earlier one's, as in sequence).
        for i in now {
            if failed.as_ref().is_some_and(|(f, _, _)| i >= *f) {
                continue;
            }
            if let Some(o) = done[i].as_mut() {
                for (name, table) in std::mem::take(&mut o.outputs) {
                    store.insert(name, table);
                }
            }
        }
        // Warnings (and notes, files) in deck order, as far as every
        // step up to there has run.
        while given < n && done[given].is_some() {
            if failed.as_ref().is_some_and(|(f, _, _)| given >= *f) {
                break;
            }
            let o = done[given].as_mut().expect("checked");
            for w in &o.warnings {
                on_warning(w);
            }
            warnings.append(&mut o.warnings);
            notes.append(&mut o.notes);
            files.append(&mut o.files);
            given += 1;
        }
        store.retain(|name, _| needed.contains(name.as_str()));
    }
    if let Some((f, e, give)) = failed {
        // Every step before the failing one has run: their warnings have
        // been given; a table check's failure comes after its own.
        if give {
            if let Some(o) = &done[f] {
                for w in &o.warnings {
                    on_warning(w);
                }
            }
        }
        // A failed run leaves no streamed file behind.
        for (_, tmp) in &staged {
            let _ = std::fs::remove_file(tmp);
        }
        return Err(e);
    }
    // Streamed files in deck order.
    let mut staged: Vec<(String, PathBuf)> = Vec::new();
    for o in done.iter().flatten() {
        staged.extend(o.staged.iter().cloned());
    }
    // Tables leave the run as they are shown (a source module's levels in
    // dB): written, plotted, collected by a sweep.
    let store = store
        .into_iter()
        .map(|(name, t)| (name, t.levels_in_db()))
        .collect();
    Ok(RunResult {
        store,
        warnings,
        notes,
        files,
        staged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::{BTreeMap, BTreeSet};

    #[test]
    fn waves_follow_reads_rewrites_and_earlier_readers() {
        let step = |reads: &[&str], writes: &[&str]| Step {
            module: &anopp_core::modules::load::Load,
            location: Default::default(),
            params: Params::default(),
            label: String::new(),
            input_names: BTreeMap::from([(
                "in".to_string(),
                reads.iter().map(|s| s.to_string()).collect(),
            )]),
            output_names: writes
                .iter()
                .enumerate()
                .map(|(k, s)| (format!("out{k}"), s.to_string()))
                .collect(),
            prepared: None,
        };
        let steps = [
            step(&[], &["a"]),         // 0
            step(&[], &["b"]),         // 0: independent
            step(&["a"], &["c"]),      // 1: reads a
            step(&["b"], &["d"]),      // 1: reads b
            step(&[], &["a"]),         // 2: rewrites a after its reader
            step(&["a", "d"], &["e"]), // 3: reads the new a
            step(&[], &["e"]),         // 4: rewrites e after its producer
            step(&["c"], &["f"]),      // 2
        ];
        assert_eq!(waves(&steps), vec![0, 0, 1, 1, 2, 3, 4, 2]);
    }

    /// Every module reads only the keys it declares, and every declared key
    /// of a module that some deck under `decks/` runs is read by `run` in
    /// at least one of them: a parameter cannot be declared and ignored,
    /// or read without being declared (and so unchecked and unexplained).
    #[test]
    fn modules_read_exactly_their_declared_parameters() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut read: BTreeMap<&'static str, BTreeSet<String>> = BTreeMap::new();
        for dir in ["decks/examples", "decks/validation"] {
            let mut decks: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect();
            decks.sort();
            for path in decks {
                let deck = crate::deck::load(&path).unwrap();
                let mut plan = plan(deck).unwrap();
                for step in &mut plan.steps {
                    step.params.record_reads();
                    // What `plan` reads (check, output names, writing) as
                    // well as what `run` reads.
                    step.module.check(&step.params).unwrap();
                    step.module.writes_by_default(&step.params).unwrap();
                    // LOAD reads its file at plan and hands the table to run.
                    let _ =
                        step.module
                            .table_at_check(&step.params, &plan.deck_dir, plan.deck.units);
                    // (Its error is for decks that name no output.)
                    for slot in step.module.outputs() {
                        let _ = step.module.default_output_name(&step.params, slot);
                    }
                }
                execute(&plan, 1, false, None, &mut |_| {}).unwrap();
                for step in &plan.steps {
                    let declared: BTreeSet<&str> =
                        step.module.params().iter().map(|s| s.key).collect();
                    for key in step.params.keys_read() {
                        assert!(
                            declared.contains(key.as_str()),
                            "{}: {} reads `{key}`, which it does not declare",
                            path.display(),
                            step.module.code()
                        );
                        read.entry(step.module.code()).or_default().insert(key);
                    }
                    read.entry(step.module.code()).or_default();
                }
            }
        }
        // Keys read only in a case no deck under `decks/` runs, each with
        // the case: a deck that exercises one lets it leave this list.
        const CONDITIONAL: &[(&str, &str)] = &[
            ("JTO.turn_rate", "read only with turn_altitude"),
            ("JTO.turn_final_heading", "read only with turn_altitude"),
            ("ANP.landing_gear", "read only without a gear_down column"),
            ("ANP.flap", "read only without a flap_deg column"),
            ("AFM.landing_gear", "read only without a gear column"),
            ("AFM.flap", "read only without a flap column"),
            ("FPT.centre_y", "read only for a polar grid"),
            ("FPT.radii", "read only for a polar grid"),
            ("FPT.angles", "read only for a polar grid"),
            (
                "GECOR.turbine_temperature_drop",
                "read only without the table column",
            ),
            (
                "GECOR.turbine_impedance_ratio",
                "read only without the table column",
            ),
        ];
        let mut unread = Vec::new();
        for m in registry() {
            let Some(keys) = read.get(m.code()) else {
                continue;
            };
            for spec in m.params() {
                let name = format!("{}.{}", m.code(), spec.key);
                if !keys.contains(spec.key) && !CONDITIONAL.iter().any(|(k, _)| *k == name) {
                    unread.push(format!("{}.{}", m.code(), spec.key));
                }
            }
        }
        for (k, why) in CONDITIONAL {
            let (code, key) = k.split_once('.').unwrap();
            let m = find_module(code).unwrap();
            assert!(
                m.params().iter().any(|s| s.key == key),
                "{k} is not declared"
            );
            assert!(
                !read.get(code).is_some_and(|r| r.contains(key)),
                "{k} is read by some deck now ({why}): take it off the list"
            );
        }
        assert!(
            unread.is_empty(),
            "declared but never read by run: {}",
            unread.join(", ")
        );
    }
}
