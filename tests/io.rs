//! Image input and output through the binary: formats, depths, stdin/stdout, errors, atomicity.

use image::DynamicImage;

use crate::util::{Dir, open, row_rgb8, stderr_of, toolkit};

fn sample() -> DynamicImage {
    row_rgb8(&[[255, 0, 0], [0, 255, 0], [0, 0, 255], [10, 20, 30]])
}

#[test]
fn writes_every_format_by_extension_and_reads_it_back() {
    let dir = Dir::new();
    let input = dir.save("in.png", &sample());
    let exts = [
        "png", "jpg", "jpeg", "gif", "bmp", "tif", "tiff", "webp", "ppm", "pgm", "pam", "pnm",
        "tga", "qoi", "hdr", "exr",
    ];
    for ext in exts {
        let name = format!("out.{ext}");
        let out = toolkit(&dir)
            .args(["yuv-invert", &input, &name])
            .output()
            .unwrap();
        assert!(out.status.success(), "{ext}: {}", stderr_of(&out));
        let back = open(dir.path(&name));
        assert_eq!((back.width(), back.height()), (4, 1), "{ext}");
    }
    // Lossless 8-bit formats hold exactly what PNG holds.
    let png = open(dir.path("out.png")).to_rgb8();
    for ext in ["bmp", "tiff", "webp", "ppm", "tga", "qoi", "pam"] {
        assert_eq!(
            open(dir.path(&format!("out.{ext}"))).to_rgb8(),
            png,
            "{ext}"
        );
    }
}

#[test]
fn lossy_conversions_are_reported() {
    let dir = Dir::new();
    let img = DynamicImage::ImageRgba16(image::ImageBuffer::from_pixel(
        2,
        2,
        image::Rgba([1000u16, 2000, 3000, 4000]),
    ));
    let input = dir.save("in.png", &img);
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "out.jpg"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = stderr_of(&out);
    assert!(
        err.contains("JPEG has no alpha channel: alpha dropped"),
        "{err}"
    );
    assert!(err.contains("16-bit samples rounded to 8 bits"), "{err}");
}

#[test]
fn stdin_to_stdout_with_format() {
    let dir = Dir::new();
    let input = dir.save("in.png", &sample());
    let bytes = std::fs::read(&input).unwrap();
    let out = toolkit(&dir)
        .args(["yuv-invert", "-", "-", "--format", "bmp"])
        .write_stdin(bytes)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert_eq!(&out.stdout[..2], b"BM");
    let img = image::load_from_memory(&out.stdout).unwrap().to_rgb8();
    assert_eq!(img.get_pixel(0, 0).0, [0, 204, 204]);
}

#[test]
fn stdout_defaults_to_png() {
    let dir = Dir::new();
    let input = dir.save("in.png", &sample());
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "-"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(&out.stdout[1..4], b"PNG");
}

/// Run `yuv-invert IN out.png` where out.png already holds `keep`; assert the error and that
/// out.png is unchanged and no temporary file is left.
fn fails_and_keeps_output(dir: &Dir, args: &[&str], message: &str) {
    let keep = b"precious";
    std::fs::write(dir.path("out.png"), keep).unwrap();
    let out = toolkit(dir).arg("yuv-invert").args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = stderr_of(&out);
    assert!(
        err.starts_with("toolkit: ") && err.contains(message),
        "{args:?}: {err}"
    );
    assert_eq!(err.lines().count(), 1, "one-line error: {err}");
    assert_eq!(std::fs::read(dir.path("out.png")).unwrap(), keep);
    assert!(
        dir.names().iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        dir.names()
    );
}

#[test]
fn missing_input_is_a_clear_error() {
    let dir = Dir::new();
    fails_and_keeps_output(&dir, &["nope.png", "out.png"], "nope.png: no such file");
}

#[test]
fn corrupt_input_is_a_clear_error() {
    let dir = Dir::new();
    std::fs::write(
        dir.path("junk.png"),
        b"\x89PNG\r\n\x1a\nthis is not really a png",
    )
    .unwrap();
    fails_and_keeps_output(&dir, &["junk.png", "out.png"], "junk.png: cannot decode");
    std::fs::write(dir.path("text.txt"), b"hello").unwrap();
    fails_and_keeps_output(
        &dir,
        &["text.txt", "out.png"],
        "text.txt: not an image in a supported format",
    );
}

#[test]
fn truncated_input_is_a_clear_error() {
    let dir = Dir::new();
    let big = crate::util::row_rgb8(&vec![[1, 2, 3]; 5000]);
    let path = dir.save("big.png", &big);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(dir.path("cut.png"), &bytes[..bytes.len() / 2]).unwrap();
    fails_and_keeps_output(&dir, &["cut.png", "out.png"], "cut.png: cannot decode");
}

#[test]
fn unknown_output_extension_lists_the_supported_ones() {
    let dir = Dir::new();
    let input = dir.save("in.png", &sample());
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "out.xyz"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr_of(&out);
    assert!(
        err.contains("out.xyz: cannot tell the output format from extension '.xyz'"),
        "{err}"
    );
    assert!(
        err.contains(
            "png, jpg, jpeg, gif, bmp, tif, tiff, webp, ppm, pgm, pam, pnm, tga, qoi, hdr, exr"
        ),
        "{err}"
    );
    assert!(!dir.path("out.xyz").exists());
}

#[test]
fn images_over_the_pixel_limit_are_refused() {
    let dir = Dir::new();
    let input = dir.save("in.png", &DynamicImage::new_rgb8(100, 100));
    let arg_in = input.as_str();
    fails_and_keeps_output(
        &dir,
        &[arg_in, "out.png", "--max-pixels", "9999"],
        "image is 100x100 = 10000 pixels, over the decode limit of 9999",
    );
    toolkit(&dir)
        .args(["yuv-invert", arg_in, "ok.png", "--max-pixels", "10000"])
        .assert()
        .success();
}

#[test]
fn a_decompression_bomb_header_is_refused_before_allocation() {
    // A valid PNG header claiming 100000 x 100000 pixels (10^10, about 30 GB as RGB): refused from
    // the header, so the run is instant and allocates nothing.
    let dir = Dir::new();
    let mut png = Vec::new();
    png.extend_from_slice(b"\x89PNG\r\n\x1a\n");
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(b"IHDR");
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    png.extend_from_slice(&13u32.to_be_bytes());
    png.extend_from_slice(&ihdr);
    png.extend_from_slice(&crc32(&ihdr).to_be_bytes());
    // The decoder reads the header chunks up to the first image data: an empty IDAT and IEND.
    for chunk in [&b"IDAT"[..], b"IEND"] {
        png.extend_from_slice(&0u32.to_be_bytes());
        png.extend_from_slice(chunk);
        png.extend_from_slice(&crc32(chunk).to_be_bytes());
    }
    std::fs::write(dir.path("bomb.png"), &png).unwrap();
    fails_and_keeps_output(
        &dir,
        &["bomb.png", "out.png"],
        "image is 100000x100000 = 10000000000 pixels",
    );
}

/// CRC-32 (ISO 3309), as PNG chunks need.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                0xEDB8_8320 ^ (crc >> 1)
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn zero_size_images_are_refused() {
    let dir = Dir::new();
    std::fs::write(dir.path("empty.ppm"), b"P6\n0 5\n255\n").unwrap();
    let out = toolkit(&dir)
        .args(["yuv-invert", "empty.ppm", "out.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr_of(&out);
    assert!(
        err.contains("empty.ppm: image is 0x5: expected at least 1x1 pixels"),
        "{err}"
    );
}

#[test]
fn output_into_a_missing_directory_is_a_clear_error() {
    let dir = Dir::new();
    let input = dir.save("in.png", &sample());
    let out = toolkit(&dir)
        .args(["yuv-invert", &input, "no/such/dir/out.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("no/such/dir/out.png: cannot write"),
        "{}",
        stderr_of(&out)
    );
}

#[test]
fn replacing_an_output_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = Dir::new();
    let input = dir.save("in.png", &sample());
    std::fs::write(dir.path("out.png"), b"old").unwrap();
    std::fs::set_permissions(dir.path("out.png"), std::fs::Permissions::from_mode(0o640)).unwrap();
    toolkit(&dir)
        .args(["yuv-invert", &input, "out.png"])
        .assert()
        .success();
    let mode = std::fs::metadata(dir.path("out.png"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o640);
    assert_eq!(
        open(dir.path("out.png")).to_rgb8().get_pixel(0, 0).0,
        [0, 204, 204]
    );
}

#[test]
fn sixteen_bit_ppm_round_trips() {
    let dir = Dir::new();
    let img = DynamicImage::ImageRgb16(image::ImageBuffer::from_pixel(
        3,
        2,
        image::Rgb([1234u16, 40000, 65535]),
    ));
    let input = dir.save("in.png", &img);
    toolkit(&dir)
        .args(["yuv-invert", &input, "a.ppm", "--keep-luma"])
        .assert()
        .success();
    toolkit(&dir)
        .args(["yuv-invert", &input, "a.png", "--keep-luma"])
        .assert()
        .success();
    let ppm = open(dir.path("a.ppm"));
    let png = open(dir.path("a.png"));
    assert_eq!(ppm.as_rgb16().expect("16-bit PPM"), png.as_rgb16().unwrap());
}
