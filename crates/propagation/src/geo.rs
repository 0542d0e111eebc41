//! Geometry Module, GEO (manual 2.2, with NOTES 2.2): source-to-observer
//! vectors in the source coordinate systems, on an even reception-time grid.
//!
//! Table I (2.2): Δt 0.1 – 2 s (default 0.5 s), ΔdB 10 – 30 (20),
//! t_1 ≥ 0 (0), t_n ≤ 1e5 s (1e5). A_w, k, m_0 (the thinning of eq 1) and
//! Δθ (the directivity-step limit) are not parameters here: the path is
//! interpolated linearly between its rows, never thinned, and every
//! reception time of the grid is solved exactly, so neither has anything to
//! guard against (NOTES 2.2 allows an equivalent that gives the same levels).
//!
//! # Method
//! Observer in flight axes by eq (2), observer vector eq (3), direction
//! cosines eq (17), elevation γ = arcsin n_r,3 (eq 21, positive with the
//! aircraft above), rotation into a source system by eqs (22)–(25), polar
//! angle θ = arccos n_s,1 (eq 26) and azimuth φ = atan2(n_s,2, n_s,3) (eq 27).
//! Emission time: t_o = t_e + r(t_e)/c̄ (eq 20), with c̄ the mean sound speed
//! between the observer's and the source's altitude (from ATM's ground-
//! referenced means, eq 2.1-16); t_o(t_e) increases strictly for subsonic
//! flight, so each grid point's t_e is found by bracketing on the path and
//! bisection to 1e-10 s.
//!
//! Time window: the closest approach r_min (over the path, with the
//! projection of eqs 6–8 inside each segment), r_max = 10^(ΔdB/20) r_min
//! (eq 9), and the contiguous stretch of emission times around it with
//! r ≤ r_max, clipped to [t_1, t_n] and to the path. The reception grid is
//! anchored at the reception time of the closest approach (as ANOPP's STCA
//! output is) or at t = 0 (`time_anchor = "zero"`), and holds every
//! t_anchor + kΔt inside the window.
//!
//! The deck module (parameters, tables) is `modules::geo`.

use std::f64::consts::PI;

use anopp_core::{Error, Result};
use atmosphere::Atmosphere;

/// The one flight-path type, shared with the trajectory side (issue 12).
pub use anopp_core::flight_path::FlightPath;

// The settings readers FPT shares with GEO's deck module.
pub use crate::modules::geo::{
    geometry_options, observers_from_params, systems_from_params, WINDOW_PARAMS,
};

/// An observer: name, x and y (observer axes), height above ground, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Observer {
    pub name: String,
    pub x_m: f64,
    pub y_m: f64,
    pub height_m: f64,
}

/// A source coordinate system relative to the body axes.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceSystem {
    pub name: String,
    /// Euler angles (ψ, θ, φ) relative to the body, rad; `None` for `wind`.
    pub euler_rad: Option<[f64; 3]>,
    /// Position offset from the aircraft reference point, body axes, m.
    pub offset_m: [f64; 3],
}

type Mat = [[f64; 3]; 3];

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn apply(a: &Mat, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

fn transpose(a: &Mat) -> Mat {
    [0, 1, 2].map(|i| [a[0][i], a[1][i], a[2][i]])
}

/// Eqs (22)–(25): the rotation T(Φ) T(Θ) T(Ψ) into axes with Euler angles
/// (ψ, θ, φ).
pub fn euler_rotation([psi, theta, phi]: [f64; 3]) -> Mat {
    let (sp, cp) = psi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sf, cf) = phi.sin_cos();
    let t_psi = [[cp, sp, 0.0], [-sp, cp, 0.0], [0.0, 0.0, 1.0]];
    let t_theta = [[ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]];
    let t_phi = [[1.0, 0.0, 0.0], [0.0, cf, sf], [0.0, -sf, cf]];
    mul(&t_phi, &mul(&t_theta, &t_psi))
}

/// One point of the geometry table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometryPoint {
    pub reception_time_s: f64,
    pub emission_time_s: f64,
    pub distance_m: f64,
    pub polar_deg: f64,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub source_height_m: f64,
}

/// Geometry settings (Table I of 2.2).
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryOptions {
    pub delta_t_s: f64,
    pub delta_db: f64,
    pub t_initial_s: f64,
    pub t_final_s: f64,
    pub anchor_at_closest_approach: bool,
}

struct Setup<'a> {
    path: &'a FlightPath,
    atm: &'a Atmosphere,
    obs: [f64; 3],
    obs_height: f64,
    offset: [f64; 3],
    /// The path row of the last lookup: an observer's lookups move along the
    /// path, so the next one is mostly in the same interval.
    row: std::cell::Cell<usize>,
}

impl Setup<'_> {
    /// Source position in flight axes at emission time t.
    fn source(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (p, body, wind) = self.path.at_near(t, &self.row);
        if self.offset == [0.0; 3] {
            // No offset to rotate (the footprint's systems): the same
            // position without three sin/cos pairs per call.
            return (p, body, wind);
        }
        let rb = euler_rotation(body);
        let d = apply(&transpose(&rb), self.offset);
        ([p[0] + d[0], p[1] + d[1], p[2] + d[2]], body, wind)
    }
    fn vector(&self, t: f64) -> [f64; 3] {
        let (s, _, _) = self.source(t);
        [self.obs[0] - s[0], self.obs[1] - s[1], self.obs[2] - s[2]]
    }
    fn distance(&self, t: f64) -> f64 {
        let v = self.vector(t);
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }
    /// `from`, the path rows strictly between it and `to` in the order
    /// met going from one to the other, and `to`.
    fn times_between(&self, from: f64, to: f64) -> Vec<f64> {
        let (lo, hi) = (from.min(to), from.max(to));
        let inner = self
            .path
            .time_s
            .iter()
            .copied()
            .filter(|t| *t > lo && *t < hi);
        let mut times = vec![from];
        if to > from {
            times.extend(inner);
        } else {
            times.extend(inner.rev());
        }
        times.push(to);
        times
    }

    /// Reception time of emission time t (eq 20).
    fn reception(&self, t: f64) -> f64 {
        // One source position for both the sound speed and the distance.
        let (s, _, _) = self.source(t);
        let g = self.atm.ground_altitude_m();
        let c = self
            .atm
            .mean_sound_speed_between(g + self.obs_height, g - s[2]);
        let v = [self.obs[0] - s[0], self.obs[1] - s[1], self.obs[2] - s[2]];
        t + (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() / c
    }
}

/// Closest approach (eqs 6–8): time of minimum distance over the path.
/// The distance at the path rows locates the nearest row; the minimum is
/// then refined by golden-section search in the segments either side of
/// it (exact for straight segments, where r(t) is unimodal).
fn closest_approach(s: &Setup, t_lo: f64, t_hi: f64) -> (f64, f64) {
    let times = s.times_between(t_lo, t_hi);
    let r: Vec<f64> = times.iter().map(|&t| s.distance(t)).collect();
    let k = (0..r.len())
        .min_by(|&a, &b| r[a].total_cmp(&r[b]))
        .unwrap_or(0);
    let mut best = (r[k], times[k]);
    let lo = k.saturating_sub(1);
    let hi = (k + 1).min(times.len() - 1);
    for w in times[lo..=hi].windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (s.distance(c), s.distance(d));
        for _ in 0..60 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = s.distance(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = s.distance(d);
            }
        }
        let t = 0.5 * (a + b);
        let rt = s.distance(t);
        if rt < best.0 {
            best = (rt, t);
        }
    }
    best
}

/// First time (searching from `from` towards `to`) at which r reaches r_max.
fn window_limit(s: &Setup, from: f64, to: f64, r_max: f64) -> f64 {
    let times = s.times_between(from, to);
    for w in times.windows(2) {
        if s.distance(w[1]) > r_max {
            let (mut a, mut b) = (w[0], w[1]);
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if s.distance(m) > r_max {
                    b = m;
                } else {
                    a = m;
                }
            }
            return a;
        }
    }
    to
}

/// Emission time of reception time t_o inside [lo, hi], where t_o(lo) ≤
/// t_o ≤ t_o(hi): regula falsi with the Illinois modification (t_o(t_e) is
/// nearly linear inside a path segment), to 1e-10 s.
fn emission_time(s: &Setup, t_o: f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (s.reception(a) - t_o, s.reception(b) - t_o);
    if fa >= 0.0 {
        return a;
    }
    if fb <= 0.0 {
        return b;
    }
    let mut side = 0;
    for _ in 0..100 {
        if b - a <= 1e-10 * (1.0 + a.abs()) {
            break;
        }
        let mut c = b - fb * (b - a) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = s.reception(c) - t_o;
        if fc == 0.0 {
            return c;
        }
        if fc < 0.0 {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (fa.abs().min(fb.abs())) < 1e-12 {
            return if fa.abs() < fb.abs() { a } else { b };
        }
    }
    0.5 * (a + b)
}

/// The geometry of one observer and source system (manual 2.2).
pub fn observer_geometry(
    path: &FlightPath,
    atm: &Atmosphere,
    observer: &Observer,
    system: &SourceSystem,
    opts: &GeometryOptions,
) -> Result<Vec<GeometryPoint>> {
    let grid = ReceptionGrid::new(path, atm, observer, system, opts)?;
    Ok((0..grid.len()).map(|i| grid.point(i)).collect())
}

/// The reception-time grid of one observer (the window of eqs 9–12) whose
/// points are solved one at a time, so that a caller needing only some of
/// them (the footprint's tails) pays only for those.
pub struct ReceptionGrid<'a> {
    s: Setup<'a>,
    system: &'a SourceSystem,
    anchor: f64,
    dt: f64,
    k0: i64,
    k1: i64,
    nodes: Vec<f64>,
    node_o: Vec<f64>,
}

impl<'a> ReceptionGrid<'a> {
    pub fn new(
        path: &'a FlightPath,
        atm: &'a Atmosphere,
        observer: &Observer,
        system: &'a SourceSystem,
        opts: &GeometryOptions,
    ) -> Result<ReceptionGrid<'a>> {
        let t_lo = opts.t_initial_s.max(path.time_s[0]);
        let t_hi = opts.t_final_s.min(path.time_s[path.time_s.len() - 1]);
        if !(t_hi > t_lo) {
            return Err(Error::input(format!(
                "GEO: no flight time between t_initial = {} s and t_final = {} s",
                opts.t_initial_s, opts.t_final_s
            )));
        }
        let s = Setup {
            path,
            atm,
            // Eq (2): (x, y, h) → (x, −y, −h).
            obs: [observer.x_m, -observer.y_m, -observer.height_m],
            obs_height: observer.height_m,
            offset: system.offset_m,
            row: std::cell::Cell::new(0),
        };
        let (r_min, t_min) = closest_approach(&s, t_lo, t_hi);
        if !(r_min > 0.0) {
            return Err(Error::input(format!(
                "GEO: observer `{}` lies on the flight path (zero distance at t = {t_min} s)",
                observer.name
            )));
        }
        let r_max = 10f64.powf(opts.delta_db / 20.0) * r_min; // eq (9)
        let t_start = window_limit(&s, t_min, t_lo, r_max);
        let t_end = window_limit(&s, t_min, t_hi, r_max);
        let (o_start, o_end) = (s.reception(t_start), s.reception(t_end));
        let anchor = if opts.anchor_at_closest_approach {
            s.reception(t_min)
        } else {
            0.0
        };
        let dt = opts.delta_t_s;
        let mut k0 = ((o_start - anchor) / dt - 1e-9).ceil() as i64;
        let mut k1 = ((o_end - anchor) / dt + 1e-9).floor() as i64;
        // An observer right under the path (on the runway) has a window only a
        // few metres long; keep at least three samples where the path allows,
        // so that EFF has a history to work on.
        let (o_lo, o_hi) = (s.reception(t_lo), s.reception(t_hi));
        while k1 - k0 < 2 {
            if anchor + (k0 - 1) as f64 * dt >= o_lo {
                k0 -= 1;
            } else if anchor + (k1 + 1) as f64 * dt <= o_hi {
                k1 += 1;
            } else {
                break;
            }
        }
        // The reception grid must stay a table that can be allocated.
        anopp_core::limits::check_rows(
            (k1 - k0) as f64,
            &format!("the reception-time grid of observer `{}`", observer.name),
            "GEO key `delta_t`",
        )?;
        let (t_start, t_end) = (t_start.min(t_min), t_end.max(t_min));
        let widened = k1 - k0 >= 2
            && (anchor + k0 as f64 * dt < o_start - 1e-9 || anchor + k1 as f64 * dt > o_end + 1e-9);
        let (t_start, t_end) = if widened {
            (t_lo, t_hi)
        } else {
            (t_start, t_end)
        };
        // Reception times of the path rows inside the window bracket each grid
        // point's emission time (t_o(t_e) increases for subsonic flight).
        let nodes: Vec<f64> = std::iter::once(t_start)
            .chain(
                path.time_s
                    .iter()
                    .copied()
                    .filter(|t| *t > t_start && *t < t_end),
            )
            .chain(std::iter::once(t_end))
            .collect();
        let node_o: Vec<f64> = nodes.iter().map(|&t| s.reception(t)).collect();
        Ok(ReceptionGrid {
            s,
            system,
            anchor,
            dt,
            k0,
            k1,
            nodes,
            node_o,
        })
    }

    /// Number of reception times.
    pub fn len(&self) -> usize {
        (self.k1 - self.k0 + 1).max(0) as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Reception time of point `i`.
    pub fn reception_time(&self, i: usize) -> f64 {
        self.anchor + (self.k0 + i as i64) as f64 * self.dt
    }

    /// The geometry of point `i` (eqs 13–27).
    pub fn point(&self, i: usize) -> GeometryPoint {
        let (s, system, nodes) = (&self.s, self.system, &self.nodes);
        let t_o = self.reception_time(i);
        // The node interval whose reception times bracket t_o (the end
        // intervals beyond them).
        let j = anopp_core::grid::bracket(&self.node_o, t_o).0 + 1;
        let t_e = emission_time(s, t_o, nodes[j - 1], nodes[j]);
        let (src, body, wind) = s.source(t_e);
        let v = [s.obs[0] - src[0], s.obs[1] - src[1], s.obs[2] - src[2]];
        let r = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let n = [v[0] / r, v[1] / r, v[2] / r]; // eq (17)
        let rb = euler_rotation(body);
        let rot = match system.euler_rad {
            Some(e) => mul(&euler_rotation(e), &rb),
            None => mul(&euler_rotation(wind), &rb),
        };
        let ns = apply(&rot, n); // eq (22)
        GeometryPoint {
            reception_time_s: t_o,
            emission_time_s: t_e,
            distance_m: r,
            polar_deg: ns[0].clamp(-1.0, 1.0).acos() * 180.0 / PI, // eq (26)
            azimuth_deg: ns[1].atan2(ns[2]) * 180.0 / PI,          // eq (27)
            elevation_deg: n[2].clamp(-1.0, 1.0).asin() * 180.0 / PI, // eq (21)
            source_height_m: -src[2],
        }
    }
}
