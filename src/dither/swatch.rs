//! Palettes drawn as images: a grid of square swatches, for `--palette-out FILE.png` and
//! `toolkit palettes --plot`.

use image::{Rgb, RgbImage};

use super::palette::Palette;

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
}
