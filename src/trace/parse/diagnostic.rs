//! What the readers report: errors that stop a read and warnings that let it go on.
//!
//! Every diagnostic carries a [`Position`] (file, line, column) and reads as
//! `file:line:column: expected …, found …`, so a user can jump straight to the spot. Warnings are
//! collected into [`Parsed::warnings`](super::Parsed::warnings), never printed from in here; with
//! [`Options::strict`](super::Options::strict) the first warning becomes an error instead.

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

/// A place in a scene file. Lines and columns count from 1; columns are in characters.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Position {
    /// The file name as given to the reader.
    pub file: Arc<str>,
    /// Line number.
    pub line: usize,
    /// Column of the offending word (or just past the line's last word, for a missing one).
    pub column: usize,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// Why a scene could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParseError {
    /// A line does not say what its command needs: too few or non-numeric arguments, an index
    /// beyond its pool, a negative radius, a number that is not finite, ... (and, in strict mode,
    /// anything that would otherwise be a [`Warning`]).
    #[error("{at}: expected {expected}, found {found}")]
    Invalid {
        /// Where.
        at: Position,
        /// What the command needs there, e.g. "the radius r of `sphere x y z r`, a number > 0".
        expected: String,
        /// What the file has there: the word in backquotes, or "end of line".
        found: String,
    },
    /// Every line read, but the model refuses the whole (a gap between the reader's checks and
    /// [`Scene::validate`](crate::trace::scene::Scene::validate), such as an up vector within
    /// rounding of the view direction).
    #[error("{file}: {source}")]
    Scene {
        /// The file name.
        file: Arc<str>,
        /// The model's reason.
        source: crate::trace::scene::SceneError,
    },
    /// The scene file could not be read from disk.
    #[error("{}: cannot read scene: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

/// Something odd that the reader tolerated, as the course's own parser did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where.
    pub at: Position,
    /// What it is.
    pub kind: WarningKind,
}

/// The kinds of [`Warning`].
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum WarningKind {
    /// A command word the file's syntax does not have; the line was skipped.
    UnknownCommand {
        /// The word as written.
        word: String,
        /// The closest known command (by edit distance), if one is close.
        suggestion: Option<String>,
    },
    /// More arguments than the command takes; the extra ones were ignored (as `sscanf` did).
    ExtraArguments {
        /// The command.
        command: &'static str,
        /// How many it takes.
        takes: usize,
        /// The first ignored word.
        first_extra: String,
    },
    /// A command word spelled for the other syntax (`sphere` in a colon file, `sphere:` in a 2017
    /// file, or `directional_light::`); it was read as the command it plainly names.
    Spelling {
        /// The word as written.
        word: String,
        /// How the file's syntax spells it.
        expected: String,
    },
    /// A `vertex` or `normal` before any `max_vertices` / `max_normals` (the handout calls that an
    /// error; official files never do it). The element was kept.
    Undeclared {
        /// "vertex" or "normal".
        pool: &'static str,
        /// The declaring command.
        declaration: &'static str,
    },
    /// More vertices or normals than `max_vertices` / `max_normals` promised. Reported once per
    /// pool; the elements were kept.
    OverDeclared {
        /// "vertex" or "normal".
        pool: &'static str,
        /// The declaring command.
        declaration: &'static str,
        /// The promised maximum.
        declared: u64,
    },
}

impl WarningKind {
    /// The warning as the `expected …, found …` pair that strict mode reports as an error.
    fn expected_found(&self) -> (String, String) {
        match self {
            WarningKind::UnknownCommand { word, suggestion } => (
                match suggestion {
                    Some(s) => format!("a command (did you mean `{s}`?)"),
                    None => "a command".to_string(),
                },
                format!("`{word}`"),
            ),
            WarningKind::ExtraArguments {
                command,
                takes,
                first_extra,
            } => (
                format!("the end of the line after the {takes} arguments of `{command}`"),
                format!("`{first_extra}`"),
            ),
            WarningKind::Spelling { word, expected } => {
                (format!("`{expected}`"), format!("`{word}`"))
            }
            WarningKind::Undeclared { pool, declaration } => (
                format!("`{declaration}` before the first {pool}"),
                format!("a {pool}"),
            ),
            WarningKind::OverDeclared {
                pool,
                declaration,
                declared,
            } => (
                format!("at most {declared} {pool} lines, as `{declaration} {declared}` promised"),
                format!("{pool} number {}", declared + 1),
            ),
        }
    }
}

impl Warning {
    /// The error strict mode reports in place of this warning.
    pub fn into_error(self) -> ParseError {
        let (expected, found) = self.kind.expected_found();
        ParseError::Invalid {
            at: self.at,
            expected,
            found,
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: warning: ", self.at)?;
        match &self.kind {
            WarningKind::UnknownCommand { word, suggestion } => {
                write!(f, "unknown command `{word}`")?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean `{s}`?)")?;
                }
                write!(f, "; line skipped")
            }
            WarningKind::ExtraArguments {
                command,
                takes,
                first_extra,
            } => write!(
                f,
                "`{command}` takes {takes} arguments; ignoring the rest of the line from `{first_extra}`"
            ),
            WarningKind::Spelling { word, expected } => {
                write!(f, "`{word}` read as `{expected}`")
            }
            WarningKind::Undeclared { pool, declaration } => {
                write!(f, "{pool} before any `{declaration}` (kept)")
            }
            WarningKind::OverDeclared {
                pool,
                declaration,
                declared,
            } => write!(
                f,
                "more than the {declared} {pool} lines `{declaration}` promised (kept)"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(line: usize, column: usize) -> Position {
        Position {
            file: "a.scn".into(),
            line,
            column,
        }
    }

    #[test]
    fn messages_read_file_line_column_expected_found() {
        let err = ParseError::Invalid {
            at: at(3, 12),
            expected: "a number".into(),
            found: "`x`".into(),
        };
        assert_eq!(err.to_string(), "a.scn:3:12: expected a number, found `x`");
    }

    #[test]
    fn warnings_and_their_strict_errors() {
        let w = Warning {
            at: at(7, 1),
            kind: WarningKind::UnknownCommand {
                word: "vnormal_triangle".into(),
                suggestion: Some("normal_triangle".into()),
            },
        };
        assert_eq!(
            w.to_string(),
            "a.scn:7:1: warning: unknown command `vnormal_triangle` (did you mean `normal_triangle`?); line skipped"
        );
        assert_eq!(
            w.into_error().to_string(),
            "a.scn:7:1: expected a command (did you mean `normal_triangle`?), found `vnormal_triangle`"
        );
    }
}
