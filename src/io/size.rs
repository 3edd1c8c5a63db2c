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

/// A byte count that is not a whole number with an optional unit.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "invalid byte count '{text}': expected a whole number of bytes with an optional unit (KiB, MiB, GiB, TiB, or kB, MB, GB, TB), like 8GiB"
)]
pub struct ByteCountError {
    /// What was given.
    pub text: String,
}

/// A byte count as people write it: `4096`, `512MiB`, `8 GiB`, `1.5GB` (binary units `KiB` to
/// `TiB`, decimal `kB` to `TB`; `K`, `M`, `G`, `T` alone are binary). Whole bytes after scaling.
pub fn parse_byte_count(s: &str) -> Result<u64, ByteCountError> {
    let bad = || ByteCountError {
        text: s.to_string(),
    };
    let t = s.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale: u64 = match unit.trim() {
        "" | "B" | "bytes" => 1,
        "K" | "KiB" => 1 << 10,
        "M" | "MiB" => 1 << 20,
        "G" | "GiB" => 1 << 30,
        "T" | "TiB" => 1 << 40,
        "kB" | "KB" => 1_000,
        "MB" => 1_000_000,
        "GB" => 1_000_000_000,
        "TB" => 1_000_000_000_000,
        _ => return Err(bad()),
    };
    if number.is_empty() {
        return Err(bad());
    }
    if let Ok(n) = number.parse::<u64>() {
        return n.checked_mul(scale).ok_or_else(bad);
    }
    let x: f64 = number.parse().map_err(|_| bad())?;
    let bytes = x * scale as f64;
    if !(bytes.is_finite() && bytes >= 0.0 && bytes < u64::MAX as f64) || bytes.fract() != 0.0 {
        return Err(bad());
    }
    Ok(bytes as u64)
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
    fn byte_counts_and_their_errors() {
        assert_eq!(parse_byte_count("4096"), Ok(4096));
        assert_eq!(parse_byte_count("512MiB"), Ok(512 << 20));
        assert_eq!(parse_byte_count(" 8 GiB "), Ok(8 << 30));
        assert_eq!(parse_byte_count("1.5GB"), Ok(1_500_000_000));
        assert_eq!(parse_byte_count("2K"), Ok(2048));
        for bad in [
            "",
            "GiB",
            "-1",
            "1.5",
            "8 GiBs",
            "0x10",
            "20000000TiB",
            "1e3",
        ] {
            assert!(parse_byte_count(bad).is_err(), "{bad}");
        }
    }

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
