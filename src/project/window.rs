//! The image rectangle on the image plane: how large it is (a field of view, a lens, or a
//! view-volume size) and where it sits (centred, or shifted like a view camera's lens).
//!
//! Pixels are square: one measure fixes the rectangle's size along one axis and the image's
//! aspect ratio gives the other.

use glam::DVec2;

use super::error::CameraError;

/// Which extent of the image a size or an angle measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Axis {
    /// Top to bottom.
    #[default]
    Vertical,
    /// Left to right.
    Horizontal,
    /// Corner to corner.
    Diagonal,
}

/// How wide a perspective camera sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldOfView {
    /// Half of the vertical angle, in degrees: the course scene format's `ha` (so 45 sees 90°
    /// from top to bottom).
    HalfVerticalDeg(f64),
    /// The full angle between the rays through opposite edges (or corners) of the image, in
    /// degrees: the lecture's fov = 2·arctan(h / 2d).
    FullDeg {
        /// The extent the angle spans.
        axis: Axis,
        /// The angle in degrees, strictly between 0 and 180.
        deg: f64,
    },
    /// A lens in front of a sensor, both in millimetres: the projection distance is the focal
    /// length and the image rectangle is the largest centred crop of the sensor with the image's
    /// aspect ratio (so pixels stay square).
    Lens {
        /// Focal length in millimetres.
        focal_mm: f64,
        /// Sensor width and height in millimetres.
        sensor_mm: DVec2,
    },
}

impl FieldOfView {
    /// The full field of view when none is chosen, in degrees (across the chosen axis).
    pub const DEFAULT_FULL_DEG: f64 = 60.0;
}

/// The size of a parallel projection's view volume, across one axis, in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    /// The extent measured.
    pub axis: Axis,
    /// Its length in world units.
    pub size: f64,
}

impl Extent {
    /// The view volume's size when none is chosen, in world units: −1 to 1 across the axis.
    pub const DEFAULT_SIZE: f64 = 2.0;
}

/// The image rectangle in image-plane coordinates (the lecture's l, r, b, t): `u` runs from
/// `left` to `right`, `v` from `bottom` to `top`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// u of the left edge.
    pub left: f64,
    /// u of the right edge.
    pub right: f64,
    /// v of the bottom edge.
    pub bottom: f64,
    /// v of the top edge.
    pub top: f64,
}

impl Window {
    /// The centred rectangle with half-extent `half` along `axis` for an image `aspect` =
    /// width / height.
    pub(crate) fn centred(axis: Axis, half: f64, aspect: f64) -> Window {
        let half_height = match axis {
            Axis::Vertical => half,
            Axis::Horizontal => half / aspect,
            Axis::Diagonal => half / aspect.hypot(1.0),
        };
        let half_width = half_height * aspect;
        Window {
            left: -half_width,
            right: half_width,
            bottom: -half_height,
            top: half_height,
        }
    }

    /// The same rectangle moved by `by` in image-plane units.
    pub(crate) fn moved(self, by: DVec2) -> Window {
        Window {
            left: self.left + by.x,
            right: self.right + by.x,
            bottom: self.bottom + by.y,
            top: self.top + by.y,
        }
    }

    /// Width (r − l).
    pub fn width(&self) -> f64 {
        self.right - self.left
    }

    /// Height (t − b).
    pub fn height(&self) -> f64 {
        self.top - self.bottom
    }

    /// The centre ((l + r)/2, (b + t)/2).
    pub fn centre(&self) -> DVec2 {
        DVec2::new(
            0.5 * (self.left + self.right),
            0.5 * (self.bottom + self.top),
        )
    }
}

/// tan(full/2) for a full angle in degrees, accurate near both ends of (0°, 180°): near 180° it is
/// computed as cot((180° − full)/2), where the subtraction is exact (Sterbenz), so 179.999° does
/// not lose five digits to the pole of tan.
pub fn tan_half_deg(full_deg: f64) -> Result<f64, CameraError> {
    if !(full_deg > 0.0 && full_deg < 180.0) {
        return Err(CameraError::FovOutOfRange { deg: full_deg });
    }
    Ok(if full_deg <= 90.0 {
        (0.5 * full_deg).to_radians().tan()
    } else {
        1.0 / (0.5 * (180.0 - full_deg)).to_radians().tan()
    })
}

/// The full angle in degrees whose half has tangent `t` (the inverse of [`tan_half_deg`]), with
/// the same care near 180°.
pub fn full_deg_from_tan_half(t: f64) -> f64 {
    if t <= 1.0 {
        2.0 * t.atan().to_degrees()
    } else {
        180.0 - 2.0 * (1.0 / t).atan().to_degrees()
    }
}

/// A size that must be finite and positive.
pub(crate) fn positive(value: f64, what: &'static str) -> Result<f64, CameraError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CameraError::NonPositiveSize { what, value })
    }
}

/// A parameter that must be finite.
pub(crate) fn finite_param(value: f64, what: &'static str) -> Result<f64, CameraError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CameraError::NonFiniteParameter { what, value })
    }
}

impl FieldOfView {
    /// The projection distance d and the centred window at that distance, for an image `aspect`
    /// = width / height.
    pub(crate) fn resolve(self, aspect: f64) -> Result<(f64, Window), CameraError> {
        match self {
            FieldOfView::HalfVerticalDeg(ha) => {
                if !(ha > 0.0 && ha < 90.0) {
                    return Err(CameraError::FovOutOfRange { deg: 2.0 * ha });
                }
                Ok((
                    1.0,
                    Window::centred(Axis::Vertical, tan_half_deg(2.0 * ha)?, aspect),
                ))
            }
            FieldOfView::FullDeg { axis, deg } => {
                Ok((1.0, Window::centred(axis, tan_half_deg(deg)?, aspect)))
            }
            FieldOfView::Lens {
                focal_mm,
                sensor_mm,
            } => {
                if !(focal_mm.is_finite() && focal_mm > 0.0) {
                    return Err(CameraError::NonPositiveFocal { mm: focal_mm });
                }
                let w = positive(sensor_mm.x, "sensor width (mm)")?;
                let h = positive(sensor_mm.y, "sensor height (mm)")?;
                let window = if w / h > aspect {
                    Window::centred(Axis::Vertical, 0.5 * h, aspect)
                } else {
                    Window::centred(Axis::Horizontal, 0.5 * w, aspect)
                };
                Ok((focal_mm, window))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tan_half_is_accurate_at_both_ends() {
        // tan(0.5e-6°) = 0.5e-6·π/180 to first order; the cubic term is 1e-26 relative.
        let t = tan_half_deg(1e-6).unwrap();
        let want = 0.5e-6_f64.to_radians();
        assert!(((t - want) / want).abs() < 1e-15, "{t} vs {want}");
        // tan(x/2) for x = 179.999 (as an f64, 180 − x = 0.00100000000000477…): cot(y) with
        // y = (180 − x)/2 in radians, = 1/y − y/3 − y³/45 (the last term is 1e-27 relative).
        let t = tan_half_deg(179.999).unwrap();
        let y = (0.5 * (180.0 - 179.999_f64)).to_radians();
        let want = 1.0 / y - y / 3.0;
        assert!(((t - want) / want).abs() < 1e-15, "{t} vs {want}");
        // The naive tan(89.9995°) is off in the 11th digit.
        let naive = (0.5 * 179.999_f64).to_radians().tan();
        assert!(((naive - want) / want).abs() > 1e-12);
        assert!((full_deg_from_tan_half(t) - 179.999).abs() < 1e-11);
        assert!((full_deg_from_tan_half(tan_half_deg(1e-6).unwrap()) - 1e-6).abs() < 1e-19);
    }

    #[test]
    fn out_of_range_angles_are_errors() {
        for deg in [0.0, -1.0, 180.0, 200.0, f64::NAN, f64::INFINITY] {
            assert!(tan_half_deg(deg).is_err(), "{deg}");
        }
        assert!(FieldOfView::HalfVerticalDeg(90.0).resolve(1.0).is_err());
        assert!(FieldOfView::HalfVerticalDeg(0.0).resolve(1.0).is_err());
    }

    #[test]
    fn windows_keep_pixels_square() {
        let w = Window::centred(Axis::Diagonal, 5.0, 4.0 / 3.0);
        assert!((w.width() - 8.0).abs() < 1e-15 && (w.height() - 6.0).abs() < 1e-15);
        let w = Window::centred(Axis::Horizontal, 2.0, 2.0);
        assert_eq!((w.left, w.right, w.bottom, w.top), (-2.0, 2.0, -1.0, 1.0));
    }

    #[test]
    fn lens_crops_the_sensor_to_the_image_aspect() {
        let lens = FieldOfView::Lens {
            focal_mm: 50.0,
            sensor_mm: DVec2::new(36.0, 24.0),
        };
        // A square image uses the sensor's full height.
        let (d, w) = lens.resolve(1.0).unwrap();
        assert_eq!((d, w.width(), w.height()), (50.0, 24.0, 24.0));
        // A 2:1 image uses its full width.
        let (_, w) = lens.resolve(2.0).unwrap();
        assert_eq!((w.width(), w.height()), (36.0, 18.0));
        let bad = FieldOfView::Lens {
            focal_mm: 0.0,
            sensor_mm: DVec2::new(36.0, 24.0),
        };
        assert_eq!(
            bad.resolve(1.0),
            Err(CameraError::NonPositiveFocal { mm: 0.0 })
        );
    }
}
