//! Tests of the whole comparison: every metric on images with known answers, and the report.

use image::{Rgb, RgbImage};

use super::*;

fn texture(w: u32, h: u32, offset: u8) -> DynamicImage {
    DynamicImage::ImageRgb8(RgbImage::from_fn(w, h, |x, y| {
        let v = ((x * 29 + y * 53) % 180) as u8;
        Rgb([v + offset, 180 - v + offset, v / 3 + offset])
    }))
}

#[test]
fn identical_images() {
    let a = texture(33, 21, 0);
    let c = compare(&a, &a, &CompareOptions::default()).unwrap();
    assert!(c.identical);
    assert_eq!(
        (c.rmse, c.max_abs_diff, c.max_abs_diff_levels),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(c.psnr_db, f64::INFINITY);
    assert_eq!(c.ssim, 1.0);
    assert_eq!((c.delta_e_mean, c.delta_e_p95), (0.0, 0.0));
    assert_eq!((c.width, c.height, c.channels, c.sigma), (33, 21, 3, 1.0));
}

#[test]
fn constant_offset() {
    let (a, b) = (texture(40, 30, 0), texture(40, 30, 20));
    let c = compare(&a, &b, &CompareOptions::default()).unwrap();
    let d = 20.0 / 255.0;
    assert!(!c.identical);
    assert!((c.rmse - d).abs() < 1e-12, "{}", c.rmse);
    assert!((c.psnr_db - 20.0 * (1.0 / d).log10()).abs() < 1e-10);
    assert!((c.max_abs_diff_levels - 20.0).abs() < 1e-12);
    // An offset changes only the local means: SSIM stays near 1, ΔE is clearly above 0.
    assert!(c.ssim > 0.9 && c.ssim < 1.0, "{}", c.ssim);
    assert!(
        c.delta_e_mean > 0.01 && c.delta_e_p95 >= c.delta_e_mean,
        "{c:?}"
    );
}

#[test]
fn measure_agrees_with_compare_for_every_metric() {
    let (a, b) = (texture(25, 14, 0), texture(25, 14, 7));
    let opts = CompareOptions { sigma: 2.0 };
    let c = compare(&a, &b, &opts).unwrap();
    for m in Metric::ALL {
        assert_eq!(measure(&a, &b, m, &opts).unwrap(), c.get(m), "{}", m.name());
        assert_eq!(Metric::from_name(m.name()), Some(m));
    }
    assert_eq!(Metric::from_name("psnr-db"), None);
}

#[test]
fn json_writes_infinite_psnr_as_null() {
    let a = texture(4, 4, 0);
    let c = compare(&a, &a, &CompareOptions::default()).unwrap();
    let v = serde_json::to_value(c).unwrap();
    assert_eq!(v["psnr_db"], serde_json::Value::Null);
    assert_eq!(v["identical"], true);
    assert_eq!(v["ssim"], 1.0);
    let b = texture(4, 4, 51);
    let v = serde_json::to_value(compare(&a, &b, &CompareOptions::default()).unwrap()).unwrap();
    // RMSE 0.2 exactly: 20 log10(5) = 13.9794 dB.
    assert!((v["psnr_db"].as_f64().unwrap() - 13.979_400_086_720_377).abs() < 1e-9);
}

#[test]
fn errors_say_what_was_expected() {
    let (a, b) = (texture(640, 480, 0), texture(320, 240, 0));
    let err = compare(&a, &b, &CompareOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "images differ in size: A is 640x480, B is 320x240: expected equal sizes (resize first)"
    );
    let err = compare(&a, &a, &CompareOptions { sigma: 101.0 }).unwrap_err();
    assert_eq!(
        err.to_string(),
        "blur sigma is 101: expected a number of pixels from 0 to 100"
    );
    let empty = DynamicImage::new_rgb8(0, 5);
    assert_eq!(
        ssim(&empty, &empty).unwrap_err().to_string(),
        "images are 0x5: expected at least 1x1 pixels"
    );
}
