//! The measured table: one row per setting of a knob, its median time and its errors.

use serde_json::{Value, json};

/// One error measure of a table's rows (a column).
#[derive(Debug, Clone, PartialEq)]
pub struct Measure {
    /// Short name, as `toolkit compare` spells it (`psnr`, `delta-e`, ...).
    pub name: String,
    /// Unit printed after the value (`dB`, or empty).
    pub unit: String,
    /// Whether a larger value is better (PSNR, SSIM) rather than worse (RMSE, ΔE).
    pub higher_is_better: bool,
}

impl Measure {
    /// A measure named `name` in `unit`.
    pub fn new(name: &str, unit: &str, higher_is_better: bool) -> Measure {
        Measure {
            name: name.to_owned(),
            unit: unit.to_owned(),
            higher_is_better,
        }
    }
}

/// One setting's measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The setting, as the command line spells it (`lanczos3`, `floyd-steinberg`, `spp=16`).
    pub setting: String,
    /// Median wall time in seconds.
    pub seconds: f64,
    /// One value per [`Table::measures`], in order.
    pub values: Vec<f64>,
}

/// Time and error of each setting of one knob, on one stated job.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// What was done, e.g. "zone plate 1024x1024 to 256x256".
    pub job: String,
    /// What reference the errors are measured against.
    pub reference: String,
    /// The knob whose settings are the rows (`filter`, `method`, ...).
    pub knob: String,
    /// The error columns.
    pub measures: Vec<Measure>,
    /// Which measure the chart plots (an index into `measures`).
    pub charted: usize,
    /// The settings, in the order measured.
    pub rows: Vec<Row>,
}

impl Table {
    /// The table as aligned text: a header, then one line per row.
    pub fn text(&self) -> String {
        let mut out = format!("{}\nerrors against {}\n\n", self.job, self.reference);
        let width = self
            .rows
            .iter()
            .map(|r| r.setting.len())
            .chain([self.knob.len()])
            .max()
            .unwrap_or(0);
        out += &format!("{:<width$}  {:>10}", self.knob, "time");
        for m in &self.measures {
            out += &format!("  {:>12}", m.name);
        }
        out += "\n";
        for row in &self.rows {
            out += &format!("{:<width$}  {:>7.2} ms", row.setting, row.seconds * 1e3);
            for (m, v) in self.measures.iter().zip(&row.values) {
                let unit = if m.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", m.unit)
                };
                out += &format!("  {:>12}", format!("{}{unit}", number(*v)));
            }
            out += "\n";
        }
        out
    }

    /// The table as JSON: `{job, reference, knob, rows: [{setting, seconds, <measure>: value}]}`
    /// (a non-finite value, such as the PSNR of identical images, is `null`).
    pub fn json(&self) -> Value {
        let rows: Vec<Value> = self
            .rows
            .iter()
            .map(|r| {
                let mut row = json!({ "setting": r.setting, "seconds": r.seconds });
                for (m, v) in self.measures.iter().zip(&r.values) {
                    row[m.name.as_str()] = if v.is_finite() { json!(v) } else { Value::Null };
                }
                row
            })
            .collect();
        json!({
            "job": self.job,
            "reference": self.reference,
            "knob": self.knob,
            "rows": rows,
        })
    }

    /// The rows that no other row beats on both time and the charted error: the settings worth
    /// choosing, fastest first.
    pub fn frontier(&self) -> Vec<&Row> {
        let m = &self.measures[self.charted];
        let better = |a: f64, b: f64| if m.higher_is_better { a > b } else { a < b };
        let mut rows: Vec<&Row> = self.rows.iter().collect();
        rows.sort_by(|a, b| a.seconds.total_cmp(&b.seconds));
        let mut front: Vec<&Row> = Vec::new();
        for row in rows {
            let v = row.values[self.charted];
            if front
                .last()
                .is_none_or(|f| better(v, f.values[self.charted]))
            {
                front.push(row);
            }
        }
        front
    }
}

/// Four significant digits, without exponent for the ranges errors take.
fn number(v: f64) -> String {
    if !v.is_finite() {
        return if v > 0.0 { "inf".into() } else { "nan".into() };
    }
    let digits = if v == 0.0 {
        3
    } else {
        (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize
    };
    format!("{v:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        let row = |s: &str, ms: f64, db: f64| Row {
            setting: s.into(),
            seconds: ms / 1e3,
            values: vec![db, 1.0 / db],
        };
        Table {
            job: "job".into(),
            reference: "ref".into(),
            knob: "filter".into(),
            measures: vec![
                Measure::new("psnr", "dB", true),
                Measure::new("rmse", "", false),
            ],
            charted: 0,
            rows: vec![
                row("slow-good", 30.0, 40.0),
                row("fast-bad", 1.0, 10.0),
                row("slow-bad", 20.0, 12.0),
                row("mid", 10.0, 30.0),
            ],
        }
    }

    #[test]
    fn the_frontier_keeps_only_settings_nothing_beats_on_both_axes() {
        let t = table();
        let names: Vec<_> = t.frontier().iter().map(|r| r.setting.as_str()).collect();
        assert_eq!(names, ["fast-bad", "mid", "slow-good"]);
    }

    #[test]
    fn text_and_json_carry_every_value() {
        let t = table();
        let text = t.text();
        assert!(text.contains("filter"), "{text}");
        assert!(
            text.contains("slow-good    30.00 ms      40.00 dB       0.02500"),
            "{text}"
        );
        let v = t.json();
        assert_eq!(v["rows"][1]["setting"], "fast-bad");
        assert_eq!(v["rows"][1]["psnr"], 10.0);
        assert_eq!(v["rows"][1]["seconds"], 0.001);
        assert_eq!(number(f64::INFINITY), "inf");
        assert_eq!(number(0.0), "0.000");
        assert_eq!(number(1234.5), "1234");
    }
}
