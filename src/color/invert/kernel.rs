//! Running the inversion over a whole image: dispatch on the pixel layout, the fused 8-bit kernel,
//! grey images through a table, and the parallel split into bands of rows.

use image::DynamicImage;
use multiversion::multiversion;
use rayon::prelude::*;

use super::pixel::{self, Flags};
use super::plan::{ClampMode, ClampStats, InvertError, InvertOptions, Plan, Quantize, UNIT};

/// Pixels per parallel work item: big enough to amortise scheduling, small enough to balance.
const BAND_PIXELS: usize = 1 << 16;

/// Invert `img` in place and report how many pixels were clamped.
///
/// 8- and 16-bit images are quantised (see [`Quantize`]), float images keep their precision.
/// Alpha is never touched. A grey image stays grey (every mode maps greys to greys: the chroma of
/// a grey is zero, checked per level); should a mode ever map some grey to a colour, the image is
/// promoted to RGB rather than silently losing that colour.
pub fn invert_image(
    img: &mut DynamicImage,
    options: &InvertOptions,
) -> Result<ClampStats, InvertError> {
    Ok(invert_with_plan(img, &Plan::new(*options)?))
}

fn invert_with_plan(img: &mut DynamicImage, plan: &Plan) -> ClampStats {
    let width = img.width() as usize;
    match img {
        DynamicImage::ImageRgb8(b) => rgb_u8::<3>(b, width, plan),
        DynamicImage::ImageRgba8(b) => rgb_u8::<4>(b, width, plan),
        DynamicImage::ImageRgb16(b) => rgb_levels::<u16, 3>(b, width, &pixel_fn(plan, 65535)),
        DynamicImage::ImageRgba16(b) => rgb_levels::<u16, 4>(b, width, &pixel_fn(plan, 65535)),
        DynamicImage::ImageRgb32F(b) => rgb_float::<3>(b, width, plan),
        DynamicImage::ImageRgba32F(b) => rgb_float::<4>(b, width, plan),
        DynamicImage::ImageLuma8(_)
        | DynamicImage::ImageLumaA8(_)
        | DynamicImage::ImageLuma16(_)
        | DynamicImage::ImageLumaA16(_) => grey(img, width, plan),
        other => {
            // A layout added to `image` after this was written: go through float RGBA.
            *other = DynamicImage::ImageRgba32F(other.to_rgba32f());
            invert_with_plan(other, plan)
        }
    }
}

/// Integer samples as levels.
trait Sample: Copy + Send + Sync {
    fn level(self) -> u32;
    fn from_level(v: u32) -> Self;
}

impl Sample for u8 {
    fn level(self) -> u32 {
        u32::from(self)
    }
    fn from_level(v: u32) -> Self {
        v as u8
    }
}

impl Sample for u16 {
    fn level(self) -> u32 {
        u32::from(self)
    }
    fn from_level(v: u32) -> Self {
        v as u16
    }
}

/// The per-pixel reference function for integer samples of full scale `max`.
fn pixel_fn(plan: &Plan, max: u32) -> impl Fn([u32; 3]) -> ([u32; 3], Flags) + Sync + '_ {
    let bias = plan.bias_int(i64::from(max));
    let c_input = match plan.options.quantize {
        Quantize::Truncate => pixel::c_input_table(max),
        Quantize::Round => Vec::new(),
    };
    move |x| match plan.options.quantize {
        Quantize::Round => pixel::exact(plan, &bias, i64::from(max), x),
        Quantize::Truncate => pixel::c_compatible(plan, &c_input, max, x),
    }
}

/// Split `buf` (rows of `width` pixels of `n` samples) into bands and merge their statistics.
fn bands<T: Send>(
    buf: &mut [T],
    width: usize,
    n: usize,
    work: impl Fn(&mut [T]) -> ClampStats + Sync + Send,
) -> ClampStats {
    let rows = BAND_PIXELS.div_ceil(width).max(1);
    buf.par_chunks_mut(rows * width * n)
        .map(work)
        .reduce(ClampStats::default, ClampStats::merge)
}

fn rgb_levels<T: Sample, const N: usize>(
    buf: &mut [T],
    width: usize,
    f: &(impl Fn([u32; 3]) -> ([u32; 3], Flags) + Sync),
) -> ClampStats {
    bands(buf, width, N, |band| {
        let mut s = ClampStats::default();
        for px in band.chunks_exact_mut(N) {
            let (out, flags) = f([px[0].level(), px[1].level(), px[2].level()]);
            for c in 0..3 {
                px[c] = T::from_level(out[c]);
            }
            pixel::count(flags, &mut s.below, &mut s.above);
            s.out_of_gamut += u64::from(flags != 0);
            s.pixels += 1;
        }
        s
    })
}

/// 8-bit RGB(A): the fused exact kernel for the default clip-and-round, else the reference path.
fn rgb_u8<const N: usize>(buf: &mut [u8], width: usize, plan: &Plan) -> ClampStats {
    let bias = plan.bias_int(255);
    // The kernel forms `v + UNIT / 2` in i32: bound it over every input.
    let fits_i32 = (0..3).all(|c| {
        let worst: i64 =
            plan.a_int[c].iter().map(|a| a.abs() * 255).sum::<i64>() + bias[c].abs() + UNIT / 2;
        worst < i64::from(i32::MAX)
    });
    if plan.options.quantize != Quantize::Round
        || plan.options.clamp != ClampMode::Clip
        || !fits_i32
    {
        return rgb_levels::<u8, N>(buf, width, &pixel_fn(plan, 255));
    }
    let a = plan.a_int.map(|row| row.map(|v| v as i32));
    let bias = bias.map(|v| v as i32);
    bands(buf, width, N, |band| fused_u8::<N>(band, &a, &bias))
}

/// Pixels per block of the fused kernel: four 512-bit vectors of `i32`. Measured (on the
/// 4096x4096 photo, AVX-512): 64 and 128 run alike, 32 and below get fully unrolled and lose
/// the vector shape (2x slower).
const BLOCK: usize = 64;
/// Pixels per byte shuffle: 16 pixels of 3 (or 4) bytes go to 16 `u32` lanes and back.
const LANES: usize = 16;

/// The hot loop: three exact integer dot products per pixel, clamp, round, count.
///
/// Equal to `pixel::exact` for every input (tested), shaped so that LLVM vectorises it (checked
/// on the disassembly and by `benches/yuv.rs`, not by faith). A block of [`BLOCK`] pixels is:
///
/// 1. unpacked 16 pixels at a time into `u32` lanes `R | G << 8 | B << 16` (two plain byte
///    copies that LLVM turns into one byte permute), then split into planar `i32` arrays;
/// 2. transformed: `v = bias + a·rgb` in units of 10⁻⁶ of a level, exact in `i32`;
/// 3. checked as a whole: if every `v` is in `[0, TOP]` (one unsigned compare per value, as
///    almost every block of a photo is) nothing needs clamping or counting; otherwise the
///    block's values are counted into per-lane counters and clamped;
/// 4. rounded (`(v + HALF) / UNIT`, a multiply by the reciprocal) and packed back.
///
/// `multiversion` compiles this same safe code for AVX-512 (with VBMI byte permutes), AVX2 and
/// baseline x86-64 and picks one at run time.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx512vbmi+avx2+fma+bmi1+bmi2",
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma+bmi1+bmi2",
    "x86_64+avx2+fma+bmi1+bmi2",
))]
fn fused_u8<const N: usize>(band: &mut [u8], a: &[[i32; 3]; 3], bias: &[i32; 3]) -> ClampStats {
    const TOP: i32 = 255 * UNIT as i32;
    const HALF: i32 = UNIT as i32 / 2;
    // Per-lane counters, touched only by blocks that need clamping. No overflow: a lane counts
    // at most one pixel in BLOCK of a band, and a band is at most max(BAND_PIXELS, one row).
    let mut below = [[0u32; BLOCK]; 3];
    let mut above = [[0u32; BLOCK]; 3];
    let mut out_of_gamut = [0u32; BLOCK];
    let pixels = (band.len() / N) as u64;
    let mut blocks = band.chunks_exact_mut(N * BLOCK);
    for block in &mut blocks {
        let mut w = [0u32; BLOCK];
        for k in 0..BLOCK / LANES {
            let (p, l) = (N * LANES * k, LANES * k);
            unpack::<N>(&block[p..p + N * LANES], &mut w[l..l + LANES]);
        }
        let mut x = [[0i32; BLOCK]; 3];
        for i in 0..BLOCK {
            x[0][i] = (w[i] & 0xff) as i32;
            x[1][i] = (w[i] >> 8 & 0xff) as i32;
            x[2][i] = (w[i] >> 16 & 0xff) as i32;
        }
        let mut v = [[0i32; BLOCK]; 3];
        let mut out_of_range = [0u32; BLOCK];
        for c in 0..3 {
            for i in 0..BLOCK {
                let vc = bias[c] + a[c][0] * x[0][i] + a[c][1] * x[1][i] + a[c][2] * x[2][i];
                // Negative values wrap to above TOP: one compare for both sides.
                out_of_range[i] |= u32::from(vc as u32 > TOP as u32);
                v[c][i] = vc;
            }
        }
        if out_of_range.iter().fold(0, |acc, &o| acc | o) != 0 {
            let mut any = [0u32; BLOCK];
            for c in 0..3 {
                for i in 0..BLOCK {
                    let lo = u32::from(v[c][i] < 0);
                    let hi = u32::from(v[c][i] > TOP);
                    below[c][i] += lo;
                    above[c][i] += hi;
                    any[i] |= lo | hi;
                    v[c][i] = v[c][i].clamp(0, TOP);
                }
            }
            for i in 0..BLOCK {
                out_of_gamut[i] += any[i];
            }
        }
        let mut out = [0u32; BLOCK];
        if N == 4 {
            // Alpha rides along in the top byte, untouched.
            for i in 0..BLOCK {
                out[i] = w[i] & 0xff00_0000;
            }
        }
        for (c, vc) in v.iter().enumerate() {
            for i in 0..BLOCK {
                out[i] |= ((vc[i] + HALF) as u32 / UNIT as u32) << (8 * c);
            }
        }
        for k in 0..BLOCK / LANES {
            let (p, l) = (N * LANES * k, LANES * k);
            pack::<N>(&out[l..l + LANES], &mut block[p..p + N * LANES]);
        }
    }
    let mut stats = ClampStats {
        pixels,
        below: below.map(|l| l.iter().map(|&n| u64::from(n)).sum()),
        above: above.map(|l| l.iter().map(|&n| u64::from(n)).sum()),
        out_of_gamut: out_of_gamut.iter().map(|&n| u64::from(n)).sum(),
    };
    for px in blocks.into_remainder().chunks_exact_mut(N) {
        let x = [px[0], px[1], px[2]].map(i32::from);
        let mut any = false;
        for c in 0..3 {
            let v = bias[c] + a[c][0] * x[0] + a[c][1] * x[1] + a[c][2] * x[2];
            stats.below[c] += u64::from(v < 0);
            stats.above[c] += u64::from(v > TOP);
            any |= !(0..=TOP).contains(&v);
            px[c] = ((v.clamp(0, TOP) + HALF) as u32 / UNIT as u32) as u8;
        }
        stats.out_of_gamut += u64::from(any);
    }
    stats
}

/// [`LANES`] pixels of `N` bytes to `u32` lanes `R | G << 8 | B << 16 (| A << 24)`.
#[inline(always)]
fn unpack<const N: usize>(src: &[u8], dst: &mut [u32]) {
    let dst: &mut [u32; LANES] = dst.try_into().expect("LANES lanes");
    if N == 4 {
        let src: &[u8; 4 * LANES] = src.try_into().expect("LANES RGBA pixels");
        for (d, s) in dst.iter_mut().zip(src.chunks_exact(4)) {
            *d = u32::from_le_bytes([s[0], s[1], s[2], s[3]]);
        }
        return;
    }
    // RGB: spread to 4-byte slots first; LLVM turns both loops into one byte permute (VBMI).
    let src: &[u8; 3 * LANES] = src.try_into().expect("LANES RGB pixels");
    let mut bytes = [0u8; 4 * LANES];
    for i in 0..LANES {
        bytes[4 * i] = src[3 * i];
        bytes[4 * i + 1] = src[3 * i + 1];
        bytes[4 * i + 2] = src[3 * i + 2];
    }
    for (d, b) in dst.iter_mut().zip(bytes.chunks_exact(4)) {
        *d = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    }
}

/// `u32` lanes `R | G << 8 | B << 16 (| A << 24)` back to [`LANES`] pixels of `N` bytes.
#[inline(always)]
fn pack<const N: usize>(src: &[u32], dst: &mut [u8]) {
    let src: &[u32; LANES] = src.try_into().expect("LANES lanes");
    if N == 4 {
        let dst: &mut [u8; 4 * LANES] = dst.try_into().expect("LANES RGBA pixels");
        for (d, s) in dst.chunks_exact_mut(4).zip(src) {
            d.copy_from_slice(&s.to_le_bytes());
        }
        return;
    }
    // RGB: byte k of pixel i is lane i shifted right by 8k, truncated: LLVM lowers this to
    // dword permutes, variable shifts and truncating stores, all in registers.
    let dst: &mut [u8; 3 * LANES] = dst.try_into().expect("LANES RGB pixels");
    let mut packed = [0u8; 3 * LANES];
    for i in 0..LANES {
        packed[3 * i] = src[i] as u8;
        packed[3 * i + 1] = (src[i] >> 8) as u8;
        packed[3 * i + 2] = (src[i] >> 16) as u8;
    }
    *dst = packed;
}

fn rgb_float<const N: usize>(buf: &mut [f32], width: usize, plan: &Plan) -> ClampStats {
    bands(buf, width, N, |band| {
        let mut s = ClampStats::default();
        for px in band.chunks_exact_mut(N) {
            let (out, flags) = pixel::float(plan, [px[0], px[1], px[2]]);
            px[..3].copy_from_slice(&out);
            pixel::count(flags, &mut s.below, &mut s.above);
            s.out_of_gamut += u64::from(flags != 0);
            s.pixels += 1;
        }
        s
    })
}

/// Grey images: every level is mapped once through the RGB reference path into a table.
fn grey(img: &mut DynamicImage, width: usize, plan: &Plan) -> ClampStats {
    let max = if matches!(
        img,
        DynamicImage::ImageLuma8(_) | DynamicImage::ImageLumaA8(_)
    ) {
        255
    } else {
        65535
    };
    let f = pixel_fn(plan, max);
    let table: Vec<([u32; 3], Flags)> = (0..=max).map(|l| f([l, l, l])).collect();
    if table.iter().any(|(o, _)| o[0] != o[1] || o[1] != o[2]) {
        *img = if img.color().has_alpha() {
            DynamicImage::ImageRgba16(img.to_rgba16())
        } else {
            DynamicImage::ImageRgb16(img.to_rgb16())
        };
        return invert_with_plan(img, plan);
    }
    let lut: Vec<(u32, Flags)> = table.iter().map(|&(o, f)| (o[0], f)).collect();
    match img {
        DynamicImage::ImageLuma8(b) => grey_levels::<u8, 1>(b, width, &lut),
        DynamicImage::ImageLumaA8(b) => grey_levels::<u8, 2>(b, width, &lut),
        DynamicImage::ImageLuma16(b) => grey_levels::<u16, 1>(b, width, &lut),
        DynamicImage::ImageLumaA16(b) => grey_levels::<u16, 2>(b, width, &lut),
        _ => unreachable!("grey() is only called for grey layouts"),
    }
}

fn grey_levels<T: Sample, const N: usize>(
    buf: &mut [T],
    width: usize,
    lut: &[(u32, Flags)],
) -> ClampStats {
    bands(buf, width, N, |band| {
        let mut s = ClampStats::default();
        for px in band.chunks_exact_mut(N) {
            let (out, flags) = lut[px[0].level() as usize];
            px[0] = T::from_level(out);
            pixel::count(flags, &mut s.below, &mut s.above);
            s.out_of_gamut += u64::from(flags != 0);
            s.pixels += 1;
        }
        s
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::invert::plan::LumaMode;
    use crate::color::yuv::Matrix;
    use rand::{Rng, SeedableRng};

    fn all_options() -> Vec<InvertOptions> {
        let mut v = Vec::new();
        for matrix in Matrix::ALL {
            for luma in [LumaMode::Set(0.5), LumaMode::Set(0.2), LumaMode::Keep] {
                for clamp in [ClampMode::Clip, ClampMode::PreserveHue] {
                    for quantize in [Quantize::Round, Quantize::Truncate] {
                        v.push(InvertOptions {
                            matrix,
                            luma,
                            clamp,
                            quantize,
                        });
                    }
                }
            }
        }
        v
    }

    /// Every grey and a million seeded random colours, as one RGB8 image.
    fn test_image() -> image::RgbImage {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let (w, h) = (1000u32, 1001u32);
        let mut img = image::RgbImage::new(w, h);
        for (i, p) in img.pixels_mut().enumerate() {
            p.0 = if i < 256 { [i as u8; 3] } else { rng.random() };
        }
        img
    }

    #[test]
    fn fused_kernel_equals_the_reference_for_every_pixel() {
        let src = test_image();
        for options in all_options() {
            let plan = Plan::new(options).unwrap();
            let mut fused = DynamicImage::ImageRgb8(src.clone());
            let stats = invert_with_plan(&mut fused, &plan);
            let f = pixel_fn(&plan, 255);
            let mut expect = ClampStats::default();
            for (a, b) in src.pixels().zip(fused.as_rgb8().unwrap().pixels()) {
                let (out, flags) = f(a.0.map(u32::from));
                assert_eq!(out.map(|v| v as u8), b.0, "{options:?} at {:?}", a.0);
                pixel::count(flags, &mut expect.below, &mut expect.above);
                expect.out_of_gamut += u64::from(flags != 0);
                expect.pixels += 1;
            }
            assert_eq!(stats, expect, "{options:?}");
        }
    }

    #[test]
    fn rgba_keeps_alpha_and_matches_rgb() {
        let src = test_image();
        let mut rgba = DynamicImage::ImageRgb8(src.clone()).to_rgba8();
        for (i, p) in rgba.pixels_mut().enumerate() {
            p.0[3] = (i * 7) as u8;
        }
        let alpha: Vec<u8> = rgba.pixels().map(|p| p.0[3]).collect();
        let mut a = DynamicImage::ImageRgba8(rgba);
        let mut b = DynamicImage::ImageRgb8(src);
        let opts = InvertOptions::default();
        assert_eq!(invert_image(&mut a, &opts), invert_image(&mut b, &opts));
        let a = a.as_rgba8().unwrap();
        assert!(a.pixels().zip(&alpha).all(|(p, &al)| p.0[3] == al));
        assert!(
            a.pixels()
                .zip(b.as_rgb8().unwrap().pixels())
                .all(|(p, q)| p.0[..3] == q.0)
        );
    }

    #[test]
    fn every_mode_maps_greys_to_greys() {
        for options in all_options() {
            let plan = Plan::new(options).unwrap();
            for max in [255, 65535] {
                let f = pixel_fn(&plan, max);
                for l in 0..=max {
                    let (o, _) = f([l, l, l]);
                    assert!(
                        o[0] == o[1] && o[1] == o[2],
                        "{options:?} max {max} level {l}: {o:?}"
                    );
                }
            }
        }
    }
}
