//! `toolkit tradeoff`: the measured tables and charts.

use serde_json::Value;

use crate::util::{Dir, open, stderr_of, toolkit};

#[test]
fn the_filter_table_shows_nearest_aliasing_and_lanczos3_not_and_draws_the_chart() {
    let dir = Dir::new();
    let args = [
        "tradeoff", "resize", "--size", "256", "--runs", "1", "--json",
    ];
    let out = toolkit(&dir)
        .args(args)
        .args(["--plot", "chart.png"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["knob"], "filter");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(
        rows.len(),
        13,
        "11 filters, lanczos3 in f32 and lanczos3 on sRGB values"
    );
    let row = |name: &str| rows.iter().find(|r| r["setting"] == name).unwrap();
    let num = |name: &str, key: &str| row(name)[key].as_f64().unwrap();
    assert!(num("nearest", "alias") > 0.25);
    assert!(num("lanczos3", "alias") < 0.03);
    assert!(num("nearest", "error") > 5.0 * num("lanczos3", "error"));
    assert!(num("nearest", "psnr") < 15.0 && num("lanczos3", "psnr") > 25.0);
    for r in rows {
        assert!(r["seconds"].as_f64().unwrap() > 0.0, "{r}");
    }
    let chart = open(dir.path("chart.png"));
    assert_eq!((chart.width(), chart.height()), (800, 500));
}

#[test]
fn the_text_table_names_the_frontier() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["tradeoff", "resize", "--size", "128", "--runs", "1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("zone plate 128x128 to 32x32, each filter\n"),
        "{text}"
    );
    assert!(text.contains("\nlanczos3 "), "{text}");
    assert!(
        text.contains("frontier (error vs time, fastest first): "),
        "{text}"
    );
}

#[test]
fn a_factor_that_does_not_reduce_is_a_clear_error() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["tradeoff", "resize", "--size", "64", "--factor", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        stderr_of(&out),
        "toolkit: a 64x64 zone plate reduced 1 times: expected a factor from 2 to the size\n"
    );
}

#[test]
fn the_bvh_table_gives_the_slopes_and_brute_force_grows_linearly() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args([
            "tradeoff",
            "bvh",
            "--max-triangles",
            "5120",
            "--rays",
            "100",
        ])
        .args(["--json", "--plot", "bvh.png"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    // 20, 80, 320, 1280, 5120 triangles, each with the BVH and brute force.
    assert_eq!(rows.len(), 10);
    assert!(v["job"].as_str().unwrap().contains("log-log slope bvh"));
    let per_ray = |name: &str| {
        rows.iter().find(|r| r["setting"] == name).unwrap()["per ray"]
            .as_f64()
            .unwrap()
    };
    assert!(per_ray("brute 5120") > 10.0 * per_ray("bvh 5120"));
    assert!(open(dir.path("bvh.png")).width() > 100);
}

#[test]
fn the_precision_table_has_an_f32_and_an_f64_row_per_scene() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["tradeoff", "precision", "--runs", "1", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    // The demo and three generated far scenes.
    assert_eq!(rows.len(), 8);
    let off = |name: &str| {
        rows.iter().find(|r| r["setting"] == name).unwrap()["pixels>1"]
            .as_f64()
            .unwrap()
    };
    assert_eq!(off("demo f64"), 0.0);
    assert!(off("far@1e5 f32") > 100.0);
}
