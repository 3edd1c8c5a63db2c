//! Part files: a rendered rectangle of a larger image that says where it belongs.
//!
//! A part is an 8-bit RGB PNG whose `tEXt` chunk `toolkit-part` holds its [`Placement`] as
//! `key=value` words:
//!
//! ```text
//! full=640x480 crop=0,120,640,240 samples=16 seed=0 precision=f32 scene=9f3c2a1b44e0d7c2 toolkit=0.1.0
//! ```
//!
//! `full` and `crop` place it; the rest identifies the render, so that [`crate::trace::film::merge`] refuses to
//! put together parts of different scenes, sample counts, seeds, precisions or program versions, whose pixels
//! would not join into the single-process image. The PNG is written by the `png` crate (which
//! keeps text chunks, unlike `image`'s encoder) and replaced atomically through
//! [`crate::io::write_atomically`].

use std::fmt;
use std::io::{BufReader, Cursor};
use std::path::{Path, PathBuf};

use image::RgbImage;

use crate::io::{self, ImageIoError, ImageSize};
use crate::trace::camera::sampling::Sampling;
use crate::trace::film::region::{Region, RegionError};
use crate::trace::precision::Precision;

/// The `tEXt` keyword of a part's placement.
pub const KEYWORD: &str = "toolkit-part";

/// Where a part belongs and how it was rendered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Placement {
    /// Size of the whole image, (width, height).
    pub full: (u32, u32),
    /// The rectangle this part holds, in the whole image's pixels.
    pub crop: Region,
    /// Samples per pixel.
    pub samples: u32,
    /// Jitter seed.
    pub seed: u64,
    /// Floating-point type of the geometry (`f32`, `f64`).
    pub precision: String,
    /// Fingerprint of the scene ([`fingerprint`] of the scene file, or `demo`).
    pub scene: String,
    /// Version of the program that rendered it.
    pub toolkit: String,
}

impl Placement {
    /// The placement of `crop` of a `full`-sized render with `sampling` in `precision`, of the
    /// scene whose fingerprint is `scene`, by this program.
    pub fn new(
        full: (u32, u32),
        crop: Region,
        sampling: Sampling,
        precision: Precision,
        scene: String,
    ) -> Placement {
        Placement {
            full,
            crop,
            samples: sampling.samples(),
            seed: sampling.seed(),
            precision: precision.to_string(),
            scene,
            toolkit: env!("CARGO_PKG_VERSION").to_string(),
        }
    }

    /// Everything but the crop: parts that merge agree on this.
    pub fn render_settings(&self) -> String {
        format!(
            "full={}x{} samples={} seed={} precision={} scene={} toolkit={}",
            self.full.0,
            self.full.1,
            self.samples,
            self.seed,
            self.precision,
            self.scene,
            self.toolkit
        )
    }

    /// Parse the text written by `Display`.
    pub fn parse(text: &str) -> Result<Placement, PlacementError> {
        let get = |key: &'static str| {
            text.split_whitespace()
                .find_map(|w| w.strip_prefix(key)?.strip_prefix('='))
                .ok_or_else(|| PlacementError::Missing {
                    key,
                    text: text.to_string(),
                })
        };
        let bad = |key: &'static str, expected: &'static str| PlacementError::Invalid {
            key,
            expected,
            text: text.to_string(),
        };
        let full: ImageSize = get("full")?
            .parse()
            .map_err(|_| bad("full", "WIDTHxHEIGHT"))?;
        let (w, h) = (full.width, full.height);
        let crop =
            Region::parse_crop(get("crop")?, w, h).map_err(|source| PlacementError::Crop {
                text: text.to_string(),
                source,
            })?;
        Ok(Placement {
            full: (w, h),
            crop,
            samples: get("samples")?
                .parse()
                .map_err(|_| bad("samples", "a whole number"))?,
            seed: get("seed")?
                .parse()
                .map_err(|_| bad("seed", "a whole number"))?,
            precision: get("precision")?.to_string(),
            scene: get("scene")?.to_string(),
            toolkit: get("toolkit")?.to_string(),
        })
    }
}

/// Why a part's placement text cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlacementError {
    /// A key is missing.
    #[error("no {key}= in '{text}'")]
    Missing {
        /// The key.
        key: &'static str,
        /// The whole text.
        text: String,
    },
    /// A key's value is not what it must be.
    #[error("{key}= in '{text}': expected {expected}")]
    Invalid {
        /// The key.
        key: &'static str,
        /// What the value must be.
        expected: &'static str,
        /// The whole text.
        text: String,
    },
    /// The crop does not fit the full size.
    #[error("in '{text}': {source}")]
    Crop {
        /// The whole text.
        text: String,
        /// Why the crop does not fit.
        source: RegionError,
    },
}

impl fmt::Display for Placement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (w, h) = self.full;
        write!(
            f,
            "full={w}x{h} crop={} samples={} seed={} precision={} scene={} toolkit={}",
            self.crop, self.samples, self.seed, self.precision, self.scene, self.toolkit
        )
    }
}

/// FNV-1a (64 bits) of a scene file's bytes, in hex: the same file gives the same fingerprint on
/// every machine.
pub fn fingerprint(bytes: &[u8]) -> String {
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Why a part cannot be written or read.
#[derive(Debug, thiserror::Error)]
pub enum PartError {
    /// The file cannot be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The part file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Not a PNG, or a broken one.
    #[error("{}: not a readable PNG part: {message}", path.display())]
    Decode {
        /// The part file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// A PNG without (valid) placement metadata.
    #[error(
        "{}: no placement: expected a part written by `toolkit trace --tile` or `--crop` (a PNG with a tEXt '{KEYWORD}' chunk){}",
        path.display(),
        detail.as_ref().map(|d| format!("; {d}")).unwrap_or_default()
    )]
    NoPlacement {
        /// The part file.
        path: PathBuf,
        /// What was wrong with the metadata found, if any.
        detail: Option<PlacementError>,
    },
    /// Pixels that do not match the placement.
    #[error("{}: {message}", path.display())]
    Layout {
        /// The part file.
        path: PathBuf,
        /// What does not match.
        message: String,
    },
    /// Encoding failed.
    #[error("{}: cannot encode the part: {message}", path.display())]
    Encode {
        /// The part file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// Writing failed.
    #[error(transparent)]
    Write(#[from] ImageIoError),
    /// The full image the part belongs to is over the pixel limit.
    #[error(
        "{}: the full image {width}x{height} is {} pixels, over the limit of {max_pixels} (raise it with --max-pixels)",
        path.display(),
        u64::from(*width) * u64::from(*height)
    )]
    TooLarge {
        /// The part file.
        path: PathBuf,
        /// Full width.
        width: u32,
        /// Full height.
        height: u32,
        /// The limit.
        max_pixels: u64,
    },
}

/// Write `img` (the crop's pixels) as a part file at `path`, atomically.
pub fn write_part(path: &Path, img: &RgbImage, placement: &Placement) -> Result<(), PartError> {
    let encode = |message: png::EncodingError| PartError::Encode {
        path: path.to_path_buf(),
        message: message.to_string(),
    };
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, img.width(), img.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .add_text_chunk(KEYWORD.to_string(), placement.to_string())
        .map_err(encode)?;
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(img.as_raw()).map_err(encode)?;
    writer.finish().map_err(encode)?;
    io::write_atomically(path, &bytes)?;
    Ok(())
}

/// Read a part file: its placement and pixels, checked against each other. The placement is read
/// first: a part whose full image is over `max_pixels` is refused before its pixels are decoded.
pub fn read_part(path: &Path, max_pixels: u64) -> Result<(Placement, RgbImage), PartError> {
    let bytes = std::fs::read(path).map_err(|source| PartError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let decode = |e: png::DecodingError| PartError::Decode {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    // The pixels (at most the full image's, checked below) and room for the header's chunks.
    let limits = png::Limits {
        bytes: usize::try_from(max_pixels.saturating_mul(3).saturating_add(1 << 20))
            .unwrap_or(usize::MAX),
    };
    let mut reader = png::Decoder::new_with_limits(BufReader::new(Cursor::new(&bytes)), limits)
        .read_info()
        .map_err(decode)?;
    let info = reader.info();
    let text = info
        .uncompressed_latin1_text
        .iter()
        .find(|t| t.keyword == KEYWORD)
        .map(|t| t.text.clone());
    let (width, height) = (info.width, info.height);
    let no_placement = |detail| PartError::NoPlacement {
        path: path.to_path_buf(),
        detail,
    };
    let placement = Placement::parse(&text.ok_or_else(|| no_placement(None))?)
        .map_err(|d| no_placement(Some(d)))?;
    let (full_w, full_h) = placement.full;
    if u64::from(full_w) * u64::from(full_h) > max_pixels {
        return Err(PartError::TooLarge {
            path: path.to_path_buf(),
            width: full_w,
            height: full_h,
            max_pixels,
        });
    }
    let layout = |message: String| PartError::Layout {
        path: path.to_path_buf(),
        message,
    };
    if (width, height) != (placement.crop.width(), placement.crop.height()) {
        return Err(layout(format!(
            "the image is {width}x{height} but its crop {} is {}x{}",
            placement.crop,
            placement.crop.width(),
            placement.crop.height()
        )));
    }
    if reader.output_color_type() != (png::ColorType::Rgb, png::BitDepth::Eight) {
        return Err(layout(
            "expected 8-bit RGB pixels, as `toolkit trace` writes parts".to_string(),
        ));
    }
    let mut buf = vec![0; reader.output_buffer_size().unwrap_or(0)];
    reader.next_frame(&mut buf).map_err(decode)?;
    let img = RgbImage::from_raw(width, height, buf)
        .ok_or_else(|| layout("truncated pixel data".to_string()))?;
    Ok((placement, img))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAX: u64 = io::DEFAULT_MAX_PIXELS;

    fn placement() -> Placement {
        let crop = Region::new(2, 1, 5, 3, 8, 4).unwrap();
        Placement::new(
            (8, 4),
            crop,
            Sampling::new(4, 7).unwrap(),
            Precision::F64,
            fingerprint(b"a"),
        )
    }

    #[test]
    fn placement_text_round_trips() {
        let p = placement();
        let text = p.to_string();
        assert!(
            text.starts_with(
                "full=8x4 crop=2,1,5,3 samples=4 seed=7 precision=f64 scene=af63dc4c8601ec8c "
            ),
            "{text}"
        );
        assert_eq!(Placement::parse(&text).unwrap(), p);
        assert!(
            Placement::parse("full=8x4 samples=1")
                .unwrap_err()
                .to_string()
                .contains("crop=")
        );
        assert!(
            Placement::parse(
                "full=8x4 crop=0,0,9,1 samples=1 seed=0 precision=f32 scene=x toolkit=1"
            )
            .is_err()
        );
    }

    #[test]
    fn fingerprint_is_fnv1a() {
        // FNV-1a 64 of the empty string and of "a" (the published test vectors).
        assert_eq!(fingerprint(b""), "cbf29ce484222325");
        assert_eq!(fingerprint(b"a"), "af63dc4c8601ec8c");
    }

    #[test]
    fn parts_round_trip_and_plain_pngs_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.png");
        let img = RgbImage::from_fn(3, 2, |x, y| image::Rgb([x as u8, y as u8, 9]));
        write_part(&path, &img, &placement()).unwrap();
        let (p, back) = read_part(&path, MAX).unwrap();
        assert_eq!((p, back), (placement(), img.clone()));
        // The placement's full image is 8x4 = 32 pixels: refused at a limit of 31.
        let e = read_part(&path, 31).unwrap_err().to_string();
        assert!(
            e.ends_with(
                "the full image 8x4 is 32 pixels, over the limit of 31 (raise it with --max-pixels)"
            ),
            "{e}"
        );
        let plain = dir.path().join("plain.png");
        img.save(&plain).unwrap();
        let e = read_part(&plain, MAX).unwrap_err().to_string();
        assert!(e.contains("plain.png: no placement"), "{e}");
        let e = read_part(&dir.path().join("none.png"), MAX)
            .unwrap_err()
            .to_string();
        assert!(e.contains("none.png: cannot read"), "{e}");
        std::fs::write(&plain, b"not a png").unwrap();
        let e = read_part(&plain, MAX).unwrap_err().to_string();
        assert!(e.contains("plain.png: not a readable PNG"), "{e}");
    }
}
