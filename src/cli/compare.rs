//! `toolkit compare A B`: how different two images are, as a table, one number or JSON, with an
//! optional threshold so scripts can gate on it (exit 1 when the check fails).

use std::process::ExitCode;

use anyhow::anyhow;
use serde::Serialize;
use toolkit::io::Location;
use toolkit::metrics::{self, CompareOptions, Comparison, Metric, MetricsError, blur::Kernel};

use super::common::{InputOptions, print_json};

/// Arguments of `toolkit compare`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Metrics: rmse, max (stored samples in [0, 1]; max also in 8-bit levels), \
psnr (dB, peak 1, inf when identical), ssim (luma, 11x11 Gaussian window), delta-e and delta-e-p95 \
(mean and 95th-percentile Oklab difference after a Gaussian blur of --sigma pixels in linear light).\n\
Exit status: 0 ok, 1 a --fail-above/--fail-below check failed, 2 error."
)]
pub struct Args {
    /// First image (`-` for standard input).
    a: String,
    /// Second image (`-` for standard input, if A is not).
    b: String,
    /// Print only this metric: rmse, psnr, max, ssim, delta-e or delta-e-p95.
    #[arg(long, value_parser = parse_metric)]
    metric: Option<Metric>,
    /// Blur before the ΔE metrics, in pixels: stands for viewing distance (0: none).
    #[arg(long, value_name = "PIXELS", value_parser = parse_sigma, allow_negative_numbers = true,
          default_value_t = CompareOptions::default().sigma)]
    sigma: f64,
    /// Print every metric as JSON.
    #[arg(long)]
    json: bool,
    /// Exit 1 if the --metric value is above X (for rmse, max, delta-e: lower is better).
    #[arg(
        long,
        value_name = "X",
        requires = "metric",
        allow_negative_numbers = true
    )]
    fail_above: Option<f64>,
    /// Exit 1 if the --metric value is below X (for psnr, ssim: higher is better).
    #[arg(
        long,
        value_name = "X",
        requires = "metric",
        allow_negative_numbers = true
    )]
    fail_below: Option<f64>,
    #[command(flatten)]
    input: InputOptions,
}

fn parse_metric(s: &str) -> Result<Metric, String> {
    Metric::from_name(s).ok_or_else(|| {
        let names: Vec<_> = Metric::ALL.iter().map(|m| m.name()).collect();
        format!("unknown metric '{s}': expected one of {}", names.join(", "))
    })
}

/// Checked when parsing, so a bad sigma fails before any image is read.
fn parse_sigma(s: &str) -> Result<f64, String> {
    let sigma: f64 = s
        .parse()
        .map_err(|_| format!("invalid sigma '{s}': expected a number of pixels"))?;
    Kernel::gaussian(sigma).map_err(|e| e.to_string())?;
    Ok(sigma)
}

#[derive(Serialize)]
struct Report<'a> {
    a: &'a str,
    b: &'a str,
    #[serde(flatten)]
    comparison: Comparison,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.a == "-" && args.b == "-" {
        anyhow::bail!("compare: A and B are both `-`: expected at most one from standard input");
    }
    let (a, b) = (args.input.read(&args.a)?, args.input.read(&args.b)?);
    let opts = CompareOptions { sigma: args.sigma };
    let named = |err| name_files(err, &args.a, &args.b);
    // With --metric alone only that metric is computed; otherwise all of them.
    let measured = match args.metric {
        Some(metric) if !args.json => {
            let value = metrics::measure(&a, &b, metric, &opts).map_err(named)?;
            println!("{value}");
            Some((metric, value))
        }
        metric => {
            let comparison = metrics::compare(&a, &b, &opts).map_err(named)?;
            if args.json {
                print_json(&Report {
                    a: &args.a,
                    b: &args.b,
                    comparison,
                })?;
            } else {
                print_table(&comparison);
            }
            metric.map(|m| (m, comparison.get(m)))
        }
    };
    if let Some((metric, value)) = measured
        && let Some(reason) = failed_check(metric, value, args.fail_above, args.fail_below)
    {
        eprintln!("toolkit: compare: {reason}");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// Why `value` fails the thresholds, if it does. NaN fails either (it is within no limit).
fn failed_check(
    metric: Metric,
    value: f64,
    above: Option<f64>,
    below: Option<f64>,
) -> Option<String> {
    let name = metric.name();
    match (above, below) {
        (Some(x), _) if value > x || value.is_nan() => {
            Some(format!("{name} {value} is above {x} (--fail-above)"))
        }
        (_, Some(x)) if value < x || value.is_nan() => {
            Some(format!("{name} {value} is below {x} (--fail-below)"))
        }
        _ => None,
    }
}

/// The library's error with the file names the user typed.
fn name_files(err: MetricsError, a: &str, b: &str) -> anyhow::Error {
    let (a, b) = (Location::parse(a), Location::parse(b));
    match err {
        MetricsError::SizeMismatch {
            a: (aw, ah),
            b: (bw, bh),
        } => anyhow!(
            "compare: {a} is {aw}x{ah} but {b} is {bw}x{bh}: expected images of equal size (resize one first)"
        ),
        other => anyhow::Error::new(other).context(format!("compare {a} {b}")),
    }
}

fn print_table(c: &Comparison) {
    let kind = if c.channels == 4 { "RGBA" } else { "RGB" };
    println!("{:<12} {}x{}, {kind}", "size", c.width, c.height);
    println!("{:<12} {:.6}", Metric::Rmse.name(), c.rmse);
    println!("{:<12} {:.2} dB", Metric::Psnr.name(), c.psnr_db);
    println!(
        "{:<12} {:.6} ({:.1} of 255 levels)",
        Metric::Max.name(),
        c.max_abs_diff,
        c.max_abs_diff_levels
    );
    println!("{:<12} {:.6}", Metric::Ssim.name(), c.ssim);
    println!(
        "{:<12} {:.6} (mean Oklab, blur sigma {} px)",
        Metric::DeltaE.name(),
        c.delta_e_mean,
        c.sigma
    );
    println!("{:<12} {:.6}", Metric::DeltaEP95.name(), c.delta_e_p95);
}
