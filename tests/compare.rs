//! `toolkit compare` through the binary: the JSON report, single metrics, the table, threshold
//! exit codes and the errors that must name both files.

use image::{DynamicImage, Rgb, RgbImage};
use serde_json::Value;

use crate::util::{Dir, stderr_of, toolkit};

/// A 24x16 texture, every sample raised by `offset` (at most 55).
fn texture(offset: u8) -> DynamicImage {
    DynamicImage::ImageRgb8(RgbImage::from_fn(24, 16, |x, y| {
        let v = ((x * 37 + y * 91) % 200) as u8;
        Rgb([v + offset, 200 - v + offset, v / 2 + offset])
    }))
}

/// Run `toolkit compare ARGS` in `dir`: (exit code, stdout, stderr).
fn compare(dir: &Dir, args: &[&str]) -> (i32, String, String) {
    let out = toolkit(dir).arg("compare").args(args).output().unwrap();
    let stdout = String::from_utf8(out.stdout.clone()).unwrap();
    (out.status.code().unwrap(), stdout, stderr_of(&out))
}

#[test]
fn json_reports_every_metric_of_a_constant_offset() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    dir.save("b.png", &texture(10));
    let (code, out, err) = compare(&dir, &["a.png", "b.png", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let num = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} in {out}"));
    let d = 10.0 / 255.0;
    assert_eq!(
        (v["a"].as_str(), v["b"].as_str()),
        (Some("a.png"), Some("b.png"))
    );
    assert_eq!(
        (num("width"), num("height"), num("channels")),
        (24.0, 16.0, 3.0)
    );
    assert_eq!(v["identical"], false);
    assert!((num("rmse") - d).abs() < 1e-12);
    assert!(
        (num("psnr_db") - 28.130_803_608_679_1).abs() < 1e-9,
        "{out}"
    );
    assert!((num("max_abs_diff") - d).abs() < 1e-15);
    assert!((num("max_abs_diff_levels") - 10.0).abs() < 1e-12);
    assert_eq!(num("sigma"), 1.0);
    let ssim = num("ssim");
    assert!(ssim > 0.99 && ssim < 1.0, "{ssim}");
    let (mean, p95) = (num("delta_e_mean"), num("delta_e_p95"));
    assert!(mean > 0.01 && mean < 0.1 && p95 >= mean, "{out}");
}

#[test]
fn identical_images_have_infinite_psnr() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    dir.save("same.png", &texture(0));
    let (code, out, _) = compare(&dir, &["a.png", "same.png", "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["psnr_db"], Value::Null);
    assert_eq!(v["identical"], true);
    assert_eq!(
        (v["rmse"].as_f64(), v["ssim"].as_f64()),
        (Some(0.0), Some(1.0))
    );
    assert_eq!(v["delta_e_p95"].as_f64(), Some(0.0));
    assert_eq!(
        compare(&dir, &["a.png", "same.png", "--metric", "psnr"]).1,
        "inf\n"
    );
    assert_eq!(
        compare(&dir, &["a.png", "same.png", "--metric", "ssim"]).1,
        "1\n"
    );
}

#[test]
fn the_table_lists_every_metric_aligned() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    let (code, out, _) = compare(&dir, &["a.png", "a.png"]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "size         24x16, RGB\n\
         rmse         0.000000\n\
         psnr         inf dB\n\
         max          0.000000 (0.0 of 255 levels)\n\
         ssim         1.000000\n\
         delta-e      0.000000 (mean Oklab, blur sigma 1 px)\n\
         delta-e-p95  0.000000\n"
    );
}

#[test]
fn one_metric_prints_one_number() {
    let dir = Dir::new();
    // A 2x2 black image and the same with one white pixel, compared without blur.
    let black = DynamicImage::ImageRgb8(RgbImage::new(2, 2));
    let mut one = RgbImage::new(2, 2);
    one.put_pixel(1, 0, Rgb([255; 3]));
    dir.save("black.png", &black);
    dir.save("one.png", &DynamicImage::ImageRgb8(one));
    let number = |metric: &str| -> f64 {
        let (code, out, err) = compare(
            &dir,
            &["black.png", "one.png", "--sigma", "0", "--metric", metric],
        );
        assert_eq!(code, 0, "{err}");
        assert_eq!(out.lines().count(), 1, "{out}");
        out.trim().parse().unwrap()
    };
    // RMSE: three samples of 1 among 12, sqrt(3/12) = 0.5; PSNR 20 log10(2) = 6.0206 dB.
    assert!((number("rmse") - 0.5).abs() < 1e-12);
    assert!((number("psnr") - 6.020_599_913_279_624).abs() < 1e-9);
    assert_eq!(number("max"), 1.0);
    // ΔE black to white is Oklab L 1: one pixel of four gives the mean 1/4; nearest rank 4 of 4
    // (ceil(0.95 * 4)) is the white pixel's 1.
    assert!((number("delta-e") - 0.25).abs() < 1e-4);
    assert!((number("delta-e-p95") - 1.0).abs() < 1e-4);
}

#[test]
fn thresholds_exit_1_with_a_reason() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    dir.save("b.png", &texture(10));
    let (code, out, err) = compare(
        &dir,
        &["a.png", "b.png", "--metric", "rmse", "--fail-above", "0.01"],
    );
    assert_eq!(code, 1);
    assert!((out.trim().parse::<f64>().unwrap() - 10.0 / 255.0).abs() < 1e-12);
    assert!(
        err.starts_with("toolkit: compare: rmse 0.03921568")
            && err.ends_with(" is above 0.01 (--fail-above)\n"),
        "{err}"
    );
    let pass = compare(
        &dir,
        &["a.png", "b.png", "--metric", "rmse", "--fail-above", "0.05"],
    );
    assert_eq!((pass.0, pass.2.as_str()), (0, ""));
    // PSNR is 28.13 dB: below 30 fails, below 28 passes.
    let (code, _, err) = compare(
        &dir,
        &["a.png", "b.png", "--metric", "psnr", "--fail-below", "30"],
    );
    assert_eq!(code, 1);
    assert!(
        err.ends_with(" is below 30 (--fail-below)\n") && err.contains("psnr 28.13"),
        "{err}"
    );
    assert_eq!(
        compare(
            &dir,
            &["a.png", "b.png", "--metric", "psnr", "--fail-below", "28"]
        )
        .0,
        0
    );
    // With --json every metric is printed and the check still decides the exit code.
    let (code, out, _) = compare(
        &dir,
        &[
            "a.png",
            "b.png",
            "--json",
            "--metric",
            "ssim",
            "--fail-below",
            "1",
        ],
    );
    assert_eq!(code, 1);
    assert_eq!(
        serde_json::from_str::<Value>(&out).unwrap()["max_abs_diff_levels"]
            .as_f64()
            .map(f64::round),
        Some(10.0)
    );
}

#[test]
fn a_threshold_needs_a_metric() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    let (code, _, err) = compare(&dir, &["a.png", "a.png", "--fail-above", "0.1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--metric"), "{err}");
}

#[test]
fn different_sizes_are_an_error_naming_both_files() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    dir.save("small.png", &DynamicImage::ImageRgb8(RgbImage::new(12, 8)));
    let (code, out, err) = compare(&dir, &["a.png", "small.png"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(
        err,
        "toolkit: compare: a.png is 24x16 but small.png is 12x8: expected images of equal size (resize one first)\n"
    );
}

#[test]
fn missing_files_and_bad_options_exit_2() {
    let dir = Dir::new();
    dir.save("a.png", &texture(0));
    let (code, _, err) = compare(&dir, &["a.png", "missing.png"]);
    assert_eq!(
        (code, err.as_str()),
        (2, "toolkit: missing.png: no such file\n")
    );
    let (code, _, err) = compare(&dir, &["-", "-"]);
    assert_eq!(
        (code, err.as_str()),
        (
            2,
            "toolkit: compare: A and B are both `-`: expected at most one from standard input\n"
        )
    );
    let (code, _, err) = compare(&dir, &["a.png", "a.png", "--sigma", "-1"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("blur sigma is -1: expected a number of pixels from 0 to 100"),
        "{err}"
    );
    let (code, _, err) = compare(&dir, &["a.png", "a.png", "--metric", "psnr-db"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("expected one of rmse, psnr, max, ssim, delta-e, delta-e-p95"),
        "{err}"
    );
}

#[test]
fn one_input_may_be_standard_input() {
    let dir = Dir::new();
    let path = dir.save("b.png", &texture(10));
    dir.save("a.png", &texture(0));
    let out = toolkit(&dir)
        .args(["compare", "-", "a.png", "--metric", "max"])
        .write_stdin(std::fs::read(path).unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let max: f64 = String::from_utf8(out.stdout)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!((max * 255.0 - 10.0).abs() < 1e-12);
}
