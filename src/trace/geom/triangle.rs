//! Watertight ray–triangle intersection (Woop, Benthin and Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2013, as in pbrt-v4 `IntersectTriangle`): the vertices are moved into a
//! frame where the ray is the +z axis, and the edge functions of a shared edge are computed from
//! the same two transformed vertices, so a ray through an edge or a vertex of a mesh hits at
//! least one of the triangles sharing it and never falls through. The hit distance is accepted
//! only beyond a conservative bound on its rounding error, so a ray leaving a triangle cannot
//! re-hit it.

use super::ray::TraceRay;
use super::{SurfaceHit, SurfaceRows};
use crate::trace::geom::surface::SurfacePoint;
use crate::trace::lanes::{self, Rows};
use crate::trace::precision::{Real, Vector, gamma};
use crate::trace::scene::MaterialId;

/// A triangle ready to render: its vertices, optional per-vertex normals and material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleGeom<R: Real> {
    /// The three vertices.
    pub p: [R::V; 3],
    /// Per-vertex normals (`normal_triangle`), paired with the vertices.
    pub n: Option<[R::V; 3]>,
    /// Material.
    pub material: MaterialId,
}

/// Barycentric coordinates and distance of a triangle hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit<R: Real> {
    /// Distance along the ray.
    pub t: R,
    /// Barycentric weights of p0, p1, p2.
    pub b: [R; 3],
}

impl<R: Real> TriangleGeom<R> {
    /// Whether the triangle has zero area in this precision (skipped: it can be hit by no ray).
    /// Two vertices rounding to one point, or three rounding onto a line, make it so.
    pub fn is_degenerate(&self) -> bool {
        (self.p[1] - self.p[0])
            .cross(self.p[2] - self.p[0])
            .length_squared()
            == R::ZERO
    }

    /// The hit in `(0, t_max)`, if any: [`intersect_lanes`] on one lane, so the BVH's packed
    /// leaves and this test give the same bits.
    #[inline]
    pub fn intersect(&self, ray: &TraceRay<R>, t_max: R) -> Option<TriangleHit<R>> {
        let p = self.p.map(|v| v.to_array().map(|c| [c]));
        let hits = intersect_lanes(&p, ray, t_max);
        (hits.t[0] < t_max).then(|| TriangleHit {
            t: hits.t[0],
            b: hits.b.map(|b| b[0]),
        })
    }

    /// Complete a hit: point and error bound from the barycentrics (pbrt-v4: γ(7)·Σ|bᵢpᵢ|), the
    /// geometric normal by the winding (flipped toward the interpolated normals for a
    /// `normal_triangle`), and the shading normal.
    #[inline(always)]
    pub fn complete(&self, hit: &TriangleHit<R>) -> SurfaceHit<R> {
        let [b0, b1, b2] = hit.b;
        let [p0, p1, p2] = self.p;
        let p = b0 * p0 + b1 * p1 + b2 * p2;
        let error = gamma::<R>(7) * ((b0 * p0).abs() + (b1 * p1).abs() + (b2 * p2).abs());
        let mut normal = (p1 - p0).cross(p2 - p0).normalize();
        let mut shading = normal;
        if let Some([n0, n1, n2]) = self.n {
            let ns = b0 * n0 + b1 * n1 + b2 * n2;
            if ns.length_squared() > R::ZERO {
                shading = ns.normalize();
                if normal.dot(shading) < R::ZERO {
                    normal = -normal;
                }
            }
        }
        SurfaceHit {
            t: hit.t,
            surface: SurfacePoint { p, error, normal },
            shading_normal: shading,
            material: self.material,
        }
    }
}

/// [`TriangleGeom::complete`] for `N` hits at once, lane `l` a hit at barycentrics `b[·][l]` of
/// the triangle with vertices `p[·][·][l]` and vertex normals `n[·][·][l]`: every operation of
/// the scalar completion, in its order, so each lane has its bits. A triangle without vertex
/// normals is passed with all of them zero: their interpolation is then zero, which the scalar
/// completion also answers with the geometric normal. `n` is `None` when no lane has vertex
/// normals (a flat mesh): the interpolation is then skipped.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // a lane indexes a dozen rows at once
pub fn complete_lanes<R: Real, const N: usize>(
    p: &TriangleLanes<R, N>,
    n: Option<&TriangleLanes<R, N>>,
    b: &Rows<R, N>,
) -> SurfaceRows<R, N> {
    let zero = [[R::ZERO; N]; 3];
    let mut s = SurfaceRows::zero();
    let g = gamma::<R>(7);
    for a in 0..3 {
        for l in 0..N {
            let w = [
                b[0][l] * p[0][a][l],
                b[1][l] * p[1][a][l],
                b[2][l] * p[2][a][l],
            ];
            s.p[a][l] = w[0] + w[1] + w[2];
            s.error[a][l] = g * (w[0].abs() + w[1].abs() + w[2].abs());
        }
    }
    // The winding's normal: (p1 − p0) × (p2 − p0), normalised as glam does (times 1/length).
    for l in 0..N {
        let mut e1 = [R::ZERO; 3];
        let mut e2 = [R::ZERO; 3];
        for a in 0..3 {
            e1[a] = p[1][a][l] - p[0][a][l];
            e2[a] = p[2][a][l] - p[0][a][l];
        }
        s.normal[0][l] = e1[1] * e2[2] - e2[1] * e1[2];
        s.normal[1][l] = e1[2] * e2[0] - e2[2] * e1[0];
        s.normal[2][l] = e1[0] * e2[1] - e2[0] * e1[1];
    }
    let length2 = lanes::dot(&s.normal, &s.normal);
    for l in 0..N {
        let recip = R::ONE / length2[l].sqrt();
        for a in 0..3 {
            s.normal[a][l] = s.normal[a][l] * recip;
        }
    }
    s.shading = s.normal;
    let Some(n) = n else {
        return s;
    };
    let mut interpolated = zero;
    for a in 0..3 {
        for l in 0..N {
            interpolated[a][l] = b[0][l] * n[0][a][l] + b[1][l] * n[1][a][l] + b[2][l] * n[2][a][l];
        }
    }
    let interpolated2 = lanes::dot(&interpolated, &interpolated);
    let mut shading = zero;
    for l in 0..N {
        let recip = R::ONE / interpolated2[l].sqrt();
        for a in 0..3 {
            shading[a][l] = interpolated[a][l] * recip;
        }
    }
    let agree = lanes::dot(&s.normal, &shading);
    for l in 0..N {
        // The scalar completion's branches: a zero interpolation keeps the geometric normal.
        if interpolated2[l] > R::ZERO {
            for a in 0..3 {
                s.shading[a][l] = shading[a][l];
                if agree[l] < R::ZERO {
                    s.normal[a][l] = -s.normal[a][l];
                }
            }
        }
    }
    s
}

/// `N` triangles' vertices stored lanes last: `p[vertex][axis][lane]`, so one ray is tested
/// against all `N` with the same arithmetic on contiguous `[R; N]` rows (what the compiler turns
/// into vector instructions).
pub type TriangleLanes<R, const N: usize> = [[[R; N]; 3]; 3];

/// Per-lane results of [`intersect_lanes`]: `t` is +∞ where a lane misses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneHits<R: Real, const N: usize> {
    /// Hit distance in `(0, t_max)`, or +∞.
    pub t: [R; N],
    /// Barycentric weights of p0, p1, p2 (meaningful where `t` is finite).
    pub b: [[R; N]; 3],
}

/// The watertight test of one ray against `N` triangles at once, every lane computed with the
/// operations (and the order of operations) of the scalar formulation, and a lane's answer
/// selected at the end instead of by early returns. A lane whose three vertices coincide (the
/// padding of a partly filled leaf) has all edge functions exactly 0 and never hits.
#[inline(always)]
pub fn intersect_lanes<R: Real, const N: usize>(
    p: &TriangleLanes<R, N>,
    ray: &TraceRay<R>,
    t_max: R,
) -> LaneHits<R, N> {
    let zero = R::ZERO;
    let [kx, ky, kz] = ray.k;
    let o = ray.origin.to_array();
    let [sx, sy, sz] = ray.shear.to_array();
    // Vertices in the ray's sheared frame, per vertex and lane.
    let mut qx = [[zero; N]; 3];
    let mut qy = [[zero; N]; 3];
    let mut qz = [[zero; N]; 3];
    for v in 0..3 {
        for l in 0..N {
            let (x, y, z) = (
                p[v][kx][l] - o[kx],
                p[v][ky][l] - o[ky],
                p[v][kz][l] - o[kz],
            );
            qx[v][l] = x + sx * z;
            qy[v][l] = y + sy * z;
            qz[v][l] = z;
        }
    }
    sheared_lanes(&qx, &qy, &qz, &[sz; N], &[t_max; N])
}

/// The rest of the watertight test, lane by lane, on the vertices already moved into each
/// lane's ray frame (`q[vertex][lane]`), with each lane's `1/dz` shear and distance limit:
/// [`intersect_lanes`] (one ray, `N` triangles) and the BVH's packets (one triangle, `N` rays)
/// both end here, so they compute every lane with the same operations.
#[inline(always)]
pub fn sheared_lanes<R: Real, const N: usize>(
    qx: &[[R; N]; 3],
    qy: &[[R; N]; 3],
    qz: &[[R; N]; 3],
    sz: &[R; N],
    t_max: &[R; N],
) -> LaneHits<R, N> {
    let zero = R::ZERO;
    let gamma3 = gamma::<R>(3);
    let gamma5 = gamma::<R>(5);
    let gamma2 = gamma::<R>(2);
    let (two, three) = (R::from_f64(2.0), R::from_f64(3.0));
    let mut out = LaneHits {
        t: [R::INFINITY; N],
        b: [[zero; N]; 3],
    };
    // Edge functions first: most packs a ray reaches have no lane inside all three edges, and
    // then the rest (distance, error bound) is skipped.
    let mut e = [[zero; N]; 3];
    let mut inside = [false; N];
    for l in 0..N {
        let e0 = qx[1][l] * qy[2][l] - qy[1][l] * qx[2][l];
        let e1 = qx[2][l] * qy[0][l] - qy[2][l] * qx[0][l];
        let e2 = qx[0][l] * qy[1][l] - qy[0][l] * qx[1][l];
        // Non-short-circuit `&`/`|` so the lanes stay branch-free.
        let mixed =
            ((e0 < zero) | (e1 < zero) | (e2 < zero)) & ((e0 > zero) | (e1 > zero) | (e2 > zero));
        inside[l] = !mixed & (e0 + e1 + e2 != zero);
        e[0][l] = e0;
        e[1][l] = e1;
        e[2][l] = e2;
    }
    if !inside.contains(&true) {
        return out;
    }
    for l in 0..N {
        let (e0, e1, e2) = (e[0][l], e[1][l], e[2][l]);
        let det = e0 + e1 + e2;
        let (sz, t_max) = (sz[l], t_max[l]);
        let z = [qz[0][l] * sz, qz[1][l] * sz, qz[2][l] * sz];
        let t_scaled = e0 * z[0] + e1 * z[1] + e2 * z[2];
        // Only the sign: pbrt's early `t_scaled` against `t_max·det` is left to `t >= t_max`
        // below, so whether a lane hits below a limit depends on its `t` alone and the
        // closest hit cannot depend on the order leaves are tested in.
        let behind_neg = (det < zero) & (t_scaled >= zero);
        let behind_pos = (det > zero) & (t_scaled <= zero);
        let inv_det = R::ONE / det;
        let t = t_scaled * inv_det;
        // Reject t not provably positive (pbrt-v4's bound on the error of t).
        let max3 = |a: R, b: R, c: R| a.abs().max(b.abs()).max(c.abs());
        let max_zt = max3(z[0], z[1], z[2]);
        let max_xt = max3(qx[0][l], qx[1][l], qx[2][l]);
        let max_yt = max3(qy[0][l], qy[1][l], qy[2][l]);
        let delta_z = gamma3 * max_zt;
        let delta_x = gamma5 * (max_xt + max_zt);
        let delta_y = gamma5 * (max_yt + max_zt);
        let delta_e = two * (gamma2 * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let max_e = max3(e0, e1, e2);
        let delta_t =
            three * (gamma3 * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
        let miss = !inside[l] | behind_neg | behind_pos | (t <= delta_t) | (t >= t_max);
        // A select, not a conditional store (a masked store, slow on AMD Zen 1).
        out.t[l] = if miss { R::INFINITY } else { t };
        out.b[0][l] = e0 * inv_det;
        out.b[1][l] = e1 * inv_det;
        out.b[2][l] = e2 * inv_det;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use rand::{Rng, SeedableRng, rngs::StdRng};

    /// Lane `l` of [`complete_lanes`] against [`TriangleGeom::complete`], bit for bit, over
    /// random triangles with and without vertex normals (normals that disagree with the
    /// winding, and normals that cancel to zero, included), and flat packets.
    fn lanes_match_scalar<R: Real>() {
        const N: usize = 16;
        let mut rng = StdRng::seed_from_u64(7);
        let v = |rng: &mut StdRng, scale: f64| {
            R::V::from_dvec3(
                DVec3::new(rng.random(), rng.random(), rng.random()) * scale - scale / 2.0,
            )
        };
        for round in 0..200 {
            let zero = [[R::ZERO; N]; 3];
            let (mut p, mut n, mut b) = ([zero; 3], [zero; 3], zero);
            let mut tris = Vec::new();
            for l in 0..N {
                let scale = [1e-3, 1.0, 1e4][l % 3];
                let pos = [v(&mut rng, scale), v(&mut rng, scale), v(&mut rng, scale)];
                // Every fifth round a flat packet, completed without the interpolation.
                let normals = match (round + l) % 4 {
                    _ if round % 5 == 0 => None,
                    0 => None,
                    1 => {
                        let a = v(&mut rng, 2.0);
                        Some([a, -a, a])
                    }
                    _ => Some([v(&mut rng, 2.0), v(&mut rng, 2.0), v(&mut rng, 2.0)]),
                };
                let (b1, b2): (f64, f64) = (rng.random(), rng.random());
                let (b1, b2) = if b1 + b2 > 1.0 {
                    (1.0 - b1, 1.0 - b2)
                } else {
                    (b1, b2)
                };
                let bary = [R::from_f64(1.0 - b1 - b2), R::from_f64(b1), R::from_f64(b2)];
                for k in 0..3 {
                    lanes::set_lane(&mut p[k], l, pos[k]);
                    if let Some(normals) = normals {
                        lanes::set_lane(&mut n[k], l, normals[k]);
                    }
                    b[k][l] = bary[k];
                }
                tris.push((
                    TriangleGeom {
                        p: pos,
                        n: normals,
                        material: 0,
                    },
                    bary,
                ));
            }
            let rows = complete_lanes(&p, (round % 5 != 0).then_some(&n), &b);
            for (l, (tri, bary)) in tris.iter().enumerate() {
                let want = tri.complete(&TriangleHit {
                    t: R::ONE,
                    b: *bary,
                });
                let bits = |v: R::V| v.to_array().map(|c| c.to_f64().to_bits());
                let got = rows.point(l);
                assert_eq!(bits(got.p), bits(want.surface.p), "round {round} lane {l}");
                assert_eq!(bits(got.error), bits(want.surface.error));
                assert_eq!(bits(got.normal), bits(want.surface.normal));
                assert_eq!(
                    bits(lanes::lane(&rows.shading, l)),
                    bits(want.shading_normal)
                );
            }
        }
    }

    #[test]
    fn lane_completion_has_the_scalar_bits() {
        lanes_match_scalar::<f32>();
        lanes_match_scalar::<f64>();
    }

    fn tri(p0: [f64; 3], p1: [f64; 3], p2: [f64; 3]) -> TriangleGeom<f64> {
        TriangleGeom {
            p: [p0.into(), p1.into(), p2.into()],
            n: None,
            material: 0,
        }
    }

    #[test]
    fn hand_computed_hit() {
        // The course triangle.scn's shape: (−1,−1,2), (1,0,2), (0,1,2); ray from the origin
        // toward (0.2, 0.1, 2).
        let t = tri([-1.0, -1.0, 2.0], [1.0, 0.0, 2.0], [0.0, 1.0, 2.0]);
        let dir = DVec3::new(0.2, 0.1, 2.0).normalize();
        let ray = TraceRay::new(DVec3::ZERO, dir);
        let hit = t.intersect(&ray, f64::INFINITY).unwrap();
        // Distance to (0.2, 0.1, 2) is √(0.04 + 0.01 + 4) = √4.05.
        assert!((hit.t - 4.05f64.sqrt()).abs() < 1e-14);
        // Barycentrics solve b0·p0 + b1·p1 + b2·p2 = (0.2, 0.1): b0 = 0.7/3, b1 = 1.3/3, b2 = 1/3.
        let want = [0.7 / 3.0, 1.3 / 3.0, 1.0 / 3.0];
        for (got, want) in hit.b.iter().zip(want) {
            assert!((got - want).abs() < 1e-14, "{:?}", hit.b);
        }
        let s = t.complete(&hit);
        assert!((s.surface.p - DVec3::new(0.2, 0.1, 2.0)).length() < 1e-14);
        // Counter-clockwise seen from the origin side: (p1−p0)×(p2−p0) = (2,1,0)×(1,2,0) = +z.
        assert_eq!(s.surface.normal, DVec3::Z);
        // Both sides hit (two-sided); outside misses; t_max cuts.
        let back = TraceRay::new(DVec3::new(0.2, 0.1, 4.0), -DVec3::Z);
        assert_eq!(t.intersect(&back, f64::INFINITY).map(|h| h.t), Some(2.0));
        let miss = TraceRay::new(DVec3::ZERO, DVec3::new(0.0, -0.9, 1.0).normalize());
        assert_eq!(t.intersect(&miss, f64::INFINITY), None);
        assert_eq!(t.intersect(&ray, 2.0), None);
    }

    #[test]
    fn shared_edges_and_vertices_never_leak() {
        // A fan of 8 triangles around (0,0,1); rays aimed exactly at the shared edges and at the
        // shared centre vertex must hit at least one triangle.
        let c = [0.0, 0.0, 1.0];
        let ring: Vec<[f64; 3]> = (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 8.0 + 0.1;
                [a.cos() * 3.0, a.sin() * 3.0, 1.0 + 0.3 * a.sin()]
            })
            .collect();
        let fan: Vec<TriangleGeom<f64>> =
            (0..8).map(|k| tri(c, ring[k], ring[(k + 1) % 8])).collect();
        let origin = DVec3::new(0.013, -0.021, -2.0);
        let mut targets = vec![DVec3::from(c)];
        for r in &ring {
            for f in [0.1, 0.37, 0.5, 0.81] {
                targets.push(DVec3::from(c).lerp(DVec3::from(*r), f));
            }
        }
        for target in targets {
            let ray = TraceRay::new(origin, (target - origin).normalize());
            let hits = fan
                .iter()
                .filter(|t| t.intersect(&ray, f64::INFINITY).is_some())
                .count();
            assert!(hits >= 1, "ray toward {target} fell through");
        }
    }

    #[test]
    fn spawned_rays_do_not_rehit_their_triangle() {
        for scale in [1e-4, 1.0, 1e4] {
            let t = tri([-1.0, -1.0, 2.0], [1.0, 0.0, 2.3], [0.0, 1.0, 1.7]);
            let t = TriangleGeom {
                p: t.p.map(|p| p * scale + DVec3::new(5.0, 3.0, 0.0) * scale),
                ..t
            };
            for k in 0..100 {
                let a = k as f64 * 0.1;
                let aim = t.p[0] * 0.3 + t.p[1] * (0.35 - a * 0.002) + t.p[2] * (0.35 + a * 0.002);
                let origin = DVec3::new(a.sin(), a.cos(), -3.0) * scale;
                let ray = TraceRay::new(origin, (aim - origin).normalize());
                let hit = t.complete(&t.intersect(&ray, f64::INFINITY).unwrap());
                for w in [hit.surface.normal, -hit.surface.normal, ray.dir, -ray.dir] {
                    let o = hit.surface.offset_origin(w);
                    assert!(t.intersect(&TraceRay::new(o, w), f64::INFINITY).is_none());
                }
            }
        }
    }

    #[test]
    fn normal_triangle_interpolates_and_orients() {
        let mut t = tri([0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]);
        // Winding gives +z; the normals point toward −z, tilted: the geometric normal follows them.
        t.n = Some([
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(0.6, 0.0, -0.8),
            DVec3::new(0.0, 0.6, -0.8),
        ]);
        let ray = TraceRay::new(DVec3::new(0.25, 0.25, 0.0), DVec3::Z);
        let hit = t.complete(&t.intersect(&ray, f64::INFINITY).unwrap());
        assert_eq!(hit.surface.normal, -DVec3::Z);
        let want = DVec3::new(0.15, 0.15, -0.9).normalize();
        assert!((hit.shading_normal - want).length() < 1e-15);
    }

    #[test]
    fn degenerate_triangles_are_detected() {
        assert!(tri([0.0; 3], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]).is_degenerate());
        assert!(!tri([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]).is_degenerate());
    }
}
