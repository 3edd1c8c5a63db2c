//! One pixel at a time: the reference arithmetic of each path. The fused row kernels in
//! `kernel.rs` must agree with these exactly (tested over every grey and a million random colours).

use super::plan::{ClampMode, LumaMode, Plan, UNIT};

/// Bit flags of one pixel: bits 0–2 set when R, G, B were below 0, bits 3–5 when above 1.
pub(crate) type Flags = u8;

/// `flags` as per-channel (below, above) counts added to `below` and `above`.
pub(crate) fn count(flags: Flags, below: &mut [u64; 3], above: &mut [u64; 3]) {
    for c in 0..3 {
        below[c] += u64::from(flags >> c & 1);
        above[c] += u64::from(flags >> (c + 3) & 1);
    }
}

fn flags_of(v: [f64; 3]) -> Flags {
    let mut f = 0;
    for (c, &x) in v.iter().enumerate() {
        f |= u8::from(x < 0.0) << c | u8::from(x > 1.0) << (c + 3);
    }
    f
}

/// Pull `v` toward the grey of its luma along the chroma direction until every channel is in
/// [0, 1]; the result keeps the luma (when that is itself in range) and the hue.
pub(crate) fn preserve_hue(v: [f64; 3], luma_row: [f64; 3]) -> [f64; 3] {
    if v.iter().all(|x| (0.0..=1.0).contains(x)) {
        return v;
    }
    let g = (luma_row[0] * v[0] + luma_row[1] * v[1] + luma_row[2] * v[2]).clamp(0.0, 1.0);
    let mut t = 1.0f64;
    for &x in &v {
        if x > 1.0 {
            t = t.min((1.0 - g) / (x - g));
        } else if x < 0.0 {
            t = t.min(g / (g - x));
        }
    }
    v.map(|x| (g + t * (x - g)).clamp(0.0, 1.0))
}

/// Exact path: samples in levels `0..=max` to output levels, with the clamp flags.
pub(crate) fn exact(plan: &Plan, bias: &[i64; 3], max: i64, x: [u32; 3]) -> ([u32; 3], Flags) {
    let top = max * UNIT;
    let v: [i64; 3] = std::array::from_fn(|c| {
        bias[c]
            + plan.a_int[c][0] * i64::from(x[0])
            + plan.a_int[c][1] * i64::from(x[1])
            + plan.a_int[c][2] * i64::from(x[2])
    });
    let mut flags = 0;
    for (c, &vc) in v.iter().enumerate() {
        flags |= u8::from(vc < 0) << c | u8::from(vc > top) << (c + 3);
    }
    match plan.options.clamp {
        ClampMode::Clip => (
            v.map(|vc| ((vc.clamp(0, top) + UNIT / 2) / UNIT) as u32),
            flags,
        ),
        ClampMode::PreserveHue => {
            let unit = v.map(|vc| vc as f64 / top as f64);
            let out = preserve_hue(unit, plan.forward[0]);
            (out.map(|o| (o * max as f64 + 0.5).floor() as u32), flags)
        }
    }
}

/// The lecture's C, operation for operation: `float` variables, `double` constants, left-to-right
/// evaluation, the clamp in `float`, and `p = r * 255` truncating. `input[i]` is the `float` the C
/// computes from level `i` (`p.r / 255.0`).
pub(crate) fn c_compatible(plan: &Plan, input: &[f32], max: u32, x: [u32; 3]) -> ([u32; 3], Flags) {
    let rgb = x.map(|l| input[l as usize]);
    let dot = |row: [f64; 3], v: [f32; 3]| -> f32 {
        (row[0] * f64::from(v[0]) + row[1] * f64::from(v[1]) + row[2] * f64::from(v[2])) as f32
    };
    let y = match plan.options.luma {
        LumaMode::Set(l) => l as f32,
        LumaMode::Keep => dot(plan.forward[0], rgb),
    };
    let yuv = [y, -dot(plan.forward[1], rgb), -dot(plan.forward[2], rgb)];
    let out: [f32; 3] = std::array::from_fn(|c| dot(plan.inverse[c], yuv));
    let flags = flags_of(out.map(f64::from));
    let clamped = match plan.options.clamp {
        ClampMode::Clip => out.map(|o| o.clamp(0.0, 1.0)),
        ClampMode::PreserveHue => {
            preserve_hue(out.map(f64::from), plan.forward[0]).map(|o| o as f32)
        }
    };
    (clamped.map(|o| (o * max as f32) as u32), flags)
}

/// The `float` the lecture's C computes from each level: `p / 255.0` (for 16-bit, `p / 65535.0`).
pub(crate) fn c_input_table(max: u32) -> Vec<f32> {
    (0..=max)
        .map(|l| (f64::from(l) / f64::from(max)) as f32)
        .collect()
}

/// Float path: values kept in their own scale, transformed in f64, clamped, not quantised.
pub(crate) fn float(plan: &Plan, x: [f32; 3]) -> ([f32; 3], Flags) {
    let v: [f64; 3] = std::array::from_fn(|c| {
        plan.bias[c]
            + plan.a[c][0] * f64::from(x[0])
            + plan.a[c][1] * f64::from(x[1])
            + plan.a[c][2] * f64::from(x[2])
    });
    let flags = flags_of(v);
    let out = match plan.options.clamp {
        ClampMode::Clip => v.map(|o| o.clamp(0.0, 1.0)),
        ClampMode::PreserveHue => preserve_hue(v, plan.forward[0]),
    };
    (out.map(|o| o as f32), flags)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preserve_hue_keeps_luma_and_direction() {
        let row = [0.299, 0.587, 0.114];
        let v = [1.4, 0.2, -0.3];
        let out = preserve_hue(v, row);
        let luma = |p: [f64; 3]| row[0] * p[0] + row[1] * p[1] + row[2] * p[2];
        assert!((luma(out) - luma(v)).abs() < 1e-12);
        // Same direction from grey: (out − g) is a positive multiple of (v − g).
        let g = luma(v);
        let t = (out[0] - g) / (v[0] - g);
        for c in 0..3 {
            assert!(((out[c] - g) - t * (v[c] - g)).abs() < 1e-12);
        }
        assert!(out.iter().all(|x| (0.0..=1.0).contains(x)));
        assert!(
            out[0] == 1.0 || out[2] == 0.0,
            "touches the gamut boundary: {out:?}"
        );
    }

    #[test]
    fn preserve_hue_leaves_in_gamut_colours_alone() {
        let v = [0.25, 0.5, 0.75];
        assert_eq!(preserve_hue(v, [0.299, 0.587, 0.114]), v);
    }
}
