//! The background and the frame: the background colour as stored samples of every layout, and
//! quarter turns, which permute pixels and place them in the frame over the background.

use image::{DynamicImage, ImageBuffer, Pixel, imageops};

use super::super::layout::with_alpha;
use super::Background;
use crate::color::srgb;

/// Conversions from an 8-bit sRGB background to stored samples of each depth.
pub(super) trait FromByte: Copy {
    /// An sRGB-encoded colour byte.
    fn colour(v: u8) -> Self;
    /// An alpha byte.
    fn alpha(v: u8) -> Self;
}

impl FromByte for u8 {
    fn colour(v: u8) -> u8 {
        v
    }
    fn alpha(v: u8) -> u8 {
        v
    }
}

impl FromByte for u16 {
    fn colour(v: u8) -> u16 {
        u16::from(v) * 257
    }
    fn alpha(v: u8) -> u16 {
        u16::from(v) * 257
    }
}

impl FromByte for f32 {
    /// Float images hold linear light ([`crate::io`]).
    fn colour(v: u8) -> f32 {
        srgb::decode(f32::from(v) / 255.0)
    }
    fn alpha(v: u8) -> f32 {
        f32::from(v) / 255.0
    }
}

/// The background as the `channels` stored samples of one pixel (grey from its red).
pub(super) fn background_samples<S: FromByte>(background: Background, channels: usize) -> Vec<S> {
    let [r, g, b, a] = background.rgba();
    let (c, al) = (S::colour, S::alpha);
    match channels {
        1 => vec![c(r)],
        2 => vec![c(r), al(a)],
        3 => vec![c(r), c(g), c(b)],
        _ => vec![c(r), c(g), c(b), al(a)],
    }
}

/// `q` counter-clockwise quarter turns by permuting pixels, then centred in a `size` frame over
/// the background if the frame differs (a crop of a non-square image).
pub(super) fn quarter_turns(
    img: &DynamicImage,
    q: u8,
    (w, h): (u32, u32),
    background: Background,
) -> DynamicImage {
    // `image` turns clockwise.
    let turned = match q {
        1 => img.rotate270(),
        2 => img.rotate180(),
        3 => img.rotate90(),
        _ => img.clone(),
    };
    if (turned.width(), turned.height()) == (w, h) {
        return turned;
    }
    let turned = if background.is_opaque() {
        turned
    } else {
        with_alpha(&turned)
    };
    let x = (i64::from(w) - i64::from(turned.width())).div_euclid(2);
    let y = (i64::from(h) - i64::from(turned.height())).div_euclid(2);
    fn place<P: Pixel>(
        top: &ImageBuffer<P, Vec<P::Subpixel>>,
        (w, h): (u32, u32),
        fill: &[P::Subpixel],
        (x, y): (i64, i64),
    ) -> ImageBuffer<P, Vec<P::Subpixel>> {
        let mut canvas = ImageBuffer::from_pixel(w, h, *P::from_slice(fill));
        imageops::replace(&mut canvas, top, x, y);
        canvas
    }
    let at = (x, y);
    let bg = background;
    match &turned {
        DynamicImage::ImageLuma8(t) => place(t, (w, h), &background_samples(bg, 1), at).into(),
        DynamicImage::ImageLumaA8(t) => place(t, (w, h), &background_samples(bg, 2), at).into(),
        DynamicImage::ImageRgb8(t) => place(t, (w, h), &background_samples(bg, 3), at).into(),
        DynamicImage::ImageRgba8(t) => place(t, (w, h), &background_samples(bg, 4), at).into(),
        DynamicImage::ImageLuma16(t) => place(t, (w, h), &background_samples(bg, 1), at).into(),
        DynamicImage::ImageLumaA16(t) => place(t, (w, h), &background_samples(bg, 2), at).into(),
        DynamicImage::ImageRgb16(t) => place(t, (w, h), &background_samples(bg, 3), at).into(),
        DynamicImage::ImageRgba16(t) => place(t, (w, h), &background_samples(bg, 4), at).into(),
        DynamicImage::ImageRgb32F(t) => place(t, (w, h), &background_samples(bg, 3), at).into(),
        DynamicImage::ImageRgba32F(t) => place(t, (w, h), &background_samples(bg, 4), at).into(),
        other => {
            let t = other.to_rgba32f();
            place(&t, (w, h), &background_samples(bg, 4), at).into()
        }
    }
}
