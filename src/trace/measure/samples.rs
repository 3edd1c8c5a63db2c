//! What antialiasing costs in time, measured: `toolkit tradeoff samples`.
//!
//! The scene (the demo by default) is rendered with each sample count, timed (median of `runs`),
//! and compared with a render of many more samples, taken with a different seed so that the
//! reference's own jitter is not shared with the rows it judges. The images compared are the
//! 8-bit outputs a user would keep, through [`crate::metrics::compare`] (the numbers `toolkit
//! compare` prints). Only edges and other sub-pixel detail change with the sample count (flat
//! regions are exact at one sample), so the errors measure the aliasing left on them.

use crate::metrics::{self, CompareOptions, MetricsError};
use crate::timing::median_seconds;
use crate::trace::camera::sampling::{SamplesError, Sampling};
use crate::trace::render::{RenderError, RenderOptions, render};
use crate::trace::scene::Scene;
use crate::tradeoff::{Measure, Row, Table};
use image::DynamicImage;

/// The job measured by [`samples_tradeoff`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SamplesStudy {
    /// Sample counts to measure, in order.
    pub counts: Vec<u32>,
    /// Samples per pixel of the reference.
    pub reference: u32,
    /// Timed runs per count; the median is reported.
    pub runs: usize,
    /// Film width to render at (height keeps the scene's aspect ratio); `None` keeps its size.
    pub width: Option<u32>,
    /// Render threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Jitter seed of the measured renders (the reference uses the next one).
    pub seed: u64,
}

impl Default for SamplesStudy {
    /// 1 to 16 samples against 128, three runs each, 160 pixels wide: seconds in all.
    fn default() -> Self {
        SamplesStudy {
            counts: vec![1, 2, 4, 8, 16],
            reference: 128,
            runs: 3,
            width: Some(160),
            threads: None,
            seed: 0,
        }
    }
}

/// Why the study cannot run.
#[derive(Debug, thiserror::Error)]
pub enum SamplesStudyError {
    /// A sample count out of range.
    #[error(transparent)]
    Samples(#[from] SamplesError),
    /// A count that is not below the reference's.
    #[error("samples {count}: expected fewer than the reference's {reference} (--reference)")]
    NotBelowReference {
        /// The count.
        count: u32,
        /// The reference count.
        reference: u32,
    },
    /// A width of 0.
    #[error("width 0: expected at least 1 pixel")]
    Width,
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Comparing failed.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
}

/// Renders `scene` (named `name` in the job line) with each count and measures time and error
/// against the reference.
pub fn samples_tradeoff(
    scene: &Scene,
    name: &str,
    study: &SamplesStudy,
) -> Result<Table, SamplesStudyError> {
    let mut scene = scene.clone();
    if let Some(width) = study.width {
        if width == 0 {
            return Err(SamplesStudyError::Width);
        }
        let (w, h) = (scene.film.width, scene.film.height);
        scene.film.height =
            ((u64::from(width) * u64::from(h) + u64::from(w) / 2) / u64::from(w)).max(1) as u32;
        scene.film.width = width;
    }
    let image = |sampling| -> Result<DynamicImage, RenderError> {
        let r = render(
            &scene,
            &RenderOptions {
                threads: study.threads,
                sampling,
                ..RenderOptions::default()
            },
        )?;
        Ok(DynamicImage::ImageRgb8(r.film.to_rgb8()))
    };
    for &count in &study.counts {
        Sampling::new(count, 0)?;
        if count >= study.reference {
            return Err(SamplesStudyError::NotBelowReference {
                count,
                reference: study.reference,
            });
        }
    }
    let reference = image(Sampling::new(study.reference, study.seed.wrapping_add(1))?)?;
    let mut rows = Vec::with_capacity(study.counts.len());
    for &count in &study.counts {
        let sampling = Sampling::new(count, study.seed)?;
        let (seconds, img) = median_seconds(study.runs, || image(sampling));
        let c = metrics::compare(&img?, &reference, &CompareOptions::default())?;
        rows.push(Row {
            setting: format!("spp={count}"),
            seconds,
            values: vec![c.rmse, c.psnr_db, c.delta_e_mean, c.max_abs_diff_levels],
        });
    }
    let (w, h) = (scene.film.width, scene.film.height);
    Ok(Table {
        job: format!("{name} at {w}x{h}, each number of samples per pixel"),
        reference: format!(
            "the same scene at {} samples per pixel (seed {}), 8-bit outputs",
            study.reference,
            study.seed.wrapping_add(1)
        ),
        knob: "samples".into(),
        measures: vec![
            Measure::new("rmse", "", false),
            Measure::new("psnr", "dB", true),
            Measure::new("delta-e", "", false),
            Measure::new("max", "levels", false),
        ],
        charted: 0,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::scene::demo;

    #[test]
    fn more_samples_cost_time_and_approach_the_reference() {
        let study = SamplesStudy {
            counts: vec![1, 4, 16],
            reference: 64,
            runs: 1,
            width: Some(64),
            threads: Some(2),
            seed: 0,
        };
        let t = samples_tradeoff(&demo::scene(), "demo", &study).unwrap();
        assert_eq!(t.job, "demo at 64x48, each number of samples per pixel");
        let rmse: Vec<f64> = t.rows.iter().map(|r| r.values[0]).collect();
        assert!(
            rmse[0] > 1.5 * rmse[1] && rmse[1] > 1.5 * rmse[2],
            "{rmse:?}"
        );
        assert!(t.rows[2].seconds > t.rows[0].seconds);
        let bad = SamplesStudy {
            counts: vec![64],
            ..study.clone()
        };
        let e = samples_tradeoff(&demo::scene(), "demo", &bad).unwrap_err();
        assert!(
            e.to_string().contains("fewer than the reference's 64"),
            "{e}"
        );
    }
}
