//! Projection maths: the lecture's parallel and perspective projections, shifted perspective and
//! the camera that both projects points and generates eye rays (`toolkit project` and the ray
//! tracer use the same [`Camera`]).
//!
//! * [`Camera`] (`camera.rs`): the contract shared with the tracer: spec → checked camera →
//!   `ray(x, y)`, `project(p)`, `unproject(pixel, depth)`.
//! * [`Frame`], [`Handedness`] (`frame.rs`): the (u, v, w) frame by Gram–Schmidt, in the lecture's
//!   right-handed convention or the course scene files' one.
//! * [`FieldOfView`], [`Window`], [`Extent`], [`Axis`] (`window.rs`): the image rectangle.

mod camera;
mod error;
mod frame;
mod window;

pub use camera::{Camera, CameraSpec, Projected, Projection, Ray, View};
pub use error::CameraError;
pub use frame::{Frame, Handedness};
pub use window::{Axis, Extent, FieldOfView, Window, full_deg_from_tan_half, tan_half_deg};
