//! Error-diffusion kernels as data: the destinations of a pixel's error ([`Tap`]), reaching at
//! most [`MAX_REACH`] columns either side and rows down. The `--matrix` formats build them
//! (`matrix.rs`, where the classic kernels are written down too); `diffusion.rs` runs them.

/// The farthest a kernel may reach: columns either side of the current pixel, and rows below
/// it (the parsers reject larger kernels; the classic ones reach 2 and 2).
pub const MAX_REACH: usize = 8;

/// One destination of a pixel's error: `dx` pixels along the scan and `dy` rows down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tap {
    /// Columns ahead in the scan direction (negative: behind).
    pub dx: i32,
    /// Rows down (0: this row, then `dx > 0`).
    pub dy: u32,
    /// Share of the error, already divided by the kernel's divisor.
    pub weight: f32,
}

/// An error-diffusion kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    taps: Vec<Tap>,
}

impl Kernel {
    /// A kernel of these taps.
    pub fn new(taps: Vec<Tap>) -> Kernel {
        Kernel { taps }
    }

    /// The taps.
    pub fn taps(&self) -> &[Tap] {
        &self.taps
    }

    /// The sum of the weights: the share of each pixel's error that is handed on.
    pub fn total(&self) -> f32 {
        self.taps.iter().map(|t| t.weight).sum()
    }
}
