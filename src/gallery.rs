//! The README's gallery: every picture in `samples/gallery/`, made by the same library calls the subcommands make, so `toolkit gallery DIR` regenerates them all.
//!
//! Each [`Entry`] names one PNG, says what it shows, and gives the `toolkit` commands that make
//! the same picture (or its panels). Side-by-side pictures are composed here, with the `image`
//! crate, and labelled with the crate's own small font ([`crate::plot::Canvas`]).
//!
//! Every picture but one is **deterministic**: the same bytes on every run and for any number of
//! threads (the renderer, the resampler and the ditherer each give the same result on any thread
//! count and CPU, as their own tests check). The exception is marked [`Entry::measured`]: the
//! trade-off chart plots times measured while it is made, so it differs from run to run and from
//! machine to machine, and says so on the picture.

use std::error::Error;

use image::{DynamicImage, Rgb, RgbImage, imageops};

use crate::dither::{self, DitherOptions, Method, Palette, PaletteChoice};
use crate::io::{self, OutputFormat, ReadOptions};
use crate::pattern::{self, Pattern, PatternOptions};
use crate::plot::Canvas;
use crate::project::{self, Wireframe};
use crate::resample::{self, Filter, FilterStudy, ResizeOptions};
use crate::trace;
use crate::tradeoff;

/// Whatever a step of a picture returns when it fails.
type Failure = Box<dyn Error + Send + Sync>;

/// One picture of the gallery.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Its name (`--only NAME`); the file is `NAME.png`.
    pub name: &'static str,
    /// One line saying what it shows (the README's caption).
    pub caption: &'static str,
    /// The `toolkit` commands that make the same picture or its panels, one per line.
    pub commands: &'static str,
    /// Whether it shows measured times, and so differs from run to run.
    pub measured: bool,
    make: fn() -> Result<RgbImage, Failure>,
}

impl Entry {
    /// The file name, `NAME.png`.
    pub fn file_name(&self) -> String {
        format!("{}.png", self.name)
    }
}

/// The course-style scene of the gallery, also committed as `samples/scenes/room.scn`.
pub const ROOM_SCENE: &str = include_str!("../samples/scenes/room.scn");

/// The palette and methods of the dithering picture.
const DITHER_PALETTE: &str = "pico8";
const DITHER_METHODS: [&str; 3] = ["floyd-steinberg", "bayer8", "blue-noise"];

/// Every picture, in the README's order.
pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "demo",
        caption: "The built-in demo scene, what `toolkit trace` renders with no scene file: mirror, \
                  glass, plastic and gold, a flat pyramid, three kinds of light, hard shadows.",
        commands: "toolkit trace -o demo.png",
        measured: false,
        make: demo,
    },
    Entry {
        name: "room",
        caption: "A course-format scene file (`samples/scenes/room.scn`): a box of flat \
                  triangles, a mirror ball, a glass ball and a glossy one under a spot light, \
                  4 jittered samples per pixel.",
        commands: "toolkit trace samples/scenes/room.scn -o room.png --samples 4",
        measured: false,
        make: room,
    },
    Entry {
        name: "dither",
        caption: "The colour wheel reduced to the 16-colour PICO-8 palette three ways: \
                  Floyd–Steinberg error diffusion, an 8×8 Bayer matrix and blue noise (in linear \
                  light, nearest colour in Oklab).",
        commands: "toolkit pattern wheel wheel.png --size 200x200\n\
                   toolkit dither wheel.png fs.png --palette pico8 --method floyd-steinberg\n\
                   toolkit dither wheel.png bayer.png --palette pico8 --method bayer8\n\
                   toolkit dither wheel.png blue.png --palette pico8 --method blue-noise",
        measured: false,
        make: dither_methods,
    },
    Entry {
        name: "zoneplate",
        caption: "A 1024² zone plate shrunk to 256²: nearest neighbour keeps false rings where \
                  the rings are finer than the output's pixels; the default Lanczos 3 in linear \
                  light turns them to flat grey and keeps the coarse rings.",
        commands: "toolkit pattern zoneplate zp.png --size 1024x1024\n\
                   toolkit resize zp.png nearest.png --size 256x256 --filter nearest\n\
                   toolkit resize zp.png lanczos3.png --size 256x256",
        measured: false,
        make: zoneplate,
    },
    Entry {
        name: "projections",
        caption: "The nine classical projections of a house: one-, two- and three-point \
                  perspective; orthographic, cavalier and cabinet; isometric, dimetric and \
                  trimetric.",
        commands: "toolkit project --draw projections.png --sheet --object house --size 320x240",
        measured: false,
        make: projections,
    },
    Entry {
        name: "kernels",
        caption: "Every resampling filter's kernel on shared axes: what `toolkit filters --plot` \
                  draws.",
        commands: "toolkit filters --plot kernels.png",
        measured: false,
        make: kernels,
    },
    Entry {
        name: "tradeoff",
        caption: "Measured, so it differs on every run: each filter's error against its time \
                  shrinking a zone plate 4x (`toolkit tradeoff resize --plot`).",
        commands: "toolkit tradeoff resize --plot tradeoff.png",
        measured: true,
        make: tradeoff_chart,
    },
];

/// Why a gallery picture cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum GalleryError {
    /// No picture has this name.
    #[error("unknown gallery image '{name}': expected one of {}", names().join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// A step of the picture failed.
    #[error("gallery image '{name}': {cause}")]
    Make {
        /// The picture.
        name: &'static str,
        /// What failed.
        cause: Failure,
    },
    /// The thread pool could not start.
    #[error("cannot start {threads} threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why not.
        message: String,
    },
}

/// The names of every picture, in order.
pub fn names() -> Vec<&'static str> {
    ENTRIES.iter().map(|e| e.name).collect()
}

/// The picture called `name` (with or without `.png`).
pub fn entry(name: &str) -> Result<&'static Entry, GalleryError> {
    let stem = name.strip_suffix(".png").unwrap_or(name);
    ENTRIES
        .iter()
        .find(|e| e.name == stem)
        .ok_or_else(|| GalleryError::Unknown {
            name: name.to_string(),
        })
}

/// Make `entry`'s picture, on a pool of `threads` threads (`None`: rayon's global pool).
pub fn render(entry: &Entry, threads: Option<usize>) -> Result<RgbImage, GalleryError> {
    let make = || {
        (entry.make)().map_err(|cause| GalleryError::Make {
            name: entry.name,
            cause,
        })
    };
    match threads {
        None => make(),
        Some(threads) => rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| GalleryError::Threads {
                threads,
                message: e.to_string(),
            })?
            .install(make),
    }
}

/// `entry`'s picture encoded as the PNG file the gallery commits (see [`encode`]).
pub fn png(entry: &Entry, threads: Option<usize>) -> Result<Vec<u8>, GalleryError> {
    encode(&render(entry, threads)?).map_err(|cause| GalleryError::Make {
        name: entry.name,
        cause,
    })
}

/// `img` as the smallest of the PNG layouts the crate writes that holds it exactly: 8-bit grey
/// when every pixel is grey, an indexed PNG (as `toolkit dither` writes) when it has at most 256
/// colours, otherwise RGB (as every other subcommand writes, so the demo's file is `toolkit
/// trace`'s). Deterministic: the palette is in order of first appearance.
pub fn encode(img: &RgbImage) -> Result<Vec<u8>, Failure> {
    let whole = |img: DynamicImage| -> Result<Vec<u8>, Failure> {
        Ok(io::encode_image(&img, OutputFormat::Png)?.0)
    };
    if img.pixels().all(|p| p[0] == p[1] && p[1] == p[2]) {
        return whole(DynamicImage::ImageLuma8(
            DynamicImage::ImageRgb8(img.clone()).into_luma8(),
        ));
    }
    let mut palette: Vec<[u8; 4]> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut indices = Vec::with_capacity(img.len() / 3);
    for p in img.pixels() {
        let next = palette.len();
        let i = *index.entry(p.0).or_insert(next);
        if i == next {
            if next == 256 {
                return whole(DynamicImage::ImageRgb8(img.clone()));
            }
            palette.push([p[0], p[1], p[2], 255]);
        }
        indices.push(i as u16);
    }
    let indexed = dither::IndexedImage::new(img.width(), img.height(), palette, indices);
    Ok(indexed.encode(dither::IndexedFormat::Png)?)
}

fn demo() -> Result<RgbImage, Failure> {
    trace_scene(&trace::scene::demo::scene(), 1)
}

fn room() -> Result<RgbImage, Failure> {
    let parsed = trace::parse::parse_str(
        ROOM_SCENE,
        "samples/scenes/room.scn",
        trace::parse::Options::default(),
    )?;
    trace_scene(&parsed.scene, 4)
}

/// What `toolkit trace` writes for `scene` with `--samples samples` (seed 0), as 8-bit RGB.
fn trace_scene(scene: &trace::scene::Scene, samples: u32) -> Result<RgbImage, Failure> {
    let rendered = trace::render::render(
        scene,
        &trace::render::RenderOptions {
            sampling: trace::camera::sampling::Sampling::new(samples, 0)?,
            ..Default::default()
        },
    )?;
    Ok(rendered.film.to_image(false).into_rgb8())
}

fn dither_methods() -> Result<RgbImage, Failure> {
    let wheel = pattern::render(
        Pattern::Wheel,
        PatternOptions {
            width: 200,
            height: 200,
            ..Default::default()
        },
    )?;
    let palette = Palette::resolve(DITHER_PALETTE, ReadOptions::default())?;
    let mut panels = Vec::new();
    for name in DITHER_METHODS {
        let method = Method::from_name(name).ok_or("unknown dithering method")?;
        let opts = DitherOptions {
            method,
            ..Default::default()
        };
        let (_, out) = dither::dither(&wheel, &PaletteChoice::Given(palette.clone()), &opts)?;
        panels.push((name.to_string(), out.to_image().into_rgb8()));
    }
    Ok(side_by_side(&panels, &format!("palette {DITHER_PALETTE}")))
}

fn zoneplate() -> Result<RgbImage, Failure> {
    let plate = pattern::render(
        Pattern::ZonePlate,
        PatternOptions {
            width: 1024,
            height: 1024,
            ..Default::default()
        },
    )?;
    let nearest = resample::resize(
        &plate,
        &ResizeOptions {
            filter: Some(Filter::Nearest),
            ..ResizeOptions::new(256, 256)
        },
    )?;
    let default = resample::resize(&plate, &ResizeOptions::new(256, 256))?;
    let panels = [
        ("nearest".to_string(), nearest.into_rgb8()),
        ("lanczos3 (default)".to_string(), default.into_rgb8()),
    ];
    Ok(side_by_side(&panels, "zone plate 1024 to 256"))
}

fn projections() -> Result<RgbImage, Failure> {
    let house = Wireframe::built_in("house").ok_or("no built-in house")?;
    Ok(project::sheet(&house, &[], 320, 240)?)
}

fn kernels() -> Result<RgbImage, Failure> {
    Ok(resample::plot_kernels(&Filter::ALL))
}

fn tradeoff_chart() -> Result<RgbImage, Failure> {
    let table = resample::filter_tradeoff(&FilterStudy::default())?;
    let chart = tradeoff::chart(&table);
    Ok(with_footer(
        chart,
        "measured: the times differ from run to run and machine to machine",
    ))
}

/// Paper, ink and spacing of the composed pictures.
const PAPER: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [40, 40, 40];
const GAP: u32 = 8;
const SCALE: u32 = 2;
/// Height of a label strip: the font's 5 rows at `SCALE`, with room above and below.
const STRIP: u32 = 5 * SCALE + 2 * GAP;

/// `panels` in a row on white, `GAP` apart, each named above it, with `title` below.
fn side_by_side(panels: &[(String, RgbImage)], title: &str) -> RgbImage {
    let width = panels.iter().map(|(_, p)| p.width() + GAP).sum::<u32>() + GAP;
    let tall = panels.iter().map(|(_, p)| p.height()).max().unwrap_or(0);
    let mut img = RgbImage::from_pixel(width, STRIP + tall + STRIP, Rgb(PAPER));
    let mut x = GAP;
    let mut labels = Vec::new();
    for (label, panel) in panels {
        imageops::replace(&mut img, panel, i64::from(x), i64::from(STRIP));
        labels.push((x, label.as_str()));
        x += panel.width() + GAP;
    }
    let mut canvas = Canvas::from_image(img);
    for (x, label) in labels {
        canvas.text((x, GAP), label, SCALE, INK);
    }
    canvas.text((GAP, STRIP + tall + GAP), title, SCALE, INK);
    canvas.into_image()
}

/// `img` with a strip of `note` below it.
fn with_footer(img: RgbImage, note: &str) -> RgbImage {
    let mut out = RgbImage::from_pixel(img.width(), img.height() + STRIP, Rgb(PAPER));
    imageops::replace(&mut out, &img, 0, 0);
    let mut canvas = Canvas::from_image(out);
    canvas.text((GAP, img.height() + GAP), note, SCALE, INK);
    canvas.into_image()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found_with_or_without_the_extension() {
        let names = names();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len());
        assert_eq!(entry("kernels.png").unwrap().name, "kernels");
        assert!(matches!(entry("nope"), Err(GalleryError::Unknown { .. })));
        assert_eq!(ENTRIES.iter().filter(|e| e.measured).count(), 1);
    }

    #[test]
    fn side_by_side_places_each_panel_below_its_label() {
        let red = RgbImage::from_pixel(10, 6, Rgb([255, 0, 0]));
        let blue = RgbImage::from_pixel(12, 4, Rgb([0, 0, 255]));
        let img = side_by_side(&[("a".into(), red), ("b".into(), blue)], "t");
        assert_eq!(img.dimensions(), (GAP + 10 + GAP + 12 + GAP, 2 * STRIP + 6));
        assert_eq!(img.get_pixel(GAP, STRIP).0, [255, 0, 0]);
        assert_eq!(img.get_pixel(GAP + 10 + GAP + 11, STRIP + 3).0, [0, 0, 255]);
        assert_eq!(img.get_pixel(GAP - 1, STRIP).0, PAPER);
    }
}
