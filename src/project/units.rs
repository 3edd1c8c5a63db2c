//! Lengths and angles with units, as users type them: `50mm`, `3.5cm`, `1in`, `27deg`, `0.5rad`.
//!
//! A bare number takes the default unit the caller names (millimetres for lengths, degrees for
//! angles), so `--focal 50` is 50 mm; every other suffix is an error that lists the accepted ones.

/// A number with a unit that could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid {what} '{text}': expected a finite number with a unit {units} (like {example})")]
pub struct UnitError {
    /// What was being read ("length", "angle").
    pub what: &'static str,
    /// The text given.
    pub text: String,
    /// The units accepted.
    pub units: &'static str,
    /// An example of valid input.
    pub example: &'static str,
}

/// Millimetres per unit, longest suffixes first so `mm` is not read as `m`.
const LENGTHS: &[(&str, f64)] = &[("mm", 1.0), ("cm", 10.0), ("in", 25.4), ("m", 1000.0)];

/// Degrees per unit.
const ANGLES: &[(&str, f64)] = &[
    ("deg", 1.0),
    ("°", 1.0),
    ("rad", 180.0 / std::f64::consts::PI),
];

/// A length in millimetres from `50mm`, `5cm`, `2in`, `0.05m` or a bare number (millimetres).
pub fn parse_length_mm(text: &str) -> Result<f64, UnitError> {
    parse(text, LENGTHS).ok_or_else(|| UnitError {
        what: "length",
        text: text.to_string(),
        units: "mm (default), cm, in or m",
        example: "50mm",
    })
}

/// An angle in degrees from `27deg`, `27°`, `0.47rad` or a bare number (degrees).
pub fn parse_angle_deg(text: &str) -> Result<f64, UnitError> {
    parse(text, ANGLES).ok_or_else(|| UnitError {
        what: "angle",
        text: text.to_string(),
        units: "deg (default) or rad",
        example: "27deg",
    })
}

fn parse(text: &str, units: &[(&str, f64)]) -> Option<f64> {
    let t = text.trim();
    let (number, factor) = units
        .iter()
        .find_map(|&(suffix, f)| t.strip_suffix(suffix).map(|n| (n.trim_end(), f)))
        .unwrap_or((t, 1.0));
    // Rust's f64 parser accepts "inf" and "NaN"; neither is a length or an angle.
    let value: f64 = number.parse().ok()?;
    let value = value * factor;
    value.is_finite().then_some(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_and_angles_with_units() {
        assert_eq!(parse_length_mm("50mm"), Ok(50.0));
        assert_eq!(parse_length_mm("50"), Ok(50.0));
        assert_eq!(parse_length_mm("3.5cm"), Ok(35.0));
        assert_eq!(parse_length_mm("1in"), Ok(25.4));
        assert_eq!(parse_length_mm("0.05 m"), Ok(50.0));
        assert_eq!(parse_angle_deg("27deg"), Ok(27.0));
        assert_eq!(parse_angle_deg("27°"), Ok(27.0));
        assert_eq!(
            parse_angle_deg(&format!("{}rad", std::f64::consts::FRAC_PI_2)),
            Ok(90.0)
        );
    }

    #[test]
    fn bad_units_are_named() {
        let err = parse_length_mm("50ft").unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid length '50ft': expected a finite number with a unit mm (default), cm, in or m (like 50mm)"
        );
        for bad in ["", "mm", "inf", "NaNmm", "1e999mm", "5 deg"] {
            assert!(parse_length_mm(bad).is_err(), "{bad}");
        }
        assert!(parse_angle_deg("5mm").is_err());
    }
}
