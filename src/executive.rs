//! The executive: binds each deck entry to its module, validates its
//! parameters, binds its tables by name (ANOPP's data base), and runs the
//! entries in order. Planning does everything except computing, so
//! `anopp check` and `anopp run` reject exactly the same decks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use anopp_core::module::{resolve_params, Module, Params};
use anopp_core::value::closest;
use anopp_core::{Error, Result, Table};

use crate::deck::Deck;

mod run;
pub use run::execute;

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

/// One deck entry while planning: what the deck order pass has bound, the
/// table it reads at check (LOAD's, ABS's) and the check of the LOADed
/// tables it is bound to. The reads and checks run on the thread pool as
/// soon as what they need is there; their results are taken in deck order
/// afterwards, so the error reported is the first in deck order, as when
/// everything ran one by one.
struct Entry {
    /// The step (its `prepared` not yet set) and, for each input name
    /// bound to a table an earlier entry read at check, that entry.
    planned: OnceLock<(Step, BTreeMap<String, usize>)>,
    table: OnceLock<Result<Option<Table>>>,
    /// Entries whose check waits for this entry's table; `None` once read.
    waiting: Mutex<Option<Vec<usize>>>,
    /// Reads this entry's check still waits for, plus one until the deck
    /// order pass has registered them all.
    pending: AtomicUsize,
    checked: OnceLock<Result<()>>,
}

/// What planning's reads and checks share.
struct Shared<'a> {
    units: anopp_core::UnitSystem,
    deck_dir: &'a Path,
    entries: Vec<Entry>,
}

impl<'a> Shared<'a> {
    fn planned(&self, i: usize) -> &(Step, BTreeMap<String, usize>) {
        self.entries[i].planned.get().expect("planned before read")
    }

    fn table(&self, i: usize) -> Option<&Table> {
        match self.entries[i].table.get() {
            Some(Ok(Some(t))) => Some(t),
            _ => None,
        }
    }

    /// Entry `i`'s read at check (LOAD's, ABS's file), on the pool.
    fn read<'s>(&'s self, s: &rayon::Scope<'s>, i: usize) {
        s.spawn(move |s| {
            let step = &self.planned(i).0;
            let t = step
                .module
                .table_at_check(&step.params, self.deck_dir, self.units);
            self.set_table(s, i, t);
        });
    }

    /// Entry `i`'s table is read: release the checks waiting for it.
    fn set_table<'s>(&'s self, s: &rayon::Scope<'s>, i: usize, table: Result<Option<Table>>) {
        let e = &self.entries[i];
        let _ = e.table.set(table);
        let waiting = lock(&e.waiting).take();
        for j in waiting.unwrap_or_default() {
            self.release(s, j);
        }
    }

    /// Registers entry `j`'s check on the reads of `deps` (entries whose
    /// table it reads); it runs once they and the registration are done.
    fn register<'s>(&'s self, s: &rayon::Scope<'s>, j: usize, deps: &BTreeSet<usize>) {
        self.entries[j]
            .pending
            .store(deps.len() + 1, Ordering::Release);
        for &i in deps {
            let mut waiting = lock(&self.entries[i].waiting);
            match waiting.as_mut() {
                Some(w) => w.push(j),
                None => {
                    drop(waiting);
                    self.release(s, j);
                }
            }
        }
        self.release(s, j);
    }

    fn release<'s>(&'s self, s: &rayon::Scope<'s>, j: usize) {
        if self.entries[j].pending.fetch_sub(1, Ordering::AcqRel) == 1 {
            s.spawn(move |_| {
                let (step, sources) = self.planned(j);
                let get = |name: &str| sources.get(name).and_then(|&i| self.table(i));
                let _ = self.entries[j]
                    .checked
                    .set(check_loaded(step, self.units, &get));
            });
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Binds every entry in deck order and checks it as `run` would, except
/// for computing. The files entries read at check (LOAD's, ABS's) are read
/// on the pool while the entries are bound, and each entry's checks of the
/// LOADed tables bound to it run as soon as those are read (issue 17); an
/// error is the first in deck order whatever finishes first.
pub fn plan(deck: Deck) -> Result<Plan> {
    let deck_dir = deck
        .path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let shared = Shared {
        units: deck.units,
        deck_dir: &deck_dir,
        entries: (0..deck.entries.len())
            .map(|_| Entry {
                planned: OnceLock::new(),
                table: OnceLock::new(),
                waiting: Mutex::new(Some(Vec::new())),
                pending: AtomicUsize::new(0),
                checked: OnceLock::new(),
            })
            .collect(),
    };
    let mut available: BTreeSet<String> = BTreeSet::new();
    let mut produced_order: Vec<String> = Vec::new();
    let mut default_written: Vec<String> = Vec::new();
    let mut warnings = Vec::new();
    // The deck order pass binds each entry and starts its read and its
    // check; it stops at the first error it finds, which is reported
    // unless an earlier entry's read or check fails (`late`: the error
    // comes after the entry's own read and check).
    let mut failure: Option<(usize, Error, bool)> = None;
    rayon::scope(|s| {
        let shared = &shared;
        // The entry whose output each table name is, so far.
        let mut producer: BTreeMap<String, usize> = BTreeMap::new();
        // Entries whose table at check is (or may be) a table.
        let mut reads_table = vec![false; deck.entries.len()];
        for (entry, e) in deck.entries.iter().enumerate() {
            let step = match bind(&deck, e, &available) {
                Ok((step, w)) => {
                    warnings.extend(w);
                    step
                }
                Err(err) => {
                    failure = Some((entry, err, false));
                    return;
                }
            };
            let sources: BTreeMap<String, usize> = step
                .input_names
                .values()
                .flatten()
                .filter_map(|n| Some((n.clone(), *producer.get(n)?)))
                .collect();
            let deps: BTreeSet<usize> = sources
                .values()
                .copied()
                .filter(|&i| reads_table[i])
                .collect();
            let module = step.module;
            let spawned = matches!(module.code(), "LOAD" | "ABS");
            let output_names: Vec<String> = step.output_names.values().cloned().collect();
            let _ = shared.entries[entry].planned.set((step, sources));
            if spawned {
                reads_table[entry] = true;
                shared.read(s, entry);
            } else {
                let step = &shared.planned(entry).0;
                let t = module.table_at_check(&step.params, shared.deck_dir, shared.units);
                reads_table[entry] = matches!(t, Ok(Some(_)));
                shared.set_table(s, entry, t);
            }
            if !deps.is_empty() {
                shared.register(s, entry, &deps);
            }
            let writes_by_default = match module.writes_by_default(&shared.planned(entry).0.params)
            {
                Ok(w) => w,
                Err(err) => {
                    failure = Some((entry, err, true));
                    return;
                }
            };
            for name in output_names {
                if available.insert(name.clone()) {
                    produced_order.push(name.clone());
                }
                if writes_by_default && !default_written.contains(&name) {
                    default_written.push(name.clone());
                }
                producer.insert(name, entry);
            }
        }
    });

    let bound = match &failure {
        Some((entry, _, late)) => entry + usize::from(*late),
        None => deck.entries.len(),
    };
    let mut steps = Vec::with_capacity(bound);
    for e in shared.entries.into_iter().take(bound) {
        if let Some(Err(err)) = e.checked.into_inner() {
            return Err(err);
        }
        let prepared = e.table.into_inner().expect("read in the scope")?;
        let (mut step, _) = e.planned.into_inner().expect("planned");
        step.prepared = prepared;
        steps.push(step);
    }
    if let Some((_, err, _)) = failure {
        return Err(err);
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

/// An entry bound to its module: its parameters resolved and checked, its
/// input and output tables named (`available`: the tables earlier entries
/// produce), with the warnings of its parameters.
fn bind(
    deck: &Deck,
    e: &crate::deck::Entry,
    available: &BTreeSet<String>,
) -> Result<(Step, Vec<String>)> {
    let module = find_module(&e.module).ok_or_else(|| {
        let codes: Vec<&str> = registry().iter().map(|m| m.code()).collect();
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
    let (params, mut warnings) =
        resolve_params(module.code(), module.params(), &e.params, deck.units).map_err(locate)?;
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
    let step = Step {
        module,
        location: e.location.clone(),
        params,
        label,
        input_names,
        output_names,
        prepared: None,
    };
    Ok((step, warnings))
}

/// The checks of the tables bound to a step that exist at check (`get`
/// gives those an earlier entry read): the role's shape, the module's own
/// reading of each, and the checks of several tables together.
fn check_loaded<'t>(
    step: &Step,
    units: anopp_core::UnitSystem,
    get: &dyn Fn(&str) -> Option<&'t Table>,
) -> Result<()> {
    let (module, params, label, location) =
        (step.module, &step.params, &step.label, &step.location);
    let locate = |err: Error| {
        if has_location(&err.message) {
            err
        } else {
            err.context(format!("{location}: {label}"))
        }
    };
    for (role, names) in &step.input_names {
        for n in names {
            if let Some(t) = get(n) {
                check_input_table(role, t, units)
                    .map_err(|err| err.context(format!("{location}: {label}: input `{role}`")))?;
                // The module's own reading of the table, prefixed as a
                // failed step is in `execute`, so check and run agree.
                module.check_input(role, t, params).map_err(locate)?;
            }
        }
        // A LOADed ATM profile: the levels ATM would build, and the
        // size of the atmosphere they give.
        if module.code() == "ATM" && role == "profile" {
            if let Some(t) = names.first().and_then(|n| get(n)) {
                atmosphere::modules::atm::input_from_params(params, Some(t))
                    .and_then(|input| atmosphere::atmosphere(&input).map(|_| ()))
                    .map_err(|err| {
                        if has_location(&err.message) {
                            err
                        } else {
                            err.context(format!("{location}: {label}: input `{role}`"))
                        }
                    })?;
            }
        }
        // Source tables known at check time: their grid and their
        // source radius against the module's `source_radius` key.
        if role == "source" && module.params().iter().any(|p| p.key == "source_radius") {
            if let Some(tables) = names
                .iter()
                .map(|n| get(n))
                .collect::<Option<Vec<&Table>>>()
            {
                let sources = tables
                    .into_iter()
                    .map(propagation::pro::SourceTable::from_table)
                    .collect::<Result<Vec<_>>>()
                    .map_err(|err| err.context(format!("{location}: {label}: input `{role}`")))?;
                propagation::pro::resolve_source_radius(&sources, params).map_err(locate)?;
            }
        }
    }
    check_loaded_inputs(module.code(), &step.input_names, get, units).map_err(locate)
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
fn check_loaded_inputs<'t>(
    code: &str,
    input_names: &BTreeMap<String, Vec<String>>,
    loaded: &dyn Fn(&str) -> Option<&'t Table>,
    units: anopp_core::UnitSystem,
) -> Result<()> {
    let get = |role: &str| {
        input_names
            .get(role)
            .and_then(|n| n.first())
            .and_then(|n| loaded(n))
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::{BTreeMap, BTreeSet};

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
