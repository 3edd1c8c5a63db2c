//! What a filter tap reads when it falls outside the image: the edge modes, as a mapping from
//! any integer index along an axis to an index inside it (or to nothing, for transparent).
//!
//! The mapping is per axis and exact integer arithmetic, so a 2-D sampler (`resize`'s two passes,
//! a rotation, a convolution) applies it to x and y separately. Taps far outside the image are
//! fine: a 10000:1 shrink of a 1-pixel-wide image reaches thousands of pixels out.

use std::fmt;

/// How indices outside `0..len` are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Edge {
    /// Repeat the edge pixel (`…aaa|abc…`): what libvips extends with before it resamples.
    #[default]
    Clamp,
    /// Mirror about the image border, the edge pixel repeated (`…cba|abc…`, period `2·len`):
    /// OpenCV's `BORDER_REFLECT`, the symmetric extension that keeps a pixel grid's centres
    /// mirrored about the border line.
    Reflect,
    /// Tile the image (`…abc|abc…`, period `len`): for textures that repeat.
    Wrap,
    /// Transparent black: taps outside read premultiplied zero, so the filter's weight there
    /// becomes transparency. An image without alpha gains an alpha channel (resize adds it), so
    /// its borders fade out instead of darkening.
    Transparent,
}

impl Edge {
    /// Every mode with its command-line name, in documentation order.
    pub const ALL: [Edge; 4] = [Edge::Clamp, Edge::Reflect, Edge::Wrap, Edge::Transparent];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Edge::Clamp => "clamp",
            Edge::Reflect => "reflect",
            Edge::Wrap => "wrap",
            Edge::Transparent => "transparent",
        }
    }

    /// The mode a command-line name stands for.
    pub fn from_name(name: &str) -> Option<Edge> {
        Edge::ALL.into_iter().find(|e| e.name() == name)
    }

    /// The accepted names, comma-separated, for error messages.
    pub fn names() -> String {
        let names: Vec<&str> = Edge::ALL.iter().map(|e| e.name()).collect();
        names.join(", ")
    }

    /// Whether taps outside the image read nothing (transparent black) rather than a pixel.
    pub fn is_transparent(self) -> bool {
        self == Edge::Transparent
    }

    /// The index inside `0..len` that index `i` reads, or `None` when it reads transparent black.
    /// Indices inside the axis map to themselves in every mode.
    ///
    /// # Panics
    ///
    /// If `len` is 0 (an axis always has a sample).
    pub fn map(self, i: i64, len: usize) -> Option<usize> {
        assert!(len > 0, "an axis has at least one sample");
        let n = len as i64;
        if (0..n).contains(&i) {
            return Some(i as usize);
        }
        let j = match self {
            Edge::Clamp => i.clamp(0, n - 1),
            Edge::Reflect => {
                let k = i.rem_euclid(2 * n);
                if k < n { k } else { 2 * n - 1 - k }
            }
            Edge::Wrap => i.rem_euclid(n),
            Edge::Transparent => return None,
        };
        Some(j as usize)
    }
}

impl fmt::Display for Edge {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mapped(edge: Edge, range: std::ops::Range<i64>, len: usize) -> Vec<Option<usize>> {
        range.map(|i| edge.map(i, len)).collect()
    }

    #[test]
    fn each_mode_extends_a_three_pixel_axis_as_documented() {
        let s = Some;
        assert_eq!(
            mapped(Edge::Clamp, -3..6, 3),
            [s(0), s(0), s(0), s(0), s(1), s(2), s(2), s(2), s(2)]
        );
        assert_eq!(
            mapped(Edge::Reflect, -4..8, 3),
            [
                s(2),
                s(2),
                s(1),
                s(0),
                s(0),
                s(1),
                s(2),
                s(2),
                s(1),
                s(0),
                s(0),
                s(1)
            ]
        );
        assert_eq!(
            mapped(Edge::Wrap, -4..7, 3),
            [
                s(2),
                s(0),
                s(1),
                s(2),
                s(0),
                s(1),
                s(2),
                s(0),
                s(1),
                s(2),
                s(0)
            ]
        );
        assert_eq!(
            mapped(Edge::Transparent, -2..5, 3),
            [None, None, s(0), s(1), s(2), None, None]
        );
    }

    #[test]
    fn a_one_pixel_axis_and_far_indices_stay_in_range() {
        for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap] {
            assert_eq!(edge.map(-1_000_000_007, 1), Some(0), "{edge}");
            assert_eq!(edge.map(i64::MAX / 4, 1), Some(0), "{edge}");
            for i in -50..50 {
                assert!(edge.map(i, 7).unwrap() < 7, "{edge} {i}");
            }
        }
        // Reflect has period 2·len and is symmetric about the border line at -0.5.
        for i in -40..40 {
            assert_eq!(Edge::Reflect.map(i, 5), Edge::Reflect.map(i + 10, 5));
            assert_eq!(Edge::Reflect.map(i, 5), Edge::Reflect.map(-1 - i, 5));
        }
    }

    #[test]
    fn names_round_trip() {
        for edge in Edge::ALL {
            assert_eq!(Edge::from_name(edge.name()), Some(edge));
        }
        assert_eq!(Edge::from_name("mirror"), None);
        assert_eq!(Edge::names(), "clamp, reflect, wrap, transparent");
    }
}
