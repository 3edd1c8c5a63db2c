//! From commands to a [`Scene`]: the state a file builds up (current material, vertex and normal
//! pools, the colon syntax's camera parts) and the checks that need it.
//!
//! Every value is checked where it is read, so an error points at its word: indices refer to
//! elements already read (0-based, no forward references), radii are positive, ior too (an opaque
//! material's `ior 0` is stored as 1: no ray refracts through it), `ns` is
//! not negative, half-angles lie strictly between 0 and 90 degrees, spot angles satisfy
//! 0 ≤ angle1 ≤ angle2 ≤ 180, directions are non-zero, and the camera's up vector is not parallel
//! to its view. `max_vertices` and `max_normals` are allocation hints: a pool element before them,
//! or beyond their promise, is kept with a warning (official files over-declare; the handout
//! calls the other cases errors, which strict mode makes them).

use std::sync::Arc;

use glam::DVec3;

use super::args::Args;
use super::command::Command;
use super::diagnostic::{ParseError, Position, WarningKind};
use super::syntax::Syntax;
use crate::trace::scene::{Light, MAX_DEPTH_LIMIT, Material, MaterialId, Scene, Sphere, Triangle};

/// Most elements a `max_vertices` / `max_normals` line reserves room for up front, so a huge
/// promise in a small file costs nothing.
const MAX_RESERVE: u64 = 1 << 20;

/// The declaration state of the vertex or the normal pool.
#[derive(Debug, Default)]
struct Pool {
    /// What `max_vertices` / `max_normals` promised, if it came.
    declared: Option<u64>,
    /// Whether a warning about this pool was given already (one per pool is enough).
    warned: bool,
}

/// A scene under construction.
#[derive(Debug)]
pub(crate) struct Builder {
    scene: Scene,
    /// The material of the next primitive.
    material: MaterialId,
    vertex_pool: Pool,
    normal_pool: Pool,
    /// The last colon-syntax line that set the camera's view or up vector: where an up vector
    /// parallel to the view is reported, once the whole file is read.
    camera_parts: Option<Position>,
    /// The last `film_resolution` line: where an image too large to render is reported.
    film_at: Option<Position>,
    file: Arc<str>,
}

impl Builder {
    /// The scene of an empty file (the handout's defaults).
    pub fn new(file: Arc<str>) -> Self {
        Builder {
            scene: Scene::default(),
            material: 0,
            vertex_pool: Pool::default(),
            normal_pool: Pool::default(),
            camera_parts: None,
            film_at: None,
            file,
        }
    }

    /// Apply one command line; a warning if it was tolerated rather than simply right.
    pub fn apply(
        &mut self,
        command: Command,
        args: &mut Args<'_, '_>,
    ) -> Result<Option<WarningKind>, ParseError> {
        let scene = &mut self.scene;
        match command {
            Command::Camera => {
                let eye = args.vec3()?;
                let view_dir = args.direction()?;
                let up = args.direction()?;
                if view_dir.cross(up) == DVec3::ZERO {
                    return Err(args.reject(7, "an up vector not parallel to dx dy dz"));
                }
                scene.camera.eye = eye;
                scene.camera.view_dir = view_dir;
                scene.camera.up = up;
                scene.camera.half_angle_deg = half_angle(args)?;
            }
            Command::CameraPos => scene.camera.eye = args.vec3()?,
            Command::CameraFwd => {
                // The 2021 files' `camera_fwd` points from the scene to the eye
                // (scene-format.md §6), so the view is its opposite.
                scene.camera.view_dir = -args.direction()?;
                self.camera_parts = Some(args.line_position());
            }
            Command::CameraUp => {
                scene.camera.up = args.direction()?;
                self.camera_parts = Some(args.line_position());
            }
            Command::CameraFovHa => scene.camera.half_angle_deg = half_angle(args)?,
            Command::FilmResolution => {
                let side = |args: &mut Args| args.whole(1, u32::MAX.into(), "a pixel count");
                scene.film.width = side(args)? as u32;
                scene.film.height = side(args)? as u32;
                self.film_at = Some(args.line_position());
            }
            Command::OutputImage => scene.output = args.word()?.to_string(),
            Command::MaxVertices => {
                let n = args.whole(0, u64::MAX, "a count")?;
                self.vertex_pool.declared = Some(n);
                reserve(&mut scene.vertices, n);
            }
            Command::MaxNormals => {
                let n = args.whole(0, u64::MAX, "a count")?;
                self.normal_pool.declared = Some(n);
                reserve(&mut scene.normals, n);
            }
            Command::Vertex => {
                scene.vertices.push(args.vec3()?);
                let n = scene.vertices.len();
                return Ok(self.vertex_pool.check(n, "vertex", "max_vertices"));
            }
            Command::Normal => {
                scene.normals.push(args.vec3()?);
                let n = scene.normals.len();
                return Ok(self.normal_pool.check(n, "normal", "max_normals"));
            }
            Command::Triangle | Command::NormalTriangle => {
                let vertex = |args: &mut Args| args.index(scene.vertices.len(), "vertex");
                let vertices = [vertex(args)?, vertex(args)?, vertex(args)?];
                let normals = if command == Command::NormalTriangle {
                    let normal = |args: &mut Args| args.index(scene.normals.len(), "normal");
                    Some([normal(args)?, normal(args)?, normal(args)?])
                } else {
                    None
                };
                scene.triangles.push(Triangle {
                    vertices,
                    normals,
                    material: self.material,
                });
            }
            Command::Sphere => {
                let center = args.vec3()?;
                let radius = args.real_where(|r| r > 0.0, "a radius > 0")?;
                scene.spheres.push(Sphere {
                    center,
                    radius,
                    material: self.material,
                });
            }
            Command::Background => scene.background = args.vec3()?,
            Command::AmbientLight => scene.ambient = args.vec3()?,
            Command::Material => {
                let mut material = Material {
                    ambient: args.vec3()?,
                    diffuse: args.vec3()?,
                    specular: args.vec3()?,
                    phong_exponent: args.real_where(|ns| ns >= 0.0, "an exponent >= 0")?,
                    transmissive: args.vec3()?,
                    ior: args.real_where(|ior| ior >= 0.0, "an index of refraction >= 0")?,
                };
                if material.ior == 0.0 {
                    // `ior 0` on an opaque material is common (plant-h.txt, 12 student files) and
                    // harmless: no ray ever refracts through it. Store the handout's 1, which
                    // means the same and keeps the model's "ior > 0". A transmissive one is wrong.
                    if material.transmits() {
                        return Err(args.reject(
                            14,
                            "an index of refraction > 0, since tr tg tb is not 0 0 0,",
                        ));
                    }
                    material.ior = Material::default().ior;
                }
                self.material = scene.add_material(material);
            }
            Command::DirectionalLight => scene.lights.push(Light::Directional {
                color: args.vec3()?,
                direction: args.direction()?,
            }),
            Command::PointLight => scene.lights.push(Light::Point {
                color: args.vec3()?,
                position: args.vec3()?,
            }),
            Command::SpotLight => {
                let color = args.vec3()?;
                let position = args.vec3()?;
                let direction = args.direction()?;
                let inner_deg = args.real_where(
                    |a| (0.0..=180.0).contains(&a),
                    "an angle from 0 to 180 degrees",
                )?;
                let outer_deg = args.real_where(
                    |a| (inner_deg..=180.0).contains(&a),
                    &format!("an angle from angle1 ({inner_deg}) to 180 degrees"),
                )?;
                scene.lights.push(Light::Spot {
                    color,
                    position,
                    direction,
                    inner_deg,
                    outer_deg,
                });
            }
            Command::MaxDepth => {
                let depth = args.whole_capped(
                    0,
                    MAX_DEPTH_LIMIT.into(),
                    "a bounce count",
                    "each bounce is a ray per pixel, doubling where a material both reflects \
                     and refracts",
                )?;
                scene.max_depth = depth as u32;
            }
        }
        Ok(None)
    }

    /// Where the film size was set (the last `film_resolution` line), if the file set it.
    pub fn film_at(&self) -> Option<Position> {
        self.film_at.clone()
    }

    /// The finished scene, after the checks that need the whole file.
    pub fn finish(self, syntax: Syntax) -> Result<Scene, ParseError> {
        let camera = &self.scene.camera;
        if let Some(at) = self.camera_parts
            && camera.view_dir.cross(camera.up) == DVec3::ZERO
        {
            let (up, view) = (camera.up, -camera.view_dir);
            return Err(ParseError::Invalid {
                at,
                expected: format!(
                    "a camera_up: not parallel to camera_fwd: ({})",
                    syntax.name()
                ),
                found: format!("up {up} with fwd {view}"),
            });
        }
        // The reader's checks above are the model's; this only guards against a gap between them.
        self.scene.validate().map_err(|source| ParseError::Scene {
            file: self.file.clone(),
            source,
        })?;
        Ok(self.scene)
    }
}

impl Pool {
    /// After the pool grew to `len`: a warning the first time it is undeclared or over its promise.
    fn check(
        &mut self,
        len: usize,
        pool: &'static str,
        declaration: &'static str,
    ) -> Option<WarningKind> {
        let kind = match self.declared {
            None => WarningKind::Undeclared { pool, declaration },
            Some(declared) if len as u64 > declared => WarningKind::OverDeclared {
                pool,
                declaration,
                declared,
            },
            Some(_) => return None,
        };
        (!std::mem::replace(&mut self.warned, true)).then_some(kind)
    }
}

/// The camera's `ha`: half the vertical field of view, strictly between 0 and 90 degrees.
fn half_angle(args: &mut Args<'_, '_>) -> Result<f64, ParseError> {
    args.real_where(
        |ha| ha > 0.0 && ha < 90.0,
        "an angle strictly between 0 and 90 degrees",
    )
}

/// Room for the `n` elements a `max_…` line promised, within reason.
fn reserve(pool: &mut Vec<DVec3>, n: u64) {
    let want = n.min(MAX_RESERVE) as usize;
    pool.reserve(want.saturating_sub(pool.len()));
}
