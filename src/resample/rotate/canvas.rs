//! The background and the frame: the [`Background`] option (parsed and printed), the background
//! colour as stored samples of every layout, and quarter turns, which permute pixels and place
//! them in the frame over the background.

use std::fmt;
use std::str::FromStr;

use image::{DynamicImage, ImageBuffer, Pixel, imageops};

use super::error::RotateError;
use crate::color::srgb;
use crate::resample::layout::with_alpha;

/// What the output shows where the source does not cover it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Background {
    /// Transparent black: an image without alpha gains an alpha channel.
    Transparent,
    /// An sRGB colour with alpha, 8 bits per channel as in `#rrggbbaa`.
    Color([u8; 4]),
}

impl Background {
    /// The background for an image that has (or has not) an alpha channel when none is chosen:
    /// transparent for images with alpha, opaque black otherwise, so an RGB photo stays RGB (and
    /// can go to JPEG) with its new edges antialiased against black, as Pillow does.
    pub fn default_for(has_alpha: bool) -> Background {
        if has_alpha {
            Background::Transparent
        } else {
            Background::Color([0, 0, 0, 255])
        }
    }

    /// `transparent`, or a colour `#rrggbb` / `#rrggbbaa` (the `#` optional).
    pub fn parse(text: &str) -> Result<Background, RotateError> {
        if text == "transparent" {
            return Ok(Background::Transparent);
        }
        let hex = text.strip_prefix('#').unwrap_or(text);
        let bad = || RotateError::Background {
            text: text.to_string(),
        };
        if !(hex.len() == 6 || hex.len() == 8) || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(bad());
        }
        let byte = |i: usize| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|_| bad());
        let alpha = if hex.len() == 8 { byte(3)? } else { 255 };
        Ok(Background::Color([byte(0)?, byte(1)?, byte(2)?, alpha]))
    }

    /// The colour as sRGB-encoded RGBA bytes (transparent is all zeros).
    pub fn rgba(self) -> [u8; 4] {
        match self {
            Background::Transparent => [0; 4],
            Background::Color(rgba) => rgba,
        }
    }

    /// Whether the background is fully opaque, so the output needs no alpha channel for it.
    pub fn is_opaque(self) -> bool {
        self.rgba()[3] == 255
    }
}

impl FromStr for Background {
    type Err = RotateError;

    fn from_str(s: &str) -> Result<Background, RotateError> {
        Background::parse(s)
    }
}

impl fmt::Display for Background {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Background::Transparent => f.write_str("transparent"),
            Background::Color([r, g, b, 255]) => write!(f, "#{r:02x}{g:02x}{b:02x}"),
            Background::Color([r, g, b, a]) => write!(f, "#{r:02x}{g:02x}{b:02x}{a:02x}"),
        }
    }
}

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
