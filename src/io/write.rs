//! Encoding: fit the pixels to what the output format holds, encode into memory, then write the
//! bytes atomically (or to standard output).
//!
//! Integer formats hold sRGB-encoded samples and float formats (HDR, EXR, float TIFF) hold linear
//! light, as those formats are used in practice; crossing between the two applies the sRGB transfer
//! function (alpha is always linear and is only rescaled).

use std::io::{Cursor, Write};

use image::codecs::jpeg::JpegEncoder;
use image::codecs::pnm::{PnmEncoder, PnmSubtype, SampleEncoding};
use image::{ColorType, DynamicImage, ImageEncoder, ImageFormat};

use super::atomic::write_atomically;
use super::error::ImageIoError;
use super::format::OutputFormat;
use super::location::Location;
use crate::color::srgb;

/// JPEG quality (1..=100): high enough that the artefacts do not dominate a comparison.
const JPEG_QUALITY: u8 = 90;

/// What writing did, for the command to report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WriteReport {
    /// The format written.
    pub format: OutputFormat,
    /// The pixel layout written.
    pub color: ColorType,
    /// Information the format could not hold and that was dropped or narrowed, one line each.
    pub losses: Vec<String>,
}

/// Write `img` to a file (format from its extension unless `format` is given) or to standard
/// output (`format`, default PNG). The file is replaced atomically: on any error an existing file
/// is left as it was.
pub fn write_image(
    img: &DynamicImage,
    location: &Location,
    format: Option<OutputFormat>,
) -> Result<WriteReport, ImageIoError> {
    let format = match (format, location) {
        (Some(f), _) => f,
        (None, Location::Std) => OutputFormat::Png,
        (None, Location::File(path)) => {
            OutputFormat::from_path(path).ok_or_else(|| ImageIoError::UnknownOutputFormat {
                location: location.clone(),
                what: match path.extension() {
                    Some(ext) => format!("extension '.{}'", ext.to_string_lossy()),
                    None => "a name without an extension".to_string(),
                },
                supported: OutputFormat::supported_list(),
            })?
        }
    };
    let (bytes, report) = encode_image(img, format).map_err(|source| ImageIoError::Encode {
        location: location.clone(),
        source,
    })?;
    match location {
        Location::File(path) => write_atomically(path, &bytes)?,
        Location::Std => {
            let mut out = std::io::stdout().lock();
            out.write_all(&bytes)
                .and_then(|()| out.flush())
                .map_err(|source| ImageIoError::Write {
                    location: location.clone(),
                    source,
                })?;
        }
    }
    Ok(report)
}

/// Encode `img` as `format` into memory, converting its layout to one the format holds.
pub fn encode_image(
    img: &DynamicImage,
    format: OutputFormat,
) -> Result<(Vec<u8>, WriteReport), image::ImageError> {
    let (fitted, losses) = fit_layout(img, format);
    let mut buf = Cursor::new(Vec::new());
    match format {
        OutputFormat::Ppm | OutputFormat::Pgm if depth_of(fitted.color()) == Depth::U16 => {
            write_pnm16(&mut buf, &fitted, format == OutputFormat::Ppm)
        }
        OutputFormat::Ppm | OutputFormat::Pgm | OutputFormat::Pam => {
            let subtype = match format {
                OutputFormat::Ppm => PnmSubtype::Pixmap(SampleEncoding::Binary),
                OutputFormat::Pgm => PnmSubtype::Graymap(SampleEncoding::Binary),
                _ => PnmSubtype::ArbitraryMap,
            };
            PnmEncoder::new(&mut buf)
                .with_subtype(subtype)
                .write_image(
                    fitted.as_bytes(),
                    fitted.width(),
                    fitted.height(),
                    fitted.color().into(),
                )?;
        }
        OutputFormat::Jpeg => JpegEncoder::new_with_quality(&mut buf, JPEG_QUALITY).write_image(
            fitted.as_bytes(),
            fitted.width(),
            fitted.height(),
            fitted.color().into(),
        )?,
        _ => fitted.write_to(&mut buf, image_format(format))?,
    }
    let report = WriteReport {
        format,
        color: fitted.color(),
        losses,
    };
    Ok((buf.into_inner(), report))
}

/// 16-bit binary PPM (P6) or PGM (P5): a text header and big-endian samples (Netpbm's format).
/// `image` writes these subtypes at 8 bits only, and only PAM at 16, so this one layout is written
/// here rather than narrowing a 16-bit image for a format that holds 16 bits.
fn write_pnm16(buf: &mut Cursor<Vec<u8>>, img: &DynamicImage, rgb: bool) {
    let magic = if rgb { "P6" } else { "P5" };
    let out = buf.get_mut();
    out.extend_from_slice(format!("{magic}\n{} {}\n65535\n", img.width(), img.height()).as_bytes());
    let samples: Vec<u16> = if rgb {
        img.to_rgb16().into_raw()
    } else {
        img.to_luma16().into_raw()
    };
    for s in samples {
        out.extend_from_slice(&s.to_be_bytes());
    }
}

fn image_format(format: OutputFormat) -> ImageFormat {
    match format {
        OutputFormat::Png => ImageFormat::Png,
        OutputFormat::Jpeg => ImageFormat::Jpeg,
        OutputFormat::Gif => ImageFormat::Gif,
        OutputFormat::Bmp => ImageFormat::Bmp,
        OutputFormat::Tiff => ImageFormat::Tiff,
        OutputFormat::WebP => ImageFormat::WebP,
        OutputFormat::Ppm | OutputFormat::Pgm | OutputFormat::Pam => ImageFormat::Pnm,
        OutputFormat::Tga => ImageFormat::Tga,
        OutputFormat::Qoi => ImageFormat::Qoi,
        OutputFormat::Hdr => ImageFormat::Hdr,
        OutputFormat::Exr => ImageFormat::OpenExr,
    }
}

/// Sample storage classes, in the order of the layouts `image` has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Depth {
    U8,
    U16,
    F32,
}

fn depth_of(color: ColorType) -> Depth {
    match color.bytes_per_pixel() / color.channel_count() {
        1 => Depth::U8,
        2 => Depth::U16,
        _ => Depth::F32,
    }
}

/// Choose the layout `format` holds that is closest to `img`'s and convert to it, listing what
/// was lost on the way.
fn fit_layout(img: &DynamicImage, format: OutputFormat) -> (DynamicImage, Vec<String>) {
    let src = img.color();
    let name = format!("{format:?}").to_uppercase();
    let mut losses = Vec::new();

    let alpha = src.has_alpha() && format.holds_alpha();
    if src.has_alpha() && !alpha {
        losses.push(format!("{name} has no alpha channel: alpha dropped"));
    }
    let float_only = matches!(format, OutputFormat::Hdr | OutputFormat::Exr);
    let depth = match depth_of(src) {
        _ if float_only => Depth::F32,
        Depth::F32 if format.holds_float() => Depth::F32,
        Depth::F32 | Depth::U16 if format.holds_16_bit() => Depth::U16,
        _ => Depth::U8,
    };
    if src.has_color() && format == OutputFormat::Pgm {
        losses.push(format!("{name} holds grey only: colour converted to luma"));
    }
    // image writes BMP grey+alpha without the alpha, and TIFF grey+alpha and 16-bit PAM
    // grey+alpha not at all: those go out as RGBA.
    let grey_alpha_ok = match format {
        OutputFormat::Bmp | OutputFormat::Tiff => false,
        OutputFormat::Pam => depth == Depth::U8,
        _ => true,
    };
    let grey = format == OutputFormat::Pgm
        || (!src.has_color() && format.holds_grey() && (grey_alpha_ok || !alpha));
    let src_depth = depth_of(src);
    if src_depth == Depth::F32 && depth != Depth::F32 {
        losses.push(format!(
            "{name} holds integers: linear float samples clamped to [0, 1], sRGB-encoded and quantised to {} bits",
            if depth == Depth::U16 { 16 } else { 8 }
        ));
    } else if src_depth == Depth::U16 && depth == Depth::U8 {
        losses.push(format!(
            "{name} holds 8 bits: 16-bit samples rounded to 8 bits"
        ));
    }
    if format == OutputFormat::Jpeg {
        losses.push(format!("JPEG is lossy (quality {JPEG_QUALITY})"));
    }
    if format == OutputFormat::Gif {
        losses.push("GIF holds at most 256 colours: the encoder quantises".to_string());
    }

    let converted = match (depth, grey, alpha) {
        (Depth::F32, _, true) => to_float(img, true),
        (Depth::F32, _, false) => to_float(img, false),
        (Depth::U16, true, false) => DynamicImage::ImageLuma16(to_int(img).to_luma16()),
        (Depth::U16, true, true) => DynamicImage::ImageLumaA16(to_int(img).to_luma_alpha16()),
        (Depth::U16, false, false) => DynamicImage::ImageRgb16(to_int(img).to_rgb16()),
        (Depth::U16, false, true) => DynamicImage::ImageRgba16(to_int(img).to_rgba16()),
        (Depth::U8, true, false) => DynamicImage::ImageLuma8(to_int(img).to_luma8()),
        (Depth::U8, true, true) => DynamicImage::ImageLumaA8(to_int(img).to_luma_alpha8()),
        (Depth::U8, false, false) => DynamicImage::ImageRgb8(to_int(img).to_rgb8()),
        (Depth::U8, false, true) => DynamicImage::ImageRgba8(to_int(img).to_rgba8()),
    };
    (converted, losses)
}

/// A float image as integer sRGB (16-bit, so later narrowing rounds once); others unchanged.
fn to_int(img: &DynamicImage) -> std::borrow::Cow<'_, DynamicImage> {
    if depth_of(img.color()) != Depth::F32 {
        return std::borrow::Cow::Borrowed(img);
    }
    let mut rgba = img.to_rgba32f();
    for p in rgba.pixels_mut() {
        for c in &mut p.0[..3] {
            *c = srgb::encode(c.clamp(0.0, 1.0));
        }
    }
    std::borrow::Cow::Owned(DynamicImage::ImageRgba16(
        DynamicImage::ImageRgba32F(rgba).to_rgba16(),
    ))
}

/// Any image as linear float RGB(A): integer samples are sRGB-decoded, float ones kept.
fn to_float(img: &DynamicImage, alpha: bool) -> DynamicImage {
    let decode = depth_of(img.color()) != Depth::F32;
    let mut rgba = img.to_rgba32f();
    if decode {
        for p in rgba.pixels_mut() {
            for c in &mut p.0[..3] {
                *c = srgb::decode(*c);
            }
        }
    }
    let rgba = DynamicImage::ImageRgba32F(rgba);
    if alpha {
        rgba
    } else {
        DynamicImage::ImageRgb32F(rgba.to_rgb32f())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::read::{ReadOptions, read_image_from_bytes};

    const ALL: [OutputFormat; 13] = [
        OutputFormat::Png,
        OutputFormat::Jpeg,
        OutputFormat::Gif,
        OutputFormat::Bmp,
        OutputFormat::Tiff,
        OutputFormat::WebP,
        OutputFormat::Ppm,
        OutputFormat::Pgm,
        OutputFormat::Pam,
        OutputFormat::Tga,
        OutputFormat::Qoi,
        OutputFormat::Hdr,
        OutputFormat::Exr,
    ];

    /// One image of each layout `image` decodes to, with distinct sample values.
    fn layouts() -> Vec<DynamicImage> {
        let rgba16 = image::ImageBuffer::from_fn(5, 3, |x, y| {
            image::Rgba([
                (x * 13000 + 7) as u16,
                (y * 20000 + 11) as u16,
                (x * y * 4000 + 3) as u16,
                (65535 - x * 1000) as u16,
            ])
        });
        let base = DynamicImage::ImageRgba16(rgba16);
        vec![
            DynamicImage::ImageLuma8(base.to_luma8()),
            DynamicImage::ImageLumaA8(base.to_luma_alpha8()),
            DynamicImage::ImageRgb8(base.to_rgb8()),
            DynamicImage::ImageRgba8(base.to_rgba8()),
            DynamicImage::ImageLuma16(base.to_luma16()),
            DynamicImage::ImageLumaA16(base.to_luma_alpha16()),
            DynamicImage::ImageRgb16(base.to_rgb16()),
            base.clone(),
            DynamicImage::ImageRgb32F(base.to_rgb32f()),
            DynamicImage::ImageRgba32F(base.to_rgba32f()),
        ]
    }

    #[test]
    fn every_layout_encodes_to_every_format_and_decodes_back() {
        for img in layouts() {
            for format in ALL {
                let (bytes, report) = encode_image(&img, format)
                    .unwrap_or_else(|e| panic!("{:?} -> {format:?}: {e}", img.color()));
                let back = read_image_from_bytes(
                    &bytes,
                    &Location::parse(&format!("x.{format:?}").to_lowercase()),
                    ReadOptions::default(),
                )
                .unwrap_or_else(|e| panic!("{:?} -> {format:?} decode: {e}", img.color()));
                assert_eq!((back.width(), back.height()), (5, 3));
                // Lossless formats at the chosen layout give back exactly the fitted pixels.
                let lossless = !matches!(
                    format,
                    OutputFormat::Jpeg | OutputFormat::Gif | OutputFormat::Hdr
                );
                if lossless && report.losses.is_empty() {
                    let (fitted, _) = fit_layout(&img, format);
                    let same = if depth_of(fitted.color()) == Depth::F32 {
                        back.to_rgba32f().as_raw() == fitted.to_rgba32f().as_raw()
                    } else {
                        back.to_rgba16().as_raw() == fitted.to_rgba16().as_raw()
                    };
                    assert!(
                        same,
                        "{:?} -> {format:?} is not exact: {:?} vs {:?}",
                        img.color(),
                        &back.to_rgba16().as_raw()[..8],
                        &fitted.to_rgba16().as_raw()[..8]
                    );
                }
            }
        }
    }

    #[test]
    fn sixteen_bits_and_alpha_survive_png() {
        let img = &layouts()[7];
        let (bytes, report) = encode_image(img, OutputFormat::Png).unwrap();
        assert_eq!(report.color, ColorType::Rgba16);
        assert!(report.losses.is_empty());
        let back = read_image_from_bytes(&bytes, &Location::parse("x.png"), ReadOptions::default())
            .unwrap();
        assert_eq!(
            back.as_rgba16().unwrap().as_raw(),
            img.as_rgba16().unwrap().as_raw()
        );
    }

    #[test]
    fn jpeg_reports_dropped_alpha_and_depth() {
        let (_, report) = encode_image(&layouts()[7], OutputFormat::Jpeg).unwrap();
        assert_eq!(report.color, ColorType::Rgb8);
        assert!(report.losses.iter().any(|l| l.contains("alpha dropped")));
        assert!(report.losses.iter().any(|l| l.contains("8 bits")));
    }

    #[test]
    fn float_output_is_linear_light() {
        // sRGB 188/255 is linear 0.5 (within the 8-bit step).
        let img = DynamicImage::ImageRgb8(image::RgbImage::from_pixel(1, 1, image::Rgb([188; 3])));
        let (fitted, _) = fit_layout(&img, OutputFormat::Exr);
        let v = fitted.as_rgb32f().unwrap().get_pixel(0, 0).0[0];
        assert!((v - 0.5029).abs() < 1e-3, "{v}");
    }
}
