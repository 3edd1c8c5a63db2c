//! `toolkit yuv-invert` through the binary: hand-computed outputs, clamp counts, modes, depths.
//!
//! Expected values were computed by hand (exact rational arithmetic) from the lecture's formulas:
//! Y = .299R + .587G + .114B, U = −.147R − .289G + .436B, V = .615R − .515G − .100B; Y := 0.5,
//! U, V negated; R = Y + 1.140V, G = Y − .395U − .581V, B = Y + 2.032U; clamp; × 255.

use image::DynamicImage;
use serde_json::Value;

use crate::util::{Dir, open, row_rgb8, stderr_of, toolkit};

const BLACK: [u8; 3] = [0, 0, 0];
const WHITE: [u8; 3] = [255, 255, 255];
const GREY: [u8; 3] = [128, 128, 128];
const RED: [u8; 3] = [255, 0, 0];
const GREEN: [u8; 3] = [0, 255, 0];
const BLUE: [u8; 3] = [0, 0, 255];
const MAGENTA: [u8; 3] = [255, 0, 255];

/// Run `yuv-invert` on one row of pixels with extra arguments; return the output pixels.
fn invert_row(pixels: &[[u8; 3]], extra: &[&str]) -> Vec<[u8; 3]> {
    let dir = Dir::new();
    let input = dir.save("in.png", &row_rgb8(pixels));
    toolkit(&dir)
        .args(["yuv-invert", &input, "out.png"])
        .args(extra)
        .assert()
        .success();
    open(dir.path("out.png"))
        .to_rgb8()
        .pixels()
        .map(|p| p.0)
        .collect()
}

#[test]
fn default_matches_hand_computed_values() {
    // Exact pre-clamp values in levels: black, white, grey: 127.5 each (a tie, rounded up);
    // red: (−51.28, 203.81, 203.67); green: (277.21, 22.09, 277.25); blue: (156.57, 156.60,
    // −98.42); magenta: (−22.21, 232.91, −22.25).
    let out = invert_row(&[BLACK, WHITE, GREY, RED, GREEN, BLUE, MAGENTA], &[]);
    assert_eq!(
        out,
        vec![
            [128, 128, 128],
            [128, 128, 128],
            [128, 128, 128],
            [0, 204, 204],
            [255, 22, 255],
            [157, 157, 0],
            [0, 233, 0],
        ]
    );
}

#[test]
fn truncation_differs_from_rounding_exactly_where_the_fraction_is_at_least_a_half() {
    let pixels = [BLACK, WHITE, GREY, RED, GREEN, BLUE, MAGENTA];
    let out = invert_row(&pixels, &["--truncate"]);
    // Fractions ≥ .5 (127.5, 203.81, 203.67, 156.57, 156.60, 232.91) drop by one; 22.09 and the
    // clamped channels do not.
    assert_eq!(
        out,
        vec![
            [127, 127, 127],
            [127, 127, 127],
            [127, 127, 127],
            [0, 203, 203],
            [255, 22, 255],
            [156, 156, 0],
            [0, 232, 0],
        ]
    );
}

#[test]
fn stats_count_the_clamped_pixels_per_channel() {
    let dir = Dir::new();
    let input = dir.save(
        "in.png",
        &row_rgb8(&[BLACK, WHITE, RED, GREEN, BLUE, MAGENTA]),
    );
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "out.png", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v["stats"];
    assert_eq!(s["pixels"], 6);
    // Below 0: R of red and magenta, B of blue and magenta. Above 1: R and B of green.
    assert_eq!(s["below"], serde_json::json!([2, 0, 2]));
    assert_eq!(s["above"], serde_json::json!([1, 0, 1]));
    assert_eq!(s["out_of_gamut"], 4);
    assert_eq!(v["options"]["matrix"], "lecture");

    let text = toolkit(&dir)
        .args(["yuv-invert", &input, "out2.png", "--stats"])
        .output()
        .unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("clamped below 0  R 2 (33.33%)  G 0 (0.00%)  B 2 (33.33%)"),
        "{text}"
    );
    assert!(text.contains("out of gamut    4 (66.67%)"), "{text}");
}

#[test]
fn keep_luma_is_the_identity_on_every_grey() {
    let greys: Vec<[u8; 3]> = (0..=255).map(|v| [v; 3]).collect();
    for extra in [
        &["--keep-luma"][..],
        &["--keep-luma", "--truncate"],
        &["--keep-luma", "--matrix", "bt709"],
    ] {
        assert_eq!(invert_row(&greys, extra), greys, "{extra:?}");
    }
}

#[test]
fn luma_value_sets_the_output_grey_level() {
    // Greys have no chroma, so every grey becomes the chosen luma: 0.2 × 255 = 51.
    assert_eq!(
        invert_row(&[BLACK, GREY, WHITE], &["--luma", "0.2"]),
        vec![[51; 3]; 3]
    );
}

#[test]
fn preserve_hue_keeps_the_luma_of_clamped_colours() {
    // Green's inversion (277.2, 22.1, 277.2) is magenta beyond the gamut. Clipping changes its
    // luma; preserve-hue keeps luma 0.5 (127.5 levels) and pulls the colour toward grey.
    let clip = invert_row(&[GREEN], &[])[0];
    let hue = invert_row(&[GREEN], &["--clamp", "preserve-hue"])[0];
    let luma =
        |p: [u8; 3]| 0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2]);
    assert_eq!(clip, [255, 22, 255]);
    assert!(
        (luma(hue) - 127.5).abs() < 1.0,
        "{hue:?} has luma {}",
        luma(hue)
    );
    // Clipping drops the luma by 9.27 levels (to 118.229).
    assert!(
        (luma(clip) - 118.229).abs() < 1e-9,
        "clipping moved luma to {}",
        luma(clip)
    );
    assert_eq!(hue[0], hue[2].max(hue[0]));
    assert!(
        hue[0] == 255 || hue[2] == 255,
        "{hue:?} touches the gamut edge"
    );
    assert!(
        hue[1] < hue[0] && hue[1] < hue[2],
        "{hue:?} is still magenta"
    );
}

#[test]
fn sixteen_bit_input_keeps_sixteen_bits() {
    let dir = Dir::new();
    let img = image::ImageBuffer::from_fn(2, 1, |x, _| {
        image::Rgb(if x == 0 {
            [65535u16, 0, 0]
        } else {
            [10000, 30000, 50000]
        })
    });
    let input = dir.save("in.png", &DynamicImage::ImageRgb16(img));
    toolkit(&dir)
        .args(["yuv-invert", &input, "out.png"])
        .assert()
        .success();
    let out = open(dir.path("out.png"));
    let out = out.as_rgb16().expect("16-bit output");
    // Exact values: red → (−13179.09, 52378.85, 52343.07); (10000, 30000, 50000) →
    // (49069.5, 29064.9, 9074.38), where 49069.5 is a tie rounded up.
    assert_eq!(out.get_pixel(0, 0).0, [0, 52379, 52343]);
    assert_eq!(out.get_pixel(1, 0).0, [49070, 29065, 9074]);
}

#[test]
fn alpha_is_untouched() {
    let dir = Dir::new();
    let img = image::RgbaImage::from_fn(256, 1, |x, _| image::Rgba([255, 0, 0, x as u8]));
    let input = dir.save("in.png", &DynamicImage::ImageRgba8(img));
    toolkit(&dir)
        .args(["yuv-invert", &input, "out.png"])
        .assert()
        .success();
    let out = open(dir.path("out.png")).to_rgba8();
    for (x, p) in out.pixels().enumerate() {
        assert_eq!(p.0, [0, 204, 204, x as u8]);
    }
}

#[test]
fn grey_images_stay_grey() {
    let dir = Dir::new();
    let img = image::GrayImage::from_fn(3, 1, |x, _| image::Luma([[0, 128, 255][x as usize]]));
    let input = dir.save("in.png", &DynamicImage::ImageLuma8(img));
    toolkit(&dir)
        .args(["yuv-invert", &input, "out.png", "--luma", "0.2"])
        .assert()
        .success();
    let out = open(dir.path("out.png"));
    assert_eq!(
        out.as_luma8().expect("grey output").as_raw(),
        &vec![51u8; 3]
    );
}

#[test]
fn the_exact_matrix_pairs_give_half_plus_luma_minus_channel() {
    // BT.601: out = 0.5 + Y − C exactly. Red: Y = .299 → (0.5 + .299 − 1, .799, .799) × 255.
    assert_eq!(
        invert_row(&[RED], &["--matrix", "bt601"]),
        vec![[0, 204, 204]]
    );
    // BT.709: Y = .2126 → G = B = 0.7126 × 255 = 181.71.
    assert_eq!(
        invert_row(&[RED], &["--matrix", "bt709"]),
        vec![[0, 182, 182]]
    );
}

#[test]
fn no_arguments_inverts_the_built_in_wheel() {
    let dir = Dir::new();
    let out = toolkit(&dir).arg("yuv-invert").output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let img = open(dir.path("yuv-invert.png"));
    assert_eq!((img.width(), img.height()), (512, 512));
    // Outside the wheel the background is sRGB mid grey, which inverts to 128.
    assert_eq!(img.to_rgb8().get_pixel(0, 0).0, [128; 3]);
}

#[test]
fn bad_options_are_clear_errors() {
    let dir = Dir::new();
    let input = dir.save("in.png", &row_rgb8(&[RED]));
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "out.png", "--luma", "1.5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("luma 1.5 is out of range: expected a value in [0, 1]"));
    let out = toolkit(&dir).args(["yuv-invert", &input]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("missing OUT"),
        "{}",
        stderr_of(&out)
    );
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "o.png", "--matrix", "rec2020"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("lecture, bt601, bt709"),
        "{}",
        stderr_of(&out)
    );
    assert!(!dir.path("out.png").exists() && !dir.path("o.png").exists());
}

#[test]
fn with_the_image_on_stdout_the_report_goes_to_stderr() {
    let dir = Dir::new();
    let input = dir.save("in.png", &row_rgb8(&[RED, GREEN]));
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "-", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let img = image::load_from_memory(&out.stdout).expect("stdout is only the PNG");
    assert_eq!(img.to_rgb8().get_pixel(1, 0).0, [255, 22, 255]);
    let v: Value = serde_json::from_slice(&out.stderr).unwrap();
    assert_eq!(v["stats"]["out_of_gamut"], 2);
}
