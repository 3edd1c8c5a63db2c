//! The lecture's YUV snippet, read from the lecture itself: its coefficients are ours, and its C,
//! compiled as written, gives exactly what `--truncate` gives, for all 2^24 colours.

use std::process::Command;

use image::{DynamicImage, RgbImage};
use toolkit::color::invert::{InvertOptions, Quantize, invert_image};
use toolkit::color::yuv::Matrix;

use crate::shared_dir;

/// The C code between the first pair of ``` fences of the lecture.
fn snippet() -> Option<String> {
    let text = std::fs::read_to_string(shared_dir()?.join("lecture/perspective-and-rays.txt"))
        .expect("lecture text");
    let mut parts = text.split("```");
    parts.next();
    Some(
        parts
            .next()
            .expect("a fenced C snippet in the lecture")
            .to_string(),
    )
}

/// The numeric literals of the line that starts with `prefix` (after `=`), in order, signed.
fn coefficients(code: &str, prefix: &str) -> Vec<f64> {
    let line = code
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starting with {prefix:?}"));
    let rhs = line.split_once('=').unwrap().1.trim_end_matches(';');
    // Terms look like `.299*r`, `- .289*g`, `+ 0*u`: sign, number, `*`, variable.
    let mut out = Vec::new();
    let mut sign = 1.0;
    let rhs = rhs.replace(" *", "*").replace("* ", "*");
    for token in rhs
        .replace('-', " - ")
        .replace('+', " + ")
        .split_whitespace()
    {
        match token {
            "-" => sign = -sign,
            "+" => {}
            t => {
                if let Some((num, _var)) = t.split_once('*') {
                    out.push(sign * num.parse::<f64>().unwrap());
                } else {
                    out.push(sign); // a bare variable, coefficient 1
                }
                sign = 1.0;
            }
        }
    }
    out
}

#[test]
fn the_lecture_coefficients_are_ours() {
    let Some(code) = snippet() else { return };
    let f = Matrix::Lecture.forward();
    assert_eq!(coefficients(&code, "float yp ="), f[0]);
    assert_eq!(coefficients(&code, "float u ="), f[1]);
    assert_eq!(coefficients(&code, "float v ="), f[2]);
    let inv = Matrix::Lecture.inverse();
    assert_eq!(coefficients(&code, "r = yp"), inv[0]);
    assert_eq!(coefficients(&code, "g = yp"), inv[1]);
    assert_eq!(coefficients(&code, "b = yp"), inv[2]);
}

/// An image holding every 24-bit colour once: pixel `i` (row-major) is colour `i`.
fn every_colour() -> RgbImage {
    RgbImage::from_fn(4096, 4096, |x, y| {
        let i = y * 4096 + x;
        image::Rgb([(i >> 16) as u8, (i >> 8) as u8, i as u8])
    })
}

/// Compile the lecture's snippet into a program that inverts every colour in the same order.
fn lecture_output(code: &str) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("lecture.c");
    let program = format!(
        "#include <stdio.h>\n\
         typedef struct {{ unsigned char r, g, b; }} Pixel;\n\
         static Pixel invert(Pixel p) {{\n{code}\nreturn p; }}\n\
         int main(int argc, char **argv) {{\n\
           FILE *f = fopen(argv[1], \"wb\");\n\
           for (unsigned i = 0; i < (1u << 24); i++) {{\n\
             Pixel p = {{ (unsigned char)(i >> 16), (unsigned char)(i >> 8), (unsigned char)i }};\n\
             p = invert(p); fwrite(&p, 3, 1, f);\n\
           }}\n\
           return fclose(f) != 0;\n\
         }}\n"
    );
    std::fs::write(&src, program).unwrap();
    let exe = dir.path().join("lecture");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(&cc)
        .args(["-O2", "-o"])
        .arg(&exe)
        .arg(&src)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{cc}`: {e}"));
    assert!(status.success(), "the lecture's C did not compile");
    let out = dir.path().join("out.bin");
    assert!(Command::new(&exe).arg(&out).status().unwrap().success());
    std::fs::read(out).unwrap()
}

#[test]
fn truncate_reproduces_the_lectures_c_bit_for_bit_and_rounding_is_at_most_one_level_above() {
    let Some(code) = snippet() else { return };
    let expected = lecture_output(&code);
    assert_eq!(expected.len(), 3 << 24);

    let mut truncated = DynamicImage::ImageRgb8(every_colour());
    let opts = InvertOptions {
        quantize: Quantize::Truncate,
        ..Default::default()
    };
    invert_image(&mut truncated, &opts).unwrap();
    let truncated = truncated.into_rgb8().into_raw();
    let mismatches = truncated
        .iter()
        .zip(&expected)
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(mismatches, 0, "samples differing from the lecture's C");

    // The default rounds the exact value: never below the C's truncation, at most one above.
    let mut rounded = DynamicImage::ImageRgb8(every_colour());
    invert_image(&mut rounded, &InvertOptions::default()).unwrap();
    let rounded = rounded.into_rgb8().into_raw();
    let mut diffs = [0u64; 2];
    for (&r, &c) in rounded.iter().zip(&expected) {
        let d = i32::from(r) - i32::from(c);
        assert!(d == 0 || d == 1, "rounded {r} vs C {c}");
        diffs[d as usize] += 1;
    }
    // Roughly half the samples have a fraction ≥ 0.5 (every grey-like 127.5 among them).
    let up = diffs[1] as f64 / (3u64 << 24) as f64;
    assert!((0.3..0.7).contains(&up), "{up}");
}
