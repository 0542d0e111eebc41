//! ABS as a deck module (manual 3.1): the `absorption` table by altitude
//! and band, from the atmosphere table or from a user-supplied table.
//!
//! Output `absorption`: `altitude_m, band_hz, frequency_hz, alpha_db_per_m,
//! alpha_local_db_per_m` (+ the four eq (2) components of the local value
//! with `components = true`). `band_hz` is the nominal label, `frequency_hz`
//! the exact centre 10^(n/10); `alpha_db_per_m` is the eq (15) average from
//! the ground (first row of the atmosphere) to the row's altitude, the
//! value propagation uses; `alpha_local_db_per_m` the point value.
//! ARP 866A is defined on the nominal band frequencies (and its own f0
//! above 4 kHz), so that method evaluates there; the other two at the exact
//! centre.
//!
//! A user table (`file`) in the layout of ANOPP's STCA absorption file
//! (first column altitude, one column per band with the frequency in the
//! header, e.g. `f50`; an optional first data row repeating the
//! frequencies) replaces the computation; its values are taken as the
//! ground-to-altitude averages, and the local value is recovered as
//! d((H − H₁)ᾱ)/dH by differences (one-sided at the ends, ᾱ below ground).

use anopp_core::bands::{band_range, Band};
use anopp_core::csvio::read_csv;
use anopp_core::module::{
    Context, Module, ModuleInfo, ParamDefault, ParamKind, ParamSpec, Params, Severity, TableSlot,
};
use anopp_core::schema::{self, real_column};
use anopp_core::table::{Column, ColumnData, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

use crate::absorption::{absorption_components, path_average, AbsorptionMethod};

pub struct Abs;

const METHODS: &[&str] = &["ansi-s1.26-1978", "iso-9613-1", "sae-arp-866a"];

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "method",
        ParamKind::Choice(METHODS),
        ParamDefault::Text("ansi-s1.26-1978"),
        "absorption model: the manual's ANSI S1.26-1978, ISO 9613-1:1993, or SAE ARP 866A",
    ),
    ParamSpec::new(
        "band_lower",
        ParamKind::Real(Dim::Frequency),
        ParamDefault::Real(50.0),
        "lowest 1/3-octave band (nominal)",
    )
    .range(10.0, 20000.0, Severity::Error),
    ParamSpec::new(
        "band_upper",
        ParamKind::Real(Dim::Frequency),
        ParamDefault::Real(10000.0),
        "highest 1/3-octave band (nominal)",
    )
    .range(10.0, 20000.0, Severity::Error),
    ParamSpec::new(
        "bands",
        ParamKind::RealList(Dim::Frequency),
        ParamDefault::Optional,
        "explicit list of 1/3-octave bands (nominal labels), instead of band_lower/band_upper",
    )
    .range(10.0, 20000.0, Severity::Error),
    ParamSpec::new(
        "components",
        ParamKind::Bool,
        ParamDefault::Bool(false),
        "add the four eq (2) components of the local coefficient as columns",
    ),
    ParamSpec::new(
        "file",
        ParamKind::Text,
        ParamDefault::Optional,
        "user absorption table (dB/m by altitude and band, ANOPP STCA layout) instead of computing",
    ),
    ParamSpec::new(
        "file_altitude_unit",
        ParamKind::Choice(&["m", "ft"]),
        ParamDefault::Text("m"),
        "unit of the altitude column of `file`",
    ),
    ParamSpec::new(
        "ground_altitude",
        ParamKind::Real(Dim::Length),
        ParamDefault::Real(0.0),
        "ground altitude of the averages in `file` (computed tables use the atmosphere's ground)",
    ),
];

const INPUTS: &[TableSlot] = &[TableSlot::optional(
    "atmosphere",
    "atmosphere",
    "ATM output (needed unless `file` is given)",
)];
const OUTPUTS: &[TableSlot] = &[TableSlot::required(
    "absorption",
    "absorption",
    "altitude_m, band_hz, frequency_hz, alpha_db_per_m (ground-to-altitude average, eq 15), alpha_local_db_per_m",
)];

fn bands_from_params(p: &Params) -> Result<Vec<Band>> {
    if let Some(list) = p.real_list("bands")? {
        let mut out: Vec<Band> = Vec::new();
        for &f in list {
            let b = Band::from_hz(f).ok_or_else(|| {
                Error::input(format!(
                    "{}: {f} Hz is not a 1/3-octave band",
                    p.where_("bands")
                ))
            })?;
            if out.iter().any(|o| o.n == b.n) {
                return Err(Error::input(format!(
                    "{}: band {f} Hz appears twice",
                    p.where_("bands")
                )));
            }
            out.push(b);
        }
        out.sort_by_key(|b| b.n);
        return Ok(out);
    }
    let (lo, hi) = (p.real("band_lower")?, p.real("band_upper")?);
    let bad =
        |k: &str, f: f64| Error::input(format!("{}: {f} Hz is not a 1/3-octave band", p.where_(k)));
    let lo_b = Band::from_hz(lo).ok_or_else(|| bad("band_lower", lo))?;
    let hi_b = Band::from_hz(hi).ok_or_else(|| bad("band_upper", hi))?;
    if hi_b.n < lo_b.n {
        return Err(Error::input(format!(
            "{}: band_upper is below band_lower",
            p.where_("band_upper")
        )));
    }
    band_range(lo_b.nominal_hz, hi_b.nominal_hz).ok_or_else(|| bad("band_lower", lo))
}

fn method_of(p: &Params) -> Result<AbsorptionMethod> {
    let name = p.text("method")?;
    AbsorptionMethod::from_name(name)
        .ok_or_else(|| Error::input(format!("{}: unknown method {name}", p.where_("method"))))
}

/// The computed absorption table for `atm` (manual 3.1 eqs 2–15).
pub fn absorption_table(
    atm: &Atmosphere,
    bands: &[Band],
    method: AbsorptionMethod,
    components: bool,
) -> Result<Table> {
    let n_alt = atm.altitude_m.len();
    let mut per_band_local: Vec<Vec<f64>> = Vec::with_capacity(bands.len());
    let mut comps: Vec<Vec<[f64; 4]>> = Vec::with_capacity(bands.len());
    for b in bands {
        let f = if method == AbsorptionMethod::SaeArp866a {
            b.nominal_hz
        } else {
            b.centre_hz
        };
        let mut local = Vec::with_capacity(n_alt);
        let mut c4 = Vec::with_capacity(n_alt);
        for j in 0..n_alt {
            let c = absorption_components(
                method,
                f,
                atm.temperature_k[j],
                atm.pressure_pa[j],
                atm.humidity_pct_mole[j],
            )
            .map_err(|e| {
                Error::input(format!(
                    "ABS at {} m, {} Hz: {e}",
                    atm.altitude_m[j], b.nominal_hz
                ))
            })?;
            local.push(c.total());
            c4.push([c.classical, c.rotational, c.oxygen, c.nitrogen]);
        }
        per_band_local.push(local);
        comps.push(c4);
    }
    let averages: Vec<Vec<f64>> = per_band_local
        .iter()
        .map(|l| {
            path_average(&atm.altitude_m, l).map_err(|e| Error::run(format!("ABS average: {e}")))
        })
        .collect::<Result<_>>()?;
    let mut t = rows_by_altitude(
        "",
        &atm.altitude_m,
        bands,
        |k, j| averages[k][j],
        |k, j| per_band_local[k][j],
    );
    if components {
        let component = |i: usize| -> Vec<f64> {
            (0..n_alt)
                .flat_map(|j| comps.iter().map(move |c| c[j][i]))
                .collect()
        };
        let names = [
            "alpha_classical",
            "alpha_rotational",
            "alpha_oxygen",
            "alpha_nitrogen",
        ];
        for (i, name) in names.into_iter().enumerate() {
            t.push(Column::real(name, Dim::AbsorptionRate, component(i)));
        }
    }
    Ok(t)
}

/// The absorption table's rows, by altitude then band: `altitude_m,
/// band_hz, frequency_hz` and the path-average and local coefficients of
/// band `k` at altitude `j`.
fn rows_by_altitude(
    origin: &str,
    alt: &[f64],
    bands: &[Band],
    average: impl Fn(usize, usize) -> f64,
    local: impl Fn(usize, usize) -> f64,
) -> Table {
    let cells = |f: &dyn Fn(usize, usize) -> f64| -> Vec<f64> {
        (0..alt.len())
            .flat_map(|j| (0..bands.len()).map(move |k| f(k, j)))
            .collect()
    };
    Table::new(origin)
        .with(real_column(
            schema::ALTITUDE_M,
            Dim::Length,
            cells(&|_, j| alt[j]),
        ))
        .with(real_column(
            schema::BAND_HZ,
            Dim::Frequency,
            cells(&|k, _| bands[k].nominal_hz),
        ))
        .with(real_column(
            schema::FREQUENCY_HZ,
            Dim::Frequency,
            cells(&|k, _| bands[k].centre_hz),
        ))
        .with(real_column(
            schema::ALPHA_DB_PER_M,
            Dim::AbsorptionRate,
            cells(&average),
        ))
        .with(real_column(
            schema::ALPHA_LOCAL_DB_PER_M,
            Dim::AbsorptionRate,
            cells(&local),
        ))
}

/// Read a user absorption table in ANOPP's wide layout (see module docs).
pub fn user_absorption_table(
    path: &std::path::Path,
    altitude_factor: f64,
    ground_m: f64,
    warnings: &mut Vec<String>,
) -> Result<Table> {
    let raw = read_csv(path, 0)?;
    let origin = path.display().to_string();
    if raw.columns.len() < 2 {
        return Err(Error::input(format!(
            "{origin}: expected an altitude column and one column per band"
        )));
    }
    let mut bands: Vec<(usize, Band)> = Vec::new();
    let mut header_freqs = Vec::new();
    for (i, c) in raw.columns.iter().enumerate().skip(1) {
        let digits: String = c
            .quantity
            .trim_start_matches(|ch: char| !ch.is_ascii_digit())
            .to_string();
        let f: f64 = digits.parse().map_err(|_| {
            Error::input(format!(
                "{origin}:1: column {} header `{}`: expected a band frequency",
                i + 1,
                c.quantity
            ))
        })?;
        header_freqs.push(f);
        match Band::from_hz(f) {
            Some(b) => bands.push((i, b)),
            None => warnings.push(format!(
                "{origin}: column `{}` ({f} Hz) is not a 1/3-octave band; ignored",
                c.quantity
            )),
        }
    }
    let col = |i: usize| -> Result<&[f64]> {
        match &raw.columns[i].data {
            ColumnData::Real(v) => Ok(v),
            ColumnData::Text(_) => raw.real(&raw.columns[i].quantity),
        }
    };
    let alt_raw = col(0)?;
    // Skip a first row that repeats the header frequencies.
    let first = usize::from(
        raw.rows() > 0
            && (1..raw.columns.len()).all(|i| {
                col(i)
                    .map(|v| (v[0] - header_freqs[i - 1]).abs() < 1e-9)
                    .unwrap_or(false)
            }),
    );
    let alt: Vec<f64> = alt_raw[first..]
        .iter()
        .map(|h| h * altitude_factor)
        .collect();
    if alt.is_empty() || alt.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(Error::input(format!(
            "{origin}: altitudes must increase strictly down the first column"
        )));
    }
    let per_band: Vec<(Band, Vec<f64>)> = bands
        .iter()
        .map(|(i, b)| Ok((*b, col(*i)?[first..].to_vec())))
        .collect::<Result<_>>()?;
    for (b, v) in &per_band {
        if let Some(r) = v.iter().position(|x| *x < 0.0) {
            return Err(Error::input(format!(
                "{origin}: {}: negative absorption {} at {} Hz",
                raw.row_label(r + first),
                v[r],
                b.nominal_hz
            )));
        }
    }
    // F(H) = (H − H1) ᾱ(H): the integral of α from the ground; α = dF/dH.
    let locals: Vec<Vec<f64>> = per_band
        .iter()
        .map(|(_, v)| {
            let f: Vec<f64> = alt.iter().zip(v).map(|(h, a)| (h - ground_m) * a).collect();
            (0..alt.len())
                .map(|j| {
                    if alt.len() == 1 || alt[j] < ground_m {
                        return v[j];
                    }
                    let (a, b) = if j == 0 {
                        (0, 1)
                    } else if j == alt.len() - 1 {
                        (j - 1, j)
                    } else {
                        (j - 1, j + 1)
                    };
                    ((f[b] - f[a]) / (alt[b] - alt[a])).max(0.0)
                })
                .collect()
        })
        .collect();
    let bands: Vec<Band> = per_band.iter().map(|(b, _)| *b).collect();
    Ok(rows_by_altitude(
        &origin,
        &alt,
        &bands,
        |k, j| per_band[k].1[j],
        |k, j| locals[k][j],
    ))
}

impl Module for Abs {
    fn info(&self) -> &'static ModuleInfo {
        &ModuleInfo {
            code: "ABS",
            title: "Atmospheric Absorption Module",
            section: "3.1",
            summary: "Absorption coefficient by altitude and 1/3-octave band from the atmosphere table: the point \
             value (eq 2: classical, rotational, O2 and N2 vibrational relaxation) and its average from the \
             ground to each altitude (eq 15), which propagation uses. Methods: ansi-s1.26-1978 (the \
             manual's equations, default), iso-9613-1 (ISO 9613-1:1993 = ANSI S1.26-1995), sae-arp-866a \
             (SAE ARP 866A, the method of ANOPP's STCA tables). A user table (`file`) can replace the \
             computation.",
            params: PARAMS,
            inputs: INPUTS,
            outputs: OUTPUTS,
        }
    }
    fn check(&self, p: &Params) -> Result<Vec<String>> {
        bands_from_params(p)?;
        Ok(Vec::new())
    }
    /// With `file`, the user's absorption table is read at check time as
    /// run reads it (issue 11: `check` opens every input file), and is
    /// the table later modules' checks see.
    fn table_at_check(
        &self,
        p: &Params,
        deck_dir: &std::path::Path,
        _units: anopp_core::UnitSystem,
    ) -> Result<Option<Table>> {
        let Some(file) = p.opt_text("file")? else {
            return Ok(None);
        };
        let factor = if p.text("file_altitude_unit")? == "ft" {
            0.3048
        } else {
            1.0
        };
        let path = std::path::Path::new(file);
        let path = if path.is_absolute() {
            path.to_path_buf()
        } else {
            deck_dir.join(path)
        };
        let mut w = Vec::new();
        user_absorption_table(&path, factor, p.real("ground_altitude")?, &mut w)
            .map(Some)
            .map_err(|e| e.context(p.where_("file")))
    }
    /// A LOADed atmosphere, read as run reads it (unless a `file` is used
    /// instead).
    fn check_input(&self, role: &str, t: &Table, p: &Params) -> Result<()> {
        if role == "atmosphere" && p.opt_text("file")?.is_none() {
            Atmosphere::from_table(t)?;
        }
        Ok(())
    }
    fn run(&self, ctx: &mut Context) -> Result<()> {
        let p = ctx.params;
        let table = if let Some(file) = p.opt_text("file")? {
            let factor = if p.text("file_altitude_unit")? == "ft" {
                0.3048
            } else {
                1.0
            };
            let mut w = Vec::new();
            let t =
                user_absorption_table(&ctx.path(file), factor, p.real("ground_altitude")?, &mut w)
                    .map_err(|e| e.context(p.where_("file")))?;
            for x in w {
                ctx.warn(x);
            }
            t
        } else {
            let atm_table = ctx.try_input("atmosphere")?.ok_or_else(|| {
                Error::input(format!(
                    "{}: ABS needs the `atmosphere` table (run ATM first or LOAD one) or a `file`",
                    ctx.label
                ))
            })?;
            let atm = Atmosphere::from_table(atm_table)?;
            absorption_table(
                &atm,
                &bands_from_params(p)?,
                method_of(p)?,
                p.bool("components")?,
            )?
        };
        ctx.output("absorption", table)
    }
}
