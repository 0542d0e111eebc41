//! The GRA ground-effects table (manual 5.2): the ground factor of eq (18)
//! tabulated on the dimensionless axes kΔr, cos θ, η and kr₂, and its
//! interpolation (linear in kΔr and cos θ, in ln η and ln kr₂), which PRO
//! uses with `ground_method = "table"`. The physics it tabulates is
//! [`crate::ground`].

use crate::ground::{
    check_cos_theta, cos_incidence, delany_bazley_admittance, factor_from_reflection, hard_factor,
    invalid, require_non_negative, require_positive, spherical_reflection, GroundEffect,
    GroundError, Surface,
};
use std::f64::consts::PI;

/// Interpolation scale of a table axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisScale {
    /// Linear interpolation in the variable.
    Linear,
    /// Linear interpolation in ln of the variable (values must be > 0).
    Log,
}

/// Axes of the GRA ground-effects table, in the manual's dimensionless
/// variables. Each axis must be strictly increasing; an axis with one entry
/// makes the table independent of that variable (the hard-surface table
/// has one entry in cos θ, η and kr₂).
#[derive(Debug, Clone, PartialEq)]
pub struct GroundTableAxes {
    /// kΔr (linear interpolation).
    pub k_dr: Vec<f64>,
    /// cos θ (linear interpolation).
    pub cos_theta: Vec<f64>,
    /// η = 2πρf/σ (log interpolation when more than one entry).
    pub eta: Vec<f64>,
    /// kr₂ (log interpolation when more than one entry).
    pub k_r2: Vec<f64>,
}

/// Ranges the GRA user specifies (Table I), from which
/// [`GroundTableAxes::from_ranges`] builds a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTableRanges {
    /// Number of ground dips N_d (Table I: 2 to 10, default 5).
    pub dips: usize,
    /// kΔr points per π (default 8, so dips (2n−1)π are grid points).
    pub points_per_pi: usize,
    /// Frequency limits f_ℓ, f_u (Hz; defaults 50, 2000).
    pub frequency_hz: (f64, f64),
    /// Number of frequency (η) points (default 21).
    pub frequency_points: usize,
    /// Distance limits r_ℓ, r_u (m; defaults 10, 10 000).
    pub distance_m: (f64, f64),
    /// Number of kr₂ points (default 31).
    pub k_r2_points: usize,
    /// Incidence-angle limits θ_ℓ, θ_u (deg from the normal; 0, 89).
    pub incidence_deg: (f64, f64),
    /// Number of incidence-angle points (default 46, about 2° steps).
    pub incidence_points: usize,
    /// Speed of sound c (m/s; default 340.294).
    pub sound_speed_m_s: f64,
}

impl Default for GroundTableRanges {
    fn default() -> Self {
        Self {
            dips: 5,
            points_per_pi: 8,
            frequency_hz: (50.0, 2000.0),
            frequency_points: 21,
            distance_m: (10.0, 10_000.0),
            k_r2_points: 31,
            incidence_deg: (0.0, 89.0),
            incidence_points: 46,
            sound_speed_m_s: 340.294,
        }
    }
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn geomspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    linspace(lo.ln(), hi.ln(), n)
        .into_iter()
        .map(f64::exp)
        .collect()
}

impl GroundTableAxes {
    /// Grid per manual 3.2: kΔr from 0 to 2πN_d in steps of π/points_per_pi
    /// (every dip minimum (2n−1)π and maximum 2nπ is a node); θ equally
    /// spaced between θ_ℓ and θ_u, stored as ascending cos θ; η at
    /// geometrically spaced frequencies between f_ℓ and f_u; kr₂
    /// geometrically spaced between 2πf_ℓr_ℓ/c and 2πf_u r_u/c. For a hard
    /// surface cos θ, η and kr₂ get a single entry (1, 0, 1).
    pub fn from_ranges(
        effect: &GroundEffect,
        ranges: &GroundTableRanges,
    ) -> Result<Self, GroundError> {
        effect.validate()?;
        if ranges.dips == 0 {
            return Err(invalid("dips", 0.0, "must be >= 1"));
        }
        if ranges.points_per_pi == 0 {
            return Err(invalid("points_per_pi", 0.0, "must be >= 1"));
        }
        let n_k = 2 * ranges.dips * ranges.points_per_pi + 1;
        let k_dr = linspace(0.0, 2.0 * PI * ranges.dips as f64, n_k);
        if effect.surface == Surface::Hard {
            return Ok(Self {
                k_dr,
                cos_theta: vec![1.0],
                eta: vec![0.0],
                k_r2: vec![1.0],
            });
        }
        let (f_lo, f_hi) = ranges.frequency_hz;
        let (r_lo, r_hi) = ranges.distance_m;
        let (t_lo, t_hi) = ranges.incidence_deg;
        require_positive("frequency_hz.0", f_lo)?;
        require_positive("distance_m.0", r_lo)?;
        require_positive("sound_speed_m_s", ranges.sound_speed_m_s)?;
        if !(f_hi >= f_lo && f_hi.is_finite()) {
            return Err(invalid(
                "frequency_hz.1",
                f_hi,
                "must be finite and >= f_lo",
            ));
        }
        if !(r_hi >= r_lo && r_hi.is_finite()) {
            return Err(invalid("distance_m.1", r_hi, "must be finite and >= r_lo"));
        }
        if !(0.0..=90.0).contains(&t_lo) || !(t_lo..=90.0).contains(&t_hi) {
            return Err(invalid(
                "incidence_deg",
                t_hi,
                "need 0 <= theta_lo <= theta_hi <= 90",
            ));
        }
        let single = |n: usize, lo: f64, hi: f64| if lo == hi { 1 } else { n.max(2) };
        // cos θ geometrically spaced between cos θ_u and cos θ_ℓ: G changes
        // fastest near grazing (cos θ → 0), where equal steps in θ left
        // errors of several dB (tests/gra_table.rs).
        let (c_lo, c_hi) = (
            cos_incidence(t_hi.to_radians())?,
            cos_incidence(t_lo.to_radians())?,
        );
        let n_c = single(ranges.incidence_points, t_lo, t_hi);
        let cos_theta: Vec<f64> = if n_c == 1 {
            vec![c_hi]
        } else if c_lo > 0.0 {
            geomspace(c_lo, c_hi, n_c)
        } else {
            linspace(c_lo, c_hi, n_c)
        };
        let eta = geomspace(f_lo, f_hi, single(ranges.frequency_points, f_lo, f_hi))
            .into_iter()
            .map(|f| effect.eta(f))
            .collect::<Result<_, _>>()?;
        let k = |f: f64| 2.0 * PI * f / ranges.sound_speed_m_s;
        let (kr_lo, kr_hi) = (k(f_lo) * r_lo, k(f_hi) * r_hi);
        let k_r2 = geomspace(kr_lo, kr_hi, single(ranges.k_r2_points, kr_lo, kr_hi));
        Ok(Self {
            k_dr,
            cos_theta,
            eta,
            k_r2,
        })
    }

    fn check(&self) -> Result<(), GroundError> {
        let axes: [(&'static str, &Vec<f64>, AxisScale); 4] = [
            ("k_dr", &self.k_dr, AxisScale::Linear),
            ("cos_theta", &self.cos_theta, AxisScale::Linear),
            ("eta", &self.eta, AxisScale::Log),
            ("k_r2", &self.k_r2, AxisScale::Log),
        ];
        for (axis, values, scale) in axes {
            if values.is_empty() {
                return Err(GroundError::InvalidTableAxis {
                    axis,
                    reason: "is empty",
                });
            }
            if values.iter().any(|v| !v.is_finite() || *v < 0.0) {
                return Err(GroundError::InvalidTableAxis {
                    axis,
                    reason: "has a negative or non-finite value",
                });
            }
            if values.windows(2).any(|w| w[1] <= w[0]) {
                return Err(GroundError::InvalidTableAxis {
                    axis,
                    reason: "is not strictly increasing",
                });
            }
            if scale == AxisScale::Log && values.len() > 1 && values[0] <= 0.0 {
                return Err(GroundError::InvalidTableAxis {
                    axis,
                    reason: "needs positive values for log interpolation",
                });
            }
        }
        if self.cos_theta.iter().any(|c| *c > 1.0) {
            return Err(GroundError::InvalidTableAxis {
                axis: "cos_theta",
                reason: "has a value above 1",
            });
        }
        Ok(())
    }
}

/// Tabulated ground-effects factor `G(kΔr, cos θ, η, kr₂)` from eq (18)
/// (the GRA output table), with multilinear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundTable {
    /// The grid.
    pub axes: GroundTableAxes,
    /// Values, row-major in (kΔr, cos θ, η, kr₂).
    pub values: Vec<f64>,
}

/// Bracketing index and weight of `x` on `axis`, clamped to the ends: the
/// core lookup's, linear in x or in ln x by the axis' scale.
fn locate(axis: &[f64], x: f64, scale: AxisScale) -> (usize, f64) {
    match scale {
        AxisScale::Linear => anopp_core::grid::bracket(axis, x),
        AxisScale::Log => anopp_core::grid::bracket_log(axis, x),
    }
}

impl GroundTable {
    /// Evaluate eq (18) on every node of `axes` for `effect` (its a and
    /// N_b; ρ and σ enter only through the η axis). A hard surface ignores
    /// the cos θ, η and kr₂ axes (its values are eq 19).
    pub fn generate(effect: &GroundEffect, axes: GroundTableAxes) -> Result<Self, GroundError> {
        effect.validate()?;
        axes.check()?;
        let eps = effect.epsilon();
        let a = effect.incoherence;
        let hard = effect.surface == Surface::Hard;
        let mut values =
            vec![0.0; axes.k_dr.len() * axes.cos_theta.len() * axes.eta.len() * axes.k_r2.len()];
        let (nc, ne, nr) = (axes.cos_theta.len(), axes.eta.len(), axes.k_r2.len());
        for (ic, &cos_theta) in axes.cos_theta.iter().enumerate() {
            for (ie, &eta) in axes.eta.iter().enumerate() {
                let admittance = delany_bazley_admittance(if hard { 0.0 } else { eta })?;
                for (ir, &k_r2) in axes.k_r2.iter().enumerate() {
                    // R e^{iα} does not depend on kΔr: compute it once.
                    let q = spherical_reflection(cos_theta, admittance, k_r2);
                    for (ik, &k_dr) in axes.k_dr.iter().enumerate() {
                        let idx = ((ik * nc + ic) * ne + ie) * nr + ir;
                        values[idx] = if admittance.norm() == 0.0 {
                            hard_factor(k_dr, a, eps)
                        } else {
                            factor_from_reflection(q, k_dr, a, eps)
                        };
                    }
                }
            }
        }
        Ok(Self { axes, values })
    }

    /// Node value at indices (kΔr, cos θ, η, kr₂).
    pub fn value_at(&self, ik: usize, ic: usize, ie: usize, ir: usize) -> f64 {
        let (nc, ne, nr) = (
            self.axes.cos_theta.len(),
            self.axes.eta.len(),
            self.axes.k_r2.len(),
        );
        self.values[((ik * nc + ic) * ne + ie) * nr + ir]
    }

    /// Multilinear interpolation (linear in kΔr and cos θ, in ln η and
    /// ln kr₂). Arguments outside the grid are clamped to its edge; in
    /// particular kΔr beyond 2πN_d takes the last tabulated value, as the
    /// manual assumes G constant after the last dip.
    pub fn interpolate(
        &self,
        k_dr: f64,
        cos_theta: f64,
        eta: f64,
        k_r2: f64,
    ) -> Result<f64, GroundError> {
        require_non_negative("k_dr", k_dr)?;
        check_cos_theta(cos_theta)?;
        require_non_negative("eta", eta)?;
        require_non_negative("k_r2", k_r2)?;
        let ax = &self.axes;
        let locs = [
            locate(&ax.k_dr, k_dr, AxisScale::Linear),
            locate(&ax.cos_theta, cos_theta, AxisScale::Linear),
            locate(&ax.eta, eta, AxisScale::Log),
            locate(&ax.k_r2, k_r2, AxisScale::Log),
        ];
        let lens = [
            ax.k_dr.len(),
            ax.cos_theta.len(),
            ax.eta.len(),
            ax.k_r2.len(),
        ];
        let mut sum = 0.0;
        anopp_core::grid::for_each_corner(&lens, &locs, |flat, w| {
            sum += w * self.values[flat];
        });
        Ok(sum)
    }
}

/// Whether (kΔr, cos θ, η, kr₂) lies inside the GRA table's axes (an axis
/// with one entry covers everything, as for a hard surface).
fn table_covers(tab: &GroundTable, x: &[f64; 4]) -> bool {
    let ax = &tab.axes;
    [&ax.k_dr, &ax.cos_theta, &ax.eta, &ax.k_r2]
        .iter()
        .zip(x)
        .all(|(a, v)| a.len() == 1 || (*v >= a[0] && *v <= a[a.len() - 1]))
}

/// Eq (21) with the GRA table (`ground_method = "table"`) or the
/// reflection cache (`"cache"`), eq (18) directly where neither applies;
/// an error with the subband frequency it arose at.
pub(crate) fn ground_by_table_or_cache(
    sub: &mut [f64],
    g_cached: &mut Vec<f64>,
    subband_hz: &[f64],
    geo: &crate::ground::ReflectionGeometry,
    g_eff: &GroundEffect,
    c: f64,
    s: &crate::pro::ProSettings,
) -> std::result::Result<(), (f64, crate::ground::GroundError)> {
    // The cache's cell is found once per geometry, not per subband.
    let cache = s.reflection_cache.as_deref().filter(|cache| {
        cache.sound_speed_m_s == c && cache.ground.air_density_kg_m3 == g_eff.air_density_kg_m3
    });
    let hard_cache = cache.is_some_and(|ch| ch.ground.surface == Surface::Hard);
    let cell = cache.filter(|_| !hard_cache).and_then(|ch| ch.locate(geo));
    if let (Some(ch), Some(cl)) = (cache, &cell) {
        // Every subband of the cell at once (vectorised).
        ch.factors_in(cl, ch.ground.epsilon(), g_cached);
        for (x, g) in sub.iter_mut().zip(g_cached.iter()) {
            *x *= g; // eq (21)
        }
        return Ok(());
    }
    for (j, &f) in subband_hz.iter().enumerate() {
        let cached = match cache {
            Some(ch) if hard_cache => ch.factor(j, geo),
            _ => None,
        };
        let g = match (&s.ground_table, cached) {
            (_, Some(g)) => Ok(g),
            (None, None) => g_eff.subband_factor_for(f, geo, c),
            (Some(tab), None) => {
                let k = 2.0 * std::f64::consts::PI * f / c;
                let eta = if matches!(g_eff.surface, Surface::Hard) {
                    0.0
                } else {
                    g_eff.eta(f).unwrap_or(0.0)
                };
                let x = [
                    k * geo.path_difference_m,
                    geo.cos_incidence,
                    eta,
                    k * geo.r_reflected_m,
                ];
                if table_covers(tab, &x) {
                    tab.interpolate(x[0], x[1], x[2], x[3])
                } else {
                    // Outside the table's ranges (beyond N_d dips, past
                    // θ_u, f or r out of range) the table would hold its
                    // edge values: evaluate directly.
                    g_eff.subband_factor_for(f, geo, c)
                }
            }
        }
        .map_err(|e| (f, e))?;
        sub[j] *= g; // eq (21)
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_clamps_and_brackets() {
        let axis = [0.0, 1.0, 3.0];
        assert_eq!(locate(&axis, -1.0, AxisScale::Linear), (0, 0.0));
        assert_eq!(locate(&axis, 5.0, AxisScale::Linear), (1, 1.0));
        assert_eq!(locate(&axis, 2.0, AxisScale::Linear), (1, 0.5));
        assert_eq!(locate(&axis, 1.0, AxisScale::Linear), (1, 0.0));
        let log_axis = [1.0, 100.0];
        let (j, w) = locate(&log_axis, 10.0, AxisScale::Log);
        assert_eq!(j, 0);
        assert!((w - 0.5).abs() < 1e-15);
    }
}
