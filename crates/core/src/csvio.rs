//! CSV input and output. Reading reports errors by file, line and column;
//! writing is deterministic (shortest round-trip number formatting, fixed
//! column and row order) and refuses non-finite values.

use std::path::Path;

use crate::error::{Error, Result};
use crate::table::{Column, ColumnData, Table};
use crate::units::{split_column_unit, UnitSystem};

/// Read a CSV file as written: header names kept verbatim (a UTF-8 BOM is
/// dropped), columns numeric when every cell is a finite number, text
/// otherwise. `skip_rows` data rows after the header are ignored.
pub fn read_csv(path: &Path, skip_rows: usize) -> Result<Table> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::input(format!("{}: cannot read: {e}", path.display())))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        // The line and column of the first byte that is not UTF-8.
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|b| **b == b'\n').count() + 1;
        let start = good.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
        let col = String::from_utf8_lossy(&good[start..]).chars().count() + 1;
        Error::input(format!(
            "{}:{line}:{col}: not UTF-8 text (byte 0x{:02x}); save the file as UTF-8",
            path.display(),
            e.as_bytes()[good.len()]
        ))
    })?;
    // A deck that LOADs one file several times (the flight path and the
    // source variables from one trajectory file) parses it once: a table
    // read from the same path, with the same rows skipped and the same
    // bytes, is the table parsed before.
    let key = (path.to_path_buf(), skip_rows);
    let memo = PARSED.get_or_init(Default::default);
    if let Ok(m) = memo.lock() {
        if let Some((_, _, t)) = m.iter().find(|(k, b, _)| *k == key && *b == text) {
            return Ok(t.clone());
        }
    }
    let table = parse_csv(&text, &path.display().to_string(), skip_rows)?;
    if text.len() <= MEMO_MAX_BYTES {
        if let Ok(mut m) = memo.lock() {
            if m.len() >= MEMO_ENTRIES {
                m.remove(0);
            }
            m.push((key, text, table.clone()));
        }
    }
    Ok(table)
}

/// Tables [`read_csv`] parsed lately: (path, rows skipped), the file's
/// text, the table. Small files only, a few of them.
type Parsed = std::sync::Mutex<Vec<((std::path::PathBuf, usize), String, Table)>>;
static PARSED: std::sync::OnceLock<Parsed> = std::sync::OnceLock::new();
const MEMO_ENTRIES: usize = 8;
const MEMO_MAX_BYTES: usize = 1 << 20;

pub fn parse_csv(text: &str, origin: &str, skip_rows: usize) -> Result<Table> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(text.as_bytes());
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| csv_error(origin, e))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    if headers.is_empty() || headers.iter().all(String::is_empty) {
        return Err(Error::input(format!("{origin}:1: empty header line")));
    }
    for (i, h) in headers.iter().enumerate() {
        if h.is_empty() {
            return Err(Error::input(format!(
                "{origin}:1: column {} has an empty name",
                i + 1
            )));
        }
        if headers[..i].contains(h) {
            return Err(Error::input(format!(
                "{origin}:1: column name `{h}` appears twice"
            )));
        }
    }
    // Most files hold numbers only: a first pass keeps the numbers alone.
    // At the first cell that is not a number it gives up, and the second
    // pass reads the file again keeping every cell's text. Both passes
    // treat every cell as the other does up to there, so an error is the
    // one the second pass alone would give.
    let ncol = headers.len();
    if let Some((numbers, lines)) = numbers_only(&mut reader, origin, &headers, skip_rows)? {
        let mut table = Table::new(origin);
        for (name, v) in headers.iter().zip(numbers) {
            table.push(Column {
                quantity: name.clone(),
                dim: crate::units::Dim::None,
                data: ColumnData::Real(v.into()),
            });
        }
        table.row_lines = Some(lines);
        return Ok(table);
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(text.as_bytes());
    // Numbers are parsed as the records stream by; the raw bytes of every
    // cell are kept in one arena so that a column that turns out to hold
    // text keeps its cells verbatim (no per-cell allocation).
    let mut numeric = vec![true; ncol];
    let mut numbers: Vec<Vec<f64>> = vec![Vec::new(); ncol];
    let mut arena: Vec<u8> = Vec::new();
    let mut spans: Vec<(u32, u32)> = Vec::new();
    let mut lines = Vec::new();
    let mut rec = csv::ByteRecord::new();
    let mut k = 0usize;
    loop {
        match reader.read_byte_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(csv_error(origin, e)),
        }
        let blank = rec.iter().all(|v| trim_bytes(v).is_empty());
        let Some(line) = data_line(&mut k, skip_rows, blank, rec.position()) else {
            continue;
        };
        lines.push(line);
        for (c, v) in rec.iter().enumerate() {
            let v = trim_bytes(v);
            let start = arena.len() as u32;
            arena.extend_from_slice(v);
            spans.push((start, arena.len() as u32));
            if numeric[c] {
                match std::str::from_utf8(v).ok().and_then(|t| parse_f64(t).ok()) {
                    Some(x) if x.is_finite() => numbers[c].push(x),
                    Some(_) => return Err(not_finite(origin, line, c, &headers[c], v)),
                    None => numeric[c] = false,
                }
            }
        }
    }
    let rows = lines.len();
    let mut table = Table::new(origin);
    for (c, name) in headers.iter().enumerate() {
        let data = if numeric[c] {
            ColumnData::Real(std::mem::take(&mut numbers[c]).into())
        } else {
            let mut col = crate::table::LabelsBuilder::with_capacity(rows);
            for r in 0..rows {
                let (a, b) = spans[r * ncol + c];
                let text = std::str::from_utf8(&arena[a as usize..b as usize]).map_err(|_| {
                    Error::input(format!("{origin}:{}:{}: not UTF-8 text", lines[r], c + 1))
                })?;
                col.push(text);
            }
            ColumnData::Text(col.finish())
        };
        table.push(Column {
            quantity: name.clone(),
            dim: crate::units::Dim::None,
            data,
        });
    }
    table.row_lines = Some(lines);
    Ok(table)
}

/// The first pass of [`parse_csv`]: every column's numbers and the rows'
/// lines, or None at the first cell that is not a number. Records are
/// read as text (checked as UTF-8 once per record, not per cell).
#[allow(clippy::type_complexity)]
fn numbers_only(
    reader: &mut csv::Reader<&[u8]>,
    origin: &str,
    headers: &[String],
    skip_rows: usize,
) -> Result<Option<(Vec<Vec<f64>>, Vec<usize>)>> {
    let ncol = headers.len();
    let mut numbers: Vec<Vec<f64>> = vec![Vec::new(); ncol];
    let mut lines = Vec::new();
    let mut rec = csv::StringRecord::new();
    let mut k = 0usize;
    loop {
        match reader.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            // Not UTF-8 cannot happen (the text is a str); any error is
            // reported by the second pass, which reads bytes as before.
            Err(_) => return Ok(None),
        }
        let blank = rec.iter().all(|v| trim(v).is_empty());
        let Some(line) = data_line(&mut k, skip_rows, blank, rec.position()) else {
            continue;
        };
        lines.push(line);
        for (c, v) in rec.iter().enumerate() {
            let v = trim(v);
            match parse_f64(v) {
                Ok(x) if x.is_finite() => numbers[c].push(x),
                Ok(_) => return Err(not_finite(origin, line, c, &headers[c], v.as_bytes())),
                Err(_) => return Ok(None),
            }
        }
    }
    Ok(Some((numbers, lines)))
}

/// `s.parse::<f64>()`, with the common short decimals (at most 19
/// significant digits, a mantissa below 2^53, a power of ten within 10^±22)
/// computed as one exact integer times or over an exact power of ten:
/// one rounding, so the correctly rounded value, the bits std gives
/// (Clinger's fast path, the one std tries first). Anything else, and
/// every error, is std's.
pub fn parse_f64(s: &str) -> std::result::Result<f64, std::num::ParseFloatError> {
    const POW10: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    let b = s.as_bytes();
    let mut i = 0;
    let neg = match b.first() {
        Some(b'-') => {
            i = 1;
            true
        }
        Some(b'+') => {
            i = 1;
            false
        }
        _ => false,
    };
    let (mut m, mut digits, mut any) = (0u64, 0u32, false);
    let mut exp10: i64 = 0;
    while let Some(&c) = b.get(i).filter(|c| c.is_ascii_digit()) {
        if m != 0 || c != b'0' {
            if digits == 19 {
                return s.parse();
            }
            m = m * 10 + u64::from(c - b'0');
            digits += 1;
        }
        any = true;
        i += 1;
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        while let Some(&c) = b.get(i).filter(|c| c.is_ascii_digit()) {
            if m != 0 || c != b'0' {
                if digits == 19 {
                    return s.parse();
                }
                m = m * 10 + u64::from(c - b'0');
                digits += 1;
            }
            exp10 -= 1;
            any = true;
            i += 1;
        }
    }
    if !any {
        return s.parse();
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        let eneg = match b.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let (mut e, mut n) = (0i64, 0);
        while let Some(&c) = b.get(i).filter(|c| c.is_ascii_digit()) {
            e = e * 10 + i64::from(c - b'0');
            n += 1;
            i += 1;
            if n > 4 {
                return s.parse();
            }
        }
        if n == 0 {
            return s.parse();
        }
        exp10 += if eneg { -e } else { e };
    }
    if i != b.len() || m >= 1 << 53 || !(-22..=22).contains(&exp10) {
        return s.parse();
    }
    let x = m as f64;
    let x = if exp10 >= 0 {
        x * POW10[exp10 as usize]
    } else {
        x / POW10[(-exp10) as usize]
    };
    Ok(if neg { -x } else { x })
}

fn not_finite(origin: &str, line: usize, c: usize, header: &str, v: &[u8]) -> Error {
    Error::input(format!(
        "{origin}:{line}:{}: column `{header}`: expected a finite number, found `{}`",
        c + 1,
        String::from_utf8_lossy(v)
    ))
}

fn trim(v: &str) -> &str {
    v.trim_matches(|c: char| c.is_ascii_whitespace())
}

/// ASCII whitespace trimmed from both ends (cheaper than csv's Trim::All,
/// which rebuilds every record).
fn trim_bytes(v: &[u8]) -> &[u8] {
    let start = v
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(v.len());
    let end = v
        .iter()
        .rposition(|b| !b.is_ascii_whitespace())
        .map_or(start, |e| e + 1);
    &v[start..end.max(start)]
}

fn csv_error(origin: &str, e: csv::Error) -> Error {
    let at = e
        .position()
        .map(|p| format!(":{}", p.line()))
        .unwrap_or_default();
    let msg = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("expected {expected_len} fields as in the header, found {len}"),
        _ => e.to_string(),
    };
    Error::input(format!("{origin}{at}: {msg}"))
}

/// Interpret header names with unit suffixes (`altitude_ft`, `speed_kt`,
/// `temperature_degc`; [`crate::units::all_units`]) and convert those
/// columns to SI. Names without a known suffix stay dimensionless: a
/// module that needs `x_m` then reports the column missing and names any
/// column whose suffix is not a known unit.
pub fn interpret_units(mut table: Table) -> Table {
    for col in &mut table.columns {
        if col.dim != crate::units::Dim::None {
            continue;
        }
        let (q, unit) = split_column_unit(&col.quantity);
        let Some(unit) = unit else {
            continue;
        };
        if let ColumnData::Real(v) = &mut col.data {
            if unit.scale != 1.0 || unit.offset != 0.0 {
                v.make_mut().iter_mut().for_each(|x| *x = unit.to_si(*x));
            }
        }
        col.quantity = q;
        col.dim = unit.dim;
    }
    table
}

/// The number format of every output (defined beside [`Table`], which
/// needs it for text columns, so that `table` does not depend on `csvio`).
pub use crate::table::format_number;

/// Round to `digits` significant digits, then format shortest.
pub fn format_number_digits(x: f64, digits: Option<usize>) -> String {
    match digits {
        Some(d) if d > 0 && x != 0.0 => {
            let s = format!("{:.*e}", d - 1, x);
            format_number(s.parse::<f64>().unwrap_or(x))
        }
        _ => format_number(x),
    }
}

/// The CSV text of a table in `system` units. Fails on a non-finite value
/// (naming the column and row) so that NaN never reaches a file.
pub fn to_csv_string(table: &Table, system: UnitSystem, digits: Option<usize>) -> Result<String> {
    table.validate()?;
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    let names: Vec<String> = table.columns.iter().map(|c| c.name_in(system)).collect();
    w.write_record(&names)
        .map_err(|e| Error::run(e.to_string()))?;
    let factors: Vec<f64> = table
        .columns
        .iter()
        .map(|c| c.dim.to_si_factor(system))
        .collect();
    let mut row = Vec::with_capacity(names.len());
    for r in 0..table.rows() {
        row.clear();
        for (c, f) in table.columns.iter().zip(&factors) {
            row.push(match &c.data {
                ColumnData::Real(v) => {
                    let x = if *f == 1.0 { v[r] } else { v[r] / f };
                    format_number_digits(x, digits)
                }
                ColumnData::Text(v) => v[r].to_string(),
            });
        }
        w.write_record(&row)
            .map_err(|e| Error::run(e.to_string()))?;
    }
    let bytes = w.into_inner().map_err(|e| Error::run(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| Error::run(e.to_string()))
}

/// Write bytes to `path` through a temporary file in the same folder and a
/// rename, so that a reader never sees a half-written file under `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, bytes)
        .map_err(|e| Error::run(format!("{}: cannot write: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::run(format!("{}: cannot rename into place: {e}", path.display()))
    })
}

/// The line of the k-th record (counted in `k`) when it is a data row:
/// not one of the first `skip_rows` records and not blank.
fn data_line(
    k: &mut usize,
    skip_rows: usize,
    blank: bool,
    position: Option<&csv::Position>,
) -> Option<usize> {
    *k += 1;
    if *k <= skip_rows || blank {
        return None;
    }
    Some(position.map_or(0, |p| p.line() as usize))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::Dim;

    #[test]
    fn numbers_round_trip() {
        for x in [288.15, 1.0e-5, 1.7894e-5, 101325.0, -3.5, 1e20, 0.1 + 0.2] {
            let s = format_number(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
        }
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(288.15), "288.15");
        assert_eq!(format_number_digits(288.1500001, Some(6)), "288.15");
    }

    #[test]
    fn reads_with_locations() {
        let t = parse_csv("\u{feff}a_m, b\n1, x\n2 ,y\n", "f.csv", 0).unwrap();
        assert_eq!(t.rows(), 2);
        let t = interpret_units(t);
        assert_eq!(t.real("a_m").unwrap(), &[1.0, 2.0]);
        assert_eq!(t.text("b").unwrap(), vec!["x", "y"]);
        let e = parse_csv("a,b\n1,2\n3\n", "f.csv", 0).unwrap_err();
        assert!(e.message.contains("f.csv:3"), "{}", e.message);
        let e = parse_csv("a,b\n1,2\n3,nan\n", "f.csv", 0).unwrap_err();
        assert!(e.message.contains("f.csv:3:2"), "{}", e.message);
        let t = parse_csv("a\n1\n2x\n", "f.csv", 0).unwrap();
        let e = t.real("a").unwrap_err();
        assert!(e.message.contains("line 3"), "{}", e.message);
    }

    #[test]
    fn a_column_that_turns_to_text_late_keeps_its_cells_verbatim() {
        // Numbers first, text on the last row: the cells as written.
        let t = parse_csv("a,b\n1.50, 2\n 3e0 ,4\n\n x ,5\n", "f.csv", 0).unwrap();
        assert_eq!(t.text("a").unwrap(), vec!["1.50", "3e0", "x"]);
        assert_eq!(t.real("b").unwrap(), &[2.0, 4.0, 5.0]);
        // Lines as csv counts them (a blank line is not counted), the same
        // in both passes.
        let numbers = parse_csv("b\n 2\n4\n\n5\n", "f.csv", 0).unwrap();
        assert_eq!(t.row_lines, numbers.row_lines);
        // A non-finite number before the text is refused where it is; one
        // in a column already text is text.
        let e = parse_csv("a,b\n1,inf\nx,2\n", "f.csv", 0).unwrap_err();
        assert!(e.message.contains("f.csv:2:2"), "{}", e.message);
        let t = parse_csv("a,b\nx,1\ninf,2\n", "f.csv", 0).unwrap();
        assert_eq!(t.text("a").unwrap(), vec!["x", "inf"]);
        // Skipped rows are skipped by both passes.
        let t = parse_csv("a\nunits\n1\n2\n", "f.csv", 1).unwrap();
        assert_eq!(t.real("a").unwrap(), &[1.0, 2.0]);
        assert_eq!(t.row_lines, Some(vec![3, 4]));
    }

    #[test]
    fn numbers_parse_to_the_bits_std_gives() {
        let same = |s: &str| match (parse_f64(s), s.parse::<f64>()) {
            (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{s}"),
            (Err(_), Err(_)) => {}
            (a, b) => panic!("{s}: {a:?} against std's {b:?}"),
        };
        for s in [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.000",
            "1",
            "-1",
            "+1.5",
            "1.",
            ".5",
            "-.5",
            ".",
            "-",
            "+",
            "",
            "e5",
            "1e",
            "1e+",
            "1e-",
            "1e5",
            "1E5",
            "1e-5",
            "1.5e+3",
            "2.5E-22",
            "3e22",
            "3e23",
            "1e-23",
            "9007199254740991",
            "9007199254740993",
            "12345678901234567890",
            "0.1",
            "0.2",
            "0.3",
            "123.456",
            "101325",
            "288.15",
            "1.7894e-5",
            "00012.5000",
            "1_0",
            "0x10",
            "inf",
            "-inf",
            "NaN",
            "1e99999",
            "1,5",
            " 1",
            "1 ",
            "1e0000005",
            "4.9406564584124654e-324",
            "1.7976931348623157e308",
            "0.000000000000000000000001",
        ] {
            same(s);
        }
        // Every printed form of many values (shortest, fixed, exponent),
        // and decimals of every length from a simple generator.
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        for _ in 0..20000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                same(&format!("{v}"));
                same(&format!("{v:e}"));
            }
            let digits = (x % 20) as usize + 1;
            let m = format!("{}", x >> 3);
            let m = &m[..digits.min(m.len())];
            let point = (x >> 40) as usize % (m.len() + 1);
            let e = (x >> 50) as i64 % 30 - 15;
            same(&format!("{}.{}", &m[..point], &m[point..]));
            same(&format!("-{}.{}e{e}", &m[..point], &m[point..]));
            same(&format!("{m}E{e}"));
        }
    }

    #[test]
    fn a_file_read_again_is_the_same_table_until_it_changes() {
        let dir = std::env::temp_dir().join(format!("anopp-csvio-memo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("t.csv");
        std::fs::write(&f, "a,b\n1,2\n3,4\n").unwrap();
        let first = read_csv(&f, 0).unwrap();
        assert_eq!(read_csv(&f, 0).unwrap(), first);
        assert_eq!(read_csv(&f, 1).unwrap().real("a").unwrap(), &[3.0]);
        std::fs::write(&f, "a,b\n5,6\n").unwrap();
        assert_eq!(read_csv(&f, 0).unwrap().real("a").unwrap(), &[5.0]);
        std::fs::write(&f, "a,b\n5,nan\n").unwrap();
        assert!(read_csv(&f, 0).unwrap_err().message.contains("t.csv:2:2"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_file_that_is_not_utf8_names_line_and_column() {
        let dir = std::env::temp_dir().join(format!("anopp-csvio-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("latin1.csv");
        std::fs::write(&f, b"a,b\n1,caf\xe9\n").unwrap();
        let e = read_csv(&f, 0).unwrap_err();
        assert!(
            e.message.contains("latin1.csv:2:6") && e.message.contains("0xe9"),
            "{}",
            e.message
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn us_columns_convert() {
        let t = interpret_units(parse_csv("h_ft\n1000\n", "f", 0).unwrap());
        assert!((t.real("h_m").unwrap()[0] - 304.8).abs() < 1e-12);
        let s = to_csv_string(&t, UnitSystem::Us, None).unwrap();
        assert_eq!(s, "h_ft\n1000\n");
    }

    #[test]
    fn refuses_non_finite() {
        let t = Table::new("t").with(Column::real("x", Dim::Length, vec![1.0, f64::NAN]));
        let e = to_csv_string(&t, UnitSystem::Si, None).unwrap_err();
        assert!(e.message.contains("x_m") && e.message.contains("row 2"));
    }
}
