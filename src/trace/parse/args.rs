//! Reading one command line's arguments, with the position and the handout's parameter name in
//! every error.
//!
//! Numbers are read with Rust's float parser, which takes every form the course files use (`.75`,
//! `-0`, `-.3`, `1e-06`, the Windows `printf` style `1.67002e-005`) and is exact (correctly
//! rounded). Infinities, NaN and values that overflow to infinity (`1e999`) are refused: no
//! renderer can use them.

use std::sync::Arc;

use glam::DVec3;

use super::command::Command;
use super::diagnostic::{ParseError, Position, Warning, WarningKind};
use super::lexer::Line;
use super::syntax::Syntax;

/// A cursor over the arguments of one line.
#[derive(Debug)]
pub(crate) struct Args<'l, 'a> {
    line: &'l Line<'a>,
    file: &'l Arc<str>,
    syntax: Syntax,
    command: Command,
    /// Index in `line.words` of the next argument (the command word is 0).
    next: usize,
}

impl<'l, 'a> Args<'l, 'a> {
    /// The arguments of `line`, whose first word means `command`.
    pub fn new(line: &'l Line<'a>, file: &'l Arc<str>, syntax: Syntax, command: Command) -> Self {
        Args {
            line,
            file,
            syntax,
            command,
            next: 1,
        }
    }

    /// The position of word `index` (or just past the line for a missing one).
    pub fn position(&self, index: usize) -> Position {
        let column = match self.line.words.get(index) {
            Some(word) => self.line.column_of(word),
            None => self.line.end_column(),
        };
        Position {
            file: self.file.clone(),
            line: self.line.number,
            column,
        }
    }

    /// The position of the command word.
    pub fn line_position(&self) -> Position {
        self.position(0)
    }

    /// "`r` (argument 4 of `sphere x y z r`)" for argument `index`.
    fn describe(&self, index: usize) -> String {
        let name = self.command.parameters()[index - 1];
        format!(
            "{name} (argument {index} of `{}`)",
            self.syntax.signature(self.command)
        )
    }

    /// An error at the words `first..self.next`: they are not `expected` (a description that the
    /// parameter names follow).
    pub fn reject(&self, first: usize, expected: &str) -> ParseError {
        let last = self.next.max(first + 1).min(self.line.words.len());
        let found = match self.line.words.get(first..last) {
            Some(words) if !words.is_empty() => {
                let text: Vec<&str> = words.iter().map(|w| w.text).collect();
                format!("`{}`", text.join(" "))
            }
            _ => "end of line".to_string(),
        };
        let names = self.command.parameters()[first - 1..last.max(first + 1) - 1].join(" ");
        ParseError::Invalid {
            at: self.position(first),
            expected: format!(
                "{expected} for {names} (of `{}`)",
                self.syntax.signature(self.command)
            ),
            found,
        }
    }

    /// The next word, or an error saying what it should have been.
    fn take(&mut self, kind: &str) -> Result<(usize, &'a str), ParseError> {
        let index = self.next;
        match self.line.words.get(index) {
            Some(word) => {
                self.next += 1;
                Ok((index, word.text))
            }
            None => Err(ParseError::Invalid {
                at: self.position(index),
                expected: format!("{kind} for {}", self.describe(index)),
                found: "end of line".into(),
            }),
        }
    }

    fn bad(&self, index: usize, kind: &str, word: &str) -> ParseError {
        ParseError::Invalid {
            at: self.position(index),
            expected: format!("{kind} for {}", self.describe(index)),
            found: format!("`{word}`"),
        }
    }

    /// A finite number.
    pub fn real(&mut self) -> Result<f64, ParseError> {
        let (index, word) = self.take("a number")?;
        match word.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.bad(index, "a finite number", word)),
            Err(_) => Err(self.bad(index, "a number", word)),
        }
    }

    /// A finite number for which `ok` holds; `kind` says which ("a number > 0").
    pub fn real_where(&mut self, ok: impl Fn(f64) -> bool, kind: &str) -> Result<f64, ParseError> {
        let index = self.next;
        let v = self.real()?;
        if ok(v) {
            Ok(v)
        } else {
            Err(self.bad(index, kind, self.line.words[index].text))
        }
    }

    /// Three finite numbers.
    pub fn vec3(&mut self) -> Result<DVec3, ParseError> {
        Ok(DVec3::new(self.real()?, self.real()?, self.real()?))
    }

    /// Three finite numbers, not all zero (a direction).
    pub fn direction(&mut self) -> Result<DVec3, ParseError> {
        let first = self.next;
        let v = self.vec3()?;
        if v == DVec3::ZERO {
            return Err(self.reject(first, "a non-zero direction"));
        }
        Ok(v)
    }

    /// A whole number in `min..=max`; `kind` describes it ("a pixel count").
    pub fn whole(&mut self, min: u64, max: u64, kind: &str) -> Result<u64, ParseError> {
        let (index, word) = self.take(kind)?;
        match word.parse::<u64>() {
            Ok(v) if (min..=max).contains(&v) => Ok(v),
            _ if max == u64::MAX => Err(self.bad(index, &format!("{kind} >= {min}"), word)),
            _ => Err(self.bad(index, &format!("{kind} from {min} to {max}"), word)),
        }
    }

    /// [`Args::whole`], where a number past `max` is refused for the reason `why`.
    pub fn whole_capped(
        &mut self,
        min: u64,
        max: u64,
        kind: &str,
        why: &str,
    ) -> Result<u64, ParseError> {
        let (index, word) = self.take(kind)?;
        match word.parse::<u64>() {
            Ok(v) if (min..=max).contains(&v) => Ok(v),
            Ok(v) if v > max => {
                Err(self.bad(index, &format!("{kind} from {min} to {max} ({why})"), word))
            }
            _ => Err(self.bad(index, &format!("{kind} from {min} to {max}"), word)),
        }
    }

    /// A 0-based index into a pool (`"vertex"`, `"normal"`) of `len` elements read so far.
    pub fn index(&mut self, len: usize, pool: &str) -> Result<u32, ParseError> {
        let kind = format!("a {pool} index");
        let (index, word) = self.take(&kind)?;
        let limit = len.min(u32::MAX as usize);
        match word.parse::<usize>() {
            Ok(v) if v < limit => Ok(v as u32),
            _ if limit == 0 => Err(self.bad(
                index,
                &format!("{kind} (none is defined before this line)"),
                word,
            )),
            _ => Err(self.bad(
                index,
                &format!("{kind} from 0 to {} ({len} defined so far)", limit - 1),
                word,
            )),
        }
    }

    /// The next word, verbatim.
    pub fn word(&mut self) -> Result<&'a str, ParseError> {
        Ok(self.take("a word")?.1)
    }

    /// A warning if the line has more words than the command takes (they are ignored).
    pub fn finish(self) -> Option<Warning> {
        let extra = self.line.words.get(self.next)?;
        Some(Warning {
            at: self.position(self.next),
            kind: WarningKind::ExtraArguments {
                command: self.command.name(),
                takes: self.command.parameters().len(),
                first_extra: extra.text.to_string(),
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::parse::lexer::lines;

    /// Run `read` on the arguments of the one-line `text` (a sphere line).
    fn on<T>(
        text: &str,
        read: impl FnOnce(&mut Args) -> Result<T, ParseError>,
    ) -> Result<T, String> {
        let line = lines(text).next().unwrap();
        let file: Arc<str> = "t.scn".into();
        let mut args = Args::new(&line, &file, Syntax::Classic2017, Command::Sphere);
        read(&mut args).map_err(|e| e.to_string())
    }

    #[test]
    fn number_forms_of_the_course_files() {
        let read = |t: &str| on(t, |a| a.real()).unwrap();
        assert_eq!(read("sphere .75"), 0.75);
        assert_eq!(read("sphere -0"), 0.0);
        assert!(read("sphere -0").is_sign_negative());
        assert_eq!(read("sphere -.3"), -0.3);
        assert_eq!(read("sphere 1e-06"), 1e-6);
        assert_eq!(read("sphere 1.67002e-005"), 1.67002e-5);
        assert_eq!(read("sphere 3."), 3.0);
        assert_eq!(read("sphere +2"), 2.0);
    }

    #[test]
    fn bad_numbers_say_where_and_what() {
        assert_eq!(
            on("sphere 1 abc", |a| a.vec3()).unwrap_err(),
            "t.scn:1:10: expected a number for y (argument 2 of `sphere x y z r`), found `abc`"
        );
        assert_eq!(
            on("sphere 1 2", |a| a.vec3()).unwrap_err(),
            "t.scn:1:11: expected a number for z (argument 3 of `sphere x y z r`), found end of line"
        );
        for word in ["inf", "NaN", "1e999", "-infinity"] {
            let text = format!("sphere {word}");
            assert_eq!(
                on(&text, |a| a.real()).unwrap_err(),
                format!(
                    "t.scn:1:8: expected a finite number for x (argument 1 of `sphere x y z r`), found `{word}`"
                )
            );
        }
        assert!(on("sphere 1,5", |a| a.real()).is_err());
        assert!(on("sphere 0x10", |a| a.real()).is_err());
    }

    #[test]
    fn signs_and_directions() {
        assert_eq!(
            on("sphere -1", |a| a.real_where(|v| v > 0.0, "a number > 0")).unwrap_err(),
            "t.scn:1:8: expected a number > 0 for x (argument 1 of `sphere x y z r`), found `-1`"
        );
        assert_eq!(
            on("sphere 0", |a| a.real_where(|v| v >= 0.0, "a number >= 0")).unwrap(),
            0.0
        );
        assert_eq!(
            on("sphere 0 0  0", |a| a.direction()).unwrap_err(),
            "t.scn:1:8: expected a non-zero direction for x y z (of `sphere x y z r`), found `0 0 0`"
        );
    }

    #[test]
    fn indices_and_whole_numbers() {
        assert_eq!(on("sphere 2", |a| a.index(3, "vertex")).unwrap(), 2);
        assert_eq!(
            on("sphere 3", |a| a.index(3, "vertex")).unwrap_err(),
            "t.scn:1:8: expected a vertex index from 0 to 2 (3 defined so far) for x (argument 1 of `sphere x y z r`), found `3`"
        );
        assert_eq!(
            on("sphere 0", |a| a.index(0, "normal")).unwrap_err(),
            "t.scn:1:8: expected a normal index (none is defined before this line) for x (argument 1 of `sphere x y z r`), found `0`"
        );
        assert!(on("sphere -1", |a| a.index(3, "vertex")).is_err());
        assert!(on("sphere 1.0", |a| a.index(3, "vertex")).is_err());
        assert_eq!(
            on("sphere 0", |a| a.whole(1, u32::MAX as u64, "a pixel count")).unwrap_err(),
            "t.scn:1:8: expected a pixel count from 1 to 4294967295 for x (argument 1 of `sphere x y z r`), found `0`"
        );
    }

    #[test]
    fn extra_words_are_a_warning() {
        let line = lines("sphere 0 0 2 1 7 8").next().unwrap();
        let file: Arc<str> = "t.scn".into();
        let mut args = Args::new(&line, &file, Syntax::Classic2017, Command::Sphere);
        args.vec3().unwrap();
        args.real().unwrap();
        let w = args.finish().unwrap();
        assert_eq!(
            w.to_string(),
            "t.scn:1:16: warning: `sphere` takes 4 arguments; ignoring the rest of the line from `7`"
        );
    }
}
