//! The text format of `--matrix FILE` and the [`Matrix`] it reads, also used to write down the
//! classic diffusion kernels ([`ErrorDiffusion`], so the format is exercised by every run).
//!
//! ```text
//! # Floyd–Steinberg. '#' starts a comment; blank lines are ignored.
//! diffusion 16      # kind, then the divisor every weight is divided by
//! - * 7             # '*' is the current pixel, '-' a pixel that gets nothing
//! 3 5 1             # rows below; every row has the same number of entries
//! ```
//!
//! `*` must be in the first row, and nothing before it in that row may receive error (those
//! pixels are already done). Weights are non-negative numbers.
//!
//! ```text
//! threshold 16      # kind, then optionally the number of levels (default: largest + 1)
//! 0 8 2 10          # ranks 0..levels-1; rank v becomes the threshold (v + 0.5) / levels
//! 12 4 14 6
//! 3 11 1 9
//! 15 7 13 5
//! ```
//!
//! Threshold matrices tile the image. A file whose first non-blank character is `{` is read as
//! the JSON form of the same two kinds ([`super::matrix_json`]).
//!
//! Import circle: this file and `matrix_json.rs` are the two syntaxes of one format. Both build
//! the [`Matrix`] defined here, and [`parse_matrix`] here picks the syntax by the first
//! character, so each file needs the other. Breaking it would put the type in a file below both
//! parsers and the choice in one above both (four files for one format), and the JSON tests,
//! which check the JSON form against the text form through `parse_matrix`, would still reach up
//! to the choice.

use super::error::{DitherError, tokens};
use super::kernel::{Kernel, MAX_REACH, Tap};
use super::matrix_json::{is_json, parse_matrix_json};
use super::ordered::ThresholdMap;

/// A parsed `--matrix` file.
#[derive(Debug, Clone, PartialEq)]
pub enum Matrix {
    /// An error-diffusion kernel.
    Diffusion(Kernel),
    /// An ordered-dither threshold matrix.
    Threshold(ThresholdMap),
}

/// Read a matrix file.
pub fn read_matrix(path: &std::path::Path) -> Result<Matrix, DitherError> {
    let text = std::fs::read_to_string(path).map_err(|source| DitherError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_matrix(&path.display().to_string(), &text)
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

/// What a kernel entry beyond [`MAX_REACH`] is told, in both formats.
pub(crate) fn reach_limit() -> String {
    format!(
        "'-' (kernels reach at most {MAX_REACH} columns either side of '*' and {MAX_REACH} rows \
         below it)"
    )
}

/// A non-comment line: its 1-based number, the text without the comment, and its tokens.
struct Line<'a> {
    number: usize,
    text: &'a str,
    tokens: Vec<(usize, &'a str)>,
}

/// Parse the text of a matrix file, in the text format or (when it starts with `{`) the JSON
/// form of [`super::matrix_json`]; errors name `source_name`, the line and the column.
pub fn parse_matrix(source_name: &str, text: &str) -> Result<Matrix, DitherError> {
    if is_json(text) {
        return parse_matrix_json(source_name, text);
    }
    let mut lines = text.lines().enumerate().filter_map(|(n, raw)| {
        let text = raw.split('#').next().unwrap_or("");
        let tokens: Vec<_> = tokens(text).collect();
        (!tokens.is_empty()).then_some(Line {
            number: n + 1,
            text,
            tokens,
        })
    });
    let err = |line: &Line, i: usize, expected: &str| {
        let (at, found) = line.tokens.get(i).copied().unwrap_or((line.text.len(), ""));
        DitherError::parse_at(source_name, line.number, line.text, at, expected, found)
    };
    let Some(header) = lines.next() else {
        return Err(DitherError::Parse {
            source_name: source_name.to_string(),
            line: text.lines().count().max(1),
            column: 1,
            expected: "a header 'diffusion DIVISOR' or 'threshold [LEVELS]'".to_string(),
            found: String::new(),
        });
    };
    let rows: Vec<Line> = lines.collect();
    let width = rows.first().map_or(0, |r| r.tokens.len());
    for row in &rows {
        if row.tokens.len() != width {
            return Err(err(
                row,
                row.tokens.len().min(width),
                &format!("{width} entries, as in the first row"),
            ));
        }
    }
    let number = |line: &Line, i: usize, what: &str| -> Result<f64, DitherError> {
        line.tokens[i]
            .1
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| err(line, i, what))
    };
    match header.tokens[0].1 {
        "diffusion" => {
            if header.tokens.len() != 2 {
                return Err(err(
                    &header,
                    header.tokens.len().min(2),
                    "one divisor after 'diffusion'",
                ));
            }
            let divisor = number(&header, 1, "a positive divisor")?;
            if divisor == 0.0 {
                return Err(err(&header, 1, "a positive divisor"));
            }
            let Some(first) = rows.first() else {
                return Err(err(&header, 2, "rows of weights on the following lines"));
            };
            let centre = first
                .tokens
                .iter()
                .position(|t| t.1 == "*")
                .ok_or_else(|| err(first, 0, "'*' (the current pixel) in the first row"))?;
            let mut taps = Vec::new();
            for (dy, row) in rows.iter().enumerate() {
                for (i, &(_, token)) in row.tokens.iter().enumerate() {
                    if token == "-" || (dy == 0 && i == centre) {
                        continue;
                    }
                    if token == "*" {
                        return Err(err(row, i, "a weight or '-' ('*' appears once)"));
                    }
                    if dy == 0 && i < centre {
                        return Err(err(
                            row,
                            i,
                            "'-' before '*' (pixels already done get nothing)",
                        ));
                    }
                    if (i as i32 - centre as i32).unsigned_abs() as usize > MAX_REACH
                        || dy > MAX_REACH
                    {
                        return Err(err(row, i, &reach_limit()));
                    }
                    let weight = number(row, i, "a weight (a non-negative number) or '-'")?;
                    if weight > 0.0 {
                        taps.push(Tap {
                            dx: i as i32 - centre as i32,
                            dy: dy as u32,
                            weight: (weight / divisor) as f32,
                        });
                    }
                }
            }
            Ok(Matrix::Diffusion(Kernel::new(taps)))
        }
        "threshold" => {
            if rows.is_empty() {
                return Err(err(
                    &header,
                    header.tokens.len(),
                    "rows of ranks on the following lines",
                ));
            }
            let mut ranks = Vec::with_capacity(rows.len() * width);
            for row in &rows {
                for i in 0..width {
                    let v = number(row, i, "a rank (a whole number from 0)")?;
                    if v.fract() != 0.0 {
                        return Err(err(row, i, "a rank (a whole number from 0)"));
                    }
                    ranks.push(v as usize);
                }
            }
            let largest = ranks.iter().copied().max().unwrap_or(0);
            let levels = match header.tokens.get(1) {
                None => largest + 1,
                Some(_) => {
                    let l = number(&header, 1, "a number of levels")?;
                    if l.fract() != 0.0 || (l as usize) <= largest {
                        return Err(err(
                            &header,
                            1,
                            &format!("a whole number of levels above the largest rank {largest}"),
                        ));
                    }
                    l as usize
                }
            };
            Ok(Matrix::Threshold(ThresholdMap::from_ranks(
                width,
                rows.len(),
                &ranks,
                levels,
            )))
        }
        _ => Err(err(&header, 0, "'diffusion' or 'threshold'")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        parse_matrix("m.txt", text).unwrap_err().to_string()
    }

    #[test]
    fn a_diffusion_kernel_with_comments() {
        let m = parse_matrix("m", "# FS\n\ndiffusion 16 # the divisor\n- * 7\n3 5 1\n").unwrap();
        let Matrix::Diffusion(k) = m else {
            panic!("{m:?}")
        };
        assert_eq!(k.taps().len(), 4);
        assert_eq!(
            k.taps()[0],
            Tap {
                dx: 1,
                dy: 0,
                weight: 7.0 / 16.0
            }
        );
        assert_eq!(
            k.taps()[1],
            Tap {
                dx: -1,
                dy: 1,
                weight: 3.0 / 16.0
            }
        );
        assert_eq!(k.total(), 1.0);
    }

    #[test]
    fn a_threshold_matrix_with_and_without_levels() {
        let Matrix::Threshold(m) = parse_matrix("m", "threshold\n0 2\n3 1\n").unwrap() else {
            panic!()
        };
        assert_eq!((m.width(), m.height()), (2, 2));
        assert_eq!(m.at(1, 1), 1.5 / 4.0);
        assert_eq!(m.at(3, 2), m.at(1, 0));
        let Matrix::Threshold(m) = parse_matrix("m", "threshold 8\n0 2\n3 1\n").unwrap() else {
            panic!()
        };
        assert_eq!(m.at(0, 1), 3.5 / 8.0);
    }

    #[test]
    fn kernels_reach_at_most_max_reach() {
        let row = |n: usize| vec!["1"; n].join(" ");
        let widest = format!("diffusion 1\n{} * {}\n", ["-"; 8].join(" "), row(8));
        let deepest = format!("diffusion 1\n*\n{}", ["1\n"; 8].concat());
        for text in [&widest, &deepest] {
            assert!(matches!(parse_matrix("m", text), Ok(Matrix::Diffusion(_))));
        }
        let wide = format!("diffusion 1\n{} * {}\n", ["-"; 9].join(" "), row(9));
        assert_eq!(
            parse_matrix("m.txt", &wide).unwrap_err().to_string(),
            format!("m.txt:2:37: expected {}, found '1'", reach_limit())
        );
        let deep = format!("diffusion 1\n*\n{}", ["1\n"; 9].concat());
        assert_eq!(
            parse_matrix("m.txt", &deep).unwrap_err().to_string(),
            format!("m.txt:11:1: expected {}, found '1'", reach_limit())
        );
    }

    #[test]
    fn errors_have_line_and_column() {
        assert_eq!(
            error("diffuse 16\n"),
            "m.txt:1:1: expected 'diffusion' or 'threshold', found 'diffuse'"
        );
        assert_eq!(
            error("diffusion 16\n- * 7\n3 5\n"),
            "m.txt:3:4: expected 3 entries, as in the first row, found ''"
        );
        assert_eq!(
            error("diffusion 16\n- - 7\n3 5 1\n"),
            "m.txt:2:1: expected '*' (the current pixel) in the first row, found '-'"
        );
        assert_eq!(
            error("diffusion 16\n1 * 7\n"),
            "m.txt:2:1: expected '-' before '*' (pixels already done get nothing), found '1'"
        );
        assert_eq!(
            error("diffusion 16\n- * x\n"),
            "m.txt:2:5: expected a weight (a non-negative number) or '-', found 'x'"
        );
        assert_eq!(
            error("diffusion 0\n- * 1\n"),
            "m.txt:1:11: expected a positive divisor, found '0'"
        );
        assert_eq!(
            error("threshold 3\n0 1\n2 3\n"),
            "m.txt:1:11: expected a whole number of levels above the largest rank 3, found '3'"
        );
        assert_eq!(
            error("threshold\n0 1.5\n"),
            "m.txt:2:3: expected a rank (a whole number from 0), found '1.5'"
        );
        assert_eq!(
            error("# nothing\n"),
            "m.txt:1:1: expected a header 'diffusion DIVISOR' or 'threshold [LEVELS]', found ''"
        );
    }
}
