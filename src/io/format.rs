//! The output formats this program writes, how they are named, and what pixel layouts each holds.

use std::path::Path;

/// An output format: chosen from the output file's extension or named with `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// PNG: 8 or 16 bits, grey or RGB, with or without alpha.
    Png,
    /// JPEG (quality 90): 8-bit grey or RGB, no alpha.
    Jpeg,
    /// GIF: 8-bit RGBA, quantised by the encoder to 256 colours.
    Gif,
    /// BMP: 8-bit grey or RGB, with or without alpha.
    Bmp,
    /// TIFF: 8 or 16 bits or 32-bit float, grey or RGB(A).
    Tiff,
    /// WebP, lossless: 8-bit grey or RGB, with or without alpha.
    WebP,
    /// Portable pixmap (`.ppm`): 8 or 16-bit RGB.
    Ppm,
    /// Portable graymap (`.pgm`): 8 or 16-bit grey.
    Pgm,
    /// Portable arbitrary map (`.pam`, `.pnm`): 8 or 16 bits, any channel count.
    Pam,
    /// Truevision TGA: 8-bit grey or RGB, with or without alpha.
    Tga,
    /// QOI: 8-bit RGB or RGBA.
    Qoi,
    /// Radiance HDR: 32-bit float RGB, values kept unclamped.
    Hdr,
    /// OpenEXR: 32-bit float RGB or RGBA, values kept unclamped.
    Exr,
}

/// Every accepted extension (or `--format` name) and the format it selects.
const NAMES: &[(&str, OutputFormat)] = &[
    ("png", OutputFormat::Png),
    ("jpg", OutputFormat::Jpeg),
    ("jpeg", OutputFormat::Jpeg),
    ("gif", OutputFormat::Gif),
    ("bmp", OutputFormat::Bmp),
    ("tif", OutputFormat::Tiff),
    ("tiff", OutputFormat::Tiff),
    ("webp", OutputFormat::WebP),
    ("ppm", OutputFormat::Ppm),
    ("pgm", OutputFormat::Pgm),
    ("pam", OutputFormat::Pam),
    ("pnm", OutputFormat::Pam),
    ("tga", OutputFormat::Tga),
    ("qoi", OutputFormat::Qoi),
    ("hdr", OutputFormat::Hdr),
    ("exr", OutputFormat::Exr),
];

impl OutputFormat {
    /// The format an extension or `--format` name stands for (case-insensitive).
    pub fn from_name(name: &str) -> Option<OutputFormat> {
        let lower = name.to_ascii_lowercase();
        NAMES.iter().find(|(n, _)| *n == lower).map(|&(_, f)| f)
    }

    /// The format of a path's extension.
    pub fn from_path(path: &Path) -> Option<OutputFormat> {
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(OutputFormat::from_name)
    }

    /// The accepted names, comma separated, for error messages and help.
    pub fn supported_list() -> String {
        NAMES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
    }

    /// Whether the format stores more than 8 bits per channel as integers.
    pub fn holds_16_bit(self) -> bool {
        matches!(
            self,
            OutputFormat::Png
                | OutputFormat::Tiff
                | OutputFormat::Ppm
                | OutputFormat::Pgm
                | OutputFormat::Pam
        )
    }

    /// Whether the format stores floating-point samples (unclamped linear values).
    pub fn holds_float(self) -> bool {
        matches!(
            self,
            OutputFormat::Tiff | OutputFormat::Hdr | OutputFormat::Exr
        )
    }

    /// Whether the format stores an alpha channel.
    pub fn holds_alpha(self) -> bool {
        !matches!(
            self,
            OutputFormat::Jpeg | OutputFormat::Ppm | OutputFormat::Pgm | OutputFormat::Hdr
        )
    }

    /// Whether the format stores a single grey channel (without expanding it to RGB).
    pub fn holds_grey(self) -> bool {
        !matches!(
            self,
            OutputFormat::Gif
                | OutputFormat::Ppm
                | OutputFormat::Qoi
                | OutputFormat::Hdr
                | OutputFormat::Exr
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extensions_are_case_insensitive() {
        assert_eq!(
            OutputFormat::from_path(Path::new("a/B.PNG")),
            Some(OutputFormat::Png)
        );
        assert_eq!(
            OutputFormat::from_path(Path::new("x.JpEg")),
            Some(OutputFormat::Jpeg)
        );
        assert_eq!(OutputFormat::from_path(Path::new("x.foo")), None);
        assert_eq!(OutputFormat::from_path(Path::new("noext")), None);
    }

    #[test]
    fn supported_list_names_every_format() {
        let list = OutputFormat::supported_list();
        for name in [
            "png", "jpg", "gif", "bmp", "tiff", "webp", "ppm", "tga", "qoi", "hdr", "exr",
        ] {
            assert!(list.contains(name), "{name} missing from {list}");
        }
    }
}
