//! The lecture's colour inversion: to Y'UV, set Y (or keep it), negate U and V, back to RGB,
//! clamp, quantise.
//!
//! The whole transform is affine before the clamp — `out = A·rgb + bias` with
//! `A = M⁻¹·D·M` — so it runs as one fused pass. Three arithmetic paths share that plan:
//!
//! * **exact** (default, [`Quantize::Round`]): `A` and `bias` are held as integers in units of
//!   10⁻⁶ of a level. For all three matrix pairs every entry of `A` is a multiple of 10⁻⁶ (the
//!   lecture's are products of three-decimal numbers; the exact pairs reduce to
//!   `A = −I + 1·[Kr Kg Kb]`), so the pre-clamp value of every 8- and 16-bit pixel is computed
//!   exactly and rounding to nearest (halves up) is decided by the true value, not by float noise:
//!   every grey lands exactly on 127.5 and becomes 128.
//! * **C-compatible** ([`Quantize::Truncate`]): the lecture's C, operation by operation —
//!   `float` storage, `double` arithmetic, `float * 255` truncated to a byte — so its output is
//!   reproduced bit for bit (checked against the compiled lecture code in `tests/shared`).
//! * **float**: 32-bit float images are transformed in f64 and clamped, never quantised.
//!
//! `--clamp preserve-hue` replaces the per-channel clamp by a pull toward the grey of the same
//! luma along the chroma direction, which keeps the hue of out-of-gamut colours.

mod kernel;
mod pixel;
mod plan;

pub use kernel::invert_image;
pub use plan::{ClampMode, ClampStats, InvertError, InvertOptions, LumaMode, Quantize};
