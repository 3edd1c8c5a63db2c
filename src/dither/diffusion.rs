//! Error diffusion: each pixel takes the nearest palette colour and hands the difference on to
//! pixels not yet done, by a kernel of offsets and weights. Kernels are data (written in the
//! `--matrix` text format, [`super::matrix`]); the loop is one, for all of them.
//!
//! Error lives in the working space (linear light by default, so the light of an area is kept),
//! in f32, in a ring of `rows below + 1` error rows padded by the kernel's reach, so the loop has
//! no edge cases: error pushed past the left or right edge falls into the padding and is dropped,
//! as in every classic implementation. The accumulated value is clamped to one unit around the
//! cube ([`OVERSHOOT`]), so error cannot run away where the palette does not reach.
//!
//! `serpentine` runs odd rows right to left with the kernel mirrored, which breaks up the
//! diagonal "worms" of a fixed scan direction; `strength` scales the error handed on (0 is
//! nearest colour, 1 the full kernel). Transparent pixels neither take nor give error.

use super::TRANSPARENT;
use super::matrix::{Matrix, parse_matrix};
use super::nearest::NearestSearch;
use super::space::Working;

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

/// The classic kernels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorDiffusion {
    /// Floyd and Steinberg (1976), 7 3 5 1 / 16.
    FloydSteinberg,
    /// The 3-tap simplification, 3 3 2 / 8.
    FalseFloydSteinberg,
    /// Jarvis, Judice and Ninke (1976), 12 taps / 48.
    JarvisJudiceNinke,
    /// Stucki (1981), 12 taps / 42.
    Stucki,
    /// Burkes (1988), 7 taps / 32.
    Burkes,
    /// Sierra (three rows), 10 taps / 32.
    Sierra,
    /// Sierra's two-row kernel, 7 taps / 16.
    Sierra2Row,
    /// Sierra Lite, 2 1 1 / 4.
    SierraLite,
    /// Atkinson (Apple): 6 taps of 1/8, so only 3/4 of the error is handed on, by design:
    /// highlights and shadows clip to the palette's extremes and contrast rises.
    Atkinson,
}

impl ErrorDiffusion {
    /// Every kernel with its `--method` name.
    pub const ALL: [(ErrorDiffusion, &'static str); 9] = [
        (ErrorDiffusion::FloydSteinberg, "floyd-steinberg"),
        (ErrorDiffusion::FalseFloydSteinberg, "false-floyd-steinberg"),
        (ErrorDiffusion::JarvisJudiceNinke, "jarvis-judice-ninke"),
        (ErrorDiffusion::Stucki, "stucki"),
        (ErrorDiffusion::Burkes, "burkes"),
        (ErrorDiffusion::Sierra, "sierra"),
        (ErrorDiffusion::Sierra2Row, "sierra-2row"),
        (ErrorDiffusion::SierraLite, "sierra-lite"),
        (ErrorDiffusion::Atkinson, "atkinson"),
    ];

    /// The kernel in the `--matrix` text format.
    pub fn text(self) -> &'static str {
        match self {
            ErrorDiffusion::FloydSteinberg => "diffusion 16\n- * 7\n3 5 1",
            ErrorDiffusion::FalseFloydSteinberg => "diffusion 8\n* 3\n3 2",
            ErrorDiffusion::JarvisJudiceNinke => "diffusion 48\n- - * 7 5\n3 5 7 5 3\n1 3 5 3 1",
            ErrorDiffusion::Stucki => "diffusion 42\n- - * 8 4\n2 4 8 4 2\n1 2 4 2 1",
            ErrorDiffusion::Burkes => "diffusion 32\n- - * 8 4\n2 4 8 4 2",
            ErrorDiffusion::Sierra => "diffusion 32\n- - * 5 3\n2 4 5 4 2\n- 2 3 2 -",
            ErrorDiffusion::Sierra2Row => "diffusion 16\n- - * 4 3\n1 2 3 2 1",
            ErrorDiffusion::SierraLite => "diffusion 4\n- * 2\n1 1 -",
            ErrorDiffusion::Atkinson => "diffusion 8\n- * 1 1\n1 1 1 -\n- 1 - -",
        }
    }

    /// The share of the error the kernel is documented to hand on: 1, except Atkinson's 3/4.
    pub fn documented_total(self) -> f32 {
        match self {
            ErrorDiffusion::Atkinson => 0.75,
            _ => 1.0,
        }
    }

    /// The kernel.
    pub fn kernel(self) -> Kernel {
        match parse_matrix("built-in kernel", self.text()).expect("built-in kernels parse") {
            Matrix::Diffusion(k) => k,
            Matrix::Threshold(_) => unreachable!("built-in kernels are diffusion kernels"),
        }
    }
}

/// How far outside the unit cube an accumulated value may go before it is clamped. Clamping at
/// the cube itself would drop error wherever the nearest colour (judged in Oklab) is not the
/// nearest in the working space: a dark grey dithered to black and white in linear light turns
/// white from linear 0.125 on (Oklab's midpoint), so its values swing down to -0.875, and
/// clamping those at 0 brightens the area (sRGB 128 came out linear 0.252 instead of 0.216).
/// One unit each side holds every such swing; beyond it, error that the palette cannot pay
/// back (a colour outside its gamut) is dropped instead of growing without bound.
pub(crate) const OVERSHOOT: f32 = 1.0;

/// Diffuse `work` over the palette of `search` into `out` (palette indices, or
/// [`TRANSPARENT`]).
pub(crate) fn diffuse(
    work: &Working,
    search: &NearestSearch,
    kernel: &Kernel,
    serpentine: bool,
    strength: f32,
    out: &mut [u16],
) {
    let (width, height) = (work.width, work.height);
    let taps: Vec<(i32, usize, f32)> = kernel
        .taps()
        .iter()
        .map(|t| (t.dx, t.dy as usize, t.weight * strength))
        .collect();
    let pad = taps
        .iter()
        .map(|t| t.0.unsigned_abs() as usize)
        .max()
        .unwrap_or(0);
    let ring = taps.iter().map(|t| t.1).max().unwrap_or(0) + 1;
    let stride = width + 2 * pad;
    let mut errors = vec![[0f32; 3]; ring * stride];
    let colors = search.colors();
    let mut offsets = vec![0isize; taps.len()];
    for y in 0..height {
        let reverse = serpentine && y % 2 == 1;
        let dir: isize = if reverse { -1 } else { 1 };
        for (o, &(dx, dy, _)) in offsets.iter_mut().zip(&taps) {
            *o = (((y + dy) % ring) * stride + pad) as isize + dir * dx as isize;
        }
        let here = (y % ring) * stride + pad;
        let row = y * width;
        for step in 0..width {
            let x = if reverse { width - 1 - step } else { step };
            let i = row + x;
            if !work.is_opaque(i) {
                out[i] = TRANSPARENT;
                continue;
            }
            let e = errors[here + x];
            let p = work.pixels[i];
            let v = [0, 1, 2].map(|c| (p[c] + e[c]).clamp(-OVERSHOOT, 1.0 + OVERSHOOT));
            let k = search.nearest(v);
            out[i] = k;
            let c = colors[k as usize];
            let err = [v[0] - c[0], v[1] - c[1], v[2] - c[2]];
            for (&o, &(_, _, w)) in offsets.iter().zip(&taps) {
                let t = &mut errors[(o + x as isize) as usize];
                t[0] += err[0] * w;
                t[1] += err[1] * w;
                t[2] += err[2] * w;
            }
        }
        // This row's errors are used up; the slot is row y + ring's next.
        errors[(y % ring) * stride..(y % ring + 1) * stride].fill([0.0; 3]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kernel_sums_to_its_documented_total() {
        for (k, name) in ErrorDiffusion::ALL {
            let total = k.kernel().total();
            assert!(
                (total - k.documented_total()).abs() < 1e-6,
                "{name}: {total}"
            );
        }
        let taps = |k: ErrorDiffusion| k.kernel().taps().len();
        let counts = [4, 3, 12, 12, 7, 10, 7, 3, 6];
        for ((k, name), n) in ErrorDiffusion::ALL.into_iter().zip(counts) {
            assert_eq!(taps(k), n, "{name}");
        }
    }

    #[test]
    fn atkinson_reaches_two_rows_and_two_columns() {
        let k = ErrorDiffusion::Atkinson.kernel();
        let reach: Vec<(i32, u32)> = k.taps().iter().map(|t| (t.dx, t.dy)).collect();
        assert_eq!(reach, [(1, 0), (2, 0), (-1, 1), (0, 1), (1, 1), (0, 2)]);
    }
}
