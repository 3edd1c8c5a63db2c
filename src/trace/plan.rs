//! The plan: which effects a scene actually calls for, derived once before rendering so the
//! integrator casts no ray and evaluates no term the scene rules out.
//!
//! * No lights, or a material with Kd = 0 and no highlight: no shadow rays from it.
//! * Ks = 0: no mirror ray; Kt = 0: no refracted ray; neither anywhere: no recursion at all,
//!   whatever `max_depth` says.
//! * Ia = 0 or Ka = 0: no ambient term.
//! * Per light and point (in the integrator): a light behind the surface or outside a spot cone
//!   casts no shadow ray.
//! * One sample per pixel: the centre ray only; antialiasing is an effect only with more.
//!
//! `toolkit trace --explain` prints the plan ([`Plan`]'s `Display`).

use std::fmt;

use crate::trace::camera::sampling::Sampling;
use crate::trace::scene::{Light, Material, Rgb, Scene};
use crate::trace::shade::light::PreparedLight;

/// What one material needs at a hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialPlan {
    /// Ka·Ia, or `None` when zero.
    pub ambient: Option<Rgb>,
    /// Kd, or `None` when zero.
    pub diffuse: Option<Rgb>,
    /// (Ks, ns) when a Phong highlight exists (Ks ≠ 0, ns > 0).
    pub highlight: Option<(Rgb, f64)>,
    /// Whether lights are evaluated at all (lights exist and a diffuse or highlight term does).
    pub lit: bool,
    /// Ks when the mirror ray is cast (Ks ≠ 0 and the scene recurses).
    pub reflect: Option<Rgb>,
    /// (Kt, ior) when the refracted ray is cast (Kt ≠ 0 and the scene recurses).
    pub refract: Option<(Rgb, f64)>,
}

/// The effects a scene calls for.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Lights with their per-render constants, in scene order.
    pub lights: Vec<PreparedLight>,
    /// Per material, indexed like [`Scene::materials`].
    pub materials: Vec<MaterialPlan>,
    /// Recursion depth the integrator may reach: `max_depth` when some used material reflects or
    /// refracts, otherwise 0.
    pub max_depth: u32,
    /// Background colour.
    pub background: Rgb,
    summary: Summary,
}

/// Counts for `--explain`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Summary {
    directional: usize,
    point: usize,
    spot: usize,
    spheres: usize,
    triangles: usize,
    smooth_triangles: usize,
    used_materials: usize,
    reflective: usize,
    transmissive: usize,
    highlighted: usize,
    ambient: bool,
    scene_max_depth: u32,
    width: u32,
    height: u32,
    sampling: Sampling,
}

impl Plan {
    /// Derive the plan of a validated scene.
    pub fn new(scene: &Scene) -> Plan {
        let mut used = vec![false; scene.materials.len()];
        for s in &scene.spheres {
            used[s.material as usize] = true;
        }
        for t in &scene.triangles {
            used[t.material as usize] = true;
        }
        let recursive_material = |m: &Material| m.reflects() || m.transmits();
        let recurses = scene.max_depth > 0
            && scene
                .materials
                .iter()
                .zip(&used)
                .any(|(m, &u)| u && recursive_material(m));
        let has_lights = !scene.lights.is_empty();
        let nonzero = |v: Rgb| (v != Rgb::ZERO).then_some(v);
        let materials = scene
            .materials
            .iter()
            .map(|m| {
                let highlight = m.has_highlight().then_some((m.specular, m.phong_exponent));
                let diffuse = nonzero(m.diffuse);
                MaterialPlan {
                    ambient: nonzero(m.ambient * scene.ambient),
                    diffuse,
                    highlight,
                    lit: has_lights && (diffuse.is_some() || highlight.is_some()),
                    reflect: if recurses { nonzero(m.specular) } else { None },
                    refract: if recurses && m.transmits() {
                        Some((m.transmissive, m.ior))
                    } else {
                        None
                    },
                }
            })
            .collect();
        let mut summary = Summary {
            spheres: scene.spheres.len(),
            triangles: scene.triangles.len(),
            smooth_triangles: scene
                .triangles
                .iter()
                .filter(|t| t.normals.is_some())
                .count(),
            ambient: scene.ambient != Rgb::ZERO,
            scene_max_depth: scene.max_depth,
            width: scene.film.width,
            height: scene.film.height,
            ..Summary::default()
        };
        for light in &scene.lights {
            match light {
                Light::Directional { .. } => summary.directional += 1,
                Light::Point { .. } => summary.point += 1,
                Light::Spot { .. } => summary.spot += 1,
            }
        }
        for (m, _) in scene.materials.iter().zip(&used).filter(|(_, u)| **u) {
            summary.used_materials += 1;
            summary.reflective += m.reflects() as usize;
            summary.transmissive += m.transmits() as usize;
            summary.highlighted += m.has_highlight() as usize;
        }
        Plan {
            lights: scene.lights.iter().map(PreparedLight::new).collect(),
            materials,
            max_depth: if recurses { scene.max_depth } else { 0 },
            background: scene.background,
            summary,
        }
    }

    /// The plan with `sampling` as the pixels' samples (the default is the centre alone).
    pub fn with_sampling(mut self, sampling: Sampling) -> Plan {
        self.summary.sampling = sampling;
        self
    }

    /// Samples per pixel and their seed.
    pub fn sampling(&self) -> Sampling {
        self.summary.sampling
    }

    /// Whether any secondary (mirror or refracted) ray can be cast.
    pub fn recurses(&self) -> bool {
        self.max_depth > 0
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.summary;
        if s.sampling.antialiased() {
            let (cols, rows) = s.sampling.grid();
            writeln!(
                f,
                "film: {}x{}, antialiasing: {} primary rays per pixel, multi-jittered in a {cols}x{rows} grid (seed {}), box-filtered mean in linear light",
                s.width,
                s.height,
                s.sampling.samples(),
                s.sampling.seed()
            )?;
        } else {
            writeln!(
                f,
                "film: {}x{}, one primary ray per pixel centre (no antialiasing)",
                s.width, s.height
            )?;
        }
        writeln!(
            f,
            "geometry: {} spheres, {} triangles ({} with interpolated normals), one BVH",
            s.spheres, s.triangles, s.smooth_triangles
        )?;
        let lights = s.directional + s.point + s.spot;
        if lights == 0 {
            writeln!(
                f,
                "lights: none: no diffuse or highlight terms, no shadow rays"
            )?;
        } else {
            writeln!(
                f,
                "lights: {} directional, {} point (1/d²), {} spot (1/d², linear in cos θ): one hard shadow ray per light facing the surface (none outside a spot cone)",
                s.directional, s.point, s.spot
            )?;
        }
        writeln!(
            f,
            "materials: {} used; {} with a Phong highlight, {} mirror (Ks), {} transmissive (Kt)",
            s.used_materials, s.highlighted, s.reflective, s.transmissive
        )?;
        if s.ambient {
            writeln!(f, "ambient: Ka·Ia added where Ka ≠ 0")?;
        } else {
            writeln!(f, "ambient: off (Ia = 0)")?;
        }
        if self.recurses() {
            writeln!(
                f,
                "recursion: up to {} bounces (primary ray = depth 0); mirror rays only where Ks ≠ 0, refracted rays only where Kt ≠ 0",
                self.max_depth
            )
        } else {
            writeln!(
                f,
                "recursion: none (no used material reflects or transmits{}), max_depth {} unused",
                if s.scene_max_depth == 0 {
                    "; max_depth 0"
                } else {
                    ""
                },
                s.scene_max_depth
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::scene::Sphere;
    use glam::DVec3;

    #[test]
    fn matte_scene_has_no_recursion_and_no_highlights() {
        let mut scene = Scene {
            max_depth: 7,
            ..Scene::default()
        };
        scene.spheres.push(Sphere {
            center: DVec3::Z * 3.0,
            radius: 1.0,
            material: 0,
        });
        // A mirror material nobody uses must not turn recursion on.
        scene.add_material(Material {
            specular: Rgb::ONE,
            ..Material::default()
        });
        let plan = Plan::new(&scene);
        assert_eq!(plan.max_depth, 0);
        assert!(!plan.materials[0].lit, "no lights");
        assert_eq!(plan.materials[0].highlight, None);
        assert_eq!(plan.materials[0].ambient, None);
        assert!(plan.to_string().contains("recursion: none"));
    }

    #[test]
    fn mirror_scene_recurses_and_lights_light() {
        let mut scene = Scene {
            ambient: Rgb::splat(0.1),
            ..Scene::default()
        };
        let m = scene.add_material(Material {
            ambient: Rgb::splat(0.5),
            specular: Rgb::splat(0.3),
            phong_exponent: 20.0,
            ..Material::default()
        });
        scene.spheres.push(Sphere {
            center: DVec3::Z * 3.0,
            radius: 1.0,
            material: m,
        });
        scene.lights.push(Light::Point {
            color: Rgb::ONE,
            position: DVec3::Y,
        });
        let plan = Plan::new(&scene);
        assert_eq!(plan.max_depth, 5);
        let mp = plan.materials[m as usize];
        assert!(mp.lit);
        assert_eq!(mp.reflect, Some(Rgb::splat(0.3)));
        assert_eq!(mp.refract, None);
        assert_eq!(mp.highlight, Some((Rgb::splat(0.3), 20.0)));
        assert_eq!(mp.ambient, Some(Rgb::splat(0.05)));
    }
}
