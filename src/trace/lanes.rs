//! Vectors of many rays or hits stored lanes last (`rows[axis][lane]`), and the few vector
//! operations the packet paths need on them.
//!
//! Why: the packet paths (`bvh/packet.rs`, `shade/packet.rs`) must give each lane the bits
//! the single-ray code gets from glam's `Vec3`/`DVec3`, while letting the compiler turn a
//! whole row into vector instructions. So each operation here is glam's, component by component
//! and in glam's order (`dot` is `(x·x′ + y·y′) + z·z′`), written as loops over the lanes; Rust
//! never fuses or reassociates floating point, so the lane results are the scalar ones.
//!
//! # Rules for every lane loop (here, in `bvh/packet.rs`, `geom/triangle.rs`, `shade/`)
//!
//! * **Bit for bit.** Each lane-wise twin of a scalar function (`complete_lanes`,
//!   `offset_origins`, `RayPacket::new`/`parallel`, `add_lit_terms`) does the scalar function's
//!   operations in its order, and a test compares the two on every lane. No FMA is enabled and
//!   `mul_add` is never written, so the dispatched compilations (AVX2, AVX-512) round alike.
//! * **Nothing left out of the dispatched code.** Helpers the compiler may not inline into a
//!   `multiversion` compilation (`Iterator::any`'s `try_fold`, `array::from_fn`, `array::map`,
//!   a closure handed on) then run as baseline code; the hot spots are plain loops. Check with
//!   `objdump` that a dispatched traversal calls nothing but `memcpy`.
//! * **No masked stores.** `if on { new } else { old }` written back to memory compiles to a
//!   masked store (`vmaskmovps`), fast on Intel and ~17 cycles on AMD Zen: write a select with
//!   no reload of the destination, add −0 to keep a lane's sum exactly, or skip the fold when no
//!   lane takes part.
//! * **Rows built whole.** A row that a branch fills completely is built there, not cleared
//!   first and then filled (each clear was a `memset`); rows gathered lane by lane make the
//!   next row load wait on store forwarding, so when every lane holds the same value the row is
//!   built from it whole (`complete_packet`'s one-triangle case).

use crate::trace::precision::{Real, Vector};

/// `N` three-component vectors, per axis and then per lane.
pub type Rows<R, const N: usize> = [[R; N]; 3];

/// The lanes whose bits are set in `mask`, lowest first.
#[inline(always)]
pub fn lanes_of(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            l
        })
    })
}

/// Per lane, the dot product `a·b` in glam's order.
#[inline(always)]
pub fn dot<R: Real, const N: usize>(a: &Rows<R, N>, b: &Rows<R, N>) -> [R; N] {
    let mut out = [R::ZERO; N];
    for (l, out) in out.iter_mut().enumerate() {
        *out = a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l];
    }
    out
}

/// `v` in every lane.
#[inline(always)]
pub fn splat<R: Real, const N: usize>(v: R::V) -> Rows<R, N> {
    let [x, y, z] = v.to_array();
    [[x; N], [y; N], [z; N]]
}

/// Lane `l` of `rows` as a vector.
#[inline(always)]
pub fn lane<R: Real, const N: usize>(rows: &Rows<R, N>, l: usize) -> R::V {
    R::V::new(rows[0][l], rows[1][l], rows[2][l])
}

/// Store `v` into lane `l` of `rows`.
#[inline(always)]
pub fn set_lane<R: Real, const N: usize>(rows: &mut Rows<R, N>, l: usize, v: R::V) {
    for (row, c) in rows.iter_mut().zip(v.to_array()) {
        row[l] = c;
    }
}

/// Every lane of `rows` converted to `f64` (exact from `f32`).
#[inline(always)]
pub fn to_f64<R: Real, const N: usize>(rows: &Rows<R, N>) -> Rows<f64, N> {
    let mut out = [[0.0; N]; 3];
    for (out, row) in out.iter_mut().zip(rows) {
        for (o, &c) in out.iter_mut().zip(row) {
            *o = c.to_f64();
        }
    }
    out
}

/// Every lane of `rows` rounded to `R` (as [`Vector::from_dvec3`] rounds).
#[inline(always)]
pub fn from_f64<R: Real, const N: usize>(rows: &Rows<f64, N>) -> Rows<R, N> {
    let mut out = [[R::ZERO; N]; 3];
    for (out, row) in out.iter_mut().zip(rows) {
        for (o, &c) in out.iter_mut().zip(row) {
            *o = R::from_f64(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec3};

    #[test]
    fn lane_operations_have_glams_bits() {
        // Values whose sums round differently when reassociated.
        let a = [
            Vec3::new(1e8, 1.0, -1e8),
            Vec3::new(0.1, 0.2, 0.3),
            Vec3::new(-3.5e-3, 7.25e5, 1.0 / 3.0),
        ];
        let b = [
            Vec3::new(1.0, 1e-3, 1.0),
            Vec3::new(-0.7, 0.9, 1e-7),
            Vec3::new(2.0e3, -1.0 / 7.0, 9.0),
        ];
        let mut ra: Rows<f32, 3> = [[0.0; 3]; 3];
        let mut rb = ra;
        for l in 0..3 {
            set_lane(&mut ra, l, a[l]);
            set_lane(&mut rb, l, b[l]);
        }
        let d = dot(&ra, &rb);
        let wide = to_f64(&ra);
        for l in 0..3 {
            assert_eq!(d[l].to_bits(), a[l].dot(b[l]).to_bits(), "lane {l}");
            assert_eq!(lane(&ra, l), a[l]);
            assert_eq!(lane(&wide, l), a[l].as_dvec3());
            assert_eq!(lane(&from_f64::<f32, 3>(&wide), l), a[l]);
        }
        // Rounding to f32 is `as f32`'s, per component.
        let narrow = from_f64::<f32, 1>(&[[0.1], [0.2], [0.3]]);
        assert_eq!(lane(&narrow, 0), DVec3::new(0.1, 0.2, 0.3).as_vec3());
    }
}
