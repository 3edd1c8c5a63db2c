//! Writing a palette to a file in the format its extension names (what `--palette-out` writes):
//! GIMP `.gpl`, `.png` swatches, and `#rrggbb` lines for anything else, so what is written can
//! be read back with `--palette` (the swatches as an image's distinct colours).

use std::path::Path;

use super::palettes::Palette;
use super::swatch::swatch;
use image::ImageError;

use crate::io::{self, OutputFormat};

/// The file format of a written palette.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaletteFormat {
    /// A GIMP palette (`.gpl`).
    Gpl,
    /// A PNG of square swatches ([`swatch`]).
    Swatches,
    /// One `#rrggbb` line per colour.
    HexLines,
}

impl PaletteFormat {
    /// The format `path`'s extension names (any case): `.gpl`, `.png`, else hex lines.
    pub fn from_path(path: &Path) -> PaletteFormat {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("gpl") => PaletteFormat::Gpl,
            Some("png") => PaletteFormat::Swatches,
            _ => PaletteFormat::HexLines,
        }
    }

    /// The file's bytes for `palette`; only the swatches' PNG encoding can fail.
    pub fn encode(self, palette: &Palette) -> Result<Vec<u8>, ImageError> {
        Ok(match self {
            PaletteFormat::Gpl => palette.to_gpl().into_bytes(),
            PaletteFormat::Swatches => {
                io::encode_image(&swatch(palette).into(), OutputFormat::Png)?.0
            }
            PaletteFormat::HexLines => palette.to_hex_lines().into_bytes(),
        })
    }
}
