//! Riemersma dithering (1998): error carried along a Hilbert curve instead of along rows. The
//! curve never runs far in one direction, so there are no directional artefacts, and each
//! pixel's error is spread over the next 16 pixels on the curve.
//!
//! Weights fall geometrically from the newest error to the oldest by a ratio of 1/16, as in
//! Riemersma's article, but are normalised to sum to 1 (his sum to about 5.4 before his
//! rescaling): every error is then handed on exactly once, so a flat area keeps its mean like
//! the other diffusion kernels. The curve covers the smallest power-of-two square around the
//! image; points outside the image are skipped.

use super::carry::OVERSHOOT;
use super::nearest::NearestSearch;
use super::space::{TRANSPARENT, Working};

/// Errors remembered along the curve.
const HISTORY: usize = 16;
/// Weight of the oldest error relative to the newest.
const OLDEST_RATIO: f32 = 1.0 / 16.0;

/// The point at distance `d` along the Hilbert curve filling a `side`×`side` square.
pub fn hilbert_point(side: usize, d: usize) -> (usize, usize) {
    let (mut x, mut y, mut t) = (0, 0, d);
    let mut s = 1;
    while s < side {
        let rx = 1 & (t / 2);
        let ry = 1 & (t ^ rx);
        if ry == 0 {
            if rx == 1 {
                x = s - 1 - x;
                y = s - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        x += s * rx;
        y += s * ry;
        t /= 4;
        s *= 2;
    }
    (x, y)
}

/// Dither `work` along the Hilbert curve into `out`.
pub(crate) fn riemersma(work: &Working, search: &NearestSearch, strength: f32, out: &mut [u16]) {
    let weights: [f32; HISTORY] = {
        let raw: [f32; HISTORY] =
            std::array::from_fn(|k| OLDEST_RATIO.powf(k as f32 / (HISTORY - 1) as f32));
        let sum: f32 = raw.iter().sum();
        raw.map(|w| w * strength / sum)
    };
    // history[(head + k) % HISTORY] is the error k steps back (k = 0 newest).
    let mut history = [[0f32; 3]; HISTORY];
    let mut head = 0;
    let colors = search.colors();
    let side = work.width.max(work.height).next_power_of_two();
    for d in 0..side * side {
        let (x, y) = hilbert_point(side, d);
        if x >= work.width || y >= work.height {
            continue;
        }
        let i = y * work.width + x;
        if !work.is_opaque(i) {
            out[i] = TRANSPARENT;
            continue;
        }
        let mut v = work.pixel(i);
        for (k, w) in weights.iter().enumerate() {
            let e = history[(head + k) % HISTORY];
            for c in 0..3 {
                v[c] += w * e[c];
            }
        }
        let v = v.map(|c| c.clamp(-OVERSHOOT, 1.0 + OVERSHOOT));
        let k = search.nearest(v);
        out[i] = k;
        let c = colors[k as usize];
        head = (head + HISTORY - 1) % HISTORY;
        history[head] = [v[0] - c[0], v[1] - c[1], v[2] - c[2]];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_visits_every_cell_once_in_unit_steps() {
        for side in [1, 2, 4, 16, 64] {
            let mut seen = vec![false; side * side];
            let mut last = None;
            for d in 0..side * side {
                let (x, y) = hilbert_point(side, d);
                assert!(!seen[y * side + x]);
                seen[y * side + x] = true;
                if let Some((px, py)) = last {
                    assert_eq!(x.abs_diff(px) + y.abs_diff(py), 1, "side {side} step {d}");
                }
                last = Some((x, y));
            }
        }
    }
}
