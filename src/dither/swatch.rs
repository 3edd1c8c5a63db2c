//! Palettes drawn as images: a grid of square swatches, for `--palette-out FILE.png` and
//! `toolkit palettes --plot`.

use image::{Rgb, RgbImage};

use super::palettes::{Palette, hex};
use crate::plot::Canvas;

/// Side of one swatch in pixels.
pub const CELL: u32 = 24;
/// Swatches per row before wrapping.
pub const COLUMNS: usize = 32;
/// Grey of the gaps between palettes.
const GAP_GREY: u8 = 128;

/// One palette as rows of up to [`COLUMNS`] swatches.
pub fn swatch(palette: &Palette) -> RgbImage {
    sheet(std::slice::from_ref(palette))
}

/// Several palettes, one below the other, separated by a half-cell grey gap.
pub fn sheet(palettes: &[Palette]) -> RgbImage {
    let rows = |p: &Palette| p.len().div_ceil(COLUMNS) as u32;
    let gap = CELL / 2;
    let width = palettes
        .iter()
        .map(|p| p.len().min(COLUMNS) as u32)
        .max()
        .unwrap_or(1)
        * CELL;
    let height = palettes.iter().map(|p| rows(p) * CELL).sum::<u32>()
        + gap * (palettes.len() as u32).saturating_sub(1);
    let mut img = RgbImage::from_pixel(width, height.max(1), Rgb([GAP_GREY; 3]));
    let mut top = 0;
    for p in palettes {
        for (i, &c) in p.colors().iter().enumerate() {
            let (cx, cy) = (
                (i % COLUMNS) as u32 * CELL,
                top + (i / COLUMNS) as u32 * CELL,
            );
            for y in cy..cy + CELL {
                for x in cx..cx + CELL {
                    img.put_pixel(x, y, Rgb(c));
                }
            }
        }
        top += rows(p) * CELL + gap;
    }
    img
}

/// Swatches per row of a [`labelled_sheet`].
pub const LABELLED_COLUMNS: usize = 16;
/// Width and height of one labelled cell: the swatch and its hex code under it.
const LABEL_CELL: (u32, u32) = (40, 36);
/// Height of the swatch part of a labelled cell.
const LABEL_SWATCH: u32 = 26;
/// Height of a palette's title line (scale-2 text and a margin).
const TITLE: u32 = 16;

/// Palettes for people: each band titled with its name and size, each swatch labelled with its
/// hex code (`RRGGBB`), on white paper. Not a palette image (text and paper add colours): the
/// plain [`sheet`] is the one to read back with `--palette`.
pub fn labelled_sheet(palettes: &[(&str, &Palette)]) -> RgbImage {
    let (cw, ch) = LABEL_CELL;
    let rows = |p: &Palette| p.len().div_ceil(LABELLED_COLUMNS) as u32;
    let width = LABELLED_COLUMNS as u32 * cw + 8;
    let height: u32 = palettes
        .iter()
        .map(|(_, p)| TITLE + rows(p) * ch + 6)
        .sum::<u32>()
        + 4;
    let mut canvas = Canvas::new(width, height, [255; 3]);
    let ink = [0; 3];
    let mut top = 4;
    for &(name, p) in palettes {
        canvas.text((4, top), &format!("{name} ({})", p.len()), 2, ink);
        top += TITLE;
        for (i, c) in p.colors().iter().enumerate() {
            let x = 4 + (i % LABELLED_COLUMNS) as u32 * cw;
            let y = top + (i / LABELLED_COLUMNS) as u32 * ch;
            // A thin grey frame so white and near-white swatches show on the paper.
            canvas.fill(
                (x as f64, y as f64),
                ((x + cw - 4) as f64, (y + LABEL_SWATCH) as f64),
                [160; 3],
            );
            canvas.fill(
                ((x + 1) as f64, (y + 1) as f64),
                ((x + cw - 5) as f64, (y + LABEL_SWATCH - 1) as f64),
                *c,
            );
            let label = &hex(c)[1..];
            canvas.text((x, y + LABEL_SWATCH + 3), label, 1, ink);
        }
        top += rows(p) * ch + 6;
    }
    canvas.into_image()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dither::builtin::Builtin;

    #[test]
    fn swatches_hold_the_colours_in_order() {
        let web = Builtin::find("web216").unwrap().palette();
        let img = swatch(&web);
        assert_eq!((img.width(), img.height()), (32 * CELL, 7 * CELL));
        assert_eq!(img.get_pixel(CELL + 3, 5).0, web.colors()[1]);
        assert_eq!(
            img.get_pixel(CELL * 7 + 1, CELL * 6 + 2).0,
            web.colors()[6 * 32 + 7]
        );
        let bw = Builtin::find("bw").unwrap().palette();
        let two = sheet(&[bw.clone(), bw]);
        assert_eq!(two.height(), 2 * CELL + CELL / 2);
        assert_eq!(two.get_pixel(CELL + 1, CELL * 2).0, [255; 3]);
    }

    #[test]
    fn labelled_swatches_carry_their_colour_and_a_label() {
        let pico = Builtin::find("pico8").unwrap().palette();
        let cga = Builtin::find("cga4").unwrap().palette();
        let img = labelled_sheet(&[("pico8", &pico), ("cga4", &cga)]);
        let (cw, ch) = LABEL_CELL;
        assert_eq!(img.width(), 16 * cw + 8);
        assert_eq!(img.height(), 4 + (TITLE + ch + 6) * 2);
        // Swatch 9 of pico8, in its middle; and the label under it has ink.
        let (x, y) = (4 + 9 * cw, 4 + TITLE);
        assert_eq!(
            img.get_pixel(x + cw / 2, y + LABEL_SWATCH / 2).0,
            pico.colors()[9]
        );
        let dark = |x0: u32, y0: u32, w: u32, h: u32| {
            (y0..y0 + h)
                .flat_map(|y| (x0..x0 + w).map(move |x| (x, y)))
                .filter(|&(x, y)| img.get_pixel(x, y).0[0] < 100)
                .count()
        };
        assert!(dark(x, y + LABEL_SWATCH + 3, cw, 5) > 10, "the hex label");
        assert!(dark(4, 4, 100, 10) > 20, "the title");
        // The second band starts after the first one's single row.
        let second = 4 + TITLE + ch + 6 + TITLE;
        assert_eq!(
            img.get_pixel(4 + 2 * cw + 10, second + 10).0,
            cga.colors()[2]
        );
    }
}
