//! Palettes: a list of opaque 8-bit sRGB colours, and where they come from: a built-in name,
//! a GIMP `.gpl` file, a text file of `#rrggbb` lines, an image's distinct colours, or an inline
//! `#rrggbb,#rrggbb,…` list. Text is parsed with errors at `source:line:column`.
//!
//! Writing a palette back out (`.gpl`, hex text) lives here too, so what `--palette-out` writes
//! is exactly what `--palette` reads.
//!
//! Named `palettes`, not `palette`, so that inside `dither` the name never shadows the `palette`
//! colour crate.

use std::collections::HashSet;
use std::path::Path;

use image::DynamicImage;

use super::builtin::Builtin;
use super::error::{DitherError, tokens};
use crate::io::{self, Location, ReadOptions};

/// The most colours a palette may have: the nearest-colour tables are sized for this.
pub const MAX_COLORS: usize = 4096;

/// An ordered list of distinct-or-not opaque sRGB colours (duplicates are kept; the first of
/// equals wins every nearest-colour tie).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Palette {
    name: String,
    colors: Vec<[u8; 3]>,
}

impl Palette {
    /// A palette of 1 to [`MAX_COLORS`] colours.
    pub fn new(name: &str, colors: Vec<[u8; 3]>) -> Result<Palette, DitherError> {
        if colors.is_empty() {
            return Err(DitherError::EmptyPalette {
                source_name: name.to_string(),
            });
        }
        if colors.len() > MAX_COLORS {
            return Err(DitherError::TooManyColors {
                source_name: name.to_string(),
                count: colors.len(),
                max: MAX_COLORS,
            });
        }
        Ok(Palette {
            name: name.to_string(),
            colors,
        })
    }

    /// Resolve a `--palette` argument: a comma-separated or `#`-led colour list, a built-in
    /// name, or a file (`.gpl`, hex text, or any image). Images are read under `opts`.
    pub fn resolve(spec: &str, opts: ReadOptions) -> Result<Palette, DitherError> {
        let trimmed = spec.trim();
        if trimmed.contains(',') || trimmed.starts_with('#') {
            return parse_inline(trimmed);
        }
        if let Some(builtin) = Builtin::find(trimmed) {
            return Ok(builtin.palette());
        }
        let path = Path::new(spec);
        if !path.exists() {
            return Err(DitherError::UnknownPalette(spec.to_string()));
        }
        Palette::from_file(path, opts)
    }

    /// Read a palette file: GIMP `.gpl` (recognised by its header), an image (by its extension
    /// or by not being text), or hex text.
    pub fn from_file(path: &Path, opts: ReadOptions) -> Result<Palette, DitherError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| DitherError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let is_image_name = io::OutputFormat::from_path(path).is_some();
        match std::str::from_utf8(&bytes) {
            Ok(text) if !is_image_name => {
                if text.trim_start().starts_with("GIMP Palette") {
                    parse_gpl(&name, text)
                } else {
                    parse_hex_lines(&name, text)
                }
            }
            _ => {
                let img = io::read_image(&Location::File(path.to_path_buf()), opts)?;
                Palette::from_image(&name, &img)
            }
        }
    }

    /// The distinct colours of `img`'s pixels that are not fully transparent, in first-seen
    /// order (reading rows top to bottom).
    pub fn from_image(name: &str, img: &DynamicImage) -> Result<Palette, DitherError> {
        let rgba = img.to_rgba8();
        let mut seen = HashSet::new();
        let mut colors = Vec::new();
        for p in rgba.pixels().filter(|p| p.0[3] != 0) {
            let c = [p.0[0], p.0[1], p.0[2]];
            if seen.insert(c) {
                colors.push(c);
                if colors.len() > MAX_COLORS {
                    return Err(DitherError::TooManyColors {
                        source_name: name.to_string(),
                        count: count_distinct(&rgba),
                        max: MAX_COLORS,
                    });
                }
            }
        }
        Palette::new(name, colors)
    }

    /// Where the palette came from (a built-in name, a file, `--palette`, `generated`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The colours, in order.
    pub fn colors(&self) -> &[[u8; 3]] {
        &self.colors
    }

    /// How many colours.
    pub fn len(&self) -> usize {
        self.colors.len()
    }

    /// Always false: a palette has at least one colour.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The palette as a GIMP `.gpl` file.
    pub fn to_gpl(&self) -> String {
        let mut out = format!("GIMP Palette\nName: {}\nColumns: 16\n#\n", self.name);
        for &[r, g, b] in &self.colors {
            out += &format!("{r:3} {g:3} {b:3}\t{}\n", hex(&[r, g, b]));
        }
        out
    }

    /// The palette as `#rrggbb` lines.
    pub fn to_hex_lines(&self) -> String {
        self.colors.iter().map(|c| hex(c) + "\n").collect()
    }
}

impl Builtin {
    /// Its colours as a [`Palette`].
    pub fn palette(&self) -> Palette {
        Palette::new(self.name, self.rgb()).expect("built-in palettes are valid")
    }
}

/// `#rrggbb` of a colour.
pub fn hex(&[r, g, b]: &[u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn count_distinct(rgba: &image::RgbaImage) -> usize {
    let set: HashSet<[u8; 3]> = rgba
        .pixels()
        .filter(|p| p.0[3] != 0)
        .map(|p| [p.0[0], p.0[1], p.0[2]])
        .collect();
    set.len()
}

/// One colour written `#rrggbb`, `rrggbb`, `#rgb` or `rgb`.
fn parse_hex_color(token: &str) -> Option<[u8; 3]> {
    let digits = token.strip_prefix('#').unwrap_or(token);
    if !digits.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let v = u32::from_str_radix(digits, 16).ok()?;
    match digits.len() {
        6 => Some([(v >> 16) as u8, (v >> 8) as u8, v as u8]),
        3 => Some([
            (v >> 8) as u8 * 17,
            (v >> 4 & 15) as u8 * 17,
            (v & 15) as u8 * 17,
        ]),
        _ => None,
    }
}

const HEX_EXPECTED: &str = "a colour as #rrggbb (or #rgb)";

/// An inline list: `#000000,#ff0000, #fff` (commas, spaces allowed around them).
fn parse_inline(text: &str) -> Result<Palette, DitherError> {
    let source = "--palette";
    let mut colors = Vec::new();
    let mut at = 0;
    for item in text.split(',') {
        let token = item.trim();
        let start = at + (item.len() - item.trim_start().len());
        at += item.len() + 1;
        let color = parse_hex_color(token)
            .ok_or_else(|| DitherError::parse_at(source, 1, text, start, HEX_EXPECTED, token))?;
        colors.push(color);
    }
    Palette::new(source, colors)
}

/// A text file with one colour per line. Blank lines and comments (lines starting with `;`,
/// `//`, or `#` followed by a space or nothing) are skipped; text after the colour is a name.
fn parse_hex_lines(name: &str, text: &str) -> Result<Palette, DitherError> {
    let mut colors = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let comment = trimmed.starts_with(';')
            || trimmed.starts_with("//")
            || trimmed == "#"
            || trimmed.starts_with("# ")
            || trimmed.starts_with("#\t");
        if comment {
            continue;
        }
        let Some((at, token)) = tokens(line).next() else {
            continue;
        };
        let color = parse_hex_color(token)
            .ok_or_else(|| DitherError::parse_at(name, n + 1, line, at, HEX_EXPECTED, token))?;
        colors.push(color);
    }
    Palette::new(name, colors)
}

/// A GIMP palette: the `GIMP Palette` header, optional `Name:` and `Columns:` lines, `#`
/// comments, then `R G B [name]` lines with R, G, B from 0 to 255.
fn parse_gpl(name: &str, text: &str) -> Result<Palette, DitherError> {
    let mut colors = Vec::new();
    let mut lines = text
        .lines()
        .enumerate()
        .skip_while(|(_, l)| l.trim().is_empty());
    if let Some((n, line)) = lines.next()
        && line.trim() != "GIMP Palette"
    {
        let (at, found) = tokens(line).next().unwrap_or((0, ""));
        return Err(DitherError::parse_at(
            name,
            n + 1,
            line,
            at,
            "the header 'GIMP Palette'",
            found,
        ));
    }
    for (n, line) in lines {
        let trimmed = line.trim();
        if trimmed.is_empty()
            || trimmed.starts_with('#')
            || trimmed.starts_with("Name:")
            || trimmed.starts_with("Columns:")
        {
            continue;
        }
        let mut words = tokens(line);
        let mut channel = |what: &str| -> Result<u8, DitherError> {
            let (at, token) = words.next().unwrap_or((line.len(), ""));
            token.parse::<u8>().map_err(|_| {
                DitherError::parse_at(
                    name,
                    n + 1,
                    line,
                    at,
                    format!("{what} as a whole number from 0 to 255"),
                    token,
                )
            })
        };
        colors.push([channel("red")?, channel("green")?, channel("blue")?]);
    }
    Palette::new(name, colors)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(r: Result<Palette, DitherError>) -> String {
        r.unwrap_err().to_string()
    }

    #[test]
    fn gpl_parses_and_round_trips() {
        let text = "GIMP Palette\nName: two\nColumns: 2\n# comment\n  0   0   0\tBlack\n255 128 7 Orange-ish\n\n";
        let p = parse_gpl("t.gpl", text).unwrap();
        assert_eq!(p.colors(), &[[0, 0, 0], [255, 128, 7]]);
        assert_eq!(
            parse_gpl("t.gpl", &p.to_gpl()).unwrap().colors(),
            p.colors()
        );
    }

    #[test]
    fn gpl_errors_name_line_and_column() {
        assert_eq!(
            err(parse_gpl("p.gpl", "GIMP Palette\n0 0 0\n12 300 4\n")),
            "p.gpl:3:4: expected green as a whole number from 0 to 255, found '300'"
        );
        assert_eq!(
            err(parse_gpl("p.gpl", "GIMP Palette\n1 2\n")),
            "p.gpl:2:4: expected blue as a whole number from 0 to 255, found ''"
        );
        assert_eq!(
            err(parse_gpl("p.gpl", "\nGIMP Palet\n")),
            "p.gpl:2:1: expected the header 'GIMP Palette', found 'GIMP'"
        );
        assert_eq!(
            err(parse_gpl("p.gpl", "GIMP Palette\n# nothing\n")),
            "p.gpl: no colours: expected at least one"
        );
    }

    #[test]
    fn hex_lines_parse_with_comments_and_names() {
        let text =
            "; Paint.NET style comment\n// another\n# a comment\n#FF0000 red\n  00ff00\n#00f\n\n";
        let p = parse_hex_lines("p.hex", text).unwrap();
        assert_eq!(p.colors(), &[[255, 0, 0], [0, 255, 0], [0, 0, 255]]);
        assert_eq!(
            parse_hex_lines("x", &p.to_hex_lines()).unwrap(),
            Palette {
                name: "x".into(),
                ..p
            }
        );
        assert_eq!(
            err(parse_hex_lines("p.txt", "#000000\n\n  #12345g\n")),
            "p.txt:3:3: expected a colour as #rrggbb (or #rgb), found '#12345g'"
        );
    }

    #[test]
    fn inline_lists_and_their_errors() {
        let p = Palette::resolve("#000, #ffffff,#FF8000", ReadOptions::default()).unwrap();
        assert_eq!(p.colors(), &[[0; 3], [255; 3], [255, 128, 0]]);
        assert_eq!(
            err(Palette::resolve("#000000, #ff00", ReadOptions::default())),
            "--palette:1:10: expected a colour as #rrggbb (or #rgb), found '#ff00'"
        );
        assert_eq!(
            err(Palette::resolve("no-such-palette", ReadOptions::default())),
            "--palette 'no-such-palette': not a built-in palette, a colour list or a file (see `toolkit palettes`)"
        );
    }

    #[test]
    fn image_palettes_skip_transparent_pixels_and_keep_first_seen_order() {
        let img = image::RgbaImage::from_fn(3, 2, |x, y| match (x, y) {
            (0, 0) => image::Rgba([9, 9, 9, 255]),
            (1, 0) => image::Rgba([1, 2, 3, 0]),
            (_, 1) => image::Rgba([200, 0, 0, 128]),
            _ => image::Rgba([9, 9, 9, 255]),
        });
        let p = Palette::from_image("img", &img.into()).unwrap();
        assert_eq!(p.colors(), &[[9, 9, 9], [200, 0, 0]]);
    }

    #[test]
    fn size_limits() {
        assert!(Palette::new("x", vec![]).is_err());
        assert!(Palette::new("x", vec![[0; 3]; MAX_COLORS]).is_ok());
        assert_eq!(
            Palette::new("x", vec![[0; 3]; MAX_COLORS + 1])
                .unwrap_err()
                .to_string(),
            "x: 4097 colours: expected at most 4096"
        );
    }
}
