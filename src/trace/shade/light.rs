//! What each light delivers to a point: the direction toward it, how far it is (for the shadow
//! ray), and its intensity there: directional lights `I`, point lights `I/d²`, spot lights
//! `I/d² · clamp((cos θ − cos a2)/(cos a1 − cos a2), 0, 1)` (linear in the cosine, which matched
//! the course's spot_sphere reference exactly; `docs/scene-format.md` §5 "Shading model").
//!
//! Lights are prepared once per render ([`PreparedLight`]): directions normalised and cone
//! cosines precomputed.

use glam::DVec3;

use crate::trace::scene::{Light, Rgb};

/// A light with its per-render constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PreparedLight {
    /// Toward the light is `toward` everywhere.
    Directional {
        /// Intensity.
        color: Rgb,
        /// Unit vector toward the light (−direction).
        toward: DVec3,
    },
    /// A point or spot light (a point light is a spot light with no cone).
    Positional {
        /// Intensity.
        color: Rgb,
        /// Position.
        position: DVec3,
        /// Cone: unit axis, cos a1, cos a2; `None` for a point light.
        cone: Option<Cone>,
    },
}

/// A spot light's cone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    /// Unit axis.
    pub axis: DVec3,
    /// cos(angle1): at or above it, full intensity.
    pub cos_inner: f64,
    /// cos(angle2): at or below it, nothing.
    pub cos_outer: f64,
}

/// A light's contribution at a point, before the shadow test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Incidence {
    /// Unit direction from the point toward the light.
    pub toward: DVec3,
    /// The light's position for a shadow ray, or `None` for a directional light (unbounded).
    pub position: Option<DVec3>,
    /// Intensity arriving at the point (non-zero).
    pub intensity: Rgb,
}

impl Cone {
    /// The falloff factor for cos θ, in [0, 1].
    pub fn falloff(&self, cos_theta: f64) -> f64 {
        if cos_theta >= self.cos_inner {
            1.0
        } else if cos_theta <= self.cos_outer {
            0.0
        } else {
            // cos_inner > cos_theta > cos_outer here, so the denominator is positive.
            (cos_theta - self.cos_outer) / (self.cos_inner - self.cos_outer)
        }
    }
}

impl PreparedLight {
    /// Normalise directions and precompute the cone of a scene light.
    pub fn new(light: &Light) -> PreparedLight {
        match *light {
            Light::Directional { color, direction } => PreparedLight::Directional {
                color,
                toward: -direction.normalize(),
            },
            Light::Point { color, position } => PreparedLight::Positional {
                color,
                position,
                cone: None,
            },
            Light::Spot {
                color,
                position,
                direction,
                inner_deg,
                outer_deg,
            } => PreparedLight::Positional {
                color,
                position,
                cone: Some(Cone {
                    axis: direction.normalize(),
                    cos_inner: inner_deg.to_radians().cos(),
                    cos_outer: outer_deg.to_radians().cos(),
                }),
            },
        }
    }

    /// Whether [`PreparedLight::incidence`] is the same at every point (a directional light),
    /// so one answer serves a whole packet of hits.
    pub fn is_uniform(&self) -> bool {
        matches!(self, PreparedLight::Directional { .. })
    }

    /// What the light delivers at `p`, or `None` when it delivers nothing (outside a spot cone,
    /// a black light, or `p` at the light's position): then no shadow ray is needed.
    #[inline(always)]
    pub fn incidence(&self, p: DVec3) -> Option<Incidence> {
        match *self {
            PreparedLight::Directional { color, toward } => {
                (color != Rgb::ZERO).then_some(Incidence {
                    toward,
                    position: None,
                    intensity: color,
                })
            }
            PreparedLight::Positional {
                color,
                position,
                cone,
            } => {
                let d = position - p;
                let dist2 = d.length_squared();
                if dist2 == 0.0 || color == Rgb::ZERO {
                    return None;
                }
                let toward = d / dist2.sqrt();
                let mut scale = 1.0 / dist2;
                if let Some(cone) = cone {
                    let f = cone.falloff(cone.axis.dot(-toward));
                    if f == 0.0 {
                        return None;
                    }
                    scale *= f;
                }
                Some(Incidence {
                    toward,
                    position: Some(position),
                    intensity: color * scale,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directional_light_has_no_falloff() {
        let l = PreparedLight::new(&Light::Directional {
            color: Rgb::new(1.0, 0.5, 0.25),
            direction: DVec3::new(0.0, -2.0, 0.0),
        });
        for p in [DVec3::ZERO, DVec3::splat(1e6)] {
            let i = l.incidence(p).unwrap();
            assert_eq!(i.toward, DVec3::Y);
            assert_eq!(i.intensity, Rgb::new(1.0, 0.5, 0.25));
            assert_eq!(i.position, None);
        }
    }

    #[test]
    fn point_light_falls_off_as_inverse_square() {
        let l = PreparedLight::new(&Light::Point {
            color: Rgb::splat(10.0),
            position: DVec3::new(0.0, 3.0, 4.0),
        });
        // Distance 5 from the origin: 10/25 = 0.4; toward = (0, 0.6, 0.8).
        let i = l.incidence(DVec3::ZERO).unwrap();
        assert_eq!(i.intensity, Rgb::splat(0.4));
        assert!((i.toward - DVec3::new(0.0, 0.6, 0.8)).length() < 1e-15);
        assert_eq!(l.incidence(DVec3::new(0.0, 3.0, 4.0)), None);
    }

    #[test]
    fn spot_light_is_linear_in_cosine_between_its_angles() {
        // At the origin, pointing down −y, 20° and 40°.
        let l = PreparedLight::new(&Light::Spot {
            color: Rgb::ONE,
            position: DVec3::ZERO,
            direction: DVec3::new(0.0, -1.0, 0.0),
            inner_deg: 20.0,
            outer_deg: 40.0,
        });
        let at = |deg: f64| {
            let a = deg.to_radians();
            // A point at distance 2 and angle `deg` from the axis.
            l.incidence(DVec3::new(a.sin(), -a.cos(), 0.0) * 2.0)
                .map(|i| i.intensity.x)
        };
        // Inside angle1: a point light, 1/4.
        assert!((at(10.0).unwrap() - 0.25).abs() < 1e-15);
        // Outside angle2: nothing, so no shadow ray.
        assert_eq!(at(45.0), None);
        // At 30°: (cos30 − cos40)/(cos20 − cos40) = 0.57577… times 1/4.
        let f = (30f64.to_radians().cos() - 40f64.to_radians().cos())
            / (20f64.to_radians().cos() - 40f64.to_radians().cos());
        assert!((f - 0.575_77).abs() < 1e-5);
        assert!((at(30.0).unwrap() - 0.25 * f).abs() < 1e-12);
    }

    #[test]
    fn equal_spot_angles_are_a_hard_edge() {
        let c = Cone {
            axis: DVec3::Z,
            cos_inner: 0.5,
            cos_outer: 0.5,
        };
        assert_eq!(c.falloff(0.6), 1.0);
        assert_eq!(c.falloff(0.5), 1.0);
        assert_eq!(c.falloff(0.4), 0.0);
    }
}
