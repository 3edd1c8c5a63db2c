//! Scene-file readers: the course format (`docs/scene-format.md`) in both its syntaxes,
//! into the syntax-free [`Scene`](crate::trace::scene::Scene).
//!
//! ```text
//! text ─ lexer (lines, words, positions) ─ syntax (detect, resolve words) ─ args ─ builder ─ Scene
//! ```
//!
//! * `lexer`: CRLF/LF/CR endings in any mix, no final newline, `#` comments whole-line or after
//!   the arguments, runs of blanks.
//! * `syntax`: the 2017 words (`sphere 0 0 2 1`) or the colon words (`sphere: 0 0 2 1`, with
//!   `camera_pos:`/`camera_fwd:`/`camera_up:`/`camera_fov_ha:`), decided per file.
//! * `args`: each argument read with the handout's name for it, so an error reads
//!   ``a.scn:3:14: expected a number for r (argument 4 of `sphere x y z r`), found `abc` ``.
//! * `builder`: the file's state (material, pools, camera parts) and the checks that need it.
//!
//! Like the course's own parser, an unknown command (`vnormal_triangle` in the official
//! bottle-nolabel.txt) is skipped with a warning, with a did-you-mean suggestion, and extra
//! arguments are ignored with a warning; [`Options::strict`] turns every warning into an error.
//! Nothing here prints: warnings come back in [`Parsed::warnings`].

mod args;
mod builder;
mod command;
mod diagnostic;
mod lexer;
mod syntax;

use std::path::Path;
use std::sync::Arc;

pub use diagnostic::{ParseError, Position, Warning, WarningKind};
pub use syntax::Syntax;

use crate::trace::scene::Scene;
use args::Args;
use builder::Builder;
use syntax::Resolved;

/// How strictly to read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Options {
    /// Turn every warning (unknown command, extra arguments, a word spelled for the other syntax,
    /// an undeclared or over-declared pool) into an error.
    pub strict: bool,
}

/// A scene read from a file, with what the reader tolerated on the way.
#[derive(Debug, Clone)]
pub struct Parsed {
    /// The scene.
    pub scene: Scene,
    /// The warnings, in file order (empty in strict mode).
    pub warnings: Vec<Warning>,
    /// The syntax the file was read in.
    pub syntax: Syntax,
    /// Where the film size was set (the last `film_resolution` line), for messages about the
    /// image's size; `None` when the file keeps the default.
    pub film_at: Option<Position>,
}

/// Read the scene file at `path`. Bytes that are not UTF-8 (in comments, say) are replaced and
/// reported only if a command needs them.
pub fn read_scene(path: impl AsRef<Path>, options: Options) -> Result<Parsed, ParseError> {
    let path = path.as_ref();
    parse_bytes(&read_bytes(path)?, &path.display().to_string(), options)
}

/// The bytes of the scene file at `path`: what [`parse_bytes`] reads, and what a caller that
/// also needs to identify the file (a part's fingerprint) keeps, so the file is read once.
pub fn read_bytes(path: impl AsRef<Path>) -> Result<Vec<u8>, ParseError> {
    let path = path.as_ref();
    std::fs::read(path).map_err(|source| ParseError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Read a scene from a file's `bytes` (not necessarily UTF-8); `name` is the file name the
/// diagnostics give.
pub fn parse_bytes(bytes: &[u8], name: &str, options: Options) -> Result<Parsed, ParseError> {
    parse_str(&String::from_utf8_lossy(bytes), name, options)
}

/// Read a scene from `text`; `name` is the file name the diagnostics give.
pub fn parse_str(text: &str, name: &str, options: Options) -> Result<Parsed, ParseError> {
    let file: Arc<str> = name.into();
    let syntax = Syntax::detect(lexer::lines(text));
    let mut builder = Builder::new(file.clone());
    let mut warnings = Vec::new();
    let mut warn = |warning: Warning| {
        if options.strict {
            Err(warning.into_error())
        } else {
            warnings.push(warning);
            Ok(())
        }
    };
    for line in lexer::lines(text) {
        let word = line.words[0].text;
        let at = || Position {
            file: file.clone(),
            line: line.number,
            column: line.column_of(&line.words[0]),
        };
        let command = match syntax.resolve(word, line.words.len() - 1) {
            Resolved::Command(command) => command,
            Resolved::Respelled { command, expected } => {
                warn(Warning {
                    at: at(),
                    kind: WarningKind::Spelling {
                        word: word.to_string(),
                        expected,
                    },
                })?;
                command
            }
            Resolved::Unknown { suggestion } => {
                warn(Warning {
                    at: at(),
                    kind: WarningKind::UnknownCommand {
                        word: word.to_string(),
                        suggestion,
                    },
                })?;
                continue;
            }
        };
        let mut args = Args::new(&line, &file, syntax, command);
        if let Some(kind) = builder.apply(command, &mut args)? {
            warn(Warning { at: at(), kind })?;
        }
        if let Some(extra) = args.finish() {
            warn(extra)?;
        }
    }
    let film_at = builder.film_at();
    Ok(Parsed {
        scene: builder.finish(syntax)?,
        warnings,
        syntax,
        film_at,
    })
}

#[cfg(test)]
mod tests;
