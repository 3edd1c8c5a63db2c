//! The floating-point type the geometry is computed in: `f32` (the default, half the memory and
//! more rays per second) or `f64` (`--precision f64`), behind one trait so the intersection
//! tests, the BVH, the error bounds and the ray spawning are one piece of code for both.
//!
//! [`Real`] is the scalar and [`Real::V`] its glam vector (`Vec3` or `DVec3`); both are
//! implemented by one macro that only delegates to glam and `core`, so the two precisions cannot
//! drift apart. The scene model stays `f64` and is converted when the BVH is built; shading
//! (lights, colours, Snell's law) stays `f64`, since its rounding never decides a hit.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

use glam::{DVec3, Vec3};

/// A scalar the geometry can be computed in.
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialOrd
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<Self::V, Output = Self::V>
{
    /// The 3-vector of this scalar.
    type V: Vector<Self>;
    /// Name as the command line spells it.
    const NAME: &'static str;
    /// Machine epsilon (the spacing of floats just above 1).
    const EPSILON: Self;
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// +∞.
    const INFINITY: Self;
    /// −∞.
    const NEG_INFINITY: Self;
    /// Nearest value (rounded to nearest).
    fn from_f64(x: f64) -> Self;
    /// The exact `f64` value.
    fn to_f64(self) -> f64;
    /// Index conversion, exact for the small counts it is used for.
    fn from_usize(n: usize) -> Self;
    /// Truncate toward zero (a non-negative value to a bin index).
    fn to_usize(self) -> usize;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// |self| with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// The larger (the other when one is NaN).
    fn max(self, o: Self) -> Self;
    /// The smaller (the other when one is NaN).
    fn min(self, o: Self) -> Self;
    /// The next representable value toward +∞.
    fn next_up(self) -> Self;
    /// The next representable value toward −∞.
    fn next_down(self) -> Self;
    /// Whether the value is finite.
    fn is_finite(self) -> bool;
}

/// A 3-vector of `T`, the operations of glam's `Vec3`/`DVec3` that the tracer uses.
pub trait Vector<T>:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<T, Output = Self>
    + Div<Output = Self>
    + Div<T, Output = Self>
    + Neg<Output = Self>
{
    /// (0, 0, 0).
    const ZERO: Self;
    /// (1, 1, 1).
    const ONE: Self;
    /// All +∞ (the empty box's minimum).
    const INFINITY: Self;
    /// All −∞.
    const NEG_INFINITY: Self;
    /// From components.
    fn new(x: T, y: T, z: T) -> Self;
    /// All components `v`.
    fn splat(v: T) -> Self;
    /// The components.
    fn to_array(self) -> [T; 3];
    /// From components.
    fn from_array(a: [T; 3]) -> Self;
    /// Rounded from `f64`.
    fn from_dvec3(v: DVec3) -> Self;
    /// Exactly to `f64`.
    fn to_dvec3(self) -> DVec3;
    /// Dot product.
    fn dot(self, o: Self) -> T;
    /// Cross product.
    fn cross(self, o: Self) -> Self;
    /// Euclidean length.
    fn length(self) -> T;
    /// Squared length.
    fn length_squared(self) -> T;
    /// Unit vector (NaN for zero).
    fn normalize(self) -> Self;
    /// Componentwise |·|.
    fn abs(self) -> Self;
    /// Componentwise minimum.
    fn min(self, o: Self) -> Self;
    /// Componentwise maximum.
    fn max(self, o: Self) -> Self;
    /// Smallest component.
    fn min_element(self) -> T;
    /// Largest component.
    fn max_element(self) -> T;
    /// NaN components replaced by `r`.
    fn nan_to(self, r: T) -> Self;
}

macro_rules! real {
    ($t:ty, $v:ty, $name:literal) => {
        impl Real for $t {
            type V = $v;
            const NAME: &'static str = $name;
            const EPSILON: $t = <$t>::EPSILON;
            const ZERO: $t = 0.0;
            const ONE: $t = 1.0;
            const INFINITY: $t = <$t>::INFINITY;
            const NEG_INFINITY: $t = <$t>::NEG_INFINITY;
            #[inline(always)]
            fn from_f64(x: f64) -> $t {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn from_usize(n: usize) -> $t {
                n as $t
            }
            #[inline(always)]
            fn to_usize(self) -> usize {
                self as usize
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn abs(self) -> $t {
                <$t>::abs(self)
            }
            #[inline(always)]
            fn copysign(self, sign: $t) -> $t {
                <$t>::copysign(self, sign)
            }
            #[inline(always)]
            fn max(self, o: $t) -> $t {
                <$t>::max(self, o)
            }
            #[inline(always)]
            fn min(self, o: $t) -> $t {
                <$t>::min(self, o)
            }
            #[inline(always)]
            fn next_up(self) -> $t {
                <$t>::next_up(self)
            }
            #[inline(always)]
            fn next_down(self) -> $t {
                <$t>::next_down(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
        }

        impl Vector<$t> for $v {
            const ZERO: $v = <$v>::ZERO;
            const ONE: $v = <$v>::ONE;
            const INFINITY: $v = <$v>::INFINITY;
            const NEG_INFINITY: $v = <$v>::NEG_INFINITY;
            #[inline(always)]
            fn new(x: $t, y: $t, z: $t) -> $v {
                <$v>::new(x, y, z)
            }
            #[inline(always)]
            fn splat(v: $t) -> $v {
                <$v>::splat(v)
            }
            #[inline(always)]
            fn to_array(self) -> [$t; 3] {
                <$v>::to_array(&self)
            }
            #[inline(always)]
            fn from_array(a: [$t; 3]) -> $v {
                <$v>::from_array(a)
            }
            #[inline(always)]
            fn from_dvec3(v: DVec3) -> $v {
                <$v>::new(v.x as $t, v.y as $t, v.z as $t)
            }
            #[inline(always)]
            fn to_dvec3(self) -> DVec3 {
                DVec3::new(self.x as f64, self.y as f64, self.z as f64)
            }
            #[inline(always)]
            fn dot(self, o: $v) -> $t {
                <$v>::dot(self, o)
            }
            #[inline(always)]
            fn cross(self, o: $v) -> $v {
                <$v>::cross(self, o)
            }
            #[inline(always)]
            fn length(self) -> $t {
                <$v>::length(self)
            }
            #[inline(always)]
            fn length_squared(self) -> $t {
                <$v>::length_squared(self)
            }
            #[inline(always)]
            fn normalize(self) -> $v {
                <$v>::normalize(self)
            }
            #[inline(always)]
            fn abs(self) -> $v {
                <$v>::abs(self)
            }
            #[inline(always)]
            fn min(self, o: $v) -> $v {
                <$v>::min(self, o)
            }
            #[inline(always)]
            fn max(self, o: $v) -> $v {
                <$v>::max(self, o)
            }
            #[inline(always)]
            fn min_element(self) -> $t {
                <$v>::min_element(self)
            }
            #[inline(always)]
            fn max_element(self) -> $t {
                <$v>::max_element(self)
            }
            #[inline(always)]
            fn nan_to(self, r: $t) -> $v {
                <$v>::select(self.is_nan_mask(), <$v>::splat(r), self)
            }
        }
    };
}

real!(f32, Vec3, "f32");
real!(f64, DVec3, "f64");

/// γ(n) = nu / (1 − nu) with nu = n·ε/2: the bound on the relative error of n chained
/// operations in `R` (Higham; pbrt-v4 `gamma`).
#[inline(always)]
pub fn gamma<R: Real>(n: u32) -> R {
    let nu = R::from_usize(n as usize) * R::EPSILON * R::from_f64(0.5);
    nu / (R::ONE - nu)
}

/// The precision chosen on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// Single precision (the default).
    #[default]
    F32,
    /// Double precision.
    F64,
}

impl std::fmt::Display for Precision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Precision::F32 => f32::NAME,
            Precision::F64 => f64::NAME,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_matches_its_definition_in_both_precisions() {
        let u = f64::EPSILON / 2.0;
        assert_eq!(gamma::<f64>(5), 5.0 * u / (1.0 - 5.0 * u));
        assert!(gamma::<f64>(1) > 1.1e-16 && gamma::<f64>(1) < 1.2e-16);
        let u = f32::EPSILON / 2.0;
        assert_eq!(gamma::<f32>(3), 3.0 * u / (1.0 - 3.0 * u));
        assert!(gamma::<f32>(1) > 5.9e-8 && gamma::<f32>(1) < 6.0e-8);
    }

    #[test]
    fn vectors_agree_across_precisions() {
        let d = DVec3::new(1.0, -2.0, 2.0);
        let f = Vec3::from_dvec3(d);
        assert_eq!(f.length(), 3.0);
        let unit = Vector::to_dvec3(Vector::normalize(f));
        assert!((unit - d / 3.0).length() < 1e-7, "{unit}");
        assert_eq!(
            Vector::nan_to(Vec3::new(f32::NAN, 1.0, 2.0), 7.0),
            Vec3::new(7.0, 1.0, 2.0)
        );
    }
}
