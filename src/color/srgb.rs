//! The sRGB transfer function, from `palette`, plus a decoding table for 8-bit samples.

use std::sync::OnceLock;

use palette::{LinSrgb, Srgb};

/// sRGB-encoded value in [0, 1] to linear light.
pub fn decode(encoded: f32) -> f32 {
    Srgb::new(encoded, 0.0, 0.0).into_linear::<f32>().red
}

/// Linear light in [0, 1] to the sRGB-encoded value.
pub fn encode(linear: f32) -> f32 {
    Srgb::<f32>::from_linear(LinSrgb::new(linear, 0.0, 0.0)).red
}

/// [`decode`] in f64, for tables whose entries must round exactly.
pub fn decode64(encoded: f64) -> f64 {
    Srgb::new(encoded, 0.0, 0.0).into_linear::<f64>().red
}

/// [`encode`] in f64, for tables whose entries must round exactly.
pub fn encode64(linear: f64) -> f64 {
    Srgb::<f64>::from_linear(LinSrgb::new(linear, 0.0, 0.0)).red
}

/// Linear value of each 8-bit sRGB level, computed once.
pub fn decode_table_u8() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| decode(i as f32 / 255.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        assert_eq!(decode(0.0), 0.0);
        assert!((decode(1.0) - 1.0).abs() < 1e-6);
        // The usual landmark: sRGB 188 is linear 0.5029.
        assert!((decode_table_u8()[188] - 0.502_886).abs() < 1e-5);
        assert!((encode(0.5) - 0.735_357).abs() < 1e-5);
    }

    #[test]
    fn round_trips_every_8_bit_level() {
        for (i, &lin) in decode_table_u8().iter().enumerate() {
            assert_eq!((encode(lin) * 255.0).round() as usize, i);
        }
    }
}
