//! Assembling part files ([`crate::trace::film::part`]) into the whole image.
//!
//! Parts must agree on everything but their crop (full size, samples, seed, precision, scene,
//! version), must
//! not overlap, and must cover the image; each rule's error names the files involved. With
//! `allow_missing`, uncovered pixels are left transparent (alpha 0) instead, so a partial merge is
//! visibly partial. Pixels are copied, never recomputed: a complete merge equals the
//! single-process render byte for byte.

use std::path::PathBuf;

use image::{DynamicImage, RgbImage, RgbaImage};

use crate::trace::film::part::Placement;
use crate::trace::film::region::Region;

/// One part read from a file.
#[derive(Debug, Clone)]
pub struct Part {
    /// Where it came from (for error messages).
    pub path: PathBuf,
    /// Where it belongs.
    pub placement: Placement,
    /// Its pixels (the crop's size).
    pub pixels: RgbImage,
}

/// Why parts cannot be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no parts given: expected one or more part files")]
    NoParts,
    /// Two parts of different renders.
    #[error(
        "{}: {theirs} but {}: {ours}: parts of one image must agree on everything but their crop",
        other.display(),
        first.display()
    )]
    Mismatch {
        /// The first part.
        first: PathBuf,
        /// The first part's differing setting.
        ours: String,
        /// The disagreeing part.
        other: PathBuf,
        /// Its setting.
        theirs: String,
    },
    /// Two parts covering the same pixels.
    #[error("{} and {} overlap in {region} (crops {a_crop} and {b_crop})", a.display(), b.display())]
    Overlap {
        /// One part.
        a: PathBuf,
        /// Its crop.
        a_crop: Region,
        /// The other.
        b: PathBuf,
        /// Its crop.
        b_crop: Region,
        /// The shared rectangle.
        region: Region,
    },
    /// Pixels no part covers.
    #[error(
        "{count} of {total} pixels are in no part (all inside {bounds}; the first at x={x}, y={y}): expected parts covering the whole {width}x{height} image, or --allow-missing"
    )]
    Missing {
        /// Pixels uncovered.
        count: u64,
        /// Pixels in all.
        total: u64,
        /// The bounding rectangle of the uncovered pixels.
        bounds: Region,
        /// The first uncovered pixel, in row order.
        x: u32,
        /// Its row.
        y: u32,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// A full size beyond the pixel budget.
    #[error(
        "{}: the full image {width}x{height} is {} pixels, over the limit of {max_pixels} (raise it with --max-pixels)",
        path.display(),
        u64::from(*width) * u64::from(*height)
    )]
    TooLarge {
        /// The part claiming it.
        path: PathBuf,
        /// Full width.
        width: u32,
        /// Full height.
        height: u32,
        /// The limit.
        max_pixels: u64,
    },
}

/// A merged image.
#[derive(Debug, Clone)]
pub struct Merged {
    /// RGB when complete; RGBA with missing pixels transparent otherwise.
    pub image: DynamicImage,
    /// Pixels no part covered (0 unless `allow_missing`).
    pub missing: u64,
}

/// Assemble `parts` into the full image, of at most `max_pixels` pixels.
pub fn merge(parts: &[Part], allow_missing: bool, max_pixels: u64) -> Result<Merged, MergeError> {
    let first = parts.first().ok_or(MergeError::NoParts)?;
    let settings = first.placement.render_settings();
    for p in &parts[1..] {
        let theirs = p.placement.render_settings();
        if let Some((ours, theirs)) = settings
            .split_whitespace()
            .zip(theirs.split_whitespace())
            .find(|(a, b)| a != b)
        {
            return Err(MergeError::Mismatch {
                first: first.path.clone(),
                ours: ours.to_string(),
                other: p.path.clone(),
                theirs: theirs.to_string(),
            });
        }
    }
    let (width, height) = first.placement.full;
    if u64::from(width) * u64::from(height) > max_pixels {
        return Err(MergeError::TooLarge {
            path: first.path.clone(),
            width,
            height,
            max_pixels,
        });
    }
    for (i, a) in parts.iter().enumerate() {
        for b in &parts[i + 1..] {
            let (ra, rb) = (a.placement.crop, b.placement.crop);
            if let Some(region) = ra.intersection(&rb) {
                return Err(MergeError::Overlap {
                    a: a.path.clone(),
                    a_crop: ra,
                    b: b.path.clone(),
                    b_crop: rb,
                    region,
                });
            }
        }
    }
    let mut full = RgbaImage::new(width, height);
    for p in parts {
        let c = p.placement.crop;
        for (x, y, px) in p.pixels.enumerate_pixels() {
            let [r, g, b] = px.0;
            full.put_pixel(c.x0() + x, c.y0() + y, image::Rgba([r, g, b, 255]));
        }
    }
    let total = u64::from(width) * u64::from(height);
    let covered: u64 = parts.iter().map(|p| p.placement.crop.area()).sum();
    let missing = total - covered;
    if missing == 0 {
        return Ok(Merged {
            image: DynamicImage::ImageRgb8(DynamicImage::ImageRgba8(full).to_rgb8()),
            missing,
        });
    }
    if !allow_missing {
        let holes: Vec<(u32, u32)> = full
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0[3] == 0)
            .map(|(x, y, _)| (x, y))
            .collect();
        let (x, y) = holes[0];
        let min_x = holes.iter().map(|h| h.0).min().unwrap_or(x);
        let max_x = holes.iter().map(|h| h.0).max().unwrap_or(x);
        let max_y = holes.last().map_or(y, |h| h.1);
        return Err(MergeError::Missing {
            count: missing,
            total,
            bounds: Region::new(min_x, y, max_x + 1, max_y + 1, width, height)
                .expect("holes lie inside the image"),
            x,
            y,
            width,
            height,
        });
    }
    Ok(Merged {
        image: DynamicImage::ImageRgba8(full),
        missing,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAX: u64 = crate::io::DEFAULT_MAX_PIXELS;
    use crate::trace::camera::sampling::Sampling;
    use crate::trace::precision::Precision;

    /// A part of an 8×6 image holding `crop`, each pixel (x, y) = [x, y, 7] in full coordinates.
    fn part(name: &str, crop: &str) -> Part {
        let crop = Region::parse_crop(crop, 8, 6).unwrap();
        let pixels = RgbImage::from_fn(crop.width(), crop.height(), |x, y| {
            image::Rgb([(crop.x0() + x) as u8, (crop.y0() + y) as u8, 7])
        });
        Part {
            path: PathBuf::from(name),
            placement: Placement::new(
                (8, 6),
                crop,
                Sampling::default(),
                Precision::F32,
                "s".into(),
            ),
            pixels,
        }
    }

    #[test]
    fn parts_in_any_order_make_the_whole_image() {
        let parts = [
            part("c.png", "0,4,8,6"),
            part("a.png", "0,0,8,2"),
            part("b1.png", "0,2,3,4"),
            part("b2.png", "3,2,8,4"),
        ];
        let m = merge(&parts, false, MAX).unwrap();
        assert_eq!(m.missing, 0);
        let img = m.image.as_rgb8().expect("complete merges are RGB");
        assert!(
            img.enumerate_pixels()
                .all(|(x, y, p)| p.0 == [x as u8, y as u8, 7])
        );
    }

    #[test]
    fn overlaps_gaps_and_mismatches_are_errors_naming_files() {
        let e = merge(
            &[part("a.png", "0,0,8,4"), part("b.png", "0,3,8,6")],
            false,
            MAX,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("a.png and b.png overlap in 0,3,8,4"), "{e}");
        let e = merge(
            &[part("a.png", "0,0,8,2"), part("c.png", "0,4,8,6")],
            false,
            MAX,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains(
                "16 of 48 pixels are in no part (all inside 0,2,8,4; the first at x=0, y=2)"
            ),
            "{e}"
        );
        let mut other = part("d.png", "0,2,8,6");
        other.placement.samples = 4;
        let e = merge(&[part("a.png", "0,0,8,2"), other], false, MAX)
            .unwrap_err()
            .to_string();
        assert!(e.contains("d.png: samples=4 but a.png: samples=1"), "{e}");
        let mut other = part("d.png", "0,2,8,6");
        other.placement.full = (8, 7);
        let e = merge(&[part("a.png", "0,0,8,2"), other], false, MAX).unwrap_err();
        assert!(e.to_string().contains("full=8x7"), "{e}");
        assert_eq!(merge(&[], false, MAX).unwrap_err(), MergeError::NoParts);
        // The full 8x6 image is 48 pixels: a limit of 47 refuses it before any pixel is copied.
        let e = merge(&[part("a.png", "0,0,8,6")], false, 47).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.png: the full image 8x6 is 48 pixels, over the limit of 47 (raise it with --max-pixels)"
        );
        assert!(merge(&[part("a.png", "0,0,8,6")], false, 48).is_ok());
    }

    #[test]
    fn allow_missing_leaves_holes_transparent() {
        let m = merge(
            &[part("a.png", "0,0,8,2"), part("c.png", "2,4,8,6")],
            true,
            MAX,
        )
        .unwrap();
        assert_eq!(m.missing, 16 + 4);
        let img = m.image.as_rgba8().unwrap();
        assert_eq!(img.get_pixel(1, 1).0, [1, 1, 7, 255]);
        assert_eq!(img.get_pixel(1, 3).0[3], 0);
        assert_eq!(img.get_pixel(1, 5).0[3], 0);
        assert_eq!(img.get_pixel(2, 5).0, [2, 5, 7, 255]);
    }
}
