//! Exponentials, sines and cosines many at a time for the footprint's inner
//! loops (eqs 14 and 18), where libm's scalar calls were a third of the
//! time. Used with `ground_method = "cache"` only, so PRO's default path
//! keeps libm's bits.
//!
//! The lane functions are `anopp_core::vmath`'s (`wide` 0.7's f64x4
//! polynomials lane by lane, with `wide`'s SSE2 operations): loops over
//! slices of them are vectorised by LLVM, 4 lanes wide with AVX2 where the
//! CPU has it (chosen at run time, [`avx2`]), and give the bits of `wide`'s
//! f64x4 on every machine (tests below and in `ground_cache`), so the
//! golden outputs do not depend on the CPU.

pub use anopp_core::vmath::{avx2, exp_lane, ln_lane, sin_cos_lane};

#[inline(always)]
fn exp_slice(v: &mut [f64]) {
    let n4 = v.len() / 4 * 4;
    let (body, rest) = v.split_at_mut(n4);
    for x in body {
        *x = exp_lane(*x);
    }
    // `wide` was applied to whole groups of four; the rest went to libm.
    for x in rest {
        *x = x.exp();
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn exp_slice_avx2(v: &mut [f64]) {
    exp_slice(v)
}

/// `v[i] = exp(v[i])` (`wide`'s exp in groups of four, libm for the rest).
pub fn exp_in_place(v: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 (checked just above).
        unsafe { exp_slice_avx2(v) };
        return;
    }
    exp_slice(v)
}

/// The former form, `wide`'s f64x4 itself: the reference of the tests.
#[cfg(test)]
pub(crate) fn exp_in_place_wide(v: &mut [f64]) {
    use wide::f64x4;
    let mut chunks = v.chunks_exact_mut(4);
    for c in &mut chunks {
        let x: [f64; 4] = [c[0], c[1], c[2], c[3]];
        c.copy_from_slice(&f64x4::from(x).exp().to_array());
    }
    for x in chunks.into_remainder() {
        *x = x.exp();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spread of arguments: wide ranges, ±0, tiny, NaN-free and with the
    /// special values exp and sin_cos treat apart.
    pub(crate) fn arguments() -> Vec<f64> {
        let mut v: Vec<f64> = (0..4000)
            .map(|i| {
                let u = (i as f64 * 0.618_033_988_749_895).fract();
                let mag = 10f64.powf(-12.0 + 18.0 * u);
                if i % 2 == 0 {
                    mag
                } else {
                    -mag
                }
            })
            .collect();
        v.extend((0..400).map(|i| -750.0 + 3.77 * i as f64));
        v.extend((0..200).map(|i| i as f64 * std::f64::consts::FRAC_PI_4));
        v.extend([0.0, -0.0, 708.39, -708.39, 708.38, 1e-300, 5e-324]);
        v
    }

    #[test]
    fn exp_has_the_bits_of_wide() {
        for n in [0, 1, 3, 4, 7, 120, 203] {
            let base: Vec<f64> = arguments().into_iter().take(n).collect();
            for args in [base.clone(), arguments()] {
                let (mut a, mut b, mut c) = (args.clone(), args.clone(), args.clone());
                exp_in_place(&mut a);
                exp_slice(&mut b);
                exp_in_place_wide(&mut c);
                for i in 0..args.len() {
                    assert_eq!(a[i].to_bits(), c[i].to_bits(), "exp({})", args[i]);
                    assert_eq!(b[i].to_bits(), c[i].to_bits(), "exp({})", args[i]);
                }
            }
        }
        let mut s = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 800.0];
        let mut w = s;
        exp_in_place(&mut s);
        exp_in_place_wide(&mut w);
        assert_eq!(s.map(f64::to_bits), w.map(f64::to_bits));
    }

    #[test]
    fn sin_cos_has_the_bits_of_wide() {
        use wide::f64x4;
        for x in arguments() {
            let (s, c, ok) = sin_cos_lane(x);
            let (ws, wc) = f64x4::splat(x).sin_cos();
            if ok {
                assert_eq!(s.to_bits(), ws.to_array()[0].to_bits(), "sin({x})");
                assert_eq!(c.to_bits(), wc.to_array()[0].to_bits(), "cos({x})");
            } else {
                assert!(x.abs() > 3e15, "{x}");
            }
        }
        assert!(!sin_cos_lane(f64::NAN).2 && !sin_cos_lane(f64::INFINITY).2);
    }

    #[test]
    fn matches_libm_to_a_few_ulp() {
        let mut v: Vec<f64> = (0..203).map(|i| -40.0 + 0.2 * i as f64).collect();
        let want: Vec<f64> = v.iter().map(|x| x.exp()).collect();
        exp_in_place(&mut v);
        for (a, b) in v.iter().zip(&want) {
            assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs(), "{a} vs {b}");
        }
        for i in 0..1000 {
            let x = -50.0 + 0.1 * i as f64;
            let (s, c, _) = sin_cos_lane(x);
            assert!((s - x.sin()).abs() <= 4.0 * f64::EPSILON, "sin {x}");
            assert!((c - x.cos()).abs() <= 4.0 * f64::EPSILON, "cos {x}");
        }
    }
}
