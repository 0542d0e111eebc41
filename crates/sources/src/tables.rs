//! The method tables of `data/` (see `data/README.md` for provenance and
//! licence), parsed once into [`Grid`]s for the lookups of
//! `anopp_core::grid` (multilinear, held at the edges outside).

use anopp_core::{Column, Dim, Grid, Table};

/// Parse a long-form table compiled into the crate. The data are fixed and
/// tested, so a failure here is a build defect, not an input error.
pub(crate) fn grid(text: &str, origin: &str, axes: &[&str], value: &str) -> Grid {
    let table = plain_csv(text, origin);
    Grid::from_long(&table, axes, value)
        .unwrap_or_else(|e| panic!("built-in table {origin}: {}", e.message))
}

/// The built-in tables are plain numeric CSV (a header, then numbers
/// separated by commas): read directly, the table `parse_csv` gives them as
/// (the same numbers by the reader's own `csvio::parse_f64`, std's bits;
/// tested below), without its
/// general reader: the 8.4 spectral function has 7,920 rows and is read at
/// every run. A cell equal to the one above it (the axis columns of a long
/// table mostly are) takes its number without parsing it again.
fn plain_csv(text: &str, origin: &str) -> Table {
    let bad = |line: usize, what: &str| -> ! {
        panic!("built-in table {origin}:{line}: {what}");
    };
    let (header, body) = text.split_once('\n').unwrap_or((text, ""));
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let ncol = names.len();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); ncol];
    let mut above: Vec<&[u8]> = vec![&[]; ncol];
    let bytes = body.as_bytes();
    let (mut c, mut start, mut line) = (0usize, 0usize, 2usize);
    for i in 0..=bytes.len() {
        let b = bytes.get(i).copied().unwrap_or(b'\n');
        if b != b',' && b != b'\n' {
            continue;
        }
        let cell = bytes[start..i].trim_ascii();
        start = i + 1;
        if b == b'\n' && c == 0 && cell.is_empty() {
            line += 1;
            continue;
        }
        let Some(col) = cols.get_mut(c) else {
            bad(line, "more cells than columns")
        };
        let x = match col.last() {
            Some(&x) if above[c] == cell => x,
            _ => match std::str::from_utf8(cell).map(anopp_core::csvio::parse_f64) {
                Ok(Ok(x)) if x.is_finite() => x,
                _ => bad(line, "expected a finite number"),
            },
        };
        col.push(x);
        above[c] = cell;
        c += 1;
        if b == b'\n' {
            if c != ncol {
                bad(line, "fewer cells than columns");
            }
            c = 0;
            line += 1;
        }
    }
    let mut table = Table::new(origin);
    for (name, col) in names.iter().zip(cols) {
        table.push(Column::real(name, Dim::None, col));
    }
    table
}

/// [`grid`] of the file `data/<file>`, compiled into the crate.
macro_rules! data_grid {
    ($file:literal, $axes:expr, $value:literal $(,)?) => {
        $crate::tables::grid(
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/data/", $file)),
            $file,
            $axes,
            $value,
        )
    };
}
pub(crate) use data_grid;

/// Whether `x` lies outside the range of axis `k` of `g`.
pub(crate) fn outside(g: &Grid, k: usize, x: f64) -> bool {
    anopp_core::grid::outside_range(&g.axes[k], x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use anopp_core::csvio::parse_csv;

    /// Every built-in table read directly gives the grid of the general
    /// CSV reader, bit for bit.
    #[test]
    fn plain_reading_gives_the_general_readers_grids() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data");
        let mut seen = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().and_then(|e| e.to_str()) != Some("csv") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let general = parse_csv(&text, "t", 0).unwrap();
            let plain = plain_csv(&text, "t");
            assert_eq!(plain.rows(), general.rows(), "{path:?}");
            let names: Vec<String> = general.columns.iter().map(|c| c.name()).collect();
            for name in &names {
                let (a, b) = (plain.real(name).unwrap(), general.real(name).unwrap());
                assert!(
                    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{path:?} {name}"
                );
            }
            let (axes, value) = names.split_at(names.len() - 1);
            let axes: Vec<&str> = axes.iter().map(String::as_str).collect();
            assert_eq!(
                Grid::from_long(&plain, &axes, &value[0]).unwrap(),
                Grid::from_long(&general, &axes, &value[0]).unwrap(),
                "{path:?}"
            );
            seen += 1;
        }
        assert!(seen >= 10);
    }
}
