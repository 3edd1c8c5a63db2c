//! The part of the image a render covers: the whole film, a `--crop` rectangle, or tile K of N.
//!
//! Rectangles are half-open pixel ranges, `x0 ≤ x < x1`, `y0 ≤ y < y1`, in the full image's
//! coordinates (row 0 at the top), the convention of image slicing in most libraries, so the crops
//! of a split meet without gaps or overlap. Tiles are horizontal bands of whole rows, tile `k`
//! (0-based) of `n` covering rows `⌊k·h/n⌋ .. ⌊(k+1)·h/n⌋`: deterministic, any `n` up to the
//! height, band heights differing by at most one row.

use std::fmt;

/// A rectangle of pixels, `x0..x1` × `y0..y1` (half-open), never empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Region {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

/// Why a region cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegionError {
    /// `--crop` text that is not four integers.
    #[error("crop '{0}': expected x0,y0,x1,y1 (four whole numbers, x1 and y1 exclusive)")]
    Syntax(String),
    /// An empty or out-of-image rectangle.
    #[error(
        "crop {region}: expected 0 <= x0 < x1 <= {width} and 0 <= y0 < y1 <= {height} (the image is {width}x{height})"
    )]
    Outside {
        /// The rectangle as written.
        region: String,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// A tile index or count that does not split this image.
    #[error(
        "tile {index}/{count}: expected an index from 0 to count-1 and a count from 1 to the image height ({height} rows)"
    )]
    Tile {
        /// The tile asked for (0-based).
        index: u64,
        /// Tiles in all.
        count: u64,
        /// Image height.
        height: u32,
    },
}

impl Region {
    /// The rectangle `x0..x1` × `y0..y1`, checked against a `width × height` image.
    pub fn new(
        x0: u32,
        y0: u32,
        x1: u32,
        y1: u32,
        width: u32,
        height: u32,
    ) -> Result<Region, RegionError> {
        if x0 >= x1 || y0 >= y1 || x1 > width || y1 > height {
            return Err(RegionError::Outside {
                region: format!("{x0},{y0},{x1},{y1}"),
                width,
                height,
            });
        }
        Ok(Region { x0, y0, x1, y1 })
    }

    /// The whole `width × height` image (both at least 1).
    pub fn full(width: u32, height: u32) -> Region {
        Region {
            x0: 0,
            y0: 0,
            x1: width.max(1),
            y1: height.max(1),
        }
    }

    /// `--crop x0,y0,x1,y1` within a `width × height` image.
    pub fn parse_crop(text: &str, width: u32, height: u32) -> Result<Region, RegionError> {
        let v: Vec<u32> = text
            .split(',')
            .map(|p| p.trim().parse::<u32>())
            .collect::<Result<_, _>>()
            .map_err(|_| RegionError::Syntax(text.to_string()))?;
        let [x0, y0, x1, y1] = v[..] else {
            return Err(RegionError::Syntax(text.to_string()));
        };
        Region::new(x0, y0, x1, y1, width, height)
    }

    /// Tile `index` (0-based) of `count` bands of rows of a `width × height` image.
    pub fn tile(index: u64, count: u64, width: u32, height: u32) -> Result<Region, RegionError> {
        if count == 0 || count > u64::from(height) || index >= count {
            return Err(RegionError::Tile {
                index,
                count,
                height,
            });
        }
        let row = |k: u64| (k * u64::from(height) / count) as u32;
        Ok(Region {
            x0: 0,
            y0: row(index),
            x1: width,
            y1: row(index + 1),
        })
    }

    /// Left column (inclusive).
    pub fn x0(&self) -> u32 {
        self.x0
    }

    /// Top row (inclusive).
    pub fn y0(&self) -> u32 {
        self.y0
    }

    /// Right column (exclusive).
    pub fn x1(&self) -> u32 {
        self.x1
    }

    /// Bottom row (exclusive).
    pub fn y1(&self) -> u32 {
        self.y1
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Pixels covered.
    pub fn area(&self) -> u64 {
        u64::from(self.width()) * u64::from(self.height())
    }

    /// The overlap of two rectangles, if any.
    pub fn intersection(&self, o: &Region) -> Option<Region> {
        let r = Region {
            x0: self.x0.max(o.x0),
            y0: self.y0.max(o.y0),
            x1: self.x1.min(o.x1),
            y1: self.y1.min(o.y1),
        };
        (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
    }

    /// Whether the rectangle lies inside a `width × height` image.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.x1 <= width && self.y1 <= height
    }
}

impl fmt::Display for Region {
    /// `x0,y0,x1,y1`, the `--crop` syntax.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{},{}", self.x0, self.y0, self.x1, self.y1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_are_bands_that_cover_every_row_once() {
        for (h, n) in [(480, 4), (480, 7), (5, 5), (1, 1), (1081, 64)] {
            let mut next = 0;
            for k in 0..n {
                let t = Region::tile(k, n, 640, h).unwrap();
                assert_eq!((t.x0(), t.x1(), t.y0()), (0, 640, next));
                assert!(t.height() == h / n as u32 || t.height() == h / n as u32 + 1);
                next = t.y1();
            }
            assert_eq!(next, h);
        }
        assert_eq!(
            Region::tile(1, 4, 640, 480).unwrap().to_string(),
            "0,120,640,240"
        );
    }

    #[test]
    fn bad_tiles_and_crops_are_errors() {
        assert!(Region::tile(4, 4, 640, 480).is_err());
        assert!(Region::tile(0, 0, 640, 480).is_err());
        assert!(Region::tile(0, 481, 640, 480).is_err());
        let e = Region::parse_crop("0,0,641,10", 640, 480)
            .unwrap_err()
            .to_string();
        assert!(e.contains("x1 <= 640") && e.contains("640x480"), "{e}");
        assert!(Region::parse_crop("5,0,5,10", 640, 480).is_err(), "empty");
        assert!(matches!(
            Region::parse_crop("1,2,3", 640, 480),
            Err(RegionError::Syntax(_))
        ));
        assert!(matches!(
            Region::parse_crop("1,2,3,x", 640, 480),
            Err(RegionError::Syntax(_))
        ));
        assert!(matches!(
            Region::parse_crop("-1,2,3,4", 640, 480),
            Err(RegionError::Syntax(_))
        ));
        assert_eq!(Region::parse_crop(" 1, 2,3,4", 640, 480).unwrap().area(), 4);
    }

    #[test]
    fn intersections() {
        let a = Region::new(0, 0, 10, 10, 20, 20).unwrap();
        let b = Region::new(5, 8, 20, 20, 20, 20).unwrap();
        assert_eq!(a.intersection(&b).unwrap().to_string(), "5,8,10,10");
        let c = Region::new(10, 0, 20, 10, 20, 20).unwrap();
        assert_eq!(a.intersection(&c), None, "touching edges do not overlap");
    }
}
