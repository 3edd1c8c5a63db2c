//! What the fixed-point footprint of `rotate` reads: a patch of working pixels ([`Pixels`]), the
//! spots where footprints are evaluated ([`Spot`]), a phase's weights ([`Weights`]), and the bound
//! both forms of the loop check before reading ([`fits`]).

/// Lanes of a working pixel: three colour samples and the coverage (grey uses the first).
pub(crate) const LANES: usize = 4;
/// The widest footprint, in taps per axis.
pub(crate) const MAX_TAPS: usize = 8;
/// Pixels a footprint reads from each row: the vector form loads eight, whatever the taps (the
/// extra ones get zero weights).
pub(crate) const READS: usize = 8;

/// One axis's weights at one phase: `i16` summing to `2^14`, zero past the filter's taps.
pub(crate) type Weights = [i16; MAX_TAPS];

/// A patch of working pixels, row-major, `width` pixels a row.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pixels<'a> {
    pub(super) pixels: &'a [[i16; LANES]],
    pub(super) width: usize,
}

impl<'a> Pixels<'a> {
    /// The patch of `pixels`, `width` of them per row.
    #[inline]
    pub(crate) fn new(pixels: &'a [[i16; LANES]], width: usize) -> Pixels<'a> {
        Pixels { pixels, width }
    }

    /// The pixels.
    #[inline]
    pub(crate) fn pixels(&self) -> &'a [[i16; LANES]] {
        self.pixels
    }

    /// Pixels per row.
    #[inline]
    pub(crate) fn width(&self) -> usize {
        self.width
    }
}

/// Where one footprint is evaluated: its top-left pixel as an index `y0 · width + x0` of the
/// [`Pixels`], and the rows of the weight table of its horizontal and vertical phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Spot {
    /// `y0 · width + x0`.
    pub(crate) at: u32,
    /// The horizontal phase's row of the weight table.
    pub(crate) phase_x: u16,
    /// The vertical phase's row of the weight table.
    pub(crate) phase_y: u16,
}

/// The message of a footprint that would read outside its patch.
pub(crate) const OUTSIDE: &str =
    "every footprint lies inside the patch and every phase in the table";

/// Whether every `N`-tap footprint at `spots` reads inside `patch` and every phase is a row of
/// `table`.
#[inline]
pub(crate) fn fits<const N: usize>(patch: Pixels<'_>, table: &[Weights], spots: &[Spot]) -> bool {
    let reach = (N - 1) * patch.width + READS;
    spots.iter().all(|s| {
        s.at as usize + reach <= patch.pixels.len()
            && usize::from(s.phase_x.max(s.phase_y)) < table.len()
    })
}
