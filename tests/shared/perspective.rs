//! The projection maths against the course material: the lecture's focal-length table, and the
//! course camera against the instructor's reference render of `triangle.scn`.

use glam::DVec3;
use toolkit::project::{Axis, Camera, Sensor, fov_deg};

use crate::shared_dir;

/// Every "- 18mm = 67° v.f.o.v." line of the lecture is reproduced after rounding.
#[test]
fn lecture_focal_length_table() {
    let Some(dir) = shared_dir() else { return };
    let text = std::fs::read_to_string(dir.join("lecture/perspective-and-rays.txt")).unwrap();
    let mut rows = 0;
    for line in text.lines().filter(|l| l.contains("v.f.o.v.")) {
        let (focal, rest) = line
            .trim_start_matches([' ', '-'])
            .split_once("mm = ")
            .unwrap();
        let deg: f64 = rest.split('°').next().unwrap().parse().unwrap();
        let focal: f64 = focal.parse().unwrap();
        let got = fov_deg(focal, Sensor::FULL_FRAME, Axis::Vertical).unwrap();
        assert_eq!(got.round(), deg, "{line}: {got}");
        rows += 1;
    }
    assert_eq!(rows, 4);
}

/// triangle.scn uses the default camera (eye 0, looking along +z, up +y, ha 45°, 640x480) and
/// the triangle (0,0,2), (0,1,2), (1,0,2): its centroid projects to column 360, row 200, and the
/// reference render is lit there and plain background at the mirrored column 280.
#[test]
fn course_camera_matches_the_triangle_reference() {
    let Some(dir) = shared_dir() else { return };
    let img = image::open(dir.join("scenes/reference/triangle.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), (640, 480));
    let cam = Camera::course(DVec3::ZERO, DVec3::Z, DVec3::Y, 45.0, 640, 480).unwrap();
    let c = cam.project(DVec3::new(1.0, 1.0, 6.0) / 3.0).pixel.unwrap();
    assert!((c - glam::DVec2::new(360.0, 200.0)).length() < 1e-12, "{c}");
    // background 0 .25 0 → floor(0.25·255) = 63.
    let background = [0, 63, 0];
    assert_ne!(img.get_pixel(360, 200).0, background);
    assert_eq!(img.get_pixel(280, 200).0, background);
    // Each vertex's pixel borders the triangle: just inside towards the centroid is lit.
    for v in [
        DVec3::new(0.0, 0.0, 2.0),
        DVec3::new(0.0, 1.0, 2.0),
        DVec3::new(1.0, 0.0, 2.0),
    ] {
        let p = cam.project(v).pixel.unwrap();
        let inside = p + (c - p).normalize() * 4.0;
        assert_ne!(
            img.get_pixel(inside.x as u32, inside.y as u32).0,
            background,
            "{v}"
        );
        let outside = p - (c - p).normalize() * 4.0;
        assert_eq!(
            img.get_pixel(outside.x as u32, outside.y as u32).0,
            background,
            "{v}"
        );
    }
}
