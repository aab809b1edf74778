//! Interval arithmetic in f64 that encloses what an f32 GPU may compute: every operation
//! widens its exact result by [`ULPS_PER_OP`] units of f32 rounding (2^-24 relative) plus
//! f32's smallest normal (a GPU may flush subnormal results to zero). The lighting
//! enclosure ([`super::enclosure`]) is built from these.
//!
//! Ends are f64 and kept within +-f64::MAX (no NaN: an operation whose result would be NaN,
//! such as 0 * inf, gives the whole line). f32 overflow is the caller's business (the
//! shader clamps partial sums to +-FLT_MAX, [`Interval::finite`]).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// f32's unit roundoff, 2^-24.
pub const U: f64 = 1.0 / 16_777_216.0;
/// Rounding allowance per operation, in units of [`U`]: Vulkan allows 2.5 ULP for a
/// division and 2 ULP for `inverseSqrt`; additions and products are correctly rounded
/// (0.5 ULP), so 4 (= 2 ULP) covers any single operation, fused or not.
pub const ULPS_PER_OP: f64 = 4.0;
/// f32's smallest positive normal value: results below it may be flushed to zero.
pub const FLUSH: f64 = f32::MIN_POSITIVE as f64;

/// A closed interval `[lo, hi]` of reals (`lo <= hi`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// The whole line.
    pub const ALL: Interval = Interval {
        lo: -f64::MAX,
        hi: f64::MAX,
    };

    /// The single point `x` (an exactly representable input).
    pub fn point(x: f64) -> Self {
        Self { lo: x, hi: x }
    }

    /// `[lo, hi]`, with NaN ends taken as the whole line.
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo.is_nan() || hi.is_nan() {
            return Self::ALL;
        }
        Self {
            lo: lo.min(hi).max(-f64::MAX),
            hi: hi.max(lo).min(f64::MAX),
        }
    }

    /// `x +- r`.
    pub fn around(x: f64, r: f64) -> Self {
        Self::new(x - r, x + r)
    }

    /// The largest magnitude in the interval.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// Widened by one operation's rounding (relative) and flushing (absolute).
    pub fn rounded(self) -> Self {
        let r = ULPS_PER_OP * U;
        Self::new(
            self.lo - r * self.lo.abs() - FLUSH,
            self.hi + r * self.hi.abs() + FLUSH,
        )
    }

    /// The smallest interval holding both.
    pub fn hull(self, other: Self) -> Self {
        Self::new(self.lo.min(other.lo), self.hi.max(other.hi))
    }

    /// Whether `x` lies in the interval.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Each end clamped to `[lo, hi]` (clamp is monotone, so this encloses the clamp).
    pub fn clamp(self, lo: f64, hi: f64) -> Self {
        Self::new(self.lo.clamp(lo, hi), self.hi.clamp(lo, hi))
    }

    /// The shader's `finite4` per channel: clamp to the finite f32 range.
    pub fn finite(self) -> Self {
        self.clamp(-(f32::MAX as f64), f32::MAX as f64)
    }

    /// `1 / x` for an interval not containing 0 (else the whole line), rounded.
    pub fn recip(self) -> Self {
        if self.lo > 0.0 || self.hi < 0.0 {
            Self::new(1.0 / self.hi, 1.0 / self.lo).rounded()
        } else {
            Self::ALL
        }
    }

    /// `x^p` for `x` in `(0, 1]` (`lo` raised to the smallest positive f64 if 0 or below),
    /// `p` a point, as a GPU's `pow` = `exp2(p * log2(x))`: besides per-op rounding, Vulkan
    /// allows `log2` an absolute error of 2^-21 on [0.5, 2], which `p` multiplies.
    pub fn powf_unit(self, p: f64) -> Self {
        let lo = self.lo.clamp(f64::MIN_POSITIVE, 1.0);
        let hi = self.hi.clamp(f64::MIN_POSITIVE, 1.0);
        let (a, b) = (lo.powf(p), hi.powf(p));
        let exact = Self::new(a.min(b), a.max(b));
        // exp2(y) with y off by e gives a relative error 2^e - 1 ~ e ln 2 (e small).
        let y_error =
            p.abs() * (1.0 / 2_097_152.0) + ULPS_PER_OP * U * (1.0 + (p * lo.log2()).abs());
        let rel = (y_error * std::f64::consts::LN_2).exp_m1();
        Self::new(
            exact.lo * (1.0 - rel) - FLUSH,
            exact.hi * (1.0 + rel) + FLUSH,
        )
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Self) -> Self {
        Self::new(self.lo + o.lo, self.hi + o.hi).rounded()
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Self) -> Self {
        Self::new(self.lo - o.hi, self.hi - o.lo).rounded()
    }
}

impl Div for Interval {
    type Output = Interval;
    /// `self / other`, rounded (the whole line if `other` holds 0).
    #[allow(clippy::suspicious_arithmetic_impl)] // a quotient is a product with the reciprocal
    fn div(self, other: Self) -> Self {
        (self * other.recip()).rounded()
    }
}

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Self {
        Self::new(-self.hi, -self.lo)
    }
}

impl Mul for Interval {
    type Output = Interval;
    fn mul(self, o: Self) -> Self {
        let p = [
            mul0(self.lo, o.lo),
            mul0(self.lo, o.hi),
            mul0(self.hi, o.lo),
            mul0(self.hi, o.hi),
        ];
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self::new(lo, hi).rounded()
    }
}

/// A product where 0 times anything is 0 (the ends are finite, so this only matters for
/// the clamped f64::MAX ends, whose product overflows to inf: kept as +-f64::MAX).
fn mul0(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    (a * b).clamp(-f64::MAX, f64::MAX)
}

/// Three intervals: a camera-space vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IVec3(pub [Interval; 3]);

impl IVec3 {
    /// Exact f64 components, each widened by its own radius.
    pub fn around(v: glam::DVec3, r: glam::DVec3) -> Self {
        Self([
            Interval::around(v.x, r.x),
            Interval::around(v.y, r.y),
            Interval::around(v.z, r.z),
        ])
    }

    /// Each component times `s`.
    pub fn scale(self, s: Interval) -> Self {
        Self(self.0.map(|c| c * s))
    }

    /// Dot product.
    pub fn dot(self, o: Self) -> Interval {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    /// The interval of lengths over the box (exact ends, then rounded as `length`).
    pub fn length(self) -> Interval {
        let near = |c: Interval| {
            if c.contains(0.0) {
                0.0
            } else {
                c.lo.abs().min(c.hi.abs())
            }
        };
        let lo = self.0.iter().map(|&c| near(c).powi(2)).sum::<f64>().sqrt();
        let hi = self.0.iter().map(|&c| c.mag().powi(2)).sum::<f64>().sqrt();
        Interval::new(lo, hi).rounded().rounded()
    }

    /// The shader's `normalize_or_zero` over the box: if the box holds the zero vector the
    /// result may be zero or any unit vector; else each component of `v / |v|` lies within
    /// `2 |radius| / |v|` of the centre's (the perturbation bound of normalisation).
    pub fn normalize_or_zero(self) -> Self {
        if self.0.iter().all(|&c| c == Interval::point(0.0)) {
            return self; // exactly zero on both sides: stays zero
        }
        let len = self.length();
        if len.lo <= 0.0 {
            let unit = Interval::new(-1.0, 1.0);
            return Self([unit; 3]);
        }
        let centre = glam::DVec3::new(
            0.5 * (self.0[0].lo + self.0[0].hi),
            0.5 * (self.0[1].lo + self.0[1].hi),
            0.5 * (self.0[2].lo + self.0[2].hi),
        );
        let radius = glam::DVec3::new(
            0.5 * (self.0[0].hi - self.0[0].lo),
            0.5 * (self.0[1].hi - self.0[1].lo),
            0.5 * (self.0[2].hi - self.0[2].lo),
        );
        let c_len = centre.length();
        let unit = centre / c_len;
        let spread = (2.0 * radius.length() / len.lo).min(2.0) + 3.0 * ULPS_PER_OP * U;
        Self([unit.x, unit.y, unit.z].map(|c| Interval::around(c, spread).clamp(-1.0, 1.0)))
    }
}

impl Add for IVec3 {
    type Output = IVec3;
    /// Component-wise sum.
    fn add(self, o: Self) -> Self {
        Self([0, 1, 2].map(|i| self.0[i] + o.0[i]))
    }
}

impl Sub for IVec3 {
    type Output = IVec3;
    /// Component-wise difference.
    fn sub(self, o: Self) -> Self {
        Self([0, 1, 2].map(|i| self.0[i] - o.0[i]))
    }
}

impl Neg for IVec3 {
    type Output = IVec3;
    /// Negated.
    fn neg(self) -> Self {
        Self(self.0.map(|c| -c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_enclose_their_exact_result() {
        let a = Interval::point(3.0);
        let b = Interval::point(-2.0);
        assert!((a + b).contains(1.0) && (a * b).contains(-6.0) && (a - b).contains(5.0));
        assert!((a / b).contains(-1.5));
        assert!(Interval::new(-1.0, 2.0).recip() == Interval::ALL);
        let p = Interval::point(0.5).powf_unit(2.0);
        assert!(p.contains(0.25) && p.hi - p.lo < 1e-6);
        // 0 * huge is 0, never NaN.
        let z = Interval::point(0.0) * Interval::ALL;
        assert!(z.contains(0.0) && z.mag() < 1e-30);
    }

    #[test]
    fn normalising_a_box_around_zero_gives_any_unit_vector() {
        let v = IVec3::around(glam::DVec3::ZERO, glam::DVec3::splat(1e-3));
        assert_eq!(v.normalize_or_zero().0[0], Interval::new(-1.0, 1.0));
        let w = IVec3::around(glam::DVec3::new(3.0, 4.0, 0.0), glam::DVec3::ZERO);
        let n = w.normalize_or_zero();
        assert!(n.0[0].contains(0.6) && n.0[1].contains(0.8) && n.0[0].hi - n.0[0].lo < 1e-5);
    }
}
