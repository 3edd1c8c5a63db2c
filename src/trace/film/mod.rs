//! The film: linear, unclamped RGB per pixel, and its conversion to output images.
//!
//! 8-bit output quantises as the course's renderer does: clamp each channel to [0, 1], then
//! floor(v·255), no gamma (verified on the reference renders: ambient 0.1 → 25, background
//! 0.5 → 127; `docs/scene-format.md` §6 "Output image"). Float output (EXR, HDR) keeps the
//! values unclamped.

pub mod merge;
pub mod part;
pub mod region;
pub mod tiling;

use image::{DynamicImage, Rgb32FImage, RgbImage};

/// Linear RGB pixels, row 0 at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    pixels: Vec<[f32; 3]>,
}

/// The course's quantiser: clamp to [0, 1], then floor(v·255).
pub fn quantize(v: f32) -> u8 {
    // NaN clamps to NaN and `as u8` maps it to 0; the tracer never produces one.
    (v.clamp(0.0, 1.0) * 255.0) as u8
}

impl Film {
    /// A film from row-major pixels; `pixels.len()` must be `width·height`.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<[f32; 3]>) -> Film {
        assert_eq!(pixels.len(), width as usize * height as usize);
        Film {
            width,
            height,
            pixels,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The linear value of pixel (x, y).
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// 8-bit RGB, quantised as the course renderer does.
    pub fn to_rgb8(&self) -> RgbImage {
        let raw = self
            .pixels
            .iter()
            .flat_map(|p| p.map(quantize))
            .collect::<Vec<u8>>();
        RgbImage::from_raw(self.width, self.height, raw).expect("size matches")
    }

    /// Unclamped linear float RGB.
    pub fn to_rgb32f(&self) -> Rgb32FImage {
        let raw = self.pixels.iter().flatten().copied().collect::<Vec<f32>>();
        Rgb32FImage::from_raw(self.width, self.height, raw).expect("size matches")
    }

    /// The image to write: float when the format holds float samples, else 8-bit.
    pub fn to_image(&self, float: bool) -> DynamicImage {
        if float {
            DynamicImage::ImageRgb32F(self.to_rgb32f())
        } else {
            DynamicImage::ImageRgb8(self.to_rgb8())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantises_like_the_course() {
        assert_eq!(quantize(0.1), 25);
        assert_eq!(quantize(0.5), 127);
        assert_eq!(quantize(0.05), 12);
        assert_eq!(quantize(1.0), 255);
        assert_eq!(quantize(7.0), 255);
        assert_eq!(quantize(-0.2), 0);
        let f = Film::from_pixels(2, 1, vec![[0.1, 0.5, 2.0], [-1.0, 0.0, 0.999]]);
        assert_eq!(f.to_rgb8().into_raw(), vec![25, 127, 255, 0, 0, 254]);
        assert_eq!(f.to_rgb32f().into_raw()[2], 2.0);
    }
}
