//! Wireframes: vertices and the edges between them, from an OBJ file (its polygons' edges and
//! its `l` lines, via `tobj`) or built in: the unit cube and the lecture's classical test objects
//! (Carlbom & Paciorek's house, a block of cubes).

use std::collections::BTreeSet;
use std::path::Path;

use glam::DVec3;

/// Vertices and edges (pairs of vertex indices, each edge once).
#[derive(Debug, Clone, PartialEq)]
pub struct Wireframe {
    /// Vertex positions.
    pub vertices: Vec<DVec3>,
    /// Edges as vertex index pairs, smaller index first, sorted, no duplicates.
    pub edges: Vec<[usize; 2]>,
}

/// An object that could not be read as a wireframe: an unknown name, or an OBJ file that does
/// not hold one.
#[derive(Debug, thiserror::Error)]
pub enum WireError {
    /// tobj refused the file (it does not report line numbers).
    #[error("{path}: cannot read OBJ: {message}")]
    Obj {
        /// The file.
        path: String,
        /// tobj's reason.
        message: String,
    },
    /// The file holds no edges (no faces with two or more vertices, no lines).
    #[error("{path}: no faces or lines: expected an OBJ with at least one `f` or `l` element")]
    Empty {
        /// The file.
        path: String,
    },
    /// A vertex coordinate is not finite.
    #[error("{path}: vertex {index} is not finite: expected finite coordinates")]
    NonFinite {
        /// The file.
        path: String,
        /// 1-based vertex number in the file's mesh order.
        index: usize,
    },
    /// Neither a built-in name nor (by its `.obj` extension or by existing) a file.
    #[error(
        "unknown object '{name}': expected {} or an OBJ file",
        built_in_names()
    )]
    Unknown {
        /// The name given.
        name: String,
    },
}

/// The built-in names, comma-separated, for messages.
fn built_in_names() -> String {
    let names: Vec<_> = BUILT_IN.iter().map(|(n, _)| *n).collect();
    names.join(", ")
}

/// The built-in objects: name and one-line description.
pub const BUILT_IN: &[(&str, &str)] = &[
    ("cube", "the unit cube centred on the origin"),
    (
        "house",
        "the classical test object: a unit cube with a gable roof (ridge along z, up to y = 1)",
    ),
    (
        "cubes",
        "a 3x3 block of unit cubes on the x-z plane, 2 apart: shows the vanishing points",
    ),
];

impl Wireframe {
    /// The object `spec` names: a built-in name ([`BUILT_IN`]), else an OBJ file (a path ending
    /// in `.obj`, any case, or any existing file).
    pub fn resolve(spec: &str) -> Result<Wireframe, WireError> {
        if let Some(w) = Wireframe::built_in(spec) {
            return Ok(w);
        }
        if spec.to_ascii_lowercase().ends_with(".obj") || Path::new(spec).exists() {
            return Wireframe::from_obj(Path::new(spec));
        }
        Err(WireError::Unknown {
            name: spec.to_string(),
        })
    }

    /// A built-in object by name ([`BUILT_IN`]).
    pub fn built_in(name: &str) -> Option<Wireframe> {
        match name {
            "cube" => Some(cube(DVec3::ZERO)),
            "house" => Some(house()),
            "cubes" => {
                let mut all = Wireframe {
                    vertices: Vec::new(),
                    edges: Vec::new(),
                };
                for i in -1..=1 {
                    for k in -1..=1 {
                        all.append(&cube(DVec3::new(
                            2.0 * f64::from(i),
                            0.0,
                            2.0 * f64::from(k),
                        )));
                    }
                }
                Some(all)
            }
            _ => None,
        }
    }

    /// The edges of an OBJ file: every polygon's sides and every line element, shared edges once.
    pub fn from_obj(path: &Path) -> Result<Wireframe, WireError> {
        let name = path.display().to_string();
        let options = tobj::LoadOptions {
            single_index: false,
            triangulate: false,
            ignore_points: true,
            ignore_lines: false,
        };
        let (models, _materials) = tobj::load_obj(path, &options).map_err(|e| WireError::Obj {
            path: name.clone(),
            message: e.to_string(),
        })?;
        let mut vertices = Vec::new();
        let mut edges = BTreeSet::new();
        for model in &models {
            let mesh = &model.mesh;
            let base = vertices.len();
            for (i, p) in mesh.positions.chunks_exact(3).enumerate() {
                let v = DVec3::new(p[0], p[1], p[2]);
                if !v.is_finite() {
                    return Err(WireError::NonFinite {
                        path: name,
                        index: base + i + 1,
                    });
                }
                vertices.push(v);
            }
            let idx = |k: usize| base + mesh.indices[k] as usize;
            let mut polygon = |start: usize, n: usize| {
                // A line element (n = 2) is one edge; a polygon is closed.
                let sides = if n == 2 { 1 } else { n };
                for s in 0..sides {
                    let (a, b) = (idx(start + s), idx(start + (s + 1) % n));
                    if a != b {
                        edges.insert([a.min(b), a.max(b)]);
                    }
                }
            };
            if mesh.face_arities.is_empty() {
                for start in (0..mesh.indices.len()).step_by(3) {
                    polygon(start, 3);
                }
            } else {
                let mut start = 0;
                for &n in &mesh.face_arities {
                    polygon(start, n as usize);
                    start += n as usize;
                }
            }
        }
        if edges.is_empty() {
            return Err(WireError::Empty { path: name });
        }
        Ok(Wireframe {
            vertices,
            edges: edges.into_iter().collect(),
        })
    }

    /// Add another wireframe's vertices and edges.
    fn append(&mut self, other: &Wireframe) {
        let base = self.vertices.len();
        self.vertices.extend_from_slice(&other.vertices);
        self.edges
            .extend(other.edges.iter().map(|[a, b]| [a + base, b + base]));
    }

    /// Centre and radius of a sphere around every vertex (the bounding box's centre and half
    /// diagonal), for framing views.
    pub fn bounds(&self) -> (DVec3, f64) {
        let lo = self.vertices.iter().fold(DVec3::INFINITY, |m, v| m.min(*v));
        let hi = self
            .vertices
            .iter()
            .fold(DVec3::NEG_INFINITY, |m, v| m.max(*v));
        if self.vertices.is_empty() {
            return (DVec3::ZERO, 1.0);
        }
        let radius = 0.5 * (hi - lo).length();
        (0.5 * (lo + hi), if radius > 0.0 { radius } else { 1.0 })
    }
}

/// A unit cube centred on `c`: 8 vertices, 12 edges.
fn cube(c: DVec3) -> Wireframe {
    let vertices = (0..8)
        .map(|i| c + DVec3::new(corner(i, 1), corner(i, 2), corner(i, 4)))
        .collect();
    // Corners differing in one bit share an edge.
    let edges = (0..8)
        .flat_map(|a| [1, 2, 4].map(move |bit| [a, a ^ bit]))
        .filter(|[a, b]| a < b)
        .collect();
    Wireframe { vertices, edges }
}

fn corner(i: usize, bit: usize) -> f64 {
    if i & bit == 0 { -0.5 } else { 0.5 }
}

/// The cube with a gable roof: the ridge runs along z at y = 1.
fn house() -> Wireframe {
    let mut w = cube(DVec3::ZERO);
    let front = w.vertices.len();
    w.vertices.push(DVec3::new(0.0, 1.0, -0.5));
    w.vertices.push(DVec3::new(0.0, 1.0, 0.5));
    // The top corners (y = +0.5) are indices 2, 3 (z = −0.5) and 6, 7 (z = +0.5).
    w.edges.extend([
        [2, front],
        [3, front],
        [6, front + 1],
        [7, front + 1],
        [front, front + 1],
    ]);
    w.edges.sort_unstable();
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_objects_have_the_right_edges() {
        let c = Wireframe::built_in("cube").unwrap();
        assert_eq!((c.vertices.len(), c.edges.len()), (8, 12));
        for [a, b] in &c.edges {
            assert!(((c.vertices[*a] - c.vertices[*b]).length() - 1.0).abs() < 1e-15);
        }
        let h = Wireframe::built_in("house").unwrap();
        assert_eq!((h.vertices.len(), h.edges.len()), (10, 17));
        let b = Wireframe::built_in("cubes").unwrap();
        assert_eq!((b.vertices.len(), b.edges.len()), (72, 108));
        assert!(Wireframe::built_in("teapot").is_none());
        let (centre, r) = c.bounds();
        assert_eq!(centre, DVec3::ZERO);
        assert!((r - 0.75f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn obj_edges_are_shared_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("quad.obj");
        // Two triangles sharing an edge, a quad, and a line.
        std::fs::write(
            &path,
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\nf 1 3 4\nf 1 2 3 4\nl 4 5\n",
        )
        .unwrap();
        let w = Wireframe::from_obj(&path).unwrap();
        assert_eq!(w.vertices.len(), 5);
        assert_eq!(
            w.edges,
            vec![[0, 1], [0, 2], [0, 3], [1, 2], [2, 3], [3, 4]]
        );
        std::fs::write(&path, "v 0 0 0\n").unwrap();
        assert!(matches!(
            Wireframe::from_obj(&path),
            Err(WireError::Empty { .. })
        ));
        std::fs::write(&path, "v 0 0 0\nf 1 2 7\n").unwrap();
        let err = Wireframe::from_obj(&path).unwrap_err().to_string();
        assert!(err.contains("quad.obj: cannot read OBJ"), "{err}");
    }
}
