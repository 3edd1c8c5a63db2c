//! The result of dithering, an indexed image, and its encodings: a palette PNG (PLTE at the
//! smallest bit depth that holds the palette, tRNS for a transparent entry) and a GIF with our
//! own palette (the `image` crate's GIF writer would quantise again), or plain RGB(A) pixels for
//! every other format.

use std::borrow::Cow;

use image::{DynamicImage, RgbImage, RgbaImage};

use super::error::DitherError;
use crate::io::OutputFormat;

/// Pixels as indices into a palette of RGBA colours (alpha 0 or 255).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IndexedImage {
    width: u32,
    height: u32,
    palette: Vec<[u8; 4]>,
    indices: Vec<u16>,
}

/// An indexed file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IndexedFormat {
    /// PNG with PLTE (and tRNS when a colour is transparent).
    Png,
    /// GIF89a, one frame.
    Gif,
}

impl IndexedFormat {
    /// How an image of `entries` palette entries is written as `format`: GIF always indexed (it
    /// holds at most 256 entries, more is an error of [`IndexedImage::encode`]), PNG indexed up
    /// to 256 entries; `None` where the pixels go out as plain RGB(A) (a PNG of more entries,
    /// and every other format).
    pub fn for_output(format: OutputFormat, entries: usize) -> Option<IndexedFormat> {
        match format {
            OutputFormat::Gif => Some(IndexedFormat::Gif),
            OutputFormat::Png if entries <= 256 => Some(IndexedFormat::Png),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            IndexedFormat::Png => "PNG",
            IndexedFormat::Gif => "GIF",
        }
    }
}

impl IndexedImage {
    /// An image of `width`×`height` indices into `palette`.
    ///
    /// # Panics
    /// If the sizes disagree or an index is out of the palette.
    pub fn new(width: u32, height: u32, palette: Vec<[u8; 4]>, indices: Vec<u16>) -> IndexedImage {
        assert_eq!(
            indices.len(),
            width as usize * height as usize,
            "one index per pixel"
        );
        assert!(
            indices.iter().all(|&i| (i as usize) < palette.len()),
            "indices within the palette"
        );
        IndexedImage {
            width,
            height,
            palette,
            indices,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The palette; a transparent entry, if any, is first.
    pub fn palette(&self) -> &[[u8; 4]] {
        &self.palette
    }

    /// Row-major palette indices.
    pub fn indices(&self) -> &[u16] {
        &self.indices
    }

    /// The indexed encoding this image takes as `format`, if any
    /// ([`IndexedFormat::for_output`]).
    pub fn indexed_format(&self, format: OutputFormat) -> Option<IndexedFormat> {
        IndexedFormat::for_output(format, self.palette.len())
    }

    /// How many pixels use each palette entry.
    pub fn counts(&self) -> Vec<u64> {
        let mut counts = vec![0; self.palette.len()];
        for &i in &self.indices {
            counts[i as usize] += 1;
        }
        counts
    }

    fn has_transparency(&self) -> bool {
        self.palette.iter().any(|c| c[3] != 255)
    }

    /// The pixels: RGB, or RGBA when the palette has a transparent entry.
    pub fn to_image(&self) -> DynamicImage {
        let (w, h) = (self.width, self.height);
        if self.has_transparency() {
            let raw = self
                .indices
                .iter()
                .flat_map(|&i| self.palette[i as usize])
                .collect();
            RgbaImage::from_raw(w, h, raw).expect("sized").into()
        } else {
            let raw = self.indices.iter().flat_map(|&i| {
                let [r, g, b, _] = self.palette[i as usize];
                [r, g, b]
            });
            RgbImage::from_raw(w, h, raw.collect())
                .expect("sized")
                .into()
        }
    }

    /// Encode as an indexed `format`: at most 256 palette entries.
    pub fn encode(&self, format: IndexedFormat) -> Result<Vec<u8>, DitherError> {
        if self.palette.len() > 256 {
            return Err(DitherError::IndexedTooManyColors {
                format: format.name(),
                count: self.palette.len(),
                with_transparent: if self.has_transparency() {
                    " (with the transparent entry)"
                } else {
                    ""
                },
            });
        }
        let encode_err = |reason: String| DitherError::Encode {
            format: format.name(),
            reason,
        };
        let rgb: Vec<u8> = self
            .palette
            .iter()
            .flat_map(|c| [c[0], c[1], c[2]])
            .collect();
        let mut out = Vec::new();
        match format {
            IndexedFormat::Png => {
                let depth = match self.palette.len() {
                    0..=2 => png::BitDepth::One,
                    3..=4 => png::BitDepth::Two,
                    5..=16 => png::BitDepth::Four,
                    _ => png::BitDepth::Eight,
                };
                let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
                encoder.set_color(png::ColorType::Indexed);
                encoder.set_depth(depth);
                encoder.set_palette(rgb);
                // Filters do not help palette indices (the PNG spec advises none for them), and
                // zlib level 3 compresses dithered indices within a few % of level 6 at a
                // fraction of the time.
                encoder.set_filter(png::Filter::NoFilter);
                encoder.set_deflate_compression(png::DeflateCompression::Level(3));
                if self.has_transparency() {
                    // tRNS lists alpha for the first entries; the transparent one is first, so
                    // usually this is one byte.
                    let last = self
                        .palette
                        .iter()
                        .rposition(|c| c[3] != 255)
                        .expect("has transparency");
                    encoder.set_trns(
                        self.palette[..=last]
                            .iter()
                            .map(|c| c[3])
                            .collect::<Vec<u8>>(),
                    );
                }
                let mut writer = encoder
                    .write_header()
                    .map_err(|e| encode_err(e.to_string()))?;
                writer
                    .write_image_data(&self.packed_rows(depth as u8))
                    .map_err(|e| encode_err(e.to_string()))?;
                writer.finish().map_err(|e| encode_err(e.to_string()))?;
            }
            IndexedFormat::Gif => {
                let side = |v: u32| {
                    u16::try_from(v).map_err(|_| {
                        encode_err(format!(
                            "{}x{} is over GIF's 65535x65535",
                            self.width, self.height
                        ))
                    })
                };
                let (w, h) = (side(self.width)?, side(self.height)?);
                let mut encoder = gif::Encoder::new(&mut out, w, h, &rgb)
                    .map_err(|e| encode_err(e.to_string()))?;
                let frame = gif::Frame {
                    width: w,
                    height: h,
                    buffer: Cow::Owned(self.indices.iter().map(|&i| i as u8).collect()),
                    transparent: self
                        .palette
                        .iter()
                        .position(|c| c[3] != 255)
                        .map(|i| i as u8),
                    ..gif::Frame::default()
                };
                encoder
                    .write_frame(&frame)
                    .map_err(|e| encode_err(e.to_string()))?;
                drop(encoder);
            }
        }
        Ok(out)
    }

    /// The indices packed `bits` per pixel, most significant first, rows padded to a byte.
    fn packed_rows(&self, bits: u8) -> Vec<u8> {
        let per_byte = 8 / bits as usize;
        let width = self.width as usize;
        let row_bytes = width.div_ceil(per_byte);
        let mut out = vec![0u8; row_bytes * self.height as usize];
        for (row, dst) in self
            .indices
            .chunks_exact(width)
            .zip(out.chunks_exact_mut(row_bytes))
        {
            for (byte, px) in dst.iter_mut().zip(row.chunks(per_byte)) {
                for (k, &i) in px.iter().enumerate() {
                    *byte |= (i as u8) << (8 - bits as usize * (k + 1));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(n: usize, transparent: bool) -> IndexedImage {
        let mut palette: Vec<[u8; 4]> = (0..n)
            .map(|i| [i as u8, (i * 7) as u8, 255 - i as u8, 255])
            .collect();
        if transparent {
            palette[0][3] = 0;
        }
        let (w, h) = (13, 5);
        let indices = (0..w * h).map(|i| ((i * 5 + i / 13) % n) as u16).collect();
        IndexedImage::new(w as u32, h as u32, palette, indices)
    }

    #[test]
    fn png_uses_the_smallest_depth_and_decodes_to_the_same_pixels() {
        for (n, depth) in [
            (1, 1),
            (2, 1),
            (3, 2),
            (4, 2),
            (5, 4),
            (16, 4),
            (17, 8),
            (256, 8),
        ] {
            for transparent in [false, true] {
                let img = image(n, transparent);
                let bytes = img.encode(IndexedFormat::Png).unwrap();
                let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
                let reader = decoder.read_info().unwrap();
                let info = reader.info();
                assert_eq!(info.color_type, png::ColorType::Indexed);
                assert_eq!(info.bit_depth as u8, depth, "{n} colours");
                assert_eq!(info.palette.as_ref().unwrap().len(), 3 * n);
                assert_eq!(info.trns.is_some(), transparent);
                let decoded = image::load_from_memory(&bytes).unwrap();
                assert_eq!(decoded.to_rgba8(), img.to_image().to_rgba8(), "{n} colours");
            }
        }
    }

    #[test]
    fn gif_keeps_the_palette_and_transparency() {
        for n in [2, 16, 256] {
            let img = image(n, true);
            let bytes = img.encode(IndexedFormat::Gif).unwrap();
            let decoded = image::load_from_memory(&bytes).unwrap().to_rgba8();
            let want = img.to_image().to_rgba8();
            for (a, b) in decoded.pixels().zip(want.pixels()) {
                // A transparent pixel's colour is not stored.
                if b.0[3] == 0 {
                    assert_eq!(a.0[3], 0)
                } else {
                    assert_eq!(a, b)
                }
            }
        }
    }

    #[test]
    fn over_256_entries_is_an_error() {
        let err = image(257, false).encode(IndexedFormat::Gif).unwrap_err();
        assert_eq!(
            err.to_string(),
            "GIF holds at most 256 colours, the palette has 257: use --colors 256 or a smaller palette"
        );
        assert_eq!(image(3, false).counts().iter().sum::<u64>(), 65);
    }
}
