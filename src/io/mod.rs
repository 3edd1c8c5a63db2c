//! Image input and output shared by every subcommand.
//!
//! Reading decodes any of the formats `image` is built with here (PNG, JPEG, GIF, BMP, TIFF, WebP,
//! PNM, TGA, QOI, HDR, OpenEXR) from a file or standard input, refusing images over a pixel budget
//! *before* the decoder allocates (the header is read first, then the decoder runs under
//! `image::Limits`), so a decompression bomb costs nothing.
//!
//! Writing picks the format from the output extension (or an explicit [`OutputFormat`] for stdout),
//! converts the pixels to the nearest layout the format can hold (keeping 16 bits and alpha where it
//! can, and reporting what it had to drop), encodes into memory and only then replaces the target
//! through a temporary file and a rename ([`atomic`]), so a failed run never truncates or destroys
//! an existing file.
//!
//! Pixel maths lives elsewhere: this module never changes a sample value except when a format
//! forces a narrower layout (16 → 8 bits, float → integer, alpha dropped), and then it says so.

mod atomic;
mod error;
mod format;
mod location;
mod read;
mod size;
mod write;

pub use atomic::write_atomically;
pub use error::ImageIoError;
pub use format::OutputFormat;
pub use location::Location;
pub use read::{DEFAULT_MAX_PIXELS, ReadOptions, read_image, read_image_from_bytes};
pub use size::{ByteCountError, ImageSize, SizeError, parse_byte_count, parse_size};
pub use write::{WriteReport, encode_image, write_image};
