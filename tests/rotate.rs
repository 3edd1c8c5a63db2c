//! `toolkit rotate` through the binary: exact quarter turns, round trips, constants and
//! transparency inside and outside the covered area, backgrounds, frames and clear errors.

use image::{
    DynamicImage, GrayAlphaImage, ImageBuffer, Luma, LumaA, Rgb, RgbImage, Rgba, RgbaImage,
};
use toolkit::metrics::psnr;
use toolkit::pattern::{self, Pattern, PatternOptions};

use crate::util::{Dir, assert_fails, noise, run_on, stderr_of, toolkit};

/// Run `toolkit rotate IN out.png ARGS` on `img` and return the output image.
fn rotated(img: &DynamicImage, args: &[&str]) -> DynamicImage {
    run_on("rotate", img, args)
}

/// Where output pixel `(x, y)`'s centre falls in a `src` image turned by `degrees` into `dst`:
/// the inverse rotation about the centres, in continuous coordinates.
fn source_point(src: (u32, u32), dst: (u32, u32), degrees: f64, (x, y): (u32, u32)) -> (f64, f64) {
    let (sin, cos) = degrees.to_radians().sin_cos();
    let dx = f64::from(x) + 0.5 - f64::from(dst.0) / 2.0;
    let dy = f64::from(y) + 0.5 - f64::from(dst.1) / 2.0;
    (
        f64::from(src.0) / 2.0 + dx * cos - dy * sin,
        f64::from(src.1) / 2.0 + dx * sin + dy * cos,
    )
}

/// Whether a point lies at least `margin` pixels inside a `w`×`h` rectangle.
fn inside((x, y): (f64, f64), (w, h): (u32, u32), margin: f64) -> bool {
    x >= margin && y >= margin && x <= f64::from(w) - margin && y <= f64::from(h) - margin
}

#[test]
fn four_quarter_turns_are_the_identity_bit_for_bit_in_every_layout() {
    let mut n = noise(7);
    let layouts: [DynamicImage; 4] = [
        RgbImage::from_fn(5, 3, |_, _| Rgb(n()[..3].try_into().unwrap())).into(),
        DynamicImage::ImageRgba16(ImageBuffer::from_fn(4, 7, |_, _| {
            let [a, b, c, d] = n();
            Rgba([
                u16::from_le_bytes([a, b]),
                u16::from_le_bytes([c, d]),
                7,
                40000,
            ])
        })),
        GrayAlphaImage::from_fn(6, 2, |_, _| LumaA([n()[0], n()[1]])).into(),
        DynamicImage::ImageLuma16(ImageBuffer::from_fn(3, 3, |_, _| {
            Luma([u16::from_le_bytes([n()[0], n()[1]])])
        })),
    ];
    for img in &layouts {
        for angle in ["90", "-90", "450"] {
            let mut out = img.clone();
            for _ in 0..4 {
                out = rotated(&out, &["--degrees", angle]);
            }
            assert_eq!(out.color(), img.color(), "{angle}");
            assert_eq!(out.as_bytes(), img.as_bytes(), "{angle}");
        }
    }
    // Counter-clockwise: the top-right pixel of the 5x3 image comes to the top left of the 3x5.
    let rgb = &layouts[0];
    let once = rotated(rgb, &["--degrees", "90"]);
    assert_eq!((once.width(), once.height()), (3, 5));
    assert_eq!(
        once.to_rgb8().get_pixel(0, 0),
        rgb.to_rgb8().get_pixel(4, 0)
    );
    assert_eq!(
        rotated(rgb, &["--degrees", "450"]).as_bytes(),
        once.as_bytes()
    );
    // Cropped into the 5x3 frame: the 3x5 turn sits at x = 1, the frame's black columns 0 and 4.
    let cropped = rotated(rgb, &["--degrees", "90", "--crop"]).to_rgb8();
    assert_eq!((cropped.width(), cropped.height()), (5, 3));
    assert_eq!(cropped.get_pixel(0, 1).0, [0; 3]);
    assert_eq!(cropped.get_pixel(4, 2).0, [0; 3]);
    assert_eq!(cropped.get_pixel(1, 0), once.to_rgb8().get_pixel(0, 1));
}

#[test]
fn seven_turns_of_360_7_degrees_come_back_within_the_stated_psnr() {
    // A zone plate, compared where its local frequency is at most 0.25 cycles per pixel (radius
    // 64 of 256): the central 90x90 square, which the cropped frame keeps covered throughout.
    let zone = pattern::render(
        Pattern::ZonePlate,
        PatternOptions {
            width: 256,
            height: 256,
            supersample: 4,
            ..Default::default()
        },
    )
    .unwrap();
    let centre = |img: &DynamicImage| img.crop_imm(83, 83, 90, 90);
    // Measured: catmull-rom 29.45 dB, lanczos3 28.44, lanczos4 36.21; triangle 17.19.
    for (filter, at_least) in [
        ("catmull-rom", 29.0),
        ("lanczos3", 28.0),
        ("lanczos4", 36.0),
        ("triangle", 17.0),
    ] {
        let mut img = zone.clone();
        for _ in 0..7 {
            let step = (360.0f64 / 7.0).to_string();
            img = rotated(&img, &["--degrees", &step, "--crop", "--filter", filter]);
        }
        let db = psnr(&centre(&zone), &centre(&img)).unwrap();
        assert!(db >= at_least, "{filter}: {db:.2} dB");
    }
}

#[test]
fn a_constant_image_stays_exactly_constant_inside_the_covered_area_for_every_filter() {
    let rgb: DynamicImage = RgbImage::from_pixel(40, 30, Rgb([200, 17, 99])).into();
    let deep = DynamicImage::ImageRgb16(ImageBuffer::from_pixel(40, 30, Rgb([65535, 1, 30000])));
    let filters = [
        "nearest",
        "box",
        "triangle",
        "hermite",
        "bspline",
        "mitchell",
        "catmull-rom",
        "lanczos2",
        "lanczos3",
        "lanczos4",
        "gaussian:1",
    ];
    for filter in filters {
        for (img, colour) in [(&rgb, [200u16, 17, 99]), (&deep, [65535, 1, 30000])] {
            let out = rotated(img, &["--degrees", "30", "--filter", filter]).to_rgb16();
            // 40 cos 30° + 30 sin 30° = 49.6 and 40 sin 30° + 30 cos 30° = 46.0: even 50 and 46.
            assert_eq!((out.width(), out.height()), (50, 46));
            let scale = if img.color() == rgb.color() { 257 } else { 1 };
            let mut covered = 0;
            for (x, y, px) in out.enumerate_pixels() {
                let p = source_point((40, 30), (50, 46), 30.0, (x, y));
                if inside(p, (40, 30), 5.0) {
                    assert_eq!(px.0, colour.map(|c| c * scale), "{filter} ({x}, {y})");
                    covered += 1;
                } else if !inside(p, (40, 30), -5.0) {
                    assert_eq!(px.0, [0; 3], "{filter} background ({x}, {y})");
                }
            }
            // The pixels whose source point lies 5 pixels inside, counted once.
            assert_eq!(covered, 600, "{filter}");
        }
    }
}

#[test]
fn transparent_regions_stay_transparent_whatever_colour_they_hide() {
    let mut n = noise(99);
    // Left half opaque orange; right half alpha 0 over random colours.
    let img: DynamicImage = RgbaImage::from_fn(40, 40, |x, _| {
        let [r, g, b, _] = n();
        if x < 20 {
            Rgba([250, 120, 0, 255])
        } else {
            Rgba([r, g, b, 0])
        }
    })
    .into();
    for filter in ["catmull-rom", "lanczos3"] {
        let out = rotated(&img, &["--degrees", "30", "--filter", filter]);
        let out = out.as_rgba8().expect("RGBA stays RGBA");
        let mut clear = 0;
        for (x, y, px) in out.enumerate_pixels() {
            let (sx, sy) = source_point((40, 40), out.dimensions(), 30.0, (x, y));
            let in_clear_half = sx >= 25.0 && inside((sx, sy), (40, 40), -100.0);
            if in_clear_half || !inside((sx, sy), (40, 40), -5.0) {
                assert_eq!(px.0, [0; 4], "{filter} ({x}, {y})");
                clear += 1;
            }
        }
        assert_eq!(clear, 1725, "{filter}");
    }
    let empty: DynamicImage = RgbaImage::from_fn(16, 9, |_, _| {
        let [r, g, b, _] = n();
        Rgba([r, g, b, 0])
    })
    .into();
    let out = rotated(&empty, &["--degrees", "-17.5"]).into_rgba8();
    assert_eq!(out.pixels().filter(|p| p.0 != [0; 4]).count(), 0);
}

#[test]
fn backgrounds_fill_the_uncovered_area_in_the_layout_they_need() {
    let grey: DynamicImage = image::GrayImage::from_pixel(20, 10, Luma([90])).into();
    let rgb: DynamicImage = RgbImage::from_pixel(20, 10, Rgb([10, 20, 30])).into();
    // Default for an opaque image: black, no alpha added.
    let out = rotated(&rgb, &["--degrees", "45"]);
    assert_eq!(out.color(), image::ColorType::Rgb8);
    assert_eq!(out.to_rgb8().get_pixel(0, 0).0, [0; 3]);
    // Transparent: alpha added, the corner clear, the centre opaque.
    let out = rotated(&rgb, &["--degrees", "45", "--background", "transparent"]);
    let out = out.as_rgba8().expect("alpha for a transparent background");
    assert_eq!(out.get_pixel(0, 0).0, [0; 4]);
    assert_eq!(out.get_pixel(11, 11).0, [10, 20, 30, 255]);
    // A translucent colour stays as given where nothing covers it.
    let out = rotated(&rgb, &["--degrees", "45", "--background", "#ff000080"]);
    assert_eq!(out.to_rgba8().get_pixel(0, 0).0, [255, 0, 0, 128]);
    // A coloured background makes a grey image RGB; a grey one keeps it grey.
    let out = rotated(&grey, &["--degrees", "45", "--background", "#00ff00"]);
    assert_eq!(out.color(), image::ColorType::Rgb8);
    assert_eq!(out.to_rgb8().get_pixel(0, 0).0, [0, 255, 0]);
    assert_eq!(out.to_rgb8().get_pixel(11, 11).0, [90; 3]);
    let out = rotated(&grey, &["--degrees", "45", "--background", "#404040"]);
    assert_eq!(out.color(), image::ColorType::L8);
    assert_eq!(out.to_luma8().get_pixel(0, 0).0, [64]);
    // 20x10 at 45°: 21.2 by 21.2, up to the even 22 and 22; --crop keeps 20x10.
    assert_eq!((out.width(), out.height()), (22, 22));
    let cropped = rotated(&grey, &["--degrees", "45", "--crop"]);
    assert_eq!((cropped.width(), cropped.height()), (20, 10));
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = Dir::new();
    let input = dir.save("in.png", &RgbImage::new(4, 4).into());
    let cases: [(&[&str], &str); 8] = [
        (
            &["--degrees", "NaN"],
            "angle NaN: expected a finite number of degrees",
        ),
        (
            &["--degrees", "inf"],
            "angle inf: expected a finite number of degrees",
        ),
        (
            &["--degrees", "30", "--filter", "bicubic"],
            "unknown filter 'bicubic': expected one of nearest, box",
        ),
        (
            &["--degrees", "30", "--filter", "gaussian:3"],
            "filter gaussian:3 reaches 12 pixels: rotate takes filters that reach at most 4",
        ),
        (
            &["--degrees", "30", "--background", "white"],
            "invalid background 'white': expected 'transparent' or a colour #rrggbb or #rrggbbaa",
        ),
        (
            &["--degrees", "30", "--expand", "--crop"],
            "the argument '--expand' cannot be used with '--crop'",
        ),
        (&["--degrees", "x"], "invalid value 'x' for '--degrees <A>'"),
        (&[], "the following required arguments were not provided"),
    ];
    for (args, message) in cases {
        assert_fails(&dir, "rotate", &input, args, message);
    }
    let strip = dir.save("strip.png", &RgbImage::new(3000, 1).into());
    let out = toolkit(&dir)
        .args([
            "rotate",
            &strip,
            "out.png",
            "--degrees",
            "45",
            "--max-pixels",
            "1000000",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out)
            .contains("rotated image would be 2124x2123 pixels, over the limit of 1000000"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(
        dir.names(),
        ["in.png", "strip.png"],
        "no output is written on error"
    );
}
