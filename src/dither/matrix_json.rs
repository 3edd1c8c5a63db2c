//! The JSON form of `--matrix FILE`: the same two kinds as the text format ([`super::matrix`]),
//! for files written by programs.
//!
//! ```json
//! {"kind": "diffusion", "divisor": 16, "rows": [["-", "*", 7], [3, 5, 1]]}
//! {"kind": "threshold", "levels": 4, "rows": [[0, 2], [3, 1]]}
//! ```
//!
//! `"kind"` comes first (so every later entry is checked as it is read, and each error points
//! at the line and column where it was found); `"divisor"` (diffusion, required), `"levels"`
//! (threshold, optional: largest rank + 1) and `"rows"` follow in any order. The entries of
//! `"rows"` obey the text format's rules: `"*"` (the current pixel) once in the first row, with
//! only `"-"` before it; weights are non-negative numbers; ranks whole numbers from 0.
//!
//! Import circle: with `matrix.rs`, which owns the [`Matrix`] this builds and the choice of
//! syntax that calls [`parse_matrix_json`]; see its module doc.

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};

use super::error::DitherError;
use super::kernel::{Kernel, MAX_REACH, Tap};
use super::matrix::{Matrix, reach_limit};
use super::ordered::ThresholdMap;

/// Whether a text is in the JSON form (its first non-blank character is `{`).
pub fn is_json(text: &str) -> bool {
    text.trim_start().starts_with('{')
}

/// Parse the JSON form; errors name `source_name`, the line and the column.
pub fn parse_matrix_json(source_name: &str, text: &str) -> Result<Matrix, DitherError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let parsed = MatrixVisitor
        .deserialize(&mut de)
        .and_then(|m| de.end().map(|()| m));
    parsed.map_err(|e| {
        let message = e.to_string();
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        DitherError::Json {
            source_name: source_name.to_string(),
            line: e.line(),
            column: e.column(),
            message: message
                .strip_suffix(&suffix)
                .unwrap_or(&message)
                .to_string(),
        }
    })
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Diffusion,
    Threshold,
}

/// One entry of a row.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Entry {
    /// A weight or a rank.
    Number(f64),
    /// `"-"`: a pixel that gets nothing.
    Nothing,
    /// `"*"`: the current pixel.
    Current,
}

struct MatrixVisitor;

impl<'de> DeserializeSeed<'de> for MatrixVisitor {
    type Value = Matrix;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Matrix, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for MatrixVisitor {
    type Value = Matrix;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an object {\"kind\": \"diffusion\" or \"threshold\", ..., \"rows\": [...]}")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Matrix, A::Error> {
        let kind = match map.next_key::<String>()?.as_deref() {
            Some("kind") => match map.next_value::<String>()?.as_str() {
                "diffusion" => Kind::Diffusion,
                "threshold" => Kind::Threshold,
                other => {
                    return Err(de::Error::custom(format!(
                        "expected \"diffusion\" or \"threshold\", found \"{other}\""
                    )));
                }
            },
            _ => return Err(de::Error::custom("expected \"kind\" as the first key")),
        };
        let (mut scale, mut rows) = (None, None);
        while let Some(key) = map.next_key::<String>()? {
            match (key.as_str(), kind) {
                ("divisor", Kind::Diffusion) | ("levels", Kind::Threshold) if scale.is_none() => {
                    let v: f64 = map.next_value()?;
                    let whole = kind == Kind::Diffusion || v.fract() == 0.0;
                    if !(v.is_finite() && v > 0.0 && whole) {
                        return Err(de::Error::custom(format!(
                            "expected a positive {}, found {v}",
                            if kind == Kind::Diffusion {
                                "divisor"
                            } else {
                                "whole number of levels"
                            }
                        )));
                    }
                    scale = Some(v);
                }
                ("rows", _) if rows.is_none() => rows = Some(map.next_value_seed(RowsSeed(kind))?),
                _ => {
                    let keys = match kind {
                        Kind::Diffusion => "\"divisor\" or \"rows\"",
                        Kind::Threshold => "\"levels\" or \"rows\"",
                    };
                    return Err(de::Error::custom(format!(
                        "expected {keys} (once each), found \"{key}\""
                    )));
                }
            }
        }
        let rows: Vec<Vec<Entry>> =
            rows.ok_or_else(|| de::Error::custom("expected \"rows\" in the object"))?;
        match kind {
            Kind::Diffusion => {
                let divisor =
                    scale.ok_or_else(|| de::Error::custom("expected \"divisor\" in the object"))?;
                let centre = rows[0]
                    .iter()
                    .position(|&e| e == Entry::Current)
                    .ok_or_else(|| de::Error::custom("expected \"*\" in the first row"))?;
                let mut taps = Vec::new();
                for (dy, row) in rows.iter().enumerate() {
                    for (i, &e) in row.iter().enumerate() {
                        if let Entry::Number(w) = e
                            && w > 0.0
                        {
                            let dx = (i as i32 - centre as i32).unsigned_abs() as usize;
                            if dx > MAX_REACH || dy > MAX_REACH {
                                return Err(de::Error::custom(format!(
                                    "expected {} in row {}, entry {}",
                                    reach_limit(),
                                    dy + 1,
                                    i + 1
                                )));
                            }
                            taps.push(Tap {
                                dx: i as i32 - centre as i32,
                                dy: dy as u32,
                                weight: (w / divisor) as f32,
                            });
                        }
                    }
                }
                Ok(Matrix::Diffusion(Kernel::new(taps)))
            }
            Kind::Threshold => {
                let ranks: Vec<usize> = rows
                    .iter()
                    .flatten()
                    .map(|e| match e {
                        Entry::Number(v) => *v as usize,
                        _ => unreachable!("rows of ranks hold numbers only"),
                    })
                    .collect();
                let largest = ranks.iter().copied().max().unwrap_or(0);
                let levels = match scale {
                    None => largest + 1,
                    Some(l) if l as usize > largest => l as usize,
                    Some(l) => {
                        return Err(de::Error::custom(format!(
                            "expected \"levels\" above the largest rank {largest}, found {l}"
                        )));
                    }
                };
                Ok(Matrix::Threshold(ThresholdMap::from_ranks(
                    rows[0].len(),
                    rows.len(),
                    &ranks,
                    levels,
                )))
            }
        }
    }
}

/// `"rows"`: a non-empty array of equally long, non-empty arrays.
struct RowsSeed(Kind);

impl<'de> DeserializeSeed<'de> for RowsSeed {
    type Value = Vec<Vec<Entry>>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for RowsSeed {
    type Value = Vec<Vec<Entry>>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of rows")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut rows: Vec<Vec<Entry>> = Vec::new();
        while let Some(row) = seq.next_element_seed(RowSeed {
            kind: self.0,
            first: rows.is_empty(),
        })? {
            if let Some(first) = rows.first()
                && first.len() != row.len()
            {
                return Err(de::Error::custom(format!(
                    "expected {} entries, as in the first row, found {}",
                    first.len(),
                    row.len()
                )));
            }
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(de::Error::custom("expected at least one row"));
        }
        Ok(rows)
    }
}

/// One row; `first` is the row of the current pixel.
struct RowSeed {
    kind: Kind,
    first: bool,
}

impl<'de> DeserializeSeed<'de> for RowSeed {
    type Value = Vec<Entry>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for RowSeed {
    type Value = Vec<Entry>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a row: an array of entries")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut row = Vec::new();
        while let Some(e) = seq.next_element::<serde_json::Value>()? {
            let entry = match (&e, self.kind) {
                (serde_json::Value::Number(n), _) => n
                    .as_f64()
                    .filter(|v| *v >= 0.0 && (self.kind == Kind::Diffusion || v.fract() == 0.0))
                    .map(Entry::Number),
                (serde_json::Value::String(s), Kind::Diffusion) => match s.as_str() {
                    "-" => Some(Entry::Nothing),
                    "*" if self.first && !row.contains(&Entry::Current) => Some(Entry::Current),
                    _ => None,
                },
                _ => None,
            };
            let centre_seen = row.contains(&Entry::Current);
            match entry {
                Some(Entry::Number(_))
                    if self.kind == Kind::Diffusion && self.first && !centre_seen =>
                {
                    return Err(de::Error::custom(format!(
                        "expected \"-\" or \"*\" (pixels before the current one are done), found {e}"
                    )));
                }
                Some(entry) => row.push(entry),
                None => {
                    let expected = match (self.kind, self.first) {
                        (Kind::Threshold, _) => "a rank (a whole number from 0)",
                        (Kind::Diffusion, true) => {
                            "a weight (a non-negative number), \"-\" or \"*\" (once)"
                        }
                        (Kind::Diffusion, false) => "a weight (a non-negative number) or \"-\"",
                    };
                    return Err(de::Error::custom(format!("expected {expected}, found {e}")));
                }
            }
        }
        if row.is_empty() {
            return Err(de::Error::custom("expected a non-empty row"));
        }
        Ok(row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dither::matrix::{ErrorDiffusion, parse_matrix};

    fn error(text: &str) -> String {
        parse_matrix("m.json", text).unwrap_err().to_string()
    }

    #[test]
    fn json_gives_the_same_matrices_as_text() {
        let fs = "{\"kind\": \"diffusion\", \"divisor\": 16,\n \"rows\": [[\"-\", \"*\", 7], [3, 5, 1]]}";
        assert!(is_json(fs));
        assert_eq!(
            parse_matrix("fs.json", fs).unwrap(),
            Matrix::Diffusion(ErrorDiffusion::FloydSteinberg.kernel())
        );
        let bayer = "{\"rows\": [[0, 2], [3, 1]], \"kind\": \"threshold\"}";
        assert!(
            parse_matrix("b.json", bayer).is_err(),
            "kind must come first"
        );
        let bayer = "{\"kind\": \"threshold\", \"rows\": [[0, 2], [3, 1]], \"levels\": 8}";
        assert_eq!(
            parse_matrix("b.json", bayer).unwrap(),
            parse_matrix("b.txt", "threshold 8\n0 2\n3 1").unwrap()
        );
    }

    #[test]
    fn json_errors_have_line_and_column() {
        assert_eq!(
            error(
                "{\"kind\": \"diffusion\", \"divisor\": 16,\n\"rows\": [[\"-\", \"*\", 7],\n [3, 5]]}"
            ),
            "m.json:3:8: expected 3 entries, as in the first row, found 2"
        );
        assert_eq!(
            error("{\"kind\": \"diffusion\", \"divisor\": 16, \"rows\": [[1, \"*\"]]}"),
            "m.json:1:50: expected \"-\" or \"*\" (pixels before the current one are done), found 1"
        );
        assert_eq!(
            error("{\"kind\": \"diffusion\", \"divisor\": 16,\n \"rows\": [[\"-\", \"x\"]]}"),
            "m.json:2:20: expected a weight (a non-negative number), \"-\" or \"*\" (once), found \"x\""
        );
        assert_eq!(
            error("{\"kind\": \"diffusion\", \"rows\": [[\"*\", 1]]}"),
            "m.json:1:41: expected \"divisor\" in the object"
        );
        assert_eq!(
            error("{\"kind\": \"threshold\", \"rows\": [[0, 1.5]]}"),
            "m.json:1:39: expected a rank (a whole number from 0), found 1.5"
        );
        assert_eq!(
            error("{\"kind\": \"threshold\", \"levels\": 2, \"rows\": [[0, 2]]}"),
            "m.json:1:52: expected \"levels\" above the largest rank 2, found 2"
        );
        assert_eq!(
            error("{\"kind\": \"diffusion\",\n  \"divisor\": 16, \"rows\": [[\"*\", 1]],}"),
            "m.json:2:37: trailing comma"
        );
    }
}
