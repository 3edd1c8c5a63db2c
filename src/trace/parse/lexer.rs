//! The tolerant line lexer: text → command lines of words, each word with its position.
//!
//! What the real course files contain, and how it is read (`docs/scene-format.md` §2 "Lines,
//! comments and whitespace"):
//! * line ends `\n`, `\r\n`, a lone `\r`, or any mix of them in one file (plant-h.txt mixes);
//!   the last line needs no line end;
//! * words separated by any run of spaces or tabs, with leading and trailing blanks ignored
//!   (dragon: `triangle 1242  328  349  `);
//! * comments: a `#` that begins a word starts a comment running to the end of the line, so both
//!   whole-line comments and trailing ones (`background .6 .8 1  #Sky blue`) vanish. A `#` inside a
//!   word is kept, so a file name like `out#1.png` survives;
//! * a UTF-8 byte-order mark at the start of the file.
//!
//! Blank and comment-only lines produce nothing. Columns are counted in characters, from 1.

/// One whitespace-separated word of a command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Word<'a> {
    /// The word's text (never empty, never starts with `#`).
    pub text: &'a str,
    /// Byte offset of the word in its line (see [`Line::column_of`]).
    offset: usize,
}

/// A line that holds at least one word: the command word and its arguments.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Line<'a> {
    /// Line number, from 1.
    pub number: usize,
    /// The whole line without its line end (comments included).
    text: &'a str,
    /// The words before any comment; the first is the command.
    pub words: Vec<Word<'a>>,
}

impl Line<'_> {
    /// The 1-based column of `word`, in characters.
    pub fn column_of(&self, word: &Word<'_>) -> usize {
        self.text[..word.offset].chars().count() + 1
    }

    /// The column just past the last word: where a missing argument was expected.
    pub fn end_column(&self) -> usize {
        match self.words.last() {
            Some(last) => self.column_of(last) + last.text.chars().count(),
            None => 1,
        }
    }
}

/// The command lines of `text`, in order, with their line numbers.
pub(crate) fn lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    RawLines { rest: Some(text) }
        .enumerate()
        .filter_map(|(index, text)| {
            let words = words(text);
            (!words.is_empty()).then_some(Line {
                number: index + 1,
                text,
                words,
            })
        })
}

/// Splits text at `\n`, `\r\n` and lone `\r`.
struct RawLines<'a> {
    rest: Option<&'a str>,
}

impl<'a> Iterator for RawLines<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        let rest = self.rest?;
        match rest.find(['\n', '\r']) {
            Some(end) => {
                let after = if rest[end..].starts_with("\r\n") {
                    end + 2
                } else {
                    end + 1
                };
                // Text that ends with a line end has no further (empty) line.
                self.rest = (after < rest.len()).then(|| &rest[after..]);
                Some(&rest[..end])
            }
            None => {
                self.rest = None;
                Some(rest)
            }
        }
    }
}

/// The words of one line, up to the first word that begins with `#`.
fn words(line: &str) -> Vec<Word<'_>> {
    let mut words = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices().chain([(line.len(), ' ')]) {
        let blank = c == ' ' || c == '\t' || c == '\u{b}' || c == '\u{c}';
        match (start, blank) {
            (None, false) if c == '#' => break,
            (None, false) => start = Some(i),
            (Some(s), true) => {
                words.push(Word {
                    text: &line[s..i],
                    offset: s,
                });
                start = None;
            }
            _ => {}
        }
    }
    words
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (line number, words) of every command line.
    fn lexed(text: &str) -> Vec<(usize, Vec<&str>)> {
        lines(text)
            .map(|l| (l.number, l.words.iter().map(|w| w.text).collect()))
            .collect()
    }

    #[test]
    fn every_line_end_and_no_final_newline() {
        let want = vec![
            (1, vec!["a", "1"]),
            (2, vec!["b"]),
            (3, vec!["c"]),
            (5, vec!["d", "2"]),
        ];
        assert_eq!(lexed("a 1\nb\nc\n\nd 2"), want);
        assert_eq!(lexed("a 1\r\nb\r\nc\r\n\r\nd 2\r\n"), want);
        assert_eq!(lexed("a 1\rb\rc\r\rd 2\r"), want);
        // Mixed, as in plant-h.txt.
        assert_eq!(lexed("a 1\r\nb\nc\r\r\nd 2"), want);
    }

    #[test]
    fn blanks_are_separators_and_trailing_blanks_vanish() {
        let text = "  triangle 1242  328\t349  \t";
        let line = lines(text).next().unwrap();
        let got: Vec<_> = line
            .words
            .iter()
            .map(|w| (w.text, line.column_of(w)))
            .collect();
        assert_eq!(
            got,
            [("triangle", 3), ("1242", 12), ("328", 18), ("349", 22)]
        );
        assert_eq!(line.end_column(), 25);
    }

    #[test]
    fn comments_whole_and_trailing() {
        let text =
            "#Camera\n# x 1\nbackground .6 .8 1  #Sky blue\nsphere 0 0 2 1 #0 3 1\n  # indented";
        assert_eq!(
            lexed(text),
            vec![
                (3, vec!["background", ".6", ".8", "1"]),
                (4, vec!["sphere", "0", "0", "2", "1"]),
            ]
        );
        // A `#` inside a word is part of it.
        assert_eq!(
            lexed("output_image out#1.png"),
            vec![(1, vec!["output_image", "out#1.png"])]
        );
    }

    #[test]
    fn byte_order_mark_and_non_ascii_columns() {
        let text = "\u{feff}sphere 0 0 2 1";
        assert_eq!(lexed(text), vec![(1, vec!["sphere", "0", "0", "2", "1"])]);
        let line = lines("é x").next().unwrap();
        assert_eq!(line.column_of(&line.words[1]), 3);
    }

    #[test]
    fn empty_inputs() {
        assert!(lexed("").is_empty());
        assert!(lexed("\n\r\n  \t\n# only").is_empty());
    }
}
