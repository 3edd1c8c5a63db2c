//! `toolkit dither` and `toolkit palettes` through the binary: indexed output that decodes to
//! what `--stats` reports, colour counts whatever the bit depth, GIF limits, palette files and
//! their errors, custom matrices, transparency, determinism and atomic failure.

use image::{DynamicImage, Rgb, RgbImage, Rgba, RgbaImage};

use crate::util::{Dir, open, stderr_of, toolkit};

fn gradient() -> DynamicImage {
    RgbImage::from_fn(48, 32, |x, y| {
        Rgb([x as u8 * 5, y as u8 * 8, 255 - x as u8 * 5])
    })
    .into()
}

/// Run `toolkit dither in.png OUT ARGS` in a fresh directory; the directory and the output.
fn run(img: &DynamicImage, out: &str, args: &[&str]) -> (Dir, std::process::Output) {
    let dir = Dir::new();
    let input = dir.save("in.png", img);
    let output = toolkit(&dir)
        .args(["dither", &input, out])
        .args(args)
        .output()
        .unwrap();
    (dir, output)
}

fn ok(img: &DynamicImage, out: &str, args: &[&str]) -> (Dir, String) {
    let (dir, output) = run(img, out, args);
    assert!(output.status.success(), "{args:?}: {}", stderr_of(&output));
    (dir, String::from_utf8_lossy(&output.stdout).into_owned())
}

fn fails(img: &DynamicImage, out: &str, args: &[&str]) -> String {
    let (_, output) = run(img, out, args);
    assert_eq!(output.status.code(), Some(2), "{args:?} should fail");
    stderr_of(&output)
}

/// PNG header facts: colour type, bit depth, palette entries, tRNS present.
fn png_info(path: &std::path::Path) -> (png::ColorType, u8, usize, bool) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    (
        info.color_type,
        info.bit_depth as u8,
        info.palette.as_ref().map_or(0, |p| p.len() / 3),
        info.trns.is_some(),
    )
}

fn distinct(img: &DynamicImage) -> Vec<[u8; 4]> {
    let mut v: Vec<[u8; 4]> = img.to_rgba8().pixels().map(|p| p.0).collect();
    v.sort();
    v.dedup();
    v
}

#[test]
fn indexed_png_decodes_to_exactly_what_stats_reports() {
    let (dir, stdout) = ok(&gradient(), "out.png", &["--colors", "6", "--stats"]);
    assert_eq!(
        png_info(&dir.path("out.png")),
        (png::ColorType::Indexed, 4, 6, false)
    );
    let decoded = open(dir.path("out.png"));
    // Each "index colour pixels share" row of the report, against the decoded pixels.
    let rows: Vec<(String, u64)> = stdout
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() == 4 && w[1].starts_with('#'))
                .then(|| (w[1].to_string(), w[2].parse().unwrap()))
        })
        .collect();
    assert_eq!(rows.len(), 6, "{stdout}");
    for (hex, count) in &rows {
        let v = u32::from_str_radix(&hex[1..], 16).unwrap();
        let c = [(v >> 16) as u8, (v >> 8) as u8, v as u8];
        let n = decoded.to_rgb8().pixels().filter(|p| p.0 == c).count() as u64;
        assert_eq!(n, *count, "{hex}");
    }
    assert_eq!(rows.iter().map(|r| r.1).sum::<u64>(), 48 * 32);
    assert!(stdout.contains("perceptual error"), "{stdout}");
    // The same numbers as JSON.
    let (_, json) = ok(
        &gradient(),
        "out2.png",
        &["--colors", "6", "--stats", "--json"],
    );
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let entries = v["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 6);
    for (e, (hex, count)) in entries.iter().zip(&rows) {
        assert_eq!(
            (e["color"].as_str().unwrap(), e["pixels"].as_u64().unwrap()),
            (hex.as_str(), *count)
        );
    }
    assert_eq!(v["distinct_colors_used"], 6);
    // The text report's mean, to the 5 decimals it prints.
    let text_mean: f64 = stdout.split("mean ").nth(1).unwrap()[..7].parse().unwrap();
    let mean = v["delta_e_mean"].as_f64().unwrap();
    assert!(
        (mean - text_mean).abs() <= 5e-6 && mean > 0.0,
        "{mean} vs {text_mean}"
    );
}

#[test]
fn colors_n_never_gives_more_than_n_colours_whatever_the_bit_depth() {
    for n in ["2", "3", "5", "17"] {
        for out in ["out.png", "out.gif", "out.bmp"] {
            let (dir, _) = ok(&gradient(), out, &["--colors", n]);
            let got = distinct(&open(dir.path(out))).len();
            assert!(got <= n.parse().unwrap(), "{n} {out}: {got}");
            if out == "out.png" {
                let (_, depth, entries, _) = png_info(&dir.path(out));
                assert_eq!(entries, n.parse::<usize>().unwrap(), "{n}");
                assert_eq!(
                    depth,
                    [1, 2, 4, 8][["2", "3", "5", "17"].iter().position(|m| *m == n).unwrap()]
                );
            }
        }
    }
}

#[test]
fn gif_output_is_limited_to_256_colours() {
    let many: Vec<String> = (0..257).map(|i| format!("#{:06x}", i * 65)).collect();
    let err = fails(&gradient(), "out.gif", &["--palette", &many.join(",")]);
    assert!(
        err.contains("GIF holds at most 256 colours, the palette has 257"),
        "{err}"
    );
    // The same palette to PNG falls back to RGB.
    let (dir, _) = ok(
        &gradient(),
        "out.png",
        &["--palette", &many.join(","), "--method", "none"],
    );
    assert_eq!(png_info(&dir.path("out.png")).0, png::ColorType::Rgb);
    let (dir, _) = ok(&gradient(), "out.gif", &["--palette", "pico8"]);
    assert!(distinct(&open(dir.path("out.gif"))).len() <= 16);
}

#[test]
fn palette_files_inline_lists_and_palette_out_round_trip() {
    let dir = Dir::new();
    let input = dir.save("in.png", &gradient());
    for (file, out) in [
        ("p.gpl", "o1.png"),
        ("p.txt", "o2.png"),
        ("swatch.png", "o3.png"),
    ] {
        let st = toolkit(&dir)
            .args([
                "dither",
                &input,
                "first.png",
                "--colors",
                "8",
                "--palette-out",
                file,
            ])
            .output()
            .unwrap();
        assert!(st.status.success(), "{}", stderr_of(&st));
        let p = dir.path(file).to_string_lossy().into_owned();
        let st = toolkit(&dir)
            .args(["dither", &input, out, "--palette", &p])
            .output()
            .unwrap();
        assert!(st.status.success(), "{file}: {}", stderr_of(&st));
        // The palette read back gives the same image.
        assert_eq!(open(dir.path(out)), open(dir.path("first.png")), "{file}");
    }
    let gpl = std::fs::read_to_string(dir.path("p.gpl")).unwrap();
    assert!(gpl.starts_with("GIMP Palette\n"), "{gpl}");
    let (dir, _) = ok(
        &gradient(),
        "out.png",
        &["--palette", "#000000, #ffffff", "--method", "bayer4"],
    );
    assert_eq!(
        distinct(&open(dir.path("out.png"))),
        [[0, 0, 0, 255], [255, 255, 255, 255]]
    );
}

#[test]
fn bad_palette_files_name_the_line() {
    let dir = Dir::new();
    let input = dir.save("in.png", &gradient());
    std::fs::write(
        dir.path("bad.gpl"),
        "GIMP Palette\nName: x\n0 0 0\n255 255 zz white\n",
    )
    .unwrap();
    std::fs::write(dir.path("bad.txt"), "#000000\n#fff\n\n#00ff0\n").unwrap();
    for (file, want) in [
        (
            "bad.gpl",
            "bad.gpl:4:9: expected blue as a whole number from 0 to 255, found 'zz'",
        ),
        (
            "bad.txt",
            "bad.txt:4:1: expected a colour as #rrggbb (or #rgb), found '#00ff0'",
        ),
    ] {
        let p = dir.path(file).to_string_lossy().into_owned();
        let out = toolkit(&dir)
            .args(["dither", &input, "o.png", "--palette", &p])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = stderr_of(&out);
        assert!(err.contains(want), "{err}");
        assert!(!dir.path("o.png").exists());
    }
    let err = fails(&gradient(), "o.png", &["--palette", "nope"]);
    assert!(
        err.contains("--palette 'nope': not a built-in palette"),
        "{err}"
    );
    let err = fails(&gradient(), "o.png", &["--colors", "300"]);
    assert!(err.contains("--colors 300: expected 2 to 256"), "{err}");
    let err = fails(&gradient(), "o.png", &["--method", "bayer3"]);
    assert!(err.contains("unknown method 'bayer3'"), "{err}");
}

#[test]
fn custom_matrices_match_the_built_ins_and_report_errors() {
    let dir = Dir::new();
    let input = dir.save("in.png", &gradient());
    std::fs::write(
        dir.path("fs.txt"),
        "# Floyd-Steinberg\ndiffusion 16\n- * 7\n3 5 1\n",
    )
    .unwrap();
    std::fs::write(
        dir.path("b4.txt"),
        "threshold\n0 8 2 10\n12 4 14 6\n3 11 1 9\n15 7 13 5\n",
    )
    .unwrap();
    std::fs::write(dir.path("bad.txt"), "diffusion 16\n- * 7\n3 5\n").unwrap();
    std::fs::write(
        dir.path("fs.json"),
        "{\"kind\": \"diffusion\", \"divisor\": 16,\n \"rows\": [[\"-\", \"*\", 7], [3, 5, 1]]}",
    )
    .unwrap();
    std::fs::write(
        dir.path("bad.json"),
        "{\"kind\": \"diffusion\", \"divisor\": 16,\n \"rows\": [[\"-\", \"*\", 7], [3, 5]]}",
    )
    .unwrap();
    let run = |args: &[&str], out: &str| {
        let o = toolkit(&dir)
            .args(["dither", &input, out, "--palette", "cga"])
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr_of(&o));
        std::fs::read(dir.path(out)).unwrap()
    };
    assert_eq!(run(&["--matrix", "fs.txt"], "a.png"), run(&[], "b.png"));
    assert_eq!(run(&["--matrix", "fs.json"], "j.png"), run(&[], "b.png"));
    let o = toolkit(&dir)
        .args(["dither", &input, "e.png", "--matrix", "bad.json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr_of(&o).contains("bad.json:2:32: expected 3 entries, as in the first row, found 2"),
        "{}",
        stderr_of(&o)
    );
    assert_eq!(
        run(&["--matrix", "b4.txt"], "c.png"),
        run(&["--method", "bayer4"], "d.png")
    );
    let o = toolkit(&dir)
        .args(["dither", &input, "e.png", "--matrix", "bad.txt"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr_of(&o).contains("bad.txt:3:4: expected 3 entries, as in the first row"),
        "{}",
        stderr_of(&o)
    );
}

#[test]
fn transparency_becomes_the_trns_entry_and_the_gif_transparent_index() {
    let img: DynamicImage = RgbaImage::from_fn(16, 16, |x, y| {
        if x < 4 {
            Rgba([9, 9, 9, 0])
        } else {
            Rgba([x as u8 * 16, y as u8 * 16, 128, 255])
        }
    })
    .into();
    let (dir, _) = ok(&img, "out.png", &["--colors", "4"]);
    let (color, depth, entries, trns) = png_info(&dir.path("out.png"));
    assert_eq!(
        (color, depth, entries, trns),
        (png::ColorType::Indexed, 2, 4, true)
    );
    let px = open(dir.path("out.png")).to_rgba8();
    assert!(
        px.enumerate_pixels()
            .all(|(x, _, p)| (p.0[3] == 0) == (x < 4))
    );
    let (dir, _) = ok(&img, "out.gif", &["--colors", "4"]);
    let px = open(dir.path("out.gif")).to_rgba8();
    assert!(
        px.enumerate_pixels()
            .all(|(x, _, p)| (p.0[3] == 0) == (x < 4))
    );
    // --alpha-threshold 0 keeps every pixel opaque.
    let (dir, _) = ok(
        &img,
        "out.png",
        &["--colors", "4", "--alpha-threshold", "0"],
    );
    assert!(!png_info(&dir.path("out.png")).3);
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_failures_leave_the_output() {
    let a = ok(
        &gradient(),
        "o.png",
        &["--method", "random", "--seed", "3", "--palette", "gray4"],
    );
    let b = ok(
        &gradient(),
        "o.png",
        &["--method", "random", "--seed", "3", "--palette", "gray4"],
    );
    let bytes = |d: &Dir| std::fs::read(d.path("o.png")).unwrap();
    assert_eq!(bytes(&a.0), bytes(&b.0));
    let c = ok(
        &gradient(),
        "o.png",
        &["--method", "random", "--seed", "4", "--palette", "gray4"],
    );
    assert_ne!(bytes(&a.0), bytes(&c.0));
    // A failing run leaves an existing output untouched.
    let dir = Dir::new();
    let input = dir.save("in.png", &gradient());
    std::fs::write(dir.path("keep.gif"), b"old").unwrap();
    let many: Vec<String> = (0..300).map(|i| format!("#{:06x}", i)).collect();
    let o = toolkit(&dir)
        .args(["dither", &input, "keep.gif", "--palette", &many.join(",")])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(dir.path("keep.gif")).unwrap(), b"old");
}

#[test]
fn palettes_lists_the_builtins_and_plots_them() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["palettes", "--plot", "all.png"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "bw", "gray4", "gray16", "cga", "ega", "web216", "gameboy", "pico8", "c64",
    ] {
        assert!(
            text.lines()
                .any(|l| l.split_whitespace().next() == Some(name)),
            "{name}: {text}"
        );
    }
    let plot = open(dir.path("all.png")).to_rgb8();
    // Labelled: 16 swatches of 40 pixels per row; bw's band is first, under its title.
    assert_eq!(plot.width(), 16 * 40 + 8);
    assert_eq!(plot.get_pixel(4 + 18, 4 + 16 + 13).0, [0; 3]); // bw's first swatch
    assert_eq!(plot.get_pixel(4 + 40 + 18, 4 + 16 + 13).0, [255; 3]); // and its second
    let one = toolkit(&dir)
        .args(["palettes", "gameboy"])
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&one.stdout),
        "#0f380f\n#306230\n#8bac0f\n#9bbc0f\n"
    );
    let json = toolkit(&dir)
        .args(["palettes", "bw", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v[0]["colors"], serde_json::json!(["#000000", "#ffffff"]));
    let bad = toolkit(&dir).args(["palettes", "nope"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
}
