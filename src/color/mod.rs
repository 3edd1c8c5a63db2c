//! Colour maths: the sRGB transfer function and the YUV matrices and inversion of the lecture.
//!
//! Transfer functions come from `palette` (never hand-typed constants); what this module adds is
//! the lecture's YUV inversion, exact to its coefficients, and the fast fused kernel that runs it.

pub mod invert;
pub mod srgb;
pub mod yuv;
