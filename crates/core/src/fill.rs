//! One declaration per parameter: a module's deck key (with its type,
//! unit, default and range, a [`ParamSpec`]) bound to the field of the
//! settings struct it fills. From the one list of [`Field`]s come the
//! module's `params` (what `check`, `run` and `explain` read), the filling
//! of the struct from validated [`Params`], the deck key that a physics
//! error about a field is reported at, and the range check of a struct
//! built without a deck (a library caller), so a parameter is spelled once.
//!
//! ```ignore
//! const FIELDS: &[Field<Inputs>] = &[
//!     field!(Inputs, weight_n, ParamSpec::new("weight", ...).range(1.0, 1e8, Severity::Error)),
//!     Field::adapter("turn.rate_deg_s", ParamSpec::new("turn_rate", ...)),
//! ];
//! const PARAMS: &[ParamSpec] = &fill::specs::<Inputs, 2>(FIELDS);
//! ```

use crate::error::{Error, Result};
use crate::module::{ParamDefault, ParamSpec, Params, Severity};

/// How a declared parameter reaches its settings struct.
// Clone and Copy by hand: derived, they would ask `T: Copy` of the struct.
pub enum Access<T: 'static> {
    /// A number in SI: read and written by [`fill`], checked by [`check`].
    Real(fn(&T) -> f64, fn(&mut T) -> &mut f64),
    /// A count (an `Int` parameter).
    Count(fn(&T) -> u32, fn(&mut T) -> &mut u32),
    /// A yes/no (a `Bool` parameter).
    Flag(fn(&mut T) -> &mut bool),
    /// A number of an optional group (present when the group is): filled
    /// by the adapter, checked by [`check`] through the getter.
    Group(fn(&T) -> Option<f64>),
    /// The values of a list parameter (one per segment, say): filled by
    /// the adapter, each checked by [`check`].
    List(fn(&T) -> Vec<f64>),
    /// Read by the module's adapter itself (a value whose default depends
    /// on others, a value not held as given); `name` still maps messages.
    Adapter,
}

impl<T> Clone for Access<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Access<T> {}

/// A deck parameter and the settings-struct field it fills.
pub struct Field<T: 'static> {
    pub spec: ParamSpec,
    /// The field as the struct's validation errors name it
    /// (`weight_n`, `turn.rate_deg_s`).
    pub name: &'static str,
    pub access: Access<T>,
}

impl<T> Clone for Field<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Field<T> {}

impl<T> Field<T> {
    /// A parameter the adapter reads itself; `name` is the field (or
    /// `group.field`) that physics errors about it name.
    pub const fn adapter(name: &'static str, spec: ParamSpec) -> Self {
        Field {
            spec,
            name,
            access: Access::Adapter,
        }
    }
    /// A list parameter whose values the struct holds, `name` as
    /// `list.field`.
    pub const fn list(name: &'static str, spec: ParamSpec, get: fn(&T) -> Vec<f64>) -> Self {
        Field {
            spec,
            name,
            access: Access::List(get),
        }
    }
    /// A number of an optional group, `name` as `group.field`.
    pub const fn group(name: &'static str, spec: ParamSpec, get: fn(&T) -> Option<f64>) -> Self {
        Field {
            spec,
            name,
            access: Access::Group(get),
        }
    }
}

/// `Field` of a number (the default), a count (`count`) or a yes/no (`flag`) held
/// directly in the struct: `field!(Inputs, weight_n, SPEC)`.
#[macro_export]
macro_rules! field {
    ($t:ty, $f:ident, $spec:expr) => {
        $crate::fill::Field::<$t> {
            spec: $spec,
            name: stringify!($f),
            access: $crate::fill::Access::Real(|s: &$t| s.$f, |s: &mut $t| &mut s.$f),
        }
    };
    ($t:ty, $f:ident, flag, $spec:expr) => {
        $crate::fill::Field::<$t> {
            spec: $spec,
            name: stringify!($f),
            access: $crate::fill::Access::Flag(|s: &mut $t| &mut s.$f),
        }
    };
    ($t:ty, $f:ident, count, $spec:expr) => {
        $crate::fill::Field::<$t> {
            spec: $spec,
            name: stringify!($f),
            access: $crate::fill::Access::Count(|s: &$t| s.$f, |s: &mut $t| &mut s.$f),
        }
    };
}

/// The parameter declarations of `fields`, in order, for a module's
/// `ModuleInfo::params`; `N` must be `fields.len()`.
pub const fn specs<T, const N: usize>(fields: &[Field<T>]) -> [ParamSpec; N] {
    assert!(
        fields.len() == N,
        "fill::specs: N is not the number of fields"
    );
    let mut out = [ParamSpec::new(
        "",
        crate::module::ParamKind::Any,
        ParamDefault::Optional,
        "",
    ); N];
    let mut i = 0;
    while i < N {
        out[i] = fields[i].spec;
        i += 1;
    }
    out
}

/// Field lists joined at compile time, for fields several modules declare
/// alike (the trajectory modules' source-update criteria): `N` must be the
/// sum of the parts' lengths.
pub const fn join<T, const N: usize>(parts: &[&[Field<T>]]) -> [Field<T>; N] {
    let blank = ParamSpec::new(
        "",
        crate::module::ParamKind::Any,
        ParamDefault::Optional,
        "",
    );
    crate::params::concat(parts, Field::adapter("", blank))
}

/// Fill `into` from validated parameters: every `Real` and `Count` field
/// whose key has a value (given, or a default); an optional key not given
/// leaves the field as it is.
pub fn fill<T>(p: &Params, fields: &[Field<T>], into: &mut T) -> Result<()> {
    for f in fields {
        let key = f.spec.key;
        match &f.access {
            Access::Real(_, set) => {
                if let Some(x) = p.opt_real(key)? {
                    *set(into) = x;
                }
            }
            Access::Count(_, set) => {
                if let Some(n) = p.opt_int(key)? {
                    *set(into) = u32::try_from(n).map_err(|_| {
                        let (lo, hi) = f.spec.range.or(f.spec.limits).unwrap_or((0.0, 4e9));
                        Error::input(format!("{}: must be {lo} … {hi}, got {n}", p.where_(key)))
                    })?;
                }
            }
            Access::Flag(set) => {
                if f.spec.default != ParamDefault::Optional || p.is_given(key) {
                    *set(into) = p.bool(key)?;
                }
            }
            Access::Group(_) | Access::List(_) | Access::Adapter => {}
        }
    }
    Ok(())
}

/// The deck key of the field `name` (as a physics error names it).
pub fn key_of<T>(fields: &[Field<T>], name: &str) -> Option<&'static str> {
    fields.iter().find(|f| f.name == name).map(|f| f.spec.key)
}

/// Check a struct built without a deck against the declaration: every
/// `Real` or `Count` field finite and inside its limits and its range
/// where the range is an error (as a deck value is checked). Returns the
/// first offending field and why, in SI.
pub fn check<T>(fields: &[Field<T>], s: &T) -> std::result::Result<(), (&'static str, String)> {
    for f in fields {
        let values = match &f.access {
            Access::Real(get, _) => vec![get(s)],
            Access::Count(get, _) => vec![get(s) as f64],
            Access::Group(get) => get(s).into_iter().collect(),
            Access::List(get) => get(s),
            Access::Flag(_) | Access::Adapter => continue,
        };
        let range = match f.spec.severity {
            Severity::Error => f.spec.range,
            Severity::Warn => None,
        };
        for x in values {
            if !x.is_finite() {
                return Err((f.name, format!("must be finite, got {x}")));
            }
            for bounds in [f.spec.limits, range] {
                if let (true, Some((lo, hi))) = (ParamSpec::outside(bounds, x), bounds) {
                    return Err((f.name, format!("must be within {lo} … {hi} (SI), got {x}")));
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::module::{resolve_params, ParamKind};
    use crate::units::{Dim, UnitSystem};
    use crate::value::{Location, Value};

    #[derive(Default)]
    struct S {
        weight_n: f64,
        n: u32,
        note: f64,
        legs: Vec<f64>,
    }
    const FIELDS: &[Field<S>] = &[
        field!(
            S,
            weight_n,
            ParamSpec::new(
                "weight",
                ParamKind::Real(Dim::Force),
                ParamDefault::Real(5.0),
                "w"
            )
            .range(1.0, 10.0, Severity::Error)
        ),
        field!(
            S,
            n,
            count,
            ParamSpec::new("n", ParamKind::Int, ParamDefault::Int(2), "n").range(
                1.0,
                4.0,
                Severity::Error
            )
        ),
        Field::adapter(
            "note",
            ParamSpec::new(
                "note",
                ParamKind::Real(Dim::None),
                ParamDefault::Optional,
                "",
            ),
        ),
        Field::list(
            "legs",
            ParamSpec::new(
                "legs",
                ParamKind::RealList(Dim::None),
                ParamDefault::Optional,
                "",
            )
            .range(0.0, 1.0, Severity::Error),
            |s: &S| s.legs.clone(),
        ),
    ];
    const SPECS: [ParamSpec; 4] = specs::<S, 4>(FIELDS);

    #[test]
    fn fills_checks_and_names_keys() {
        assert_eq!(SPECS.map(|s| s.key), ["weight", "n", "note", "legs"]);
        let loc = Location {
            file: "d.toml".into(),
            line: 7,
            column: 1,
        };
        let given = vec![("n".to_string(), Value::Int(3), loc)];
        let (p, _) = resolve_params("TST", &SPECS, &given, UnitSystem::Si).unwrap();
        let mut s = S::default();
        fill(&p, FIELDS, &mut s).unwrap();
        // 5 is the declared default, 3 the deck's value; the adapter's key is left alone.
        assert_eq!((s.weight_n, s.n, s.note), (5.0, 3, 0.0));
        assert_eq!(key_of(FIELDS, "n"), Some("n"));
        assert_eq!(key_of(FIELDS, "none"), None);
        assert!(p.where_("n").starts_with("d.toml:7:1"));

        assert_eq!(check(FIELDS, &s), Ok(()));
        s.weight_n = 0.5;
        assert_eq!(check(FIELDS, &s).unwrap_err().0, "weight_n");
        s.weight_n = f64::NAN;
        let e = check(FIELDS, &s).unwrap_err();
        assert!(e.1.contains("finite"), "{}", e.1);
        // 1 ppm slack, as for a deck value
        s.weight_n = 10.000001;
        assert_eq!(check(FIELDS, &s), Ok(()));
        s.weight_n = 5.0;
        s.n = 9;
        assert_eq!(check(FIELDS, &s).unwrap_err().0, "n");
        s.n = 2;
        s.legs = vec![0.5, 1.5];
        assert_eq!(check(FIELDS, &s).unwrap_err().0, "legs");
        s.legs = vec![0.5, 1.0];
        assert_eq!(check(FIELDS, &s), Ok(()));
    }
}
