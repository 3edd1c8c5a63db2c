//! Why a camera (or a lens) could not be built: one variant per kind of bad input, each message
//! naming the value and what was expected.

/// A camera specification that does not describe a camera.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CameraError {
    /// A vector (eye, direction, look-at offset, up, plane normal) had a NaN or infinite component.
    #[error("{what} ({value}) is not finite: expected three finite numbers")]
    NonFinite {
        /// Which vector.
        what: &'static str,
        /// The value given.
        value: String,
    },
    /// A direction had zero length (or the look-at point equals the eye).
    #[error("{what} has zero length: expected a non-zero vector")]
    ZeroVector {
        /// Which vector.
        what: &'static str,
    },
    /// The up hint is parallel to the view direction (or the image-plane normal), so no frame
    /// can be built from them.
    #[error(
        "up {up} is parallel to the view direction {dir}: expected an up hint that is not parallel to it"
    )]
    UpParallel {
        /// The up hint given.
        up: String,
        /// The direction the frame is built around.
        dir: String,
    },
    /// A field of view outside (0°, 180°).
    #[error(
        "field of view {deg}° is out of range: expected a full angle strictly between 0° and 180°"
    )]
    FovOutOfRange {
        /// The full angle, in degrees.
        deg: f64,
    },
    /// A focal length that is zero, negative or not finite.
    #[error("focal length {mm} mm: expected a finite length greater than 0")]
    NonPositiveFocal {
        /// The focal length given, in millimetres.
        mm: f64,
    },
    /// A sensor or view-volume size that is zero, negative or not finite.
    #[error("{what} {value}: expected a finite size greater than 0")]
    NonPositiveSize {
        /// Which size.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// An image with zero width or height.
    #[error("image size {width}x{height}: expected at least 1x1 pixels")]
    ZeroImage {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// A parameter (shift, oblique angle, depth scale) that is not a finite number.
    #[error("{what} {value}: expected a finite number")]
    NonFiniteParameter {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The view direction does not reach the image plane given by a different plane normal.
    #[error(
        "view direction {dir} does not meet the image plane with normal {normal}: expected the normal within 90° of the view direction"
    )]
    PlaneFacingAway {
        /// The view direction.
        dir: String,
        /// The image-plane normal (pointing from the eye into the scene).
        normal: String,
    },
}
