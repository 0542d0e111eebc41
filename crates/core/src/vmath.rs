//! Exponentials, logarithms, sines and cosines as lane functions: plain
//! scalar code that LLVM vectorises when it is called in a loop over a
//! slice (2 lanes with the baseline SSE2, 4 inside a caller's
//! `#[target_feature(enable = "avx2")]` copy, chosen at run time by
//! [`avx2`]). No FMA is enabled anywhere, so each lane's bits are the same
//! on every machine and on both paths.
//!
//! [`exp_lane`] and [`sin_cos_lane`] are `wide` 0.7's f64x4 polynomials
//! (Agner Fog's vector class library, within a few ulp of libm) with the
//! same IEEE operations in the same order as `wide` performs them on SSE2
//! (its `mul_add` a multiply then an add there, its `round` the 2^52
//! trick, its negation 0 − x), so they give `wide`'s bits
//! (propagation::vmath's tests). [`ln_lane`] is Cephes' `log` (within an
//! ulp or two of libm). Used by the footprint's kernels (issue 17).

// The polynomial constants are `wide`'s, digit for digit.
#![allow(clippy::excessive_precision)]

/// Whether the AVX2 forms may run: the CPU has AVX2 and the environment
/// variable `ANOPP_NO_AVX2` is not set (which runs the baseline forms, to
/// check that both give the same bytes: tests/footprint.rs). Detected once.
#[inline]
pub fn avx2() -> bool {
    static AVX2: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *AVX2.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        let cpu = std::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let cpu = false;
        cpu && std::env::var_os("ANOPP_NO_AVX2").is_none()
    })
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
pub fn exp_lane(x: f64) -> f64 {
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
pub fn sin_cos_lane(x: f64) -> (f64, f64, bool) {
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

/// ln x for positive, normal, finite x (callers clamp; anything else gives
/// a meaningless number, not a NaN): Cephes' `log`, x = 2^e m with
/// m in [√½, √2), ln m by its rational approximation.
#[inline(always)]
pub fn ln_lane(x: f64) -> f64 {
    const P: [f64; 6] = [
        1.01875663804580931796E-4,
        4.97494994976747001425E-1,
        4.70579119878881725854E0,
        1.44989225341610930846E1,
        1.79368678507819816313E1,
        7.70838733755885391666E0,
    ];
    const Q: [f64; 5] = [
        1.12873587189167450590E1,
        4.52279145837532221105E1,
        8.29875266912776603211E1,
        7.11544750618563894466E1,
        2.31251620126765340583E1,
    ];
    const C1: f64 = 0.693359375;
    const C2: f64 = -2.121944400546905827679e-4;
    let bits = x.to_bits();
    // m in [0.5, 1) and the exponent as a float, without an int → float
    // conversion (none is vectorised before AVX-512).
    let m = f64::from_bits((bits & 0x000F_FFFF_FFFF_FFFF) | 0x3FE0_0000_0000_0000);
    let e = f64::from_bits((bits >> 52) | TWO52.to_bits()) - (TWO52 + 1022.0);
    let low = m < std::f64::consts::FRAC_1_SQRT_2;
    let e = if low { e - 1.0 } else { e };
    let x = if low { m + m - 1.0 } else { m - 1.0 };
    let z = x * x;
    let p = ((((P[0] * x + P[1]) * x + P[2]) * x + P[3]) * x + P[4]) * x + P[5];
    let q = ((((x + Q[0]) * x + Q[1]) * x + Q[2]) * x + Q[3]) * x + Q[4];
    let y = x * (z * p / q) + e * C2 - 0.5 * z;
    (x + y) + e * C1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_matches_libm_to_an_ulp_or_two() {
        for i in 0..200_000 {
            let u = (i as f64 * 0.618_033_988_749_895).fract();
            let x = 10f64.powf(-300.0 + 600.0 * u);
            for x in [x, 1.0 + (u - 0.5) * 1e-3, 0.5 + u] {
                let (a, b) = (ln_lane(x), x.ln());
                assert!(
                    (a - b).abs() <= 2.0 * f64::EPSILON * b.abs() || (a - b).abs() < 1e-19,
                    "ln({x}) = {a} vs {b}"
                );
            }
        }
        assert_eq!(ln_lane(1.0), 0.0);
    }

    #[test]
    fn exp_and_sin_cos_match_libm() {
        for i in 0..20_000 {
            let x = -700.0 + 0.07 * i as f64;
            let (a, b) = (exp_lane(x), x.exp());
            assert!((a - b).abs() <= 4.0 * f64::EPSILON * b, "exp({x})");
            let y = -100.0 + 0.01 * i as f64;
            let (s, c, ok) = sin_cos_lane(y);
            assert!(ok);
            assert!((s - y.sin()).abs() <= 4.0 * f64::EPSILON, "sin({y})");
            assert!((c - y.cos()).abs() <= 4.0 * f64::EPSILON, "cos({y})");
        }
    }
}
