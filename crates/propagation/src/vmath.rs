//! Exponentials, sines and cosines many at a time for the footprint's inner
//! loops (eqs 14 and 18), where libm's scalar calls were a third of the
//! time. Used with `ground_method = "cache"` only, so PRO's default path
//! keeps libm's bits.
//!
//! The functions are `wide` 0.7's f64x4 polynomials (Agner Fog's vector
//! class library, within a few ulp of libm) written lane by lane with the
//! same IEEE operations in the same order as `wide` performs them on
//! SSE2 (its `mul_add` is a multiply then an add there, its `round` the
//! 2^52 trick, its negation 0 − x). Plain loops over slices of them are
//! vectorised by LLVM: 2 lanes with the baseline SSE2, 4 with AVX2 where
//! the CPU has it (chosen at run time, [`avx2`]). No FMA is enabled, so
//! both give the bits of `wide`'s f64x4 on every machine (tests below and
//! in `ground_cache`), and the golden outputs do not depend on the CPU.

// The polynomial constants are `wide`'s, digit for digit.
#![allow(clippy::excessive_precision)]

/// Whether the AVX2 forms may run (detected once; std caches it).
#[inline]
pub fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

const SIGN: u64 = 1 << 63;
const TWO52: f64 = 4503599627370496.0;
/// Below this |x| · 2/π the quadrant is read from the bits of y + 2^52
/// (vectorisable) instead of `y as i64`; at or above it (or NaN) callers
/// fall back to `wide` itself.
const QUADRANT_LIMIT: f64 = 2251799813685248.0; // 2^51

/// a · b + c, `wide`'s `mul_add` without FMA.
#[inline(always)]
fn ma(a: f64, b: f64, c: f64) -> f64 {
    a * b + c
}

/// c − a · b, `wide`'s `mul_neg_add` without FMA.
#[inline(always)]
fn mna(a: f64, b: f64, c: f64) -> f64 {
    c - a * b
}

/// Round to nearest, ties to even: `wide`'s SSE2 `round`.
#[inline(always)]
fn round(x: f64) -> f64 {
    let m = f64::from_bits(TWO52.to_bits() | (x.to_bits() & SIGN));
    x + m - m
}

/// `wide`'s `is_finite` (exponent not all ones).
#[inline(always)]
fn finite(x: f64) -> bool {
    const E: u64 = 0xFFE0_0000_0000_0000;
    (x.to_bits() << 1) & E != E
}

/// e^x as `wide`'s `f64x4::exp` (0 for |x| ≥ 708.39 and non-finite x).
#[inline(always)]
pub(crate) fn exp_lane(x: f64) -> f64 {
    const P2: f64 = 1.0 / 2.0;
    const P3: f64 = 1.0 / 6.0;
    const P4: f64 = 1. / 24.;
    const P5: f64 = 1. / 120.;
    const P6: f64 = 1. / 720.;
    const P7: f64 = 1. / 5040.;
    const P8: f64 = 1. / 40320.;
    const P9: f64 = 1. / 362880.;
    const P10: f64 = 1. / 3628800.;
    const P11: f64 = 1. / 39916800.;
    const P12: f64 = 1. / 479001600.;
    const P13: f64 = 1. / 6227020800.;
    const LN2D_HI: f64 = 0.693145751953125;
    const LN2D_LO: f64 = 1.42860682030941723212E-6;
    let r = round(x * std::f64::consts::LOG2_E);
    let xr = mna(r, LN2D_HI, x);
    let xr = mna(r, LN2D_LO, xr);
    // polynomial_13 of `wide`.
    let x2 = xr * xr;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let hi = ma(
        x4,
        ma(xr, P13, P12),
        ma(x2, ma(xr, P11, P10), ma(xr, P9, P8)),
    );
    let lo = ma(
        x4,
        ma(x2, ma(xr, P7, P6), ma(xr, P5, P4)),
        ma(x2, ma(xr, P3, P2), xr),
    );
    let z = ma(x8, hi, lo);
    // vm_pow2n: 2^r from the bits of r + 1023 + 2^52.
    let n2 = f64::from_bits((r + (1023.0 + TWO52)).to_bits() << 52);
    let z = (z + 1.0) * n2;
    if x.abs() < 708.39 && finite(x) {
        z
    } else {
        0.0
    }
}

/// polynomial_5 of `wide`.
#[inline(always)]
fn poly5(x: f64, c: [f64; 6]) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    ma(
        ma(c[3], x, c[2]),
        x2,
        ma(ma(c[5], x, c[4]), x4, ma(c[1], x, c[0])),
    )
}

/// (sin x, cos x) as `wide`'s `f64x4::sin_cos`, and whether |x| was small
/// enough for the quadrant to be read from bits (else the caller must use
/// `wide`).
#[inline(always)]
pub(crate) fn sin_cos_lane(x: f64) -> (f64, f64, bool) {
    const PS: [f64; 6] = [
        -1.66666666666666307295E-1,
        8.33333333332211858878E-3,
        -1.98412698295895385996E-4,
        2.75573136213857245213E-6,
        -2.50507477628578072866E-8,
        1.58962301576546568060E-10,
    ];
    const PC: [f64; 6] = [
        4.16666666666665929218E-2,
        -1.38888888888730564116E-3,
        2.48015872888517045348E-5,
        -2.75573141792967388112E-7,
        2.08757008419747316778E-9,
        -1.13585365213876817300E-11,
    ];
    const DP1: f64 = 7.853981554508209228515625E-1 * 2.;
    const DP2: f64 = 7.94662735614792836714E-9 * 2.;
    const DP3: f64 = 3.06161699786838294307E-17 * 2.;
    const TWO_OVER_PI: f64 = 2.0 / std::f64::consts::PI;
    let xa = x.abs();
    let t = xa * TWO_OVER_PI;
    let ok = t < QUADRANT_LIMIT;
    let y = round(t);
    // y as i64 for 0 ≤ y < 2^52: the low mantissa bits of y + 2^52. (Past
    // that `wide` also zeroes s and sets c = 1 where q > 2^55; the caller
    // falls back to it.)
    let q = (y + TWO52).to_bits().wrapping_sub(TWO52.to_bits());
    let xr = mna(y, DP3, mna(y, DP2, mna(y, DP1, xa)));
    let x2 = xr * xr;
    let s = ma(xr * x2, poly5(x2, PS), xr);
    let c = ma(x2 * x2, poly5(x2, PC), mna(x2, 0.5, 1.0));
    let swap = q & 1 != 0;
    let sin1 = if swap { c } else { s };
    let sin1 = f64::from_bits(sin1.to_bits() ^ (((q << 62) ^ x.to_bits()) & SIGN));
    let cos1 = if swap { s } else { c };
    let cos1 = f64::from_bits(cos1.to_bits() ^ ((q.wrapping_add(1) & 2) << 62));
    (sin1, cos1, ok)
}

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
