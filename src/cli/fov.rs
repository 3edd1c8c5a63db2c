//! `toolkit fov`: field of view from a focal length, focal length from a field of view, crop
//! factors, equivalent focal lengths and the size of an object on the sensor.

use std::process::ExitCode;

use anyhow::Context;
use serde::Serialize;
use toolkit::project::{
    Axis, Magnification, Sensor, equivalent_focal_mm, focal_mm_for_fov, fov_deg, magnification,
    parse_angle_deg, parse_length_mm,
};

use super::common::print_json;
use toolkit::io::parse_size;

/// Arguments of `toolkit fov`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("lens").required(true).args(["focal", "angle"])))]
pub struct Args {
    /// Focal length (mm if no unit; also cm, in, m), e.g. 50mm.
    #[arg(long, value_name = "LENGTH", value_parser = length, allow_hyphen_values = true)]
    focal: Option<f64>,
    /// A field of view (degrees if no unit; also rad) to find the focal length for, e.g. 27deg.
    #[arg(long, value_name = "ANGLE", value_parser = angle, allow_hyphen_values = true)]
    angle: Option<f64>,
    /// The extent --angle measures: vertical, horizontal or diagonal.
    #[arg(long, value_enum, default_value_t = AxisArg::Vertical)]
    axis: AxisArg,
    /// Sensor: full-frame (36x24mm), aps-c, aps-c-canon, m43, 1in, super35 or WxH with a unit.
    #[arg(long, value_name = "SENSOR", default_value = "full-frame", value_parser = sensor,
          conflicts_with = "crop_factor")]
    sensor: Sensor,
    /// A sensor this many times smaller than full frame (same 3:2 shape), instead of --sensor.
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    crop_factor: Option<f64>,
    /// Also give the focal length with the same diagonal field of view on this sensor
    /// (default full-frame: the "35 mm equivalent").
    #[arg(long, value_name = "SENSOR", value_parser = sensor, num_args = 0..=1,
          default_missing_value = "full-frame")]
    equivalent: Option<Sensor>,
    /// Distance to an object (with --size): how large it is on the sensor.
    #[arg(long, value_name = "LENGTH", value_parser = length, requires = "size", allow_hyphen_values = true)]
    distance: Option<f64>,
    /// Size of the object at --distance.
    #[arg(long, value_name = "LENGTH", value_parser = length, requires = "distance", allow_hyphen_values = true)]
    size: Option<f64>,
    /// Image size in pixels, to give the object's size in pixels.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pixels: Option<(u32, u32)>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// The axis names on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AxisArg {
    /// Top to bottom.
    Vertical,
    /// Left to right.
    Horizontal,
    /// Corner to corner.
    Diagonal,
}

impl From<AxisArg> for Axis {
    fn from(a: AxisArg) -> Axis {
        match a {
            AxisArg::Vertical => Axis::Vertical,
            AxisArg::Horizontal => Axis::Horizontal,
            AxisArg::Diagonal => Axis::Diagonal,
        }
    }
}

pub fn length(s: &str) -> Result<f64, String> {
    parse_length_mm(s).map_err(|e| e.to_string())
}

pub fn angle(s: &str) -> Result<f64, String> {
    parse_angle_deg(s).map_err(|e| e.to_string())
}

pub fn sensor(s: &str) -> Result<Sensor, String> {
    Sensor::parse(s).map_err(|e| e.to_string())
}

#[derive(Debug, Serialize)]
struct Report {
    sensor_mm: [f64; 2],
    crop_factor: f64,
    focal_mm: f64,
    fov_deg: Fov,
    #[serde(skip_serializing_if = "Option::is_none")]
    equivalent: Option<Equivalent>,
    #[serde(skip_serializing_if = "Option::is_none")]
    magnification: Option<Magnification>,
}

#[derive(Debug, Serialize)]
struct Fov {
    vertical: f64,
    horizontal: f64,
    diagonal: f64,
}

#[derive(Debug, Serialize)]
struct Equivalent {
    sensor_mm: [f64; 2],
    focal_mm: f64,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let sensor = match args.crop_factor {
        Some(k) => Sensor::from_crop_factor(k)?,
        None => args.sensor,
    };
    let focal_mm = match (args.focal, args.angle) {
        (Some(f), _) => f,
        (None, Some(deg)) => focal_mm_for_fov(deg, sensor, args.axis.into())
            .with_context(|| format!("--angle {deg}"))?,
        (None, None) => unreachable!("clap requires --focal or --angle"),
    };
    let fov = |axis| fov_deg(focal_mm, sensor, axis);
    let report = Report {
        sensor_mm: [sensor.width_mm, sensor.height_mm],
        crop_factor: sensor.crop_factor(),
        focal_mm,
        fov_deg: Fov {
            vertical: fov(Axis::Vertical)?,
            horizontal: fov(Axis::Horizontal)?,
            diagonal: fov(Axis::Diagonal)?,
        },
        equivalent: match args.equivalent {
            Some(to) => Some(Equivalent {
                sensor_mm: [to.width_mm, to.height_mm],
                focal_mm: equivalent_focal_mm(focal_mm, sensor, to)?,
            }),
            None => None,
        },
        magnification: match (args.distance, args.size) {
            (Some(d), Some(s)) => Some(magnification(focal_mm, d, s, sensor, args.pixels)?),
            _ => None,
        },
    };
    if args.json {
        print_json(&report)?;
    } else {
        print_text(&report);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_text(r: &Report) {
    println!(
        "sensor      {} x {} mm (crop factor {:.3})",
        r.sensor_mm[0], r.sensor_mm[1], r.crop_factor
    );
    println!("focal       {} mm", short(r.focal_mm));
    println!("vertical    {:.4}°", r.fov_deg.vertical);
    println!("horizontal  {:.4}°", r.fov_deg.horizontal);
    println!("diagonal    {:.4}°", r.fov_deg.diagonal);
    if let Some(e) = &r.equivalent {
        println!(
            "equivalent  {} mm on {} x {} mm (same diagonal field of view)",
            short(e.focal_mm),
            e.sensor_mm[0],
            e.sensor_mm[1]
        );
    }
    if let Some(m) = &r.magnification {
        println!(
            "magnification {} (pinhole f/D){}",
            short(m.pinhole),
            m.thin_lens
                .map(|t| format!(", {} (thin lens focused there)", short(t)))
                .unwrap_or_default()
        );
        println!("on sensor   {} mm", short(m.on_sensor_mm));
        if let Some(px) = m.pixels {
            println!("in pixels   {px:.2} px");
        }
    }
}

/// Up to 6 significant digits without trailing zeros.
fn short(x: f64) -> String {
    let s = format!(
        "{:.*}",
        (5 - x.abs().log10().floor() as i64).clamp(0, 12) as usize,
        x
    );
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}
