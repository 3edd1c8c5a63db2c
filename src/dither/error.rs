//! The one error type of dithering: every variant names its source (a file, `--palette`,
//! `--matrix`) and, for text, the line and column, and says what was expected.

use std::path::PathBuf;

use crate::io::ImageIoError;

/// Why a palette, a matrix file or a dithering run was refused.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DitherError {
    /// A palette or matrix text has a bad token.
    #[error("{source_name}:{line}:{column}: expected {expected}, found '{found}'")]
    Parse {
        /// The file, or the option the text came from.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters) of the bad token.
        column: usize,
        /// What belongs there.
        expected: String,
        /// What is there (empty at the end of a line or file).
        found: String,
    },
    /// A JSON matrix file is malformed or breaks a rule of the format.
    #[error("{source_name}:{line}:{column}: {message}")]
    Json {
        /// The file.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column where the problem was found.
        column: usize,
        /// What was expected and found.
        message: String,
    },
    /// A palette or matrix file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// An image given as a palette could not be decoded.
    #[error(transparent)]
    Image(#[from] ImageIoError),
    /// A palette has no colours.
    #[error("{source_name}: no colours: expected at least one")]
    EmptyPalette {
        /// Where the palette came from.
        source_name: String,
    },
    /// A palette has more colours than the nearest-colour search holds.
    #[error("{source_name}: {count} colours: expected at most {max}")]
    TooManyColors {
        /// Where the palette came from.
        source_name: String,
        /// How many it has.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// `--palette` names no built-in palette and no file.
    #[error(
        "--palette '{0}': not a built-in palette, a colour list or a file (see `toolkit palettes`)"
    )]
    UnknownPalette(String),
    /// `--colors` is outside 2..=256.
    #[error("--colors {0}: expected 2 to 256")]
    ColorCount(usize),
    /// `--strength` is outside [0, 1].
    #[error("--strength {0}: expected a number from 0 to 1")]
    Strength(f32),
    /// The output format cannot hold this many palette entries.
    #[error(
        "{format} holds at most 256 colours, the palette has {count}{with_transparent}: use --colors 256 or a smaller palette"
    )]
    IndexedTooManyColors {
        /// The format's name.
        format: &'static str,
        /// Entries needed (transparent entry included).
        count: usize,
        /// Explains the count when a transparent entry was added.
        with_transparent: &'static str,
    },
    /// The PNG or GIF encoder refused the data.
    #[error("cannot encode {format}: {reason}")]
    Encode {
        /// The format's name.
        format: &'static str,
        /// The encoder's reason.
        reason: String,
    },
}

impl DitherError {
    /// A parse error at `line` (1-based) and byte offset `at` within `text_line`.
    pub(crate) fn parse_at(
        source_name: &str,
        line: usize,
        text_line: &str,
        at: usize,
        expected: impl Into<String>,
        found: &str,
    ) -> DitherError {
        DitherError::Parse {
            source_name: source_name.to_string(),
            line,
            column: text_line[..at].chars().count() + 1,
            expected: expected.into(),
            found: found.to_string(),
        }
    }
}

/// The whitespace-separated tokens of `line` with their byte offsets.
pub(crate) fn tokens(line: &str) -> impl Iterator<Item = (usize, &str)> {
    line.split_ascii_whitespace()
        .map(move |t| (t.as_ptr() as usize - line.as_ptr() as usize, t))
}
