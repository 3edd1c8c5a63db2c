//! The error-vs-time chart of a [`Table`]: time on a logarithmic axis (settings differ by
//! factors, not by milliseconds), the charted error on a linear one, a labelled dot per setting
//! and a line through the frontier — the settings no other setting beats on both.

use image::RgbImage;

use super::table::Table;
use crate::plot::Canvas;

const SIZE: (u32, u32) = (800, 500);
/// Plot area margins: left, right, top, bottom.
const MARGIN: (f64, f64, f64, f64) = (80.0, 40.0, 50.0, 60.0);
const PAPER: [u8; 3] = [255, 255, 255];
const GRID: [u8; 3] = [230, 230, 230];
const AXIS: [u8; 3] = [120, 120, 120];
const FRONT: [u8; 3] = [150, 190, 240];
const DOT: [u8; 3] = [30, 80, 200];
const TEXT: [u8; 3] = [20, 20, 20];

/// Draws `table`'s rows as error (of `table.charted`) against time.
pub fn chart(table: &Table) -> RgbImage {
    let mut canvas = Canvas::new(SIZE.0, SIZE.1, PAPER);
    let ms: Vec<f64> = table
        .rows
        .iter()
        .map(|r| (r.seconds * 1e3).max(1e-6))
        .collect();
    let errors: Vec<f64> = table
        .rows
        .iter()
        .map(|r| r.values[table.charted])
        .map(|v| if v.is_finite() { v } else { 0.0 })
        .collect();
    let (x_lo, x_hi) = log_range(&ms);
    let (y_lo, y_hi) = linear_range(&errors);
    let (left, right) = (MARGIN.0, f64::from(SIZE.0) - MARGIN.1);
    let (top, bottom) = (MARGIN.2, f64::from(SIZE.1) - MARGIN.3);
    let px = |t: f64| left + (t.log10() - x_lo) / (x_hi - x_lo) * (right - left);
    let py = |v: f64| bottom - (v - y_lo) / (y_hi - y_lo) * (bottom - top);

    for t in log_ticks(x_lo, x_hi) {
        let x = px(t).round() + 0.5;
        canvas.fill((x, top), (x, bottom), GRID);
        let label = tick_label(t);
        let w = f64::from(Canvas::text_width(&label, 2));
        canvas.text(((x - w / 2.0) as u32, bottom as u32 + 8), &label, 2, TEXT);
    }
    for v in linear_ticks(y_lo, y_hi) {
        let y = py(v).round() + 0.5;
        canvas.fill((left, y), (right, y), GRID);
        let label = tick_label(v);
        let w = f64::from(Canvas::text_width(&label, 2));
        canvas.text(((left - w - 8.0) as u32, (y - 5.0) as u32), &label, 2, TEXT);
    }
    canvas.fill((left, bottom + 0.5), (right, bottom + 0.5), AXIS);
    canvas.fill((left - 0.5, top), (left - 0.5, bottom), AXIS);

    let front: Vec<(f64, f64)> = table
        .frontier()
        .iter()
        .map(|r| (px((r.seconds * 1e3).max(1e-6)), py(r.values[table.charted])))
        .collect();
    canvas.stroke(&front, 1.5, FRONT);
    let mut placed: Vec<Rect> = Vec::new();
    for ((row, &t), &e) in table.rows.iter().zip(&ms).zip(&errors) {
        let (x, y) = (px(t), py(e));
        canvas.dot((x, y), 4.0, DOT);
        let w = f64::from(Canvas::text_width(&row.setting, 2));
        // The first of four places around the dot that does not cover an earlier label.
        let spots = [(7.0, -12.0), (7.0, 4.0), (-w - 7.0, -12.0), (-w - 7.0, 4.0)];
        let rect = |(dx, dy): (f64, f64)| Rect {
            x: x + dx,
            y: y + dy,
            w,
            h: 10.0,
        };
        let label = spots
            .into_iter()
            .map(rect)
            .find(|r| placed.iter().all(|p| !p.overlaps(r)))
            .unwrap_or_else(|| rect(spots[0]));
        canvas.text(
            (label.x.max(0.0) as u32, label.y.max(0.0) as u32),
            &row.setting,
            2,
            TEXT,
        );
        placed.push(label);
    }

    let m = &table.measures[table.charted];
    let better = if m.higher_is_better {
        "higher"
    } else {
        "lower"
    };
    let unit = if m.unit.is_empty() {
        String::new()
    } else {
        format!(" ({})", m.unit)
    };
    canvas.text((10, 10), &table.job, 2, TEXT);
    let y_title = format!("{}{unit}, {better} is better", m.name);
    canvas.text((10, 28), &y_title, 2, TEXT);
    let x_title = format!(
        "time per run (ms, log scale); line: the {} frontier",
        table.knob
    );
    canvas.text((left as u32, SIZE.1 - 22), &x_title, 2, TEXT);
    canvas.into_image()
}

/// A label's box on the chart.
#[derive(Debug, Clone, Copy)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    /// Whether the two boxes share any area (with a pixel of room).
    fn overlaps(&self, other: &Rect) -> bool {
        self.x < other.x + other.w + 2.0
            && other.x < self.x + self.w + 2.0
            && self.y < other.y + other.h + 2.0
            && other.y < self.y + self.h + 2.0
    }
}

/// The log10 range of `values`, widened to at least a factor of 4 and padded by 10 %.
fn log_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .map(|v| v.log10())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let mid = (lo + hi) / 2.0;
    let half = ((hi - lo) / 2.0).max(0.3) * 1.1;
    (mid - half, mid + half)
}

/// The range of `values`, padded by 8 % (and widened when they are all equal).
fn linear_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - 0.08 * span, hi + 0.08 * span)
}

/// 1, 2 and 5 times the powers of ten inside `10^lo ..= 10^hi`.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mut ticks = Vec::new();
    for decade in lo.floor() as i32..=hi.ceil() as i32 {
        for m in [1.0, 2.0, 5.0] {
            let t = m * 10f64.powi(decade);
            if (lo..=hi).contains(&t.log10()) {
                ticks.push(t);
            }
        }
    }
    ticks
}

/// About five round values inside `lo ..= hi` (steps of 1, 2 or 5 times a power of ten).
fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick value with no more digits than it needs.
fn tick_label(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::super::table::{Measure, Row};
    use super::*;

    #[test]
    fn ticks_are_round_and_inside_the_range() {
        assert_eq!(
            log_ticks(0.0, 2.0),
            [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
        );
        assert_eq!(linear_ticks(0.3, 10.2), [2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(tick_label(20.0), "20");
        assert_eq!(tick_label(0.25), "0.25");
        let (lo, hi) = log_range(&[10.0, 10.0]);
        assert!(
            lo < 1.0 && hi > 1.0,
            "one time still spans a range: {lo} {hi}"
        );
    }

    #[test]
    fn each_setting_is_a_dot_where_its_time_and_error_put_it() {
        let table = Table {
            job: "job".into(),
            reference: "ref".into(),
            knob: "filter".into(),
            measures: vec![Measure::new("delta-e", "", false)],
            charted: 0,
            rows: vec![
                Row {
                    setting: "a".into(),
                    seconds: 0.001,
                    values: vec![1.0],
                },
                Row {
                    setting: "b".into(),
                    seconds: 0.1,
                    values: vec![0.0],
                },
            ],
        };
        let img = chart(&table);
        assert_eq!(img.dimensions(), SIZE);
        // Two points: "a" at the top left of the plot area, "b" at the bottom right, each
        // padded inside the axes; their dots' centres are fully inked.
        let (left, right) = (MARGIN.0, f64::from(SIZE.0) - MARGIN.1);
        let (top, bottom) = (MARGIN.2, f64::from(SIZE.1) - MARGIN.3);
        let (x_lo, x_hi) = log_range(&[1.0, 100.0]);
        let (y_lo, y_hi) = linear_range(&[1.0, 0.0]);
        for (ms, e) in [(1.0f64, 1.0), (100.0, 0.0)] {
            let x = left + (ms.log10() - x_lo) / (x_hi - x_lo) * (right - left);
            let y = bottom - (e - y_lo) / (y_hi - y_lo) * (bottom - top);
            assert_eq!(img.get_pixel(x as u32, y as u32).0, DOT, "({ms} ms, {e})");
        }
    }
}
