//! LOAD: read a CSV file into a named table (ANOPP's data-base LOAD).
//!
//! Column names carry their units as suffixes (`altitude_ft`, `spl_db`);
//! values are converted to SI on reading, whatever the deck's unit system.
//! A `columns` mapping renames and converts columns of files written by
//! other tools: `columns = { time_s = "t_source [s]", altitude_m = { column
//! = "Z", unit = "ft" } }`; with a mapping only the mapped columns are kept.
//! `constants = { observer = "lateral" }` adds constant columns.

use crate::csvio::{interpret_units, read_csv};
use crate::error::{Error, Result};
use crate::schema;
use std::path::Path;

use crate::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, TableSlot,
};
use crate::table::{Column, ColumnData, Table};
use crate::units::{split_column_unit, Dim, UnitSystem};
use crate::value::{Location, Value};

pub struct Load;

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new("file", ParamKind::Text, ParamDefault::Required, "CSV file, relative to the deck"),
    ParamSpec::new(
        "columns",
        ParamKind::Any,
        ParamDefault::Optional,
        "map target column (name with unit suffix) = source header, or { column = \"header\", unit = \"suffix\" }",
    ),
    ParamSpec::new(
        "constants",
        ParamKind::Any,
        ParamDefault::Optional,
        "constant columns: name = value (text, or number in the unit of the name's suffix)",
    ),
    ParamSpec::new("skip_rows", ParamKind::Int, ParamDefault::Int(0), "data rows after the header to skip")
        .range(0.0, 1e9, crate::module::Severity::Error),
    ParamSpec::new(
        "source_radius",
        ParamKind::Real(crate::units::Dim::Length),
        ParamDefault::Optional,
        "for a source-noise table: the radius r_s its levels are given at, added as the constant column source_radius_m (which PRO and FPT use); an error if the file's own source_radius_m differs",
    )
    .range(1e-3, 1e3, crate::module::Severity::Error),
    ParamSpec::new(
        "write",
        ParamKind::Bool,
        ParamDefault::Bool(false),
        "also write the loaded table to the output folder",
    ),
];

const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "table",
    "",
    "the loaded table; named by `output` (default: the file's stem)",
)];

impl Module for Load {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "LOAD",
            title: "Load a table from CSV",
            section: "data base",
            summary:
                "Reads a CSV file into a named table. Column names carry units as suffixes and are \
             converted to SI; `columns` maps other headers (with optional `unit`), `constants` adds \
             constant columns. Loaded tables are written out only with `write = true`.",
            params: PARAMS,
            inputs: &[],
            outputs: OUTPUTS,
        }
    }
    fn default_output_name(&self, params: &Params, _slot: &TableSlot) -> Result<String> {
        let file = params.text("file")?;
        let stem = Path::new(file)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("")
            .to_string();
        if let Err(why) = crate::table::check_name(&stem) {
            return Err(Error::input(format!(
                "{}: LOAD names its table after the file's stem, but {why}; \
                 give the table a name with output = \"...\"",
                params.where_("file")
            )));
        }
        Ok(stem)
    }
    fn writes_by_default(&self, params: &Params) -> Result<bool> {
        params.bool("write")
    }
    fn table_at_check(
        &self,
        params: &Params,
        deck_dir: &Path,
        units: UnitSystem,
    ) -> Result<Option<Table>> {
        read_table(params, deck_dir, units).map(Some)
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        // The table `check` read (plan), or the file again when run alone.
        let table = match ctx.prepared {
            Some(t) => t.clone(),
            None => read_table(ctx.params, ctx.deck_dir, ctx.units)?,
        };
        ctx.output("table", table)
    }
}

/// Everything LOAD does except storing the table: open and parse the file,
/// map columns and units, add constants, validate. `anopp check` calls it
/// too, so a deck that passes check cannot fail in run on its input files.
pub fn read_table(p: &Params, deck_dir: &Path, units: UnitSystem) -> Result<Table> {
    let file = p.text("file")?;
    let path = {
        let f = Path::new(file);
        if f.is_absolute() {
            f.to_path_buf()
        } else {
            deck_dir.join(f)
        }
    };
    let skip = p.int("skip_rows")? as usize;
    let raw = read_csv(&path, skip).map_err(|e| e.context(p.where_("file")))?;
    let mut table = match p.raw("columns")? {
        Some(map) => map_columns(&raw, map, p.location("columns"))?,
        None => interpret_units(raw.clone()),
    };
    if let Some(c) = p.raw("constants")? {
        add_constants(&mut table, c, p.location("constants"), units)?;
    }
    table.row_lines = raw.row_lines.clone();
    table.origin = path.display().to_string();
    if let Some(r) = p.opt_real("source_radius")? {
        add_source_radius(&mut table, r, p)?;
    }
    table.validate()?;
    Ok(table)
}

/// The `source_radius` key as a constant `source_radius_m` column; a file
/// that records its own radius must agree with the key (1 ppm).
fn add_source_radius(table: &mut Table, r: f64, p: &Params) -> Result<()> {
    if table.has(schema::SOURCE_RADIUS_M) {
        let col = table.real(schema::SOURCE_RADIUS_M)?;
        if let Some(i) = col.iter().position(|x| (x - r).abs() > 1e-6 * r) {
            let show = |m: f64| {
                format!(
                    "{} {}",
                    crate::csvio::format_number_digits(Dim::Length.from_si(m, p.units), Some(6)),
                    Dim::Length.suffix(p.units)
                )
            };
            return Err(Error::input(format!(
                "{}: source_radius = {}, but {} records {} at {}",
                p.where_("source_radius"),
                show(r),
                table.origin,
                show(col[i]),
                table.row_label(i)
            )));
        }
        return Ok(());
    }
    let n = table.rows();
    table.push(Column::real("source_radius", Dim::Length, vec![r; n]));
    Ok(())
}

fn map_columns(raw: &Table, map: &Value, at: Option<&Location>) -> Result<Table> {
    let at = at.map(|l| format!("{l}: ")).unwrap_or_default();
    let Value::Table(entries) = map else {
        return Err(Error::input(format!(
            "{at}LOAD key `columns`: expected a table"
        )));
    };
    let mut out = Table::new(raw.origin.clone());
    for (target, spec, loc) in entries {
        let (source, unit) = match spec {
            Value::Str(s) => (s.clone(), None),
            Value::Table(_) => {
                let col = spec.get("column").and_then(|(v, _)| v.as_str()).ok_or_else(|| {
                    Error::input(format!("{loc}: LOAD columns.{target}: needs `column = \"header\"`"))
                })?;
                let unit = spec.get("unit").and_then(|(v, _)| v.as_str()).map(str::to_string);
                if let Value::Table(keys) = spec {
                    if let Some((k, _, l)) = keys.iter().find(|(k, _, _)| k != "column" && k != "unit") {
                        return Err(Error::input(format!(
                            "{l}: LOAD columns.{target}: unknown key `{k}` (expected `column`, `unit`)"
                        )));
                    }
                }
                (col.to_string(), unit)
            }
            other => {
                return Err(Error::input(format!(
                    "{loc}: LOAD columns.{target}: expected a header name or {{ column, unit }}, found {}",
                    other.type_name()
                )))
            }
        };
        let col = raw
            .columns
            .iter()
            .find(|c| c.quantity == source)
            .ok_or_else(|| {
                let names: Vec<&str> = raw.columns.iter().map(|c| c.quantity.as_str()).collect();
                let hint = crate::value::closest(&source, names.iter().copied())
                    .map(|c| format!("; did you mean \"{c}\"?"))
                    .unwrap_or_default();
                Error::input(format!(
                    "{loc}: LOAD columns.{target}: {} has no column \"{source}\"{hint}",
                    raw.origin
                ))
            })?;
        let (quantity, target_unit) = split_column_unit(target);
        let dim = target_unit.map_or(Dim::None, |u| u.dim);
        let conversion = match &unit {
            None => target_unit,
            Some(u) => {
                let given = crate::units::unit(u).ok_or_else(|| {
                    Error::input(format!(
                        "{loc}: LOAD columns.{target}: unknown unit \"{u}\" (accepted: {})",
                        crate::units::suffix_list()
                    ))
                })?;
                if given.dim != dim {
                    return Err(Error::input(format!(
                        "{loc}: LOAD columns.{target}: unit \"{u}\" is {}, but `{target}` is {dim}",
                        given.dim
                    )));
                }
                Some(given)
            }
        };
        let data = match &col.data {
            ColumnData::Real(v) => ColumnData::Real(match conversion {
                Some(c) => v.iter().map(|x| c.to_si(*x)).collect(),
                None => v.clone(),
            }),
            ColumnData::Text(v) if dim == Dim::None => ColumnData::Text(v.clone()),
            ColumnData::Text(_) => {
                // Reports the first non-numeric cell with its line.
                return Err(raw.real(&source).err().unwrap_or_else(|| {
                    Error::input(format!(
                        "{loc}: LOAD columns.{target}: column \"{source}\" is not numeric"
                    ))
                }));
            }
        };
        out.push(Column {
            quantity,
            dim,
            data,
        });
    }
    Ok(out)
}

fn add_constants(
    table: &mut Table,
    c: &Value,
    at: Option<&Location>,
    _units: UnitSystem,
) -> Result<()> {
    let at = at.map(|l| format!("{l}: ")).unwrap_or_default();
    let Value::Table(entries) = c else {
        return Err(Error::input(format!(
            "{at}LOAD key `constants`: expected a table"
        )));
    };
    let n = table.rows();
    for (name, v, loc) in entries {
        let (quantity, unit) = split_column_unit(name);
        let dim = unit.map_or(Dim::None, |u| u.dim);
        if table.columns.iter().any(|c| c.quantity == quantity) {
            return Err(Error::input(format!(
                "{loc}: LOAD constants.{name}: the table already has a column `{name}`"
            )));
        }
        let data = match v {
            Value::Str(s) if dim == Dim::None => {
                ColumnData::Text(crate::table::Labels::repeat(s, n))
            }
            _ => match v.as_f64() {
                Some(x) if x.is_finite() => {
                    ColumnData::Real(vec![unit.map_or(x, |u| u.to_si(x)); n].into())
                }
                _ => {
                    return Err(Error::input(format!(
                        "{loc}: LOAD constants.{name}: expected {}, found {}",
                        if dim == Dim::None {
                            "a string or number"
                        } else {
                            "a number"
                        },
                        v.type_name()
                    )))
                }
            },
        };
        table.push(Column {
            quantity,
            dim,
            data,
        });
    }
    Ok(())
}
