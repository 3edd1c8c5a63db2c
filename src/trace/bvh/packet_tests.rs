//! Packets against single rays: every lane's primitive, distance and barycentrics, and every
//! lane's shadow answer, must be the lone ray's, on random, coherent and edge-aimed rays, in
//! both precisions.

use super::*;
use crate::trace::bvh::Primitive;
use crate::trace::geom::sphere::SphereGeom;
use crate::trace::geom::triangle::TriangleGeom;
use crate::trace::scene::generate::Mesh;
use glam::DVec3;

fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// Triangles (sides up to 3) and spheres in a 20-unit cube.
fn soup<R: Real>(seed: &mut u64, n: usize) -> Vec<Primitive<R>> {
    (0..n)
        .map(|k| {
            let c = DVec3::new(rng(seed), rng(seed), rng(seed)) * 20.0 - 10.0;
            if k % 7 == 0 {
                Primitive::Sphere(SphereGeom {
                    center: R::V::from_dvec3(c),
                    radius: R::from_f64(0.1 + rng(seed)),
                    material: k as u32,
                })
            } else {
                let mut d = || (DVec3::new(rng(seed), rng(seed), rng(seed)) - 0.5) * 3.0;
                Primitive::Triangle(TriangleGeom {
                    p: [c, c + d(), c + d()].map(R::V::from_dvec3),
                    n: None,
                    material: k as u32,
                })
            }
        })
        .collect()
}

/// The icosphere of `n` subdivisions, radius `r` at `c`, as triangles.
fn sphere_mesh<R: Real>(n: u32, c: DVec3, r: f64) -> (Mesh, Vec<Primitive<R>>) {
    let mesh = Mesh::icosphere(n);
    let prims = crate::trace::tests::hard_cases::mesh_primitives(&mesh, c, r);
    (mesh, prims)
}

/// The packet of `rays` built lane-wise from their origins and directions ([`RayPacket::new`],
/// what the renderer does), rather than from the prepared rays.
fn lane_wise<R: Real>(rays: &[TraceRay<R>]) -> RayPacket<R> {
    let (mut origin, mut dir) = ([[R::ZERO; PACKET]; 3], [[R::ZERO; PACKET]; 3]);
    for (l, ray) in rays.iter().enumerate() {
        let (o, d) = (ray.origin.to_array(), ray.dir.to_array());
        for a in 0..3 {
            origin[a][l] = o[a];
            dir[a][l] = d[a];
        }
    }
    RayPacket::new(&origin, &dir, rays.len())
}

/// Every field of `got` has `want`'s bits (lane `l` in the message).
fn same_bits<R: Real>(got: &TraceRay<R>, want: &TraceRay<R>, l: usize) {
    assert_eq!(got.k, want.k, "lane {l}");
    assert_eq!(got.axis_parallel, want.axis_parallel, "lane {l}");
    for (g, w) in [
        (got.origin, want.origin),
        (got.dir, want.dir),
        (got.inv_dir, want.inv_dir),
        (got.shear, want.shear),
    ] {
        let (g, w) = (g.to_array(), w.to_array());
        for a in 0..3 {
            assert_eq!(g[a].to_f64().to_bits(), w[a].to_f64().to_bits(), "lane {l}");
        }
    }
}

/// A lane of a packet built lane-wise (or of parallel rays) is the ray [`TraceRay::new`]
/// prepares, bit for bit:
/// directions along an axis, with a signed zero, with two or three equal largest components
/// (the permutation's ties), and random ones.
#[test]
fn lane_wise_packets_prepare_what_single_rays_do() {
    let mut seed = 11;
    let mut dirs = vec![
        DVec3::X,
        -DVec3::Y,
        DVec3::Z,
        DVec3::new(-0.0, 0.0, -1.0),
        DVec3::new(1.0, 1.0, 0.0).normalize(),
        DVec3::new(0.0, -1.0, 1.0).normalize(),
        DVec3::new(-1.0, 0.0, 1.0).normalize(),
        DVec3::splat(-1.0).normalize(),
    ];
    while dirs.len() < PACKET {
        dirs.push((DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) - 0.5).normalize());
    }
    fn check<R: Real>(dirs: &[DVec3]) {
        let rays: Vec<TraceRay<R>> = dirs
            .iter()
            .enumerate()
            .map(|(l, &d)| {
                TraceRay::new(
                    R::V::from_dvec3(DVec3::new(l as f64, -0.5, 2.0)),
                    R::V::from_dvec3(d),
                )
            })
            .collect();
        let packet = lane_wise(&rays);
        assert_eq!(packet.len(), rays.len());
        // The same lanes with every ray parallel to lane `p`'s, prepared once.
        let mut origin = [[R::ZERO; PACKET]; 3];
        for (l, ray) in rays.iter().enumerate() {
            let o = ray.origin.to_array();
            for a in 0..3 {
                origin[a][l] = o[a];
            }
        }
        let parallel: Vec<RayPacket<R>> = rays
            .iter()
            .map(|r| RayPacket::parallel(&origin, r.dir, rays.len()))
            .collect();
        for (l, ray) in rays.iter().enumerate() {
            let p = (l + 5) % rays.len();
            let got = parallel[p].ray(l);
            let want = TraceRay::<R>::new(ray.origin, rays[p].dir);
            same_bits(&got, &want, l);
            same_bits(&packet.ray(l), ray, l);
        }
    }
    check::<f32>(&dirs);
    check::<f64>(&dirs);
}

/// Cast `rays` in packets of `size` (the last one partial) both ways, assert every answer is the
/// same, and return (closest hits, shadow rays blocked within `shadow_t`).
fn same_as_single<R: Real>(
    bvh: &Bvh<R>,
    rays: &[TraceRay<R>],
    size: usize,
    shadow_t: f64,
) -> (usize, usize) {
    let (mut hits, mut blocked) = (0, 0);
    let mut counts = TraversalCounts::default();
    for (p, packet) in rays.chunks(size).enumerate() {
        let got = bvh.closest_packet(&RayPacket::from_rays(packet), R::INFINITY, &mut counts);
        let full = bvh.closest_hit_packet(&lane_wise(packet), R::INFINITY, &mut counts);
        // Per-lane limits: some lanes shorter than others.
        let limits: Vec<R> = (0..packet.len())
            .map(|l| R::from_f64(shadow_t * (1.0 + (l % 3) as f64)))
            .collect();
        let shadow = bvh.any_hit_packet(&RayPacket::from_rays(packet), &limits, &mut counts);
        // Every third lane not cast (limit −∞): it answers false, the others as before, and
        // the work counted is that of a packet of only the cast rays.
        let skip = |l: usize| l % 3 == 1;
        let masked: Vec<R> = (0..packet.len())
            .map(|l| if skip(l) { R::NEG_INFINITY } else { limits[l] })
            .collect();
        let (mut in_place, mut compacted) =
            (TraversalCounts::default(), TraversalCounts::default());
        let partial = bvh.any_hit_packet(&RayPacket::from_rays(packet), &masked, &mut in_place);
        let cast: Vec<TraceRay<R>> = (0..packet.len())
            .filter(|&l| !skip(l))
            .map(|l| packet[l])
            .collect();
        let cast_limits: Vec<R> = (0..packet.len())
            .filter(|&l| !skip(l))
            .map(|l| limits[l])
            .collect();
        if !cast.is_empty() {
            bvh.any_hit_packet(&RayPacket::from_rays(&cast), &cast_limits, &mut compacted);
        }
        assert_eq!(in_place, compacted, "packet {p}");
        for (l, ray) in packet.iter().enumerate() {
            assert_eq!(
                partial[l],
                !skip(l) && shadow[l],
                "packet {p} lane {l} partial shadow"
            );
            let want = bvh.closest(ray, R::INFINITY, &mut counts);
            assert_eq!(got[l], want, "packet {p} lane {l}: {ray:?}");
            assert_eq!(full.get(l), bvh.closest_hit(ray, R::INFINITY, &mut counts));
            let b = bvh.any_hit(ray, limits[l], &mut counts);
            assert_eq!(shadow[l], b, "packet {p} lane {l} shadow: {ray:?}");
            hits += want.is_some() as usize;
            blocked += b as usize;
        }
        for l in packet.len()..PACKET {
            assert_eq!((got[l], shadow[l]), (None, false), "unused lane {l}");
        }
    }
    (hits, blocked)
}

/// A pinhole's rays from `eye` over a `w`×`h` grid toward −z, in 4×4 tiles (the renderer's
/// packet shape), so each packet is coherent.
fn camera_rays<R: Real>(eye: DVec3, w: usize, h: usize, half: f64) -> Vec<TraceRay<R>> {
    let mut rays = Vec::new();
    for ty in (0..h).step_by(4) {
        for tx in (0..w).step_by(4) {
            for y in ty..(ty + 4).min(h) {
                for x in tx..(tx + 4).min(w) {
                    let u = ((x as f64 + 0.5) / w as f64 * 2.0 - 1.0) * half * w as f64 / h as f64;
                    let v = ((y as f64 + 0.5) / h as f64 * 2.0 - 1.0) * half;
                    let d = DVec3::new(u, -v, -1.0).normalize();
                    rays.push(TraceRay::new(R::V::from_dvec3(eye), R::V::from_dvec3(d)));
                }
            }
        }
    }
    rays
}

fn random_rays<R: Real>(seed: &mut u64, n: usize) -> Vec<TraceRay<R>> {
    (0..n)
        .map(|_| {
            let o = DVec3::new(rng(seed), rng(seed), rng(seed)) * 30.0 - 15.0;
            let d = (DVec3::new(rng(seed), rng(seed), rng(seed)) - 0.5).normalize();
            TraceRay::new(R::V::from_dvec3(o), R::V::from_dvec3(d))
        })
        .collect()
}

fn random_and_coherent<R: Real>() {
    let mut seed = 0x1234_5678_9abc_def1;
    let bvh = Bvh::<R>::from_primitives(soup(&mut seed, 2000));
    // Incoherent rays: every lane goes its own way.
    let rays = random_rays::<R>(&mut seed, 3000);
    for size in [PACKET, 5] {
        let (hits, blocked) = same_as_single(&bvh, &rays, size, 3.0);
        assert!(hits > 800 && blocked > 300, "{hits} {blocked}");
    }
    // Coherent camera rays into the soup, from outside and from inside it.
    for eye in [DVec3::new(0.0, 0.0, 25.0), DVec3::new(0.5, -0.3, 2.0)] {
        let rays = camera_rays::<R>(eye, 48, 30, 0.5);
        let (hits, _) = same_as_single(&bvh, &rays, PACKET, 4.0);
        assert!(hits > 500, "{hits}");
    }
}

/// A camera over a quad of two large triangles (with and without vertex normals that vary):
/// packets wholly on one triangle (the completion's whole-row path), packets across the shared
/// diagonal and packets partly off the quad (the lane-by-lane path) complete exactly as single
/// rays do.
fn one_and_two_triangle_packets<R: Real>() {
    let c = [
        DVec3::new(-2.0, -1.5, 0.0),
        DVec3::new(2.5, -1.5, 0.2),
        DVec3::new(2.5, 1.5, -0.1),
        DVec3::new(-2.0, 1.5, 0.0),
    ];
    let normals = [
        DVec3::new(0.1, 0.0, 1.0).normalize(),
        DVec3::new(0.0, 0.2, 1.0).normalize(),
        DVec3::new(-0.3, 0.1, 1.0).normalize(),
        DVec3::Z,
    ];
    for smooth in [false, true] {
        let tri = |i: [usize; 3], m: u32| {
            Primitive::Triangle(TriangleGeom {
                p: i.map(|k| R::V::from_dvec3(c[k])),
                n: smooth.then(|| i.map(|k| R::V::from_dvec3(normals[k]))),
                material: m,
            })
        };
        let bvh = Bvh::<R>::from_primitives(vec![tri([0, 1, 2], 3), tri([0, 2, 3], 5)]);
        let rays = camera_rays::<R>(DVec3::new(0.1, 0.0, 4.0), 40, 32, 0.45);
        let (mut whole, mut mixed) = (0, 0);
        let mut counts = TraversalCounts::default();
        for packet in rays.chunks(PACKET) {
            let hits = bvh.closest_hit_packet(&lane_wise(packet), R::INFINITY, &mut counts);
            let lone: Vec<_> = packet
                .iter()
                .map(|ray| bvh.closest_hit(ray, R::INFINITY, &mut counts))
                .collect();
            for (l, want) in lone.iter().enumerate() {
                assert_eq!(hits.get(l), *want, "lane {l}, smooth {smooth}");
            }
            let materials: Vec<_> = lone.iter().map(|h| h.map(|h| h.material)).collect();
            if materials.iter().all(|&m| m == Some(3)) || materials.iter().all(|&m| m == Some(5)) {
                whole += 1;
            } else if materials.iter().any(Option::is_some) {
                mixed += 1;
            }
        }
        assert!(
            whole >= 20 && mixed >= 10,
            "{whole} whole, {mixed} mixed packets"
        );
    }
}

#[test]
fn packets_on_one_triangle_complete_as_single_rays_do() {
    one_and_two_triangle_packets::<f32>();
    one_and_two_triangle_packets::<f64>();
}

#[test]
fn packets_find_what_single_rays_find_on_random_and_coherent_rays() {
    random_and_coherent::<f32>();
    random_and_coherent::<f64>();
}

/// Rays from two points inside an icosphere aimed exactly at its vertices and edge midpoints
/// (neighbouring targets in one packet), and camera rays from outside: the same triangle and
/// distance as single rays, and none of the inside rays misses.
fn edges_and_vertices<R: Real>() {
    let center = DVec3::new(-1.3, 0.4, 2.2);
    let (mesh, prims) = sphere_mesh::<R>(3, center, 1.5);
    let bvh = Bvh::from_primitives(prims);
    let v = |i: u32| R::V::from_dvec3(center + mesh.vertices[i as usize] * 1.5);
    let mut targets: Vec<R::V> = (0..mesh.vertices.len() as u32).map(v).collect();
    for f in &mesh.faces {
        for k in 0..3 {
            let (a, b) = (v(f[k]), v(f[(k + 1) % 3]));
            targets.push(a + (b - a) * R::from_f64(0.5));
        }
    }
    for origin in [center, center + DVec3::new(0.3, -0.2, 0.5)] {
        let o = R::V::from_dvec3(origin);
        let rays: Vec<TraceRay<R>> = targets
            .iter()
            .map(|&t| TraceRay::new(o, (t - o).normalize()))
            .collect();
        let (hits, _) = same_as_single(&bvh, &rays, PACKET, 1.0);
        assert_eq!(hits, rays.len(), "an edge or vertex ray fell through");
    }
    let rays = camera_rays::<R>(center + DVec3::new(0.0, 0.0, 6.0), 64, 40, 0.3);
    let (hits, _) = same_as_single(&bvh, &rays, PACKET, 1.0);
    assert!(hits > 800, "{hits}");
}

#[test]
fn packets_find_what_single_rays_find_at_shared_edges_and_vertices() {
    edges_and_vertices::<f32>();
    edges_and_vertices::<f64>();
}

/// Two copies of each of two triangles (the same vertices, so every ray hits a pair at exactly
/// one distance): single rays and packets both answer with the lower index of the pair,
/// whatever order the leaves are visited in.
#[test]
fn equal_distances_go_to_the_lowest_index() {
    let tri = |z: f64, m: u32| {
        Primitive::Triangle(TriangleGeom::<f32> {
            p: [
                DVec3::new(-1.0, -1.0, z),
                DVec3::new(1.0, -1.0, z),
                DVec3::new(0.0, 1.0, z),
            ]
            .map(|p| p.as_vec3()),
            n: None,
            material: m,
        })
    };
    // Enough filler that the copies land in different leaves.
    let mut seed = 99;
    let mut prims = soup::<f32>(&mut seed, 200);
    prims.retain(|p| match p {
        Primitive::Triangle(t) => t.p.iter().all(|v| v.z.abs() > 2.0),
        Primitive::Sphere(s) => s.center.z.abs() > 3.5,
    });
    prims.extend([tri(0.0, 1000), tri(0.0, 1001), tri(0.0, 1002)]);
    let bvh = Bvh::from_primitives(prims);
    let index_of = |m: u32| {
        bvh.primitives()
            .iter()
            .position(|p| matches!(p, Primitive::Triangle(t) if t.material == m))
            .unwrap()
    };
    let lowest = [1000, 1001, 1002].map(index_of).into_iter().min().unwrap();
    let mut rays = Vec::new();
    for (i, o) in [(0.0, 0.0, 5.0), (0.1, -0.2, -5.0), (0.2, 0.1, 3.0)]
        .into_iter()
        .enumerate()
    {
        for k in 0..5 {
            let o = DVec3::from(o).as_vec3();
            let target = glam::Vec3::new(0.05 * k as f32 - 0.1, 0.03 * i as f32, 0.0);
            rays.push(TraceRay::<f32>::new(o, (target - o).normalize()));
        }
    }
    let mut counts = TraversalCounts::default();
    let got = bvh.closest_packet(&RayPacket::from_rays(&rays), f32::INFINITY, &mut counts);
    for (l, ray) in rays.iter().enumerate() {
        let single = bvh.closest(ray, f32::INFINITY, &mut counts).unwrap();
        assert_eq!(single.0, lowest, "ray {l}");
        assert_eq!(got[l], Some(single), "ray {l}");
    }
}

/// The lanes' slab test is the node test, ray by ray, bit for bit.
#[test]
fn lane_slab_test_is_the_node_test_per_ray() {
    let mut seed = 5;
    let bvh = Bvh::<f32>::from_primitives(soup(&mut seed, 500));
    let mut rays = random_rays::<f32>(&mut seed, PACKET - 3);
    // Axis-parallel rays starting on box planes: the NaN rule.
    let node = &bvh.nodes[0];
    let face = glam::Vec3::new(node.bounds[0][0][0], 0.0, -20.0);
    rays.push(TraceRay::new(face, glam::Vec3::Z));
    rays.push(TraceRay::new(face, -glam::Vec3::X));
    rays.push(TraceRay::new(
        glam::Vec3::ZERO,
        glam::Vec3::new(-0.0, 0.0, 1.0),
    ));
    let slab = RayPacket::from_rays(&rays);
    let mut checked = 0;
    for node in bvh.nodes.iter().take(50) {
        for limit in [f32::INFINITY, 7.0] {
            let lane = (0..W).map(|c| slab.child_hits(node, c, &[limit; PACKET]));
            let lane: Vec<[f32; PACKET]> = lane.collect();
            for (l, ray) in rays.iter().enumerate() {
                let t = node.hit(&super::super::wide::SlabRay::new(ray), limit);
                for c in 0..W {
                    assert_eq!(lane[c][l].to_bits(), t[c].to_bits(), "lane {l} child {c}");
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 50 * 2 * PACKET * W / 2, "{checked}");
}
