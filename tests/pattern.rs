//! `toolkit pattern` through the binary, and the committed samples it made.

use crate::util::{Dir, open, stderr_of, toolkit};

#[test]
fn writes_each_pattern_at_the_requested_size() {
    let dir = Dir::new();
    for kind in ["zoneplate", "checkerboard", "ramp", "wheel"] {
        let name = format!("{kind}.png");
        toolkit(&dir)
            .args(["pattern", kind, &name, "--size", "64x32"])
            .assert()
            .success();
        let img = open(dir.path(&name));
        assert_eq!((img.width(), img.height()), (64, 32), "{kind}");
    }
    // The checkerboard at cell 8: the first cell is black, the next white.
    let c = open(dir.path("checkerboard.png")).to_rgb8();
    assert_eq!(c.get_pixel(0, 0).0, [0; 3]);
    assert_eq!(c.get_pixel(8, 0).0, [255; 3]);
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["pattern", "stripes", "x.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("expected one of zoneplate, checkerboard, ramp, wheel"));
    let out = toolkit(&dir)
        .args(["pattern", "ramp", "x.png", "--size", "0x10"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("expected WxH with positive integers"),
        "{}",
        stderr_of(&out)
    );
}

#[test]
fn committed_samples_are_what_the_program_makes() {
    // samples/README.md lists the command behind each sample; they must stay reproducible.
    let dir = Dir::new();
    let samples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("samples");
    for (name, args) in crate::SAMPLES {
        toolkit(&dir)
            .args(*args)
            .arg(dir.path(name))
            .assert()
            .success();
        let made = open(dir.path(name));
        let committed = open(samples.join(name));
        assert_eq!(
            made.as_bytes(),
            committed.as_bytes(),
            "{name} differs from `toolkit {}`",
            args.join(" ")
        );
    }
}
