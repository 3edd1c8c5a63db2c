//! `toolkit bench trace`: throughput figures and the files the peer script reads.

use serde_json::Value;

use crate::util::{Dir, stderr_of, toolkit};

/// The `.npy` header's shape and the data length after it.
fn npy_shape(bytes: &[u8]) -> (String, usize) {
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    let shape = header.split("'shape': ").nth(1).unwrap();
    (
        shape[..shape.find(')').unwrap() + 1].to_string(),
        bytes.len() - 10 - len,
    )
}

#[test]
fn icosphere_rays_hit_and_the_peer_files_describe_them() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args([
            "bench",
            "trace",
            "--icosphere",
            "2",
            "--size",
            "64x36",
            "--threads",
            "1,2",
        ])
        .args(["--repeat", "1", "--shade", "--write-rays", "peer", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["triangles"], 320);
    assert_eq!(v["rays"], 64 * 36);
    let share = v["hits"].as_f64().unwrap() / (64.0 * 36.0);
    assert!((0.6..0.8).contains(&share), "{share}");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        assert!(r["mrays_per_s"].as_f64().unwrap() > 0.0, "{r}");
        // One primary ray per pixel and a shadow ray where the sphere faces the light.
        let rps = r["shade"]["rays_per_sample"].as_f64().unwrap();
        assert!((1.2..1.8).contains(&rps), "{rps}");
        // CPU time of the process per run, read from /proc on Linux.
        if cfg!(target_os = "linux") {
            for cpu in [&r["cpu_ms"], &r["shade"]["cpu_ms"]] {
                assert!(cpu.as_f64().is_some_and(|c| c >= 0.0), "{r}");
            }
        }
    }
    let rays = std::fs::read(dir.path("peer/rays.npy")).unwrap();
    assert_eq!(npy_shape(&rays), ("(2304, 6)".to_string(), 2304 * 24));
    let faces = std::fs::read(dir.path("peer/faces.npy")).unwrap();
    assert_eq!(npy_shape(&faces), ("(320, 3)".to_string(), 320 * 12));
    let cam: Value =
        serde_json::from_slice(&std::fs::read(dir.path("peer/camera.json")).unwrap()).unwrap();
    assert_eq!(cam["fov_y_deg"], 30.0);
    assert_eq!(cam["directional_lights"].as_array().unwrap().len(), 1);
}

#[test]
fn bad_sizes_and_thread_counts_are_errors() {
    let dir = Dir::new();
    for args in [["--size", "64by36"], ["--threads", "0"]] {
        let out = toolkit(&dir)
            .args(["bench", "trace", "--icosphere", "1"])
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr_of(&out).contains("expected"), "{}", stderr_of(&out));
    }
}

/// A scene whose floor is a mirror: --direct-only drops the mirror rays (what Mitsuba's `direct`
/// integrator traces), and needs --shade.
#[test]
fn direct_only_drops_the_mirror_rays() {
    let dir = Dir::new();
    let scene = "camera 0 1 3 0 -0.3 -1 0 1 0 30\n\
                 directional_light 1 1 1 0 -1 -0.2\n\
                 max_vertices 4\n\
                 vertex -5 0 -5\nvertex 5 0 -5\nvertex 5 0 5\nvertex -5 0 5\n\
                 material 0.1 0.1 0.1 0.5 0.5 0.5 0.5 0.5 0.5 10 0 0 0 1\n\
                 triangle 0 1 2\ntriangle 0 2 3\n\
                 sphere 0 0.5 0 0.5\n";
    std::fs::write(dir.path("mirror.scn"), scene).unwrap();
    let rays_per_sample = |extra: &[&str]| {
        let out = toolkit(&dir)
            .args([
                "bench",
                "trace",
                "mirror.scn",
                "--size",
                "32x24",
                "--threads",
                "1",
            ])
            .args(["--repeat", "1", "--shade", "--json"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr_of(&out));
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["direct_only"], !extra.is_empty());
        v["rows"][0]["shade"]["rays_per_sample"].as_f64().unwrap()
    };
    let (all, direct) = (rays_per_sample(&[]), rays_per_sample(&["--direct-only"]));
    assert!(direct < all - 0.5, "{direct} {all}");
    assert!((1.0..=2.0).contains(&direct), "{direct}");
    let out = toolkit(&dir)
        .args(["bench", "trace", "mirror.scn", "--direct-only"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
