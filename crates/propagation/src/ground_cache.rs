//! A cache of the spherical-wave reflection coefficient Q = R e^{iα}
//! (manual 3.2 eqs 6–14) for footprints, where the ground effect is most of
//! the work.
//!
//! G of eq (18) splits into Q(f, cos θ, kr₂), smooth in its arguments, and
//! the path-difference terms exp(−(akΔr)²) cos(α + kΔr) sinc(εkΔr), which
//! oscillate but cost a few operations. The cache tabulates Q for each
//! subband frequency on a grid geometric in cos θ (1e-5 … 1, where Q
//! changes fastest near grazing) and in r₂ (1 m … 50 km), interpolates its
//! real and imaginary parts bilinearly in (ln cos θ, ln r₂), and forms G
//! exactly from it. Points outside the grid are evaluated directly. The
//! footprint EPNL with the cache differs from direct evaluation by less
//! than 0.02 EPNdB (measured in tests/footprint.rs).

use num_complex::Complex64;

use crate::ground::{
    factor_from_reflection, hard_factor, spherical_reflection, GroundEffect, ReflectionGeometry,
    Surface,
};

#[derive(Debug, Clone)]
pub struct ReflectionCache {
    pub ground: GroundEffect,
    pub sound_speed_m_s: f64,
    pub frequencies_hz: Vec<f64>,
    ln_cos: Vec<f64>,
    ln_r2: Vec<f64>,
    /// Re and Im of Q, [cos][r2][frequency]: the subbands of one geometry
    /// read four contiguous runs (the table is megabytes; frequency-major
    /// order made every subband a cache miss), four lanes at a time.
    q_re: Vec<f64>,
    q_im: Vec<f64>,
    /// 2π f / c per frequency.
    wavenumbers: Vec<f64>,
}

/// Where one geometry falls in the cache: the cell and its bilinear
/// weights, shared by every subband of that geometry.
#[derive(Debug, Clone, Copy)]
pub struct CacheCell {
    ic: usize,
    ir: usize,
    wc: f64,
    wr: f64,
    k_dr_per_k: f64,
}

const COS_POINTS: usize = 121;
const R2_POINTS: usize = 61;
const COS_MIN: f64 = 1e-5;
const R2_RANGE: (f64, f64) = (1.0, 5e4);

fn geom(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo.ln() + (hi.ln() - lo.ln()) * i as f64 / (n - 1) as f64)
        .collect()
}

impl ReflectionCache {
    /// Tabulate Q for `ground` (its air density) at speed of sound c for
    /// each of `frequencies_hz`.
    pub fn new(
        ground: &GroundEffect,
        sound_speed_m_s: f64,
        frequencies_hz: &[f64],
    ) -> ReflectionCache {
        let ln_cos = geom(COS_MIN, 1.0, COS_POINTS);
        let ln_r2 = geom(R2_RANGE.0, R2_RANGE.1, R2_POINTS);
        let nf = frequencies_hz.len();
        // One block per frequency, built in parallel and joined in order (the
        // numbers do not depend on the thread count), then transposed to
        // cell-major order.
        use rayon::prelude::*;
        let blocks: Vec<Vec<Complex64>> = frequencies_hz
            .par_iter()
            .map(|&f| {
                let nu = match ground.surface {
                    Surface::Hard => Complex64::new(0.0, 0.0),
                    Surface::DelanyBazley { .. } => {
                        ground.admittance(f).unwrap_or(Complex64::new(0.0, 0.0))
                    }
                };
                let k = 2.0 * std::f64::consts::PI * f / sound_speed_m_s;
                let mut block = Vec::with_capacity(COS_POINTS * R2_POINTS);
                for lc in &ln_cos {
                    for lr in &ln_r2 {
                        block.push(spherical_reflection(lc.exp(), nu, k * lr.exp()));
                    }
                }
                block
            })
            .collect();
        let mut q_re = vec![0.0; nf * COS_POINTS * R2_POINTS];
        let mut q_im = q_re.clone();
        for (j, block) in blocks.iter().enumerate() {
            for (cell, v) in block.iter().enumerate() {
                q_re[cell * nf + j] = v.re;
                q_im[cell * nf + j] = v.im;
            }
        }
        let wavenumbers = frequencies_hz
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f / sound_speed_m_s)
            .collect();
        ReflectionCache {
            ground: *ground,
            sound_speed_m_s,
            frequencies_hz: frequencies_hz.to_vec(),
            ln_cos,
            ln_r2,
            q_re,
            q_im,
            wavenumbers,
        }
    }

    /// The cell of a geometry; `None` outside the cached ranges (or for a
    /// hard surface, which needs no table).
    pub fn locate(&self, geo: &ReflectionGeometry) -> Option<CacheCell> {
        let locate = |axis: &[f64], x: f64| -> Option<(usize, f64)> {
            let (a, b) = (axis[0], axis[axis.len() - 1]);
            if !(x >= a && x <= b) {
                return None;
            }
            let step = (b - a) / (axis.len() - 1) as f64;
            let i = (((x - a) / step) as usize).min(axis.len() - 2);
            Some((i, (x - axis[i]) / step))
        };
        let (ic, wc) = locate(&self.ln_cos, geo.cos_incidence.ln())?;
        let (ir, wr) = locate(&self.ln_r2, geo.r_reflected_m.ln())?;
        Some(CacheCell {
            ic,
            ir,
            wc,
            wr,
            k_dr_per_k: geo.path_difference_m,
        })
    }

    /// G of eq (18) at subband `index` (of `frequencies_hz`) for the
    /// geometry; `None` outside the cached ranges.
    pub fn factor(&self, index: usize, geo: &ReflectionGeometry) -> Option<f64> {
        self.wavenumbers.get(index)?;
        if self.ground.surface == Surface::Hard {
            let k_dr = self.wavenumbers[index] * geo.path_difference_m;
            return Some(hard_factor(
                k_dr,
                self.ground.incoherence,
                self.ground.epsilon(),
            ));
        }
        let cell = self.locate(geo)?;
        Some(self.factor_in(index, &cell, self.ground.epsilon()))
    }

    /// G at subband `index` in a located cell; `epsilon` is
    /// `self.ground.epsilon()` (hoisted by callers that loop over subbands).
    pub fn factor_in(&self, index: usize, cell: &CacheCell, epsilon: f64) -> f64 {
        let k_dr = self.wavenumbers[index] * cell.k_dr_per_k;
        let nf = self.wavenumbers.len();
        let at = |c: usize, r: usize| {
            let k = (c * R2_POINTS + r) * nf + index;
            Complex64::new(self.q_re[k], self.q_im[k])
        };
        let (ic, ir, wc, wr) = (cell.ic, cell.ir, cell.wc, cell.wr);
        let q = at(ic, ir) * ((1.0 - wc) * (1.0 - wr))
            + at(ic + 1, ir) * (wc * (1.0 - wr))
            + at(ic, ir + 1) * ((1.0 - wc) * wr)
            + at(ic + 1, ir + 1) * (wc * wr);
        factor_from_reflection(q, k_dr, self.ground.incoherence, epsilon)
    }

    /// G at every subband of a located cell into `out` (one per
    /// frequency), the footprint's inner loop: the exp, sin and cos of
    /// eq (18) by `wide`'s polynomials (within a few ulp of libm's) written
    /// lane by lane ([`crate::vmath`]), so that LLVM vectorises the loop, 4
    /// lanes wide where the CPU has AVX2. The bits are those of
    /// [`ReflectionCache::factors_in_wide`] on every machine;
    /// [`ReflectionCache::factor_in`] is the scalar (libm) form.
    pub fn factors_in(&self, cell: &CacheCell, epsilon: f64, out: &mut Vec<f64>) {
        let nf = self.wavenumbers.len();
        out.clear();
        out.resize(nf, 0.0);
        #[cfg(target_arch = "x86_64")]
        let done = if crate::vmath::avx2() {
            // SAFETY: the CPU has AVX2 (checked just above).
            unsafe { self.factors_lanes_avx2(cell, epsilon, out) }
        } else {
            self.factors_lanes(cell, epsilon, out)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let done = self.factors_lanes(cell, epsilon, out);
        if !done {
            self.factors_in_wide(cell, epsilon, out);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn factors_lanes_avx2(&self, cell: &CacheCell, epsilon: f64, out: &mut [f64]) -> bool {
        self.factors_lanes(cell, epsilon, out)
    }

    /// The lane form of [`ReflectionCache::factors_in_wide`]: false (and
    /// `out` to be recomputed) when a phase is too large for the lane sine
    /// (|x| > 3e15 rad, or not finite).
    #[inline(always)]
    fn factors_lanes(&self, cell: &CacheCell, epsilon: f64, out: &mut [f64]) -> bool {
        use crate::vmath::{exp_lane, sin_cos_lane};
        let nf = self.wavenumbers.len();
        let chunks = nf / 4 * 4;
        let (ic, ir, wc, wr) = (cell.ic, cell.ir, cell.wc, cell.wr);
        let start = |c: usize, r: usize| (c * R2_POINTS + r) * nf;
        let [s0, s1, s2, s3] = [
            start(ic, ir),
            start(ic + 1, ir),
            start(ic, ir + 1),
            start(ic + 1, ir + 1),
        ];
        let [w0, w1, w2, w3] = [
            (1.0 - wc) * (1.0 - wr),
            wc * (1.0 - wr),
            (1.0 - wc) * wr,
            wc * wr,
        ];
        let (qr, qi) = (&self.q_re, &self.q_im);
        let (re0, re1, re2, re3) = (
            &qr[s0..s0 + chunks],
            &qr[s1..s1 + chunks],
            &qr[s2..s2 + chunks],
            &qr[s3..s3 + chunks],
        );
        let (im0, im1, im2, im3) = (
            &qi[s0..s0 + chunks],
            &qi[s1..s1 + chunks],
            &qi[s2..s2 + chunks],
            &qi[s3..s3 + chunks],
        );
        let k = &self.wavenumbers[..chunks];
        let a = self.ground.incoherence;
        let dr = cell.k_dr_per_k;
        let mut ok = true;
        for (j, o) in out[..chunks].iter_mut().enumerate() {
            let re = 0.0 + re0[j] * w0 + re1[j] * w1 + re2[j] * w2 + re3[j] * w3;
            let im = 0.0 + im0[j] * w0 + im1[j] * w1 + im2[j] * w2 + im3[j] * w3;
            let x = k[j] * dr;
            let ax = a * x;
            let coherence = exp_lane(0.0 - ax * ax);
            let (sin, cos, ok_x) = sin_cos_lane(x);
            let ex = epsilon * x;
            let (sin_ex, _, ok_ex) = sin_cos_lane(ex);
            // sinc(εx), as ground::sinc: its series below 1e-4.
            let sinc = if ex.abs() < 1e-4 {
                1.0 - ex * ex / 6.0
            } else {
                sin_ex / ex
            };
            let g = 1.0 + (re * re + im * im) + 2.0 * coherence * sinc * (re * cos - im * sin);
            *o = if g > 0.0 { g } else { 0.0 };
            ok &= ok_x & ok_ex;
        }
        for (j, o) in out.iter_mut().enumerate().skip(chunks) {
            *o = self.factor_in(j, cell, epsilon);
        }
        ok
    }

    /// [`ReflectionCache::factors_in`] by `wide`'s f64x4 (the form before
    /// the lanes; on SSE2 the same operations): the reference of the tests
    /// and the fallback for phases the lane sine does not take.
    pub fn factors_in_wide(&self, cell: &CacheCell, epsilon: f64, out: &mut [f64]) {
        use wide::{f64x4, CmpLt};
        let nf = self.wavenumbers.len();
        let (ic, ir, wc, wr) = (cell.ic, cell.ir, cell.wc, cell.wr);
        let start = |c: usize, r: usize| (c * R2_POINTS + r) * nf;
        let starts = [
            start(ic, ir),
            start(ic + 1, ir),
            start(ic, ir + 1),
            start(ic + 1, ir + 1),
        ];
        let weights = [
            (1.0 - wc) * (1.0 - wr),
            wc * (1.0 - wr),
            (1.0 - wc) * wr,
            wc * wr,
        ]
        .map(f64x4::splat);
        let load = |v: &[f64], k: usize| {
            f64x4::from(<[f64; 4]>::try_from(&v[k..k + 4]).expect("four lanes"))
        };
        let a = f64x4::splat(self.ground.incoherence);
        let eps = f64x4::splat(epsilon);
        let dr = f64x4::splat(cell.k_dr_per_k);
        let (one, two, zero) = (f64x4::splat(1.0), f64x4::splat(2.0), f64x4::splat(0.0));
        let chunks = nf / 4;
        for c in 0..chunks {
            let j = 4 * c;
            let (mut re, mut im) = (zero, zero);
            for (s0, w) in starts.iter().zip(&weights) {
                re += load(&self.q_re, s0 + j) * *w;
                im += load(&self.q_im, s0 + j) * *w;
            }
            let x = load(&self.wavenumbers, j) * dr;
            let ax = a * x;
            let coherence = (-(ax * ax)).exp();
            let (sin, cos) = x.sin_cos();
            let ex = eps * x;
            // sinc(εx), as ground::sinc: its series below 1e-4.
            let small = ex.abs().cmp_lt(f64x4::splat(1e-4));
            let sinc = small.blend(one - ex * ex / f64x4::splat(6.0), ex.sin() / ex);
            let g = one + (re * re + im * im) + two * coherence * sinc * (re * cos - im * sin);
            out[j..j + 4].copy_from_slice(&g.max(zero).to_array());
        }
        for (j, o) in out.iter_mut().enumerate().skip(4 * chunks) {
            *o = self.factor_in(j, cell, epsilon);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::reflection_geometry_from_elevation;

    fn cache(nf_extra: usize) -> ReflectionCache {
        let ground = GroundEffect {
            surface: Surface::DelanyBazley {
                flow_resistance_kg_s_m3: 149_975.0,
            },
            incoherence: 0.01,
            subbands: 5,
            air_density_kg_m3: 1.184,
        };
        let mut freqs: Vec<f64> = (17..=40)
            .flat_map(|n| {
                let f = 10f64.powf(n as f64 / 10.0);
                (-2..=2).map(move |h| f * 10f64.powf(h as f64 / 50.0))
            })
            .collect();
        freqs.extend((0..nf_extra).map(|i| 12_000.0 + 100.0 * i as f64));
        ReflectionCache::new(&ground, 346.1, &freqs)
    }

    /// The lane form (AVX2 where the CPU has it, and the baseline one) has
    /// the bits of `wide`'s f64x4 form, over geometries from grazing to
    /// overhead and near to far, and with subbands left over after the
    /// groups of four.
    #[test]
    fn lanes_have_the_bits_of_wide() {
        for extra in [0, 3] {
            let c = cache(extra);
            let eps = c.ground.epsilon();
            let mut checked = 0;
            for r in [3.0, 40.0, 310.0, 1500.0, 9000.0, 30_000.0] {
                for el in [-0.01, 0.0, 0.3, 2.0, 12.0, 45.0, 89.0] {
                    let Ok(geo) =
                        reflection_geometry_from_elevation(r, f64::to_radians(el), 1.2192)
                    else {
                        continue;
                    };
                    let Some(cell) = c.locate(&geo) else {
                        continue;
                    };
                    let mut want = vec![0.0; c.wavenumbers.len()];
                    c.factors_in_wide(&cell, eps, &mut want);
                    let mut got = Vec::new();
                    c.factors_in(&cell, eps, &mut got);
                    let mut base = vec![0.0; want.len()];
                    assert!(c.factors_lanes(&cell, eps, &mut base));
                    for j in 0..want.len() {
                        assert_eq!(got[j].to_bits(), want[j].to_bits(), "r {r} el {el} j {j}");
                        assert_eq!(base[j].to_bits(), want[j].to_bits(), "r {r} el {el} j {j}");
                    }
                    checked += 1;
                }
            }
            assert!(checked > 20, "{checked}");
        }
    }

    /// A phase too large for the lane sine falls back to `wide` whole.
    #[test]
    fn huge_phase_falls_back() {
        let c = cache(0);
        let geo = reflection_geometry_from_elevation(1500.0, 0.2, 1.2192).unwrap();
        let mut cell = c.locate(&geo).unwrap();
        for dr in [1e16, f64::NAN, f64::INFINITY] {
            cell.k_dr_per_k = dr;
            let mut base = vec![0.0; c.wavenumbers.len()];
            assert!(!c.factors_lanes(&cell, c.ground.epsilon(), &mut base));
            let (mut want, mut got) = (base.clone(), Vec::new());
            c.factors_in_wide(&cell, c.ground.epsilon(), &mut want);
            c.factors_in(&cell, c.ground.epsilon(), &mut got);
            assert_eq!(
                got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                want.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
        }
    }
}
