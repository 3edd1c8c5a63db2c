//! `toolkit project`: project points through a camera (perspective, shifted, orthographic,
//! oblique, axonometric) and report image-plane and pixel positions; `--draw` draws a wireframe.

use std::fmt;
use std::io::{Read, Write};
use std::process::ExitCode;

use anyhow::{Context, bail};
use glam::{DVec2, DVec3};
use image::DynamicImage;
use serde::Serialize;
use toolkit::project::{
    Axis, Axonometric, Camera, CameraSpec, Canvas, Extent, FieldOfView, Handedness, PointError,
    Projected, Projection, Sensor, View, Wireframe, parse_points, parse_vec3, sheet,
};

use super::common::{OutputOptions, write_json};
use super::fov::{AxisArg, angle, length, sensor};
use toolkit::io::ImageSize;

/// Arguments of `toolkit project`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A point to project, x,y,z (repeatable).
    #[arg(long = "point", value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    points: Vec<DVec3>,
    /// Read points from a file (`-` for standard input): one x,y,z per line, CSV or spaces,
    /// `#` comments, an optional header. Without --point, --input or --draw, standard input.
    #[arg(long, value_name = "FILE")]
    input: Option<String>,
    /// Projection kind.
    #[arg(long, value_enum, default_value_t = Kind::Perspective)]
    kind: Kind,
    /// The viewpoint e.
    #[arg(long, value_name = "X,Y,Z", default_value_t = Point(CameraSpec::DEFAULT_EYE), value_parser = point, allow_hyphen_values = true)]
    eye: Point,
    /// A point to look at (instead of --dir).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, conflicts_with = "dir", allow_hyphen_values = true)]
    at: Option<DVec3>,
    /// View direction [default: 0,0,-1 with --handedness right, 0,0,1 with course].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    dir: Option<DVec3>,
    /// Up hint.
    #[arg(long, value_name = "X,Y,Z", default_value_t = Point(CameraSpec::DEFAULT_UP), value_parser = point, allow_hyphen_values = true)]
    up: Point,
    /// right: the lecture's right-handed frame (u = up × w); course: the course scene files'
    /// (right = up × forward: looking along +z with +y up, +x is on the right).
    #[arg(long, value_enum, default_value_t = HandArg::Right)]
    handedness: HandArg,
    /// Full field of view across --axis (degrees if no unit) [default: 60deg].
    #[arg(long, value_name = "ANGLE", value_parser = angle, conflicts_with_all = ["half_angle", "focal"], allow_hyphen_values = true)]
    fov: Option<f64>,
    /// Half of the vertical field of view: the course scene format's `ha`.
    #[arg(long, value_name = "ANGLE", value_parser = angle, conflicts_with = "focal", allow_hyphen_values = true)]
    half_angle: Option<f64>,
    /// Focal length (mm if no unit) with --sensor, instead of --fov.
    #[arg(long, value_name = "LENGTH", value_parser = length, allow_hyphen_values = true)]
    focal: Option<f64>,
    /// Sensor for --focal: full-frame, aps-c, aps-c-canon, m43, 1in, super35 or WxH with a unit.
    #[arg(long, value_name = "SENSOR", default_value = "full-frame", value_parser = sensor)]
    sensor: Sensor,
    /// The extent --fov and --view-size measure.
    #[arg(long, value_enum, default_value_t = AxisArg::Vertical)]
    axis: AxisArg,
    /// Lens shift X,Y as fractions of the image's width and height (shifted perspective).
    #[arg(long, value_name = "X,Y", value_parser = parse_vec2, allow_hyphen_values = true)]
    shift: Option<DVec2>,
    /// Image-plane normal (into the scene) different from the view direction (shifted
    /// perspective: e.g. 0,0,-1 keeps verticals parallel while looking up).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    plane_normal: Option<DVec3>,
    /// View-volume size across --axis for parallel kinds, in world units.
    #[arg(
        long,
        value_name = "SIZE",
        default_value_t = Extent::DEFAULT_SIZE,
        allow_hyphen_values = true
    )]
    view_size: f64,
    /// Oblique: the image direction receding points move in (degrees if no unit).
    #[arg(long, value_name = "ANGLE", value_parser = angle, default_value_t = Projection::OBLIQUE_ANGLE_DEG, allow_hyphen_values = true)]
    angle: f64,
    /// Oblique: image displacement per unit depth (1 cavalier, 0.5 cabinet).
    #[arg(
        long,
        value_name = "K",
        default_value_t = Projection::CABINET_DEPTH_SCALE,
        allow_hyphen_values = true
    )]
    depth_scale: f64,
    /// Dimetric and trimetric: the viewer's elevation above the x-z plane (degrees)
    /// [default: 19.47 dimetric (1:1:½), 25 trimetric].
    #[arg(long, value_name = "ANGLE", value_parser = angle, allow_hyphen_values = true)]
    elevation: Option<f64>,
    /// Trimetric: the viewer's azimuth about +y from +z towards +x (degrees) [default: 30].
    #[arg(long, value_name = "ANGLE", value_parser = angle, allow_hyphen_values = true)]
    azimuth: Option<f64>,
    /// Image size in pixels (with --sheet: each panel's size).
    #[arg(long, value_name = "WxH", default_value_t = ImageSize { width: CameraSpec::DEFAULT_SIZE.0, height: CameraSpec::DEFAULT_SIZE.1 })]
    size: ImageSize,
    /// Print JSON instead of CSV.
    #[arg(long)]
    json: bool,
    /// Draw the wireframe (and the points) into this image.
    #[arg(long, value_name = "OUT")]
    draw: Option<String>,
    /// The wireframe for --draw: cube, house, cubes or an OBJ file.
    #[arg(long, value_name = "OBJECT", default_value = "cube")]
    object: String,
    /// With --draw: the nine classical views of the object side by side (ignores the camera
    /// options): one-, two-, three-point perspective / orthographic, cavalier, cabinet /
    /// isometric, dimetric, trimetric.
    #[arg(long, requires = "draw")]
    sheet: bool,
    #[command(flatten)]
    output: OutputOptions,
}

/// Projection kinds on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Kind {
    /// Lines through the eye (shifted with --shift or --plane-normal).
    Perspective,
    /// Parallel rays perpendicular to the image plane.
    Orthographic,
    /// Parallel rays at an angle to the image plane.
    Oblique,
    /// Orthographic, all axes equally foreshortened.
    Isometric,
    /// Orthographic, x and y equally foreshortened.
    Dimetric,
    /// Orthographic, from any azimuth and elevation.
    Trimetric,
}

/// Handedness on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HandArg {
    /// The lecture's right-handed frame.
    Right,
    /// The course scene files' frame.
    Course,
}

/// A point argument, printed as it is written (`x,y,z`), so that a library default can be the
/// clap default.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point(DVec3);

impl fmt::Display for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{}", self.0.x, self.0.y, self.0.z)
    }
}

fn point(s: &str) -> Result<Point, PointError> {
    parse_vec3(s).map(Point)
}

fn parse_vec2(s: &str) -> Result<DVec2, String> {
    let bad = || format!("invalid shift '{s}': expected two finite numbers X,Y, like 0,0.25");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let p = |t: &str| t.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    Ok(DVec2::new(p(x).ok_or_else(bad)?, p(y).ok_or_else(bad)?))
}

impl Args {
    fn camera(&self) -> anyhow::Result<Camera> {
        let handedness = match self.handedness {
            HandArg::Right => Handedness::Right,
            HandArg::Course => Handedness::Course,
        };
        let axis: Axis = self.axis.into();
        let extent = Extent {
            axis,
            size: self.view_size,
        };
        let axonometric = match self.kind {
            Kind::Isometric => Some(Axonometric::isometric()),
            Kind::Dimetric => Some(Axonometric::dimetric(
                self.elevation
                    .unwrap_or(Axonometric::DIMETRIC_ELEVATION_DEG),
            )?),
            Kind::Trimetric => Some(Axonometric::trimetric(
                self.azimuth.unwrap_or(Axonometric::TRIMETRIC_AZIMUTH_DEG),
                self.elevation
                    .unwrap_or(Axonometric::TRIMETRIC_ELEVATION_DEG),
            )?),
            _ => None,
        };
        let view = match (axonometric, self.at, self.dir) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                bail!(
                    "--kind {:?} fixes the view direction: drop --at/--dir",
                    self.kind
                )
            }
            (Some(a), None, None) => View::Dir(a.view_dir()),
            (None, Some(at), _) => View::At(at),
            (None, None, Some(d)) => View::Dir(d),
            (None, None, None) => View::Dir(handedness.default_view_dir()),
        };
        let perspective = self.kind == Kind::Perspective;
        if !perspective && (self.shift.is_some() || self.plane_normal.is_some()) {
            bail!("--shift and --plane-normal apply to --kind perspective only");
        }
        let projection = match self.kind {
            Kind::Perspective => {
                let fov = match (self.fov, self.half_angle, self.focal) {
                    (_, _, Some(focal_mm)) => FieldOfView::Lens {
                        focal_mm,
                        sensor_mm: self.sensor.size_mm(),
                    },
                    (_, Some(ha), _) => FieldOfView::HalfVerticalDeg(ha),
                    (fov, None, None) => FieldOfView::FullDeg {
                        axis,
                        deg: fov.unwrap_or(FieldOfView::DEFAULT_FULL_DEG),
                    },
                };
                Projection::Perspective {
                    fov,
                    shift: self.shift.unwrap_or(DVec2::ZERO),
                    plane_normal: self.plane_normal,
                }
            }
            Kind::Oblique => Projection::Oblique {
                extent,
                angle_deg: self.angle,
                depth_scale: self.depth_scale,
            },
            _ => Projection::Orthographic { extent },
        };
        let ImageSize { width, height } = self.size;
        Ok(Camera::new(&CameraSpec {
            eye: self.eye.0,
            view,
            up: self.up.0,
            handedness,
            projection,
            width,
            height,
        })?)
    }

    fn read_points(&self) -> anyhow::Result<Vec<DVec3>> {
        let mut points = self.points.clone();
        let source = match &self.input {
            Some(s) => Some(s.as_str()),
            None if points.is_empty() && self.draw.is_none() => Some("-"),
            None => None,
        };
        if let Some(src) = source {
            let (text, name) = if src == "-" {
                let mut t = String::new();
                std::io::stdin()
                    .read_to_string(&mut t)
                    .context("cannot read points from standard input")?;
                (t, "<stdin>".to_string())
            } else {
                let t = std::fs::read_to_string(src)
                    .with_context(|| format!("{src}: cannot read points"))?;
                (t, src.to_string())
            };
            points.extend(parse_points(&text, &name)?);
        }
        Ok(points)
    }
}

/// One point's line of output.
#[derive(Debug, Serialize)]
struct Row {
    point: [f64; 3],
    u: Option<f64>,
    v: Option<f64>,
    column: Option<f64>,
    row: Option<f64>,
    depth: f64,
    in_front: bool,
    inside: bool,
}

impl Row {
    fn new(p: DVec3, q: &Projected) -> Row {
        Row {
            point: p.to_array(),
            u: q.plane.map(|s| s.x),
            v: q.plane.map(|s| s.y),
            column: q.pixel.map(|s| s.x),
            row: q.pixel.map(|s| s.y),
            depth: q.depth,
            in_front: q.in_front,
            inside: q.inside,
        }
    }
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let points = args.read_points()?;
    if let Some(out) = &args.draw {
        let wire = Wireframe::resolve(&args.object)?;
        let img = if args.sheet {
            let ImageSize { width, height } = args.size;
            sheet(&wire, &points, width, height)?
        } else {
            let cam = args.camera()?;
            let mut canvas = Canvas::new(cam.width(), cam.height());
            canvas.draw(&cam, &wire, &points, (0, 0));
            canvas.to_image()
        };
        args.output.write(&DynamicImage::ImageRgb8(img), out)?;
        if args.input.is_none() && args.points.is_empty() {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let cam = args.camera()?;
    let rows: Vec<Row> = points
        .iter()
        .map(|&p| Row::new(p, &cam.project(p)))
        .collect();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(&mut out, &rows)?;
    } else {
        writeln!(out, "x,y,z,u,v,column,row,depth,in_front,inside")?;
        let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
        for r in &rows {
            writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{}",
                num(r.point[0]),
                num(r.point[1]),
                num(r.point[2]),
                opt(r.u),
                opt(r.v),
                opt(r.column),
                opt(r.row),
                num(r.depth),
                r.in_front,
                r.inside
            )?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Shortest round-tripping decimal, in exponent form outside [1e-5, 1e16) so huge and tiny
/// values stay readable (`1e300`, not 301 digits).
fn num(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}
