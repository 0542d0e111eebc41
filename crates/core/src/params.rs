//! Module parameters as a deck gives them: the declaration of each
//! ([`ParamSpec`]: key, kind, unit, default, range, doc, the manual's
//! Table I), and their resolution against it ([`resolve_params`]): units
//! converted to SI, defaults filled, ranges checked, each error naming the
//! deck's file, line and key. [`crate::fill`] reads the resolved
//! [`Params`] into a module's settings struct.

use std::collections::BTreeMap;

use crate::error::{Error, Result};
use crate::units::{Dim, UnitSystem};
use crate::value::{closest, Location, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamKind {
    /// A number in the deck's units of `Dim`, held in SI.
    Real(Dim),
    Int,
    Bool,
    /// One of a fixed set of names.
    Choice(&'static [&'static str]),
    Text,
    /// An array of numbers in the deck's units of `Dim`.
    RealList(Dim),
    TextList,
    /// Structured value the module interprets itself (documented in `doc`).
    Any,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamDefault {
    /// Must be given.
    Required,
    /// May be omitted; the module then does without.
    Optional,
    Real(f64),
    Int(i64),
    Bool(bool),
    Text(&'static str),
}

/// What happens to a value outside the documented range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warn,
}

#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    pub key: &'static str,
    pub kind: ParamKind,
    pub default: ParamDefault,
    /// Valid range in SI, inclusive.
    pub range: Option<(f64, f64)>,
    pub severity: Severity,
    /// Hard limits in SI, inclusive, always an error: where a run cannot
    /// be sensible (a step of zero, a size that cannot be allocated) even
    /// when `range` is only advisory.
    pub limits: Option<(f64, f64)>,
    pub doc: &'static str,
}

impl ParamSpec {
    pub const fn new(
        key: &'static str,
        kind: ParamKind,
        default: ParamDefault,
        doc: &'static str,
    ) -> Self {
        ParamSpec {
            key,
            kind,
            default,
            range: None,
            severity: Severity::Error,
            limits: None,
            doc,
        }
    }
    /// The engine reference area A_e of the engine and source modules
    /// (manual 4.4 Table I: 0.01 … 10 m², default π/4); `doc` says what
    /// the module refers to it.
    pub const fn reference_area(doc: &'static str) -> Self {
        ParamSpec::new(
            "reference_area",
            ParamKind::Real(Dim::Area),
            ParamDefault::Real(std::f64::consts::FRAC_PI_4),
            doc,
        )
        .range(0.01, 10.0, Severity::Error)
    }
    pub const fn limits(mut self, lo: f64, hi: f64) -> Self {
        self.limits = Some((lo, hi));
        self
    }
    pub const fn range(mut self, lo: f64, hi: f64, severity: Severity) -> Self {
        self.range = Some((lo, hi));
        self.severity = severity;
        self
    }
    /// Whether `x` (SI) is outside `bounds` (`range` or `limits`). Each
    /// bound is checked to 1 ppm of itself so that a limit converted to
    /// U.S. units and typed back (328.084 ft for 100 m) is accepted, while
    /// a bound of 1e-6 next to one of 10 still refuses 0; NaN is outside.
    pub fn outside(bounds: Option<(f64, f64)>, x: f64) -> bool {
        match bounds {
            Some((lo, hi)) => !(x >= lo - 1e-6 * lo.abs() && x <= hi + 1e-6 * hi.abs()),
            None => false,
        }
    }
    pub fn dim(&self) -> Dim {
        match self.kind {
            ParamKind::Real(d) | ParamKind::RealList(d) => d,
            _ => Dim::None,
        }
    }
}

/// Parameter lists joined at compile time, for modules that take another
/// module's keys as well as their own (PRO's and FPT's): `N` must be the
/// sum of the parts' lengths.
pub const fn concat_params<const N: usize>(parts: &[&[ParamSpec]]) -> [ParamSpec; N] {
    concat(
        parts,
        ParamSpec::new("", ParamKind::Any, ParamDefault::Optional, ""),
    )
}

/// Slices joined at compile time (`blank` only fills the array before it
/// is written); `N` must be the sum of the parts' lengths.
pub(crate) const fn concat<T: Copy, const N: usize>(parts: &[&[T]], blank: T) -> [T; N] {
    let mut out = [blank; N];
    let (mut k, mut p) = (0, 0);
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            out[k] = parts[p][i];
            k += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(k == N, "concat: N is not the sum of the parts' lengths");
    out
}

/// `specs` with the default of `key` replaced (a module that shares
/// another's keys but defaults one differently); `key` must be present.
pub const fn with_default<const N: usize>(
    specs: &[ParamSpec],
    key: &str,
    default: ParamDefault,
) -> [ParamSpec; N] {
    let mut out = concat_params::<N>(&[specs]);
    let mut found = false;
    let mut i = 0;
    while i < N {
        if same_str(out[i].key, key) {
            out[i].default = default;
            found = true;
        }
        i += 1;
    }
    assert!(found, "with_default: no such key");
    out
}

const fn same_str(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Real(f64),
    Int(i64),
    Bool(bool),
    Text(String),
    RealList(Vec<f64>),
    TextList(Vec<String>),
    Raw(Value),
}

/// Validated parameters of one module execution, in SI.
#[derive(Debug, Clone, Default)]
pub struct Params {
    pub module: String,
    pub units: UnitSystem,
    values: BTreeMap<String, (ParamValue, Option<Location>)>,
    /// Keys read so far, when recording (tests check that a module reads
    /// exactly the keys it declares).
    reads: Option<std::sync::Arc<std::sync::Mutex<std::collections::BTreeSet<String>>>>,
}

impl Params {
    fn get(&self, key: &str) -> Result<Option<&ParamValue>> {
        self.note_read(key);
        Ok(self.values.get(key).map(|(v, _)| v))
    }
    fn note_read(&self, key: &str) {
        if let Some(r) = &self.reads {
            if let Ok(mut set) = r.lock() {
                set.insert(key.to_string());
            }
        }
    }
    /// Start recording the keys read (for tests); see `keys_read`.
    pub fn record_reads(&mut self) {
        self.reads = Some(Default::default());
    }
    /// The keys read since `record_reads`, sorted.
    pub fn keys_read(&self) -> Vec<String> {
        match &self.reads {
            Some(r) => r
                .lock()
                .map(|s| s.iter().cloned().collect())
                .unwrap_or_default(),
            None => Vec::new(),
        }
    }
    fn undeclared(&self, key: &str, what: &str) -> Error {
        Error::run(format!(
            "internal error: {} reads parameter `{key}` as {what}, which it does not declare so",
            self.module
        ))
    }
    pub fn is_given(&self, key: &str) -> bool {
        self.note_read(key);
        self.values.get(key).is_some_and(|(_, l)| l.is_some())
    }
    pub fn location(&self, key: &str) -> Option<&Location> {
        self.values.get(key).and_then(|(_, l)| l.as_ref())
    }
    /// "file:line:col: key `k`" or "key `k`" for messages.
    pub fn where_(&self, key: &str) -> String {
        match self.location(key) {
            Some(l) => format!("{l}: {} key `{key}`", self.module),
            None => format!("{} key `{key}`", self.module),
        }
    }
    pub fn real(&self, key: &str) -> Result<f64> {
        self.opt_real(key)?
            .ok_or_else(|| self.undeclared(key, "a number"))
    }
    pub fn opt_real(&self, key: &str) -> Result<Option<f64>> {
        match self.get(key)? {
            Some(ParamValue::Real(x)) => Ok(Some(*x)),
            None => Ok(None),
            _ => Err(self.undeclared(key, "a number")),
        }
    }
    pub fn int(&self, key: &str) -> Result<i64> {
        match self.get(key)? {
            Some(ParamValue::Int(x)) => Ok(*x),
            _ => Err(self.undeclared(key, "an integer")),
        }
    }
    pub fn opt_int(&self, key: &str) -> Result<Option<i64>> {
        match self.get(key)? {
            Some(ParamValue::Int(x)) => Ok(Some(*x)),
            None => Ok(None),
            _ => Err(self.undeclared(key, "an integer")),
        }
    }
    pub fn bool(&self, key: &str) -> Result<bool> {
        match self.get(key)? {
            Some(ParamValue::Bool(x)) => Ok(*x),
            _ => Err(self.undeclared(key, "a boolean")),
        }
    }
    pub fn text(&self, key: &str) -> Result<&str> {
        self.opt_text(key)?
            .ok_or_else(|| self.undeclared(key, "text"))
    }
    pub fn opt_text(&self, key: &str) -> Result<Option<&str>> {
        match self.get(key)? {
            Some(ParamValue::Text(x)) => Ok(Some(x)),
            None => Ok(None),
            _ => Err(self.undeclared(key, "text")),
        }
    }
    pub fn real_list(&self, key: &str) -> Result<Option<&[f64]>> {
        match self.get(key)? {
            Some(ParamValue::RealList(x)) => Ok(Some(x)),
            None => Ok(None),
            _ => Err(self.undeclared(key, "a list of numbers")),
        }
    }
    pub fn text_list(&self, key: &str) -> Result<Option<&[String]>> {
        match self.get(key)? {
            Some(ParamValue::TextList(x)) => Ok(Some(x)),
            None => Ok(None),
            _ => Err(self.undeclared(key, "a list of names")),
        }
    }
    pub fn raw(&self, key: &str) -> Result<Option<&Value>> {
        match self.get(key)? {
            Some(ParamValue::Raw(x)) => Ok(Some(x)),
            None => Ok(None),
            _ => Err(self.undeclared(key, "a structured value")),
        }
    }
    /// Used by tests and by modules that build parameters programmatically.
    pub fn insert(&mut self, key: &str, value: ParamValue) {
        self.values.insert(key.to_string(), (value, None));
    }
}

/// Validate deck values against a module's declaration: unknown keys
/// (with the closest valid one suggested), types, required values, ranges.
/// Returns the parameters in SI and the range warnings.
pub fn resolve_params(
    module: &str,
    specs: &[ParamSpec],
    given: &[(String, Value, Location)],
    units: UnitSystem,
) -> Result<(Params, Vec<String>)> {
    let mut params = Params {
        module: module.to_string(),
        units,
        values: BTreeMap::new(),
        reads: None,
    };
    let mut warnings = Vec::new();
    for (key, value, loc) in given {
        let Some(spec) = specs.iter().find(|s| s.key == *key) else {
            let hint = match closest(key, specs.iter().map(|s| s.key)) {
                Some(c) => format!("; did you mean `{c}`?"),
                None if specs.is_empty() => "; it takes no parameters".to_string(),
                None => format!(
                    "; valid keys are {}",
                    specs
                        .iter()
                        .map(|s| format!("`{}`", s.key))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            };
            return Err(Error::input(format!(
                "{loc}: unknown key `{key}` for module {module}{hint}"
            )));
        };
        let pv = convert(spec, value, loc, units, module)?;
        let si_values: Vec<f64> = match &pv {
            ParamValue::Real(x) => vec![*x],
            ParamValue::Int(i) => vec![*i as f64],
            ParamValue::RealList(v) => v.clone(),
            _ => vec![],
        };
        if let Some((lo, hi)) = spec.limits {
            let dim = spec.dim();
            let show = |v: f64| crate::csvio::format_number_digits(dim.from_si(v, units), Some(6));
            let unit = dim.suffix(units);
            if let Some(x) = si_values
                .iter()
                .find(|x| ParamSpec::outside(spec.limits, **x))
            {
                return Err(Error::input(format!(
                    "{loc}: {module} key `{key}` = {} {unit} is outside the limits {} … {} {unit} \
                     within which a run can be sensible",
                    show(*x),
                    show(lo),
                    show(hi)
                )));
            }
        }
        if let Some((lo, hi)) = spec.range {
            let dim = spec.dim();
            for x in si_values {
                if ParamSpec::outside(spec.range, x) {
                    let show =
                        |v: f64| crate::csvio::format_number_digits(dim.from_si(v, units), Some(6));
                    let unit = dim.suffix(units);
                    let msg = format!(
                        "{loc}: {module} key `{key}` = {} {unit} is outside the valid range {} … {} {unit} (manual Table I)",
                        show(x),
                        show(lo),
                        show(hi)
                    );
                    match spec.severity {
                        Severity::Error => return Err(Error::input(msg)),
                        Severity::Warn => warnings.push(format!("warning: {msg}")),
                    }
                }
            }
        }
        params.values.insert(key.clone(), (pv, Some(loc.clone())));
    }
    for spec in specs {
        if params.values.contains_key(spec.key) {
            continue;
        }
        let v = match spec.default {
            ParamDefault::Required => {
                // The executive prefixes the entry's file:line:col.
                return Err(Error::input(format!(
                    "module {module} needs key `{}` ({})",
                    spec.key, spec.doc
                )));
            }
            ParamDefault::Optional => continue,
            ParamDefault::Real(x) => ParamValue::Real(x),
            ParamDefault::Int(i) => ParamValue::Int(i),
            ParamDefault::Bool(b) => ParamValue::Bool(b),
            ParamDefault::Text(t) => ParamValue::Text(t.to_string()),
        };
        params.values.insert(spec.key.to_string(), (v, None));
    }
    Ok((params, warnings))
}

fn convert(
    spec: &ParamSpec,
    value: &Value,
    loc: &Location,
    units: UnitSystem,
    module: &str,
) -> Result<ParamValue> {
    let key = spec.key;
    let wrong = |expected: &str, found: &Value| {
        Error::input(format!(
            "{loc}: {module} key `{key}`: expected {expected}, found {}",
            found.type_name()
        ))
    };
    let finite = |x: f64| {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(Error::input(format!(
                "{loc}: {module} key `{key}`: expected a finite number, found {x}"
            )))
        }
    };
    Ok(match spec.kind {
        ParamKind::Real(dim) => match value.as_f64() {
            Some(x) => ParamValue::Real(dim.to_si(finite(x)?, units)),
            None => return Err(wrong("a number", value)),
        },
        ParamKind::Int => match value {
            Value::Int(i) => ParamValue::Int(*i),
            _ => return Err(wrong("an integer", value)),
        },
        ParamKind::Bool => match value {
            Value::Bool(b) => ParamValue::Bool(*b),
            _ => return Err(wrong("true or false", value)),
        },
        ParamKind::Choice(choices) => match value {
            Value::Str(s) if choices.contains(&s.as_str()) => ParamValue::Text(s.clone()),
            Value::Str(s) => {
                let hint = closest(s, choices.iter().copied())
                    .map(|c| format!(" (did you mean \"{c}\"?)"))
                    .unwrap_or_default();
                return Err(Error::input(format!(
                    "{loc}: {module} key `{key}`: expected one of {}, found \"{s}\"{hint}",
                    choices
                        .iter()
                        .map(|c| format!("\"{c}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            _ => return Err(wrong("a string", value)),
        },
        ParamKind::Text => match value {
            Value::Str(s) => ParamValue::Text(s.clone()),
            _ => return Err(wrong("a string", value)),
        },
        ParamKind::RealList(dim) => match value {
            Value::Array(items) => {
                let mut out = Vec::with_capacity(items.len());
                for (v, l) in items {
                    match v.as_f64() {
                        Some(x) => out.push(dim.to_si(finite(x)?, units)),
                        None => {
                            return Err(Error::input(format!(
                            "{l}: {module} key `{key}`: expected numbers in the array, found {}",
                            v.type_name()
                        )))
                        }
                    }
                }
                ParamValue::RealList(out)
            }
            Value::Real(_) | Value::Int(_) => ParamValue::RealList(vec![
                dim.to_si(finite(value.as_f64().unwrap_or(0.0))?, units)
            ]),
            _ => return Err(wrong("an array of numbers", value)),
        },
        ParamKind::TextList => match value {
            Value::Array(items) => {
                let mut out = Vec::new();
                for (v, l) in items {
                    match v {
                        Value::Str(s) => out.push(s.clone()),
                        _ => {
                            return Err(Error::input(format!(
                            "{l}: {module} key `{key}`: expected strings in the array, found {}",
                            v.type_name()
                        )))
                        }
                    }
                }
                ParamValue::TextList(out)
            }
            Value::Str(s) => ParamValue::TextList(vec![s.clone()]),
            _ => return Err(wrong("an array of strings", value)),
        },
        ParamKind::Any => ParamValue::Raw(value.clone()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: &[ParamSpec] = &[
        ParamSpec::new(
            "delta_h",
            ParamKind::Real(Dim::Length),
            ParamDefault::Real(100.0),
            "step",
        )
        .range(1.0, 100.0, Severity::Error),
        ParamSpec::new(
            "t",
            ParamKind::Real(Dim::Temperature),
            ParamDefault::Required,
            "temperature",
        )
        .range(200.0, 300.0, Severity::Warn),
    ];

    fn loc(line: usize) -> Location {
        Location {
            file: "d.toml".into(),
            line,
            column: 1,
        }
    }

    #[test]
    fn resolves_with_units_defaults_and_ranges() {
        let given = vec![("t".to_string(), Value::Real(518.67), loc(3))];
        let (p, w) = resolve_params("ATM", SPECS, &given, UnitSystem::Us).unwrap();
        assert!((p.real("t").unwrap() - 288.15).abs() < 1e-9);
        assert_eq!(p.real("delta_h").unwrap(), 100.0);
        assert!(w.is_empty());

        let given = vec![("delta_hh".to_string(), Value::Real(5.0), loc(4))];
        let e = resolve_params("ATM", SPECS, &given, UnitSystem::Si).unwrap_err();
        assert!(
            e.message.contains("d.toml:4:1") && e.message.contains("`delta_h`"),
            "{}",
            e.message
        );

        let given = vec![
            ("t".to_string(), Value::Real(310.0), loc(2)),
            ("delta_h".to_string(), Value::Real(500.0), loc(5)),
        ];
        let e = resolve_params("ATM", SPECS, &given, UnitSystem::Si).unwrap_err();
        assert!(
            e.message.contains("outside the valid range 1 … 100 m"),
            "{}",
            e.message
        );

        let given = vec![("t".to_string(), Value::Real(310.0), loc(2))];
        let (_, w) = resolve_params("ATM", SPECS, &given, UnitSystem::Si).unwrap();
        assert_eq!(w.len(), 1);

        let e = resolve_params("ATM", SPECS, &[], UnitSystem::Si).unwrap_err();
        assert!(e.message.contains("needs key `t`"));

        let given = vec![("t".to_string(), Value::Str("hot".into()), loc(2))];
        let e = resolve_params("ATM", SPECS, &given, UnitSystem::Si).unwrap_err();
        assert!(e.message.contains("expected a number, found a string"));
    }
}
