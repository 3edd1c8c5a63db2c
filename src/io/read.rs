//! Decoding with a pixel budget that is enforced before any pixel memory is allocated.

use std::io::{Cursor, Read};

use image::{DynamicImage, ImageFormat, ImageReader, Limits};

use super::error::ImageIoError;
use super::location::Location;

/// The default decode limit: 2^28 pixels (16384 x 16384), about 4 GiB as RGBA float.
pub const DEFAULT_MAX_PIXELS: u64 = 1 << 28;

/// How to read an image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadOptions {
    /// Refuse images with more pixels than this (checked from the header, before decoding).
    pub max_pixels: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            max_pixels: DEFAULT_MAX_PIXELS,
        }
    }
}

/// Read and decode an image from a file or standard input.
///
/// The format is recognised from the data's signature, falling back to the file extension for
/// formats without one (TGA). Zero-size images and images over `opts.max_pixels` are errors.
pub fn read_image(location: &Location, opts: ReadOptions) -> Result<DynamicImage, ImageIoError> {
    let bytes = match location {
        Location::Std => {
            let mut buf = Vec::new();
            std::io::stdin()
                .lock()
                .read_to_end(&mut buf)
                .map_err(|source| ImageIoError::Read {
                    location: location.clone(),
                    source,
                })?;
            buf
        }
        Location::File(path) => std::fs::read(path).map_err(|source| {
            if source.kind() == std::io::ErrorKind::NotFound {
                ImageIoError::NotFound(location.clone())
            } else {
                ImageIoError::Read {
                    location: location.clone(),
                    source,
                }
            }
        })?,
    };
    read_image_from_bytes(&bytes, location, opts)
}

/// Decode an image already in memory; `location` names it in errors and supplies the extension
/// used when the data has no recognisable signature.
pub fn read_image_from_bytes(
    bytes: &[u8],
    location: &Location,
    opts: ReadOptions,
) -> Result<DynamicImage, ImageIoError> {
    let format = guess_format(bytes, location)?;
    let decode_err = |source| ImageIoError::Decode {
        location: location.clone(),
        source,
    };

    // First pass: the header only, to check the size before the decoder allocates.
    let (width, height) = reader(bytes, format)
        .into_dimensions()
        .map_err(decode_err)?;
    let pixels = u64::from(width) * u64::from(height);
    if pixels == 0 {
        return Err(ImageIoError::ZeroSize {
            location: location.clone(),
            width,
            height,
        });
    }
    if pixels > opts.max_pixels {
        return Err(ImageIoError::TooLarge {
            location: location.clone(),
            width,
            height,
            pixels,
            max_pixels: opts.max_pixels,
        });
    }

    // Second pass: decode under limits that match the checked size, so a header that lies about
    // its size (or a format whose decoder allocates more than the header says) still cannot make
    // us allocate past the budget. 16 bytes per pixel covers RGBA f32; the slack covers a decoder's
    // own buffers.
    let mut limits = Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    limits.max_alloc = Some(pixels.saturating_mul(16).saturating_add(64 << 20));
    let mut r = reader(bytes, format);
    r.limits(limits);
    r.decode().map_err(decode_err)
}

fn reader(bytes: &[u8], format: ImageFormat) -> ImageReader<Cursor<&[u8]>> {
    ImageReader::with_format(Cursor::new(bytes), format)
}

fn guess_format(bytes: &[u8], location: &Location) -> Result<ImageFormat, ImageIoError> {
    if let Ok(format) = image::guess_format(bytes) {
        return Ok(format);
    }
    location
        .path()
        .and_then(|p| ImageFormat::from_path(p).ok())
        .ok_or_else(|| ImageIoError::UnknownInputFormat(location.clone()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png_bytes(w: u32, h: u32) -> Vec<u8> {
        let img = DynamicImage::new_rgb8(w, h);
        let mut out = Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Png).unwrap();
        out.into_inner()
    }

    #[test]
    fn decodes_a_png_from_memory() {
        let img = read_image_from_bytes(
            &png_bytes(3, 2),
            &Location::parse("x.png"),
            ReadOptions::default(),
        )
        .unwrap();
        assert_eq!((img.width(), img.height()), (3, 2));
    }

    #[test]
    fn refuses_images_over_the_pixel_limit_before_decoding() {
        let err = read_image_from_bytes(
            &png_bytes(10, 10),
            &Location::parse("big.png"),
            ReadOptions { max_pixels: 99 },
        )
        .unwrap_err();
        assert!(matches!(
            err,
            ImageIoError::TooLarge {
                pixels: 100,
                max_pixels: 99,
                ..
            }
        ));
        assert!(err.to_string().contains("--max-pixels"), "{err}");
    }

    #[test]
    fn garbage_is_an_unknown_format_error() {
        let err = read_image_from_bytes(
            b"definitely not an image",
            &Location::parse("junk.bin"),
            ReadOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(err, ImageIoError::UnknownInputFormat(_)), "{err}");
    }

    #[test]
    fn truncated_png_is_a_decode_error() {
        let bytes = png_bytes(64, 64);
        let err = read_image_from_bytes(
            &bytes[..bytes.len() / 2],
            &Location::parse("cut.png"),
            ReadOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(err, ImageIoError::Decode { .. }), "{err}");
    }
}
