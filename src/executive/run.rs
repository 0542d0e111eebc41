//! Running a plan: each step as soon as the steps it depends on have
//! finished (see [`dependencies`]), each step's outputs checked as they enter the data base, warnings and
//! the first failure in deck order.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Instant;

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

/// The earlier steps each step must wait for: those that produce a table
/// it reads or a name it produces, and those that read a name it produces
/// (they must see the old table). A step whose dependencies have finished
/// sees exactly the tables it would see in deck order.
fn dependencies(steps: &[Step]) -> Vec<Vec<usize>> {
    steps
        .iter()
        .enumerate()
        .map(|(i, si)| {
            let reads: BTreeSet<&str> = si
                .input_names
                .values()
                .flatten()
                .map(String::as_str)
                .collect();
            let writes: BTreeSet<&str> = si.output_names.values().map(String::as_str).collect();
            (0..i)
                .filter(|&j| {
                    let sj = &steps[j];
                    sj.output_names
                        .values()
                        .any(|o| reads.contains(o.as_str()) || writes.contains(o.as_str()))
                        || sj
                            .input_names
                            .values()
                            .flatten()
                            .any(|r| writes.contains(r.as_str()))
                })
                .collect()
        })
        .collect()
}

/// Run one step on the store as it is (its inputs are there).
fn run_step(
    plan: &Plan,
    step: &Step,
    store: &BTreeMap<String, Arc<Table>>,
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
/// its components) run at the same time on `threads` workers, each as soon
/// as the steps it depends on (see [`dependencies`]) have finished; what a
/// run gives does not depend on it: every step sees the tables it would
/// see in deck order, warnings are given in deck order, and a failure is
/// that of the first failing step in deck order, as when run one by one.
/// Inside a rayon worker (a sweep's case) the steps run one by one: the
/// parallelism is the caller's. `ANOPP_TIMINGS=1` prints each step's start
/// and wall time on stderr (a developer's aid; not part of the output).
pub fn execute(
    plan: &Plan,
    threads: usize,
    progress: bool,
    out_dir: Option<&Path>,
    on_warning: &mut dyn FnMut(&str),
) -> Result<RunResult> {
    let n = plan.steps.len();
    // Tables read after each step: by a later step, as written tables, by
    // the plots or by a sweep. Outputs outside it may be skipped.
    let finally: BTreeSet<&str> = plan
        .written
        .iter()
        .chain(&plan.keep)
        .map(String::as_str)
        .chain(["levels", "epnl", "received_spectra"])
        .collect();
    let mut read_later: Vec<BTreeSet<&str>> = vec![BTreeSet::new(); n];
    let mut after = finally.clone();
    for (i, step) in plan.steps.iter().enumerate().rev() {
        read_later[i] = after.clone();
        after.extend(step.input_names.values().flatten().map(String::as_str));
    }
    let deps = dependencies(&plan.steps);
    let timings = std::env::var_os("ANOPP_TIMINGS").is_some_and(|v| v == "1");
    let t0 = Instant::now();
    let mut run = Progress {
        plan,
        finally,
        store: BTreeMap::new(),
        done: (0..n).map(|_| None).collect(),
        finished: vec![false; n],
        failed: None,
        given: 0,
        warnings: plan.warnings.clone(),
        notes: Vec::new(),
        files: Vec::new(),
        staged: Vec::new(),
    };
    for w in &plan.warnings {
        on_warning(w);
    }
    let step_run = |i: usize, store: &BTreeMap<String, Arc<Table>>| {
        let start = t0.elapsed();
        let r = run_step(
            plan,
            &plan.steps[i],
            store,
            &read_later[i],
            threads,
            progress,
            out_dir,
        );
        if timings {
            eprintln!(
                "timing: step {} {} ({}): start {:.2} ms, {:.2} ms",
                i + 1,
                plan.steps[i].module.code(),
                plan.steps[i].location,
                start.as_secs_f64() * 1e3,
                (t0.elapsed() - start).as_secs_f64() * 1e3
            );
        }
        r
    };
    if threads <= 1 || n < 2 || rayon::current_thread_index().is_some() {
        for i in 0..n {
            if run.failed.is_some() {
                break;
            }
            let r = step_run(i, &run.store);
            run.finish(i, r, on_warning);
        }
    } else {
        type Job = (usize, BTreeMap<String, Arc<Table>>);
        let (job_tx, job_rx) = mpsc::channel::<Job>();
        let job_rx = Mutex::new(job_rx);
        let (res_tx, res_rx) = mpsc::channel();
        std::thread::scope(|s| {
            for _ in 0..threads.min(n) {
                let res_tx = res_tx.clone();
                let (job_rx, step_run) = (&job_rx, &step_run);
                s.spawn(move || loop {
                    let job = match job_rx.lock() {
                        Ok(rx) => rx.recv(),
                        Err(_) => break,
                    };
                    let Ok((i, view)) = job else { break };
                    // run_step catches a module's panic; this one catches
                    // the executive's own, so the dispatcher never waits
                    // for a step that cannot finish.
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        step_run(i, &view)
                    }))
                    .unwrap_or_else(|_| {
                        Err((
                            Error::run(format!(
                                "{}: internal error in the executive; please report it with the deck",
                                plan.steps[i].location
                            )),
                            Vec::new(),
                        ))
                    });
                    drop(view);
                    if res_tx.send((i, r)).is_err() {
                        break;
                    }
                });
            }
            drop(res_tx);
            let mut started = vec![false; n];
            let mut running = 0usize;
            // A module that streams files or shows a progress bar (FPT)
            // runs alone: its file names are fixed, and it is parallel inside.
            let alone = |i: usize| plan.steps[i].module.code() == "FPT";
            let mut alone_running = false;
            loop {
                for i in 0..n {
                    if running >= threads || alone_running {
                        break;
                    }
                    let ready = !started[i]
                        && run.failed.as_ref().is_none_or(|(f, _, _)| i < *f)
                        && deps[i].iter().all(|&j| run.finished[j]);
                    if !ready || (alone(i) && running > 0) {
                        continue;
                    }
                    started[i] = true;
                    running += 1;
                    alone_running = alone(i);
                    if job_tx.send((i, run.store.clone())).is_err() {
                        break;
                    }
                }
                if running == 0 {
                    break;
                }
                // Tables nothing still to run reads leave the store, so
                // that their memory is reused by the next steps; after
                // the launches, so that freeing them delays no step.
                let needed: BTreeSet<&str> = (0..n)
                    .filter(|&k| !run.finished[k])
                    .flat_map(|k| plan.steps[k].input_names.values().flatten())
                    .map(String::as_str)
                    .chain(run.finally.iter().copied())
                    .collect();
                run.store.retain(|name, _| needed.contains(name.as_str()));
                let Ok((i, r)) = res_rx.recv() else { break };
                running -= 1;
                alone_running = false;
                run.finish(i, r, on_warning);
            }
            drop(job_tx);
        });
    }
    let Progress {
        store,
        done,
        failed,
        warnings,
        notes,
        files,
        staged,
        ..
    } = run;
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
    // dB): written, plotted, collected by a sweep. Every step has finished:
    // the store holds the only reference to each table.
    let store = store
        .into_iter()
        .map(|(name, t)| {
            let t = Arc::try_unwrap(t).unwrap_or_else(|t| (*t).clone());
            (name, t.levels_in_db())
        })
        .collect();
    Ok(RunResult {
        store,
        warnings,
        notes,
        files,
        staged,
    })
}

/// The state of a run as its steps finish, in whatever order they do.
struct Progress<'p> {
    plan: &'p Plan,
    /// Tables read after the run (written, plotted, collected).
    finally: BTreeSet<&'p str>,
    store: BTreeMap<String, Arc<Table>>,
    done: Vec<Option<Outcome>>,
    finished: Vec<bool>,
    /// The first failure in deck order: its step, its error, whether the
    /// step's warnings are given (a table check fails after the step ran).
    failed: Option<(usize, Error, bool)>,
    /// Steps whose warnings have been given.
    given: usize,
    warnings: Vec<String>,
    notes: Vec<String>,
    files: Vec<(String, String)>,
    staged: Vec<(String, PathBuf)>,
}

type StepResult = std::result::Result<Outcome, (Error, Vec<(String, PathBuf)>)>;

impl Progress<'_> {
    /// Step `i` has finished: its outputs checked and entered in the store
    /// (unless an earlier step failed), warnings given in deck order as
    /// far as every step up to there has finished.
    fn finish(&mut self, i: usize, r: StepResult, on_warning: &mut dyn FnMut(&str)) {
        self.finished[i] = true;
        let before_failure = |failed: &Option<(usize, Error, bool)>, i: usize| {
            failed.as_ref().is_none_or(|(f, _, _)| i < *f)
        };
        match r {
            Ok(mut outcome) => {
                let step = &self.plan.steps[i];
                let bad = outcome
                    .outputs
                    .iter()
                    .find_map(|(name, t)| check_output(self.plan, step, name, t).err());
                self.staged.extend(outcome.staged.iter().cloned());
                match bad {
                    Some(e) if before_failure(&self.failed, i) => {
                        self.failed = Some((i, e, true));
                    }
                    Some(_) => {}
                    None if before_failure(&self.failed, i) => {
                        for (name, table) in std::mem::take(&mut outcome.outputs) {
                            self.store.insert(name, Arc::new(table));
                        }
                    }
                    None => {}
                }
                self.done[i] = Some(outcome);
            }
            Err((e, st)) => {
                self.staged.extend(st);
                if before_failure(&self.failed, i) {
                    self.failed = Some((i, e, false));
                }
            }
        }
        let n = self.done.len();
        while self.given < n && self.done[self.given].is_some() {
            if !before_failure(&self.failed, self.given) {
                break;
            }
            let o = self.done[self.given].as_mut().expect("checked");
            for w in &o.warnings {
                on_warning(w);
            }
            self.warnings.append(&mut o.warnings);
            self.notes.append(&mut o.notes);
            self.files.append(&mut o.files);
            self.given += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::module::Params;

    #[test]
    fn dependencies_follow_reads_rewrites_and_earlier_readers() {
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
        let none: Vec<usize> = Vec::new();
        assert_eq!(
            dependencies(&steps),
            vec![
                none.clone(),
                none,
                vec![0],
                vec![1],
                vec![0, 2],
                vec![0, 3, 4],
                vec![5],
                vec![2],
            ]
        );
    }

    /// A module that sleeps, warns, then fails (or not): for the order of
    /// warnings and failures when steps finish out of deck order.
    struct Timed {
        ms: u64,
        fail: bool,
        word: &'static str,
    }
    const TIMED_INFO: anopp_core::module::ModuleInfo = anopp_core::module::ModuleInfo {
        code: "TST",
        title: "test",
        section: "-",
        summary: "test",
        params: &[],
        inputs: &[],
        outputs: &[],
    };
    impl anopp_core::module::Module for Timed {
        fn info(&self) -> &'static anopp_core::module::ModuleInfo {
            &TIMED_INFO
        }
        fn run(&self, ctx: &mut Context) -> Result<()> {
            std::thread::sleep(std::time::Duration::from_millis(self.ms));
            ctx.warnings.push(format!("warning {}", self.word));
            if self.fail {
                return Err(Error::run(format!("failure {}", self.word)));
            }
            Ok(())
        }
    }
    const fn timed(ms: u64, fail: bool, word: &'static str) -> Timed {
        Timed { ms, fail, word }
    }
    static SLOW_FAIL: Timed = timed(150, true, "slow");
    static FAST_FAIL: Timed = timed(0, true, "fast");
    static SLOW_OK: Timed = timed(150, false, "first");
    static FAST_OK: Timed = timed(0, false, "second");

    fn timed_plan(modules: [&'static Timed; 2]) -> Plan {
        let dir = std::env::temp_dir().join(format!("anopp-exec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("deck.toml");
        std::fs::write(
            &path,
            "[[execute]]\nmodule = \"ATM\"\n\n[[execute]]\nmodule = \"ATM\"\noutput = \"b\"\n",
        )
        .unwrap();
        let mut plan = crate::executive::plan(crate::deck::load(&path).unwrap()).unwrap();
        for (step, m) in plan.steps.iter_mut().zip(modules) {
            step.module = m;
        }
        plan
    }

    #[test]
    fn steps_finishing_out_of_order_warn_and_fail_in_deck_order() {
        // The second step finishes first; the run still reports as if the
        // steps had run one by one, at any number of workers.
        for threads in [1, 2, 4] {
            let plan = timed_plan([&SLOW_OK, &FAST_OK]);
            assert!(plan
                .steps
                .iter()
                .all(|s| s.input_names.values().all(|v| v.is_empty())));
            let mut seen = Vec::new();
            execute(&plan, threads, false, None, &mut |w| {
                seen.push(w.to_string())
            })
            .unwrap();
            assert_eq!(
                seen,
                ["warning first", "warning second"],
                "{threads} threads"
            );

            let plan = timed_plan([&SLOW_FAIL, &FAST_FAIL]);
            let mut seen = Vec::new();
            let e = execute(&plan, threads, false, None, &mut |w| {
                seen.push(w.to_string())
            })
            .err()
            .expect("fails");
            assert!(
                e.message.contains("failure slow"),
                "{threads}: {}",
                e.message
            );
            assert!(seen.is_empty(), "{threads}: {seen:?}");
        }
    }
}
