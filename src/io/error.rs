//! The one error type of image I/O: every variant names the file and says what was expected.

use std::path::PathBuf;

use super::location::Location;

/// Why an image could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ImageIoError {
    /// The input file does not exist.
    #[error("{0}: no such file")]
    NotFound(Location),
    /// The input could not be read from disk or standard input.
    #[error("{location}: cannot read: {source}")]
    Read {
        /// The input.
        location: Location,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The bytes are not an image in any supported format.
    #[error(
        "{0}: not an image in a supported format (expected PNG, JPEG, GIF, BMP, TIFF, WebP, PNM, TGA, QOI, HDR or OpenEXR)"
    )]
    UnknownInputFormat(Location),
    /// The decoder rejected the data (corrupt or truncated file, unsupported variant).
    #[error("{location}: cannot decode: {source}")]
    Decode {
        /// The input.
        location: Location,
        /// The decoder's reason.
        source: image::ImageError,
    },
    /// The image has no pixels.
    #[error("{location}: image is {width}x{height}: expected at least 1x1 pixels")]
    ZeroSize {
        /// The input.
        location: Location,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// The image has more pixels than the decode limit allows.
    #[error(
        "{location}: image is {width}x{height} = {pixels} pixels, over the decode limit of {max_pixels} (raise it with --max-pixels)"
    )]
    TooLarge {
        /// The input.
        location: Location,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// `width * height`.
        pixels: u64,
        /// The limit in force.
        max_pixels: u64,
    },
    /// The output extension (or `--format`) names no format this program writes.
    #[error("{location}: cannot tell the output format from {what}: expected one of {supported}")]
    UnknownOutputFormat {
        /// The output.
        location: Location,
        /// What was given: the extension, or that there was none.
        what: String,
        /// The supported extensions, comma separated.
        supported: String,
    },
    /// The encoder refused the image.
    #[error("{location}: cannot encode: {source}")]
    Encode {
        /// The output.
        location: Location,
        /// The encoder's reason.
        source: image::ImageError,
    },
    /// The output could not be written (directory missing, permissions, disk full).
    #[error("{location}: cannot write: {source}")]
    Write {
        /// The output.
        location: Location,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

impl ImageIoError {
    pub(crate) fn write(path: &std::path::Path, source: std::io::Error) -> Self {
        ImageIoError::Write {
            location: Location::File(PathBuf::from(path)),
            source,
        }
    }
}
