//! The hard cases of the issue, each asserting a number: exact reproduction, linear-light
//! averages per kernel, determinism, tiling, colour counts, transparency.

use image::{DynamicImage, Rgb, Rgb32FImage, RgbImage, Rgba, RgbaImage};

use super::*;
use crate::color::srgb;

fn opts(method: &str) -> DitherOptions {
    DitherOptions {
        method: Method::from_name(method).unwrap_or_else(|| panic!("{method}")),
        ..DitherOptions::default()
    }
}

fn bw() -> PaletteChoice {
    PaletteChoice::Given(builtin::Builtin::find("bw").unwrap().palette())
}

/// Mean linear light of the output (its palette is black and white here).
fn mean_linear(out: &IndexedImage) -> f64 {
    let rgb = out.to_image().to_rgb8();
    let sum: f64 = rgb
        .pixels()
        .map(|p| srgb::decode_table_u8()[p.0[0] as usize] as f64)
        .sum();
    sum / (rgb.width() * rgb.height()) as f64
}

fn diffusion_methods() -> Vec<&'static str> {
    let mut names: Vec<&str> = ErrorDiffusion::ALL.iter().map(|k| k.1).collect();
    names.push("riemersma");
    names
}

#[test]
fn a_palette_with_every_colour_reproduces_the_image_exactly_with_every_method() {
    let img: DynamicImage = RgbImage::from_fn(37, 23, |x, y| {
        let k = ((x / 3 + y / 2 * 5) % 7) as u8;
        Rgb([k * 36, 255 - k * 30, (k as u32 * 97 % 255) as u8])
    })
    .into();
    let palette = Palette::from_image("img", &img).unwrap();
    assert_eq!(palette.len(), 7);
    for method in Method::names() {
        for serpentine in [false, true] {
            let o = DitherOptions {
                serpentine,
                ..opts(method)
            };
            let (_, out) = dither(&img, &PaletteChoice::Given(palette.clone()), &o).unwrap();
            assert_eq!(
                out.to_image().to_rgb8(),
                img.to_rgb8(),
                "{method} serpentine {serpentine}"
            );
        }
    }
}

#[test]
fn flat_half_linear_grey_averages_half_for_every_diffusion_kernel() {
    let grey: DynamicImage = Rgb32FImage::from_pixel(256, 256, Rgb([0.5; 3])).into();
    for method in diffusion_methods() {
        for serpentine in [false, true] {
            let o = DitherOptions {
                serpentine,
                ..opts(method)
            };
            let mean = mean_linear(&dither(&grey, &bw(), &o).unwrap().1);
            eprintln!("linear 0.5 {method} serpentine={serpentine}: {mean:.5}");
            if method == "atkinson" {
                // The documented exception: a quarter of every error is dropped, and the
                // choice is made in Oklab, where linear 0.5 is nearer white, so the dropped
                // errors are mostly white's negative ones. Measured: 0.616 (+0.116).
                assert!((0.60..0.63).contains(&mean), "{method}: {mean}");
            } else {
                assert!(
                    (mean - 0.5).abs() < 0.005,
                    "{method} serpentine {serpentine}: {mean}"
                );
            }
        }
    }
}

#[test]
fn srgb_128_averages_linear_0_216_in_the_gamma_correct_mode() {
    let field: DynamicImage = RgbImage::from_pixel(256, 256, Rgb([128; 3])).into();
    let want = srgb::decode_table_u8()[128] as f64; // 0.21586
    for method in diffusion_methods() {
        let mean = mean_linear(&dither(&field, &bw(), &opts(method)).unwrap().1);
        eprintln!(
            "sRGB 128 {method}: {mean:.5} (want {want:.5}, deviation {:+.5})",
            mean - want
        );
        if method == "atkinson" {
            // The same exception, measured: 0.268 (+0.052).
            assert!((0.26..0.28).contains(&mean), "{method}: {mean}");
        } else {
            assert!((mean - want).abs() < 0.01 * want, "{method}: {mean}");
        }
    }
    // The naive mode averages the stored values instead: 128/255 of the pixels are white.
    let naive = DitherOptions {
        space: Space {
            colorspace: Colorspace::Srgb,
            distance: Distance::Oklab,
        },
        ..opts("floyd-steinberg")
    };
    let (_, out) = dither(&field, &bw(), &naive).unwrap();
    let white = out.counts()[1] as f64 / 65536.0;
    assert!((white - 128.0 / 255.0).abs() < 0.005, "{white}");
}

#[test]
fn ordered_methods_average_right_are_deterministic_and_tile() {
    let field: DynamicImage = RgbImage::from_pixel(128, 128, Rgb([128; 3])).into();
    let want = srgb::decode_table_u8()[128] as f64;
    for (method, period) in [
        ("bayer2", 2),
        ("bayer4", 4),
        ("bayer8", 8),
        ("bayer16", 16),
        ("blue-noise", 64),
        ("halftone4", 4),
        ("halftone6", 6),
        ("halftone8", 8),
    ] {
        let (_, a) = dither(&field, &bw(), &opts(method)).unwrap();
        let (_, b) = dither(&field, &bw(), &opts(method)).unwrap();
        assert_eq!(a, b, "{method}");
        let idx = a.indices();
        let at = |x: usize, y: usize| idx[y * 128 + x];
        for y in 0..128 {
            for x in 0..128 {
                if x + period < 128 {
                    assert_eq!(at(x, y), at(x + period, y), "{method} ({x}, {y})");
                }
                if y + period < 128 {
                    assert_eq!(at(x, y), at(x, y + period), "{method} ({x}, {y})");
                }
            }
        }
        let mean = mean_linear(&a);
        // Cells of the tile quantise the share: within half a level of the tile.
        let levels = (period * period) as f64;
        assert!(
            (mean - want).abs() <= 0.5 / levels + 1e-3,
            "{method}: {mean} vs {want}"
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_bytes() {
    let img: DynamicImage =
        RgbImage::from_fn(64, 64, |x, y| Rgb([x as u8 * 4, y as u8 * 4, 100])).into();
    let choice = PaletteChoice::Given(builtin::Builtin::find("pico8").unwrap().palette());
    let run = |seed| {
        let o = DitherOptions {
            seed,
            ..opts("random")
        };
        dither(&img, &choice, &o)
            .unwrap()
            .1
            .encode(IndexedFormat::Png)
            .unwrap()
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7), run(8));
}

#[test]
fn a_one_colour_palette_gives_a_one_colour_image() {
    let img: DynamicImage =
        RgbImage::from_fn(40, 30, |x, y| Rgb([x as u8 * 6, y as u8 * 8, 77])).into();
    let choice = PaletteChoice::Given(Palette::new("one", vec![[10, 200, 30]]).unwrap());
    for method in Method::names() {
        let (_, out) = dither(&img, &choice, &opts(method)).unwrap();
        assert!(
            out.to_image()
                .to_rgb8()
                .pixels()
                .all(|p| p.0 == [10, 200, 30]),
            "{method}"
        );
    }
}

#[test]
fn generated_palettes_never_exceed_n_colours_in_the_output() {
    let img: DynamicImage = RgbImage::from_fn(64, 48, |x, y| {
        Rgb([x as u8 * 4, y as u8 * 5, (x * y) as u8])
    })
    .into();
    for n in [2, 3, 5, 16, 100] {
        for quantizer in [Quantizer::MedianCut, Quantizer::KMeans] {
            let (palette, out) = dither(
                &img,
                &PaletteChoice::Generate {
                    colors: n,
                    quantizer,
                },
                &DitherOptions::default(),
            )
            .unwrap();
            let mut distinct: Vec<[u8; 3]> =
                out.to_image().to_rgb8().pixels().map(|p| p.0).collect();
            distinct.sort();
            distinct.dedup();
            assert!(
                palette.len() <= n && distinct.len() <= n,
                "{n}: {} {}",
                palette.len(),
                distinct.len()
            );
        }
    }
    assert!(
        dither(
            &img,
            &PaletteChoice::Generate {
                colors: 1,
                quantizer: Quantizer::KMeans
            },
            &DitherOptions::default()
        )
        .is_err()
    );
}

#[test]
fn transparent_pixels_take_entry_zero_and_count_as_a_colour() {
    let img: DynamicImage = RgbaImage::from_fn(32, 32, |x, y| {
        if x < 8 {
            Rgba([255, 0, 0, 0])
        } else {
            Rgba([(x * 8) as u8, (y * 8) as u8, 50, 255])
        }
    })
    .into();
    let (palette, out) = dither(
        &img,
        &PaletteChoice::Generate {
            colors: 4,
            quantizer: Quantizer::KMeans,
        },
        &DitherOptions::default(),
    )
    .unwrap();
    assert_eq!(palette.len(), 3);
    assert_eq!(out.palette().len(), 4);
    assert_eq!(out.palette()[0], [0; 4]);
    assert_eq!(out.counts()[0], 8 * 32);
    for (i, &k) in out.indices().iter().enumerate() {
        assert_eq!(k == 0, i % 32 < 8);
    }
}

#[test]
fn strength_zero_is_nearest_colour_for_diffusion() {
    let img: DynamicImage = RgbImage::from_fn(50, 20, |x, _| Rgb([x as u8 * 5; 3])).into();
    let choice = PaletteChoice::Given(builtin::Builtin::find("gray4").unwrap().palette());
    let none = dither(&img, &choice, &opts("none")).unwrap().1;
    let zero = DitherOptions {
        strength: 0.0,
        ..opts("floyd-steinberg")
    };
    assert_eq!(dither(&img, &choice, &zero).unwrap().1, none);
    let bad = DitherOptions {
        strength: 1.5,
        ..opts("floyd-steinberg")
    };
    assert_eq!(
        dither(&img, &choice, &bad).unwrap_err().to_string(),
        "--strength 1.5: expected a number from 0 to 1"
    );
}

#[test]
fn every_method_name_resolves() {
    let names = Method::names();
    assert_eq!(names.len(), 21);
    for name in names {
        assert!(Method::from_name(name).is_some(), "{name}");
    }
    assert!(Method::from_name("bayer3").is_none());
    assert!(Method::from_name("halftone5").is_none());
}
