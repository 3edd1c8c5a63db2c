//! The commands both syntaxes share, with the handout's parameter names (used in every message).

/// What a line asks for, independent of how the syntax spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Command {
    /// `camera px py pz dx dy dz ux uy uz ha` (both syntaxes; `d` is the viewing direction).
    Camera,
    /// `film_resolution w h` (colon alias `image_resolution:`).
    FilmResolution,
    /// `output_image filename` (colon alias `output_file:`).
    OutputImage,
    /// `max_vertices n`.
    MaxVertices,
    /// `max_normals n`.
    MaxNormals,
    /// `vertex x y z`.
    Vertex,
    /// `normal x y z`.
    Normal,
    /// `triangle v1 v2 v3`.
    Triangle,
    /// `normal_triangle v1 v2 v3 n1 n2 n3`.
    NormalTriangle,
    /// `sphere x y z r`.
    Sphere,
    /// `background r g b`.
    Background,
    /// `material ar ag ab dr dg db sr sg sb ns tr tg tb ior`.
    Material,
    /// `directional_light r g b x y z`.
    DirectionalLight,
    /// `point_light r g b x y z`.
    PointLight,
    /// `spot_light r g b px py pz dx dy dz angle1 angle2`.
    SpotLight,
    /// `ambient_light r g b`.
    AmbientLight,
    /// `max_depth n`.
    MaxDepth,
    /// Colon only: `camera_pos: x y z`.
    CameraPos,
    /// Colon only: `camera_fwd: x y z`, pointing *backward* (view = −fwd).
    CameraFwd,
    /// Colon only: `camera_up: x y z`.
    CameraUp,
    /// Colon only: `camera_fov_ha: ha`.
    CameraFovHa,
}

impl Command {
    /// The canonical name, without any colon.
    pub fn name(self) -> &'static str {
        self.spec().0
    }

    /// The parameter names, in order.
    pub fn parameters(self) -> &'static [&'static str] {
        self.spec().1
    }

    fn spec(self) -> (&'static str, &'static [&'static str]) {
        const XYZ: &[&str] = &["x", "y", "z"];
        const RGB: &[&str] = &["r", "g", "b"];
        const N: &[&str] = &["n"];
        const RGB_XYZ: &[&str] = &["r", "g", "b", "x", "y", "z"];
        match self {
            Command::Camera => (
                "camera",
                &["px", "py", "pz", "dx", "dy", "dz", "ux", "uy", "uz", "ha"],
            ),
            Command::FilmResolution => ("film_resolution", &["width", "height"]),
            Command::OutputImage => ("output_image", &["filename"]),
            Command::MaxVertices => ("max_vertices", N),
            Command::MaxNormals => ("max_normals", N),
            Command::Vertex => ("vertex", XYZ),
            Command::Normal => ("normal", XYZ),
            Command::Triangle => ("triangle", &["v1", "v2", "v3"]),
            Command::NormalTriangle => ("normal_triangle", &["v1", "v2", "v3", "n1", "n2", "n3"]),
            Command::Sphere => ("sphere", &["x", "y", "z", "r"]),
            Command::Background => ("background", RGB),
            Command::Material => (
                "material",
                &[
                    "ar", "ag", "ab", "dr", "dg", "db", "sr", "sg", "sb", "ns", "tr", "tg", "tb",
                    "ior",
                ],
            ),
            Command::DirectionalLight => ("directional_light", RGB_XYZ),
            Command::PointLight => ("point_light", RGB_XYZ),
            Command::SpotLight => (
                "spot_light",
                &[
                    "r", "g", "b", "px", "py", "pz", "dx", "dy", "dz", "angle1", "angle2",
                ],
            ),
            Command::AmbientLight => ("ambient_light", RGB),
            Command::MaxDepth => ("max_depth", N),
            Command::CameraPos => ("camera_pos", XYZ),
            Command::CameraFwd => ("camera_fwd", XYZ),
            Command::CameraUp => ("camera_up", XYZ),
            Command::CameraFovHa => ("camera_fov_ha", &["ha"]),
        }
    }
}
