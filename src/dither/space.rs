//! The two colour spaces of dithering: where error is accumulated (the *working* space: linear
//! light by default, so a dithered area emits the light of the original) and where "nearest" is
//! judged (the *distance* space: Oklab by default, so the chosen colour is the one that looks
//! closest). Also the image's pixels loaded into the working space, with a transparency mask,
//! and the index every method writes for a masked pixel (`TRANSPARENT`).

use image::DynamicImage;
use rayon::prelude::*;

use super::oklab;
use crate::color::srgb;

/// The index methods write for a transparent pixel, before the palette gets its transparent
/// entry.
pub(crate) const TRANSPARENT: u16 = u16::MAX;

/// Where error diffusion accumulates error and ordered dithering mixes colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colorspace {
    /// Linear light: a 50 % black/white mix is linear 0.5 (sRGB 188), as the eye sees it.
    #[default]
    Linear,
    /// The stored sRGB values, as most tools do: mixes come out too dark.
    Srgb,
}

/// How the distance between two colours is measured when choosing the nearest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Distance {
    /// Euclidean in Oklab: perceptual.
    #[default]
    Oklab,
    /// Euclidean in linear-light RGB.
    Linear,
    /// Euclidean in stored sRGB values.
    Rgb,
}

/// The working space and the distance space together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Space {
    /// Where error is accumulated.
    pub colorspace: Colorspace,
    /// How nearness is judged.
    pub distance: Distance,
}

impl Space {
    /// An 8-bit sRGB colour in the working space.
    pub fn from_srgb8(&self, c: [u8; 3]) -> [f32; 3] {
        match self.colorspace {
            Colorspace::Linear => c.map(|v| srgb::decode_table_u8()[v as usize]),
            Colorspace::Srgb => c.map(|v| STORED_LEVELS[v as usize]),
        }
    }

    /// A working-space colour in the distance space.
    #[inline]
    pub fn to_distance(&self, w: [f32; 3]) -> [f32; 3] {
        let linear = || match self.colorspace {
            Colorspace::Linear => w,
            Colorspace::Srgb => w.map(srgb::decode),
        };
        match self.distance {
            Distance::Oklab => oklab::from_linear(linear()),
            Distance::Linear => linear(),
            Distance::Rgb => match self.colorspace {
                Colorspace::Linear => w.map(|v| srgb::encode(v.max(0.0))),
                Colorspace::Srgb => w,
            },
        }
    }

    /// [`Space::to_distance`] approximately and cheaply, with a bound on the distance from the
    /// exact map (before rounding; see [`oklab::from_linear_by_chords`]), where one is known:
    /// the default Oklab of linear light, and the two spaces where the map is the identity.
    /// `None` elsewhere (the callers then convert exactly).
    #[inline]
    pub fn to_distance_bounded(&self, w: [f32; 3]) -> Option<([f32; 3], f32)> {
        match (self.colorspace, self.distance) {
            (Colorspace::Linear, Distance::Oklab) => Some(oklab::from_linear_by_chords(w)),
            (Colorspace::Linear, Distance::Linear) | (Colorspace::Srgb, Distance::Rgb) => {
                Some((w, 0.0))
            }
            _ => None,
        }
    }
}

/// An image loaded for dithering: working-space colour per pixel, and which pixels are opaque
/// enough to be dithered (the others become the transparent entry).
#[derive(Debug, Clone)]
pub struct Working<'a> {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major working-space colours (straight, not premultiplied).
    pixels: Pixels<'a>,
    /// Per pixel, whether it is dithered; `None` when every pixel is.
    pub opaque: Option<Vec<bool>>,
}

/// The 256 levels as stored values, `v / 255`: the sRGB working space's [`Space::from_srgb8`].
static STORED_LEVELS: [f32; 256] = {
    let mut t = [0.0; 256];
    let mut v = 0;
    while v < 256 {
        t[v] = v as f32 / 255.0;
        v += 1;
    }
    t
};

/// Where a [`Working`] image's colours come from.
#[derive(Debug, Clone)]
pub(crate) enum Pixels<'a> {
    /// The 8-bit image's own bytes, `step` per pixel (3 or 4), read through a table of the 256
    /// levels' working-space values: converting a 4096² image up front wrote 200 MB and cost
    /// more than diffusing it.
    Levels {
        raw: &'a [u8],
        step: usize,
        table: &'static [f32; 256],
    },
    /// Every other image, converted once.
    Converted(Vec<[f32; 3]>),
}

impl Working<'_> {
    /// Load `img`. A pixel whose alpha, on an 8-bit scale, is below `alpha_threshold` is
    /// transparent; any other keeps its colour and becomes opaque.
    pub fn load(img: &DynamicImage, colorspace: Colorspace, alpha_threshold: u8) -> Working<'_> {
        let (width, height) = (img.width() as usize, img.height() as usize);
        let threshold = alpha_threshold as f32 / 255.0;
        let levels = |raw, step| Pixels::Levels {
            raw,
            step,
            table: match colorspace {
                Colorspace::Linear => srgb::decode_table_u8(),
                Colorspace::Srgb => &STORED_LEVELS,
            },
        };
        let (pixels, alpha): (Pixels, Option<Vec<f32>>) = match img {
            DynamicImage::ImageRgb8(buf) => (levels(buf.as_raw().as_slice(), 3), None),
            DynamicImage::ImageRgba8(buf) => {
                let raw = buf.as_raw();
                (
                    levels(raw.as_slice(), 4),
                    Some(raw.chunks_exact(4).map(|p| p[3] as f32 / 255.0).collect()),
                )
            }
            DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
                // Float images hold linear light (see `io`).
                let buf = img.to_rgba32f();
                let raw = buf.as_raw();
                let pixels: Vec<[f32; 3]> = raw
                    .par_chunks_exact(4)
                    .map(|p| {
                        let lin = [p[0], p[1], p[2]].map(|v| v.clamp(0.0, 1.0));
                        match colorspace {
                            Colorspace::Linear => lin,
                            Colorspace::Srgb => lin.map(srgb::encode),
                        }
                    })
                    .collect();
                let alpha = img
                    .color()
                    .has_alpha()
                    .then(|| raw.chunks_exact(4).map(|p| p[3]).collect());
                (Pixels::Converted(pixels), alpha)
            }
            _ => {
                let buf = img.to_rgba16();
                let raw = buf.as_raw();
                let pixels: Vec<[f32; 3]> = raw
                    .par_chunks_exact(4)
                    .map(|p| {
                        let enc = [p[0], p[1], p[2]].map(|v| v as f32 / 65535.0);
                        match colorspace {
                            Colorspace::Linear => enc.map(srgb::decode),
                            Colorspace::Srgb => enc,
                        }
                    })
                    .collect();
                let alpha = img
                    .color()
                    .has_alpha()
                    .then(|| raw.chunks_exact(4).map(|p| p[3] as f32 / 65535.0).collect());
                (Pixels::Converted(pixels), alpha)
            }
        };
        // Compare on the 8-bit scale the threshold is given in, so 16-bit and float alpha agree.
        let opaque = alpha
            .map(|a| {
                a.iter()
                    .map(|&a| (a * 255.0).round() >= threshold * 255.0)
                    .collect::<Vec<bool>>()
            })
            .filter(|mask| mask.iter().any(|&o| !o));
        Working {
            width,
            height,
            pixels,
            opaque,
        }
    }

    /// The working-space colour of pixel `i` (row-major).
    #[inline(always)]
    pub fn pixel(&self, i: usize) -> [f32; 3] {
        match &self.pixels {
            Pixels::Levels { raw, step, table } => {
                let p = &raw[i * step..i * step + 3];
                [p[0], p[1], p[2]].map(|v| table[v as usize])
            }
            Pixels::Converted(pixels) => pixels[i],
        }
    }

    /// The pixels as stored, for the vector forms that gather them (`avx512.rs`).
    pub(crate) fn pixels(&self) -> &Pixels<'_> {
        &self.pixels
    }

    /// Whether pixel `i` is dithered.
    pub fn is_opaque(&self, i: usize) -> bool {
        self.opaque.as_ref().is_none_or(|m| m[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_spaces_agree_on_black_and_white() {
        for colorspace in [Colorspace::Linear, Colorspace::Srgb] {
            for distance in [Distance::Oklab, Distance::Linear, Distance::Rgb] {
                let s = Space {
                    colorspace,
                    distance,
                };
                let w = s.to_distance(s.from_srgb8([255; 3]));
                assert!((w[0] - 1.0).abs() < 1e-4, "{s:?} {w:?}");
                assert!(s.to_distance(s.from_srgb8([0; 3]))[0].abs() < 1e-6);
            }
        }
        let lin = Space::default().from_srgb8([188, 0, 0]);
        assert!((lin[0] - 0.502_886).abs() < 1e-5);
    }

    #[test]
    fn alpha_threshold_makes_the_mask() {
        let img = image::RgbaImage::from_fn(4, 1, |x, _| {
            image::Rgba([10, 20, 30, [0, 1, 127, 255][x as usize]])
        });
        let img = DynamicImage::from(img);
        let mask = |t| Working::load(&img, Colorspace::Linear, t).opaque;
        assert_eq!(mask(1), Some(vec![false, true, true, true]));
        assert_eq!(mask(128), Some(vec![false, false, false, true]));
        assert_eq!(mask(0), None);
        let sixteen = DynamicImage::from(img.to_rgba16());
        assert_eq!(
            Working::load(&sixteen, Colorspace::Linear, 128).opaque,
            mask(128)
        );
    }
}
