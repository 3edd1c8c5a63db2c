//! Projection maths: the lecture's parallel and perspective projections, shifted perspective and
//! the camera that both projects points and generates eye rays (`toolkit project` and the ray
//! tracer use the same [`Camera`]).
//!
//! * [`Camera`] (`camera.rs`): the contract shared with the tracer: spec → checked camera →
//!   `ray(x, y)`, `project(p)`, `unproject(pixel, depth)`.
//! * [`Frame`], [`Handedness`] (`frame.rs`): the (u, v, w) frame by Gram–Schmidt, in the lecture's
//!   right-handed convention or the course scene files' one.
//! * [`FieldOfView`], [`Window`], [`Extent`], [`Axis`] (`window.rs`): the image rectangle.
//! * [`Sensor`], [`fov_deg`], [`focal_mm_for_fov`], [`magnification`] (`lens.rs`): lenses and
//!   sensors; [`parse_length_mm`], [`parse_angle_deg`] (`units.rs`): values with units.
//! * [`Axonometric`] (`axonometric.rs`): isometric, dimetric and trimetric view directions.
//! * [`Wireframe`] (`wire.rs`): OBJ edges and the built-in objects; [`Canvas`], [`sheet`]
//!   (`draw.rs`): antialiased wireframe drawings and the sheet of classical views.
//! * [`parse_points`] (`points.rs`): point lists as CSV or whitespace-separated text.

mod axonometric;
mod camera;
mod draw;
mod error;
mod frame;
mod lens;
mod points;
mod units;
mod window;
mod wire;

pub use axonometric::Axonometric;
pub use camera::{Camera, CameraSpec, Projected, Projection, Ray, RayRows, View};
pub use draw::{Canvas, LINE_WIDTH_PX, SHEET_VIEWS, classical_views, sheet};
pub use error::CameraError;
pub use frame::{Frame, Handedness};
pub use lens::{
    Magnification, SENSORS, Sensor, SensorError, equivalent_focal_mm, focal_mm_for_fov, fov_deg,
    magnification,
};
pub use points::{PointError, PointsError, parse_points, parse_vec3};
pub use units::{UnitError, parse_angle_deg, parse_length_mm};
pub use window::{Axis, Extent, FieldOfView, Window, full_deg_from_tan_half, tan_half_deg};
pub use wire::{BUILT_IN, WireError, Wireframe};
