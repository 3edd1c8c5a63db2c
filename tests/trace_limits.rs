//! The tracer's limits through the binary: an image too large, a BVH too large, a recursion too
//! deep and a merge too large are each refused before the work, with exit 2, one line naming the
//! file and line and the flag that raises the limit, in well under a second and a small peak
//! memory (each run under a 100 MB address-space limit, so an attempt to allocate the work would
//! abort instead).

use std::time::{Duration, Instant};

use crate::util::{Dir, stderr_of, toolkit};

/// `toolkit ARGS` in `dir` under `ulimit -v` of 100 MB: (exit code, standard error, time).
fn run_small(dir: &Dir, args: &[&str]) -> (Option<i32>, String, Duration) {
    let bin = assert_cmd::cargo::cargo_bin("toolkit");
    let start = Instant::now();
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 102400 && exec \"$0\" \"$@\"")
        .arg(bin)
        .args(args)
        .current_dir(dir.path(""))
        .output()
        .unwrap();
    (out.status.code(), stderr_of(&out), start.elapsed())
}

fn write(dir: &Dir, name: &str, text: &str) -> String {
    let p = dir.path(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

const SPHERE: &str = "camera 0 0 0 0 0 1 0 1 0 30\nsphere 0 0 5 1\n";

#[test]
fn a_film_too_large_is_refused_at_its_line_before_rendering() {
    let dir = Dir::new();
    let scene = write(
        &dir,
        "big.scn",
        &format!("{SPHERE}film_resolution 100000 100000\n"),
    );
    let (code, err, time) = run_small(&dir, &["trace", &scene, "-o", "big.png"]);
    assert_eq!(code, Some(2), "{err}");
    // 100000² = 10^10 pixels against the default 2^28 = 268435456.
    assert_eq!(
        err,
        format!(
            "toolkit: {scene}:3:1: film_resolution: a 100000x100000 image is 10000000000 pixels, \
             over the limit of 268435456 (raise it with --max-pixels)\n"
        )
    );
    assert!(time < Duration::from_secs(1), "{time:?}");
    assert!(!dir.path("big.png").exists());
    // A tile of it is 100000 x 1 = 10^5 pixels: within the limit, rendered.
    let (code, err, _) = run_small(
        &dir,
        &["trace", &scene, "-o", "t.png", "--tile", "0/100000", "-q"],
    );
    assert_eq!(code, Some(0), "{err}");
    // A crop over the limit set lower: 10 x 10 = 100 > 99.
    let (code, err, _) = run_small(
        &dir,
        &[
            "trace",
            &scene,
            "-o",
            "c.png",
            "--crop",
            "0,0,10,10",
            "--max-pixels",
            "99",
        ],
    );
    assert_eq!(code, Some(2));
    assert_eq!(
        err,
        "toolkit: a 10x10 image is 100 pixels, over the limit of 99 (raise it with --max-pixels)\n"
    );
}

#[test]
fn a_bvh_too_large_is_refused_with_its_bound() {
    let dir = Dir::new();
    let scene = write(&dir, "s.scn", &format!("{SPHERE}sphere 0 1 5 1\n"));
    // Two primitives at 528 bytes each in f32 (`Bvh::build_bytes_bound`): 1056 bytes.
    let (code, err, _) = run_small(
        &dir,
        &["trace", &scene, "-o", "s.png", "--max-memory", "1KiB"],
    );
    assert_eq!(code, Some(2));
    assert_eq!(
        err,
        "toolkit: 2 primitives need up to 1056 bytes for their BVH, over the limit of 1024 bytes \
         (raise it with --max-memory)\n"
    );
    let (code, err, _) = run_small(
        &dir,
        &["trace", &scene, "-o", "s.png", "--max-memory", "1056", "-q"],
    );
    assert_eq!(code, Some(0), "{err}");
    let out = toolkit(&dir)
        .args(["trace", &scene, "--max-memory", "lots"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("invalid byte count 'lots'"));
}

#[test]
fn two_facing_mirrors_a_million_bounces_deep_are_refused() {
    let dir = Dir::new();
    let scene = write(
        &dir,
        "m.scn",
        "camera 0 0 0 0 0 1 0 1 0 30\nfilm_resolution 64 48\n\
         material 0.1 0.1 0.1 0.2 0.2 0.2 1 1 1 10 0 0 0 1\n\
         sphere 0 0 -3 1\nsphere 0 0 5 1\npoint_light 5 5 5 0 3 0\nmax_depth 1000000\n",
    );
    let (code, err, time) = run_small(&dir, &["trace", &scene, "-o", "m.png"]);
    assert_eq!(code, Some(2));
    assert_eq!(
        err,
        format!(
            "toolkit: {scene}:7:11: expected a bounce count from 0 to 64 (each bounce is a ray per \
             pixel, doubling where a material both reflects and refracts) for n (argument 1 of \
             `max_depth n`), found `1000000`\n"
        )
    );
    assert!(time < Duration::from_secs(1), "{time:?}");
    // At the cap the recursion runs in both precisions (no stack overflow): the mirror rays of
    // the pixels that see a sphere bounce between the two until they escape past them.
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("max_depth 1000000", "max_depth 64");
    std::fs::write(&scene, text).unwrap();
    for precision in ["f32", "f64"] {
        let out = toolkit(&dir)
            .args([
                "trace",
                &scene,
                "-o",
                "m.png",
                "-q",
                "--precision",
                precision,
            ])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    }
}

#[test]
fn a_merge_too_large_is_refused_from_the_first_part_s_placement() {
    let dir = Dir::new();
    let scene = write(&dir, "s.scn", &format!("{SPHERE}film_resolution 40 30\n"));
    for k in 0..2 {
        let tile = format!("{k}/2");
        let out = toolkit(&dir)
            .args(["trace", &scene, "-q", "--tile", &tile])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr_of(&out));
    }
    let parts = [
        dir.path("raytraced.part-0-of-2.png"),
        dir.path("raytraced.part-1-of-2.png"),
    ];
    let parts: Vec<String> = parts
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    // 40 x 30 = 1200 pixels.
    let (code, err, _) = run_small(
        &dir,
        &[
            "merge",
            &parts[0],
            &parts[1],
            "-o",
            "all.png",
            "--max-pixels",
            "1199",
        ],
    );
    assert_eq!(code, Some(2));
    assert_eq!(
        err,
        format!(
            "toolkit: {}: the full image 40x30 is 1200 pixels, over the limit of 1199 (raise it \
             with --max-pixels)\n",
            parts[0]
        )
    );
    let (code, err, _) = run_small(
        &dir,
        &[
            "merge",
            &parts[0],
            &parts[1],
            "-o",
            "all.png",
            "--max-pixels",
            "1200",
            "-q",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
}
