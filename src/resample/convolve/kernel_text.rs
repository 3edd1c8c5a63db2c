//! The text form of a convolution kernel, `"1 2 1; 2 4 2; 1 2 1"`, parsed into a checked
//! [`Kernel`].
//!
//! Rows are separated by `;` or line breaks, numbers within a row by spaces, tabs or commas (any
//! run of them), so a kernel can be typed on the command line or pasted from a file. The kernel
//! must be rectangular with an odd number of rows and columns: its centre is the anchor, the
//! pixel being computed. An even kernel has no centre pixel; rather than guess which of the four
//! middle pixels is meant, the error asks for a zero row or column that says it.
//!
//! Errors name the 1-based row and column of the offending number and its character position in
//! the text, so a typo in a 7×7 kernel is found without counting.

use std::fmt;
use std::str::FromStr;

/// A rectangular kernel of odd width and height, anchored at its centre; weights row by row, as
/// written. Every weight is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    width: usize,
    height: usize,
    weights: Vec<f64>,
}

/// Why a kernel cannot be made or normalised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KernelError {
    /// No numbers at all.
    #[error(
        "empty kernel: expected rows of numbers separated by ';', like \"1 2 1; 2 4 2; 1 2 1\""
    )]
    Empty,
    /// A row with no numbers between two separators.
    #[error("kernel row {row} is empty: expected numbers separated by spaces or commas")]
    EmptyRow {
        /// 1-based row.
        row: usize,
    },
    /// A token that is not a finite number.
    #[error(
        "kernel row {row}, column {column} (character {offset}): '{token}' is not a number: \
         expected a finite number like 2, -0.5 or 1e-3"
    )]
    Number {
        /// 1-based row.
        row: usize,
        /// 1-based column within the row.
        column: usize,
        /// 1-based character position of the token in the whole text.
        offset: usize,
        /// The token as written.
        token: String,
    },
    /// A row whose length differs from the first row's.
    #[error(
        "kernel row {row} has {found} numbers: expected {expected}, like row 1 (a kernel is \
         rectangular)"
    )]
    Ragged {
        /// 1-based row.
        row: usize,
        /// Numbers in that row.
        found: usize,
        /// Numbers in row 1.
        expected: usize,
    },
    /// An even number of rows or columns.
    #[error(
        "kernel is {width}x{height}: expected an odd number of columns and rows, so that its \
         centre is the pixel computed (pad with a row or column of zeros to place it)"
    )]
    Even {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
    },
    /// The weights do not fit the dimensions given.
    #[error("kernel of {width}x{height} given {len} weights: expected width times height")]
    Size {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
        /// Weights given.
        len: usize,
    },
    /// A weight that is infinite or NaN.
    #[error("kernel weight {index} is {value}: expected a finite number")]
    NotFinite {
        /// 0-based index, row by row.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Normalisation asked of a kernel whose weights sum to zero (an edge detector).
    #[error(
        "kernel weights sum to 0, so it cannot be normalised: expected a non-zero sum, or no \
         normalisation (edge detectors and other zero-sum kernels are used as written)"
    )]
    ZeroSum,
}

impl Kernel {
    /// A kernel of `width` × `height` weights given row by row.
    pub fn new(width: usize, height: usize, weights: Vec<f64>) -> Result<Kernel, KernelError> {
        if weights.is_empty() {
            return Err(KernelError::Empty);
        }
        if width.checked_mul(height) != Some(weights.len()) {
            return Err(KernelError::Size {
                width,
                height,
                len: weights.len(),
            });
        }
        if width.is_multiple_of(2) || height.is_multiple_of(2) {
            return Err(KernelError::Even { width, height });
        }
        if let Some((index, &value)) = weights.iter().enumerate().find(|(_, w)| !w.is_finite()) {
            return Err(KernelError::NotFinite { index, value });
        }
        Ok(Kernel {
            width,
            height,
            weights,
        })
    }

    /// Parse the text form (see the module docs).
    pub fn parse(text: &str) -> Result<Kernel, KernelError> {
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut start = 0;
        for (r, line) in text.split([';', '\n']).enumerate() {
            rows.push(parse_row(text, start..start + line.len(), r + 1)?);
            start += line.len() + 1;
        }
        // Trailing separators (a final ';' or newline) end the last row; they are not rows.
        while rows.len() > 1 && rows.last().is_some_and(Vec::is_empty) {
            rows.pop();
        }
        if rows.iter().all(Vec::is_empty) {
            return Err(KernelError::Empty);
        }
        let expected = rows[0].len();
        for (r, row) in rows.iter().enumerate() {
            if row.is_empty() {
                return Err(KernelError::EmptyRow { row: r + 1 });
            }
            if row.len() != expected {
                return Err(KernelError::Ragged {
                    row: r + 1,
                    found: row.len(),
                    expected,
                });
            }
        }
        let height = rows.len();
        Kernel::new(expected, height, rows.concat())
    }

    /// Columns (odd).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows (odd).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The weights row by row, as written.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The weight at column `x`, row `y` (0-based from the top left).
    pub fn get(&self, x: usize, y: usize) -> f64 {
        self.weights[y * self.width + x]
    }

    /// The sum of the weights.
    pub fn sum(&self) -> f64 {
        self.weights.iter().sum()
    }

    /// The kernel divided by its sum, so a constant image stays constant. A sum that is zero
    /// within its own rounding (at most `n·ε·Σ|w|` for `n` weights, so `0.1 0.2 -0.3` counts as
    /// zero) is refused: dividing by rounding noise would scale the image by ~10^16.
    pub fn normalized(&self) -> Result<Kernel, KernelError> {
        let sum = self.sum();
        let magnitude: f64 = self.weights.iter().map(|w| w.abs()).sum();
        let rounding = self.weights.len() as f64 * f64::EPSILON * magnitude;
        if sum.abs() <= rounding {
            return Err(KernelError::ZeroSum);
        }
        Ok(Kernel {
            weights: self.weights.iter().map(|w| w / sum).collect(),
            ..*self
        })
    }
}

impl FromStr for Kernel {
    type Err = KernelError;

    fn from_str(s: &str) -> Result<Kernel, KernelError> {
        Kernel::parse(s)
    }
}

impl fmt::Display for Kernel {
    /// The text form, rows separated by `"; "`: parsing it gives the same kernel back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (y, row) in self.weights.chunks_exact(self.width).enumerate() {
            if y > 0 {
                f.write_str("; ")?;
            }
            for (x, w) in row.iter().enumerate() {
                if x > 0 {
                    f.write_str(" ")?;
                }
                write!(f, "{w}")?;
            }
        }
        Ok(())
    }
}

/// The numbers of row `row` (1-based), the bytes `line` of `text`.
fn parse_row(
    text: &str,
    line: std::ops::Range<usize>,
    row: usize,
) -> Result<Vec<f64>, KernelError> {
    let is_separator = |c: char| c.is_whitespace() || c == ',';
    let mut numbers = Vec::new();
    let mut at = line.start;
    while let Some(begin) = text[at..line.end].find(|c: char| !is_separator(c)) {
        at += begin;
        let len = text[at..line.end]
            .find(is_separator)
            .unwrap_or(line.end - at);
        let token = &text[at..at + len];
        match token.parse::<f64>() {
            Ok(v) if v.is_finite() => numbers.push(v),
            _ => {
                return Err(KernelError::Number {
                    row,
                    column: numbers.len() + 1,
                    offset: text[..at].chars().count() + 1,
                    token: token.to_string(),
                });
            }
        }
        at += len;
    }
    Ok(numbers)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        Kernel::parse(text).unwrap_err().to_string()
    }

    #[test]
    fn parses_rows_columns_and_every_separator() {
        let k = Kernel::parse("1 2 1; 2 4 2; 1 2 1").unwrap();
        assert_eq!((k.width(), k.height()), (3, 3));
        assert_eq!(k.weights(), [1.0, 2.0, 1.0, 2.0, 4.0, 2.0, 1.0, 2.0, 1.0]);
        assert_eq!(k.get(1, 1), 4.0);
        assert_eq!(k.sum(), 16.0);
        let same = Kernel::parse("  1,2 ,1\n2\t4,  2\n1 2 1\n").unwrap();
        assert_eq!(same, k);
        let row = Kernel::parse("-0.5 1e-1 +2.25;").unwrap();
        assert_eq!(row.weights(), [-0.5, 0.1, 2.25]);
        assert_eq!(k.to_string(), "1 2 1; 2 4 2; 1 2 1");
        assert_eq!(Kernel::parse(&row.to_string()).unwrap(), row);
    }

    #[test]
    fn bad_tokens_are_named_by_row_column_and_character() {
        assert_eq!(
            err("1 2 1; 2 x 2; 1 2 1"),
            "kernel row 2, column 2 (character 10): 'x' is not a number: expected a finite \
             number like 2, -0.5 or 1e-3"
        );
        assert_eq!(
            err("1 2 1;2 4 2;1 2 1e"),
            "kernel row 3, column 3 (character 17): '1e' is not a number: expected a finite \
             number like 2, -0.5 or 1e-3"
        );
        assert!(err("1 inf 1").starts_with("kernel row 1, column 2 (character 3): 'inf'"));
        assert!(err("NaN").starts_with("kernel row 1, column 1 (character 1): 'NaN'"));
    }

    #[test]
    fn shapes_that_are_not_odd_rectangles_are_refused() {
        assert_eq!(
            err("1 2 1; 2 4; 1 2 1"),
            "kernel row 2 has 2 numbers: expected 3, like row 1 (a kernel is rectangular)"
        );
        assert_eq!(
            err("1 1; 1 1"),
            "kernel is 2x2: expected an odd number of columns and rows, so that its centre is \
             the pixel computed (pad with a row or column of zeros to place it)"
        );
        assert_eq!(
            err("1 2 1;; 1 2 1"),
            "kernel row 2 is empty: expected numbers separated by spaces or commas"
        );
        for empty in ["", "  ", ";", " , ;\n"] {
            assert_eq!(
                err(empty),
                "empty kernel: expected rows of numbers separated by ';', like \"1 2 1; 2 4 2; \
                 1 2 1\""
            );
        }
        assert_eq!(
            Kernel::new(3, 1, vec![1.0, 2.0]).unwrap_err().to_string(),
            "kernel of 3x1 given 2 weights: expected width times height"
        );
        assert_eq!(
            Kernel::new(1, 1, vec![f64::NAN]).unwrap_err().to_string(),
            "kernel weight 0 is NaN: expected a finite number"
        );
    }

    #[test]
    fn normalising_divides_by_the_sum_and_refuses_zero_sums() {
        let k = Kernel::parse("1 2 1; 2 4 2; 1 2 1")
            .unwrap()
            .normalized()
            .unwrap();
        assert_eq!(k.get(0, 0), 1.0 / 16.0);
        assert_eq!(k.get(1, 1), 0.25);
        assert_eq!(k.sum(), 1.0);
        // A negative sum is a sum: the kernel flips sign.
        assert_eq!(
            Kernel::parse("-2").unwrap().normalized().unwrap().weights(),
            [1.0]
        );
        for zero in ["0 1 0; 1 -4 1; 0 1 0", "-1 0 1", "0.1 0.2 -0.3", "0"] {
            let k = Kernel::parse(zero).unwrap();
            assert_eq!(k.normalized(), Err(KernelError::ZeroSum), "{zero}");
        }
        // 0.1 + 0.2 - 0.3 is 5.6e-17 in f64: within the rounding of three weights of total 0.6.
        assert_eq!(0.1 + 0.2 - 0.3, 5.551115123125783e-17);
    }
}
