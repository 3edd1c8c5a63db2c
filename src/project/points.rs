//! Point lists as text: one point per line, `x,y,z` or `x y z` (CSV or whitespace), blank lines
//! and `#` comments skipped, and a header line (`x,y,z`) allowed first.

use glam::DVec3;

/// What is wrong with the text of a point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PointError {
    /// A line of a point list with other than three fields.
    #[error("expected 3 coordinates x,y,z, found {found}")]
    Count {
        /// How many fields the line has.
        found: usize,
    },
    /// A field of a point list that is not a finite number.
    #[error("expected a finite number, found '{field}'")]
    NotFinite {
        /// The field as written.
        field: String,
    },
    /// An `x,y,z` argument that is not three finite numbers.
    #[error("invalid point '{text}': expected three finite numbers x,y,z, like 1,2.5,-3")]
    Argument {
        /// The argument as given.
        text: String,
    },
}

/// A line of a point list that is not a point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}:{line}:{column}: {problem}")]
pub struct PointsError {
    /// The file (or `<stdin>`).
    pub source_name: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters) of the offending field.
    pub column: usize,
    /// What is wrong there.
    pub problem: PointError,
}

/// Parse `text` (named `source_name` in errors) into points.
pub fn parse_points(text: &str, source_name: &str) -> Result<Vec<DVec3>, PointsError> {
    let mut points = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("");
        if line.trim().is_empty() {
            continue;
        }
        let fields = fields(line);
        let err = |column: usize, problem: PointError| PointsError {
            source_name: source_name.to_string(),
            line: n + 1,
            column,
            problem,
        };
        // A header: the first non-blank line, whose first field is not a number.
        if points.is_empty()
            && n == first_content_line(text)
            && fields
                .first()
                .is_some_and(|(_, f)| f.parse::<f64>().is_err())
            && fields
                .iter()
                .all(|(_, f)| f.chars().all(char::is_alphabetic))
        {
            continue;
        }
        if fields.len() != 3 {
            return Err(err(
                fields.get(3).map_or(line.len() + 1, |(c, _)| *c),
                PointError::Count {
                    found: fields.len(),
                },
            ));
        }
        let mut xyz = [0.0; 3];
        for (k, (col, f)) in fields.iter().enumerate() {
            xyz[k] = f
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(
                        *col,
                        PointError::NotFinite {
                            field: f.to_string(),
                        },
                    )
                })?;
        }
        points.push(DVec3::from_array(xyz));
    }
    Ok(points)
}

fn first_content_line(text: &str) -> usize {
    text.lines()
        .position(|l| !l.split('#').next().unwrap_or("").trim().is_empty())
        .unwrap_or(0)
}

/// The fields of a line with their 1-based character columns, split at commas and whitespace.
fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, (byte, c)) in line.char_indices().enumerate() {
        let sep = c == ',' || c.is_whitespace();
        match (sep, start) {
            (false, None) => start = Some((i, byte)),
            (true, Some((col, b))) => {
                out.push((col + 1, &line[b..byte]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some((col, b)) = start {
        out.push((col + 1, &line[b..]));
    }
    out
}

/// Parse one `x,y,z` argument.
pub fn parse_vec3(text: &str) -> Result<DVec3, PointError> {
    let bad = || PointError::Argument {
        text: text.to_string(),
    };
    let parts: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    match parts[..] {
        [x, y, z] => Ok(DVec3::new(x, y, z)),
        _ => Err(bad()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_and_whitespace_with_header_and_comments() {
        let text = "# my points\nx,y,z\n1,2,3\n\n 4 5 6 # the second\n-1.5e0,0,.25\n";
        let p = parse_points(text, "pts.csv").unwrap();
        assert_eq!(
            p,
            vec![
                DVec3::new(1.0, 2.0, 3.0),
                DVec3::new(4.0, 5.0, 6.0),
                DVec3::new(-1.5, 0.0, 0.25)
            ]
        );
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse_points("1,2,3\n4,abc,6\n", "pts.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "pts.csv:2:3: expected a finite number, found 'abc'"
        );
        let e = parse_points("1,2\n", "<stdin>").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<stdin>:1:4: expected 3 coordinates x,y,z, found 2"
        );
        let e = parse_points("1,2,3,4\n", "f").unwrap_err();
        assert_eq!((e.line, e.column), (1, 7));
        assert!(parse_points("1,2,3\nx,y,z\n", "f").is_err());
        assert!(parse_points("inf,0,0\n", "f").is_err());
    }

    #[test]
    fn single_points() {
        assert_eq!(parse_vec3("1, 2,-3"), Ok(DVec3::new(1.0, 2.0, -3.0)));
        for bad in ["1,2", "1,2,3,4", "a,b,c", "nan,0,0", ""] {
            assert!(parse_vec3(bad).is_err(), "{bad}");
        }
    }
}
