//! Footprint module FPT: the received-noise chain of GEO (2.2), PRO (5.1),
//! LEV (6.1) and EFF (6.2) on a grid of observers, keeping only the
//! per-observer metrics, so that memory does not grow with spectra.
//!
//! # Observers
//! - rectangular grid: `x_min, x_max, x_points, y_min, y_max, y_points`
//!   (deck length units), all at `height` (default 1.2 m); names
//!   `x{i}_y{j}` from the indices;
//! - polar grid: `centre_x, centre_y, radii = [...], angles = [...]`
//!   (degrees from the +x axis towards +y); names `r{i}_a{j}`;
//! - or an `observers` input table (`observer, x_m, y_m, height_m`).
//!
//! # Symmetry (`symmetry = "auto"`, default)
//! When the flight path has no lateral motion (y, ψ and φ zero throughout,
//! body and wind) the noise at (x, −y) equals that at (x, y): an observer
//! whose mirror image is also in the grid is computed once and copied
//! (`mirrored = true` on the copy), and a one-sided grid (y ≥ 0) has its
//! contours and areas computed on the field mirrored about the track (the
//! `contour_areas` table says `two-sided`). `symmetry = "none"` computes
//! every observer.
//!
//! # Per observer
//! The same code as the modules: GEO's geometry in the `source_system`
//! (`body`, `wind`, or one of the deck's `sources` as GEO defines them;
//! a system with a lateral offset, yaw or roll turns the mirroring off;
//! GEO's window and grid parameters), PRO's propagation (its parameters),
//! LEV's levels and EFF's metrics. Parameters carry the names of those
//! modules (see `anopp explain FPT`), except that `ground_method`
//! defaults to `"cache"` (the reflection coefficient tabulated per
//! subband, `propagation::ground_cache`). The tables and settings of the
//! propagation (sources, atmosphere, absorption, GRA table, source radius)
//! are gathered by `propagation::chain::propagation_inputs`, PRO's own
//! set-up, so FPT needs the GRA table exactly when PRO does: with
//! `ground_method = "table"` and `effects` not `none`.
//!
//! # What is approximated, and by how much (issue 17)
//! A footprint computes the metrics, not the histories, so it spends the
//! full subband and ground-effect work only where a metric can use it:
//! - **Tail of the history (`tail_stride`, default 4).** Every 4th reception
//!   time of the observer's GEO window is computed first. Then every time is
//!   computed in each interval between two of them that (a) reaches within
//!   `down` + 5 dB of the coarse PNLTM (the 10-dB-down window with 5 dB to
//!   spare), (b) reaches within 10 dB of the coarse L_Amax, or (c) bends:
//!   its L_A cubic through the four coarse points around it and its chord
//!   differ by more than 0.1 dB at the midpoint (the record's start, the
//!   knee after the peak). In the remaining intervals L_A is that cubic and
//!   PNLT the chord; those times enter only SEL (their PNLT stays at least
//!   5 dB below the threshold, so the window and EPNL are those of every
//!   time computed). `tail_stride = 1` computes every time; `write_spectra`
//!   implies it.
//! - **Ground effect and absorption kernels.** With `ground_method =
//!   "cache"` (the default here) the reflection coefficient is
//!   interpolated from `propagation::ground_cache`, and the exponentials,
//!   sines and cosines of eqs (14) and (18) are `wide`'s polynomials
//!   (`anopp_core::vmath`, within a few ulp of libm), in loops LLVM
//!   vectorises: 4 subbands at a time where the CPU has AVX2 (chosen at run
//!   time), 2 otherwise, with the same bits on both.
//! - **Levels and subband roots (issue 17).** With `ground_method =
//!   "cache"` the band SPL (10 log10), the powers of ten of L_A and of the
//!   noy (eq 5 of 6.1) and the subband split's N_b-th roots of the band
//!   slopes (eqs 5–12 of 5.1) are computed by the same vectorisable
//!   logarithm and exponential instead of libm's `log10` and `pow`
//!   (`PreparedBands::pnlt_and_la_fast`, `split_subbands_fast`): on the
//!   81 × 41 example EPNL, SEL, L_Amax and PNLTM differ from libm's by at
//!   most 4.3e-14 dB (mean 1e-14), the airport day's exposure levels by
//!   3e-14 dB. With `write_spectra` the levels are libm's (the spectra
//!   written are PRO's).
//!
//! Measured on `decks/examples/stca_footprint.toml` (81 × 41 observers)
//! against `tail_stride = 1, ground_method = "direct"` (every time, eq 18
//! evaluated directly with libm): see the README's footprint section;
//! `tests/footprint.rs` holds a 5 × 3 grid of the same region to 0.02 dB
//! and the stride's EPNL/PNLTM/L_Amax to 1e-9 dB.
//!
//! # Outputs
//! - `footprint`: `observer, x_m, y_m, height_m, epnl_epndb, sel_dba,
//!   lamax_dba, pnltm_tpndb, complete, mirrored`;
//! - `contours` (for `contour_epnl`, `contour_sel`, `contour_lamax`,
//!   `contour_pnltm` levels on a rectangular grid): `metric, level,
//!   polyline, point, x_m, y_m`; `contour_areas`: `metric, level, area_m2,
//!   sides, closed, incomplete_inside`; plus
//!   `footprint_contours_<metric>.geojson` and a map per metric,
//!   `footprint_map.svg` for the first metric asked for and
//!   `footprint_map_<metric>.svg` for the others (flight-axis frame: x along
//!   the runway, y to the left as GEO's observer axes; metres, not
//!   geographic).
//! - A contour is **closed** (`closed = true`) when every line of its level
//!   closes inside the grid and no observer inside it (value ≥ level) has an
//!   incomplete 10-dB-down window; otherwise its area is that of the region
//!   cut off by the grid's edge or underestimated where the path ends, and
//!   `closed = false` says so (`incomplete_inside` counts the observers),
//!   with a warning. The map marks open contours "(open)" in its legend and
//!   every observer with an incomplete window with a small cross.
//!
//! With `write_spectra = true` the received spectra of every computed
//! observer (`observer, time_s, band_hz, frequency_hz, spl_db`; mirrored
//! copies are not repeated) stream to `footprint_spectra.csv` in chunks of
//! observers, so memory stays bounded; the file is renamed into place only
//! when the run succeeds.
//!
//! A progress bar (observers done, rate, ETA) is shown on a terminal
//! unless `--quiet`.

use anopp_core::module::{Context, Params};
use anopp_core::table::{Column, Table};
use anopp_core::units::Dim;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;
use propagation::geo::{FlightPath, Observer, ReceptionGrid, SourceSystem};
use propagation::pro::{received_spectra, AbsorptionTable, OutsideStats, PathPoint, SourceTable};

pub mod modules;
pub mod shard;

pub use modules::fpt::Fpt;

/// The observer layout: the observers and, for a rectangular grid, its shape.
pub struct Layout {
    pub observers: Vec<Observer>,
    /// (x values, y values) of a rectangular grid, observers row-major in y.
    pub grid: Option<(Vec<f64>, Vec<f64>)>,
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

pub fn layout(p: &Params, table: Option<&Table>) -> Result<Layout> {
    let h = p.real("height")?;
    let rect = p.opt_real("x_min")?.is_some() || p.opt_real("y_min")?.is_some();
    let polar = p.opt_real("centre_x")?.is_some();
    match (rect, polar, table) {
        (true, false, None) => {
            let need = |k: &str| {
                p.opt_real(k)?
                    .ok_or_else(|| Error::input(format!("{}: a rectangular grid needs `{k}`", p.module)))
            };
            let (x0, x1, y0, y1) = (need("x_min")?, need("x_max")?, need("y_min")?, need("y_max")?);
            let (nx, ny) = (p.int("x_points")? as usize, p.int("y_points")? as usize);
            if x1 < x0 || y1 < y0 {
                return Err(Error::input(format!("{}: x_max/y_max below x_min/y_min", p.where_("x_max"))));
            }
            anopp_core::limits::check_rows(
                nx as f64 * ny as f64,
                "the footprint grid (x_points × y_points)",
                &p.where_("y_points"),
            )?;
            let (xs, ys) = (linspace(x0, x1, nx), linspace(y0, y1, ny));
            let mut observers = Vec::with_capacity(nx * ny);
            for (j, &y) in ys.iter().enumerate() {
                for (i, &x) in xs.iter().enumerate() {
                    observers.push(Observer {
                        name: format!("x{i}_y{j}"),
                        x_m: x,
                        y_m: y,
                        height_m: h,
                    });
                }
            }
            Ok(Layout { observers, grid: Some((xs, ys)) })
        }
        (false, true, None) => {
            let (cx, cy) = (p.real("centre_x")?, p.real("centre_y")?);
            let radii = p.real_list("radii")?.ok_or_else(|| Error::input(format!("{}: a polar grid needs `radii`", p.module)))?;
            let angles = p.real_list("angles")?.ok_or_else(|| Error::input(format!("{}: a polar grid needs `angles`", p.module)))?;
            let mut observers = Vec::new();
            anopp_core::limits::check_rows(
                radii.len() as f64 * angles.len() as f64,
                "the polar footprint grid (radii × angles)",
                &p.where_("angles"),
            )?;
            for (i, r) in radii.iter().enumerate() {
                for (j, a) in angles.iter().enumerate() {
                    let a = a.to_radians();
                    observers.push(Observer {
                        name: format!("r{i}_a{j}"),
                        x_m: cx + r * a.cos(),
                        y_m: cy + r * a.sin(),
                        height_m: h,
                    });
                }
            }
            Ok(Layout { observers, grid: None })
        }
        (false, false, Some(t)) => {
            let names = t.text("observer")?;
            let (x, y, hh) = (t.real("x_m")?, t.real("y_m")?, t.real("height_m")?);
            Ok(Layout {
                observers: (0..t.rows())
                    .map(|i| Observer {
                        name: names[i].clone(),
                        x_m: x[i],
                        y_m: y[i],
                        height_m: hh[i],
                    })
                    .collect(),
                grid: None,
            })
        }
        (false, false, None) => Err(Error::input(format!(
            "{}: give a rectangular grid (x_min …), a polar grid (centre_x, radii, angles) or an observers table",
            p.module
        ))),
        _ => Err(Error::input(format!("{}: give only one of a rectangular grid, a polar grid and an observers table", p.module))),
    }
}

/// Metrics of one observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    pub epnl: f64,
    pub sel: f64,
    pub lamax: f64,
    pub pnltm: f64,
    pub complete: bool,
}

/// Whether the path has no lateral motion (mirror symmetry about y = 0).
pub fn symmetric_path(path: &FlightPath) -> bool {
    let zero = |v: f64| v.abs() < 1e-9;
    path.pos.iter().all(|p| zero(p[1]))
        && path
            .body
            .iter()
            .chain(&path.wind)
            .all(|e| zero(e[0]) && zero(e[2]))
}

/// Whether a source system keeps the mirror symmetry: no lateral offset,
/// no yaw or roll relative to the body (the wind system has none).
pub fn symmetric_system(s: &SourceSystem) -> bool {
    s.offset_m[1] == 0.0 && s.euler_rad.is_none_or(|e| e[0] == 0.0 && e[2] == 0.0)
}

pub(crate) struct Chain<'a> {
    pub(crate) path: &'a FlightPath,
    pub(crate) atm: &'a Atmosphere,
    pub(crate) sources: &'a [SourceTable],
    pub(crate) absorption: Option<&'a AbsorptionTable>,
    pub(crate) pro: &'a propagation::pro::ProSettings,
    pub(crate) geo: &'a propagation::geo::GeometryOptions,
    pub(crate) system: &'a SourceSystem,
    pub(crate) tone: levels::ToneMethod,
    pub(crate) eff: &'a levels::EffOptions,
    /// The sources' bands, checked once for every spectrum.
    pub(crate) bands: levels::PreparedBands,
    /// Their exact centres (the spectra's `frequency_hz`).
    pub(crate) centres: Vec<f64>,
    /// `tail_stride`: 1 computes every reception time.
    pub(crate) tail_stride: usize,
}

/// How far below PNLTM − `down` (dB) the coarse pass's PNLT must stay for an
/// interval to be left out of the exact computation (see `tail_stride`).
const TAIL_PNLT_MARGIN_DB: f64 = 5.0;
/// How far below the coarse L_Amax (dB) L_A must stay for an interval to be
/// interpolated.
const TAIL_LA_MARGIN_DB: f64 = 10.0;
/// Largest difference (dB) between an interval's cubic and its chord at the
/// midpoint for the interval to be interpolated.
const TAIL_BEND_DB: f64 = 0.1;

/// L_A at time `x` inside coarse interval `j` (between `coarse[j]` and
/// `coarse[j + 1]`): the cubic through the four coarse points around it,
/// where they exist and are finite.
fn tail_level(t: &[f64], la: &[f64], coarse: &[usize], j: usize, x: f64) -> Option<f64> {
    if j == 0 || j + 2 >= coarse.len() {
        return None;
    }
    let idx = [coarse[j - 1], coarse[j], coarse[j + 1], coarse[j + 2]];
    if idx.iter().any(|&i| !la[i].is_finite()) {
        return None;
    }
    let mut sum = 0.0;
    for (a, &ia) in idx.iter().enumerate() {
        let mut w = 1.0;
        for (b, &ib) in idx.iter().enumerate() {
            if a != b {
                w *= (x - t[ib]) / (t[ia] - t[ib]);
            }
        }
        sum += w * la[ia];
    }
    Some(sum)
}

/// PNLT and L_A of a received band spectrum (Pa²) by the vectorisable
/// logarithm and exponentials (`anopp_core::vmath`, within an ulp or two
/// of libm): the levels of [`levels::PreparedBands::pnlt_and_la`] on SPL
/// floored at `SPL_FLOOR_DB`, to about 1e-13 dB. 4 lanes wide where the CPU
/// has AVX2.
fn levels_fast(
    bands: &levels::PreparedBands,
    spec: &[f64],
    spl: &mut [f64],
    tone: levels::ToneMethod,
) -> std::result::Result<(f64, f64), levels::LevelsError> {
    #[cfg(target_arch = "x86_64")]
    if anopp_core::vmath::avx2() {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { levels_fast_avx2(bands, spec, spl, tone) };
    }
    levels_fast_lanes(bands, spec, spl, tone)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn levels_fast_avx2(
    bands: &levels::PreparedBands,
    spec: &[f64],
    spl: &mut [f64],
    tone: levels::ToneMethod,
) -> std::result::Result<(f64, f64), levels::LevelsError> {
    levels_fast_lanes(bands, spec, spl, tone)
}

#[inline(always)]
fn levels_fast_lanes(
    bands: &levels::PreparedBands,
    spec: &[f64],
    spl: &mut [f64],
    tone: levels::ToneMethod,
) -> std::result::Result<(f64, f64), levels::LevelsError> {
    use propagation::pro::SPL_FLOOR_DB;
    // 10 log10 x = (10 / ln 10) ln x.
    const DB: f64 = 10.0 / std::f64::consts::LN_10;
    let floor = 10f64.powf(SPL_FLOOR_DB / 10.0);
    let inv_ref2 = 1.0 / (anopp_core::constants::P_REF * anopp_core::constants::P_REF);
    for (l, ms) in spl.iter_mut().zip(spec) {
        let x = ms * inv_ref2;
        // As the exact form: the floor for no energy (and NaN), +∞ kept
        // for the levels' check to refuse.
        let v = (DB * anopp_core::vmath::ln_lane(x.clamp(floor, f64::MAX))).max(SPL_FLOOR_DB);
        *l = if x > floor {
            if x <= f64::MAX {
                v
            } else {
                x
            }
        } else {
            SPL_FLOOR_DB
        };
    }
    bands.pnlt_and_la_fast(spl, tone)
}

impl Chain<'_> {
    /// PNLT and L_A at the reception times `idx` of `points` (received
    /// spectra as CSV rows into `text` when given).
    fn levels_at(
        &self,
        o: &Observer,
        grid: &ReceptionGrid,
        outside: &mut [OutsideStats],
        idx: &[usize],
        (pnlt, la): (&mut [f64], &mut [f64]),
        mut text: Option<&mut String>,
    ) -> Result<()> {
        if idx.is_empty() {
            return Ok(());
        }
        let pts: Vec<PathPoint> = idx
            .iter()
            .map(|&i| {
                let g = grid.point(i);
                PathPoint {
                    reception_time_s: g.reception_time_s,
                    emission_time_s: g.emission_time_s,
                    distance_m: g.distance_m,
                    polar_deg: g.polar_deg,
                    azimuth_deg: g.azimuth_deg,
                    elevation_deg: g.elevation_deg,
                    observer_height_m: o.height_m,
                }
            })
            .collect();
        propagation::pro::tally_outside(self.sources, &pts, outside);
        let spectra = received_spectra(self.sources, &pts, self.atm, self.absorption, self.pro)?;
        let bands = self.bands.bands_hz();
        let p_ref2 = anopp_core::constants::P_REF * anopp_core::constants::P_REF;
        let mut spl = vec![0.0; bands.len()];
        let fast = self.pro.use_cache && text.is_none();
        for ((&i, pt), spec) in idx.iter().zip(&pts).zip(&spectra) {
            if fast {
                let (p_t, l_a) = levels_fast(&self.bands, spec, &mut spl, self.tone)
                    .map_err(|e| Error::run(format!("observer {}: {e}", o.name)))?;
                pnlt[i] = p_t;
                la[i] = l_a;
                continue;
            }
            for (l, ms) in spl.iter_mut().zip(spec) {
                *l = if *ms > 0.0 {
                    (10.0 * (ms / p_ref2).log10()).max(propagation::pro::SPL_FLOOR_DB)
                } else {
                    propagation::pro::SPL_FLOOR_DB
                };
            }
            if let Some(text) = text.as_deref_mut() {
                use std::fmt::Write;
                let fmt = anopp_core::csvio::format_number;
                for (k, l) in spl.iter().enumerate() {
                    let _ = writeln!(
                        text,
                        "{},{},{},{},{}",
                        o.name,
                        fmt(pt.reception_time_s),
                        fmt(bands[k]),
                        fmt(self.centres[k]),
                        fmt(*l)
                    );
                }
            }
            let (p_t, l_a) = self
                .bands
                .pnlt_and_la(&spl, self.tone)
                .map_err(|e| Error::run(format!("observer {}: {e}", o.name)))?;
            pnlt[i] = p_t;
            la[i] = l_a;
        }
        Ok(())
    }

    /// Metrics of one observer, and its received spectra as CSV rows when
    /// `want_spectra`.
    pub(crate) fn metrics(
        &self,
        o: &Observer,
        want_spectra: bool,
    ) -> Result<(Metrics, String, Vec<OutsideStats>)> {
        let grid = ReceptionGrid::new(self.path, self.atm, o, self.system, self.geo)?;
        if grid.is_empty() {
            return Err(Error::run(format!(
                "observer {}: no reception times in the window",
                o.name
            )));
        }
        // Source-table lookups outside the tables, over the times computed.
        let mut outside = vec![OutsideStats::default(); self.sources.len()];
        let n = grid.len();
        let t: Vec<f64> = (0..n).map(|i| grid.reception_time(i)).collect();
        // PNLT and L_A per reception time; NaN until computed.
        let (mut pnlt, mut la) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        let mut text = String::new();
        let stride = if want_spectra { 1 } else { self.tail_stride };
        if stride <= 1 || n <= 2 * stride {
            let all: Vec<usize> = (0..n).collect();
            self.levels_at(
                o,
                &grid,
                &mut outside,
                &all,
                (&mut pnlt, &mut la),
                want_spectra.then_some(&mut text),
            )?;
        } else {
            // Every stride-th time first; then every time of the intervals that
            // can hold the 10-dB-down window or the A-weighted maximum; L_A
            // interpolated in the rest (the tail, for SEL only).
            let mut coarse: Vec<usize> = (0..n).step_by(stride).collect();
            if coarse.last() != Some(&(n - 1)) {
                coarse.push(n - 1);
            }
            self.levels_at(o, &grid, &mut outside, &coarse, (&mut pnlt, &mut la), None)?;
            let top = |v: &[f64]| {
                coarse
                    .iter()
                    .map(|&i| v[i])
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let p_floor = top(&pnlt) - self.eff.down_db - TAIL_PNLT_MARGIN_DB;
            let l_floor = top(&la) - TAIL_LA_MARGIN_DB;
            // An interval is interpolated only where its cubic and its chord
            // agree at the midpoint: a curved stretch (the record's start, the
            // bend after the peak) is computed.
            let smooth = |j: usize| {
                let (i0, i1) = (coarse[j], coarse[j + 1]);
                let mid = 0.5 * (t[i0] + t[i1]);
                tail_level(&t, &la, &coarse, j, mid)
                    .is_some_and(|c| (c - 0.5 * (la[i0] + la[i1])).abs() <= TAIL_BEND_DB)
            };
            let fine: Vec<usize> = coarse
                .windows(2)
                .enumerate()
                .filter(|(j, w)| {
                    pnlt[w[0]].max(pnlt[w[1]]) >= p_floor
                        || la[w[0]].max(la[w[1]]) >= l_floor
                        || !smooth(*j)
                })
                .flat_map(|(_, w)| w[0] + 1..w[1])
                .collect();
            self.levels_at(o, &grid, &mut outside, &fine, (&mut pnlt, &mut la), None)?;
            let la_known = la.clone();
            for (j, w) in coarse.windows(2).enumerate() {
                let (i0, i1) = (w[0], w[1]);
                for i in i0 + 1..i1 {
                    if pnlt[i].is_nan() {
                        let f = (t[i] - t[i0]) / (t[i1] - t[i0]);
                        let lerp = |v: &[f64]| {
                            let (a, b) = (v[i0], v[i1]);
                            if a.is_finite() && b.is_finite() {
                                a + f * (b - a)
                            } else {
                                a.min(b)
                            }
                        };
                        pnlt[i] = lerp(&pnlt);
                        la[i] = tail_level(&t, &la_known, &coarse, j, t[i])
                            .unwrap_or_else(|| lerp(&la));
                    }
                }
            }
        }
        let e = levels::effective_noise(&t, &pnlt, &la, self.eff, None)
            .map_err(|e| Error::run(format!("observer {}: {e}", o.name)))?;
        Ok((
            Metrics {
                epnl: e.epnl_epndb,
                sel: e.sel_dba.unwrap_or(0.0),
                lamax: e.lamax_dba.unwrap_or(0.0),
                pnltm: e.pnltm_tpndb,
                complete: e.complete,
            },
            text,
            outside,
        ))
    }
}

pub(crate) fn contour_tables(
    p: &Params,
    lay: &Layout,
    metrics: &[Metrics],
    symmetric: bool,
    path: &FlightPath,
    ctx: &mut Context,
) -> Result<(Table, Table)> {
    type Metric = (&'static str, &'static str, fn(&Metrics) -> f64);
    let requests: [Metric; 4] = [
        ("epnl", "contour_epnl", |m| m.epnl),
        ("sel", "contour_sel", |m| m.sel),
        ("lamax", "contour_lamax", |m| m.lamax),
        ("pnltm", "contour_pnltm", |m| m.pnltm),
    ];
    let mut points = report::ContourPoints::default();
    let (mut am, mut al, mut aa, mut asd) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut aclosed, mut ainc) = (Vec::new(), Vec::new());
    let mut svg_done = false;
    let mut open_levels: Vec<String> = Vec::new();
    for (metric, key, get) in requests {
        let Some(levels) = p.real_list(key)? else {
            continue;
        };
        let Some((xs, ys)) = &lay.grid else {
            return Err(Error::input(format!(
                "{}: contours need a rectangular grid",
                p.where_(key)
            )));
        };
        if xs.len() < 2 || ys.len() < 2 {
            return Err(Error::input(format!(
                "{}: contours need at least 2 × 2 grid points",
                p.where_(key)
            )));
        }
        let mut field = report::contour::GridField {
            xs: xs.clone(),
            ys: ys.clone(),
            values: metrics.iter().map(get).collect(),
        };
        let two_sided = symmetric && ys[0] >= 0.0;
        if two_sided {
            field = report::contour::mirror_about_track(&field);
        }
        let contours = report::contour::contours(&field, levels)?;
        // Observers whose window is cut off (mirrored too when two-sided).
        let mut incomplete: Vec<(f64, f64, f64)> = Vec::new();
        for (o, m) in lay.observers.iter().zip(metrics) {
            if !m.complete {
                incomplete.push((o.x_m, o.y_m, get(m)));
                if two_sided && o.y_m > 0.0 {
                    incomplete.push((o.x_m, -o.y_m, get(m)));
                }
            }
        }
        let mut open = Vec::with_capacity(contours.len());
        for c in &contours {
            let inside = incomplete.iter().filter(|(_, _, v)| *v >= c.level).count();
            let closed = inside == 0 && (0..c.polylines.len()).all(|i| c.is_closed(i));
            if !closed {
                open_levels.push(format!(
                    "{metric} {}",
                    anopp_core::csvio::format_number(c.level)
                ));
            }
            open.push(!closed);
            aclosed.push(closed.to_string());
            ainc.push(inside as f64);
            am.push(metric.to_string());
            al.push(c.level);
            aa.push(c.area);
            asd.push(
                if two_sided {
                    "two-sided (mirrored)"
                } else {
                    "as gridded"
                }
                .to_string(),
            );
            points.push(metric, c);
        }
        ctx.file(
            format!("footprint_contours_{metric}.geojson"),
            report::contours_geojson(&contours, metric),
        );
        // A map for every metric with contours: the first keeps the name
        // footprint_map.svg.
        let track: Vec<(f64, f64)> = path.pos.iter().map(|q| (q[0], -q[1])).collect();
        let marks = report::MapMarks {
            unit: match metric {
                "epnl" => "EPNdB",
                "sel" | "lamax" => "dBA",
                _ => "TPNdB",
            }
            .to_string(),
            open,
            incomplete: incomplete.iter().map(|(x, y, _)| (*x, *y)).collect(),
        };
        let name = if svg_done {
            format!("footprint_map_{metric}.svg")
        } else {
            "footprint_map.svg".to_string()
        };
        ctx.file(
            name,
            report::footprint_svg_marked(
                &field,
                &contours,
                &track,
                &format!("{} footprint", metric.to_uppercase()),
                &marks,
            ),
        );
        svg_done = true;
    }
    let contours = points.table();
    let areas = Table::new("")
        .with(Column::text("metric", am))
        .with(Column::real("level", Dim::None, al))
        .with(Column::real("area", Dim::Area, aa))
        .with(Column::text("sides", asd))
        .with(Column::text("closed", aclosed))
        .with(Column::real("incomplete_inside", Dim::None, ainc));
    if !open_levels.is_empty() {
        ctx.warn(format!(
            "{} contour(s) are open (they run off the grid or enclose observers whose 10-dB-down window is incomplete; closed = false in contour_areas): {}",
            open_levels.len(),
            open_levels.join(", ")
        ));
    }
    Ok((contours, areas))
}
