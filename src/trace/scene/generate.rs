//! Generated meshes for the hard cases and the benchmarks: an icosphere (a closed, watertight
//! mesh whose triangles share every edge exactly, by index) of 20·4ⁿ triangles, from 20 up to
//! millions.

use std::collections::HashMap;

use glam::DVec3;

use crate::trace::scene::{MaterialId, Scene, Triangle};

/// An indexed triangle mesh: every shared edge is the same two vertex indices in both faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<DVec3>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside.
    pub faces: Vec<[u32; 3]>,
}

impl Mesh {
    /// The unit icosphere: an icosahedron whose faces are split in four `subdivisions` times,
    /// the new vertices pushed onto the unit sphere (20·4ⁿ triangles, 10·4ⁿ + 2 vertices).
    pub fn icosphere(subdivisions: u32) -> Mesh {
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        let mut vertices: Vec<DVec3> = [
            (-1.0, phi, 0.0),
            (1.0, phi, 0.0),
            (-1.0, -phi, 0.0),
            (1.0, -phi, 0.0),
            (0.0, -1.0, phi),
            (0.0, 1.0, phi),
            (0.0, -1.0, -phi),
            (0.0, 1.0, -phi),
            (phi, 0.0, -1.0),
            (phi, 0.0, 1.0),
            (-phi, 0.0, -1.0),
            (-phi, 0.0, 1.0),
        ]
        .iter()
        .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
        .collect();
        let mut faces: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..subdivisions {
            let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
            let mut mid = |a: u32, b: u32, vertices: &mut Vec<DVec3>| {
                *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    let m = (vertices[a as usize] + vertices[b as usize]).normalize();
                    vertices.push(m);
                    (vertices.len() - 1) as u32
                })
            };
            let mut next = Vec::with_capacity(faces.len() * 4);
            for [a, b, c] in faces {
                let ab = mid(a, b, &mut vertices);
                let bc = mid(b, c, &mut vertices);
                let ca = mid(c, a, &mut vertices);
                next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            faces = next;
        }
        Mesh { vertices, faces }
    }

    /// Append the mesh to `scene`'s pools, scaled by `radius` about `center`.
    pub fn add_to(&self, scene: &mut Scene, center: DVec3, radius: f64, material: MaterialId) {
        let base = scene.vertices.len() as u32;
        scene
            .vertices
            .extend(self.vertices.iter().map(|&v| center + v * radius));
        scene.triangles.extend(self.faces.iter().map(|f| Triangle {
            vertices: f.map(|i| base + i),
            normals: None,
            material,
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icosphere_is_closed_and_outward() {
        let m = Mesh::icosphere(3);
        assert_eq!(m.faces.len(), 20 * 64);
        assert_eq!(m.vertices.len(), 10 * 64 + 2);
        // Closed: every edge is used by exactly two faces, once in each direction.
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for f in &m.faces {
            for k in 0..3 {
                *edges.entry((f[k], f[(k + 1) % 3])).or_default() += 1;
            }
        }
        assert!(
            edges
                .iter()
                .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
        );
        // Outward: the winding's normal points away from the centre.
        for f in &m.faces {
            let [a, b, c] = f.map(|i| m.vertices[i as usize]);
            assert!((b - a).cross(c - a).dot(a + b + c) > 0.0);
        }
    }
}
