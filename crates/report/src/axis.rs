//! Axis transforms (data value → SVG pixel) and tick generation.
//!
//! Every coordinate written to an SVG goes through [`Axis::map`] and then
//! [`coord`], so a test can recompute where a marker must be.

/// How an axis spaces its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    /// Base-10 logarithmic; `lo` and `hi` must be positive.
    Log10,
}

/// An affine (or log-affine) map from the data interval `[lo, hi]` onto the
/// pixel interval `[px_lo, px_hi]`. For a vertical axis `px_lo` is the
/// bottom of the panel (the larger SVG y), so higher values plot higher.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub px_lo: f64,
    pub px_hi: f64,
    pub scale: Scale,
}

impl Axis {
    /// A linear axis from the values `lo, hi` to the pixels `px_lo, px_hi`.
    pub fn linear((lo, hi): (f64, f64), (px_lo, px_hi): (f64, f64)) -> Axis {
        Axis {
            lo,
            hi,
            px_lo,
            px_hi,
            scale: Scale::Linear,
        }
    }
    /// A log10 axis, as [`Axis::linear`].
    pub fn log10(values: (f64, f64), pixels: (f64, f64)) -> Axis {
        Axis {
            scale: Scale::Log10,
            ..Axis::linear(values, pixels)
        }
    }
    /// Pixel position of the data value `v`:
    /// `px_lo + (f(v) − f(lo)) / (f(hi) − f(lo)) · (px_hi − px_lo)` with
    /// `f` the identity (linear) or `log10` (log). Values outside `[lo, hi]`
    /// extrapolate; a log axis maps non-positive values to `px_lo`.
    pub fn map(&self, v: f64) -> f64 {
        let (a, b, x) = match self.scale {
            Scale::Linear => (self.lo, self.hi, v),
            Scale::Log10 => {
                if !(v > 0.0) {
                    return self.px_lo;
                }
                (self.lo.log10(), self.hi.log10(), v.log10())
            }
        };
        let span = b - a;
        if !(span.abs() > 0.0) || !span.is_finite() {
            return 0.5 * (self.px_lo + self.px_hi);
        }
        self.px_lo + (x - a) / span * (self.px_hi - self.px_lo)
    }
}

/// The fixed text form of a pixel coordinate: two decimals, never `-0.00`.
pub fn coord(px: f64) -> String {
    let s = format!("{px:.2}");
    if s == "-0.00" {
        "0.00".to_string()
    } else {
        s
    }
}

/// A "nice" tick step (1, 2 or 5 × 10^k) giving about `target` intervals
/// over `span`.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let target = target.max(1) as f64;
    if !(span > 0.0) || !span.is_finite() {
        return 1.0;
    }
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let m = if norm <= 1.0 {
        1.0
    } else if norm <= 2.0 {
        2.0
    } else if norm <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// A data range widened to whole tick steps: `(lo, hi, step)`. A degenerate
/// range (one value) is widened by `pad` either side first.
pub fn nice_range(min: f64, max: f64, pad: f64, target: usize) -> (f64, f64, f64) {
    let (mut a, mut b) = (min.min(max), min.max(max));
    if !(b - a > 0.0) {
        a -= pad;
        b += pad;
    }
    let step = nice_step(b - a, target);
    let lo = (a / step).floor() * step;
    let hi = (b / step).ceil() * step;
    (lo, hi, step)
}

/// Tick values `k · step` inside `[lo, hi]` (at most 200 of them).
pub fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0) || !(hi >= lo) {
        return Vec::new();
    }
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    if !(last - first < 200.0) {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut k = first;
    while k <= last {
        // `+ 0.0` turns -0 into 0 so labels never read "-0".
        out.push(k * step + 0.0);
        k += 1.0;
    }
    out
}

/// Decimals needed to print multiples of `step` exactly (0 for steps ≥ 1).
pub fn decimals_for(step: f64) -> usize {
    if !(step > 0.0) || step >= 1.0 {
        return 0;
    }
    let d = (-step.log10()).ceil();
    if d.is_finite() {
        (d as usize).min(6)
    } else {
        0
    }
}

/// `x` with `d` decimals, never `-0`.
pub fn fixed(x: f64, d: usize) -> String {
    let s = format!("{:.*}", d, x);
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// `(min, max)` of the values, `(0, 0)` when there are none.
pub(crate) fn min_max<'a>(v: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &x in v {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo > hi {
        (0.0, 0.0)
    } else {
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_map_endpoints_and_midpoint() {
        let a = Axis::linear((0.0, 10.0), (100.0, 300.0));
        assert_eq!(a.map(0.0), 100.0);
        assert_eq!(a.map(10.0), 300.0);
        assert_eq!(a.map(5.0), 200.0);
        // Vertical axis: px_lo below px_hi in value, above in SVG y.
        let v = Axis::linear((60.0, 100.0), (400.0, 50.0));
        assert_eq!(v.map(100.0), 50.0);
        assert_eq!(v.map(80.0), 225.0);
    }

    #[test]
    fn log_map() {
        let a = Axis::log10((10.0, 1000.0), (0.0, 200.0));
        assert!((a.map(100.0) - 100.0).abs() < 1e-12);
        assert_eq!(a.map(-1.0), 0.0);
    }

    #[test]
    fn ranges_and_ticks() {
        let (lo, hi, step) = nice_range(0.3, 9.7, 1.0, 8);
        assert_eq!((lo, hi, step), (0.0, 10.0, 2.0));
        assert_eq!(ticks(lo, hi, step), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let (lo, hi, _) = nice_range(5.0, 5.0, 1.0, 8);
        assert!(lo < 5.0 && hi > 5.0);
        assert_eq!(decimals_for(0.5), 1);
        assert_eq!(decimals_for(0.25), 1);
        assert_eq!(decimals_for(2.0), 0);
        assert_eq!(fixed(-0.0001, 1), "0.0");
        assert_eq!(coord(-0.001), "0.00");
        assert_eq!(coord(12.345678), "12.35");
    }
}
