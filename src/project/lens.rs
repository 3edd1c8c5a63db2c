//! Lenses and sensors: the field of view a focal length gives on a sensor
//! (fov = 2·arctan(h / 2d), the lecture's formula with d the focal length), the focal length for
//! an angle, crop factors and equivalent focal lengths, and the size an object takes on the
//! sensor (y' = d·y / z).
//!
//! Lenses are modelled as pinholes at the focal length (focused at infinity), as the lecture's
//! table does; [`Magnification`] also gives the thin-lens value for a lens focused on the object.

use glam::DVec2;

use super::error::CameraError;
use super::units::parse_length_mm;
use super::window::{Axis, full_deg_from_tan_half, tan_half_deg};

/// An image sensor (or film frame), in millimetres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// Width in millimetres.
    pub width_mm: f64,
    /// Height in millimetres.
    pub height_mm: f64,
}

/// Named sensor formats: name, width and height in millimetres.
pub const SENSORS: &[(&str, f64, f64)] = &[
    ("full-frame", 36.0, 24.0),
    ("aps-c", 23.5, 15.6),
    ("aps-c-canon", 22.3, 14.9),
    ("m43", 17.3, 13.0),
    ("1in", 13.2, 8.8),
    ("super35", 24.89, 18.66),
];

/// A sensor description that could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "unknown sensor '{0}': expected full-frame, aps-c, aps-c-canon, m43, 1in, super35 or WxH with a unit (like 36x24mm)"
)]
pub struct SensorError(pub String);

impl Sensor {
    /// The 35 mm film frame (36 × 24 mm), the reference for crop factors.
    pub const FULL_FRAME: Sensor = Sensor {
        width_mm: 36.0,
        height_mm: 24.0,
    };

    /// A checked sensor size.
    pub fn new(width_mm: f64, height_mm: f64) -> Result<Sensor, CameraError> {
        for (what, value) in [
            ("sensor width (mm)", width_mm),
            ("sensor height (mm)", height_mm),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(CameraError::NonPositiveSize { what, value });
            }
        }
        Ok(Sensor {
            width_mm,
            height_mm,
        })
    }

    /// A named format ([`SENSORS`]) or `WxH` with a unit after the height or after each number
    /// (`36x24mm`, `1.4x0.9in`, `36mmx24mm`).
    pub fn parse(text: &str) -> Result<Sensor, SensorError> {
        let t = text.trim();
        if let Some(&(_, w, h)) = SENSORS
            .iter()
            .find(|(name, ..)| name.eq_ignore_ascii_case(t))
        {
            return Ok(Sensor {
                width_mm: w,
                height_mm: h,
            });
        }
        let bad = || SensorError(text.to_string());
        let (w, h) = t.split_once(['x', 'X']).ok_or_else(bad)?;
        let h_mm = parse_length_mm(h).map_err(|_| bad())?;
        // The unit written after the height applies to a bare width too.
        let unit = h
            .trim()
            .trim_start_matches(|c: char| c.is_ascii_digit() || c == '.');
        let w_mm = if w.trim().parse::<f64>().is_ok() {
            parse_length_mm(&format!("{}{unit}", w.trim()))
        } else {
            parse_length_mm(w)
        }
        .map_err(|_| bad())?;
        Sensor::new(w_mm, h_mm).map_err(|_| bad())
    }

    /// A sensor `factor` times smaller than full frame (same 3:2 shape).
    pub fn from_crop_factor(factor: f64) -> Result<Sensor, CameraError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(CameraError::NonPositiveSize {
                what: "crop factor",
                value: factor,
            });
        }
        Sensor::new(36.0 / factor, 24.0 / factor)
    }

    /// The extent across `axis`, in millimetres.
    pub fn extent_mm(&self, axis: Axis) -> f64 {
        match axis {
            Axis::Vertical => self.height_mm,
            Axis::Horizontal => self.width_mm,
            Axis::Diagonal => self.width_mm.hypot(self.height_mm),
        }
    }

    /// Full frame's diagonal over this one's: how much narrower a lens sees here.
    pub fn crop_factor(&self) -> f64 {
        Sensor::FULL_FRAME.extent_mm(Axis::Diagonal) / self.extent_mm(Axis::Diagonal)
    }

    /// The size as a vector (width, height) in millimetres.
    pub fn size_mm(&self) -> DVec2 {
        DVec2::new(self.width_mm, self.height_mm)
    }
}

/// A focal length that must be finite and positive.
fn focal(focal_mm: f64) -> Result<f64, CameraError> {
    if focal_mm.is_finite() && focal_mm > 0.0 {
        Ok(focal_mm)
    } else {
        Err(CameraError::NonPositiveFocal { mm: focal_mm })
    }
}

/// The full field of view in degrees across `axis` of `sensor` behind a lens of `focal_mm`:
/// 2·arctan(extent / 2f).
pub fn fov_deg(focal_mm: f64, sensor: Sensor, axis: Axis) -> Result<f64, CameraError> {
    let f = focal(focal_mm)?;
    Ok(full_deg_from_tan_half(sensor.extent_mm(axis) / (2.0 * f)))
}

/// The focal length in millimetres that gives a full field of view of `deg` across `axis`:
/// extent / (2·tan(deg/2)).
pub fn focal_mm_for_fov(deg: f64, sensor: Sensor, axis: Axis) -> Result<f64, CameraError> {
    Ok(sensor.extent_mm(axis) / (2.0 * tan_half_deg(deg)?))
}

/// The focal length on `to` that sees the same diagonal field of view as `focal_mm` on `from`
/// (the "35 mm equivalent" when `to` is full frame).
pub fn equivalent_focal_mm(focal_mm: f64, from: Sensor, to: Sensor) -> Result<f64, CameraError> {
    Ok(focal(focal_mm)? * to.extent_mm(Axis::Diagonal) / from.extent_mm(Axis::Diagonal))
}

/// How large an object appears on the sensor (and in pixels).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Magnification {
    /// f / D: the lecture's y' = d·y/z with the image plane at the focal length.
    pub pinhole: f64,
    /// f / (D − f): a thin lens focused on the object (`None` when D ≤ f: no real image).
    pub thin_lens: Option<f64>,
    /// Object size on the sensor in millimetres (pinhole).
    pub on_sensor_mm: f64,
    /// Object size in pixels when the image has `pixels` across the sensor's crop to its aspect
    /// ratio (pinhole; `None` without an image size).
    pub pixels: Option<f64>,
}

/// The magnification of an object of `size_mm` at `distance_mm` from a lens of `focal_mm`, and
/// its size in pixels for an image of `pixels` (width, height) taken from the largest centred
/// crop of `sensor` with the image's aspect ratio.
pub fn magnification(
    focal_mm: f64,
    distance_mm: f64,
    size_mm: f64,
    sensor: Sensor,
    pixels: Option<(u32, u32)>,
) -> Result<Magnification, CameraError> {
    let f = focal(focal_mm)?;
    for (what, value) in [
        ("distance (mm)", distance_mm),
        ("object size (mm)", size_mm),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CameraError::NonPositiveSize { what, value });
        }
    }
    let pinhole = f / distance_mm;
    let thin_lens = (distance_mm > f).then(|| f / (distance_mm - f));
    let on_sensor_mm = size_mm * pinhole;
    let pixels = pixels.map(|(w, h)| {
        let (w, h) = (f64::from(w), f64::from(h));
        // Pixels per millimetre of the crop: the image's full width spans the sensor width
        // unless the sensor is relatively wider, then its height spans the sensor height.
        let per_mm = if sensor.width_mm / sensor.height_mm > w / h {
            h / sensor.height_mm
        } else {
            w / sensor.width_mm
        };
        on_sensor_mm * per_mm
    });
    Ok(Magnification {
        pinhole,
        thin_lens,
        on_sensor_mm,
        pixels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lecture's table for 35 mm film (36 × 24 mm): vertical field of view.
    #[test]
    fn lecture_focal_length_table() {
        for (f, want) in [(18.0, 67.0), (28.0, 46.0), (50.0, 27.0), (100.0, 14.0)] {
            let v = fov_deg(f, Sensor::FULL_FRAME, Axis::Vertical).unwrap();
            assert_eq!(v.round(), want, "{f} mm: {v}");
        }
        // Exact values: 2·atan(12/18) = 67.3801350519…°, 2·atan(12/50) = 26.9914665615…°.
        let v = fov_deg(18.0, Sensor::FULL_FRAME, Axis::Vertical).unwrap();
        assert!((v - 67.380_135_051_959_57).abs() < 1e-12, "{v}");
        let v = fov_deg(50.0, Sensor::FULL_FRAME, Axis::Vertical).unwrap();
        assert!((v - 26.991_466_561_591_622).abs() < 1e-12, "{v}");
    }

    #[test]
    fn fov_focal_fov_round_trips_to_1e_12() {
        for axis in [Axis::Vertical, Axis::Horizontal, Axis::Diagonal] {
            for deg in [
                1e-6, 0.01, 1.0, 27.0, 46.0, 90.0, 120.0, 170.0, 179.0, 179.999,
            ] {
                let f = focal_mm_for_fov(deg, Sensor::FULL_FRAME, axis).unwrap();
                let back = fov_deg(f, Sensor::FULL_FRAME, axis).unwrap();
                assert!(f.is_finite() && f > 0.0);
                assert!(
                    ((back - deg) / deg).abs() < 1e-12,
                    "{deg}° → {f} mm → {back}°"
                );
            }
        }
        // fov 1e-6° on 24 mm: f = 12 / tan(0.5e-6°) = 1.375098708…e9 mm.
        let f = focal_mm_for_fov(1e-6, Sensor::FULL_FRAME, Axis::Vertical).unwrap();
        assert!(((f - 1.375_098_708_313_976e9) / f).abs() < 1e-13, "{f}");
    }

    #[test]
    fn bad_lenses_are_errors() {
        for mm in [0.0, -1.0, f64::NAN] {
            assert!(fov_deg(mm, Sensor::FULL_FRAME, Axis::Vertical).is_err());
        }
        for deg in [0.0, 180.0, -3.0] {
            assert!(focal_mm_for_fov(deg, Sensor::FULL_FRAME, Axis::Vertical).is_err());
        }
        assert!(Sensor::new(0.0, 24.0).is_err());
        assert!(Sensor::from_crop_factor(0.0).is_err());
    }

    #[test]
    fn sensors_parse_by_name_and_size() {
        assert_eq!(Sensor::parse("full-frame"), Ok(Sensor::FULL_FRAME));
        assert_eq!(Sensor::parse("36x24mm"), Ok(Sensor::FULL_FRAME));
        assert_eq!(Sensor::parse("36mmx2.4cm"), Ok(Sensor::FULL_FRAME));
        let s = Sensor::parse("1x0.5in").unwrap();
        assert_eq!((s.width_mm, s.height_mm), (25.4, 12.7));
        for bad in ["", "36x", "x24mm", "0x24mm", "big", "36x24ft"] {
            assert!(Sensor::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn crop_factors_and_equivalents() {
        let apsc = Sensor::parse("aps-c-canon").unwrap();
        assert!((apsc.crop_factor() - 1.6137).abs() < 1e-3);
        // 50 mm on Canon APS-C sees like 80.7 mm on full frame.
        let e = equivalent_focal_mm(50.0, apsc, Sensor::FULL_FRAME).unwrap();
        assert!((e - 50.0 * apsc.crop_factor()).abs() < 1e-12);
        let m43 = Sensor::parse("m43").unwrap();
        assert!((m43.crop_factor() - 2.0).abs() < 0.01);
        let s = Sensor::from_crop_factor(2.0).unwrap();
        assert_eq!((s.width_mm, s.height_mm), (18.0, 12.0));
    }

    #[test]
    fn magnification_of_a_person() {
        // 1.8 m at 10 m through 50 mm: 9 mm on the sensor (pinhole), 9/24 of a 4000-row image.
        let m = magnification(
            50.0,
            10_000.0,
            1800.0,
            Sensor::FULL_FRAME,
            Some((6000, 4000)),
        )
        .unwrap();
        assert!((m.on_sensor_mm - 9.0).abs() < 1e-12);
        assert!((m.pixels.unwrap() - 1500.0).abs() < 1e-9);
        assert!((m.thin_lens.unwrap() - 50.0 / 9950.0).abs() < 1e-15);
        assert_eq!(
            magnification(50.0, 40.0, 1.0, Sensor::FULL_FRAME, None)
                .unwrap()
                .thin_lens,
            None
        );
        assert!(magnification(50.0, 0.0, 1.0, Sensor::FULL_FRAME, None).is_err());
    }
}
