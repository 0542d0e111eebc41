//! Narrow-band tones through propagation (PRO's optional `tones` input;
//! issue 14).
//!
//! A source module that predicts discrete tones (FAN, manual 8.1: the
//! rotor–stator tones at h·f_b) also writes them as a narrow-band table,
//! one row per tone line at each source time and angle:
//! `source_time_s, theta_deg, [path,] harmonic, frequency_hz, spl_db`
//! (or `msp_pa2`), mean-square pressure at the source radius, all engines
//! together (FAN's `fan_tones`). PRO carries each line at its own
//! frequency f and adds it to the received 1/3-octave band that contains
//! f, so that the band spectrum, and LEV's tone correction on it, see the
//! tone where it is and attenuated as a tone of that frequency, not as a
//! share of a band split into subbands.
//!
//! Per geometry point (manual 5.1, with f the line's frequency):
//! 1. the line's ⟨p²⟩ and f interpolated at (t_e, θ) of the point, bilinear
//!    in ⟨p²⟩ and in f, held at the table's edges (as the source table);
//! 2. spherical spreading and impedance, eq (2), and AIR 5662 lateral
//!    attenuation if set, exactly as for the bands;
//! 3. shielding of the band that contains f, if bound;
//! 4. absorption, eq (14), with ᾱ(f): the path average of eq (13)
//!    interpolated at f as for a subband (ln ᾱ linear in ln f, with the
//!    same `band_frequencies` and `absorption_table_frequencies`);
//! 5. ground effect, eq (18) of GRA at the single frequency f (no band
//!    averaging: a tone is coherent; the incoherence constant still
//!    applies), with ρ and c at the observer; always evaluated directly,
//!    whatever `ground_method` (the GRA table and the reflection cache hold
//!    subband-averaged factors);
//! 6. the result added to the band whose exact edges 10^((n ∓ ½)/10)
//!    contain f (lower edge inclusive), the rule FAN uses with its default
//!    `tone_filter_width = 1`. A line outside the received bands is dropped
//!    (PRO warns how many).
//!
//! Frequencies are not Doppler-shifted here: FAN already gives each tone at
//! h·B N/(1 − M∞ cos θ), the frequency heard at polar angle θ (8.1). A tone
//! table from elsewhere must do the same.
//!
//! The band source tables bound with the tones must not contain the tones
//! again: with FAN, bind `fan_inlet_broadband` (and
//! `fan_combination_tones`) with `tones = "fan_tones"` and `tone_path =
//! "inlet"`, not `fan_inlet`. With effects = "none" the two routes give the
//! same energy at every point (spreading does not depend on frequency;
//! tests/tones.rs). FPT (footprints) and SUP do not read tone tables.

use anopp_core::bands::Band;
use anopp_core::constants::P_REF;
use anopp_core::grid::bracket;
use anopp_core::schema;
use anopp_core::table::Table;
use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

use crate::ground::reflection_geometry_from_elevation;
use crate::pro::{alpha_position, AbsorptionTable, PathPoint, ProSettings};
use crate::shielding::ObserverShielding;

/// Tone lines on a (source time, θ) grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ToneTable {
    pub times: Vec<f64>,
    pub thetas: Vec<f64>,
    /// (path, harmonic) of each line, in order of first appearance.
    pub lines: Vec<(String, i64)>,
    /// Index (t·nθ + θ)·n_lines + line.
    pub frequency_hz: Vec<f64>,
    /// Mean-square pressure at the source radius, Pa², same index.
    pub msp: Vec<f64>,
}

fn unique_sorted(v: &[f64]) -> Vec<f64> {
    let mut u = v.to_vec();
    u.sort_by(f64::total_cmp);
    u.dedup();
    u
}

impl ToneTable {
    /// Read a tone table; `path` keeps only the lines whose `path` is this.
    pub fn from_table(t: &Table, path: Option<&str>) -> Result<ToneTable> {
        if t.has(schema::PHI_DEG) {
            return Err(Error::input(format!(
                "{}: a tone table is axisymmetric here: it has a `phi_deg` column",
                t.origin
            )));
        }
        let time = t.real(schema::SOURCE_TIME_S)?;
        let theta = t.real(schema::THETA_DEG)?;
        let harmonic = t.real(schema::HARMONIC)?;
        let freq = t.real(schema::FREQUENCY_HZ)?;
        let paths: Vec<String> = if t.has(schema::PATH) {
            t.text(schema::PATH)?.to_vec()
        } else {
            if let Some(p) = path {
                return Err(Error::input(format!(
                    "{}: tone_path = \"{p}\" but the tone table has no `path` column",
                    t.origin
                )));
            }
            vec![String::new(); t.rows()]
        };
        let msp: Vec<f64> = if t.has(schema::MSP_PA2) {
            t.real(schema::MSP_PA2)?.to_vec()
        } else {
            t.real(schema::SPL_DB)?
                .iter()
                .map(|l| P_REF * P_REF * 10f64.powf(l / 10.0))
                .collect()
        };
        let keep: Vec<usize> = (0..t.rows())
            .filter(|&r| path.is_none_or(|p| paths[r] == p))
            .collect();
        if keep.is_empty() {
            return Err(Error::input(format!(
                "{}: no tone rows{}",
                t.origin,
                path.map(|p| format!(" with path \"{p}\""))
                    .unwrap_or_default()
            )));
        }
        for &r in &keep {
            let bad = |what: &str, v: f64| {
                Error::input(format!(
                    "{}: {}: `{what}` = {v}: expected a finite number{}",
                    t.origin,
                    t.row_label(r),
                    if what == schema::FREQUENCY_HZ {
                        " > 0"
                    } else {
                        ""
                    }
                ))
            };
            if !(freq[r].is_finite() && freq[r] > 0.0) {
                return Err(bad(schema::FREQUENCY_HZ, freq[r]));
            }
            if !(msp[r].is_finite() && msp[r] >= 0.0) {
                return Err(bad("spl_db / msp_pa2", msp[r]));
            }
            if !(time[r].is_finite() && theta[r].is_finite() && harmonic[r].is_finite()) {
                return Err(Error::input(format!(
                    "{}: {}: source time, θ and harmonic must be finite",
                    t.origin,
                    t.row_label(r)
                )));
            }
        }
        let kt: Vec<f64> = keep.iter().map(|&r| time[r]).collect();
        let kth: Vec<f64> = keep.iter().map(|&r| theta[r]).collect();
        let times = unique_sorted(&kt);
        let thetas = unique_sorted(&kth);
        let mut lines: Vec<(String, i64)> = Vec::new();
        let mut line_of = Vec::with_capacity(keep.len());
        for &r in &keep {
            let key = (paths[r].clone(), harmonic[r].round() as i64);
            let i = match lines.iter().position(|l| *l == key) {
                Some(i) => i,
                None => {
                    lines.push(key);
                    lines.len() - 1
                }
            };
            line_of.push(i);
        }
        let (nt, nth, nl) = (times.len(), thetas.len(), lines.len());
        let n = nt * nth * nl;
        if keep.len() != n {
            return Err(Error::input(format!(
                "{}: {} tone rows, but {nt} times × {nth} θ × {nl} lines need {n} (every line at every time and angle)",
                t.origin,
                keep.len()
            )));
        }
        let mut f = vec![f64::NAN; n];
        let mut p = vec![f64::NAN; n];
        for (k, &r) in keep.iter().enumerate() {
            let it = anopp_core::grid::node_index(&times, time[r]);
            let ith = anopp_core::grid::node_index(&thetas, theta[r]);
            let idx = (it * nth + ith) * nl + line_of[k];
            if !f[idx].is_nan() {
                return Err(Error::input(format!(
                    "{}: {} repeats a tone line",
                    t.origin,
                    t.row_label(r)
                )));
            }
            f[idx] = freq[r];
            p[idx] = msp[r];
        }
        Ok(ToneTable {
            times,
            thetas,
            lines,
            frequency_hz: f,
            msp: p,
        })
    }

    /// Frequency and ⟨p²⟩ of every line at (t, θ): bilinear, held at the
    /// edges.
    pub fn at(&self, t: f64, theta: f64, freq: &mut [f64], msp: &mut [f64]) {
        let nl = self.lines.len();
        let nth = self.thetas.len();
        let (it, wt) = bracket(&self.times, t);
        let (ith, wth) = bracket(&self.thetas, theta);
        freq.iter_mut().for_each(|x| *x = 0.0);
        msp.iter_mut().for_each(|x| *x = 0.0);
        for (dt, w_t) in [(0, 1.0 - wt), (1, wt)] {
            for (dth, w_th) in [(0, 1.0 - wth), (1, wth)] {
                let w = w_t * w_th;
                if w == 0.0 {
                    continue;
                }
                let base = ((it + dt) * nth + ith + dth) * nl;
                for l in 0..nl {
                    freq[l] += w * self.frequency_hz[base + l];
                    msp[l] += w * self.msp[base + l];
                }
            }
        }
    }
}

/// Index of the band whose exact edges 10^((n ∓ ½)/10) contain f, lower
/// edge inclusive: n = ⌊10 lg f + ½⌋ (computed from n rather than from the
/// two edges, which as floating-point numbers can leave a gap of one ulp).
pub fn band_containing(bands: &[Band], f: f64) -> Option<usize> {
    if !(f.is_finite() && f > 0.0) {
        return None;
    }
    let n = (10.0 * f.log10() + 0.5).floor() as i32;
    bands.iter().position(|b| b.n == n)
}

/// Add the received tones to one observer's band spectra (Pa², one row per
/// point, bands of the source tables). Returns the number of
/// (point, line) pairs with energy that fell outside the bands.
#[allow(clippy::too_many_arguments)]
pub fn add_received_tones(
    spectra: &mut [Vec<f64>],
    tones: &ToneTable,
    bands: &[Band],
    points: &[PathPoint],
    atm: &Atmosphere,
    absorption: Option<&AbsorptionTable>,
    s: &ProSettings,
    shielding: Option<&ObserverShielding>,
) -> Result<usize> {
    let shield_columns = shielding.map(|sh| sh.band_columns(bands)).transpose()?;
    let nl = tones.lines.len();
    let (mut freq, mut msp) = (vec![0.0; nl], vec![0.0; nl]);
    let mut path_alpha = Vec::new();
    let ground_alt = atm.ground_altitude_m();
    let mut dropped = 0;
    for (p, spectrum) in points.iter().zip(spectra.iter_mut()) {
        tones.at(p.emission_time_s, p.polar_deg, &mut freq, &mut msp);
        let r = p.distance_m;
        let h = p.observer_height_m;
        let gamma = p.elevation_deg.to_radians();
        let z_s = (r * gamma.sin() + h).max(0.0); // eq (4)
        let obs = atm.at_altitude(ground_alt + h);
        let src = atm.at_altitude(ground_alt + z_s);
        // Eq (2), and AIR 5662 if set: as for the bands.
        let mut k =
            (obs.impedance_kg_m2_s / src.impedance_kg_m2_s) * (s.source_radius_m / r).powi(2);
        if let Some(inst) = s.lateral {
            let (l, depression) = crate::lateral::lateral_geometry(r, p.polar_deg, p.azimuth_deg);
            k *= 10f64
                .powf(crate::lateral::level_change_db(inst, p.elevation_deg, depression, l) / 10.0);
        }
        let abs = if s.effects.absorption {
            let abs = absorption.ok_or_else(|| {
                Error::input("PRO: absorption is on but no absorption table is bound")
            })?;
            abs.path_average(h, z_s, &mut path_alpha);
            Some(abs)
        } else {
            None
        };
        let geo = if s.effects.ground {
            Some(
                reflection_geometry_from_elevation(r, gamma.max(-std::f64::consts::FRAC_PI_2), h)
                    .map_err(|e| {
                    Error::run(format!(
                        "PRO ground geometry at t = {} s: {e}",
                        p.reception_time_s
                    ))
                })?,
            )
        } else {
            None
        };
        let mut g_eff = s.ground;
        g_eff.air_density_kg_m3 = obs.density_kg_m3;
        for l in 0..nl {
            if msp[l] <= 0.0 {
                continue;
            }
            let f = freq[l];
            let Some(j) = band_containing(bands, f) else {
                dropped += 1;
                continue;
            };
            let mut m = msp[l] * k;
            if let (Some(sh), Some(cols)) = (shielding, &shield_columns) {
                let mut one = [m];
                sh.apply(p.emission_time_s, &cols[j..=j], &mut one);
                m = one[0];
            }
            if let Some(abs) = abs {
                let (i0, w) = alpha_position(
                    &abs.bands,
                    f,
                    s.nominal_frequencies,
                    s.absorption_table_arp866a,
                );
                let a0 = path_alpha[i0];
                let a1 = path_alpha[(i0 + 1).min(path_alpha.len() - 1)];
                let alpha = if w == 0.0 {
                    a0
                } else if a0 > 0.0 && a1 > 0.0 {
                    (a0.ln() + w * (a1.ln() - a0.ln())).exp()
                } else {
                    a0 + w * (a1 - a0)
                };
                let path = (r - s.source_radius_m).max(0.0);
                m *= (-path * alpha * std::f64::consts::LN_10 / 10.0).exp(); // eq (14)
            }
            if let Some(geo) = &geo {
                m *= g_eff
                    .point_factor(
                        f,
                        geo.r_direct_m,
                        geo.path_difference_m,
                        geo.incidence_angle_rad,
                        obs.sound_speed_m_s,
                    )
                    .map_err(|e| {
                        Error::run(format!(
                            "PRO ground effect of a tone at t = {} s, {f:.1} Hz: {e}",
                            p.reception_time_s
                        ))
                    })?;
            }
            spectrum[j] += m;
        }
    }
    Ok(dropped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::GroundEffect;
    use crate::pro::Effects;
    use anopp_core::table::Column;
    use anopp_core::units::Dim;

    fn atm() -> Atmosphere {
        atmosphere::atmosphere(&atmosphere::AtmosphereInput {
            ground_altitude_m: 0.0,
            ground_pressure_pa: 101_325.0,
            delta_h_m: 10.0,
            levels: atmosphere::isa_levels(0.0, 0.0, 3000.0, 70.0),
        })
        .unwrap()
    }

    fn settings(absorption: bool, ground: bool) -> ProSettings {
        ProSettings {
            effects: Effects { absorption, ground },
            source_radius_m: 0.3048,
            subbands: 5,
            ground: GroundEffect::default(),
            ground_table: None,
            interpolate_in_db: false,
            absorption_at_subbands: true,
            absorption_table_arp866a: false,
            nominal_frequencies: true,
            use_cache: false,
            reflection_cache: None,
            lateral: None,
        }
    }

    fn bands() -> Vec<Band> {
        [1600.0, 2000.0, 2500.0]
            .iter()
            .map(|f| Band::from_hz(*f).unwrap())
            .collect()
    }

    /// One line (`inlet`, harmonic 1) at two source times and one angle.
    fn tone_table(freqs: [f64; 2], spl: [f64; 2]) -> Table {
        Table::new("tones.csv")
            .with(Column::real("source_time", Dim::Time, vec![0.0, 10.0]))
            .with(Column::real("theta", Dim::Angle, vec![90.0, 90.0]))
            .with(Column::text("path", vec!["inlet".into(), "inlet".into()]))
            .with(Column::real("harmonic", Dim::None, vec![1.0, 1.0]))
            .with(Column::real("frequency", Dim::Frequency, freqs.to_vec()))
            .with(Column::real("spl", Dim::Decibel, spl.to_vec()))
    }

    fn point(t: f64, r: f64, elevation_deg: f64) -> PathPoint {
        PathPoint {
            reception_time_s: t + r / 340.0,
            emission_time_s: t,
            distance_m: r,
            polar_deg: 90.0,
            azimuth_deg: 0.0,
            elevation_deg,
            observer_height_m: 1.2,
        }
    }

    fn msp(spl: f64) -> f64 {
        P_REF * P_REF * 10f64.powf(spl / 10.0)
    }

    /// A pure tone: spherical spreading, impedance and absorption at the
    /// tone's frequency, eqs (2), (13), (14) in closed form, with a table
    /// whose ground-to-altitude averages are constant (so the path average
    /// is that constant) and the tone at the 2000 Hz band's frequency.
    #[test]
    fn pure_tone_gets_spreading_impedance_and_absorption_at_its_frequency() {
        let atm = atm();
        let b = bands();
        let alpha = [0.0095, 0.0119, 0.0151]; // dB/m, 1600, 2000, 2500 Hz
        let abs = AbsorptionTable {
            heights_m: vec![0.0, 3000.0],
            bands: b.clone(),
            avg: vec![alpha.to_vec(), alpha.to_vec()],
        };
        let tones =
            ToneTable::from_table(&tone_table([2000.0, 2000.0], [130.0, 130.0]), None).unwrap();
        let (r, el) = (500.0, 30.0);
        let p = point(5.0, r, el);
        let s = settings(true, false);
        let mut spectra = vec![vec![0.0; 3]];
        let dropped =
            add_received_tones(&mut spectra, &tones, &b, &[p], &atm, Some(&abs), &s, None).unwrap();
        assert_eq!(dropped, 0);
        let z_s = r * el.to_radians().sin() + 1.2;
        let rho_c = |z: f64| atm.at_altitude(z).impedance_kg_m2_s;
        let expect = msp(130.0)
            * (rho_c(1.2) / rho_c(z_s))
            * (0.3048 / r).powi(2)
            * 10f64.powf(-alpha[1] * (r - 0.3048) / 10.0);
        assert!(
            (spectra[0][1] / expect - 1.0).abs() < 1e-12,
            "{:?} vs {expect}",
            spectra[0]
        );
        assert_eq!(spectra[0][0], 0.0);
        assert_eq!(spectra[0][2], 0.0);
        // The received level in dB: 130 − 20 lg(r/r_s) − α (r − r_s) + impedance.
        let l = 10.0 * (spectra[0][1] / (P_REF * P_REF)).log10();
        let closed = 130.0 - 20.0 * (r / 0.3048).log10() - alpha[1] * (r - 0.3048)
            + 10.0 * (rho_c(1.2) / rho_c(z_s)).log10();
        assert!((l - closed).abs() < 1e-9, "{l} vs {closed}");
    }

    /// A tone just below a band's upper edge stays in that band; just
    /// above, it is in the next (the rule of FAN's `tone_filter_width` = 1).
    #[test]
    fn tone_near_a_band_edge_lands_in_the_band_that_contains_it() {
        let atm = atm();
        let b = bands();
        let edge = b[1].edges_hz().1; // 2000 Hz band's upper edge, 2238.7 Hz
        let s = settings(false, false);
        // The tones received at one point: how many were dropped, the spectrum.
        let received = |tones: &ToneTable| {
            let mut spectra = vec![vec![0.0; 3]];
            let p = [point(5.0, 300.0, 20.0)];
            let n = add_received_tones(&mut spectra, tones, &b, &p, &atm, None, &s, None).unwrap();
            (n, spectra.remove(0))
        };
        for (f, band) in [
            (edge * 0.999, 1),
            (edge * 1.001, 2),
            (edge * (1.0 + 1e-12), 2),
        ] {
            let tones =
                ToneTable::from_table(&tone_table([f, f], [120.0, 120.0]), Some("inlet")).unwrap();
            let (_, spectrum) = received(&tones);
            for (j, x) in spectrum.iter().enumerate() {
                assert_eq!(*x > 0.0, j == band, "{f} Hz: {spectrum:?}");
            }
        }
        assert_eq!(
            band_containing(&b, b[0].edges_hz().0 * (1.0 + 1e-12)),
            Some(0)
        );
        assert_eq!(band_containing(&b, 1600.0), Some(0));
        assert_eq!(band_containing(&b, b[2].edges_hz().1 * (1.0 + 1e-12)), None);
        // Outside the bands: dropped and counted.
        let tones =
            ToneTable::from_table(&tone_table([9000.0, 9000.0], [120.0, 120.0]), None).unwrap();
        let (n, spectrum) = received(&tones);
        assert_eq!(n, 1);
        assert!(spectrum.iter().all(|x| *x == 0.0));
    }

    /// Between source times the line's frequency and ⟨p²⟩ are linear.
    #[test]
    fn lines_interpolate_linearly_in_frequency_and_energy() {
        let t = ToneTable::from_table(&tone_table([2000.0, 2200.0], [100.0, 110.0]), None).unwrap();
        let (mut f, mut m) = (vec![0.0], vec![0.0]);
        t.at(2.5, 90.0, &mut f, &mut m);
        assert!((f[0] - 2050.0).abs() < 1e-9);
        assert!((m[0] / (0.75 * msp(100.0) + 0.25 * msp(110.0)) - 1.0).abs() < 1e-12);
        t.at(20.0, 45.0, &mut f, &mut m); // held at the edges
        assert!((f[0] - 2200.0).abs() < 1e-9);
    }

    #[test]
    fn bad_tone_tables_are_errors() {
        let mut t = tone_table([2000.0, -1.0], [100.0, 100.0]);
        let e = ToneTable::from_table(&t, None).unwrap_err().to_string();
        assert!(e.contains("frequency_hz"), "{e}");
        t = tone_table([2000.0, 2000.0], [100.0, 100.0]);
        let e = ToneTable::from_table(&t, Some("discharge"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no tone rows"), "{e}");
        // A line missing at one time.
        let t = Table::new("tones.csv")
            .with(Column::real("source_time", Dim::Time, vec![0.0, 0.0, 10.0]))
            .with(Column::real("theta", Dim::Angle, vec![90.0; 3]))
            .with(Column::real("harmonic", Dim::None, vec![1.0, 2.0, 1.0]))
            .with(Column::real(
                "frequency",
                Dim::Frequency,
                vec![2000.0, 4000.0, 2000.0],
            ))
            .with(Column::real("spl", Dim::Decibel, vec![100.0; 3]));
        let e = ToneTable::from_table(&t, None).unwrap_err().to_string();
        assert!(e.contains("every line at every time"), "{e}");
    }
}
