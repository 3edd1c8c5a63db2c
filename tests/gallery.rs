//! `toolkit gallery`: the committed gallery is what the program makes, and the README and docs
//! point only at files that exist.

use std::path::{Path, PathBuf};

use toolkit::gallery::ENTRIES;

use crate::util::{Dir, open, stderr_of, toolkit};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: impl AsRef<Path>) -> Vec<u8> {
    let path = path.as_ref();
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn text(path: impl AsRef<Path>) -> String {
    String::from_utf8(read(path)).unwrap()
}

/// Run `toolkit gallery DIR ARGS` in `dir` and assert success.
fn gallery(dir: &Dir, args: &[&str]) {
    let out = toolkit(dir)
        .args(["gallery", "out", "-q"])
        .args(args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{args:?}: {}", stderr_of(&out));
}

/// `name` made in `dir/out` is byte for byte the committed file.
fn assert_committed(dir: &Dir, file: &str, how: &str) {
    let made = read(dir.path("out").join(file));
    let committed = read(repo().join("samples/gallery").join(file));
    assert!(
        made == committed,
        "samples/gallery/{file} differs from what `toolkit gallery {how}` makes: \
         regenerate it with `toolkit gallery samples/gallery --only {}`",
        file.trim_end_matches(".png")
    );
}

#[test]
fn deterministic_pictures_are_the_committed_files_on_one_thread() {
    let dir = Dir::new();
    gallery(&dir, &["--skip-measured", "--threads", "1"]);
    let deterministic: Vec<_> = ENTRIES.iter().filter(|e| !e.measured).collect();
    assert!(deterministic.len() >= 6);
    for e in deterministic {
        assert_committed(&dir, &e.file_name(), "--threads 1");
    }
    // The measured chart was left out.
    assert!(!dir.path("out/tradeoff.png").exists());
}

#[test]
fn composed_pictures_do_not_depend_on_the_thread_count() {
    let dir = Dir::new();
    gallery(&dir, &["--only", "dither,zoneplate", "--threads", "3"]);
    assert_eq!(
        std::fs::read_dir(dir.path("out")).unwrap().count(),
        2,
        "--only makes only what it names"
    );
    for file in ["dither.png", "zoneplate.png"] {
        assert_committed(&dir, file, "--threads 3");
    }
}

#[test]
fn the_demo_picture_is_the_file_toolkit_trace_writes() {
    let dir = Dir::new();
    toolkit(&dir)
        .args(["trace", "-q", "-o", "demo.png"])
        .assert()
        .success();
    assert!(read(dir.path("demo.png")) == read(repo().join("samples/gallery/demo.png")));
}

/// Where `toolkit gallery` puts panel `k` of a row of `width`-pixel panels: 8 pixels apart, below
/// a 26-pixel label strip.
fn panel(img: &image::RgbImage, k: u32, width: u32, height: u32) -> image::RgbImage {
    let x = 8 + k * (width + 8);
    image::imageops::crop_imm(img, x, 26, width, height).to_image()
}

#[test]
fn the_side_by_side_panels_are_what_the_commands_make() {
    let dir = Dir::new();
    let run = |args: &[&str]| toolkit(&dir).args(args).assert().success();
    let committed = |name: &str| open(repo().join("samples/gallery").join(name)).to_rgb8();
    run(&["pattern", "wheel", "wheel.png", "--size", "200x200"]);
    let dither = committed("dither.png");
    for (k, method) in ["floyd-steinberg", "bayer8", "blue-noise"]
        .iter()
        .enumerate()
    {
        run(&[
            "dither",
            "wheel.png",
            "d.png",
            "--palette",
            "pico8",
            "--method",
            method,
        ]);
        let made = open(dir.path("d.png")).to_rgb8();
        assert!(panel(&dither, k as u32, 200, 200) == made, "{method}");
    }
    run(&["pattern", "zoneplate", "zp.png", "--size", "1024x1024"]);
    let zoneplate = committed("zoneplate.png");
    for (k, filter) in [Some("nearest"), None].into_iter().enumerate() {
        let mut args = vec!["resize", "zp.png", "r.png", "--size", "256x256"];
        args.extend(filter.map(|f| ["--filter", f]).into_iter().flatten());
        run(&args);
        let made = open(dir.path("r.png")).to_rgb8();
        assert!(panel(&zoneplate, k as u32, 256, 256) == made, "{filter:?}");
    }
}

#[test]
fn the_measured_chart_is_made_and_marked() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["gallery", "out", "--only", "tradeoff"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(stderr_of(&out).contains("(measured)"));
    let chart = image::open(dir.path("out/tradeoff.png")).unwrap();
    assert!(chart.width() >= 400 && chart.height() >= 300);
    let list = toolkit(&dir).args(["gallery", "--list"]).output().unwrap();
    let list = String::from_utf8_lossy(&list.stdout).into_owned();
    assert!(list.contains("tradeoff.png (measured)"), "{list}");
    assert!(list.contains("demo.png (deterministic)"), "{list}");
}

#[test]
fn an_unknown_name_is_an_error_before_anything_is_written() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["gallery", "out", "--only", "kernels,nope"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr_of(&out);
    assert!(err.contains("unknown gallery image 'nope'"), "{err}");
    assert!(err.contains("demo, room"), "{err}");
    assert!(!dir.path("out").exists());
}

/// The targets of the Markdown links `[text](target)` and images `![alt](target)` in `md`.
fn link_targets(md: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let mut rest = md;
    while let Some(at) = rest.find("](") {
        rest = &rest[at + 2..];
        if let Some(end) = rest.find(')') {
            targets.push(rest[..end].trim().to_string());
        }
    }
    targets
}

/// The images `![alt](target)` and `<img src="target">` in `md`.
fn image_targets(md: &str) -> Vec<String> {
    let mut targets: Vec<String> = md
        .split("![")
        .skip(1)
        .filter_map(|s| {
            let start = s.find("](")? + 2;
            let end = start + s[start..].find(')')?;
            Some(s[start..end].trim().to_string())
        })
        .collect();
    for s in md.split("<img").skip(1) {
        if let Some(src) = s.split("src=\"").nth(1).and_then(|s| s.split('"').next()) {
            targets.push(src.to_string());
        }
    }
    targets
}

#[test]
fn every_image_the_readme_shows_is_in_the_repository() {
    let readme = text(repo().join("README.md"));
    let images = image_targets(&readme);
    assert!(images.len() >= 6, "{images:?}");
    for target in &images {
        assert!(
            !target.contains("://") && repo().join(target).is_file(),
            "README.md shows {target}, which is not a file in the repository"
        );
    }
    for e in ENTRIES {
        let path = format!("samples/gallery/{}", e.file_name());
        assert!(
            images.contains(&path),
            "README.md does not show {path}: {images:?}"
        );
    }
}

#[test]
fn the_gallery_readme_lists_every_picture_with_its_commands() {
    let list = text(repo().join("samples/gallery/README.md"));
    for e in ENTRIES {
        assert!(list.contains(&format!("`{}`", e.file_name())), "{}", e.name);
        for line in e.commands.lines() {
            assert!(list.contains(line.trim()), "{}: {line}", e.name);
        }
    }
}

/// Every Markdown file a reader of the repository meets: the README, BENCHMARKS, docs/ and the
/// samples' READMEs.
fn documents() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    let mut docs = vec![repo().join("README.md"), repo().join("BENCHMARKS.md")];
    walk(&repo().join("docs"), &mut docs);
    walk(&repo().join("samples"), &mut docs);
    docs
}

#[test]
fn relative_links_in_the_readme_and_docs_resolve_to_files() {
    let docs = documents();
    assert!(docs.len() >= 5, "{docs:?}");
    for doc in docs {
        let md = text(&doc);
        for target in link_targets(&md) {
            let path = target.split('#').next().unwrap_or_default();
            if path.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let resolved = doc.parent().unwrap().join(path).canonicalize();
            assert!(
                resolved.is_ok_and(|p| p.starts_with(repo().canonicalize().unwrap())),
                "{}: the link to {target} is not to a file in the repository",
                doc.display()
            );
        }
    }
}
