//! `toolkit resize` and `toolkit filters` through the binary: sizes and fits, the linear-light
//! average, identity, alpha, depth, extremes, and clear errors for bad arguments.

use image::{DynamicImage, Rgb, RgbImage, Rgba, RgbaImage};

use crate::util::{Dir, assert_fails, open, run_on, stderr_of, toolkit};

/// Run `toolkit resize IN out.png ARGS` on `img` and return the output image.
fn resized(img: &DynamicImage, args: &[&str]) -> DynamicImage {
    run_on("resize", img, args)
}

fn size_of(img: &DynamicImage) -> (u32, u32) {
    (img.width(), img.height())
}

#[test]
fn sizes_by_width_height_box_fit_and_scale() {
    let img: DynamicImage =
        RgbImage::from_fn(40, 20, |x, y| Rgb([x as u8 * 6, y as u8 * 12, 90])).into();
    let cases: [(&[&str], (u32, u32)); 8] = [
        (&["--width", "10"], (10, 5)),
        (&["--height", "10"], (20, 10)),
        (&["--size", "10x10"], (10, 5)),
        (&["--width", "10", "--height", "10"], (10, 5)),
        (&["--size", "10x10", "--fit", "cover"], (10, 10)),
        (&["--size", "7x3", "--fit", "fill"], (7, 3)),
        (&["--scale", "0.25"], (10, 5)),
        (&["--scale", "2.5"], (100, 50)),
    ];
    for (args, want) in cases {
        assert_eq!(size_of(&resized(&img, args)), want, "{args:?}");
    }
}

#[test]
fn a_checkerboard_halves_to_188_in_linear_light_and_128_in_srgb() {
    let board: DynamicImage =
        RgbImage::from_fn(64, 64, |x, y| Rgb([255 * ((x + y) % 2) as u8; 3])).into();
    let linear = resized(&board, &["--scale", "0.5", "--filter", "box"]).to_rgb8();
    assert!(linear.pixels().all(|p| p.0 == [188; 3]));
    let srgb = resized(
        &board,
        &["--scale", "0.5", "--filter", "box", "--colorspace", "srgb"],
    );
    assert!(srgb.to_rgb8().pixels().all(|p| p.0 == [128; 3]));
    // The default (Lanczos 3) agrees away from the border, where every tap is inside.
    let lanczos = resized(&board, &["--size", "32x32"]).to_rgb8();
    assert_eq!(lanczos.get_pixel(16, 16).0, [188; 3]);
}

#[test]
fn scale_1_is_the_identity_and_alpha_and_16_bits_survive() {
    let mut state = 12345u32;
    let noise: DynamicImage = RgbaImage::from_fn(23, 17, |_, _| {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        Rgba(state.to_le_bytes())
    })
    .into();
    for args in [
        &["--scale", "1"][..],
        &["--width", "23", "--filter", "bspline"],
    ] {
        assert_eq!(
            resized(&noise, args).into_bytes(),
            noise.as_bytes(),
            "{args:?}"
        );
    }
    let wide: DynamicImage = DynamicImage::ImageRgb16(image::ImageBuffer::from_fn(8, 8, |x, _| {
        Rgb([x as u16 * 8000, 1, 65535])
    }));
    let out = resized(
        &wide,
        &["--size", "4x4", "--filter", "box", "--colorspace", "srgb"],
    );
    let out = out.as_rgb16().expect("16 bits stay 16 bits");
    // Box 2x over columns 0,1: (0 + 8000) / 2 = 4000, exactly.
    assert_eq!(out.get_pixel(0, 0).0, [4000, 1, 65535]);
}

#[test]
fn a_transparent_edge_gives_alpha_that_fades_at_the_border() {
    let img: DynamicImage = RgbImage::from_pixel(40, 40, Rgb([200, 37, 5])).into();
    let out = resized(&img, &["--size", "10x10", "--edge", "transparent"]);
    let out = out.as_rgba8().expect("an RGB input gains alpha");
    assert_eq!(out.get_pixel(5, 5).0, [200, 37, 5, 255]);
    let corner = out.get_pixel(0, 0).0;
    assert_eq!(corner[..3], [200, 37, 5]);
    assert!(corner[3] < 255, "{corner:?}");
}

#[test]
fn extreme_sizes_are_finite_and_exact() {
    let dot: DynamicImage = RgbImage::from_pixel(1, 1, Rgb([7, 130, 255])).into();
    let wide = resized(&dot, &["--size", "10000x1", "--fit", "fill"]);
    assert_eq!(size_of(&wide), (10000, 1));
    assert!(wide.to_rgb8().pixels().all(|p| p.0 == [7, 130, 255]));
    let back = resized(&wide, &["--size", "1x1", "--fit", "fill"]);
    assert_eq!(back.to_rgb8().get_pixel(0, 0).0, [7, 130, 255]);
    assert_eq!(size_of(&resized(&dot, &["--scale", "1"])), (1, 1));
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = Dir::new();
    let input = dir.save("in.png", &RgbImage::new(4, 4).into());
    let cases: [(&[&str], &str); 10] = [
        (
            &["--width", "0"],
            "invalid value '0' for '--width <N>': expected a whole number of pixels, at least 1",
        ),
        (
            &["--height", "-5"],
            "invalid value '-5' for '--height <N>': expected a whole number of pixels, at least 1",
        ),
        (&["--size", "0x10"], "expected WxH with positive integers"),
        (
            &["--scale", "NaN"],
            "invalid scale NaN: expected a finite number greater than 0",
        ),
        (
            &["--scale", "-2"],
            "invalid scale -2: expected a finite number greater than 0",
        ),
        (
            &["--scale", "0"],
            "invalid scale 0: expected a finite number greater than 0",
        ),
        (
            &["--width", "4", "--filter", "bicubic"],
            "unknown filter 'bicubic': expected one of nearest, box",
        ),
        (
            &["--width", "4", "--filter", "gaussian:x"],
            "invalid gaussian sigma 'x': expected a number from 0.2 to 64",
        ),
        (
            &["--width", "4", "--fit", "cover"],
            "--fit applies to a box: give both --width and --height, or --size WxH",
        ),
        (&[], "the following required arguments were not provided"),
    ];
    for (args, message) in cases {
        assert_fails(&dir, "resize", &input, args, message);
    }
    let out = toolkit(&dir)
        .args(["resize", &input, "out.png", "--scale", "1e6"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("output would be 4000000x4000000 pixels, over the limit"));
    assert_eq!(dir.names(), ["in.png"], "no output is written on error");
}

#[test]
fn filters_lists_every_filter_and_plots_them() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["filters", "--plot", "k.png"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 12);
    assert_eq!(lines[0], "filter        support  description");
    assert_eq!(
        lines[9],
        "lanczos3            3  windowed sinc, 3 lobes: sharp, keeps detail; default when shrinking"
    );
    assert!(
        lines[11].starts_with("gaussian:0.5        2  "),
        "{}",
        lines[11]
    );
    assert_eq!(size_of(&open(dir.path("k.png"))), (960, 480));
    let out = toolkit(&dir)
        .args(["filters", "gaussian:1.5"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.lines().nth(1),
        Some("gaussian:1.5        6  Gaussian, sigma in pixels (gaussian:SIGMA), cut at 4 sigma")
    );
    let out = toolkit(&dir).args(["filters", "sinc"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("unknown filter 'sinc'"));
}
