//! The input deck: TOML that mimics ANOPP control cards.
//!
//! ```toml
//! [deck]
//! title = "..."          # optional
//! units = "SI"           # or "US" (ft, slug, °R, lbf); default SI
//! [deck.output]          # optional
//! tables = ["atmosphere"]  # tables to write; default: every module output
//! digits = 8             # significant digits; default: shortest round-trip
//! plot = true            # SVG per observer of PNLT against time (plots/)
//!
//! [[execute]]            # one per module run, in order
//! module = "ATM"
//! delta_h = 100.0        # the module's parameters (PARAM cards)
//! inputs = { profile = "my_profile" }   # table names by role (optional)
//! output = "atm_hot"     # name of the single output (or outputs = { role = name })
//! ```
//! Every value keeps its file, line and column for error messages.

use std::path::{Path, PathBuf};

use anopp_core::value::{closest, Location, Value};
use anopp_core::{Error, Result, UnitSystem};

#[derive(Debug, Clone)]
pub struct Deck {
    pub path: PathBuf,
    pub text: String,
    pub title: String,
    pub units: UnitSystem,
    /// `[deck.output] tables`, each with where the deck names it.
    pub output_tables: Option<Vec<(String, Location)>>,
    pub digits: Option<usize>,
    /// Write SVG plots of each observer's PNLT history (needs `levels` and `epnl`).
    pub plot: bool,
    pub entries: Vec<Entry>,
}

#[derive(Debug, Clone)]
pub struct Entry {
    pub index: usize,
    pub module: String,
    pub location: Location,
    pub params: Vec<(String, Value, Location)>,
    pub inputs: Vec<(String, Vec<String>, Location)>,
    pub output: Option<(String, Location)>,
    pub outputs: Vec<(String, String, Location)>,
}

/// Byte offset → 1-based (line, column in characters).
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    line_col_in(text, &line_starts(text), offset)
}

/// The byte offset of each line's start.
fn line_starts(text: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

/// [`line_col`] with the line starts found once (a deck has a location
/// for every key).
fn line_col_in(text: &str, starts: &[usize], offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let line = starts.partition_point(|&s| s <= offset);
    let start = starts[line - 1];
    let col = text.get(start..offset).map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

struct Src<'a> {
    path: &'a Path,
    text: &'a str,
    line_starts: Vec<usize>,
}

impl Src<'_> {
    fn loc(&self, span: Option<std::ops::Range<usize>>) -> Location {
        match span {
            Some(s) => {
                let (line, column) = line_col_in(self.text, &self.line_starts, s.start);
                Location {
                    file: self.path.to_path_buf(),
                    line,
                    column,
                }
            }
            None => Location {
                file: self.path.to_path_buf(),
                line: 0,
                column: 0,
            },
        }
    }

    fn value(&self, v: &toml_edit::Value) -> Result<Value> {
        use toml_edit::Value as V;
        Ok(match v {
            V::String(s) => Value::Str(s.value().clone()),
            V::Integer(i) => Value::Int(*i.value()),
            V::Float(f) => Value::Real(*f.value()),
            V::Boolean(b) => Value::Bool(*b.value()),
            V::Datetime(_) => {
                return Err(Error::input(format!(
                    "{}: dates are not used in anopp decks",
                    self.loc(v.span())
                )))
            }
            V::Array(a) => Value::Array(
                a.iter()
                    .map(|x| Ok((self.value(x)?, self.loc(x.span()))))
                    .collect::<Result<_>>()?,
            ),
            V::InlineTable(t) => Value::Table(
                t.iter()
                    .map(|(k, x)| {
                        let loc = self.loc(t.get_key_value(k).and_then(|(key, _)| key.span()));
                        Ok((k.to_string(), self.value(x)?, loc))
                    })
                    .collect::<Result<_>>()?,
            ),
        })
    }

    fn item(&self, item: &toml_edit::Item) -> Result<Value> {
        match item {
            toml_edit::Item::Value(v) => self.value(v),
            toml_edit::Item::Table(t) => Ok(Value::Table(
                t.iter()
                    .map(|(k, x)| {
                        let loc = self.loc(t.get_key_value(k).and_then(|(key, _)| key.span()));
                        Ok((k.to_string(), self.item(x)?, loc))
                    })
                    .collect::<Result<_>>()?,
            )),
            toml_edit::Item::ArrayOfTables(a) => Ok(Value::Array(
                a.iter()
                    .map(|t| {
                        Ok((
                            self.item(&toml_edit::Item::Table(t.clone()))?,
                            self.loc(t.span()),
                        ))
                    })
                    .collect::<Result<_>>()?,
            )),
            toml_edit::Item::None => Ok(Value::Table(Vec::new())),
        }
    }
}

fn keys_of(t: &toml_edit::Table, src: &Src, allowed: &[&str], what: &str) -> Result<()> {
    for (k, _) in t.iter() {
        if !allowed.contains(&k) {
            let loc = src.loc(t.get_key_value(k).and_then(|(key, _)| key.span()));
            let hint = closest(k, allowed.iter().copied())
                .map(|c| format!("; did you mean `{c}`?"))
                .unwrap_or_else(|| format!("; expected one of {}", allowed.join(", ")));
            return Err(Error::input(format!(
                "{loc}: unknown key `{k}` in {what}{hint}"
            )));
        }
    }
    Ok(())
}

pub fn load(path: &Path) -> Result<Deck> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::input(format!("{}: cannot read deck: {e}", path.display())))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        // Name the line and column of the first invalid byte.
        let good = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..good]).to_string();
        let (line, col) = line_col(&text, good);
        Error::input(format!(
            "{}:{line}:{col}: the deck is not UTF-8 text (invalid byte 0x{:02x}); save it as UTF-8",
            path.display(),
            e.as_bytes()[good]
        ))
    })?;
    parse(path, text)
}

pub fn parse(path: &Path, text: String) -> Result<Deck> {
    let doc = toml_edit::Document::parse(text.as_str()).map_err(|e| {
        let (line, col) = e.span().map_or((0, 0), |s| line_col(&text, s.start));
        Error::input(format!(
            "{}:{line}:{col}: malformed TOML: {}",
            path.display(),
            e.message().trim()
        ))
    })?;
    let src = Src {
        path,
        text: &text,
        line_starts: line_starts(&text),
    };
    let root = doc.as_table();
    // `sweep` and `collect` are read by src/sweep.rs.
    keys_of(
        root,
        &src,
        &["deck", "execute", "sweep", "collect"],
        "the deck (top level)",
    )?;

    let mut deck = Deck {
        path: path.to_path_buf(),
        text: text.clone(),
        title: String::new(),
        units: UnitSystem::Si,
        output_tables: None,
        digits: None,
        plot: false,
        entries: Vec::new(),
    };

    if let Some(item) = root.get("deck") {
        let Some(header) = item.as_table() else {
            return Err(Error::input(format!(
                "{}: `deck` must be a table ([deck])",
                src.loc(item.span())
            )));
        };
        keys_of(header, &src, &["title", "units", "output"], "[deck]")?;
        if let Some(v) = header.get("title") {
            deck.title = v
                .as_str()
                .ok_or_else(|| {
                    Error::input(format!("{}: `title` must be a string", src.loc(v.span())))
                })?
                .to_string();
        }
        if let Some(v) = header.get("units") {
            deck.units = v.as_str().and_then(UnitSystem::parse).ok_or_else(|| {
                Error::input(format!(
                    "{}: [deck] key `units`: expected \"SI\" or \"US\", found {}",
                    src.loc(v.span()),
                    v.as_value()
                        .map_or("a table".to_string(), |x| x.to_string().trim().to_string())
                ))
            })?;
        }
        if let Some(out) = header.get("output") {
            let Some(out) = out.as_table_like() else {
                return Err(Error::input(format!(
                    "{}: [deck.output] must be a table",
                    src.loc(out.span())
                )));
            };
            for (k, v) in out.iter() {
                let loc = src.loc(v.span());
                match k {
                    "tables" => {
                        let arr = v.as_array().ok_or_else(|| {
                            Error::input(format!(
                                "{loc}: [deck.output] `tables` must be an array of table names"
                            ))
                        })?;
                        let mut names: Vec<(String, Location)> = Vec::new();
                        for x in arr.iter() {
                            let at = src.loc(x.span());
                            let name = x.as_str().ok_or_else(|| {
                                Error::input(format!(
                                    "{at}: [deck.output] `tables` must hold strings"
                                ))
                            })?;
                            // Each name is written once; a repeat is a slip.
                            if let Some((_, first)) = names.iter().find(|(n, _)| n == name) {
                                return Err(Error::input(format!(
                                    "{at}: [deck.output] `tables` names `{name}` twice (first at {}:{})",
                                    first.line, first.column
                                )));
                            }
                            names.push((name.to_string(), at));
                        }
                        deck.output_tables = Some(names);
                    }
                    "digits" => {
                        let d =
                            v.as_integer()
                                .filter(|d| (1..=17).contains(d))
                                .ok_or_else(|| {
                                    Error::input(format!(
                                        "{loc}: [deck.output] `digits` must be an integer 1 … 17"
                                    ))
                                })?;
                        deck.digits = Some(d as usize);
                    }
                    "plot" => {
                        deck.plot = v.as_bool().ok_or_else(|| {
                            Error::input(format!(
                                "{loc}: [deck.output] `plot` must be true or false"
                            ))
                        })?;
                    }
                    other => {
                        let hint = closest(other, ["tables", "digits", "plot"])
                            .map(|c| format!("; did you mean `{c}`?"))
                            .unwrap_or_default();
                        return Err(Error::input(format!(
                            "{loc}: unknown key `{other}` in [deck.output]{hint}"
                        )));
                    }
                }
            }
        }
    }

    let Some(exec) = root.get("execute") else {
        // Point past the last line: that is where the entries belong.
        let (line, _) = line_col(&text, text.trim_end().len());
        return Err(Error::input(format!(
            "{}:{}:1: the deck has no [[execute]] entries; add at least one \
             ([[execute]] with module = \"...\")",
            path.display(),
            line + usize::from(!text.trim().is_empty())
        )));
    };
    let Some(aot) = exec.as_array_of_tables() else {
        return Err(Error::input(format!(
            "{}: `execute` must be an array of tables ([[execute]])",
            src.loc(exec.span())
        )));
    };
    for (i, t) in aot.iter().enumerate() {
        let location = src.loc(t.span());
        let label = format!("[[execute]] entry {}", i + 1);
        let module = match t.get("module") {
            Some(m) => m
                .as_str()
                .ok_or_else(|| {
                    Error::input(format!(
                        "{}: {label}: `module` must be a string",
                        src.loc(m.span())
                    ))
                })?
                .to_string(),
            None => {
                return Err(Error::input(format!(
                    "{location}: {label} has no `module` key"
                )))
            }
        };
        let mut entry = Entry {
            index: i + 1,
            module,
            location: location.clone(),
            params: Vec::new(),
            inputs: Vec::new(),
            output: None,
            outputs: Vec::new(),
        };
        for (k, item) in t.iter() {
            let loc = src.loc(t.get_key_value(k).and_then(|(key, _)| key.span()));
            match k {
                "module" => {}
                "inputs" => match src.item(item)? {
                    Value::Table(roles) => {
                        for (role, v, l) in roles {
                            let names = match v {
                                Value::Str(s) => vec![s],
                                Value::Array(items) if !items.is_empty() => items
                                    .into_iter()
                                    .map(|(x, xl)| match x {
                                        Value::Str(s) => Ok(s),
                                        other => Err(Error::input(format!(
                                            "{xl}: inputs.{role}: expected a table name, found {}",
                                            other.type_name()
                                        ))),
                                    })
                                    .collect::<Result<_>>()?,
                                other => {
                                    return Err(Error::input(format!(
                                        "{l}: inputs.{role}: expected a table name or a list of names, found {}",
                                        other.type_name()
                                    )))
                                }
                            };
                            entry.inputs.push((role, names, l));
                        }
                    }
                    other => {
                        return Err(Error::input(format!(
                            "{loc}: `inputs` must be a table of role = \"name\", found {}",
                            other.type_name()
                        )))
                    }
                },
                "output" => match item.as_str() {
                    Some(s) => entry.output = Some((s.to_string(), loc)),
                    None => {
                        return Err(Error::input(format!(
                            "{loc}: `output` must be a table name (string)"
                        )))
                    }
                },
                "outputs" => match src.item(item)? {
                    Value::Table(roles) => {
                        for (role, v, l) in roles {
                            match v {
                                Value::Str(s) => entry.outputs.push((role, s, l)),
                                other => {
                                    return Err(Error::input(format!(
                                        "{l}: outputs.{role}: expected a table name, found {}",
                                        other.type_name()
                                    )))
                                }
                            }
                        }
                    }
                    other => {
                        return Err(Error::input(format!(
                            "{loc}: `outputs` must be a table of role = \"name\", found {}",
                            other.type_name()
                        )))
                    }
                },
                _ => entry.params.push((k.to_string(), src.item(item)?, loc)),
            }
        }
        deck.entries.push(entry);
    }
    Ok(deck)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_lines_and_characters() {
        let text = "a = 1\n\nb = \"é\" # x\nlast";
        for (offset, want) in [
            (0, (1, 1)),
            (4, (1, 5)),
            (5, (1, 6)),
            (6, (2, 1)),
            (7, (3, 1)),
            (12, (3, 6)),
            (14, (3, 7)),
            (text.len(), (4, 5)),
            (text.len() + 9, (4, 5)),
        ] {
            assert_eq!(line_col(text, offset), want, "offset {offset}");
        }
    }

    fn p(text: &str) -> Result<Deck> {
        parse(Path::new("d.toml"), text.to_string())
    }

    #[test]
    fn parses_entries_with_locations() {
        let d = p("[deck]\ntitle = \"t\"\nunits = \"US\"\n\n[[execute]]\nmodule = \"ATM\"\ndelta_h = 50\noutput = \"a\"\n")
            .unwrap();
        assert_eq!(d.units, UnitSystem::Us);
        assert_eq!(d.entries.len(), 1);
        let e = &d.entries[0];
        assert_eq!(e.module, "ATM");
        assert_eq!(e.params[0].0, "delta_h");
        assert_eq!(e.params[0].2.line, 7);
        assert_eq!(e.output.as_ref().unwrap().0, "a");
    }

    #[test]
    fn malformed_toml_names_the_line() {
        let e =
            p("[deck]\ntitle = \"t\"\n[[execute]]\nmodule = \"ATM\"\ndelta_h = = 3\n").unwrap_err();
        assert!(e.message.contains("d.toml:5:"), "{}", e.message);
    }

    #[test]
    fn unknown_header_key_suggests() {
        let e = p("[deck]\nunit = \"SI\"\n[[execute]]\nmodule = \"ATM\"\n").unwrap_err();
        assert!(
            e.message.contains("d.toml:2:1") && e.message.contains("`units`"),
            "{}",
            e.message
        );
    }
}
