//! The camera's orthonormal frame (u, v, w) from a forward direction and an up hint, in either
//! handedness.
//!
//! Both conventions name the axes the lecture's way: `u` points to the image's right, `v` to its
//! top, and `w` back towards the viewer (the camera looks along −w). They differ only in which way
//! `u` points:
//!
//! * [`Handedness::Right`] (the lecture, Shirley & Marschner): `w = −f`, `u = normalize(up × w)`,
//!   `v = w × u`; (u, v, w) is right-handed. Looking along +z with +y up, +x is on the *left*.
//! * [`Handedness::Course`] (the course scene files, `docs/scene-format.md` §4 "Camera model"):
//!   `right = normalize(up × f)`, `v = f × right`, `u = right`, `w = −f`. Looking along +z with
//!   +y up, +x is on the *right*; (u, v, w) is left-handed.

use glam::DVec3;

use super::error::CameraError;

/// Which way the image's right-hand axis points relative to the forward direction and up hint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Handedness {
    /// The lecture's right-handed camera frame: `u = normalize(up × w)` with `w = −forward`.
    #[default]
    Right,
    /// The course scene format's frame: `right = normalize(up × forward)`; the default camera
    /// (eye at the origin looking along +z, +y up) shows +x on the image's right.
    Course,
}

impl Handedness {
    /// The view direction when none is chosen: −z for the lecture's frame (looking into the
    /// screen), +z for the course scene files' default camera.
    pub fn default_view_dir(self) -> DVec3 {
        match self {
            Handedness::Right => -DVec3::Z,
            Handedness::Course => DVec3::Z,
        }
    }
}

/// An orthonormal camera frame: `u` image right, `v` image up, `w` towards the viewer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Unit vector towards the image's right.
    pub u: DVec3,
    /// Unit vector towards the image's top.
    pub v: DVec3,
    /// Unit vector pointing back at the viewer (the camera looks along −w).
    pub w: DVec3,
}

/// Below this sine of the angle between the up hint and the forward direction the two count as
/// parallel: the cross product would be dominated by rounding (its relative error is about
/// `ε / sin θ`), so the image's orientation would be noise.
const PARALLEL_SINE: f64 = 1e-9;

impl Frame {
    /// Build the frame looking along `forward` with `up` as the up hint (Gram–Schmidt: `forward`
    /// is kept, `up` is re-orthogonalised against it). Neither needs unit length.
    pub fn new(forward: DVec3, up: DVec3, handedness: Handedness) -> Result<Frame, CameraError> {
        let f = unit(forward, "view direction")?;
        let up_unit = unit(up, "up")?;
        let side = up_unit.cross(f);
        let sine = side.length();
        if sine < PARALLEL_SINE {
            return Err(CameraError::UpParallel {
                up: show(up),
                dir: show(forward),
            });
        }
        let right = side / sine;
        let (u, v, w) = match handedness {
            // up × w = up × (−f) = −(up × f)
            Handedness::Right => {
                let w = -f;
                let u = -right;
                (u, w.cross(u), w)
            }
            Handedness::Course => (right, f.cross(right), -f),
        };
        Ok(Frame { u, v, w })
    }

    /// World direction → camera coordinates (components along u, v, w).
    pub fn to_camera(&self, q: DVec3) -> DVec3 {
        DVec3::new(q.dot(self.u), q.dot(self.v), q.dot(self.w))
    }

    /// Camera coordinates → world direction.
    pub fn to_world(&self, c: DVec3) -> DVec3 {
        self.u * c.x + self.v * c.y + self.w * c.z
    }
}

/// `x / |x|`, refusing non-finite and zero vectors by name.
pub(crate) fn unit(x: DVec3, what: &'static str) -> Result<DVec3, CameraError> {
    finite(x, what)?;
    let len = x.length();
    if len == 0.0 {
        return Err(CameraError::ZeroVector { what });
    }
    if !len.is_finite() {
        // Components near f64::MAX overflow the squared length; scale first.
        let m = x.abs().max_element();
        return Ok((x / m).normalize());
    }
    Ok(x / len)
}

/// Refuse a vector with a NaN or infinite component.
pub(crate) fn finite(x: DVec3, what: &'static str) -> Result<(), CameraError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(CameraError::NonFinite {
            what,
            value: show(x),
        })
    }
}

/// A vector as `x,y,z`, the way the CLI takes it.
pub(crate) fn show(x: DVec3) -> String {
    format!("{},{},{}", x.x, x.y, x.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn course_default_camera_has_plus_x_on_the_right() {
        let f = Frame::new(DVec3::Z, DVec3::Y, Handedness::Course).unwrap();
        assert_eq!(f.u, DVec3::X);
        assert_eq!(f.v, DVec3::Y);
        assert_eq!(f.w, -DVec3::Z);
    }

    #[test]
    fn lecture_frame_is_right_handed() {
        let f = Frame::new(DVec3::Z, DVec3::Y, Handedness::Right).unwrap();
        assert_eq!(f.u, -DVec3::X);
        assert_eq!(f.v, DVec3::Y);
        assert_eq!(f.u.cross(f.v), f.w);
        // Looking down −z (the usual OpenGL camera), +x is on the right.
        let g = Frame::new(-DVec3::Z, DVec3::Y, Handedness::Right).unwrap();
        assert_eq!(g.u, DVec3::X);
    }

    #[test]
    fn up_is_re_orthogonalised() {
        let f = Frame::new(DVec3::new(0.0, -0.1, 0.9), DVec3::Y, Handedness::Course).unwrap();
        assert!(f.u.dot(f.v).abs() < 1e-15 && f.v.dot(f.w).abs() < 1e-15);
        assert!((f.v.length() - 1.0).abs() < 1e-15);
        assert!(f.v.y > 0.99);
    }

    #[test]
    fn degenerate_inputs_are_errors() {
        assert!(matches!(
            Frame::new(DVec3::Y * 3.0, DVec3::Y, Handedness::Right),
            Err(CameraError::UpParallel { .. })
        ));
        assert!(matches!(
            Frame::new(DVec3::Y, -DVec3::Y, Handedness::Course),
            Err(CameraError::UpParallel { .. })
        ));
        assert!(matches!(
            Frame::new(DVec3::ZERO, DVec3::Y, Handedness::Right),
            Err(CameraError::ZeroVector {
                what: "view direction"
            })
        ));
        assert!(matches!(
            Frame::new(DVec3::Z, DVec3::ZERO, Handedness::Right),
            Err(CameraError::ZeroVector { what: "up" })
        ));
        assert!(matches!(
            Frame::new(DVec3::new(f64::NAN, 0.0, 1.0), DVec3::Y, Handedness::Right),
            Err(CameraError::NonFinite { .. })
        ));
    }

    #[test]
    fn huge_vectors_normalise() {
        let f = Frame::new(
            DVec3::new(0.0, 0.0, 1e308),
            DVec3::Y * 1e308,
            Handedness::Course,
        );
        assert_eq!(f.unwrap().u, DVec3::X);
    }
}
