//! The subband split of a band spectrum (manual 5.1 eqs 5–12, NOTES 5.1):
//! each 1/3-octave band's mean-square pressure divided among its N_b
//! subbands along the slopes to the neighbouring bands, which PRO
//! propagates one subband at a time. [`split_subbands`] is the exact form;
//! [`split_subbands_fast`] the footprint's fast path (roots by the
//! vectorised ln/exp).

/// x^n by repeated squaring, the steps of `f64::powi`'s runtime routine
/// (compiler-rt's `__powidf2`), so the same bits, inlined: the subband
/// split's integer powers were a call each in every footprint's inner loop.
#[inline]
fn powi(mut x: f64, n: i32) -> f64 {
    let recip = n < 0;
    let mut b = n;
    let mut r = 1.0;
    loop {
        if b & 1 != 0 {
            r *= x;
        }
        b /= 2;
        if b == 0 {
            break;
        }
        x *= x;
    }
    if recip {
        1.0 / r
    } else {
        r
    }
}

/// Subband split of a band spectrum (eqs 5–12, NOTES 5.1): returns
/// ⟨p²⟩ per subband, band-major, N_b per band.
pub fn split_subbands(msp: &[f64], nb: usize, out: &mut Vec<f64>) {
    split_with::<false>(msp, nb, out)
}

/// [`split_subbands`] with the slopes' N_b-th roots as e^(ln(s)/N_b) by the
/// vectorisable logarithm and exponential (`crate::vmath`, within an ulp or
/// two of `powf`): the footprint's fast path (`ground_method = "cache"`),
/// the same subbands to about 1e-15 relative, not the same bits.
pub fn split_subbands_fast(msp: &[f64], nb: usize, out: &mut Vec<f64>) {
    #[cfg(target_arch = "x86_64")]
    if crate::vmath::avx2() {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { split_fast_avx2(msp, nb, out) };
    }
    split_with::<true>(msp, nb, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn split_fast_avx2(msp: &[f64], nb: usize, out: &mut Vec<f64>) {
    split_with::<true>(msp, nb, out)
}

/// Each slope s (> 0, never NaN) to s^inv as e^(inv ln s), in one loop
/// (vectorised); slopes beyond 1e±300 by powf.
#[inline(always)]
fn fast_root(slopes: &mut [f64], inv: f64) {
    const RANGE: (f64, f64) = (1e-300, 1e300);
    for x in slopes.iter_mut() {
        let s = *x;
        let r = crate::vmath::exp_lane(inv * crate::vmath::ln_lane(s.clamp(RANGE.0, RANGE.1)));
        // −s marks a slope for powf.
        *x = if (RANGE.0..=RANGE.1).contains(&s) {
            r
        } else {
            -s
        };
    }
    for x in slopes.iter_mut().filter(|x| **x < 0.0) {
        *x = (-*x).powf(inv);
    }
}

/// The split; `FAST` takes the roots by [`fast_root`].
#[inline(always)]
fn split_with<const FAST: bool>(msp: &[f64], nb: usize, out: &mut Vec<f64>) {
    /// Powers kept on the stack up to this m = (N_b − 1)/2.
    const M_MAX: usize = 16;
    let k = msp.len();
    out.clear();
    if nb == 1 {
        out.extend_from_slice(msp);
        return;
    }
    out.resize(k * nb, 0.0);
    let m = (nb as i32 - 1) / 2;
    if m as usize > M_MAX {
        return split_subbands_powi(msp, nb, out);
    }
    let nbf = nb as f64;
    let slope = |a: f64, b: f64| if a > 0.0 && b > 0.0 { b / a } else { 1.0 };
    // The roots on the stack for up to 65 bands.
    let (mut stack, mut heap) = ([0.0; 64], Vec::new());
    let roots: &mut [f64] = if k > 65 {
        heap.resize(k - 1, 0.0);
        &mut heap
    } else {
        &mut stack[..k.saturating_sub(1)]
    };
    for (r, w) in roots.iter_mut().zip(msp.windows(2)) {
        *r = slope(w[0], w[1]);
    }
    if FAST {
        fast_root(roots, 1.0 / nbf);
    } else {
        for r in roots.iter_mut() {
            *r = r.powf(1.0 / nbf);
        }
    }
    let roots = &*roots;
    let (mut pu, mut pv) = ([0.0; M_MAX], [0.0; M_MAX]);
    for (i, o) in out.chunks_exact_mut(nb).enumerate() {
        let p = msp[i];
        if p <= 0.0 {
            continue; // a band with no energy stays zero
        }
        // u^((h−m−1)/N_b) = (u^(1/N_b))^(h−m−1): one root per slope (each
        // shared by the two bands it joins), then each integer power once
        // (the inner loop of every footprint).
        let (ur, vr) = neighbour_roots(roots, i, k);
        let mut a = 1.0;
        for h in 1..=m {
            let (x, y) = (powi(ur, h - m - 1), powi(vr, h));
            pu[(h - 1) as usize] = x;
            pv[(h - 1) as usize] = y;
            a += x + y;
        }
        let q = p / a;
        let mu = m as usize;
        for (o, x) in o[..mu].iter_mut().zip(&pu) {
            *o = q * x;
        }
        o[mu] = q;
        for (o, y) in o[mu + 1..].iter_mut().zip(&pv) {
            *o = q * y;
        }
    }
}

/// [`split_subbands`] computing every power where it is used (the form
/// before, for N_b beyond the stack arrays; the tests' reference).
fn split_subbands_powi(msp: &[f64], nb: usize, out: &mut Vec<f64>) {
    out.clear();
    let k = msp.len();
    let m = (nb as i32 - 1) / 2;
    let nbf = nb as f64;
    let slope = |a: f64, b: f64| if a > 0.0 && b > 0.0 { b / a } else { 1.0 };
    let roots: Vec<f64> = if nb == 1 {
        Vec::new()
    } else {
        msp.windows(2)
            .map(|w| slope(w[0], w[1]).powf(1.0 / nbf))
            .collect()
    };
    for (i, &p) in msp.iter().enumerate() {
        if nb == 1 || p <= 0.0 {
            out.extend(std::iter::repeat_n(if nb == 1 { p } else { 0.0 }, nb));
            continue;
        }
        // u^((h−m−1)/N_b) = (u^(1/N_b))^(h−m−1): one root per slope (each
        // shared by the two bands it joins), then integer powers (the inner
        // loop of every footprint).
        let (ur, vr) = neighbour_roots(&roots, i, k);
        let mut a = 1.0;
        for h in 1..=m {
            a += powi(ur, h - m - 1) + powi(vr, h);
        }
        let q = p / a;
        for h in 1..=nb as i32 {
            out.push(if h <= m {
                q * powi(ur, h - m - 1)
            } else if h == m + 1 {
                q
            } else {
                q * powi(vr, h - m - 1)
            });
        }
    }
}

/// The slope roots below and above band `i` of `k` (the end bands take
/// their one neighbour's; a single band is flat).
#[inline(always)]
fn neighbour_roots(roots: &[f64], i: usize, k: usize) -> (f64, f64) {
    if k == 1 {
        return (1.0, 1.0);
    }
    let u = if i > 0 { roots[i - 1] } else { roots[0] };
    let v = if i + 1 < k { roots[i] } else { roots[k - 2] };
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powi_has_the_bits_of_f64_powi() {
        for x in [0.3, 1.0471285480508996, 2.5, 1e-3, 7.0, 0.999] {
            for n in -4..=4 {
                assert_eq!(powi(x, n).to_bits(), x.powi(n).to_bits(), "{x}^{n}");
            }
        }
    }

    /// The powers computed once per band give the bits of computing each
    /// where it is used (the form before), zero and single bands included.
    #[test]
    fn split_has_the_bits_of_the_power_per_subband_form() {
        let spectra: Vec<Vec<f64>> = vec![
            vec![],
            vec![3.0],
            vec![0.0],
            (0..24)
                .map(|i| (1e-3 + (i as f64 * 0.618_033_988_749_895).fract()) * 10f64.powi(i % 7))
                .collect(),
            vec![1.0, 4.0, 2.0, 0.0, 3.0, 0.0, 0.0, 5e-9, 7e4],
        ];
        for msp in &spectra {
            for nb in [1, 3, 5, 7, 9, 35] {
                let (mut a, mut b) = (vec![9.0], vec![9.0]);
                split_subbands(msp, nb, &mut a);
                split_subbands_powi(msp, nb, &mut b);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&a), bits(&b), "{msp:?}, N_b = {nb}");
            }
        }
    }

    /// The fast roots give the subbands to rounding: relative 1e-13 with
    /// slopes up to 1e155 (e^(ln s / N_b) carries the rounding of ln s;
    /// neighbouring bands of a real spectrum are within 1e±10), powf for
    /// slopes beyond 1e±300.
    #[test]
    fn fast_split_is_the_split_to_rounding() {
        let msp: Vec<f64> = (0..24)
            .map(|i| (1e-3 + (i as f64 * 0.618_033_988_749_895).fract()) * 10f64.powi(i % 7 - 3))
            .chain([0.0, 3.0, 1e-30, 7.0, 1e150, 1e-155, 3.0])
            .collect();
        for nb in [1, 3, 5, 9] {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            split_subbands(&msp, nb, &mut a);
            split_subbands_fast(&msp, nb, &mut b);
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-13 * x.abs(), "{x} vs {y}, N_b = {nb}");
            }
        }
    }

    #[test]
    fn subbands_sum_to_the_band_and_follow_the_slopes() {
        let msp = [1.0, 4.0, 2.0, 0.0, 3.0];
        let mut sub = Vec::new();
        split_subbands(&msp, 5, &mut sub);
        for (i, p) in msp.iter().enumerate() {
            let s: f64 = sub[i * 5..i * 5 + 5].iter().sum();
            assert!((s - p).abs() < 1e-12 * p.max(1.0), "band {i}");
        }
        // Band 1 (4.0): lower slope u = 4, upper v = 0.5 (NOTES 5.1):
        // subband h carries p/A · u^((h−3)/5) for h ≤ 2, v^((h−3)/5) for h ≥ 4.
        let (u, v): (f64, f64) = (4.0, 0.5);
        let a =
            1.0 + u.powf(-2.0 / 5.0) + v.powf(1.0 / 5.0) + u.powf(-1.0 / 5.0) + v.powf(2.0 / 5.0);
        let expect =
            [u.powf(-0.4), u.powf(-0.2), 1.0, v.powf(0.2), v.powf(0.4)].map(|x| 4.0 / a * x);
        for h in 0..5 {
            assert!((sub[5 + h] - expect[h]).abs() < 1e-12);
        }
        // A zero band stays zero.
        assert!(sub[15..20].iter().all(|x| *x == 0.0));
        // A flat spectrum splits evenly.
        split_subbands(&[2.0, 2.0, 2.0], 3, &mut sub);
        assert!(sub.iter().all(|x| (x - 2.0 / 3.0).abs() < 1e-15));
    }
}
