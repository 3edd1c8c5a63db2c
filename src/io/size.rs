//! Image sizes as people write them (`640x480`): parsed in one place, for every flag and file
//! that names one.

use std::fmt;

/// A size that is not `WIDTHxHEIGHT` with two positive whole numbers.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid size '{text}': expected WxH with positive integers, like 640x480")]
pub struct SizeError {
    /// What was given.
    pub text: String,
}

/// Width and height in pixels, both at least 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ImageSize {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

impl ImageSize {
    /// The number of pixels, without overflow.
    pub fn pixels(self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }
}

impl fmt::Display for ImageSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

impl std::str::FromStr for ImageSize {
    type Err = SizeError;

    /// `WxH` (or `WXH`), blanks around either number allowed, both at least 1.
    fn from_str(s: &str) -> Result<ImageSize, SizeError> {
        let bad = || SizeError {
            text: s.to_string(),
        };
        let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
        let side = |v: &str| v.trim().parse::<u32>().ok().filter(|&n| n > 0);
        Ok(ImageSize {
            width: side(w).ok_or_else(bad)?,
            height: side(h).ok_or_else(bad)?,
        })
    }
}

/// [`ImageSize`]'s parser as a pair, for clap's `value_parser`.
pub fn parse_size(s: &str) -> Result<(u32, u32), SizeError> {
    let size: ImageSize = s.parse()?;
    Ok((size.width, size.height))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_their_errors() {
        assert_eq!(parse_size("640x480"), Ok((640, 480)));
        assert_eq!(parse_size(" 2 X 3 "), Ok((2, 3)));
        for bad in [
            "640",
            "0x5",
            "5x0",
            "-1x4",
            "axb",
            "4x",
            "x4",
            "1x2x3",
            "4294967296x1",
        ] {
            assert_eq!(
                parse_size(bad),
                Err(SizeError {
                    text: bad.to_string()
                }),
                "{bad}"
            );
        }
        let s: ImageSize = "1920x1080".parse().unwrap();
        assert_eq!(
            (s.to_string(), s.pixels()),
            ("1920x1080".to_string(), 2_073_600)
        );
    }
}
