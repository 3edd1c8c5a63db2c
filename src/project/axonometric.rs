//! Axonometric views: orthographic projections whose plane is tilted against all three world
//! axes (the lecture's "projection plane perpendicular to projection direction but not parallel
//! to coordinate planes"). They differ only in the view direction, so they are orthographic
//! [`Camera`](super::camera::Camera)s oriented by two angles; the world's +y is up.

use glam::DVec3;

use super::error::CameraError;
use super::window::finite_param;

/// A view direction given by azimuth and elevation of the viewer, seen from the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axonometric {
    /// Rotation of the viewer about +y, from +z towards +x, in degrees.
    pub azimuth_deg: f64,
    /// Height of the viewer above the x-z plane, in degrees (−90, 90).
    pub elevation_deg: f64,
}

impl Axonometric {
    /// All three axes equally foreshortened (by √(2/3) ≈ 0.816): azimuth 45°, elevation
    /// arctan(1/√2) ≈ 35.264°.
    pub fn isometric() -> Axonometric {
        Axonometric {
            azimuth_deg: 45.0,
            elevation_deg: (1.0 / 2f64.sqrt()).atan().to_degrees(),
        }
    }

    /// x and y equally foreshortened, z differently: the azimuth is arcsin(tan elevation), so the
    /// elevation must be below 45°. The drafting convention x : y : z = 1 : 1 : ½ is elevation
    /// arcsin(1/3) ≈ 19.471° ([`Axonometric::DIMETRIC_ELEVATION_DEG`]).
    pub fn dimetric(elevation_deg: f64) -> Result<Axonometric, CameraError> {
        let e = finite_param(elevation_deg, "dimetric elevation (degrees)")?;
        let s = e.to_radians().tan();
        if !(e > 0.0 && e < 45.0) {
            return Err(CameraError::OutOfRange {
                what: "dimetric elevation",
                value: e,
                expected: "an angle strictly between 0° and 45°",
            });
        }
        Ok(Axonometric {
            azimuth_deg: s.asin().to_degrees(),
            elevation_deg: e,
        })
    }

    /// The elevation of the 1 : 1 : ½ dimetric view, arcsin(1/3) in degrees.
    pub const DIMETRIC_ELEVATION_DEG: f64 = 19.471_220_634_490_69;

    /// The azimuth of the trimetric view when none is chosen (`toolkit project`, the sheet of
    /// classical views), in degrees.
    pub const TRIMETRIC_AZIMUTH_DEG: f64 = 30.0;

    /// The elevation of the trimetric view when none is chosen, in degrees.
    pub const TRIMETRIC_ELEVATION_DEG: f64 = 25.0;

    /// Any two angles (a trimetric view unless they happen to make two axes equal).
    pub fn trimetric(azimuth_deg: f64, elevation_deg: f64) -> Result<Axonometric, CameraError> {
        Ok(Axonometric {
            azimuth_deg: finite_param(azimuth_deg, "azimuth (degrees)")?,
            elevation_deg: finite_param(elevation_deg, "elevation (degrees)")?,
        })
    }

    /// The unit direction from the viewer towards the target.
    pub fn view_dir(&self) -> DVec3 {
        let (a, e) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        -DVec3::new(e.cos() * a.sin(), e.sin(), e.cos() * a.cos())
    }

    /// How long a unit length along world x, y and z appears in the image: √(1 − n_i²) for the
    /// view direction n.
    pub fn foreshortening(&self) -> DVec3 {
        let n = self.view_dir();
        (DVec3::ONE - n * n).max(DVec3::ZERO).map(f64::sqrt)
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;
    use crate::project::camera::{Camera, CameraSpec, Projection, View};
    use crate::project::frame::Handedness;
    use crate::project::window::{Axis, Extent};

    #[test]
    fn isometric_foreshortens_all_axes_alike() {
        let f = Axonometric::isometric().foreshortening();
        let want = (2.0f64 / 3.0).sqrt();
        assert!((f - DVec3::splat(want)).abs().max_element() < 1e-15, "{f}");
    }

    #[test]
    fn dimetric_default_is_one_one_half() {
        assert!(
            (Axonometric::DIMETRIC_ELEVATION_DEG - (1.0f64 / 3.0).asin().to_degrees()).abs()
                < 1e-13
        );
        let f = Axonometric::dimetric(Axonometric::DIMETRIC_ELEVATION_DEG)
            .unwrap()
            .foreshortening();
        assert!(
            (f.x - f.y).abs() < 1e-15 && (f.z / f.x - 0.5).abs() < 1e-14,
            "{f}"
        );
        assert!(Axonometric::dimetric(45.0).is_err() && Axonometric::dimetric(0.0).is_err());
    }

    #[test]
    fn image_lengths_match_the_foreshortening() {
        let axo = Axonometric::trimetric(30.0, 25.0).unwrap();
        let cam = Camera::new(&CameraSpec {
            eye: DVec3::ZERO,
            view: View::Dir(axo.view_dir()),
            up: DVec3::Y,
            handedness: Handedness::Right,
            projection: Projection::Orthographic {
                extent: Extent {
                    axis: Axis::Vertical,
                    size: 4.0,
                },
            },
            width: 100,
            height: 100,
        })
        .unwrap();
        let f = axo.foreshortening();
        let origin = cam.project(DVec3::ZERO).plane.unwrap();
        for (axis, want) in [(DVec3::X, f.x), (DVec3::Y, f.y), (DVec3::Z, f.z)] {
            let got: DVec2 = cam.project(axis).plane.unwrap() - origin;
            assert!(
                (got.length() - want).abs() < 1e-14,
                "{axis}: {} vs {want}",
                got.length()
            );
        }
    }
}
