//! Propagation Module, PRO (manual 5.1, with NOTES 5.1): source noise on
//! the aircraft to mean-square pressure at each observer.
//!
//! # Inputs
//! - `source` (one or more tables, summed in mean-square pressure): long
//!   form `source_time_s, band_hz, theta_deg, [phi_deg,] spl_db` (dB re
//!   20 µPa at radius r_s) or `msp_pa2` (mean-square pressure, Pa²). Every
//!   (time, band, θ, φ) combination must be present once; without `phi_deg`
//!   the source is axisymmetric. Read by `source_table::SourceRows`, the
//!   one source-table reader (SUP's too): exactly one of `spl_db` and
//!   `msp_pa2` (a table with both is refused; PRO used to take `msp_pa2`).
//! - `geometry` (GEO), `atmosphere` (ATM), `absorption` (ABS, when
//!   absorption is on), `ground_effects` (GRA, when `ground_method =
//!   "table"` and `effects` is not `none`). These are gathered by
//!   `chain::propagation_inputs`, which FPT calls too.
//! - `tones` (optional): narrow-band tone lines, `source_time_s,
//!   theta_deg, [path,] harmonic, frequency_hz, spl_db` (FAN's
//!   `fan_tones`), each propagated at its own frequency and added to the
//!   received band that contains it ([`crate::tones`]); `tone_path` keeps
//!   one `path` (FAN: `inlet`, `discharge`). The `source` tables must then
//!   not hold the tones too (FAN: `fan_inlet_broadband`, not `fan_inlet`).
//!   Without a `tones` table the output is as before, byte for byte.
//! - `shielding` (optional, one table or several): attenuation in dB by
//!   source time and band per named observer, applied to the source
//!   spectrum at each emission time ([`crate::shielding`]); observers
//!   without a shielding row are unshielded.
//!
//! # Method (manual 5.1)
//! 1. Interpolation of the source table at (t_e, θ, φ) of each geometry
//!    point, multilinear in mean-square pressure (`interpolation =
//!    "energy"`, what ANOPP does per the STCA data) or in dB. Outside the
//!    table's ranges in emission time, θ or φ the manual says nothing; the
//!    edge values are held (`outside_source = "hold"`, the default, which
//!    the STCA validation follows) and a warning gives how many lookups fell
//!    outside which table and the values against the table's range, or the
//!    run is refused (`outside_source = "error"`). An axis with one value
//!    (a single-time or omnidirectional table) is constant along it and
//!    never outside. The band set is the table's own (no frequency lookup).
//! 2. Spherical spreading and impedance, eq (2): ⟨p²⟩_o = (ρc_o/ρc_s)
//!    (r_s/r)² ⟨p²⟩_s, ρc from the atmosphere at the observer and source
//!    heights (eqs 3, 4: y_s from r sin γ + h).
//! 3. Subbands, eqs (5)–(12) as corrected in NOTES 5.1: N_b = 2m + 1,
//!    f_j = w^(h−m−1) f_i with w = 10^(1/(10 N_b)), slopes u_i, v_i from the
//!    neighbouring bands (end bands u_1 = v_1, v_k = u_k), and A_i so that
//!    the subbands sum to the band; a band with zero energy stays zero.
//! 4. Absorption, eqs (13)–(14): the ABS table's ground-to-altitude averages
//!    ᾱ at the observer and source heights combined into the path average
//!    (y_s ᾱ_s − y_o ᾱ_o)/(y_s − y_o), applied over r − r_s at each
//!    subband frequency (`absorption_frequency = "subband"`, ᾱ interpolated
//!    between bands linearly in ln ᾱ against ln f) or at the band centre
//!    (`"band"`). Each table value is placed at the frequency it belongs
//!    to: the band frequency (`absorption_table_frequencies = "band"`,
//!    default), or, for a table of SAE ARP 866A band values, the ARP's
//!    evaluation frequency (`"arp866a"`): ARP 866A computes the bands above
//!    4 kHz at their lower edges (its Table 2: 5000 → 4500, 6300 → 5600,
//!    8000 → 7100, 10000 → 9000 Hz), a device that makes one band value
//!    stand for a whole attenuated band. Read at the band centre, that
//!    value is a pure-tone α up to 21 % too low for the centre subband
//!    ((f0/f)² for the classical term, which dominates there), and the subbands, which already resolve the band,
//!    get too little absorption. ANOPP's STCA results follow the
//!    evaluation frequencies: with `"band"` PNL inside the 10-dB-down
//!    windows was 0.03–0.08 PNdB high with absorption on (and right
//!    without it; dBA and OASPL right in both), EPNL +0.074 / +0.040 (jet
//!    lateral / flyover), +0.033 / +0.026 (core); with `"arp866a"` EPNL
//!    +0.004 / −0.005, +0.016 / +0.019 (tests/stca.rs). Changing how
//!    ᾱ is interpolated between the entries instead (linear in ᾱ, in f, in
//!    μ = α c_r / f, or μ held across the band) moved EPNL by 0.01 at most.
//!    With `"arp866a"`, ln ᾱ linear in ln f (kept) leaves the core's PNLT
//!    in the windows exactly as high as without absorption (+0.018 /
//!    +0.019, the level offset below) and the jet's 0.01–0.03 lower;
//!    ᾱ linear in ln f would lower all four by a further 0.015, i.e. make
//!    absorption stronger than ANOPP's.
//!    Subband centres are w^(h−m−1) f_i with f_i the exact band centre
//!    (NOTES 5.1), or the nominal label with `band_frequencies =
//!    "nominal"`: manual Table II lists ANSI preferred (nominal) numbers,
//!    and ANOPP's STCA results follow them (tests/stca.rs, measured before
//!    `absorption_table_frequencies` below: EPNL within 0.03–0.07 EPNdB
//!    with nominal, 0.06–0.10 with exact centres).
//! 5. Ground effect, eqs (15)–(21): r₂, Δr, cos θ from r, h, γ; η and k with
//!    ρ and c at the observer; G of eq (18) per subband, evaluated directly
//!    (default) or interpolated in the GRA table where the point lies
//!    inside the table's ranges, directly outside them (holding the edge
//!    values there put STCA EPNL 0.2–0.5 EPNdB off). `ground_method =
//!    "cache"` (the footprint's fast path) interpolates the reflection
//!    coefficient (`ground_cache`) and takes the exponentials of eqs (14),
//!    (18) and the subband roots of step 3 from `crate::vmath` (within an
//!    ulp or two of libm, vectorised; FPT's docs give the effect).
//! 6. Subbands recombined, eq (22).
//!
//! SPL out: 10 log10(⟨p²⟩/p_ref²) with p_ref = 20 µPa, which is the
//! manual's eq (23) with its constant 197 read as NOTES 5.1 defines it,
//! 20 log10(ρ_r c_r²/p_ref) = 197.016 (ρ_r = 1.225 kg/m³, c_r = 340.294
//! m/s). Inside the 10-dB-down windows ANOPP's STCA histories sit
//! 0.017–0.022 dB below ours in every measure (OASPL, dBA, PNL) whether
//! absorption and ground effects are on or off (and 0.009–0.015 dB over
//! the ground roll, where spreading is all there is): the 0.016 dB of
//! a literal 197, if ANOPP printed received levels with it from source
//! spectra that carry the exact constant (an inference; how the source
//! spectra were printed is not recorded). anopp keeps
//! the exact constant, as NOTES 5.1 prescribes, and offers no option for
//! the rounded one: it would make every level 0.016 dB wrong to match a
//! print format.
//!
//! Options (manual): `effects = "none" | "absorption" | "ground" | "both"`
//! (1–4). Not in the manual: `lateral_attenuation` (default "none"), SAE
//! AIR 5662's empirical lateral attenuation and engine-installation term
//! ([`crate::lateral`]) applied to the level after spreading, in place of
//! the ground effect. Output `received_spectra`: `observer, time_s, band_hz,
//! frequency_hz, spl_db` (reception time; SPL re 20 µPa; a band with no
//! energy is written as −100 dB so that no infinity reaches a file).
//! Inside a run the level column is held as `msp_pa2`, the received ⟨p²⟩
//! (`Table::shown_in_db` at −100 dB), so that SUM and LEV add and weight
//! it without a dB round trip; written, plotted or swept it is `spl_db`.
//! Observers are propagated in parallel; each observer's numbers do not
//! depend on the thread count.
//!
//! Components: with `component = "jet"` the output gains a text column
//! `component` (after `observer`) holding that name on every row, so that
//! the received spectra of several sources can be summed (SUM) and levelled
//! per component (LEV, EFF). Without it the output is as above.

use anopp_core::bands::Band;
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

// The settings readers FPT shares with PRO's deck module.
pub use crate::modules::pro::{component_name, pro_settings, PRO_PARAMS};
pub use crate::source_range::{outside_policy, resolve_source_radius, tally_outside, OutsideStats};

use crate::ground::{reflection_geometry_from_elevation, GroundEffect, GroundTable};
use crate::ground_memo;
use crate::ground_memo::SubbandFactors;
use crate::source_table::row_bands;
use crate::source_table::unique_sorted;
pub use crate::source_table::SourceTable;
pub use crate::subbands::{split_subbands, split_subbands_fast};

/// Floor written for a band with no energy, dB.
pub const SPL_FLOOR_DB: f64 = -100.0;

/// What PRO applies (manual 5.1 options 1–4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Effects {
    pub absorption: bool,
    pub ground: bool,
}

/// Absorption table: ground-to-altitude averages by height above ground.
#[derive(Debug, Clone)]
pub struct AbsorptionTable {
    pub heights_m: Vec<f64>,
    pub bands: Vec<Band>,
    /// dB/m, `[height][band]`.
    pub avg: Vec<Vec<f64>>,
}

impl AbsorptionTable {
    pub fn from_table(t: &Table, ground_altitude_m: f64) -> Result<AbsorptionTable> {
        if t.rows() == 0 {
            return Err(Error::input(format!(
                "{}: the absorption table has no rows",
                t.origin
            )));
        }
        let alt = t.real(schema::ALTITUDE_M)?;
        let band = t.real(schema::BAND_HZ)?;
        let a = t.real(schema::ALPHA_DB_PER_M)?;
        let heights: Vec<f64> = unique_sorted(alt)
            .iter()
            .map(|h| h - ground_altitude_m)
            .collect();
        let (band_n, bands) = row_bands(t, band)?;
        let mut avg = vec![vec![f64::NAN; bands.len()]; heights.len()];
        for r in 0..t.rows() {
            let ih = anopp_core::grid::node_index(&heights, alt[r] - ground_altitude_m);
            let n = band_n[r];
            let ib = bands.iter().position(|b| b.n == n).unwrap_or(0);
            avg[ih][ib] = a[r];
        }
        if avg.iter().flatten().any(|x| !x.is_finite()) {
            return Err(Error::input(format!(
                "{}: not a complete altitude × band grid",
                t.origin
            )));
        }
        Ok(AbsorptionTable {
            heights_m: heights,
            bands,
            avg,
        })
    }

    /// Ground-to-height average at a bracketed height (`grid::bracket` of
    /// z in the table's heights) for band index `ib` (linear in height,
    /// held at the ends).
    fn avg_at(&self, (i, w): (usize, f64), ib: usize) -> f64 {
        if self.heights_m.len() == 1 || w == 0.0 {
            return self.avg[i][ib];
        }
        self.avg[i][ib] + w * (self.avg[i + 1][ib] - self.avg[i][ib])
    }

    /// Path average between heights (eq 13), dB/m, for each table band.
    pub fn path_average(&self, z_o: f64, z_s: f64, out: &mut Vec<f64>) {
        use anopp_core::grid::bracket;
        out.clear();
        // The heights are bracketed once for all bands.
        let (bo, bs) = (bracket(&self.heights_m, z_o), bracket(&self.heights_m, z_s));
        let level = (z_s - z_o).abs() < 1e-6;
        let bm = if level {
            bracket(&self.heights_m, 0.5 * (z_o + z_s))
        } else {
            (0, 0.0)
        };
        for ib in 0..self.bands.len() {
            let (ao, as_) = (self.avg_at(bo, ib), self.avg_at(bs, ib));
            out.push(if level {
                self.avg_at(bm, ib)
            } else {
                // Below ground heights use the ground value (the table's
                // averages are from the ground up).
                let (zo, zs) = (z_o.max(0.0), z_s.max(0.0));
                if (zs - zo).abs() < 1e-6 {
                    ao.max(as_)
                } else {
                    ((zs * as_ - zo * ao) / (zs - zo)).max(0.0)
                }
            });
        }
    }
}

/// Settings of one PRO run.
#[derive(Debug, Clone)]
pub struct ProSettings {
    pub effects: Effects,
    pub source_radius_m: f64,
    pub subbands: usize,
    pub ground: GroundEffect,
    pub ground_table: Option<GroundTable>,
    pub interpolate_in_db: bool,
    pub absorption_at_subbands: bool,
    /// The absorption table's entries for bands above 4 kHz belong to SAE
    /// ARP 866A's evaluation frequencies (its Table 2: 4500, 5600, 7100,
    /// 9000 Hz, … the lower band edges), not to the band frequencies: the
    /// abscissa used when ᾱ is interpolated at subband frequencies.
    pub absorption_table_arp866a: bool,
    /// Band frequencies for subbands, absorption and ground effect: the
    /// nominal labels instead of the exact centres 10^(n/10).
    pub nominal_frequencies: bool,
    /// Whether `ground_method = "cache"` was asked for.
    pub use_cache: bool,
    /// The reflection-coefficient cache, built by [`build_reflection_cache`].
    pub reflection_cache: Option<std::sync::Arc<crate::ground_cache::ReflectionCache>>,
    /// SAE AIR 5662 lateral attenuation ([`crate::lateral`]), off (None) by default.
    pub lateral: Option<crate::lateral::EngineInstallation>,
}

/// Subband centre frequencies, band-major (eq 7).
pub fn subband_frequencies(bands: &[Band], s: &ProSettings) -> Vec<f64> {
    let nb = s.subbands;
    let m = (nb as i32 - 1) / 2;
    let w = 10f64.powf(1.0 / (10.0 * nb as f64));
    bands
        .iter()
        .flat_map(|b| {
            let f = if s.nominal_frequencies {
                b.nominal_hz
            } else {
                b.centre_hz
            };
            (0..nb).map(move |h| f * w.powi(h as i32 - m))
        })
        .collect()
}

/// Build the reflection cache (`ground_method = "cache"`) for observers at
/// `observer_height_m`; observers at other heights are evaluated directly.
pub fn build_reflection_cache(
    s: &mut ProSettings,
    bands: &[Band],
    atm: &Atmosphere,
    observer_height_m: f64,
) {
    if !(s.use_cache && s.effects.ground) {
        return;
    }
    let obs = atm.at_altitude(atm.ground_altitude_m() + observer_height_m);
    let mut g = s.ground;
    g.air_density_kg_m3 = obs.density_kg_m3;
    let freqs = subband_frequencies(bands, s);
    s.reflection_cache = Some(std::sync::Arc::new(
        crate::ground_cache::ReflectionCache::new(&g, obs.sound_speed_m_s, &freqs),
    ));
}

/// One geometry row for PRO.
#[derive(Debug, Clone, Copy)]
pub struct PathPoint {
    pub reception_time_s: f64,
    pub emission_time_s: f64,
    pub distance_m: f64,
    pub polar_deg: f64,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub observer_height_m: f64,
}

/// Position of frequency f among the bands (exact centres, or nominal
/// labels): the lower band's index and the weight in ln f towards the next;
/// held at the end bands. ᾱ is interpolated there linearly in ln ᾱ against
/// ln f (linearly in ᾱ when a value is zero). With `arp866a` the bands above
/// 4 kHz stand at ARP 866A's evaluation frequencies (their lower edges),
/// where that method computed their values.
pub(crate) fn alpha_position(bands: &[Band], f: f64, nominal: bool, arp866a: bool) -> (usize, f64) {
    let fb = |b: &Band| {
        let f = if nominal { b.nominal_hz } else { b.centre_hz };
        if arp866a {
            crate::absorption::arp866a_evaluation_frequency(f)
        } else {
            f
        }
    };
    let n = bands.len();
    if n == 1 || f <= fb(&bands[0]) {
        return (0, 0.0);
    }
    if f >= fb(&bands[n - 1]) {
        return (n - 1, 0.0);
    }
    // The interval from the one lookup; its weight is linear in ln f.
    let i = anopp_core::grid::bracket_by(bands, fb, f).0;
    let (f0, f1) = (fb(&bands[i]), fb(&bands[i + 1]));
    (i, (f / f0).ln() / (f1 / f0).ln())
}

/// Received band spectra (Pa²) of one observer at each path point.
pub fn received_spectra(
    sources: &[SourceTable],
    points: &[PathPoint],
    atm: &Atmosphere,
    absorption: Option<&AbsorptionTable>,
    s: &ProSettings,
) -> Result<Vec<Vec<f64>>> {
    received_spectra_shielded(sources, points, atm, absorption, s, None)
}

/// [`received_spectra`] with the observer's shielding (crate::shielding)
/// applied to the source spectrum at each emission time.
pub fn received_spectra_shielded(
    sources: &[SourceTable],
    points: &[PathPoint],
    atm: &Atmosphere,
    absorption: Option<&AbsorptionTable>,
    s: &ProSettings,
    shielding: Option<&crate::shielding::ObserverShielding>,
) -> Result<Vec<Vec<f64>>> {
    if !(s.source_radius_m > 0.0) {
        return Err(Error::input(
            "PRO: the source radius is unknown (resolve_source_radius was not applied)",
        ));
    }
    let bands = &sources[0].bands;
    let shield_columns = shielding.map(|sh| sh.band_columns(bands)).transpose()?;
    let nbands = bands.len();
    for t in sources {
        if t.bands.iter().map(|b| b.n).ne(bands.iter().map(|b| b.n)) {
            return Err(Error::input(
                "PRO: source tables must have the same bands".to_string(),
            ));
        }
    }
    let nb = s.subbands;
    let ground_alt = atm.ground_altitude_m();
    // Map the absorption table bands onto the source bands.
    let mut out = Vec::with_capacity(points.len());
    let (mut buf, mut total, mut sub, mut path_alpha) =
        (vec![0.0; nbands], vec![0.0; nbands], Vec::new(), Vec::new());
    let subband_w = 10f64.powf(1.0 / (10.0 * nb as f64));
    let m = (nb as i32 - 1) / 2;
    let fc = |b: &Band| {
        if s.nominal_frequencies {
            b.nominal_hz
        } else {
            b.centre_hz
        }
    };
    // Where each subband frequency falls among the absorption table's bands
    // (fixed for the run): (lower band index, weight in ln f).
    let alpha_weights: Vec<(usize, f64)> = match absorption {
        Some(abs) if s.effects.absorption => bands
            .iter()
            .flat_map(|band| {
                (0..nb).map(move |hh| {
                    if s.absorption_at_subbands {
                        let f = fc(band) * subband_w.powi(hh as i32 - m);
                        alpha_position(
                            &abs.bands,
                            f,
                            s.nominal_frequencies,
                            s.absorption_table_arp866a,
                        )
                    } else {
                        // The band's own value (for ARP 866A tables, the
                        // band value the ARP intends).
                        alpha_position(&abs.bands, fc(band), s.nominal_frequencies, false)
                    }
                })
            })
            .collect(),
        _ => Vec::new(),
    };
    let (mut ln_alpha, mut g_cached, mut att) = (Vec::new(), Vec::new(), Vec::new());
    let mut obs_memo: Option<(f64, atmosphere::AmbientState)> = None;
    // Direct evaluation of eq (18): the subband frequencies and the
    // evaluator for the observer's state are the run's; the points'
    // factors are claimed and computed first, shared with any PRO run on
    // the same geometry at the same time (ground_memo).
    let direct = s.effects.ground && s.ground_table.is_none() && s.reflection_cache.is_none();
    let subband_hz: Vec<f64> = bands
        .iter()
        .flat_map(|band| (0..nb).map(move |hh| fc(band) * subband_w.powi(hh as i32 - m)))
        .collect();
    let mut evaluator: Option<SubbandFactors> = None;
    let mut shared = if direct {
        let pgs: Vec<ground_memo::PointGround> = points
            .iter()
            .map(|p| point_ground(p, atm, s, &mut obs_memo))
            .collect();
        let freqs = ground_memo::frequencies_id(&subband_hz);
        let keys = pgs
            .iter()
            .map(|pg| {
                let geo = pg.geometry.as_ref().ok()?;
                Some(ground_memo::point_key(pg, geo, freqs))
            })
            .collect();
        ground_memo::share(keys, |i| {
            let (pg, geo) = (&pgs[i], pgs[i].geometry.as_ref().ok()?);
            let e = evaluator_for(&mut evaluator, &pg.ground, pg.sound_speed_m_s, &subband_hz);
            let mut g = Vec::with_capacity(subband_hz.len());
            e.factors(geo, &mut g).ok()?;
            Some(g)
        })
    } else {
        Vec::new()
    }
    .into_iter();
    // Eq (14)'s factors likewise (not the footprint's vectorised form).
    let mut shared_abs = match absorption {
        Some(abs) if s.effects.absorption && !s.use_cache => {
            let words = alpha_weights
                .iter()
                .flat_map(|&(i0, w)| [i0 as u64, w.to_bits()])
                .collect();
            let id = ground_memo::intern(words);
            let mut paths = Vec::with_capacity(points.len());
            let keys = points
                .iter()
                .map(|p| {
                    let mut pa = Vec::new();
                    let path = absorption_path(p, s, abs, &mut pa);
                    let k = ground_memo::absorption_key(id, path, &pa);
                    paths.push((path, pa));
                    Some(k)
                })
                .collect();
            ground_memo::share(keys, |i| {
                let mut a = Vec::with_capacity(alpha_weights.len());
                absorption_factors(&paths[i].1, &alpha_weights, paths[i].0, &mut a);
                Some(a)
            })
        }
        _ => Vec::new(),
    }
    .into_iter();
    for p in points {
        let (pre, pre_abs) = (shared.next(), shared_abs.next());
        total.iter_mut().for_each(|x| *x = 0.0);
        for t in sources {
            t.at(
                p.emission_time_s,
                p.polar_deg,
                p.azimuth_deg,
                s.interpolate_in_db,
                &mut buf,
            );
            for (a, b) in total.iter_mut().zip(&buf) {
                *a += b;
            }
        }
        if let (Some(sh), Some(cols)) = (shielding, &shield_columns) {
            sh.apply(p.emission_time_s, cols, &mut total);
        }
        let r = p.distance_m;
        let h = p.observer_height_m;
        let gamma = p.elevation_deg.to_radians();
        let z_s = (r * gamma.sin() + h).max(0.0); // eq (4)
                                                  // An observer's points share its height: its state is looked up once.
        let obs = observer_state(atm, h, &mut obs_memo);
        let src = atm.at_altitude(ground_alt + z_s);
        // Eq (2): spreading and impedance.
        let spread =
            (obs.impedance_kg_m2_s / src.impedance_kg_m2_s) * (s.source_radius_m / r).powi(2);
        total.iter_mut().for_each(|x| *x *= spread);
        if let Some(inst) = s.lateral {
            let (l, depression) = crate::lateral::lateral_geometry(r, p.polar_deg, p.azimuth_deg);
            let dl = crate::lateral::level_change_db(inst, p.elevation_deg, depression, l);
            let k = 10f64.powf(dl / 10.0);
            total.iter_mut().for_each(|x| *x *= k);
        }
        if !(s.effects.absorption || s.effects.ground) {
            out.push(total.clone());
            continue;
        }
        if s.use_cache {
            split_subbands_fast(&total, nb, &mut sub);
        } else {
            split_subbands(&total, nb, &mut sub);
        }
        if s.effects.absorption {
            let abs = absorption.ok_or_else(|| {
                Error::input("PRO: absorption is on but no absorption table is bound")
            })?;
            if s.use_cache {
                abs.path_average(h, z_s, &mut path_alpha);
                let path = (r - s.source_radius_m).max(0.0);
                // ln ᾱ per table band once; each subband then costs two exp.
                ln_alpha.clear();
                ln_alpha.extend(path_alpha.iter().map(|a| {
                    if *a > 0.0 {
                        a.ln()
                    } else {
                        f64::NEG_INFINITY
                    }
                }));
                let k_att = -path * std::f64::consts::LN_10 / 10.0;
                // The footprint's form: the same α and eq (14), the
                // exponentials four at a time (crate::vmath).
                att.clear();
                att.extend(alpha_weights.iter().map(|&(i0, w)| {
                    let (a0, a1) = (
                        path_alpha[i0],
                        path_alpha[(i0 + 1).min(path_alpha.len() - 1)],
                    );
                    if w != 0.0 && a0 > 0.0 && a1 > 0.0 {
                        ln_alpha[i0] + w * (ln_alpha[i0 + 1] - ln_alpha[i0])
                    } else {
                        0.0
                    }
                }));
                crate::vmath::exp_in_place(&mut att);
                for (x, &(i0, w)) in att.iter_mut().zip(&alpha_weights) {
                    let (a0, a1) = (
                        path_alpha[i0],
                        path_alpha[(i0 + 1).min(path_alpha.len() - 1)],
                    );
                    let alpha = if w == 0.0 {
                        a0
                    } else if a0 > 0.0 && a1 > 0.0 {
                        *x
                    } else {
                        a0 + w * (a1 - a0)
                    };
                    *x = k_att * alpha;
                }
                crate::vmath::exp_in_place(&mut att);
                for (x, a) in sub.iter_mut().zip(&att) {
                    *x *= a; // eq (14)
                }
            } else {
                let (have, key) = ground_memo::take(pre_abs);
                let att = match have {
                    Some(a) => a,
                    None => {
                        let path = absorption_path(p, s, abs, &mut path_alpha);
                        let mut a = Vec::with_capacity(alpha_weights.len());
                        absorption_factors(&path_alpha, &alpha_weights, path, &mut a);
                        let a = std::sync::Arc::new(a);
                        if let Some(k) = key {
                            ground_memo::insert(k, a.clone());
                        }
                        a
                    }
                };
                for (x, a) in sub.iter_mut().zip(att.iter()) {
                    *x *= a; // eq (14)
                }
            }
        }
        if s.effects.ground {
            let geo =
                reflection_geometry_from_elevation(r, gamma.max(-std::f64::consts::FRAC_PI_2), h)
                    .map_err(|e| {
                    Error::run(format!(
                        "PRO ground geometry at t = {} s: {e}",
                        p.reception_time_s
                    ))
                })?;
            let mut g_eff = s.ground;
            g_eff.air_density_kg_m3 = obs.density_kg_m3;
            let c = obs.sound_speed_m_s;
            if direct {
                let (have, key) = match pre {
                    Some(ground_memo::Shared::Have(g)) => (Some(g), None),
                    Some(ground_memo::Shared::Theirs(k)) => (ground_memo::wait(&k), Some(k)),
                    _ => (None, None),
                };
                let g = match have {
                    Some(g) => g,
                    None => {
                        let mut g = Vec::with_capacity(subband_hz.len());
                        evaluator_for(&mut evaluator, &g_eff, c, &subband_hz)
                            .factors(&geo, &mut g)
                            .map_err(|(j, e)| {
                                Error::run(format!(
                                    "PRO ground effect at t = {} s, {:.1} Hz: {e}",
                                    p.reception_time_s, subband_hz[j]
                                ))
                            })?;
                        let g = std::sync::Arc::new(g);
                        if let Some(k) = key {
                            ground_memo::insert(k, g.clone());
                        }
                        g
                    }
                };
                sub.iter_mut().zip(g.iter()).for_each(|(x, g)| *x *= g); // eq (21)
            } else {
                crate::ground_table::ground_by_table_or_cache(
                    &mut sub,
                    &mut g_cached,
                    &subband_hz,
                    &geo,
                    &g_eff,
                    c,
                    s,
                )
                .map_err(|(f, e)| {
                    Error::run(format!(
                        "PRO ground effect at t = {} s, {f:.1} Hz: {e}",
                        p.reception_time_s
                    ))
                })?;
            }
        }
        // Eq (22): recombine.
        let spectrum: Vec<f64> = (0..nbands)
            .map(|i| sub[i * nb..(i + 1) * nb].iter().sum())
            .collect();
        out.push(spectrum);
    }
    Ok(out)
}

/// A point's path averages ᾱ by table band (eq 13) into `path_alpha`, and
/// its path length r − r_s (eq 14).
fn absorption_path(
    p: &PathPoint,
    s: &ProSettings,
    abs: &AbsorptionTable,
    path_alpha: &mut Vec<f64>,
) -> f64 {
    let (r, h) = (p.distance_m, p.observer_height_m);
    let gamma = p.elevation_deg.to_radians();
    let z_s = (r * gamma.sin() + h).max(0.0); // eq (4)
    abs.path_average(h, z_s, path_alpha);
    (r - s.source_radius_m).max(0.0)
}

/// Eq (14)'s factor of each subband, exp(−ᾱ (r − r_s) ln 10/10), with ᾱ
/// at each subband from the path averages by table band (`weights`: the
/// subband's lower table band and weight in ln f; ln ᾱ interpolated,
/// ᾱ where a value is zero).
fn absorption_factors(path_alpha: &[f64], weights: &[(usize, f64)], path: f64, out: &mut Vec<f64>) {
    // ln ᾱ per table band once; each subband then costs two exp.
    let ln_alpha: Vec<f64> = path_alpha
        .iter()
        .map(|a| if *a > 0.0 { a.ln() } else { f64::NEG_INFINITY })
        .collect();
    let k_att = -path * std::f64::consts::LN_10 / 10.0;
    out.clear();
    for &(i0, w) in weights {
        let (a0, a1) = (
            path_alpha[i0],
            path_alpha[(i0 + 1).min(path_alpha.len() - 1)],
        );
        let alpha = if w == 0.0 {
            a0
        } else if a0 > 0.0 && a1 > 0.0 {
            (ln_alpha[i0] + w * (ln_alpha[i0 + 1] - ln_alpha[i0])).exp()
        } else {
            a0 + w * (a1 - a0)
        };
        out.push((k_att * alpha).exp());
    }
}

/// The evaluator for the observer state (an observer's points share it,
/// so it is built once per observer).
fn evaluator_for<'e>(
    slot: &'e mut Option<SubbandFactors>,
    g: &GroundEffect,
    c: f64,
    subband_hz: &[f64],
) -> &'e SubbandFactors {
    if slot.as_ref().is_some_and(|e| !e.is_for(g, c)) {
        *slot = None;
    }
    slot.get_or_insert_with(|| SubbandFactors::new(g, subband_hz, c))
}

/// A point's ground, sound speed and reflection geometry, as the main loop
/// of [`received_spectra_shielded`] takes them.
fn point_ground(
    p: &PathPoint,
    atm: &Atmosphere,
    s: &ProSettings,
    obs_memo: &mut Option<(f64, atmosphere::AmbientState)>,
) -> ground_memo::PointGround {
    let (r, h) = (p.distance_m, p.observer_height_m);
    let obs = observer_state(atm, h, obs_memo);
    let mut ground = s.ground;
    ground.air_density_kg_m3 = obs.density_kg_m3;
    let gamma = p.elevation_deg.to_radians();
    ground_memo::PointGround {
        ground,
        sound_speed_m_s: obs.sound_speed_m_s,
        geometry: reflection_geometry_from_elevation(r, gamma.max(-std::f64::consts::FRAC_PI_2), h),
    }
}

/// The atmosphere at the observer's height; an observer's points share
/// it, so it is looked up once.
fn observer_state(
    atm: &Atmosphere,
    h: f64,
    memo: &mut Option<(f64, atmosphere::AmbientState)>,
) -> atmosphere::AmbientState {
    match *memo {
        Some((hm, st)) if hm.to_bits() == h.to_bits() => st,
        _ => {
            let st = atm.at_altitude(atm.ground_altitude_m() + h);
            *memo = Some((h, st));
            st
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ᾱ at a subband frequency from a table of ARP 866A band values: with
    /// `arp866a` the 5–10 kHz entries stand at the ARP's evaluation
    /// frequencies, so a table holding α = C f0² (f0 = 4500, 5600, 7100,
    /// 9000 Hz) gives back C f² at any frequency between them (ln–ln
    /// interpolation is exact for a power law), and f0 itself lands on its
    /// band's entry.
    #[test]
    fn arp866a_table_values_stand_at_their_evaluation_frequencies() {
        let bands: Vec<Band> = [3150.0, 4000.0, 5000.0, 6300.0, 8000.0, 10000.0]
            .iter()
            .map(|f| Band::from_hz(*f).unwrap())
            .collect();
        let c = 3.0e-10;
        let f_eval = |b: &Band| crate::absorption::arp866a_evaluation_frequency(b.nominal_hz);
        let table: Vec<f64> = bands.iter().map(|b| c * f_eval(b).powi(2)).collect();
        assert_eq!(f_eval(&bands[2]), 4500.0);
        assert_eq!(alpha_position(&bands, 4500.0, true, true), (2, 0.0));
        assert_eq!(alpha_position(&bands, 7100.0, true, true), (4, 0.0));
        let interp = |(i, w): (usize, f64)| {
            let j = (i + 1).min(table.len() - 1);
            (table[i].ln() + w * (table[j].ln() - table[i].ln())).exp()
        };
        for f in [4200.0, 5000.0, 5500.0, 6300.0, 7943.3, 8500.0] {
            let a = interp(alpha_position(&bands, f, true, true));
            assert!((a / (c * f * f) - 1.0).abs() < 1e-12, "{f} Hz: {a}");
        }
        // Without it the 5000 Hz band's value (computed at 4500 Hz) is read
        // at 5000 Hz: 19 % low there.
        let a = interp(alpha_position(&bands, 5000.0, true, false));
        assert!((a / (c * 5000.0 * 5000.0) - 0.81).abs() < 1e-12, "{a}");
        // A NaN frequency (gone wrong upstream) reaches the result as NaN
        // instead of panicking on the bracket.
        let (i, w) = alpha_position(&bands, f64::NAN, true, true);
        assert!(i < bands.len() - 1 && w.is_nan());
        // Below 4 kHz nothing changes.
        assert_eq!(
            alpha_position(&bands, 3500.0, true, true),
            alpha_position(&bands, 3500.0, true, false)
        );
    }
}
