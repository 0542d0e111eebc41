//! Running a plan: the steps in waves of independent steps (see [`waves`]),
//! each step's outputs checked as they enter the data base, warnings and
//! the first failure in deck order.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anopp_core::module::Context;
use anopp_core::{Error, Result, Table};

use super::{check_input_table, has_location, Plan, Step};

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
    use anopp_core::module::Params;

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
}
