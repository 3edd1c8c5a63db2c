//! `toolkit convolve` through the binary: constants under every operation and edge mode, the box
//! against the kernel of ones, the Gaussian's impulse response, the kernel's orientation, the
//! unsharp mask, premultiplied alpha, layouts, and clear errors.

use image::{DynamicImage, ImageBuffer, Luma, Rgb, RgbImage, Rgba, RgbaImage};

use crate::util::{Dir, assert_fails, noise, run_on};

/// Run `toolkit convolve IN out.png ARGS` on `img` and return the output image.
fn convolved(img: &DynamicImage, args: &[&str]) -> DynamicImage {
    run_on("convolve", img, args)
}

/// The largest difference between two images' samples, as 16-bit levels.
fn max_difference(a: &DynamicImage, b: &DynamicImage) -> u16 {
    let (a, b) = (a.to_rgba16(), b.to_rgba16());
    let pairs = a.as_raw().iter().zip(b.as_raw());
    pairs.map(|(x, y)| x.abs_diff(*y)).max().unwrap()
}

const OPERATIONS: [&[&str]; 8] = [
    &["--kernel", "1 2 1; 2 4 2; 1 2 1"],
    &["--kernel", "0 -1 0; -1 5 -1; 0 -1 0"],
    &["--kernel", "1 1 1 1 1"],
    &["--gaussian", "0.2"],
    &["--gaussian", "2.5"],
    &["--box", "1"],
    &["--box", "7"],
    &["--unsharp", "1.5,2"],
];

#[test]
fn a_constant_image_stays_exactly_constant_for_every_operation_and_edge_mode() {
    let rgb: DynamicImage = RgbImage::from_pixel(41, 35, Rgb([200, 17, 99])).into();
    let deep = DynamicImage::ImageRgb16(ImageBuffer::from_pixel(41, 35, Rgb([65535, 1, 30000])));
    for (img, colour) in [
        (&rgb, [200 * 257, 17 * 257, 99 * 257]),
        (&deep, [65535, 1, 30000]),
    ] {
        for op in OPERATIONS {
            for edge in ["clamp", "reflect", "wrap"] {
                let out = convolved(img, &[op, &["--edge", edge]].concat()).to_rgb16();
                let off = out.pixels().filter(|p| p.0 != colour).count();
                assert_eq!(off, 0, "{op:?} {edge}");
            }
            // Transparent edges: the colour stays, the alpha fades towards the border.
            let out = convolved(img, &[op, &["--edge", "transparent"]].concat()).to_rgba16();
            let off = out
                .pixels()
                .filter(|p| p.0[3] > 0 && p.0[..3] != colour)
                .count();
            assert_eq!(off, 0, "{op:?} transparent");
            // 17 pixels from every border, beyond every operation's reach (10 for sigma 2.5).
            assert_eq!(out.get_pixel(20, 17).0[3], 65535, "{op:?} transparent");
        }
    }
}

#[test]
fn the_box_mean_matches_the_kernel_of_ones() {
    let mut n = noise(3);
    let img: DynamicImage =
        RgbImage::from_fn(31, 19, |_, _| Rgb(n()[..3].try_into().unwrap())).into();
    let ones = "1 1 1 1 1; 1 1 1 1 1; 1 1 1 1 1; 1 1 1 1 1; 1 1 1 1 1";
    for edge in ["clamp", "reflect", "wrap", "transparent"] {
        for space in ["linear", "srgb"] {
            let common = ["--edge", edge, "--colorspace", space];
            let boxed = convolved(&img, &[&["--box", "2"][..], &common].concat());
            let direct = convolved(&img, &[&["--kernel", ones][..], &common].concat());
            // Running f64 sums against direct f32 sums: equal within rounding, which moves an
            // 8-bit level (257 at 16 bits) only where the mean sits on a rounding boundary
            // (measured: identical but for one sample with transparent edges in sRGB).
            assert!(max_difference(&boxed, &direct) <= 257, "{edge} {space}");
        }
    }
}

#[test]
fn the_gaussian_spreads_an_impulse_into_its_weights() {
    // One white pixel of a black 16-bit grey image, filtered as stored (no sRGB curve): the
    // output is w(dx)·w(dy), w the sigma-1 Gaussian over the taps -3..3 (cut below 4 sigma):
    // w(0) = 1 / (1 + 2e^-1/2 + 2e^-2 + 2e^-9/2) = 0.399050, w(1) = w(0)·e^-1/2 = 0.242036.
    let img = DynamicImage::ImageLuma16(ImageBuffer::from_fn(21, 21, |x, y| {
        Luma([if (x, y) == (10, 10) { 65535 } else { 0 }])
    }));
    let out = convolved(&img, &["--gaussian", "1", "--colorspace", "srgb"]);
    let out = out.as_luma16().expect("16-bit grey stays 16-bit grey");
    // 0.399050² · 65535 = 10435.9; 0.399050 · 0.242036 · 65535 = 6329.6.
    assert_eq!(out.get_pixel(10, 10).0, [10436]);
    assert_eq!(out.get_pixel(11, 10).0, [6330]);
    assert_eq!(out.get_pixel(10, 9).0, [6330]);
    // Four pixels out is beyond the cut in x.
    assert_eq!(out.get_pixel(14, 10).0, [0]);
}

#[test]
fn a_kernel_is_laid_over_the_image_as_written() {
    // Weight on the right neighbour: every pixel takes the value to its right (clamped at the end).
    let ramp: DynamicImage =
        image::GrayImage::from_fn(4, 1, |x, _| Luma([10 * (x as u8 + 1)])).into();
    let out = convolved(&ramp, &["--kernel", "0 0 1", "--colorspace", "srgb"]);
    assert_eq!(out.to_luma8().into_raw(), [20, 30, 40, 40]);
    let edges = convolved(
        &ramp,
        &[
            "--kernel",
            "-1 0 1",
            "--no-normalize",
            "--colorspace",
            "srgb",
        ],
    );
    // Central differences 30-10 = 20, 40-20 = 20, clamped ends 20-10 = 10 and 40-30 = 10.
    assert_eq!(edges.to_luma8().into_raw(), [10, 20, 20, 10]);
}

#[test]
fn unsharp_amount_zero_is_the_identity_and_sharpening_overshoots_an_edge() {
    let mut n = noise(11);
    let img: DynamicImage = RgbaImage::from_fn(13, 9, |_, _| {
        let [r, g, b, _] = n();
        Rgba([r, g, b, 255])
    })
    .into();
    assert_eq!(
        convolved(&img, &["--unsharp", "2,0"]).as_bytes(),
        img.as_bytes()
    );
    let step: DynamicImage =
        image::GrayImage::from_fn(16, 1, |x, _| Luma([if x < 8 { 64 } else { 192 }])).into();
    let out = convolved(&step, &["--unsharp", "1,1", "--colorspace", "srgb"]).to_luma8();
    let row = out.into_raw();
    assert!(row[7] < 64 && row[8] > 192, "{row:?}");
    assert_eq!((row[0], row[15]), (64, 192));
}

#[test]
fn premultiplied_alpha_keeps_hidden_colours_out() {
    let mut n = noise(5);
    // Left half opaque red, right half transparent over random greens.
    let img: DynamicImage = RgbaImage::from_fn(24, 8, |x, _| {
        if x < 12 {
            Rgba([255, 0, 0, 255])
        } else {
            Rgba([0, n()[0], 0, 0])
        }
    })
    .into();
    for op in OPERATIONS {
        let out = convolved(&img, op);
        let out = out.as_rgba8().expect("RGBA stays RGBA");
        let tainted = out.pixels().filter(|p| p.0[3] > 0 && p.0[1] > 0).count();
        assert_eq!(tainted, 0, "{op:?}");
        assert_eq!(out.get_pixel(11, 4).0[0], 255, "{op:?}");
    }
    // An opaque RGB image with transparent edges gains alpha.
    let rgb: DynamicImage = RgbImage::from_pixel(9, 9, Rgb([1, 2, 3])).into();
    let out = convolved(&rgb, &["--box", "2", "--edge", "transparent"]);
    let out = out.as_rgba8().expect("alpha added");
    // The corner's 5x5 window holds 3x3 pixels of the image: alpha 9/25 of 255 = 91.8.
    assert_eq!(out.get_pixel(0, 0).0, [1, 2, 3, 92]);
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = Dir::new();
    let input = dir.save("in.png", &RgbImage::new(4, 4).into());
    let cases: [(&[&str], &str); 13] = [
        (
            &["--kernel", "1 2 1; 2 x 2; 1 2 1"],
            "kernel row 2, column 2 (character 10): 'x' is not a number: expected a finite number",
        ),
        (
            &["--kernel", "1 2 1; 2 4"],
            "kernel row 2 has 2 numbers: expected 3, like row 1",
        ),
        (
            &["--kernel", "1 1; 1 1"],
            "kernel is 2x2: expected an odd number of columns and rows",
        ),
        (
            &["--kernel", "0 1 0; 1 -4 1; 0 1 0"],
            "kernel weights sum to 0, so it cannot be normalised",
        ),
        (
            &["--kernel", ""],
            "empty kernel: expected rows of numbers separated by ';'",
        ),
        (
            &["--gaussian", "0"],
            "gaussian sigma 0: expected a number of pixels from 0.2 to 64",
        ),
        (
            &["--gaussian", "-1"],
            "gaussian sigma -1: expected a number of pixels from 0.2 to 64",
        ),
        (
            &["--box", "0"],
            "box radius 0: expected a whole number of pixels from 1 to 4096",
        ),
        (
            &["--box", "-3"],
            "box radius -3: expected a whole number of pixels from 1 to 4096",
        ),
        (
            &["--unsharp", "1.5"],
            "invalid unsharp mask '1.5': expected SIGMA,AMOUNT like 1.5,0.8",
        ),
        (
            &["--unsharp", "1,-2"],
            "unsharp amount -2: expected a finite number of at least 0",
        ),
        (
            &["--box", "1", "--edge", "mirror"],
            "unknown edge mode 'mirror': expected one of clamp, reflect, wrap, transparent",
        ),
        (&["--box", "1", "--gaussian", "1"], "cannot be used with"),
    ];
    for (args, message) in cases {
        assert_fails(&dir, "convolve", &input, args, message);
    }
    assert_eq!(dir.names(), ["in.png"], "no output is written on error");
}
