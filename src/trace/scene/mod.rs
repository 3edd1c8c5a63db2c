//! The syntax-free scene model: what a scene *is*, not how a file spelled it.
//!
//! Readers (`trace::parse`, later OBJ or other formats) build a [`Scene`]; the renderer reads only
//! this. Values are kept exactly as the file gave them, in `f64` (directions unnormalised, angles in
//! degrees), so nothing is lost before the renderer decides its own precision. Defaults are the
//! handout's (`docs/scene-format.md` §3 "Commands"): [`Scene::default`] is the scene of an empty
//! file.
//!
//! Materials are a state in the file format; here every primitive names its material by index into
//! [`Scene::materials`], so a reader appends a material when the file sets one and tags later
//! primitives with it.

pub mod demo;
pub mod generate;

use std::path::{Path, PathBuf};

use glam::DVec3;

/// A linear RGB triple (a colour, an intensity or a per-channel weight). Unbounded: light colours
/// above 1 are common (`point_light 10 10 10`); only the film clamps.
pub type Rgb = DVec3;

/// The camera as the scene states it (2017 `camera` line, or the colon variant's
/// `camera_pos`/`camera_fwd`/`camera_up`/`camera_fov_ha` after the reader has turned `camera_fwd`
/// into a viewing direction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSpec {
    /// Eye position.
    pub eye: DVec3,
    /// Viewing direction, from the eye into the scene; any non-zero length, not necessarily
    /// orthogonal to `up`.
    pub view_dir: DVec3,
    /// Up hint; re-orthogonalised against `view_dir` by the camera.
    pub up: DVec3,
    /// Half of the vertical field of view, in degrees.
    pub half_angle_deg: f64,
}

impl Default for CameraSpec {
    /// The handout's `0 0 0  0 0 1  0 1 0  45`.
    fn default() -> Self {
        CameraSpec {
            eye: DVec3::ZERO,
            view_dir: DVec3::Z,
            up: DVec3::Y,
            half_angle_deg: 45.0,
        }
    }
}

/// Image size in pixels (`film_resolution w h`; default 640x480).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FilmSize {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Default for FilmSize {
    fn default() -> Self {
        FilmSize {
            width: 640,
            height: 480,
        }
    }
}

/// A `material` line: `ar ag ab dr dg db sr sg sb ns tr tg tb ior`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Ka, the ambient colour (multiplies the ambient light).
    pub ambient: Rgb,
    /// Kd, the diffuse colour.
    pub diffuse: Rgb,
    /// Ks: the highlight colour *and* the weight of the mirror-reflected ray.
    pub specular: Rgb,
    /// ns, the Phong exponent; 0 means no highlight.
    pub phong_exponent: f64,
    /// Kt, the weight of the refracted ray.
    pub transmissive: Rgb,
    /// Index of refraction of the inside.
    pub ior: f64,
}

impl Default for Material {
    /// The handout's `0 0 0 1 1 1 0 0 0 5 0 0 0 1`: matte white.
    fn default() -> Self {
        Material {
            ambient: Rgb::ZERO,
            diffuse: Rgb::ONE,
            specular: Rgb::ZERO,
            phong_exponent: 5.0,
            transmissive: Rgb::ZERO,
            ior: 1.0,
        }
    }
}

impl Material {
    /// Whether the mirror ray carries any weight (Ks ≠ 0).
    pub fn reflects(&self) -> bool {
        self.specular != Rgb::ZERO
    }

    /// Whether the refracted ray carries any weight (Kt ≠ 0).
    pub fn transmits(&self) -> bool {
        self.transmissive != Rgb::ZERO
    }

    /// Whether a Phong highlight exists (Ks ≠ 0 and ns > 0).
    pub fn has_highlight(&self) -> bool {
        self.reflects() && self.phong_exponent > 0.0
    }
}

/// Index into [`Scene::materials`].
pub type MaterialId = u32;

/// A `sphere x y z r` line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: DVec3,
    /// Radius (positive).
    pub radius: f64,
    /// The material current when the sphere was read.
    pub material: MaterialId,
}

/// A `triangle` or `normal_triangle` line: indices into [`Scene::vertices`] and, for
/// `normal_triangle`, into [`Scene::normals`] (each normal paired with the vertex in the same slot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Triangle {
    /// Vertex indices (0-based, in file order).
    pub vertices: [u32; 3],
    /// Per-vertex normal indices, interpolated barycentrically; `None` for a flat triangle.
    pub normals: Option<[u32; 3]>,
    /// The material current when the triangle was read.
    pub material: MaterialId,
}

/// A light source. Intensities are colours, unbounded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// `directional_light r g b x y z`: shines *along* `direction`, no falloff.
    Directional {
        /// Intensity.
        color: Rgb,
        /// Direction the light travels (toward the scene); any non-zero length.
        direction: DVec3,
    },
    /// `point_light r g b x y z`: falls off as 1/d².
    Point {
        /// Intensity.
        color: Rgb,
        /// Position.
        position: DVec3,
    },
    /// `spot_light r g b px py pz dx dy dz angle1 angle2`: a point light inside `angle1` of its
    /// axis, dark beyond `angle2`, linear in cos θ between.
    Spot {
        /// Intensity.
        color: Rgb,
        /// Position.
        position: DVec3,
        /// Axis the light points along; any non-zero length.
        direction: DVec3,
        /// Half-angle (degrees) of the fully lit cone.
        inner_deg: f64,
        /// Half-angle (degrees) beyond which the light contributes nothing.
        outer_deg: f64,
    },
}

impl Light {
    /// The light's colour (intensity).
    pub fn color(&self) -> Rgb {
        match *self {
            Light::Directional { color, .. }
            | Light::Point { color, .. }
            | Light::Spot { color, .. } => color,
        }
    }
}

/// The handout's default `output_image`.
pub const DEFAULT_OUTPUT: &str = "raytraced.bmp";

/// The handout's default `max_depth`.
pub const DEFAULT_MAX_DEPTH: u32 = 5;

/// The deepest `max_depth` a scene may ask for. Why a cap: each bounce is a level of the
/// integrator's recursion (a few KB of stack each), a chain of mirrors costs a ray per pixel per
/// bounce, and where a material both reflects and refracts the rays double per level, so a
/// `max_depth 1000000` between two facing mirrors would run for hours and overflow the stack
/// first. No course scene goes past 10; 64 bounces of a perfect mirror pair are 64 rays a pixel.
pub const MAX_DEPTH_LIMIT: u32 = 64;
const _: () = assert!(MAX_DEPTH_LIMIT == 64, "the messages say 64");

/// A whole scene: camera, film, geometry, materials, lights and global settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The camera.
    pub camera: CameraSpec,
    /// Image size.
    pub film: FilmSize,
    /// The `output_image` token, verbatim (see [`Scene::output_path`]).
    pub output: String,
    /// Every material read, in order; primitives refer to them by index.
    pub materials: Vec<Material>,
    /// Spheres.
    pub spheres: Vec<Sphere>,
    /// The vertex pool, 0-based.
    pub vertices: Vec<DVec3>,
    /// The normal pool, 0-based (not necessarily unit length).
    pub normals: Vec<DVec3>,
    /// Triangles over the pools.
    pub triangles: Vec<Triangle>,
    /// Lights, in file order.
    pub lights: Vec<Light>,
    /// Colour of any ray that hits nothing (default black).
    pub background: Rgb,
    /// The global ambient light Ia (default black).
    pub ambient: Rgb,
    /// Number of bounces: secondary rays are spawned while depth < max_depth, the primary ray
    /// being depth 0 (default 5, at most [`MAX_DEPTH_LIMIT`]).
    pub max_depth: u32,
}

impl Default for Scene {
    /// The scene of an empty file: the handout's defaults, no geometry, no lights, and the default
    /// material present as material 0 (what a primitive before any `material` line uses).
    fn default() -> Self {
        Scene {
            camera: CameraSpec::default(),
            film: FilmSize::default(),
            output: DEFAULT_OUTPUT.to_string(),
            materials: vec![Material::default()],
            spheres: Vec::new(),
            vertices: Vec::new(),
            normals: Vec::new(),
            triangles: Vec::new(),
            lights: Vec::new(),
            background: Rgb::ZERO,
            ambient: Rgb::ZERO,
            max_depth: DEFAULT_MAX_DEPTH,
        }
    }
}

/// A scene that cannot be rendered as given (for scenes built in code; the readers report the same
/// problems with file positions before a `Scene` exists).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// A primitive names a material that does not exist.
    #[error("{what} uses material {index}, but the scene has {count} materials")]
    MaterialOutOfRange {
        /// Which primitive, e.g. "sphere 3".
        what: String,
        /// The bad index.
        index: u32,
        /// How many materials exist.
        count: usize,
    },
    /// A triangle names a vertex or normal beyond its pool.
    #[error("triangle {triangle} uses {pool} {index}, but the scene has {count}")]
    IndexOutOfRange {
        /// The triangle's position in [`Scene::triangles`].
        triangle: usize,
        /// "vertex" or "normal".
        pool: &'static str,
        /// The bad index.
        index: u32,
        /// The pool size.
        count: usize,
    },
    /// A number that must be finite (or positive) is not.
    #[error("{what} must be {expected}, got {value}")]
    BadValue {
        /// What the number is, e.g. "sphere 2 radius".
        what: String,
        /// What was expected, e.g. "positive and finite".
        expected: &'static str,
        /// The value found.
        value: f64,
    },
    /// The film has no pixels.
    #[error("film resolution must be at least 1x1, got {width}x{height}")]
    EmptyFilm {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
}

impl Scene {
    /// Append `material` and return its id, for readers tracking the "current material" state.
    pub fn add_material(&mut self, material: Material) -> MaterialId {
        self.materials.push(material);
        (self.materials.len() - 1) as MaterialId
    }

    /// Where the image goes when the command line does not say: the `output_image` token, except
    /// that a Windows absolute path (`C:\raytracer\spheres1.bmp`, as in the 2017 spheres1.scn) or a
    /// backslash path keeps only its file name, since it names a machine that is not this one.
    pub fn output_path(&self) -> PathBuf {
        let token = self.output.as_str();
        let windows_like = token.contains('\\')
            || (token.len() >= 2
                && token.as_bytes()[1] == b':'
                && token.as_bytes()[0].is_ascii_alphabetic());
        if windows_like {
            let name = token.rsplit(['\\', '/']).next().unwrap_or(token);
            return PathBuf::from(name);
        }
        Path::new(token).to_path_buf()
    }

    /// Check what the renderer relies on: indices in range, finite numbers, positive radii, a
    /// non-empty film, non-zero directions.
    pub fn validate(&self) -> Result<(), SceneError> {
        if self.max_depth > MAX_DEPTH_LIMIT {
            return Err(SceneError::BadValue {
                what: "max_depth".into(),
                expected: "at most 64 bounces (MAX_DEPTH_LIMIT)",
                value: f64::from(self.max_depth),
            });
        }
        let film = self.film;
        if film.width == 0 || film.height == 0 {
            return Err(SceneError::EmptyFilm {
                width: film.width,
                height: film.height,
            });
        }
        let cam = &self.camera;
        finite_vec("camera position", cam.eye)?;
        nonzero_vec("camera viewing direction", cam.view_dir)?;
        nonzero_vec("camera up vector", cam.up)?;
        if !(cam.half_angle_deg > 0.0 && cam.half_angle_deg < 90.0) {
            return Err(SceneError::BadValue {
                what: "camera half-angle".into(),
                expected: "between 0 and 90 degrees",
                value: cam.half_angle_deg,
            });
        }
        if cam.view_dir.normalize().cross(cam.up.normalize()).length() < 1e-9 {
            return Err(SceneError::BadValue {
                what: "angle between camera up and viewing direction".into(),
                expected: "non-zero (up must not be parallel to the view)",
                value: 0.0,
            });
        }
        for (i, m) in self.materials.iter().enumerate() {
            for (name, v) in [
                ("ambient", m.ambient),
                ("diffuse", m.diffuse),
                ("specular", m.specular),
                ("transmissive", m.transmissive),
            ] {
                finite_vec(&format!("material {i} {name}"), v)?;
            }
            finite_scalar(&format!("material {i} phong exponent"), m.phong_exponent)?;
            if !(m.ior.is_finite() && m.ior > 0.0) {
                return Err(SceneError::BadValue {
                    what: format!("material {i} index of refraction"),
                    expected: "positive and finite",
                    value: m.ior,
                });
            }
        }
        let materials = self.materials.len();
        let check_material = |what: String, index: u32| {
            if index as usize >= materials {
                Err(SceneError::MaterialOutOfRange {
                    what,
                    index,
                    count: materials,
                })
            } else {
                Ok(())
            }
        };
        for (i, s) in self.spheres.iter().enumerate() {
            finite_vec(&format!("sphere {i} centre"), s.center)?;
            if !(s.radius.is_finite() && s.radius > 0.0) {
                return Err(SceneError::BadValue {
                    what: format!("sphere {i} radius"),
                    expected: "positive and finite",
                    value: s.radius,
                });
            }
            check_material(format!("sphere {i}"), s.material)?;
        }
        for (i, v) in self.vertices.iter().enumerate() {
            finite_vec(&format!("vertex {i}"), *v)?;
        }
        for (i, n) in self.normals.iter().enumerate() {
            finite_vec(&format!("normal {i}"), *n)?;
        }
        for (i, t) in self.triangles.iter().enumerate() {
            check_indices(i, "vertex", t.vertices, self.vertices.len())?;
            if let Some(n) = t.normals {
                check_indices(i, "normal", n, self.normals.len())?;
            }
            check_material(format!("triangle {i}"), t.material)?;
        }
        for (i, light) in self.lights.iter().enumerate() {
            finite_vec(&format!("light {i} colour"), light.color())?;
            match *light {
                Light::Directional { direction, .. } => {
                    nonzero_vec(&format!("light {i} direction"), direction)?
                }
                Light::Point { position, .. } => {
                    finite_vec(&format!("light {i} position"), position)?
                }
                Light::Spot {
                    position,
                    direction,
                    inner_deg,
                    outer_deg,
                    ..
                } => {
                    finite_vec(&format!("light {i} position"), position)?;
                    nonzero_vec(&format!("light {i} direction"), direction)?;
                    finite_scalar(&format!("light {i} angle1"), inner_deg)?;
                    finite_scalar(&format!("light {i} angle2"), outer_deg)?;
                }
            }
        }
        finite_vec("background", self.background)?;
        finite_vec("ambient light", self.ambient)?;
        Ok(())
    }
}

fn finite_scalar(what: &str, value: f64) -> Result<(), SceneError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SceneError::BadValue {
            what: what.into(),
            expected: "finite",
            value,
        })
    }
}

fn finite_vec(what: &str, v: DVec3) -> Result<(), SceneError> {
    for c in v.to_array() {
        finite_scalar(what, c)?;
    }
    Ok(())
}

fn nonzero_vec(what: &str, v: DVec3) -> Result<(), SceneError> {
    finite_vec(what, v)?;
    if v == DVec3::ZERO {
        return Err(SceneError::BadValue {
            what: format!("length of {what}"),
            expected: "non-zero",
            value: 0.0,
        });
    }
    Ok(())
}

fn check_indices(
    triangle: usize,
    pool: &'static str,
    indices: [u32; 3],
    count: usize,
) -> Result<(), SceneError> {
    match indices.into_iter().find(|&i| i as usize >= count) {
        Some(index) => Err(SceneError::IndexOutOfRange {
            triangle,
            pool,
            index,
            count,
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_handouts() {
        let s = Scene::default();
        assert_eq!(s.camera.half_angle_deg, 45.0);
        assert_eq!(s.camera.view_dir, DVec3::new(0.0, 0.0, 1.0));
        assert_eq!((s.film.width, s.film.height), (640, 480));
        assert_eq!(s.output, "raytraced.bmp");
        assert_eq!(s.max_depth, 5);
        assert_eq!(s.materials, vec![Material::default()]);
        assert_eq!(s.materials[0].diffuse, Rgb::ONE);
        assert_eq!(s.materials[0].phong_exponent, 5.0);
        assert!(!s.materials[0].has_highlight());
        assert!(s.validate().is_ok());
    }

    #[test]
    fn windows_output_paths_keep_the_file_name() {
        let mut s = Scene {
            output: r"C:\raytracer\spheres1.bmp".into(),
            ..Scene::default()
        };
        assert_eq!(s.output_path(), PathBuf::from("spheres1.bmp"));
        s.output = "out/dir/a.png".into();
        assert_eq!(s.output_path(), PathBuf::from("out/dir/a.png"));
    }

    #[test]
    fn validation_names_the_problem() {
        let mut s = Scene::default();
        s.spheres.push(Sphere {
            center: DVec3::ZERO,
            radius: -1.0,
            material: 0,
        });
        let err = s.validate().unwrap_err().to_string();
        assert_eq!(err, "sphere 0 radius must be positive and finite, got -1");
        s.spheres[0].radius = 1.0;
        s.spheres[0].material = 3;
        assert!(s.validate().unwrap_err().to_string().contains("material 3"));
        s.spheres.clear();
        s.vertices.push(DVec3::ZERO);
        s.triangles.push(Triangle {
            vertices: [0, 0, 1],
            normals: None,
            material: 0,
        });
        assert_eq!(
            s.validate().unwrap_err().to_string(),
            "triangle 0 uses vertex 1, but the scene has 1"
        );
    }
}
