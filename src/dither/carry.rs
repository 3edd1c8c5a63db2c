//! What the loops that carry error share: the clamp of accumulated values around the working
//! cube ([`OVERSHOOT`]), the share of an error the palette cannot pay back that is still handed
//! on ([`DAMPING`]), and the wavefront's wait for the row (or band) above ([`wait_until`]).

use std::sync::atomic::{AtomicUsize, Ordering};

/// How far outside the unit cube an accumulated value may go before it is clamped. Clamping at
/// the cube itself would drop error wherever the nearest colour (judged in Oklab) is not the
/// nearest in the working space: a dark grey dithered to black and white in linear light turns
/// white from linear 0.125 on (Oklab's midpoint), so its values swing down to -0.875, and
/// clamping those at 0 brightens the area (sRGB 128 came out linear 0.252 instead of 0.216).
/// One unit each side holds every such swing; beyond it, error that the palette cannot pay
/// back (a colour outside its gamut) is dropped instead of growing without bound.
pub(crate) const OVERSHOOT: f32 = 1.0;

/// The share of an error too large for the palette to pay back that is still handed on.
pub(crate) const DAMPING: f32 = 0.75;

/// Wait until `progress` (of a row or band on another thread) reaches `n`.
pub(crate) fn wait_until(progress: &AtomicUsize, n: usize) {
    let mut spins = 0u32;
    while progress.load(Ordering::Acquire) < n {
        // The other thread may be descheduled on a busy machine.
        if spins < 256 {
            std::hint::spin_loop();
            spins += 1;
        } else {
            std::thread::yield_now();
        }
    }
}
