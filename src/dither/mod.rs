//! Dithering: reduce an image to a small palette, trading spatial resolution for colour
//! resolution, with error diffusion, ordered and noise dithering.
//!
//! The data path: the image is loaded into the working space ([`space`]: linear light by
//! default), the palette is given ([`palettes`], [`builtin`]) or generated from the image
//! ([`generate`]), a [`NearestSearch`] grid is built for it ([`nearest`]), and one method
//! chooses an index per pixel: [`diffusion`] of [`kernel`]s, [`ordered`] threshold maps (Bayer,
//! [`bluenoise`], halftones, `--matrix` files in the [`matrix`] format), random or plain
//! threshold, or [`riemersma`]'s Hilbert curve. The result is an [`IndexedImage`] ([`indexed`]),
//! which encodes as a palette PNG or GIF where the output format allows
//! ([`IndexedFormat::for_output`]); the palette itself can be written by [`palette_out`].
//!
//! Pixels whose alpha is below the threshold become one transparent palette entry (index 0);
//! they take no part in error diffusion.
//!
//! Names: `palettes`, not `palette`, so the module never shadows the `palette` colour crate;
//! `generate` for palette generation (median cut and k-means), told apart from
//! `resample`'s float-to-integer `rounding`.

mod avx512;
pub mod bluenoise;
pub mod builtin;
mod carry;
pub mod diffusion;
pub mod error;
pub mod generate;
pub mod indexed;
pub mod kernel;
pub mod matrix;
pub mod matrix_json;
pub mod nearest;
pub mod oklab;
pub mod ordered;
pub mod palette_out;
pub mod palettes;
pub mod riemersma;
pub mod space;
pub mod swatch;

use image::DynamicImage;
use rayon::prelude::*;

pub use error::DitherError;
pub use generate::Quantizer;
pub use indexed::{IndexedFormat, IndexedImage};
pub use kernel::Kernel;
pub use matrix::ErrorDiffusion;
pub use nearest::NearestSearch;
pub use ordered::ThresholdMap;
pub use palette_out::PaletteFormat;
pub use palettes::Palette;
pub use space::{Colorspace, Distance, Space, Working};

use matrix::Matrix;
use ordered::Thresholds;
use space::TRANSPARENT;

/// How many colours are generated when neither a palette nor a count is given: what a GIF
/// holds.
pub const DEFAULT_COLORS: usize = 256;

/// How each pixel's palette index is chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// The nearest colour (by the distance space), no dithering.
    None,
    /// The nearer of the two colours the pixel lies between, split at the midpoint of the
    /// working space (so black/white splits at linear 0.5 by default).
    Threshold,
    /// Random thresholds, seeded.
    Random,
    /// A tiled threshold matrix: Bayer, blue noise, halftone or custom.
    Ordered(ThresholdMap),
    /// An error-diffusion kernel.
    Diffusion(Kernel),
    /// Error carried along a Hilbert curve.
    Riemersma,
}

impl Method {
    /// Every method name, in the order `--help` lists them.
    pub fn names() -> Vec<&'static str> {
        let mut names = vec![
            "none",
            "threshold",
            "random",
            "bayer2",
            "bayer4",
            "bayer8",
            "bayer16",
            "blue-noise",
            "halftone4",
            "halftone6",
            "halftone8",
        ];
        names.extend(ErrorDiffusion::ALL.iter().map(|k| k.1));
        names.push("riemersma");
        names
    }

    /// The method called `name`.
    pub fn from_name(name: &str) -> Option<Method> {
        if let Some((k, _)) = ErrorDiffusion::ALL.iter().find(|k| k.1 == name) {
            return Some(Method::Diffusion(k.kernel()));
        }
        Some(match name {
            "none" => Method::None,
            "threshold" => Method::Threshold,
            "random" => Method::Random,
            "blue-noise" => Method::Ordered(bluenoise::blue_noise().clone()),
            "riemersma" => Method::Riemersma,
            _ => {
                let (kind, n) = [
                    ("bayer", [2, 4, 8, 16].as_slice()),
                    ("halftone", &[4, 6, 8]),
                ]
                .into_iter()
                .find_map(|(kind, sizes)| {
                    let n: usize = name.strip_prefix(kind)?.parse().ok()?;
                    sizes.contains(&n).then_some((kind, n))
                })?;
                Method::Ordered(if kind == "bayer" {
                    ThresholdMap::bayer(n)
                } else {
                    ThresholdMap::halftone(n)
                })
            }
        })
    }
}

impl From<Matrix> for Method {
    /// A `--matrix` file's method: error diffusion by its kernel, or ordered dithering by its
    /// threshold map.
    fn from(matrix: Matrix) -> Method {
        match matrix {
            Matrix::Diffusion(kernel) => Method::Diffusion(kernel),
            Matrix::Threshold(map) => Method::Ordered(map),
        }
    }
}

/// How to dither.
#[derive(Debug, Clone, PartialEq)]
pub struct DitherOptions {
    /// The method.
    pub method: Method,
    /// Where error accumulates and how nearness is judged.
    pub space: Space,
    /// Alternate the scan direction of error diffusion row by row.
    pub serpentine: bool,
    /// Share of the error diffused, or of the threshold spread used, from 0 to 1.
    pub strength: f32,
    /// Seed of the `random` method.
    pub seed: u64,
    /// Pixels with alpha (8-bit scale) below this are transparent.
    pub alpha_threshold: u8,
}

impl Default for DitherOptions {
    fn default() -> Self {
        DitherOptions {
            method: Method::Diffusion(ErrorDiffusion::FloydSteinberg.kernel()),
            space: Space::default(),
            serpentine: false,
            strength: 1.0,
            seed: 0,
            alpha_threshold: 1,
        }
    }
}

/// Where the palette comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum PaletteChoice {
    /// This palette.
    Given(Palette),
    /// Generated from the image: at most `colors` (2..=256), the transparent entry included.
    Generate {
        /// How many colours.
        colors: usize,
        /// How they are chosen.
        quantizer: Quantizer,
    },
}

/// Dither `img`: the palette used (opaque colours) and the indexed result.
pub fn dither(
    img: &DynamicImage,
    choice: &PaletteChoice,
    opts: &DitherOptions,
) -> Result<(Palette, IndexedImage), DitherError> {
    if !(0.0..=1.0).contains(&opts.strength) {
        return Err(DitherError::Strength(opts.strength));
    }
    let work = Working::load(img, opts.space.colorspace, opts.alpha_threshold);
    let palette = match choice {
        PaletteChoice::Given(p) => p.clone(),
        &PaletteChoice::Generate { colors, quantizer } => {
            if !(2..=256).contains(&colors) {
                return Err(DitherError::ColorCount(colors));
            }
            // The transparent entry counts as one of the colours.
            let opaque_colors = colors - usize::from(work.opaque.is_some());
            generate::generate(img, work.opaque.as_deref(), opaque_colors, quantizer)?
        }
    };
    let indexed = dither_working(&work, &palette, opts);
    Ok((palette, indexed))
}

/// Dither pixels already in the working space (`opts.space.colorspace`).
pub fn dither_working(work: &Working, palette: &Palette, opts: &DitherOptions) -> IndexedImage {
    let search = NearestSearch::new(palette, opts.space);
    let mut out = vec![0u16; work.width * work.height];
    let strength = opts.strength;
    // Nearest colours sixteen at a time where the CPU and the image allow (the same indices).
    let lanes = match opts.method {
        Method::None => avx512::tables_for(work, &search),
        _ => None,
    };
    match &opts.method {
        Method::None => out
            .par_chunks_mut(work.width)
            .enumerate()
            .for_each(|(y, row)| {
                if let Some(tables) = &lanes {
                    let image = (work.width, work.height, y);
                    avx512::choose_row(tables, work.pixels(), image, None, row);
                    return;
                }
                for (x, o) in row.iter_mut().enumerate() {
                    let i = y * work.width + x;
                    *o = if work.is_opaque(i) {
                        search.nearest(work.pixel(i))
                    } else {
                        TRANSPARENT
                    };
                }
            }),
        Method::Threshold => {
            ordered::dither_thresholds(work, &search, Thresholds::Half, strength, &mut out)
        }
        Method::Random => ordered::dither_thresholds(
            work,
            &search,
            Thresholds::Random(opts.seed),
            strength,
            &mut out,
        ),
        Method::Ordered(map) => {
            ordered::dither_thresholds(work, &search, Thresholds::Map(map), strength, &mut out)
        }
        Method::Diffusion(kernel) => {
            diffusion::diffuse(work, &search, kernel, opts.serpentine, strength, &mut out)
        }
        Method::Riemersma => riemersma::riemersma(work, &search, strength, &mut out),
    }
    let mut colors: Vec<[u8; 4]> = palette
        .colors()
        .iter()
        .map(|&[r, g, b]| [r, g, b, 255])
        .collect();
    if out.contains(&TRANSPARENT) {
        colors.insert(0, [0; 4]);
        out.par_iter_mut().for_each(|i| *i = i.wrapping_add(1));
    }
    IndexedImage::new(work.width as u32, work.height as u32, colors, out)
}

#[cfg(test)]
mod tests;
