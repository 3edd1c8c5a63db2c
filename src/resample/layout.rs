//! Layout changes the resampling operations need before they filter: an alpha channel for an
//! image whose edges or background turn transparent, and colour for a grey image that meets a
//! coloured background. Depth is always kept (8, 16 bits or float), so nothing is lost.

use image::DynamicImage;

/// The image with an alpha channel (opaque) added if it has none, same depth.
pub(crate) fn with_alpha(img: &DynamicImage) -> DynamicImage {
    match img {
        DynamicImage::ImageLuma8(_) => img.to_luma_alpha8().into(),
        DynamicImage::ImageRgb8(_) => img.to_rgba8().into(),
        DynamicImage::ImageLuma16(_) => img.to_luma_alpha16().into(),
        DynamicImage::ImageRgb16(_) => img.to_rgba16().into(),
        DynamicImage::ImageRgb32F(_) => img.to_rgba32f().into(),
        _ => img.clone(),
    }
}

/// A grey image as RGB (with its alpha, same depth); colour images unchanged.
pub(crate) fn promote_to_rgb(img: &DynamicImage) -> DynamicImage {
    match img {
        DynamicImage::ImageLuma8(_) => img.to_rgb8().into(),
        DynamicImage::ImageLumaA8(_) => img.to_rgba8().into(),
        DynamicImage::ImageLuma16(_) => img.to_rgb16().into(),
        DynamicImage::ImageLumaA16(_) => img.to_rgba16().into(),
        _ => img.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayImage, Luma};

    #[test]
    fn alpha_and_colour_are_added_without_changing_samples() {
        let grey = DynamicImage::ImageLuma8(GrayImage::from_pixel(2, 1, Luma([77])));
        let with = with_alpha(&grey);
        assert_eq!(with.as_luma_alpha8().unwrap().get_pixel(1, 0).0, [77, 255]);
        let rgb = promote_to_rgb(&with);
        assert_eq!(rgb.as_rgba8().unwrap().get_pixel(0, 0).0, [77, 77, 77, 255]);
        let rgba = DynamicImage::new_rgba16(1, 1);
        assert_eq!(with_alpha(&rgba), rgba);
        assert_eq!(promote_to_rgb(&rgba), rgba);
    }
}
