//! The readers end to end on small hand-written scenes: each tolerance, each command, each error
//! with its line and column, and random input that must never panic.

use glam::DVec3;
use proptest::prelude::*;

use super::*;
use crate::trace::scene::{CameraSpec, FilmSize, Light, Material, Scene, Sphere, Triangle};

fn read(text: &str) -> Parsed {
    parse_str(text, "t.scn", Options::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn error(text: &str) -> String {
    parse_str(text, "t.scn", Options::default())
        .map(|p| p.scene)
        .unwrap_err()
        .to_string()
}

fn strict_error(text: &str) -> String {
    parse_str(text, "t.scn", Options { strict: true })
        .map(|p| p.scene)
        .unwrap_err()
        .to_string()
}

fn warnings(text: &str) -> Vec<String> {
    read(text).warnings.iter().map(|w| w.to_string()).collect()
}

const MATTE: MaterialId = 0;
use crate::trace::scene::MaterialId;

#[test]
fn an_empty_file_is_the_handouts_defaults() {
    for text in ["", "\n\n", "# nothing\r\n", "   \t  "] {
        let parsed = read(text);
        assert_eq!(parsed.scene, Scene::default());
        assert!(parsed.warnings.is_empty());
        assert_eq!(parsed.syntax, Syntax::Classic2017);
    }
    let s = Scene::default();
    assert_eq!(s.camera, CameraSpec::default());
    assert_eq!(
        s.film,
        FilmSize {
            width: 640,
            height: 480
        }
    );
    assert_eq!(s.output, "raytraced.bmp");
    assert_eq!(s.max_depth, 5);
}

/// The handout's sample file, with every line-end convention and none at the end.
#[test]
fn line_ends_and_no_final_newline() {
    let lines = [
        "#Renders as a black sphere lit by an ambient light",
        "#on a white background.",
        "material 1 1 1 1 1 1 0 0 0 5 0 0 0 1",
        "sphere 0 0 2 1",
        "ambient_light .1 .1 .1",
        "background 1 1 1",
    ];
    let lf = read(&lines.join("\n")).scene;
    assert_eq!(lf.spheres.len(), 1);
    assert_eq!(lf.ambient, DVec3::splat(0.1));
    assert_eq!(lf.background, DVec3::ONE);
    for text in [
        lines.join("\r\n"),
        lines.join("\r\n") + "\r\n",
        lines.join("\r"),
        format!(
            "{}\r\n{}\n{}\r\n",
            lines[..2].join("\n"),
            lines[2..5].join("\r\n"),
            lines[5]
        ),
    ] {
        assert_eq!(read(&text).scene, lf, "{text:?}");
    }
}

#[test]
fn comments_after_arguments_and_runs_of_blanks() {
    let s = read(
        "background .6 .8 1  #Sky blue\n\
         sphere 0 3.27 -0.224 1.12 #0 3.27 -0.224 1.1\n\
         max_vertices 3\n\
         vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
         triangle 0  1  2  \n\
         \t camera 0 0 0\t0 0 1  0 1 0  35   ",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let s = s.scene;
    assert_eq!(s.background, DVec3::new(0.6, 0.8, 1.0));
    assert_eq!(s.spheres[0].radius, 1.12);
    assert_eq!(s.triangles[0].vertices, [0, 1, 2]);
    assert_eq!(s.camera.half_angle_deg, 35.0);
}

#[test]
fn number_forms() {
    let s = read("vertex .75 -0 -.3\nvertex 1e-06 1.67002e-005 -1.5E+2\nvertex 3. +4 0.0").scene;
    assert_eq!(s.vertices[0], DVec3::new(0.75, -0.0, -0.3));
    assert_eq!(s.vertices[1], DVec3::new(1e-6, 1.67002e-5, -150.0));
    assert_eq!(s.vertices[2], DVec3::new(3.0, 4.0, 0.0));
}

#[test]
fn windows_output_paths_are_kept_verbatim() {
    let s = read("output_image C:\\raytracer\\spheres1.bmp\r\n").scene;
    assert_eq!(s.output, r"C:\raytracer\spheres1.bmp");
    assert_eq!(s.output_path(), std::path::PathBuf::from("spheres1.bmp"));
}

#[test]
fn every_2017_command() {
    let text = "\
camera 1 2 3  0 0 -1  0 1 0  30
film_resolution 320 200
output_image out.png
max_vertices 4
max_normals 2
vertex 0 0 0
vertex 1 0 0
vertex 0 1 0
vertex 0 0 1
normal 0 0 1
normal 0 1 0
triangle 0 1 2
material .1 .2 .3 .4 .5 .6 .7 .8 .9 10 .11 .12 .13 1.5
normal_triangle 1 2 3 0 1 0
sphere 0 0 5 2
background .5 .5 .5
directional_light 1 1 1 0 -1 0
point_light 10 10 10 0 5 0
spot_light 1 2 3 4 5 6 0 -1 0 10 20
ambient_light .25 .25 .25
max_depth 2
";
    let parsed = read(text);
    assert!(parsed.warnings.is_empty(), "{:?}", parsed.warnings);
    let glass = Material {
        ambient: DVec3::new(0.1, 0.2, 0.3),
        diffuse: DVec3::new(0.4, 0.5, 0.6),
        specular: DVec3::new(0.7, 0.8, 0.9),
        phong_exponent: 10.0,
        transmissive: DVec3::new(0.11, 0.12, 0.13),
        ior: 1.5,
    };
    let want = Scene {
        camera: CameraSpec {
            eye: DVec3::new(1.0, 2.0, 3.0),
            view_dir: DVec3::NEG_Z,
            up: DVec3::Y,
            half_angle_deg: 30.0,
        },
        film: FilmSize {
            width: 320,
            height: 200,
        },
        output: "out.png".into(),
        materials: vec![Material::default(), glass],
        spheres: vec![Sphere {
            center: DVec3::new(0.0, 0.0, 5.0),
            radius: 2.0,
            material: 1,
        }],
        vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        normals: vec![DVec3::Z, DVec3::Y],
        triangles: vec![
            Triangle {
                vertices: [0, 1, 2],
                normals: None,
                material: MATTE,
            },
            Triangle {
                vertices: [1, 2, 3],
                normals: Some([0, 1, 0]),
                material: 1,
            },
        ],
        lights: vec![
            Light::Directional {
                color: DVec3::ONE,
                direction: DVec3::NEG_Y,
            },
            Light::Point {
                color: DVec3::splat(10.0),
                position: DVec3::new(0.0, 5.0, 0.0),
            },
            Light::Spot {
                color: DVec3::new(1.0, 2.0, 3.0),
                position: DVec3::new(4.0, 5.0, 6.0),
                direction: DVec3::NEG_Y,
                inner_deg: 10.0,
                outer_deg: 20.0,
            },
        ],
        background: DVec3::splat(0.5),
        ambient: DVec3::splat(0.25),
        max_depth: 2,
    };
    assert_eq!(parsed.scene, want);
    assert_eq!(parsed.syntax, Syntax::Classic2017);
}

#[test]
fn colon_syntax_with_backward_camera_fwd() {
    // spheres1.txt's camera: `camera_fwd: -.77 0 -.64` is the 2017 file's view `.77 0 .64`.
    let text = "#Simple sphere: Scene\n\
        camera_pos: -6 2 -4\ncamera_fwd: -.77 0 -.64\ncamera_up:  0 1 0\ncamera_fov_ha: 35\n\
        output_image: spheres1.png\nimage_resolution: 500 300\n\
        material: 1 0 0 1 0 0 .3 .3 .3 32 .2 .2 .2 1.5\nsphere: -3 1 0 .75\n\
        point_light: 10 10 10 0 5 0\nmax_depth: 5";
    let parsed = read(text);
    assert!(parsed.warnings.is_empty(), "{:?}", parsed.warnings);
    assert_eq!(parsed.syntax, Syntax::Colon);
    let s = parsed.scene;
    assert_eq!(
        s.camera,
        CameraSpec {
            eye: DVec3::new(-6.0, 2.0, -4.0),
            view_dir: DVec3::new(0.77, 0.0, 0.64),
            up: DVec3::Y,
            half_angle_deg: 35.0,
        }
    );
    assert_eq!(
        s.film,
        FilmSize {
            width: 500,
            height: 300
        }
    );
    assert_eq!(s.output, "spheres1.png");
    assert_eq!(s.spheres[0].material, 1);
    // Without camera lines the colon camera is the 2017 default: looking at +z.
    assert_eq!(read("sphere: 0 0 2 1").scene.camera, CameraSpec::default());
    // The 10-argument `camera:` keeps its 2017 meaning (2021 arm-top.txt).
    let arm = read("camera: 20 5 -5 -.95 -.3 .15 0 -1 0 26\nsphere: 0 0 0 1").scene;
    assert_eq!(arm.camera.view_dir, DVec3::new(-0.95, -0.3, 0.15));
    assert_eq!(arm.camera.up, DVec3::NEG_Y);
}

#[test]
fn colon_artefacts_of_the_2021_files() {
    let text = "sphere: 0 0 2 1\ndirectional_light:: 1 1 1 -5 -2 -2\n\
        triangle:ial: 0.0 0.56 0.0 0.0 0.56 0.0 0.5 0.5 0.5 1 0 0 0 1.0\n\
        vnormal_triangle: 3 18 19 34 33 35\nbackground .5 .5 .5";
    let parsed = read(text);
    assert_eq!(parsed.scene.lights.len(), 1);
    assert_eq!(parsed.scene.materials.len(), 1);
    assert_eq!(parsed.scene.background, DVec3::splat(0.5));
    assert_eq!(
        warnings(text),
        [
            "t.scn:2:1: warning: `directional_light::` read as `directional_light:`",
            "t.scn:3:1: warning: unknown command `triangle:ial:`; line skipped",
            "t.scn:4:1: warning: unknown command `vnormal_triangle:` (did you mean `normal_triangle:`?); line skipped",
            "t.scn:5:1: warning: `background` read as `background:`",
        ]
    );
    assert_eq!(
        warnings("sphere: 0 0 2 1\nsphere 0 0 1 1\nsphere 0 0 3 1"),
        ["t.scn:1:1: warning: `sphere:` read as `sphere`"]
    );
}

#[test]
fn material_is_a_state() {
    let s = read(
        "sphere 0 0 0 1\nmaterial 0 0 0 1 0 0 0 0 0 5 0 0 0 1\nsphere 0 0 1 1\nsphere 0 0 2 1\n\
         material 0 0 0 0 1 0 0 0 0 5 0 0 0 1\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\ntriangle 0 1 2",
    )
    .scene;
    let ids: Vec<_> = s.spheres.iter().map(|s| s.material).collect();
    assert_eq!(ids, [0, 1, 1]);
    assert_eq!(s.triangles[0].material, 2);
    assert_eq!(s.materials[2].diffuse, DVec3::Y);
}

#[test]
fn opaque_ior_zero_is_the_default_ior() {
    // plant-h.txt: `material .1 .7 0 .1 .7 0 0 0 0 0 0 0 0 0`.
    let s = read("material .1 .7 0 .1 .7 0 0 0 0 0 0 0 0 0").scene;
    assert_eq!(s.materials[1].ior, 1.0);
    assert_eq!(s.materials[1].phong_exponent, 0.0);
    assert_eq!(
        error("\n material 0 0 0 1 1 1 0 0 0 5 .5 .5 .5 0"),
        "t.scn:2:40: expected an index of refraction > 0, since tr tg tb is not 0 0 0, for ior (of `material ar ag ab dr dg db sr sg sb ns tr tg tb ior`), found `0`"
    );
}

#[test]
fn unknown_commands_warn_with_a_suggestion_or_fail_in_strict_mode() {
    let text = "max_vertices 6\nvertex 0 0 0\nvnormal_triangle 3 18 19 34 33 35\nplane 0 1 0 0\nsphere 0 0 2 1";
    let parsed = read(text);
    assert_eq!(parsed.scene.spheres.len(), 1);
    assert_eq!(
        warnings(text),
        [
            "t.scn:3:1: warning: unknown command `vnormal_triangle` (did you mean `normal_triangle`?); line skipped",
            "t.scn:4:1: warning: unknown command `plane`; line skipped",
        ]
    );
    assert_eq!(
        strict_error(text),
        "t.scn:3:1: expected a command (did you mean `normal_triangle`?), found `vnormal_triangle`"
    );
    // Colon-only words are unknown in a 2017 file.
    assert_eq!(
        warnings("camera_pos 0 0 0\nsphere 0 0 2 1\nsphere 0 0 3 1"),
        ["t.scn:1:1: warning: unknown command `camera_pos`; line skipped"]
    );
}

#[test]
fn extra_arguments_warn_like_sscanf_ignored_them() {
    // remexre/class1.scn: a point_light with 7 numbers.
    let text = "point_light 1 1 1 0 5 0 1";
    assert_eq!(read(text).scene.lights.len(), 1);
    assert_eq!(
        warnings(text),
        [
            "t.scn:1:25: warning: `point_light` takes 6 arguments; ignoring the rest of the line from `1`"
        ]
    );
    assert_eq!(
        strict_error(text),
        "t.scn:1:25: expected the end of the line after the 6 arguments of `point_light`, found `1`"
    );
}

#[test]
fn pool_declarations_are_hints() {
    let text = "vertex 0 0 0\nmax_vertices 2\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nmax_normals 0\nnormal 0 0 1";
    let parsed = read(text);
    assert_eq!(parsed.scene.vertices.len(), 4);
    assert_eq!(parsed.scene.normals.len(), 1);
    assert_eq!(
        warnings(text),
        [
            "t.scn:1:1: warning: vertex before any `max_vertices` (kept)",
            "t.scn:7:1: warning: more than the 0 normal lines `max_normals` promised (kept)",
        ]
    );
    assert_eq!(
        strict_error("max_vertices 1\nvertex 0 0 0\nvertex 1 0 0"),
        "t.scn:3:1: expected at most 1 vertex lines, as `max_vertices 1` promised, found vertex number 2"
    );
    // A huge promise reserves a bounded amount and changes nothing.
    assert_eq!(
        read("max_vertices 18446744073709551615\nvertex 0 0 0")
            .scene
            .vertices
            .len(),
        1
    );
}

#[test]
fn errors_name_line_column_and_what_was_expected() {
    let cases = [
        (
            "sphere 0 0 2",
            "t.scn:1:13: expected a number for r (argument 4 of `sphere x y z r`), found end of line",
        ),
        (
            "\n\nsphere 0 zero 2 1",
            "t.scn:3:10: expected a number for y (argument 2 of `sphere x y z r`), found `zero`",
        ),
        (
            "sphere 0 0 2 -1",
            "t.scn:1:14: expected a radius > 0 for r (argument 4 of `sphere x y z r`), found `-1`",
        ),
        (
            "sphere 0 0 2 inf",
            "t.scn:1:14: expected a finite number for r (argument 4 of `sphere x y z r`), found `inf`",
        ),
        (
            "background 1 nan 1",
            "t.scn:1:14: expected a finite number for g (argument 2 of `background r g b`), found `nan`",
        ),
        (
            "vertex 0 0 1e999",
            "t.scn:1:12: expected a finite number for z (argument 3 of `vertex x y z`), found `1e999`",
        ),
        (
            "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\ntriangle 0 1 3",
            "t.scn:4:14: expected a vertex index from 0 to 2 (3 defined so far) for v3 (argument 3 of `triangle v1 v2 v3`), found `3`",
        ),
        (
            "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\ntriangle 0 -1 2",
            "t.scn:4:12: expected a vertex index from 0 to 2 (3 defined so far) for v2 (argument 2 of `triangle v1 v2 v3`), found `-1`",
        ),
        (
            "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nnormal 0 0 1\nnormal_triangle 0 1 2 0 0 1",
            "t.scn:5:27: expected a normal index from 0 to 0 (1 defined so far) for n3 (argument 6 of `normal_triangle v1 v2 v3 n1 n2 n3`), found `1`",
        ),
        (
            "triangle 0 1 2\nvertex 0 0 0",
            "t.scn:1:10: expected a vertex index (none is defined before this line) for v1 (argument 1 of `triangle v1 v2 v3`), found `0`",
        ),
        (
            "vertex 0 0 0\ntriangle 0 0.0 0",
            "t.scn:2:12: expected a vertex index from 0 to 0 (1 defined so far) for v2 (argument 2 of `triangle v1 v2 v3`), found `0.0`",
        ),
        (
            "film_resolution 640",
            "t.scn:1:20: expected a pixel count for height (argument 2 of `film_resolution width height`), found end of line",
        ),
        (
            "film_resolution 0 480",
            "t.scn:1:17: expected a pixel count from 1 to 4294967295 for width (argument 1 of `film_resolution width height`), found `0`",
        ),
        (
            "film_resolution 640.5 480",
            "t.scn:1:17: expected a pixel count from 1 to 4294967295 for width (argument 1 of `film_resolution width height`), found `640.5`",
        ),
        (
            "max_depth -1",
            "t.scn:1:11: expected a bounce count from 0 to 64 for n (argument 1 of `max_depth n`), found `-1`",
        ),
        (
            "max_depth 65",
            "t.scn:1:11: expected a bounce count from 0 to 64 (each bounce is a ray per pixel, doubling where a material both reflects and refracts) for n (argument 1 of `max_depth n`), found `65`",
        ),
        (
            "output_image",
            "t.scn:1:13: expected a word for filename (argument 1 of `output_image filename`), found end of line",
        ),
        (
            "camera 0 0 0 0 0 0 0 1 0 45",
            "t.scn:1:14: expected a non-zero direction for dx dy dz (of `camera px py pz dx dy dz ux uy uz ha`), found `0 0 0`",
        ),
        (
            "camera 0 0 0 0 0 2 0 0 1 45",
            "t.scn:1:20: expected an up vector not parallel to dx dy dz for ux uy uz (of `camera px py pz dx dy dz ux uy uz ha`), found `0 0 1`",
        ),
        (
            "camera 0 0 0 0 0 1 0 1 0 90",
            "t.scn:1:26: expected an angle strictly between 0 and 90 degrees for ha (argument 10 of `camera px py pz dx dy dz ux uy uz ha`), found `90`",
        ),
        (
            "directional_light 1 1 1 0 0 0",
            "t.scn:1:25: expected a non-zero direction for x y z (of `directional_light r g b x y z`), found `0 0 0`",
        ),
        (
            "spot_light 1 1 1 0 0 0 0 -1 0 30 20",
            "t.scn:1:34: expected an angle from angle1 (30) to 180 degrees for angle2 (argument 11 of `spot_light r g b px py pz dx dy dz angle1 angle2`), found `20`",
        ),
        (
            "material 0 0 0 1 1 1 0 0 0 -5 0 0 0 1",
            "t.scn:1:28: expected an exponent >= 0 for ns (argument 10 of `material ar ag ab dr dg db sr sg sb ns tr tg tb ior`), found `-5`",
        ),
        (
            "sphere: 0 0 2",
            "t.scn:1:14: expected a number for r (argument 4 of `sphere: x y z r`), found end of line",
        ),
        (
            "camera_fwd: 0 0 -1\ncamera_up: 0 0 3\nsphere: 0 0 2 1",
            "t.scn:2:1: expected a camera_up: not parallel to camera_fwd: (colon syntax), found up [0, 0, 3] with fwd [0, 0, -1]",
        ),
    ];
    for (text, want) in cases {
        assert_eq!(error(text), want, "{text:?}");
    }
}

#[test]
fn read_scene_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.scn");
    std::fs::write(
        &path,
        b"# caf\xe9 (Latin-1)\r\nsphere 0 0 2 1\r\nsphere 0 0 2 x",
    )
    .unwrap();
    let err = read_scene(&path, Options::default())
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        format!(
            "{}:3:14: expected a number for r (argument 4 of `sphere x y z r`), found `x`",
            path.display()
        )
    );
    let missing = dir.path().join("missing.scn");
    let err = read_scene(&missing, Options::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with(&format!("{}: cannot read scene: ", missing.display())),
        "{err}"
    );
}

/// Words that make the random lines below reach every command and its checks.
const WORDS: &[&str] = &[
    "camera",
    "camera:",
    "camera_pos:",
    "camera_fwd:",
    "camera_up:",
    "camera_fov_ha:",
    "film_resolution",
    "output_image",
    "max_vertices",
    "max_normals",
    "vertex",
    "vertex:",
    "normal",
    "triangle",
    "normal_triangle",
    "sphere",
    "sphere:",
    "background",
    "material",
    "directional_light",
    "point_light",
    "spot_light",
    "ambient_light",
    "max_depth",
    "0",
    "1",
    "-1",
    "2",
    ".5",
    "1e-06",
    "90",
    "180",
    "inf",
    "nan",
    "#",
    "x",
    "::",
    "4294967296",
];

proptest! {
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        for strict in [false, true] {
            if let Ok(parsed) = parse_str(&text, "r.scn", Options { strict }) {
                prop_assert!(parsed.scene.validate().is_ok());
            }
        }
    }

    #[test]
    fn random_command_lines_never_panic(
        lines in proptest::collection::vec(
            proptest::collection::vec(proptest::sample::select(WORDS), 0..16), 0..24),
        ending in proptest::sample::select(&["\n", "\r\n", "\r", " \t"][..]),
    ) {
        let text = lines.iter().map(|l| l.join(" ")).collect::<Vec<_>>().join(ending);
        for strict in [false, true] {
            match parse_str(&text, "r.scn", Options { strict }) {
                Ok(parsed) => prop_assert!(parsed.scene.validate().is_ok()),
                Err(e) => prop_assert!(e.to_string().starts_with("r.scn:")),
            }
        }
    }
}
