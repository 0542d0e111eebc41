//! The interface of an ANOPP functional module: its parameters (the
//! manual's Table I: units, defaults, ranges), the tables it reads and
//! writes, and `run`. Parameters are validated against the declaration
//! before anything runs, so `anopp check` and `anopp run` reject the same
//! decks with the same messages.

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{Error, Result};
use crate::table::Table;
use crate::units::UnitSystem;
use crate::value::{Location, Value};

pub use crate::params::{
    concat_params, resolve_params, with_default, ParamDefault, ParamKind, ParamSpec, ParamValue,
    Params, Severity,
};

/// A table a module reads or writes: its role and default name.
#[derive(Debug, Clone, Copy)]
pub struct TableSlot {
    pub role: &'static str,
    pub default_name: &'static str,
    pub required: bool,
    pub doc: &'static str,
}

impl TableSlot {
    pub const fn required(
        role: &'static str,
        default_name: &'static str,
        doc: &'static str,
    ) -> Self {
        TableSlot {
            role,
            default_name,
            required: true,
            doc,
        }
    }
    pub const fn optional(
        role: &'static str,
        default_name: &'static str,
        doc: &'static str,
    ) -> Self {
        TableSlot {
            required: false,
            ..TableSlot::required(role, default_name, doc)
        }
    }
}

/// What a module sees while it runs.
pub struct Context<'a> {
    pub params: &'a Params,
    pub units: UnitSystem,
    /// Folder of the deck file; relative paths in parameters are resolved here.
    pub deck_dir: &'a Path,
    /// Label of this execution for messages, e.g. "entry 3 (ABS)".
    pub label: String,
    /// Role → table names bound for this execution.
    pub input_names: BTreeMap<String, Vec<String>>,
    pub output_names: BTreeMap<String, String>,
    /// The data base as this step sees it: shared, so that steps running
    /// at the same time each hold the tables they read.
    pub store: &'a BTreeMap<String, std::sync::Arc<Table>>,
    pub outputs: Vec<(String, Table)>,
    /// Warnings: counted in the run's summary line and listed in the
    /// manifest's `warning_messages`.
    pub warnings: Vec<String>,
    /// Notes: information for the user that is not a warning (CER's
    /// certification summary), printed on stderr after the run's tables
    /// are written (not with `--quiet`), neither counted as warnings nor
    /// listed in the manifest. See [`Context::note`].
    pub notes: Vec<String>,
    /// Number of worker threads the module may use (rayon pool of the run).
    pub threads: usize,
    /// Files other than tables (name relative to the output folder, text),
    /// written with the tables and listed in the manifest.
    pub files: Vec<(String, String)>,
    /// Whether a long-running module may show a progress bar on stderr.
    pub progress: bool,
    /// The run's output folder, for modules that stream large outputs to a
    /// temporary file there (None when nothing is written, e.g. in tests).
    pub out_dir: Option<std::path::PathBuf>,
    /// Streamed files: (final name, temporary path), renamed into place
    /// with the tables when the run succeeds.
    pub staged: Vec<(String, std::path::PathBuf)>,
    /// The table this entry's [`Module::table_at_check`] read when the deck
    /// was checked, if any: LOAD stores it instead of parsing the file again.
    pub prepared: Option<&'a Table>,
    /// Output tables no later step, written table or plot reads: a module
    /// may skip making them (see [`Context::wants`]).
    pub unused_outputs: std::collections::BTreeSet<String>,
}

impl<'a> Context<'a> {
    /// Whether the output of `role` is read afterwards (by a later step,
    /// the written tables, the plots or a sweep's collection). A module
    /// that makes several tables may skip the ones that are not; never
    /// needed for correctness, only to save the work.
    pub fn wants(&self, role: &str) -> bool {
        self.output_names
            .get(role)
            .is_none_or(|name| !self.unused_outputs.contains(name))
    }
    /// All tables bound to `role` (several where the module sums them).
    pub fn inputs(&self, role: &str) -> Result<Vec<(&'a str, &'a Table)>> {
        let store = self.store;
        match self.input_names.get(role) {
            Some(names) => names
                .iter()
                .map(|n| {
                    store
                        .get_key_value(n)
                        .map(|(k, t)| (k.as_str(), &**t))
                        .ok_or_else(|| {
                            Error::input(format!(
                                "{}: no table named `{n}` in the data base",
                                self.label
                            ))
                        })
                })
                .collect(),
            None => Err(Error::run(format!(
                "{}: internal error: no input role `{role}`",
                self.label
            ))),
        }
    }
    pub fn input(&self, role: &str) -> Result<&'a Table> {
        Ok(self.inputs(role)?[0].1)
    }
    pub fn try_input(&self, role: &str) -> Result<Option<&'a Table>> {
        if self.input_names.contains_key(role) {
            Ok(Some(self.input(role)?))
        } else {
            Ok(None)
        }
    }
    pub fn output(&mut self, role: &str, mut table: Table) -> Result<()> {
        let name = self.output_names.get(role).cloned().ok_or_else(|| {
            Error::run(format!(
                "{}: internal error: no output role `{role}`",
                self.label
            ))
        })?;
        table.origin = if table.origin.is_empty() || table.origin == self.label {
            format!("table `{name}`")
        } else {
            format!("table `{name}` (from {})", table.origin)
        };
        self.outputs.push((name, table));
        Ok(())
    }
    /// A non-table output file (e.g. GeoJSON, SVG), written at the end of
    /// the run like the tables.
    pub fn file(&mut self, name: impl Into<String>, text: String) {
        self.files.push((name.into(), text));
    }
    /// Something the user should look at: the result may be less than
    /// what was asked for. Prefixed `"warning: <label>: "`.
    pub fn warn(&mut self, message: impl Into<String>) {
        self.warnings
            .push(format!("warning: {}: {}", self.label, message.into()));
    }
    /// Information that is not a warning (a summary of results), kept as
    /// given: no prefix is added, so the text should name its source.
    pub fn note(&mut self, text: impl Into<String>) {
        self.notes.push(text.into());
    }
    /// Resolve a path given in the deck relative to the deck's folder.
    pub fn path(&self, p: &str) -> std::path::PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.deck_dir.join(p)
        }
    }
}

/// What a module run outside a deck produced.
pub struct Standalone {
    pub outputs: Vec<(String, Table)>,
    pub warnings: Vec<String>,
    pub notes: Vec<String>,
}

/// Run `module` on tables outside a deck: parameters validated as `anopp
/// run` validates them (`given` as a deck would give them, in `units`),
/// `check` run, every input role bound to the table of its default name in
/// `store` when present, outputs named by their defaults. For library users
/// and tests.
pub fn run_standalone(
    module: &dyn Module,
    given: &[(String, Value, Location)],
    store: &BTreeMap<String, Table>,
    units: UnitSystem,
) -> Result<Standalone> {
    let (params, mut warnings) = resolve_params(module.code(), module.params(), given, units)?;
    warnings.extend(module.check(&params)?);
    let input_names = module
        .inputs()
        .iter()
        .filter(|s| store.contains_key(s.default_name))
        .map(|s| (s.role.to_string(), vec![s.default_name.to_string()]))
        .collect();
    let output_names = module
        .outputs()
        .iter()
        .map(|s| (s.role.to_string(), s.default_name.to_string()))
        .collect();
    let store: BTreeMap<String, std::sync::Arc<Table>> = store
        .iter()
        .map(|(k, t)| (k.clone(), std::sync::Arc::new(t.clone())))
        .collect();
    let mut ctx = Context {
        params: &params,
        units,
        deck_dir: Path::new("."),
        label: format!("entry 1 ({})", module.code()),
        input_names,
        output_names,
        store: &store,
        outputs: Vec::new(),
        warnings,
        notes: Vec::new(),
        threads: 1,
        files: Vec::new(),
        progress: false,
        out_dir: None,
        staged: Vec::new(),
        prepared: None,
        unused_outputs: Default::default(),
    };
    module.run(&mut ctx)?;
    // As a deck run shows them (a source module's levels in dB).
    Ok(Standalone {
        outputs: ctx
            .outputs
            .into_iter()
            .map(|(n, t)| (n, t.levels_in_db()))
            .collect(),
        warnings: ctx.warnings,
        notes: ctx.notes,
    })
}

/// Everything `anopp check`, `anopp run` and `anopp explain` know about a
/// module before it runs, declared once per module as the constant that
/// [`Module::info`] returns.
#[derive(Debug, Clone, Copy)]
pub struct ModuleInfo {
    /// Three-letter ANOPP code, the deck's module name.
    pub code: &'static str,
    pub title: &'static str,
    /// Manual section, e.g. "2.1".
    pub section: &'static str,
    /// A paragraph for `anopp explain`.
    pub summary: &'static str,
    pub params: &'static [ParamSpec],
    pub inputs: &'static [TableSlot],
    pub outputs: &'static [TableSlot],
}

/// An ANOPP functional module.
pub trait Module: Sync + Send {
    /// The module's declaration, a constant (`&ModuleInfo { code: …, … }`);
    /// the accessors below read it and are not meant to be overridden.
    fn info(&self) -> &'static ModuleInfo;
    fn code(&self) -> &'static str {
        self.info().code
    }
    fn title(&self) -> &'static str {
        self.info().title
    }
    fn section(&self) -> &'static str {
        self.info().section
    }
    fn summary(&self) -> &'static str {
        self.info().summary
    }
    fn params(&self) -> &'static [ParamSpec] {
        self.info().params
    }
    fn inputs(&self) -> &'static [TableSlot] {
        self.info().inputs
    }
    fn outputs(&self) -> &'static [TableSlot] {
        self.info().outputs
    }
    /// Checks across parameters that need no tables (run by `anopp check`).
    fn check(&self, _params: &Params) -> Result<Vec<String>> {
        Ok(Vec::new())
    }
    /// The name of output `slot` when the deck gives none (LOAD names its
    /// table after the file).
    fn default_output_name(&self, _params: &Params, slot: &TableSlot) -> Result<String> {
        Ok(slot.default_name.to_string())
    }
    /// Whether the module's outputs are written to the output folder when
    /// `[deck.output]` does not list tables (LOAD's only with `write`).
    fn writes_by_default(&self, _params: &Params) -> Result<bool> {
        Ok(true)
    }
    /// The table this execution produces, when it is known at check time
    /// without running (LOAD's file), so that later modules' inputs can be
    /// validated by `anopp check`.
    fn table_at_check(
        &self,
        _params: &Params,
        _deck_dir: &Path,
        _units: UnitSystem,
    ) -> Result<Option<Table>> {
        Ok(None)
    }
    /// Checks of a table bound to input `role` that exists at check time
    /// (a LOADed file): the module reads it as `run` does (its required
    /// columns, their units and types) so that `anopp check` rejects what
    /// `run` would, with the same message. Called by the planner for every
    /// such table, before anything runs; the default accepts any table.
    fn check_input(&self, _role: &str, _table: &Table, _params: &Params) -> Result<()> {
        Ok(())
    }
    fn run(&self, ctx: &mut Context) -> Result<()>;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A module that warns once and notes once.
    struct Talker;
    const TALKER: ModuleInfo = ModuleInfo {
        code: "TLK",
        title: "talker",
        section: "",
        summary: "",
        params: &[],
        inputs: &[],
        outputs: &[],
    };
    impl Module for Talker {
        fn info(&self) -> &'static ModuleInfo {
            &TALKER
        }
        fn run(&self, ctx: &mut Context) -> Result<()> {
            ctx.warn("something is off");
            ctx.note("TLK summary: all said");
            Ok(())
        }
    }

    #[test]
    fn notes_are_kept_apart_from_warnings_and_unprefixed() {
        let store = BTreeMap::new();
        let out = run_standalone(&Talker, &[], &store, UnitSystem::Si).unwrap();
        assert_eq!(
            out.warnings,
            vec!["warning: entry 1 (TLK): something is off".to_string()]
        );
        assert_eq!(out.notes, vec!["TLK summary: all said".to_string()]);
    }
}
