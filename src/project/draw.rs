//! Antialiased wireframe drawings under any [`Camera`], and the sheet of classical views
//! (one-, two- and three-point perspective, orthographic, oblique, axonometric) side by side.
//!
//! Lines are drawn by coverage: a pixel's ink is how much of a box pixel a line of the pen's
//! width covers, approximated by `clamp(width/2 + 1/2 − distance, 0, 1)` from the pixel centre
//! to the segment, with the maximum kept where lines meet (so joints do not darken twice).
//! Compositing is in linear light, then sRGB-encoded. Perspective edges are clipped at the eye
//! plane in 3-D before projection (an edge that passes behind the eye is cut where it crosses a
//! plane just in front of it), then in 2-D against the image.

use glam::{DVec2, DVec3};
use image::{Rgb, RgbImage};

use super::axonometric::Axonometric;
use super::camera::{Camera, CameraSpec, Projection, View};
use super::error::CameraError;
use super::frame::Handedness;
use super::window::{Axis, Extent, FieldOfView};
use super::wire::Wireframe;
use crate::color::srgb;
use crate::plot;

/// Pen width in pixels for edges.
pub const LINE_WIDTH_PX: f64 = 1.5;
/// Colour of the sheet's panel names.
const LABEL: [u8; 3] = [90, 90, 90];
/// Radius in pixels of a point marker.
const POINT_RADIUS_PX: f64 = 2.5;
/// Perspective edges are cut this fraction of their nearer end's distance in front of the eye
/// plane: close enough to look unclipped, far enough that the image stays finite.
const NEAR_FRACTION: f64 = 1e-6;

/// Coverage layers for edges and points, composited into an image at the end.
#[derive(Debug, Clone)]
pub struct Canvas {
    width: u32,
    height: u32,
    edges: Vec<f32>,
    points: Vec<f32>,
}

impl Canvas {
    /// An empty (white) canvas.
    pub fn new(width: u32, height: u32) -> Canvas {
        let n = width as usize * height as usize;
        Canvas {
            width,
            height,
            edges: vec![0.0; n],
            points: vec![0.0; n],
        }
    }

    /// Draw `wire`'s edges and `points` as seen by `cam`, offset by `origin` pixels (for
    /// panels of a sheet); the camera's image is clipped to its own rectangle.
    pub fn draw(&mut self, cam: &Camera, wire: &Wireframe, points: &[DVec3], origin: (u32, u32)) {
        let clip = Clip {
            lo: DVec2::new(f64::from(origin.0), f64::from(origin.1)),
            hi: DVec2::new(
                f64::from((origin.0 + cam.width()).min(self.width)),
                f64::from((origin.1 + cam.height()).min(self.height)),
            ),
        };
        let shift = clip.lo;
        for &[a, b] in &wire.edges {
            if let Some((p, q)) = project_segment(cam, wire.vertices[a], wire.vertices[b])
                && let Some((p, q)) = clip.segment(p + shift, q + shift)
            {
                self.line(p, q, &clip);
            }
        }
        for &p in points {
            let q = cam.project(p);
            if let Some(px) = q.pixel.filter(|_| q.in_front) {
                self.dot(px + shift, &clip);
            }
        }
    }

    /// Coverage of a segment of pen width [`LINE_WIDTH_PX`], stepping along its major axis.
    fn line(&mut self, p: DVec2, q: DVec2, clip: &Clip) {
        let half = 0.5 * LINE_WIDTH_PX;
        let d = q - p;
        let len2 = d.length_squared();
        let steep = d.y.abs() > d.x.abs();
        // Work in (major, minor) coordinates.
        let swap = |v: DVec2| if steep { DVec2::new(v.y, v.x) } else { v };
        let (a, b) = (swap(p), swap(q));
        let (a, b) = if a.x <= b.x { (a, b) } else { (b, a) };
        let slope = if b.x > a.x {
            (b.y - a.y) / (b.x - a.x)
        } else {
            0.0
        };
        // How far across the minor axis the pen reaches, plus the filter's half pixel.
        let reach = (half + 1.0) * slope.hypot(1.0);
        let (lo, hi) = (swap(clip.lo), swap(clip.hi));
        let x0 = (a.x - half - 1.0).floor().max(lo.x) as i64;
        let x1 = (b.x + half + 1.0).ceil().min(hi.x) as i64;
        for x in x0..x1 {
            let xc = x as f64 + 0.5;
            let yc = a.y + slope * (xc.clamp(a.x, b.x) - a.x);
            let y0 = (yc - reach).floor().max(lo.y) as i64;
            let y1 = (yc + reach).ceil().min(hi.y) as i64;
            for y in y0..y1 {
                let c = swap(DVec2::new(xc, y as f64 + 0.5));
                let t = if len2 > 0.0 {
                    ((c - p).dot(d) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let dist = (c - (p + d * t)).length();
                let cover = (half + 0.5 - dist).clamp(0.0, 1.0) as f32;
                let i = self.index(c);
                self.edges[i] = self.edges[i].max(cover);
            }
        }
    }

    /// A round marker centred on `c`.
    fn dot(&mut self, c: DVec2, clip: &Clip) {
        let r = POINT_RADIUS_PX;
        let x0 = (c.x - r - 1.0).floor().max(clip.lo.x) as i64;
        let x1 = (c.x + r + 1.0).ceil().min(clip.hi.x) as i64;
        let y0 = (c.y - r - 1.0).floor().max(clip.lo.y) as i64;
        let y1 = (c.y + r + 1.0).ceil().min(clip.hi.y) as i64;
        for y in y0..y1 {
            for x in x0..x1 {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let cover = (r + 0.5 - (p - c).length()).clamp(0.0, 1.0) as f32;
                let i = self.index(p);
                self.points[i] = self.points[i].max(cover);
            }
        }
    }

    fn index(&self, c: DVec2) -> usize {
        c.y as usize * self.width as usize + c.x as usize
    }

    /// Black edges and red points on white, composited in linear light, sRGB-encoded.
    pub fn to_image(&self) -> RgbImage {
        let mut img = RgbImage::new(self.width, self.height);
        for (i, px) in img.pixels_mut().enumerate() {
            let paper = 1.0 - self.edges[i];
            let p = self.points[i];
            let lin = [paper * (1.0 - p) + p, paper * (1.0 - p), paper * (1.0 - p)];
            *px = Rgb(lin.map(|c| (srgb::encode(c) * 255.0).round() as u8));
        }
        img
    }

    /// The edge coverage at pixel (x, y), for tests and measurements.
    pub fn edge_coverage(&self, x: u32, y: u32) -> f32 {
        self.edges[y as usize * self.width as usize + x as usize]
    }
}

/// The pixel positions of segment a–b, cut at the eye plane for perspective cameras; `None` if
/// it lies wholly behind it.
fn project_segment(cam: &Camera, a: DVec3, b: DVec3) -> Option<(DVec2, DVec2)> {
    let (pa, pb) = (cam.project(a), cam.project(b));
    if cam.is_parallel() {
        return Some((pa.pixel?, pb.pixel?));
    }
    let near = NEAR_FRACTION * pa.depth.max(pb.depth);
    if pa.depth <= near && pb.depth <= near {
        return None;
    }
    let cut = |p: DVec3, dp: f64, q: DVec3, dq: f64| p + (q - p) * ((near - dp) / (dq - dp));
    let a2 = if pa.depth < near {
        cut(a, pa.depth, b, pb.depth)
    } else {
        a
    };
    let b2 = if pb.depth < near {
        cut(b, pb.depth, a, pa.depth)
    } else {
        b
    };
    Some((cam.project(a2).pixel?, cam.project(b2).pixel?))
}

/// An axis-aligned pixel rectangle [lo, hi).
#[derive(Debug, Clone, Copy)]
struct Clip {
    lo: DVec2,
    hi: DVec2,
}

impl Clip {
    /// Liang–Barsky: the part of p–q within the rectangle grown by the pen's reach.
    fn segment(&self, p: DVec2, q: DVec2) -> Option<(DVec2, DVec2)> {
        let m = LINE_WIDTH_PX + 1.0;
        let (lo, hi) = (self.lo - m, self.hi + m);
        let d = q - p;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (delta, from_lo, to_hi) in
            [(d.x, p.x - lo.x, hi.x - p.x), (d.y, p.y - lo.y, hi.y - p.y)]
        {
            for (num, den) in [(from_lo, -delta), (to_hi, delta)] {
                if den == 0.0 {
                    if num < 0.0 {
                        return None;
                    }
                } else {
                    let t = num / den;
                    if den < 0.0 {
                        t0 = t0.max(t);
                    } else {
                        t1 = t1.min(t);
                    }
                }
            }
        }
        (t0 <= t1).then(|| (p + d * t0, p + d * t1))
    }
}

/// The views of the sheet, in reading order (three to a row): one-, two- and three-point
/// perspective; orthographic front, oblique cavalier and cabinet; isometric, dimetric and
/// trimetric.
pub const SHEET_VIEWS: [&str; 9] = [
    "one-point perspective",
    "two-point perspective",
    "three-point perspective",
    "orthographic (front)",
    "oblique cavalier (45 deg, scale 1)",
    "oblique cabinet (45 deg, scale 0.5)",
    "isometric",
    "dimetric (1:1:1/2)",
    "trimetric (azimuth 30, elevation 25)",
];

/// The nine classical cameras framing `wire`, each `width` × `height` pixels, in
/// [`SHEET_VIEWS`] order, in the lecture's right-handed frame with +y up.
pub fn classical_views(
    wire: &Wireframe,
    width: u32,
    height: u32,
) -> Result<Vec<Camera>, CameraError> {
    let (c, r) = wire.bounds();
    let half_fov = 20.0f64;
    // Far enough that the bounding sphere fits the vertical field of view with a margin.
    let dist = 1.15 * r / half_fov.to_radians().sin();
    let perspective = |eye: DVec3, plane_normal: Option<DVec3>| {
        Camera::new(&CameraSpec {
            eye,
            view: View::At(c),
            up: DVec3::Y,
            handedness: Handedness::Right,
            projection: Projection::Perspective {
                fov: FieldOfView::HalfVerticalDeg(half_fov),
                shift: DVec2::ZERO,
                plane_normal,
            },
            width,
            height,
        })
    };
    let extent = Extent {
        axis: Axis::Vertical,
        size: 2.3 * r,
    };
    let parallel = |dir: DVec3, projection: Projection| {
        Camera::new(&CameraSpec {
            eye: c,
            view: View::Dir(dir),
            up: DVec3::Y,
            handedness: Handedness::Right,
            projection,
            width,
            height,
        })
    };
    let oblique = |depth_scale| Projection::Oblique {
        extent: Extent {
            size: extent.size * (1.0 + 0.5 * depth_scale),
            ..extent
        },
        angle_deg: Projection::OBLIQUE_ANGLE_DEG,
        depth_scale,
    };
    let ortho = Projection::Orthographic { extent };
    let front = DVec3::new(0.35, 0.3, 1.0).normalize() * dist;
    let corner = DVec3::new(0.8, 0.35, 1.0).normalize() * dist;
    let above = DVec3::new(0.8, 0.9, 1.0).normalize() * dist;
    Ok(vec![
        // One-point: the image plane parallel to x and y (normal −z).
        perspective(c + front, Some(-DVec3::Z))?,
        // Two-point: the image plane parallel to y (normal horizontal).
        perspective(c + corner, Some(-DVec3::new(corner.x, 0.0, corner.z)))?,
        // Three-point: a normal camera looking down at the object.
        perspective(c + above, None)?,
        parallel(-DVec3::Z, ortho)?,
        parallel(-DVec3::Z, oblique(1.0))?,
        parallel(-DVec3::Z, oblique(Projection::CABINET_DEPTH_SCALE))?,
        parallel(Axonometric::isometric().view_dir(), ortho)?,
        parallel(
            Axonometric::dimetric(Axonometric::DIMETRIC_ELEVATION_DEG)?.view_dir(),
            ortho,
        )?,
        parallel(
            Axonometric::trimetric(
                Axonometric::TRIMETRIC_AZIMUTH_DEG,
                Axonometric::TRIMETRIC_ELEVATION_DEG,
            )?
            .view_dir(),
            ortho,
        )?,
    ])
}

/// The nine classical views of `wire` (and `points`) side by side, three to a row, each panel
/// `width` × `height` pixels, separated by grey lines.
pub fn sheet(
    wire: &Wireframe,
    points: &[DVec3],
    width: u32,
    height: u32,
) -> Result<RgbImage, CameraError> {
    let views = classical_views(wire, width, height)?;
    let mut canvas = Canvas::new(3 * width, 3 * height);
    for (k, cam) in views.iter().enumerate() {
        let k = k as u32;
        canvas.draw(cam, wire, points, ((k % 3) * width, (k / 3) * height));
    }
    let mut img = canvas.to_image();
    for (x, y, px) in img.enumerate_pixels_mut() {
        if (x % width == 0 && x > 0) || (y % height == 0 && y > 0) {
            *px = Rgb([160, 160, 160]);
        }
    }
    // Each panel named in its top-left corner, at the largest font size whose longest name fits.
    let longest = SHEET_VIEWS.iter().map(|n| n.len()).max().unwrap_or(1);
    let scale = (1..=2)
        .rev()
        .find(|&s| plot::Canvas::text_width(&"m".repeat(longest), s) + 8 <= width)
        .unwrap_or(1);
    let mut labelled = plot::Canvas::from_image(img);
    for (k, name) in SHEET_VIEWS.iter().enumerate() {
        let k = k as u32;
        let at = ((k % 3) * width + 4, (k / 3) * height + 4);
        labelled.text(at, name, scale, LABEL);
    }
    Ok(labelled.into_image())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn front_camera(projection: Projection) -> Camera {
        Camera::new(&CameraSpec {
            eye: DVec3::new(0.0, 0.0, 5.0),
            view: View::Dir(-DVec3::Z),
            up: DVec3::Y,
            handedness: Handedness::Right,
            projection,
            width: 100,
            height: 100,
        })
        .unwrap()
    }

    #[test]
    fn orthographic_cube_front_is_a_square() {
        let cam = front_camera(Projection::Orthographic {
            extent: Extent {
                axis: Axis::Vertical,
                size: 2.0,
            },
        });
        let mut canvas = Canvas::new(100, 100);
        canvas.draw(&cam, &Wireframe::built_in("cube").unwrap(), &[], (0, 0));
        // The square spans u, v in [−0.5, 0.5]: pixels 25..75. Its left edge is the line
        // x = 25: pixels 24 and 25 each half covered by the 1.5-pixel pen (0.75 − 0.5 + 0.5).
        assert!((canvas.edge_coverage(24, 50) - 0.75).abs() < 1e-6);
        assert!((canvas.edge_coverage(25, 50) - 0.75).abs() < 1e-6);
        assert_eq!(canvas.edge_coverage(23, 50), 0.0);
        assert_eq!(canvas.edge_coverage(50, 50), 0.0);
        // Antialiased: a 45° test line has partial coverage values.
        let total: f32 = canvas.edges.iter().sum();
        // Four sides of 50 px with a 1.5 px pen: about 4·50·1.5 = 300 pixels of ink.
        assert!((total - 300.0).abs() < 10.0, "{total}");
    }

    #[test]
    fn edges_through_the_eye_are_clipped_not_infinite() {
        let cam = front_camera(Projection::perspective(FieldOfView::HalfVerticalDeg(30.0)));
        let wire = Wireframe {
            vertices: vec![
                DVec3::new(0.2, 0.1, 10.0),
                DVec3::new(0.2, 0.1, -3.0),
                DVec3::new(1.0, 1.0, 6.0),
            ],
            edges: vec![[0, 1], [1, 2]],
        };
        let mut canvas = Canvas::new(100, 100);
        canvas.draw(&cam, &wire, &[DVec3::new(0.0, 0.0, -20.0)], (0, 0));
        assert!(canvas.edges.iter().all(|c| c.is_finite()));
        assert!(canvas.edges.iter().sum::<f32>() > 10.0);
        assert!(canvas.points.iter().sum::<f32>() > 15.0);
    }

    #[test]
    fn sheet_has_nine_panels_with_ink() {
        let wire = Wireframe::built_in("house").unwrap();
        let views = classical_views(&wire, 120, 90).unwrap();
        assert_eq!(views.len(), SHEET_VIEWS.len());
        for (name, cam) in SHEET_VIEWS.iter().zip(&views) {
            // Every vertex of the object is inside its panel.
            for v in &wire.vertices {
                assert!(
                    cam.project(*v)
                        .pixel
                        .is_some_and(|p| p.x > 0.0 && p.x < 120.0 && p.y > 0.0 && p.y < 90.0),
                    "{name}: {v}"
                );
            }
        }
        // One-point: the front face's verticals stay vertical and horizontals horizontal.
        let one = &views[0];
        let a = one.project(DVec3::new(-0.5, -0.5, 0.5)).pixel.unwrap();
        let b = one.project(DVec3::new(-0.5, 0.5, 0.5)).pixel.unwrap();
        let c = one.project(DVec3::new(0.5, -0.5, 0.5)).pixel.unwrap();
        assert!((a.x - b.x).abs() < 1e-9 && (a.y - c.y).abs() < 1e-9);
        // Two-point: verticals stay vertical, horizontals converge.
        let two = &views[1];
        let a = two.project(DVec3::new(0.5, -0.5, 0.5)).pixel.unwrap();
        let b = two.project(DVec3::new(0.5, 0.5, 0.5)).pixel.unwrap();
        assert!((a.x - b.x).abs() < 1e-9);
        // Three-point: verticals converge too.
        let three = &views[2];
        let a = three.project(DVec3::new(0.5, -0.5, 0.5)).pixel.unwrap();
        let b = three.project(DVec3::new(0.5, 0.5, 0.5)).pixel.unwrap();
        assert!((a.x - b.x).abs() > 0.5);
        let img = sheet(&wire, &[DVec3::ZERO], 120, 90).unwrap();
        assert_eq!(img.dimensions(), (360, 270));
        // The point at the origin is marked (red) in all nine panels.
        for k in 0..9u32 {
            let (x0, y0) = ((k % 3) * 120, (k / 3) * 90);
            let red = (x0..x0 + 120)
                .flat_map(|x| (y0..y0 + 90).map(move |y| (x, y)))
                .filter(|&(x, y)| img.get_pixel(x, y).0 == [255, 0, 0])
                .count();
            assert!(red >= 9, "panel {k}: {red}");
            // Its name's first letter in the top-left corner (o, t, t, o, o, o, i, d, t).
            let label = (x0 + 4..x0 + 8)
                .flat_map(|x| (y0 + 4..y0 + 9).map(move |y| (x, y)))
                .filter(|&(x, y)| img.get_pixel(x, y).0 == LABEL)
                .count();
            assert!(label >= 4, "panel {k}: {label}");
        }
    }
}
