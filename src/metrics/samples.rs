//! Reading any `DynamicImage` a row at a time as RGBA `f64`, in the two encodings the metrics use.
//!
//! The metrics never convert a whole image up front (`to_rgba32f` would cost 16 bytes a pixel and
//! round 16-bit samples through `f32`); they borrow the stored buffer and widen one row at a time.
//! Grey becomes R = G = B, a missing alpha is 1.0.

use std::borrow::Cow;

use image::DynamicImage;

use crate::color::srgb;

use super::error::MetricsError;

/// One pixel: red, green, blue, alpha.
pub(crate) type Rgba = [f64; 4];

/// The stored samples of one image, borrowed.
pub(crate) struct Samples<'a> {
    data: Data<'a>,
    /// Samples per pixel in `data`: 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA).
    channels: usize,
    width: usize,
    has_alpha: bool,
}

enum Data<'a> {
    U8(&'a [u8]),
    U16(&'a [u16]),
    /// Float samples, which this crate treats as linear light (see `crate::io`).
    F32(Cow<'a, [f32]>),
}

impl<'a> Samples<'a> {
    /// Borrow `img`'s samples.
    pub(crate) fn new(img: &'a DynamicImage) -> Self {
        use DynamicImage as D;
        let (data, channels) = match img {
            D::ImageLuma8(b) => (Data::U8(b.as_raw()), 1),
            D::ImageLumaA8(b) => (Data::U8(b.as_raw()), 2),
            D::ImageRgb8(b) => (Data::U8(b.as_raw()), 3),
            D::ImageRgba8(b) => (Data::U8(b.as_raw()), 4),
            D::ImageLuma16(b) => (Data::U16(b.as_raw()), 1),
            D::ImageLumaA16(b) => (Data::U16(b.as_raw()), 2),
            D::ImageRgb16(b) => (Data::U16(b.as_raw()), 3),
            D::ImageRgba16(b) => (Data::U16(b.as_raw()), 4),
            D::ImageRgb32F(b) => (Data::F32(Cow::Borrowed(b.as_raw())), 3),
            D::ImageRgba32F(b) => (Data::F32(Cow::Borrowed(b.as_raw())), 4),
            // `DynamicImage` is non-exhaustive: a future layout is read through a float copy.
            other => (Data::F32(Cow::Owned(other.to_rgba32f().into_raw())), 4),
        };
        Samples {
            data,
            channels,
            width: img.width() as usize,
            has_alpha: img.color().has_alpha(),
        }
    }

    /// Whether the image stores an alpha channel.
    pub(crate) fn has_alpha(&self) -> bool {
        self.has_alpha
    }

    /// Whether the samples are floats (linear light) rather than sRGB-encoded integers.
    pub(crate) fn is_float(&self) -> bool {
        matches!(self.data, Data::F32(_))
    }

    /// Row `y` as stored, normalised to [0, 1] (8-bit /255, 16-bit /65535, float as is). With
    /// `encode_float`, float colour samples are sRGB-encoded first, so that they compare like for
    /// like with an integer image; alpha is never encoded.
    pub(crate) fn encoded_row(&self, y: usize, encode_float: bool, out: &mut [Rgba]) {
        let u8_norm = |v: u8| f64::from(v) / 255.0;
        let u16_norm = |v: u16| f64::from(v) / 65535.0;
        match &self.data {
            Data::U8(d) => self.widen(d, y, out, u8_norm, u8_norm),
            Data::U16(d) => self.widen(d, y, out, u16_norm, u16_norm),
            Data::F32(d) if encode_float => {
                self.widen(d, y, out, |v| f64::from(srgb::encode(v)), f64::from)
            }
            Data::F32(d) => self.widen(d, y, out, f64::from, f64::from),
        }
    }

    /// Row `y` in linear light with straight alpha: integer colour samples sRGB-decoded (8-bit
    /// through the exact table), floats as is; alpha is linear already and only normalised.
    pub(crate) fn linear_row(&self, y: usize, out: &mut [Rgba]) {
        match &self.data {
            Data::U8(d) => {
                let table = srgb::decode_table_u8();
                let colour = |v: u8| f64::from(table[usize::from(v)]);
                self.widen(d, y, out, colour, |v| f64::from(v) / 255.0)
            }
            Data::U16(d) => {
                let colour = |v: u16| f64::from(srgb::decode(f32::from(v) / 65535.0));
                self.widen(d, y, out, colour, |v| f64::from(v) / 65535.0)
            }
            Data::F32(d) => self.widen(d, y, out, f64::from, f64::from),
        }
    }

    /// Copy row `y` of `data` into `out` through `colour` and `alpha`, expanding grey to R = G = B
    /// and adding an opaque alpha where there is none.
    fn widen<T: Copy>(
        &self,
        data: &[T],
        y: usize,
        out: &mut [Rgba],
        colour: impl Fn(T) -> f64,
        alpha: impl Fn(T) -> f64,
    ) {
        let n = self.channels;
        let row = &data[y * self.width * n..(y + 1) * self.width * n];
        for (p, s) in out.iter_mut().zip(row.chunks_exact(n)) {
            *p = match *s {
                [v] => [colour(v), colour(v), colour(v), 1.0],
                [v, a] => [colour(v), colour(v), colour(v), alpha(a)],
                [r, g, b] => [colour(r), colour(g), colour(b), 1.0],
                [r, g, b, a] => [colour(r), colour(g), colour(b), alpha(a)],
                _ => unreachable!("1 to 4 samples per pixel"),
            };
        }
    }
}

/// The common size of `a` and `b` as `(width, height)`, or why they cannot be compared.
pub(crate) fn common_size(
    a: &DynamicImage,
    b: &DynamicImage,
) -> Result<(usize, usize), MetricsError> {
    let (sa, sb) = ((a.width(), a.height()), (b.width(), b.height()));
    if sa != sb {
        return Err(MetricsError::SizeMismatch { a: sa, b: sb });
    }
    if sa.0 == 0 || sa.1 == 0 {
        return Err(MetricsError::Empty {
            width: sa.0,
            height: sa.1,
        });
    }
    Ok((sa.0 as usize, sa.1 as usize))
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayAlphaImage, LumaA, Rgb, Rgb32FImage, RgbImage};

    #[test]
    fn grey_alpha_widens_to_rgb_and_keeps_alpha() {
        let img = DynamicImage::ImageLumaA8(GrayAlphaImage::from_pixel(2, 1, LumaA([51, 102])));
        let s = Samples::new(&img);
        let mut row = [[0.0; 4]; 2];
        s.encoded_row(0, false, &mut row);
        assert_eq!(row[1], [0.2, 0.2, 0.2, 0.4]);
        s.linear_row(0, &mut row);
        let lin = f64::from(srgb::decode_table_u8()[51]);
        assert_eq!(row[0], [lin, lin, lin, 0.4]);
        assert!(s.has_alpha() && !s.is_float());
    }

    #[test]
    fn sixteen_bit_and_float_rows() {
        let img =
            DynamicImage::ImageRgb16(image::ImageBuffer::from_pixel(1, 1, Rgb([65535, 0, 13107])));
        let mut row = [[0.0; 4]; 1];
        Samples::new(&img).encoded_row(0, false, &mut row);
        assert_eq!(row[0], [1.0, 0.0, 0.2, 1.0]);

        let img = DynamicImage::ImageRgb32F(Rgb32FImage::from_pixel(1, 1, Rgb([0.5, 2.0, 0.0])));
        let s = Samples::new(&img);
        s.encoded_row(0, false, &mut row);
        assert_eq!(row[0], [0.5, 2.0, 0.0, 1.0]);
        s.encoded_row(0, true, &mut row);
        assert!((row[0][0] - 0.735_357).abs() < 1e-5, "{:?}", row[0]);
        s.linear_row(0, &mut row);
        assert_eq!(row[0], [0.5, 2.0, 0.0, 1.0]);
    }

    #[test]
    fn sizes_must_match_and_be_non_zero() {
        let a = DynamicImage::ImageRgb8(RgbImage::new(4, 3));
        let b = DynamicImage::ImageRgb8(RgbImage::new(3, 4));
        assert_eq!(common_size(&a, &a), Ok((4, 3)));
        assert_eq!(
            common_size(&a, &b),
            Err(MetricsError::SizeMismatch {
                a: (4, 3),
                b: (3, 4)
            })
        );
        let e = DynamicImage::ImageRgb8(RgbImage::new(0, 3));
        assert_eq!(
            common_size(&e, &e),
            Err(MetricsError::Empty {
                width: 0,
                height: 3
            })
        );
    }
}
