//! A 3×5 pixel font, enough for labels and axis numbers in the charts this crate draws (kernel
//! panels, error-vs-time charts) without shipping a font file or a text-rendering dependency.

/// Glyph width and height in font pixels, and the advance from one glyph to the next.
pub(crate) const GLYPH: (u32, u32) = (3, 5);
/// Font pixels between glyphs.
const GAP: u32 = 1;

/// The rows of `ch` (upper-cased), top row first, each three bits with the left pixel high;
/// `None` for a character the font lacks (drawn as a space).
pub(crate) fn glyph(ch: char) -> Option<u16> {
    let ch = ch.to_ascii_uppercase();
    FONT.iter().find(|(c, _)| *c == ch).map(|&(_, bits)| bits)
}

/// Whether font pixel `(col, row)` of `bits` is ink.
pub(crate) fn ink(bits: u16, col: u32, row: u32) -> bool {
    bits >> (14 - (row * GLYPH.0 + col)) & 1 == 1
}

/// The width in font pixels of `text` in one line.
pub(crate) fn advance(text: &str) -> u32 {
    let n = text.chars().count() as u32;
    (n * (GLYPH.0 + GAP)).saturating_sub(GAP)
}

/// The horizontal position, in font pixels, of glyph `i` of a line.
pub(crate) fn offset(i: usize) -> u32 {
    i as u32 * (GLYPH.0 + GAP)
}

/// Five rows of three bits, top row first, left pixel the high bit.
const FONT: [(char, u16); 49] = [
    ('A', 0b010_101_111_101_101),
    ('B', 0b110_101_110_101_110),
    ('C', 0b011_100_100_100_011),
    ('D', 0b110_101_101_101_110),
    ('E', 0b111_100_110_100_111),
    ('F', 0b111_100_110_100_100),
    ('G', 0b011_100_101_101_011),
    ('H', 0b101_101_111_101_101),
    ('I', 0b111_010_010_010_111),
    ('J', 0b001_001_001_101_010),
    ('K', 0b101_101_110_101_101),
    ('L', 0b100_100_100_100_111),
    ('M', 0b101_111_111_101_101),
    ('N', 0b110_101_101_101_101),
    ('O', 0b010_101_101_101_010),
    ('P', 0b110_101_110_100_100),
    ('Q', 0b010_101_101_110_011),
    ('R', 0b110_101_110_101_101),
    ('S', 0b011_100_010_001_110),
    ('T', 0b111_010_010_010_010),
    ('U', 0b101_101_101_101_111),
    ('V', 0b101_101_101_101_010),
    ('W', 0b101_101_111_111_101),
    ('X', 0b101_101_010_101_101),
    ('Y', 0b101_101_010_010_010),
    ('Z', 0b111_001_010_100_111),
    ('0', 0b111_101_101_101_111),
    ('1', 0b010_110_010_010_111),
    ('2', 0b110_001_010_100_111),
    ('3', 0b110_001_010_001_110),
    ('4', 0b101_101_111_001_001),
    ('5', 0b111_100_110_001_110),
    ('6', 0b011_100_111_101_111),
    ('7', 0b111_001_010_010_010),
    ('8', 0b111_101_111_101_111),
    ('9', 0b111_101_111_001_110),
    (':', 0b000_010_000_010_000),
    ('.', 0b000_000_000_000_010),
    (',', 0b000_000_000_010_100),
    ('-', 0b000_000_111_000_000),
    ('+', 0b000_010_111_010_000),
    ('=', 0b000_111_000_111_000),
    ('/', 0b001_001_010_100_100),
    ('(', 0b010_100_100_100_010),
    (')', 0b010_001_001_001_010),
    ('%', 0b101_001_010_100_101),
    ('*', 0b000_101_010_101_000),
    ('_', 0b000_000_000_000_111),
    ('#', 0b101_111_101_111_101),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_are_found_case_blind_and_lines_measure_without_a_trailing_gap() {
        assert_eq!(glyph('t'), glyph('T'));
        assert_eq!(glyph('T'), Some(0b111_010_010_010_010));
        assert_eq!(glyph('~'), None);
        assert!(ink(0b111_010_010_010_010, 0, 0) && !ink(0b111_010_010_010_010, 0, 1));
        assert_eq!(advance(""), 0);
        assert_eq!(advance("AB"), 7);
        assert_eq!(offset(2), 8);
    }
}
