//! `resize` on the hard cases, with the numbers worked out by hand or by an independent f64
//! computation: constancy, exact averages, impulse responses, extremes, alpha, both pass orders.

use image::imageops::FilterType;
use image::{GrayImage, ImageBuffer, Luma, Rgb, Rgb32FImage, RgbImage, Rgba, RgbaImage};

type Rgba16Image = ImageBuffer<Rgba<u16>, Vec<u16>>;

use super::*;
use crate::color::srgb;
use crate::resample::weights::RawTaps;

fn opts(width: u32, height: u32, filter: Filter) -> ResizeOptions {
    ResizeOptions {
        filter: Some(filter),
        ..ResizeOptions::new(width, height)
    }
}

/// A seeded pseudo-random RGBA image.
fn noise(width: u32, height: u32, seed: u64) -> RgbaImage {
    let mut state = seed | 1;
    RgbaImage::from_fn(width, height, |_, _| {
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 24) as u8
        };
        Rgba([next(), next(), next(), next()])
    })
}

const SIZES: [(u32, u32); 7] = [(1, 1), (5, 3), (26, 14), (40, 3), (2, 20), (13, 20), (3, 7)];

#[test]
fn a_constant_image_stays_exactly_constant_for_every_filter_size_edge_and_layout() {
    let images: [DynamicImage; 4] = [
        RgbImage::from_pixel(13, 7, Rgb([200, 37, 5])).into(),
        RgbaImage::from_pixel(13, 7, Rgba([9, 250, 128, 77])).into(),
        GrayImage::from_pixel(13, 7, Luma([1])).into(),
        Rgba16Image::from_pixel(13, 7, Rgba([12345, 1, 65535, 40000])).into(),
    ];
    let mut cases = 0;
    for img in &images {
        for filter in Filter::ALL {
            for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap] {
                for colorspace in [Colorspace::Linear, Colorspace::Srgb] {
                    for (w, h) in SIZES {
                        let o = ResizeOptions {
                            edge,
                            colorspace,
                            ..opts(w, h, filter)
                        };
                        let out = resize(img, &o).unwrap();
                        // The same constant at the new size (image's own nearest-neighbour copy).
                        let want = img.resize_exact(w, h, FilterType::Nearest);
                        assert_eq!(out, want, "{filter} {edge} {colorspace:?} {w}x{h}");
                        cases += 1;
                    }
                }
            }
        }
    }
    assert_eq!(cases, 4 * 11 * 3 * 2 * 7);
}

#[test]
fn a_transparent_edge_keeps_the_colour_and_fades_alpha_at_the_border() {
    let img: DynamicImage = RgbImage::from_pixel(40, 40, Rgb([200, 37, 5])).into();
    for filter in Filter::ALL {
        let o = ResizeOptions {
            edge: Edge::Transparent,
            ..opts(10, 10, filter)
        };
        let out = resize(&img, &o).unwrap();
        let out = out.as_rgba8().expect("an RGB image gains alpha");
        for p in out.pixels() {
            assert_eq!(p.0[..3], [200, 37, 5], "{filter}");
        }
        // The centre reads only inside the image (Lanczos 4 at 4x reaches 16 pixels); a corner
        // loses the weight beyond two edges (every kernel but nearest and box reaches out).
        assert_eq!(out.get_pixel(5, 5).0[3], 255, "{filter}");
        let reaches_out = !matches!(filter, Filter::Nearest | Filter::Box);
        assert_eq!(out.get_pixel(0, 0).0[3] < 255, reaches_out, "{filter}");
    }
}

#[test]
fn a_2x_box_shrink_of_a_checkerboard_is_half_the_light() {
    let board = |w, h| RgbImage::from_fn(w, h, |x, y| Rgb([255 * ((x + y) % 2) as u8; 3]));
    let img: DynamicImage = board(8, 6).into();
    let linear = resize(&img, &opts(4, 3, Filter::Box)).unwrap();
    assert!(linear.as_rgb8().unwrap().pixels().all(|p| p.0 == [188; 3]));
    let encoded = ResizeOptions {
        colorspace: Colorspace::Srgb,
        ..opts(4, 3, Filter::Box)
    };
    let srgb_out = resize(&img, &encoded).unwrap();
    assert!(
        srgb_out
            .as_rgb8()
            .unwrap()
            .pixels()
            .all(|p| p.0 == [128; 3])
    );
    // In float, exactly 0.5: two weights of exactly 0.5 times 0 and 1.
    let float: DynamicImage =
        Rgb32FImage::from_fn(8, 6, |x, y| Rgb([((x + y) % 2) as f32; 3])).into();
    let out = resize(&float, &opts(4, 3, Filter::Box)).unwrap();
    assert!(out.as_rgb32f().unwrap().pixels().all(|p| p.0 == [0.5; 3]));
    // 16 bits: round(encode(0.5) · 65535) = round(48191.6) = 48192.
    let wide: DynamicImage = img.to_rgb16().into();
    let out = resize(&wide, &opts(4, 3, Filter::Box)).unwrap();
    assert!(out.as_rgb16().unwrap().pixels().all(|p| p.0 == [48192; 3]));
}

#[test]
fn the_impulse_response_of_an_enlargement_is_the_filter_curve() {
    // One bright pixel at x = 4 of 9, enlarged 8x: output o is centred at (o + 0.5) / 8 in the
    // source, so its value is the normalised weight of pixel 4 there.
    let impulse: DynamicImage =
        Rgb32FImage::from_fn(9, 1, |x, _| Rgb([f32::from(u8::from(x == 4)); 3])).into();
    for filter in Filter::ALL {
        let out = resize(&impulse, &opts(72, 1, filter)).unwrap();
        let out = out.as_rgb32f().unwrap();
        for o in 16..56 {
            let c = (f64::from(o) + 0.5) / 8.0;
            let taps: Vec<(i64, f64)> = RawTaps::new(filter, c, 1.0).collect();
            let total: f64 = taps.iter().map(|t| t.1).sum();
            let curve = if filter.is_point_sampling() {
                f64::from(u8::from(c.floor() == 4.0))
            } else {
                filter.eval(4.5 - c)
            };
            let got = f64::from(out.get_pixel(o, 0).0[0]);
            assert!((got - curve / total).abs() < 1e-6, "{filter} {o}: {got}");
            // The cubics, box and tent sum to 1 over the taps: the response is the curve itself.
            if !matches!(
                filter,
                Filter::Lanczos2 | Filter::Lanczos3 | Filter::Lanczos4 | Filter::Gaussian(_)
            ) {
                assert!((got - curve).abs() < 1e-6, "{filter} {o}: {got} vs {curve}");
            }
        }
    }
}

#[test]
fn the_same_size_is_the_identity_for_every_filter() {
    let img: DynamicImage = noise(17, 11, 7).into();
    for filter in Filter::ALL {
        for edge in [Edge::Clamp, Edge::Wrap] {
            let o = ResizeOptions {
                edge,
                ..opts(17, 11, filter)
            };
            assert_eq!(resize(&img, &o).unwrap(), img, "{filter}");
        }
    }
    let one: DynamicImage = RgbImage::from_pixel(1, 1, Rgb([1, 2, 3])).into();
    assert_eq!(resize(&one, &ResizeOptions::new(1, 1)).unwrap(), one);
}

#[test]
fn extreme_factors_give_finite_correct_values() {
    // 10000x1 → 1x1 with a box on the encoded values: the mean of a ramp 0..=255, 127.49.
    let ramp: DynamicImage =
        GrayImage::from_fn(10000, 1, |x, _| Luma([(x * 256 / 10000) as u8])).into();
    let encoded = ResizeOptions {
        colorspace: Colorspace::Srgb,
        ..opts(1, 1, Filter::Box)
    };
    let mean: f64 = (0..10000u32)
        .map(|x| f64::from(x * 256 / 10000))
        .sum::<f64>()
        / 1e4;
    let out = resize(&ramp, &encoded).unwrap();
    assert_eq!((mean * 100.0).round(), 12749.0);
    assert_eq!(out.as_luma8().unwrap().get_pixel(0, 0).0, [127]);
    // The default (Lanczos 3 stretched 10000x, 60001 taps, clamped edges) against an f64 sum.
    let out = resize(&ramp, &ResizeOptions::new(1, 1)).unwrap();
    let (mut sum, mut total) = (0.0, 0.0);
    for (i, w) in RawTaps::new(Filter::Lanczos3, 5000.0, 10000.0) {
        let x = Edge::Clamp.map(i, 10000).unwrap() as u32;
        sum += w * f64::from(srgb::decode_table_u8()[(x * 256 / 10000) as usize]);
        total += w;
    }
    let want = (srgb::encode((sum / total) as f32) * 255.0).round();
    assert_eq!(
        f32::from(out.as_luma8().unwrap().get_pixel(0, 0).0[0]),
        want
    );
    // Above the plain mean (127): the clamped edges carry the kernel's tails beyond the image,
    // and the white end weighs more in linear light.
    assert_eq!(want, 155.0);
    // 1x1 → 10000x1 and back to 1x1: the pixel, for every filter.
    let dot: DynamicImage = RgbImage::from_pixel(1, 1, Rgb([7, 130, 255])).into();
    for filter in Filter::ALL {
        let wide = resize(&dot, &opts(10000, 1, filter)).unwrap();
        assert!(
            wide.as_rgb8()
                .unwrap()
                .pixels()
                .all(|p| p.0 == [7, 130, 255]),
            "{filter}"
        );
        let back = resize(&wide, &opts(1, 1, filter)).unwrap();
        assert_eq!(back, dot, "{filter}");
    }
}

#[test]
fn transparent_pixels_never_bleed_colour() {
    // Left half transparent red (the colour a careless resizer smears), right half opaque blue.
    let img: DynamicImage = RgbaImage::from_fn(32, 32, |x, _| {
        if x < 16 {
            Rgba([255, 0, 0, 0])
        } else {
            Rgba([0, 0, 255, 255])
        }
    })
    .into();
    for filter in Filter::ALL {
        let out = resize(&img, &opts(16, 16, filter)).unwrap();
        let out = out.as_rgba8().unwrap();
        for (x, _, p) in out.enumerate_pixels() {
            let [r, g, b, a] = p.0;
            assert_eq!((r, g), (0, 0), "{filter} {x}");
            assert_eq!(b, if a == 0 { 0 } else { 255 }, "{filter} {x}");
            // Lanczos 3 at 2x reaches 6 source pixels: outputs 0..=4 read only transparency.
            if x <= 4 {
                assert_eq!(p.0, [0; 4], "{filter} {x}");
            }
        }
    }
    // A 2x box over transparent red and opaque blue pixels: half-covered pure blue.
    let mixed: DynamicImage = RgbaImage::from_fn(4, 4, |x, y| {
        if (x + y) % 2 == 0 {
            Rgba([255, 0, 0, 0])
        } else {
            Rgba([0, 0, 255, 255])
        }
    })
    .into();
    let out = resize(&mixed, &opts(2, 2, Filter::Box)).unwrap();
    assert!(
        out.as_rgba8()
            .unwrap()
            .pixels()
            .all(|p| p.0 == [0, 0, 255, 128])
    );
}

#[test]
fn both_pass_orders_agree() {
    let img: DynamicImage = noise(37, 29, 3).into();
    let mut differ = 0;
    for (w, h) in [(10, 70), (70, 10), (13, 13), (50, 50)] {
        for filter in [Filter::Lanczos3, Filter::Mitchell, Filter::Box] {
            let (img, plan) = prepare(&img, &opts(w, h, filter)).unwrap();
            let Passes::Both(x, y, _) = plan.unwrap().passes else {
                panic!("both axes change");
            };
            let outputs: Vec<Vec<u8>> = [Order::HorizontalFirst, Order::VerticalFirst]
                .into_iter()
                .map(|order| {
                    let plan = Plan {
                        passes: Passes::Both(x.clone(), y.clone(), order),
                        width: w,
                        height: h,
                        colorspace: Colorspace::Linear,
                        precision: Precision::Float,
                    };
                    execute(&img, &plan).into_bytes()
                })
                .collect();
            for (a, b) in outputs[0].iter().zip(&outputs[1]) {
                assert!(a.abs_diff(*b) <= 1, "{filter} {w}x{h}");
                differ += usize::from(a != b);
            }
        }
    }
    // The orders round differently in f32, so a sample now and then lands one level apart.
    assert!(differ < 200, "{differ} of 132000 samples differ");
}

#[test]
fn the_cheaper_order_is_chosen() {
    let order = |sw, sh, dw, dh| {
        let x = AxisWeights::new(Filter::Lanczos3, Edge::Clamp, sw, dw);
        let y = AxisWeights::new(Filter::Lanczos3, Edge::Clamp, sh, dh);
        Order::cheaper(&x, &y)
    };
    assert_eq!(order(4096, 4096, 1024, 1024), Order::HorizontalFirst);
    assert_eq!(order(1024, 1024, 4096, 4096), Order::HorizontalFirst);
    assert_eq!(order(100, 4000, 400, 1000), Order::VerticalFirst);
}

#[test]
fn a_cover_crop_samples_the_window_directly() {
    // A box at scale 1 over the window [1, 3) of 4 columns reads columns 1 and 2 exactly.
    let img: DynamicImage = RgbImage::from_fn(4, 2, |x, y| Rgb([x as u8 * 50, y as u8, 9])).into();
    let o = ResizeOptions {
        source: Some(Region {
            x: 1.0,
            y: 0.0,
            width: 2.0,
            height: 2.0,
        }),
        ..opts(2, 2, Filter::Box)
    };
    let out = resize(&img, &o).unwrap().into_rgb8();
    let cols: Vec<[u8; 3]> = out.pixels().map(|p| p.0).collect();
    assert_eq!(cols, [[50, 0, 9], [100, 0, 9], [50, 1, 9], [100, 1, 9]]);
}

#[test]
fn bad_requests_are_errors_that_say_what_was_expected() {
    let img: DynamicImage = RgbImage::new(4, 3).into();
    let err = resize(&img, &ResizeOptions::new(0, 5)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "output size 0x5: expected at least 1x1 pixels"
    );
    let o = ResizeOptions {
        source: Some(Region {
            x: 1.0,
            y: 0.0,
            width: 4.0,
            height: 3.0,
        }),
        ..ResizeOptions::new(2, 2)
    };
    assert_eq!(
        resize(&img, &o).unwrap_err().to_string(),
        "source region 4x3 at (1, 0) is not inside the 4x3 image: expected a non-empty \
         rectangle within it"
    );
}

#[test]
fn fixed_point_stays_within_one_level_of_f32() {
    let rgb: DynamicImage = DynamicImage::ImageRgba8(noise(203, 171, 11))
        .to_rgb8()
        .into();
    let grey: DynamicImage = rgb.to_luma8().into();
    let (mut samples, mut differ) = (0usize, 0usize);
    for img in [&rgb, &grey] {
        for colorspace in [Colorspace::Linear, Colorspace::Srgb] {
            for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap] {
                for filter in [Filter::Lanczos3, Filter::CatmullRom, Filter::Box] {
                    // Shrinking 4x, enlarging 2x (f32 both ways), mixed axes, one axis only.
                    for (w, h) in [(51, 43), (406, 342), (60, 400), (203, 50), (77, 171)] {
                        let at = |precision| {
                            let o = ResizeOptions {
                                edge,
                                colorspace,
                                precision,
                                ..opts(w, h, filter)
                            };
                            resize(img, &o).unwrap().into_bytes()
                        };
                        let (fixed, float) = (at(Precision::Fixed), at(Precision::Float));
                        for (a, b) in fixed.iter().zip(&float) {
                            assert!(
                                a.abs_diff(*b) <= 1,
                                "{filter} {edge} {colorspace:?} {w}x{h}"
                            );
                            differ += usize::from(a != b);
                        }
                        samples += fixed.len();
                    }
                }
            }
        }
    }
    // One level apart where the exact value is within rounding noise of a half level.
    assert!(
        differ * 100 < samples,
        "{differ} of {samples} samples differ"
    );
}

#[test]
fn fixed_point_is_used_only_where_it_is_within_a_level() {
    let axis = |src, dst| AxisWeights::new(Filter::Lanczos3, Edge::Clamp, src, dst);
    assert!(fixed::suits(&Passes::Both(
        axis(4096, 1024),
        axis(4096, 1024),
        Order::HorizontalFirst
    )));
    assert!(fixed::suits(&Passes::Vertical(axis(1000, 100))));
    assert!(!fixed::suits(&Passes::Horizontal(axis(10000, 1))));
    assert!(!fixed::suits(&Passes::Horizontal(axis(100, 101))));
    assert!(!fixed::suits(&Passes::Both(
        axis(100, 100),
        axis(2000, 100),
        Order::VerticalFirst
    )));
}
