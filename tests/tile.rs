//! Antialiasing, split renders and `toolkit merge` through the binary: parts from separate
//! processes (any split, any thread count) merge into the single-process image byte for byte.

use crate::trace::stat;
use crate::util::{Dir, open, stderr_of, toolkit};

/// The mirror/glass sample at 96x72: every ray kind, edges everywhere, fast.
const SCENE: &str = "camera 0 1.2 -5  0 -0.1 1  0 1 0  25
film_resolution 96 72
output_image small.png
material .1 .1 .1  .7 .7 .7  0 0 0 5  0 0 0 1
sphere 0 -1000 5 1000
material 0 0 0  .05 .05 .05  .9 .9 .9 200  0 0 0 1
sphere -1.6 1 6 1
material 0 0 0  0 0 0  .1 .1 .1 100  .9 .9 .9 1.5
sphere 0 .6 3.5 .6
material .2 .1 0  .8 .4 0  .4 .4 .4 50  0 0 0 1
sphere 1.5 .8 5.5 .8
point_light 15 15 15  -3 6 0
directional_light .3 .3 .3  1 -1 1
ambient_light .15 .15 .15
background .4 .6 .9
max_depth 5
";

fn scene_dir() -> Dir {
    let dir = Dir::new();
    std::fs::write(dir.path("s.scn"), SCENE).unwrap();
    dir
}

/// Run `toolkit LINE` (words split on blanks) in `dir`, assert success, return stdout.
fn ok(dir: &Dir, line: &str) -> String {
    let args: Vec<&str> = line.split_whitespace().collect();
    let out = toolkit(dir).args(&args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", stderr_of(&out));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Run `toolkit LINE`, assert exit 2, return stderr.
fn fails(dir: &Dir, line: &str) -> String {
    let args: Vec<&str> = line.split_whitespace().collect();
    let out = toolkit(dir).args(&args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?} should fail");
    stderr_of(&out)
}

fn bytes(dir: &Dir, name: &str) -> Vec<u8> {
    std::fs::read(dir.path(name)).unwrap()
}

#[test]
fn four_tile_processes_merge_to_the_single_render_byte_for_byte() {
    let dir = scene_dir();
    ok(&dir, "trace s.scn -q --samples 5 --seed 9 -o whole.png");
    let mut parts = Vec::new();
    for (k, threads) in [(0, "1"), (1, "2"), (2, "3"), (3, "1")] {
        let tile = format!("{k}/4");
        let name = format!("part{k}.png");
        let text = ok(
            &dir,
            &format!(
                "trace s.scn -q --samples 5 --seed 9 --tile {tile} --threads {threads} --stats -o {name}"
            ),
        );
        // Tile k of 4 is 18 rows of 96 pixels, 5 samples each.
        assert_eq!(stat(&text, "primary"), 18 * 96 * 5, "{text}");
        assert_eq!(open(dir.path(&name)).height(), 18);
        parts.push(name);
    }
    // In a shuffled order.
    let order = [&parts[2], &parts[0], &parts[3], &parts[1]];
    ok(
        &dir,
        &format!(
            "merge -q -o merged.png {} {} {} {}",
            order[0], order[1], order[2], order[3]
        ),
    );
    assert_eq!(bytes(&dir, "merged.png"), bytes(&dir, "whole.png"));
    // The same seed is what makes them agree: another seed changes edge pixels.
    ok(&dir, "trace s.scn -q --samples 5 --seed 10 -o other.png");
    let (a, b) = (
        open(dir.path("whole.png")).to_rgb8(),
        open(dir.path("other.png")).to_rgb8(),
    );
    let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(
        differ > 50 && differ < 96 * 72 / 2,
        "{differ} pixels differ"
    );
}

#[test]
fn crop_rectangles_merge_to_the_single_render() {
    let dir = scene_dir();
    ok(&dir, "trace s.scn -q --samples 3 -o whole.png");
    let crops = ["0,0,50,30", "50,0,96,30", "0,30,17,72", "17,30,96,72"];
    for (i, crop) in crops.iter().enumerate() {
        let name = format!("c{i}.png");
        ok(
            &dir,
            &format!("trace s.scn -q --samples 3 --crop {crop} -o {name}"),
        );
    }
    ok(&dir, "merge c3.png c1.png c0.png c2.png -o merged.png");
    assert_eq!(bytes(&dir, "merged.png"), bytes(&dir, "whole.png"));
    // Without -o, a part is named after the scene's output and its rectangle.
    ok(&dir, "trace s.scn -q --crop 1,2,3,4");
    assert_eq!(open(dir.path("small.crop-1-2-3-4.png")).width(), 2);
    ok(&dir, "trace s.scn -q --tile 1/3");
    assert_eq!(open(dir.path("small.part-1-of-3.png")).height(), 24);
}

#[test]
fn the_tile_index_comes_from_kubernetes_or_slurm() {
    let dir = scene_dir();
    ok(&dir, "trace s.scn -q -o whole.png");
    // Kubernetes Indexed Job: JOB_COMPLETION_INDEX 0..1, the count given.
    for k in ["0", "1"] {
        let out = toolkit(&dir)
            .args(format!("trace s.scn --tile env/2 -o k{k}.png").split_whitespace())
            .env("JOB_COMPLETION_INDEX", k)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr_of(&out));
        assert!(stderr_of(&out).contains(&format!("JOB_COMPLETION_INDEX={k}")));
    }
    ok(&dir, "merge k0.png k1.png -o k8s.png");
    assert_eq!(bytes(&dir, "k8s.png"), bytes(&dir, "whole.png"));
    // Slurm --array=1-3: ids 1..3, the count from the array.
    for id in ["1", "2", "3"] {
        toolkit(&dir)
            .args(format!("trace s.scn -q --tile env/env -o s{id}.png").split_whitespace())
            .env("SLURM_ARRAY_TASK_ID", id)
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .assert()
            .success();
    }
    ok(&dir, "merge s1.png s2.png s3.png -o slurm.png");
    assert_eq!(bytes(&dir, "slurm.png"), bytes(&dir, "whole.png"));
    assert_eq!(open(dir.path("s3.png")).height(), 24);
    let err = fails(&dir, "trace s.scn --tile env/2 -o x.png");
    assert!(err.contains("JOB_COMPLETION_INDEX"), "{err}");
}

#[test]
fn merge_refuses_missing_overlapping_foreign_and_unplaced_parts() {
    let dir = scene_dir();
    for k in 0..3 {
        let (tile, name) = (format!("{k}/3"), format!("p{k}.png"));
        ok(&dir, &format!("trace s.scn -q --tile {tile} -o {name}"));
    }
    let err = fails(&dir, "merge p0.png p2.png -o m.png");
    assert!(
        err.contains("2304 of 6912 pixels are in no part (all inside 0,24,96,48"),
        "{err}"
    );
    assert!(!dir.path("m.png").exists());
    ok(&dir, "merge p0.png p2.png --allow-missing -q -o m.png");
    let m = open(dir.path("m.png")).to_rgba8();
    assert_eq!((m.get_pixel(5, 30).0[3], m.get_pixel(5, 10).0[3]), (0, 255));
    ok(&dir, "trace s.scn -q --crop 0,20,96,30 -o over.png");
    let err = fails(&dir, "merge p0.png p1.png p2.png over.png -o m.png");
    assert!(
        err.contains("p0.png and over.png overlap in 0,20,96,24"),
        "{err}"
    );
    ok(&dir, "trace s.scn -q --tile 1/3 --samples 2 -o aa.png");
    let err = fails(&dir, "merge p0.png aa.png p2.png -o m.png");
    assert!(
        err.contains("aa.png: samples=2 but p0.png: samples=1"),
        "{err}"
    );
    ok(&dir, "trace s.scn -q --tile 1/3 --precision f64 -o f64.png");
    let err = fails(&dir, "merge p0.png f64.png p2.png -o m.png");
    assert!(
        err.contains("f64.png: precision=f64 but p0.png: precision=f32"),
        "{err}"
    );
    std::fs::write(dir.path("t.scn"), SCENE.replace("96 72", "96 73")).unwrap();
    ok(&dir, "trace t.scn -q --tile 1/3 -o tall.png");
    let err = fails(&dir, "merge p0.png tall.png -o m.png");
    assert!(
        err.contains("tall.png: full=96x73 but p0.png: full=96x72"),
        "{err}"
    );
    ok(&dir, "trace s.scn -q -o plain.png");
    let err = fails(&dir, "merge p0.png plain.png -o m.png");
    assert!(err.contains("plain.png: no placement"), "{err}");
    let err = fails(&dir, "merge p0.png gone.png -o m.png");
    assert!(err.contains("gone.png"), "{err}");
}

#[test]
fn bad_tiles_crops_and_part_formats_are_errors() {
    let dir = scene_dir();
    let cases = [
        ("--tile 4/4", "tile 4/4"),
        ("--tile 0/73", "72 rows"),
        ("--tile x/4", "K/N"),
        ("--crop 0,0,97,10", "x1 <= 96"),
        ("--crop 0,0,10", "x0,y0,x1,y1"),
        ("--crop 0,0,10,10 -o part.exr", "part files are PNG"),
    ];
    for (extra, expected) in cases {
        let err = fails(&dir, &format!("trace s.scn -q {extra}"));
        assert!(err.contains(expected), "{extra}: {err}");
    }
    let err = fails(&dir, "trace s.scn --tile 0/2 --crop 0,0,1,1");
    assert!(err.contains("cannot be used with"), "{err}");
    assert!(fails(&dir, "trace s.scn --samples 0").contains("samples"));
}

#[test]
fn samples_count_primary_rays_and_the_plan_names_antialiasing_only_above_one() {
    let dir = scene_dir();
    let text = ok(&dir, "trace s.scn -q --stats --samples 4 -o aa.png");
    assert_eq!(stat(&text, "primary"), 96 * 72 * 4);
    let plan = ok(&dir, "trace s.scn --explain --samples 4");
    assert!(
        plan.contains("antialiasing: 4 primary rays per pixel, multi-jittered in a 2x2 grid"),
        "{plan}"
    );
    let plan = ok(&dir, "trace s.scn --explain");
    assert!(!plan.contains("antialiasing:") && plan.contains("one primary ray per pixel centre"));
    // --samples 1 is today's render exactly.
    ok(&dir, "trace s.scn -q -o one.png");
    ok(&dir, "trace s.scn -q --samples 1 --seed 5 -o one_s.png");
    assert_eq!(bytes(&dir, "one.png"), bytes(&dir, "one_s.png"));
    // Flat sky stays exact; the horizon and sphere edges are smoothed.
    let (one, aa) = (
        open(dir.path("one.png")).to_rgb8(),
        open(dir.path("aa.png")).to_rgb8(),
    );
    assert_eq!(one.get_pixel(2, 2), aa.get_pixel(2, 2));
    let differ = one
        .pixels()
        .zip(aa.pixels())
        .filter(|(p, q)| p != q)
        .count();
    assert!(differ > 100, "{differ}");
}

#[test]
fn the_samples_tradeoff_table_falls_with_n_and_draws_the_chart() {
    let dir = scene_dir();
    let out = toolkit(&dir)
        .args("tradeoff samples s.scn --counts 1,4,16 --reference 64 --width 48 --runs 1 --json --plot chart.png".split_whitespace())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["knob"], "samples");
    assert!(v["job"].as_str().unwrap().contains("at 48x36"), "{v}");
    let rows = v["rows"].as_array().unwrap();
    let settings: Vec<&str> = rows
        .iter()
        .map(|r| r["setting"].as_str().unwrap())
        .collect();
    assert_eq!(settings, ["spp=1", "spp=4", "spp=16"]);
    let rmse: Vec<f64> = rows.iter().map(|r| r["rmse"].as_f64().unwrap()).collect();
    assert!(
        rmse[0] > 1.5 * rmse[1] && rmse[1] > 1.5 * rmse[2],
        "{rmse:?}"
    );
    assert_eq!(open(dir.path("chart.png")).width(), 800);
    let err = fails(&dir, "tradeoff samples --counts 1,300 --reference 256");
    assert!(err.contains("fewer than the reference's 256"), "{err}");
}
