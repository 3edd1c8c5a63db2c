//! What each filter's quality costs, measured: the lecture's aliasing made a number.
//!
//! A zone plate (rings whose frequency rises to Nyquist at the image's edge, [`Pattern::ZonePlate`])
//! is rendered antialiased at `size`², then downsized `factor` times with each [`Filter`] in
//! linear light (and Lanczos 3 once more on the stored sRGB values). Each result is compared with
//! the light that really falls on each output pixel: the analytic zone plate averaged over the
//! pixel's area with many samples ([`pattern::render_reduced`]). Everything the output pixel
//! cannot hold (the rings finer than its Nyquist limit) averages to mid-grey there, so a filter
//! that lets them through as coarser false rings (aliasing) scores a large error, and one that
//! removes them scores a small one.
//!
//! That reference is a box over each output pixel, the area a camera's sensor integrates, so it
//! favours the box filter (which computes exactly that at whole factors) and carries the box's
//! own leakage. Two more columns therefore measure against the ideal low-pass, which the zone
//! plate makes easy because its local frequency is known everywhere (`r / size` cycles per
//! source pixel at radius `r`):
//!
//! * **alias**: where the rings are finer than the output's Nyquist limit, an ideal filter leaves
//!   flat mid-grey (linear 0.5). The RMS deviation from it there, in linear light, is the aliasing.
//! * **detail**: where the rings are below 0.7 of Nyquist, an ideal filter leaves them as they
//!   are. The RMS difference from the analytic zone plate at the output pixel's centre there is
//!   the detail lost (blur) or distorted (ringing).
//!
//! The band between 0.7 and 1 times Nyquist, where every real filter is in its transition, is
//! left out of both. **error**, the column charted, weighs the two equally, `√((alias² +
//! detail²) / 2)`: a filter that blurs everything scores as badly as one that aliases.

use image::DynamicImage;

use super::filter::Filter;
use super::resize::{Precision, ResizeError, ResizeOptions, resize};
use super::transfer::Colorspace;
use crate::color::srgb;
use crate::metrics::{self, CompareOptions, MetricsError};
use crate::pattern::{self, Pattern, PatternError, PatternOptions};
use crate::timing::median_seconds;
use crate::tradeoff::{Measure, Row, Table};

/// The job measured by [`filter_tradeoff`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FilterStudy {
    /// Side of the square source zone plate, in pixels.
    pub size: u32,
    /// How many times smaller the output is (its side is `size / factor`).
    pub factor: u32,
    /// Timed runs per filter; the median is reported.
    pub runs: usize,
}

impl Default for FilterStudy {
    /// 1024² to 256², five runs: about a second in all.
    fn default() -> Self {
        FilterStudy {
            size: 1024,
            factor: 4,
            runs: 5,
        }
    }
}

/// Why a study cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The output would be empty, or the factor is not a reduction.
    #[error(
        "a {size}x{size} zone plate reduced {factor} times: expected a factor from 2 to the size"
    )]
    Factor {
        /// The source side.
        size: u32,
        /// The factor asked for.
        factor: u32,
    },
    /// Rendering the pattern failed.
    #[error(transparent)]
    Pattern(#[from] PatternError),
    /// A resize failed.
    #[error(transparent)]
    Resize(#[from] ResizeError),
    /// A comparison failed.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
}

/// Samples per output pixel and axis for the reference: 16² per output pixel whatever the factor,
/// enough that the reference's own error (rings under-sampled) is far below any filter's.
const REFERENCE_SAMPLES: u32 = 16;
/// Samples per source pixel and axis when rendering the source (it is antialiased too, as a user
/// would render it with `toolkit pattern --supersample`).
const SOURCE_SAMPLES: u32 = 4;

/// Downsizes a zone plate with every filter and measures time and error against the reference.
pub fn filter_tradeoff(study: &FilterStudy) -> Result<Table, StudyError> {
    let FilterStudy { size, factor, runs } = *study;
    if factor < 2 || factor > size {
        return Err(StudyError::Factor { size, factor });
    }
    let options = |supersample, sixteen_bit| PatternOptions {
        width: size,
        height: size,
        supersample,
        sixteen_bit,
        ..PatternOptions::default()
    };
    let source = pattern::render(Pattern::ZonePlate, options(SOURCE_SAMPLES, false))?;
    let reference =
        pattern::render_reduced(Pattern::ZonePlate, options(REFERENCE_SAMPLES, true), factor)?;
    let out = reference.width();
    let mut settings: Vec<(String, Filter, Colorspace, Precision)> = Filter::ALL
        .iter()
        .map(|&f| (f.to_string(), f, Colorspace::Linear, Precision::Fixed))
        .collect();
    // What the fixed-point default costs against f32, and what filtering stored values costs.
    settings.push((
        "lanczos3/float".into(),
        Filter::Lanczos3,
        Colorspace::Linear,
        Precision::Float,
    ));
    settings.push((
        "lanczos3/srgb".into(),
        Filter::Lanczos3,
        Colorspace::Srgb,
        Precision::Fixed,
    ));
    let mut rows = Vec::with_capacity(settings.len());
    for (setting, filter, colorspace, precision) in settings {
        let opts = ResizeOptions {
            filter: Some(filter),
            colorspace,
            precision,
            ..ResizeOptions::new(out, out)
        };
        let (seconds, result) = median_seconds(runs, || resize(&source, &opts));
        let img: DynamicImage = result?;
        let c = metrics::compare(&img, &reference, &CompareOptions::default())?;
        let bands = Bands::measure(&img, size, factor);
        rows.push(Row {
            setting,
            seconds,
            values: vec![
                bands.error(),
                bands.alias,
                bands.detail,
                c.psnr_db,
                c.delta_e_mean,
            ],
        });
    }
    Ok(Table {
        job: format!("zone plate {size}x{size} to {out}x{out}, each filter"),
        reference: format!(
            "error, alias, detail: the ideal low-pass (RMS, linear light); psnr, delta-e: the zone plate \
             averaged over each output pixel ({REFERENCE_SAMPLES}x{REFERENCE_SAMPLES} samples)"
        ),
        knob: "filter".into(),
        measures: vec![
            Measure::new("error", "", false),
            Measure::new("alias", "", false),
            Measure::new("detail", "", false),
            Measure::new("psnr", "dB", true),
            Measure::new("delta-e", "", false),
        ],
        charted: 0,
        rows,
    })
}

/// Local frequency, in cycles per output pixel, below which rings count as detail.
const DETAIL_BELOW: f64 = 0.35;
/// Local frequency, in cycles per output pixel, above which rings must be gone (Nyquist).
const ALIAS_ABOVE: f64 = 0.5;

/// The error of a downsized zone plate against the ideal low-pass, band by band.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bands {
    /// RMS deviation from flat grey above Nyquist.
    alias: f64,
    /// RMS difference from the analytic rings well below Nyquist.
    detail: f64,
}

impl Bands {
    /// Both bands weighed equally.
    fn error(&self) -> f64 {
        ((self.alias * self.alias + self.detail * self.detail) / 2.0).sqrt()
    }

    /// Measures `img`, the zone plate of side `size` reduced `factor` times.
    fn measure(img: &DynamicImage, size: u32, factor: u32) -> Bands {
        let rgb = img.to_rgb32f();
        let f = f64::from(factor);
        let (mut alias, mut detail) = ((0.0, 0usize), (0.0, 0usize));
        for (i, j, px) in rgb.enumerate_pixels() {
            // The output pixel's centre in source coordinates, and the rings' frequency there.
            let (x, y) = ((f64::from(i) + 0.5) * f, (f64::from(j) + 0.5) * f);
            let (dx, dy) = (x - f64::from(size) / 2.0, y - f64::from(size) / 2.0);
            let cycles = (dx * dx + dy * dy).sqrt() / f64::from(size) * f;
            let v = f64::from(srgb::decode(px.0[0]));
            if cycles > ALIAS_ABOVE {
                alias = (alias.0 + (v - 0.5).powi(2), alias.1 + 1);
            } else if cycles < DETAIL_BELOW {
                let ideal = pattern::linear_rgb(Pattern::ZonePlate, x, y, size, size, 1)[0];
                detail = (detail.0 + (v - ideal).powi(2), detail.1 + 1);
            }
        }
        let rms = |(sum, n): (f64, usize)| (sum / n.max(1) as f64).sqrt();
        Bands {
            alias: rms(alias),
            detail: rms(detail),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_aliases_and_lanczos3_does_not() {
        let table = filter_tradeoff(&FilterStudy {
            size: 256,
            factor: 4,
            runs: 1,
        })
        .unwrap();
        let value = |name: &str, column: usize| {
            table
                .rows
                .iter()
                .find(|r| r.setting == name)
                .map(|r| r.values[column])
                .unwrap()
        };
        assert_eq!(table.rows.len(), Filter::ALL.len() + 2);
        let alias = |name| value(name, 1);
        let detail = |name| value(name, 2);
        // Measured at this size: nearest 0.273, box 0.054, lanczos3 0.027, bspline 0.008,
        // lanczos3 on sRGB values 0.064.
        // Nearest keeps the rings above Nyquist as false rings at full contrast (a cosine of
        // amplitude 0.5 has RMS 0.35); Lanczos 3 leaves a tenth of that, its transition band
        // just above Nyquist.
        assert!(alias("nearest") > 0.25, "{}", alias("nearest"));
        assert!(alias("lanczos3") < 0.03, "{}", alias("lanczos3"));
        // The box leaks twice as much; filtering sRGB values gets the grey wrong.
        assert!(alias("box") > 1.8 * alias("lanczos3"), "{}", alias("box"));
        assert!(alias("lanczos3/srgb") > 2.0 * alias("lanczos3"));
        // The B-spline blurs what should stay; Lanczos 3 keeps it.
        assert!(
            detail("bspline") > 2.0 * detail("lanczos3"),
            "{}",
            detail("bspline")
        );
        // Against the box-averaged reference, nearest is far worse than Lanczos 3 too.
        assert!(value("nearest", 3) < 15.0 && value("lanczos3", 3) > 25.0);
        // The fixed-point default measures as f32 does, to well under a level (1/255 = 0.004).
        let (fixed, float) = (value("lanczos3", 0), value("lanczos3/float", 0));
        assert!((fixed - float).abs() < 1e-3, "fixed {fixed}, float {float}");
        // Weighing both bands, Lanczos 3 beats the box, the B-spline and nearest.
        for worse in ["nearest", "box", "bspline"] {
            assert!(value(worse, 0) > 1.5 * value("lanczos3", 0), "{worse}");
        }
    }

    #[test]
    fn a_factor_that_is_not_a_reduction_is_refused() {
        for factor in [0, 1, 300] {
            let study = FilterStudy {
                size: 256,
                factor,
                runs: 1,
            };
            assert_eq!(
                filter_tradeoff(&study),
                Err(StudyError::Factor { size: 256, factor })
            );
        }
    }
}
