//! One camera for projecting points and for generating eye rays (the lecture's "Generating eye
//! rays"), shared by `toolkit project` and the ray tracer.
//!
//! # Contract (stable: later changes only add to it)
//!
//! * f64 throughout (`glam::DVec3`, `DMat4`).
//! * [`Camera::new`] takes a [`CameraSpec`]: eye, [`View`] (direction or look-at point), up hint,
//!   [`Handedness`] (the lecture's right-handed frame, or the course scene files' frame whose
//!   default camera looks along +z with +y up and shows +x on the right), a [`Projection`]
//!   (perspective with a [`FieldOfView`], optionally shifted by a lens shift or a tilted image
//!   plane; orthographic; oblique; axonometric cameras are orthographic ones oriented by
//!   `Axonometric`) and the image size in pixels. It returns `Result<Camera, CameraError>`:
//!   zero or non-finite vectors, up parallel to the view direction, a field of view outside
//!   (0°, 180°), a non-positive focal length or size, and a zero image are errors.
//! * [`Camera::course`]`(eye, dir, up, half_angle_deg, width, height)` is the course scene
//!   format's camera exactly (`docs/scene-format.md` §4 "Camera model").
//! * Pixel coordinates are continuous: column `x`, row `y`, with `(i + 0.5, j + 0.5)` the centre
//!   of column `i`, row `j`, and row 0 at the **top** of the image. Image-plane coordinates
//!   `(u, v)` follow the lecture: u = l + (r − l)·x/nx, v grows upwards (v = t − (t − b)·y/ny).
//! * [`Camera::ray`]`(x, y) -> Ray` with a unit `dir`. Perspective: origin e, direction
//!   normalize(s − e) with s = e + u·u + v·v − d·w. Orthographic: origin s = e + u·u + v·v,
//!   direction −w. Oblique: origin s, direction −w sheared by the depth scale at the stated angle.
//! * [`Camera::project`]`(p) -> Projected`: image-plane (u, v) and pixel (column, row) when
//!   defined and finite, depth along the view axis, whether `p` is in front of the camera and
//!   inside the image. Never inf or NaN for finite `p`: a point behind or on the eye plane has no
//!   image position (`None`) and `in_front == false`.
//! * [`Camera::unproject`]`(pixel, depth) -> DVec3` is its inverse: the point on the eye ray
//!   through `pixel` at that depth.
//! * [`Camera::camera_from_world`] and [`Camera::pixel_from_world`] give the same maps as `glam`
//!   `DMat4`s.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

use super::error::CameraError;
use super::frame::{self, Frame, Handedness, finite, show};
use super::window::{
    Axis, Extent, FieldOfView, Window, finite_param, full_deg_from_tan_half, positive,
};

/// A half line r(t) = origin + t·dir, t ≥ 0, with `dir` of unit length (so t is a distance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where the ray starts: the eye (perspective) or a point on the image plane (parallel).
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

impl Ray {
    /// The point at parameter `t`.
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// `N` rays lanes last (`origin[axis][lane]`, `dir[axis][lane]`): what [`Camera::rays`]
/// returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayRows<const N: usize> {
    /// The origins.
    pub origin: [[f64; N]; 3],
    /// The unit directions.
    pub dir: [[f64; N]; 3],
}

impl<const N: usize> RayRows<N> {
    /// Lane `i` as a ray.
    #[inline(always)]
    pub fn ray(&self, i: usize) -> Ray {
        let lane = |rows: &[[f64; N]; 3]| DVec3::new(rows[0][i], rows[1][i], rows[2][i]);
        Ray {
            origin: lane(&self.origin),
            dir: lane(&self.dir),
        }
    }
}

/// Where the camera looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// Along this direction (any non-zero length).
    Dir(DVec3),
    /// At this point (the direction is `point − eye`).
    At(DVec3),
}

/// How points reach the image plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Lines through the eye. `shift` and `plane_normal` make it the lecture's shifted
    /// perspective (a view camera); both default to none.
    Perspective {
        /// How wide the camera sees (before any shift).
        fov: FieldOfView,
        /// Lens shift as fractions of the image rectangle's width (x, towards the right) and
        /// height (y, towards the top): `(0, 0.25)` moves the rectangle up by a quarter of its
        /// height, cropping an off-centre part of a larger normal perspective.
        shift: DVec2,
        /// An image-plane normal (pointing from the eye into the scene) different from the view
        /// direction: the plane is perpendicular to it and the view direction is the ray through
        /// the centre of the image. `None`: perpendicular to the view direction.
        plane_normal: Option<DVec3>,
    },
    /// Parallel rays along the view direction, perpendicular to the image plane.
    Orthographic {
        /// The view volume's size.
        extent: Extent,
    },
    /// Parallel rays not perpendicular to the image plane: a point at depth z moves by
    /// `depth_scale · z` at `angle_deg` (counter-clockwise from the image's right) from where an
    /// orthographic projection would put it. Scale 1 is cavalier, 0.5 cabinet.
    Oblique {
        /// The view volume's size on the image plane.
        extent: Extent,
        /// Direction, in the image, in which receding points move (degrees; 45 is up and right).
        angle_deg: f64,
        /// Image displacement per unit of depth.
        depth_scale: f64,
    },
}

impl Projection {
    /// The oblique projections' usual receding direction (degrees, up and right): cavalier and
    /// cabinet alike.
    pub const OBLIQUE_ANGLE_DEG: f64 = 45.0;

    /// The oblique depth scale when none is chosen: cabinet (cavalier is 1).
    pub const CABINET_DEPTH_SCALE: f64 = 0.5;

    /// A normal (unshifted) perspective projection.
    pub fn perspective(fov: FieldOfView) -> Projection {
        Projection::Perspective {
            fov,
            shift: DVec2::ZERO,
            plane_normal: None,
        }
    }
}

/// Everything that defines a camera. Build one, then [`Camera::new`] checks it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSpec {
    /// The viewpoint e.
    pub eye: DVec3,
    /// The view direction (the centre ray) or a point to look at.
    pub view: View,
    /// Up hint; need not be unit or orthogonal to the view direction.
    pub up: DVec3,
    /// Which frame convention orients the image.
    pub handedness: Handedness,
    /// The projection kind and its size.
    pub projection: Projection,
    /// Image width in pixels (nx).
    pub width: u32,
    /// Image height in pixels (ny).
    pub height: u32,
}

impl CameraSpec {
    /// The viewpoint when none is chosen: the origin.
    pub const DEFAULT_EYE: DVec3 = DVec3::ZERO;

    /// The up hint when none is chosen: +y.
    pub const DEFAULT_UP: DVec3 = DVec3::Y;

    /// The image size in pixels when none is chosen (width, height).
    pub const DEFAULT_SIZE: (u32, u32) = (640, 480);
}

/// How rays leave the image plane.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Rays {
    /// Through the eye; `d` is the projection distance (image plane at z = −d in camera space).
    Perspective { d: f64 },
    /// Parallel; a point at depth z lands at (u, v) + z·shear. Zero shear is orthographic.
    Parallel { shear: DVec2, dir: DVec3 },
}

/// A checked camera: frame, image rectangle, projection and image size. See the module doc for
/// the conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    eye: DVec3,
    view_dir: DVec3,
    frame: Frame,
    window: Window,
    rays: Rays,
    width: u32,
    height: u32,
    handedness: Handedness,
}

/// A point's image under a camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// Image-plane coordinates (u, v); `None` when the point has no finite image (on or behind
    /// the eye plane of a perspective camera, or so close to it that the image overflows).
    pub plane: Option<DVec2>,
    /// Continuous pixel coordinates (column, row), row 0 at the top; `None` exactly when
    /// `plane` is.
    pub pixel: Option<DVec2>,
    /// Distance in front of the eye plane (perspective) or the image plane (parallel) along the
    /// viewing axis (−w). Negative behind.
    pub depth: f64,
    /// Perspective: depth > 0. Parallel: depth ≥ 0 (the rays start on the image plane).
    pub in_front: bool,
    /// In front, and the pixel lies in [0, width) × [0, height).
    pub inside: bool,
}

impl Camera {
    /// Check `spec` and build the camera.
    pub fn new(spec: &CameraSpec) -> Result<Camera, CameraError> {
        if spec.width == 0 || spec.height == 0 {
            return Err(CameraError::ZeroImage {
                width: spec.width,
                height: spec.height,
            });
        }
        finite(spec.eye, "eye")?;
        let dir = match spec.view {
            View::Dir(d) => {
                finite(d, "view direction")?;
                d
            }
            View::At(p) => {
                finite(p, "look-at point")?;
                let d = p - spec.eye;
                if d == DVec3::ZERO {
                    return Err(CameraError::ZeroVector {
                        what: "look-at point − eye",
                    });
                }
                d
            }
        };
        let view_dir = frame::unit(dir, "view direction")?;
        let aspect = f64::from(spec.width) / f64::from(spec.height);
        let (frame, window, rays) = match spec.projection {
            Projection::Perspective {
                fov,
                shift,
                plane_normal,
            } => {
                let (d, centred) = fov.resolve(aspect)?;
                finite_param(shift.x, "horizontal lens shift")?;
                finite_param(shift.y, "vertical lens shift")?;
                let (frame, offset) = match plane_normal {
                    None => (Frame::new(dir, spec.up, spec.handedness)?, DVec2::ZERO),
                    Some(n) => {
                        let frame = Frame::new(n, spec.up, spec.handedness)?;
                        // Where the view direction meets the plane z = −d is the image centre.
                        let c = frame.to_camera(view_dir);
                        if c.z >= 0.0 {
                            return Err(CameraError::PlaneFacingAway {
                                dir: show(dir),
                                normal: show(n),
                            });
                        }
                        let offset = DVec2::new(c.x, c.y) * (d / -c.z);
                        if !offset.is_finite() {
                            return Err(CameraError::PlaneFacingAway {
                                dir: show(dir),
                                normal: show(n),
                            });
                        }
                        (frame, offset)
                    }
                };
                let lens = DVec2::new(shift.x * centred.width(), shift.y * centred.height());
                (frame, centred.moved(offset + lens), Rays::Perspective { d })
            }
            Projection::Orthographic { extent } => {
                let frame = Frame::new(dir, spec.up, spec.handedness)?;
                let window = parallel_window(extent, aspect)?;
                (frame, window, parallel(&frame, DVec2::ZERO))
            }
            Projection::Oblique {
                extent,
                angle_deg,
                depth_scale,
            } => {
                let frame = Frame::new(dir, spec.up, spec.handedness)?;
                let window = parallel_window(extent, aspect)?;
                let angle = finite_param(angle_deg, "oblique angle (degrees)")?.to_radians();
                let scale = finite_param(depth_scale, "oblique depth scale")?;
                let shear = DVec2::new(angle.cos(), angle.sin()) * scale;
                (frame, window, parallel(&frame, shear))
            }
        };
        Ok(Camera {
            eye: spec.eye,
            view_dir,
            frame,
            window,
            rays,
            width: spec.width,
            height: spec.height,
            handedness: spec.handedness,
        })
    }

    /// The course scene format's camera (`camera px py pz dx dy dz ux uy uz ha` and
    /// `film_resolution w h`): `f = normalize(d)`, `right = normalize(up × f)`, `up' = f × right`,
    /// the ray through pixel (i, j) has direction `f + sx·right + sy·up'` with
    /// `sx = ((i + 0.5) − W/2)/(H/2)·tan(ha)` and `sy = (H/2 − (j + 0.5))/(H/2)·tan(ha)`.
    /// `half_angle_deg` is `ha`, half of the vertical field of view.
    pub fn course(
        eye: DVec3,
        dir: DVec3,
        up: DVec3,
        half_angle_deg: f64,
        width: u32,
        height: u32,
    ) -> Result<Camera, CameraError> {
        Camera::new(&CameraSpec {
            eye,
            view: View::Dir(dir),
            up,
            handedness: Handedness::Course,
            projection: Projection::perspective(FieldOfView::HalfVerticalDeg(half_angle_deg)),
            width,
            height,
        })
    }

    /// Image-plane coordinates of a continuous pixel position (column `x`, row `y` from the top).
    pub fn pixel_to_plane(&self, pixel: DVec2) -> DVec2 {
        let ([u], [v]) = (self.plane_us(&[pixel.x]), self.plane_vs(&[pixel.y]));
        DVec2::new(u, v)
    }

    /// Continuous pixel position of image-plane coordinates (the inverse of
    /// [`pixel_to_plane`](Self::pixel_to_plane)).
    pub fn plane_to_pixel(&self, plane: DVec2) -> DVec2 {
        let w = &self.window;
        DVec2::new(
            (plane.x - w.left) / w.width() * f64::from(self.width),
            (w.top - plane.y) / w.height() * f64::from(self.height),
        )
    }

    /// The eye ray through continuous pixel position (`x`, `y`); `(i + 0.5, j + 0.5)` is the
    /// centre of column `i`, row `j` (row 0 at the top).
    pub fn ray(&self, x: f64, y: f64) -> Ray {
        self.rays(&[x], &[y]).ray(0)
    }

    /// [`Camera::ray`] through `N` positions at once, (`x[i]`, `y[i]`) into lane `i`: the
    /// operations of [`pixel_to_plane`](Self::pixel_to_plane), the frame's `to_world` and
    /// `normalize`, in their order, written over lanes so the compiler can vectorise across
    /// them (a tracer's 4×4 block of camera rays), and returned lanes last as the tracer's
    /// packets want them. `ray` is its one-lane case, so each lane has `ray`'s bits.
    #[inline(always)]
    pub fn rays<const N: usize>(&self, x: &[f64; N], y: &[f64; N]) -> RayRows<N> {
        self.rays_through(&self.plane_us(x), &self.plane_vs(y))
    }

    /// The image-plane coordinate u of columns `x` (lane by lane; `pixel_to_plane` is its
    /// one-lane case). It depends on the column alone, so a block of pixel centres needs
    /// one per column rather than one per pixel (each costs a division).
    #[inline(always)]
    pub fn plane_us<const N: usize>(&self, x: &[f64; N]) -> [f64; N] {
        let w = &self.window;
        let (width, plane_w) = (f64::from(self.width), w.width());
        // Loops, not `map`: a closure would not be inlined into a caller's dispatched
        // (AVX-512/AVX2) compilation.
        let mut su = [0.0; N];
        for (su, &x) in su.iter_mut().zip(x) {
            *su = w.left + plane_w * (x / width);
        }
        su
    }

    /// The image-plane coordinate v of rows `y` (lane by lane, as [`plane_us`](Self::plane_us)).
    #[inline(always)]
    pub fn plane_vs<const N: usize>(&self, y: &[f64; N]) -> [f64; N] {
        let w = &self.window;
        let (height, plane_h) = (f64::from(self.height), w.height());
        let mut sv = [0.0; N];
        for (sv, &y) in sv.iter_mut().zip(y) {
            *sv = w.top - plane_h * (y / height);
        }
        sv
    }

    /// The rays through image-plane points (`su[i]`, `sv[i]`) ([`plane_us`](Self::plane_us),
    /// [`plane_vs`](Self::plane_vs)), lanes last: the rest of [`Camera::rays`].
    #[inline(always)]
    pub fn rays_through<const N: usize>(&self, su: &[f64; N], sv: &[f64; N]) -> RayRows<N> {
        let Frame { u, v, w: back, .. } = self.frame;
        let mut out = RayRows {
            origin: [[0.0; N]; 3],
            dir: [[0.0; N]; 3],
        };
        match self.rays {
            Rays::Perspective { d } => {
                for a in 0..3 {
                    out.origin[a] = [self.eye[a]; N];
                    for i in 0..N {
                        out.dir[a][i] = u[a] * su[i] + v[a] * sv[i] + back[a] * -d;
                    }
                }
                // `normalize`: times the reciprocal of the length.
                let dir = &mut out.dir;
                let mut inv_len = [0.0; N];
                for (i, inv) in inv_len.iter_mut().enumerate() {
                    let [x, y, z] = [dir[0][i], dir[1][i], dir[2][i]];
                    *inv = 1.0 / (x * x + y * y + z * z).sqrt();
                }
                for row in dir.iter_mut() {
                    for (c, inv) in row.iter_mut().zip(inv_len) {
                        *c *= inv;
                    }
                }
            }
            Rays::Parallel { dir, .. } => {
                for a in 0..3 {
                    out.dir[a] = [dir[a]; N];
                    for i in 0..N {
                        out.origin[a][i] = self.eye[a] + u[a] * su[i] + v[a] * sv[i];
                    }
                }
            }
        }
        out
    }

    /// Where `p` lands in the image. See [`Projected`].
    pub fn project(&self, p: DVec3) -> Projected {
        let c = self.frame.to_camera(p - self.eye);
        let depth = -c.z;
        let (in_front, plane) = match self.rays {
            Rays::Perspective { d } => {
                let in_front = depth > 0.0;
                let plane = DVec2::new(c.x, c.y) * (d / depth);
                (in_front, (in_front && plane.is_finite()).then_some(plane))
            }
            Rays::Parallel { shear, .. } => {
                let plane = DVec2::new(c.x, c.y) + shear * depth;
                (depth >= 0.0, plane.is_finite().then_some(plane))
            }
        };
        let pixel = plane
            .map(|q| self.plane_to_pixel(q))
            .filter(|q| q.is_finite());
        let plane = plane.filter(|_| pixel.is_some());
        let inside = in_front
            && pixel.is_some_and(|q| {
                (0.0..f64::from(self.width)).contains(&q.x)
                    && (0.0..f64::from(self.height)).contains(&q.y)
            });
        Projected {
            plane,
            pixel,
            depth,
            in_front,
            inside,
        }
    }

    /// The point on the eye ray through continuous pixel position `pixel` whose depth (as
    /// [`project`](Self::project) reports it) is `depth`.
    pub fn unproject(&self, pixel: DVec2, depth: f64) -> DVec3 {
        let s = self.pixel_to_plane(pixel);
        let c = match self.rays {
            Rays::Perspective { d } => {
                let k = depth / d;
                DVec3::new(s.x * k, s.y * k, -depth)
            }
            Rays::Parallel { shear, .. } => {
                let q = s - shear * depth;
                DVec3::new(q.x, q.y, -depth)
            }
        };
        self.eye + self.frame.to_world(c)
    }

    /// The viewpoint e.
    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    /// The unit view direction: the centre ray of an unshifted camera.
    pub fn view_dir(&self) -> DVec3 {
        self.view_dir
    }

    /// The orthonormal frame (u image right, v image up, w towards the viewer).
    pub fn frame(&self) -> Frame {
        self.frame
    }

    /// The image rectangle on the image plane (l, r, b, t).
    pub fn window(&self) -> Window {
        self.window
    }

    /// The projection distance d of a perspective camera (the focal length in millimetres for a
    /// lens, 1 otherwise); `None` for parallel projections.
    pub fn projection_distance(&self) -> Option<f64> {
        match self.rays {
            Rays::Perspective { d } => Some(d),
            Rays::Parallel { .. } => None,
        }
    }

    /// True for orthographic and oblique cameras.
    pub fn is_parallel(&self) -> bool {
        matches!(self.rays, Rays::Parallel { .. })
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The frame convention the camera was built with.
    pub fn handedness(&self) -> Handedness {
        self.handedness
    }

    /// The full field of view across `axis` of a perspective camera's rectangle, in degrees, as
    /// if it were centred (a shifted camera crops a larger normal perspective; this is the size
    /// of the crop). `None` for parallel projections.
    pub fn fov_deg(&self, axis: Axis) -> Option<f64> {
        let d = self.projection_distance()?;
        let w = &self.window;
        let extent = match axis {
            Axis::Vertical => w.height(),
            Axis::Horizontal => w.width(),
            Axis::Diagonal => w.width().hypot(w.height()),
        };
        Some(full_deg_from_tan_half(0.5 * extent / d))
    }

    /// The rigid transform from world to camera coordinates (u, v, w components of `p − e`).
    pub fn camera_from_world(&self) -> DMat4 {
        let r = DMat3::from_cols(self.frame.u, self.frame.v, self.frame.w).transpose();
        let t = -(r * self.eye);
        DMat4::from_cols(
            r.x_axis.extend(0.0),
            r.y_axis.extend(0.0),
            r.z_axis.extend(0.0),
            t.extend(1.0),
        )
    }

    /// The whole projection as one homogeneous matrix, for pipelines that want one (a GPU, a
    /// rasteriser): `pixel_from_world().project_point3(p)` is `(column, row, z)` with z = depth
    /// for parallel cameras and d / depth for perspective ones (monotone, like a reversed depth
    /// buffer). [`project`](Self::project) is the exact path (it subtracts the eye first and
    /// reports points behind the eye); this product rounds a little more.
    pub fn pixel_from_world(&self) -> DMat4 {
        let w = &self.window;
        let sx = f64::from(self.width) / w.width();
        let sy = f64::from(self.height) / w.height();
        // Columns (glam is column-major): column = (u − l)·sx, row = (t − v)·sy.
        let pixel_from_plane = DMat4::from_cols(
            DVec4::new(sx, 0.0, 0.0, 0.0),
            DVec4::new(0.0, -sy, 0.0, 0.0),
            DVec4::new(0.0, 0.0, 1.0, 0.0),
            DVec4::new(-w.left * sx, w.top * sy, 0.0, 1.0),
        );
        let plane_from_camera = match self.rays {
            // Rows: (d, 0, 0, 0), (0, d, 0, 0), (0, 0, 0, d), (0, 0, −1, 0): the lecture's
            // y' = d·y / z with z = −z_camera.
            Rays::Perspective { d } => DMat4::from_cols(
                DVec4::new(d, 0.0, 0.0, 0.0),
                DVec4::new(0.0, d, 0.0, 0.0),
                DVec4::new(0.0, 0.0, 0.0, -1.0),
                DVec4::new(0.0, 0.0, d, 0.0),
            ),
            // Rows: (1, 0, −shear.x, 0), (0, 1, −shear.y, 0), (0, 0, −1, 0), (0, 0, 0, 1).
            Rays::Parallel { shear, .. } => DMat4::from_cols(
                DVec4::X,
                DVec4::Y,
                DVec4::new(-shear.x, -shear.y, -1.0, 0.0),
                DVec4::W,
            ),
        };
        pixel_from_plane * plane_from_camera * self.camera_from_world()
    }
}

/// The centred view-volume rectangle of a parallel projection.
fn parallel_window(extent: Extent, aspect: f64) -> Result<Window, CameraError> {
    let size = positive(extent.size, "view-volume size")?;
    Ok(Window::centred(extent.axis, 0.5 * size, aspect))
}

/// Parallel rays with the given shear: direction −w − shear.x·u − shear.y·v, so that a point
/// moved along it keeps its image.
fn parallel(frame: &Frame, shear: DVec2) -> Rays {
    let dir = frame
        .to_world(DVec3::new(-shear.x, -shear.y, -1.0))
        .normalize();
    Rays::Parallel { shear, dir }
}

#[cfg(test)]
#[path = "camera_tests.rs"]
mod tests;
