//! The scene readers on the whole corpus in `../shared/scenes`: every file reads (the malformed
//! student files fail with the error their defect deserves), the counts match the independent
//! counts of `SOURCES.md`, the warnings are exactly the tolerated artefacts, and each 2021 colon
//! file means the same scene as its 2017 original.

use std::path::{Path, PathBuf};

use glam::DVec3;
use toolkit::trace::parse::{Options, Parsed, Syntax, read_scene};
use toolkit::trace::scene::{CameraSpec, FilmSize, Light, Scene};

fn scenes_dir() -> Option<PathBuf> {
    crate::shared_dir().map(|d| d.join("scenes"))
}

/// Every `.scn` and `.txt` scene under `dir`, as paths relative to it, sorted.
fn scene_files(dir: &Path) -> Vec<String> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("scn" | "txt")
            ) {
                let rel = path.strip_prefix(dir).unwrap();
                files.push(rel.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    files.sort();
    files
}

fn read(dir: &Path, file: &str) -> Parsed {
    read_scene(dir.join(file), Options::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Files whose defects are errors: (file, `line:column: message` after the path).
const ERRORS: &[(&str, &str)] = &[
    (
        "guy2017/student/malformed/sovel011__bunny.txt",
        "7484:20: expected a vertex index from 0 to 2502 (2503 defined so far) for v3 (argument 3 of `triangle v1 v2 v3`), found `2503`",
    ),
    (
        "guy2017/student/malformed/sovel011__bunny2.txt",
        "15:25: expected a number for z (argument 6 of `point_light r g b x y z`), found end of line",
    ),
    (
        "guy2017/student/malformed/umn-huhnx025__mine.scn",
        "10:15: expected a radius > 0 for r (argument 4 of `sphere x y z r`), found `0`",
    ),
    // A 54-triangle excerpt of ShadowTest without its vertex and normal pools.
    (
        "guy-colon/student/nileipan77__copy.txt",
        "3:18: expected a vertex index (none is defined before this line) for v1 (argument 1 of `normal_triangle: v1 v2 v3 n1 n2 n3`), found `332`",
    ),
];

/// Every warning the corpus produces: (file, [`line:column: message` after the path]).
const WARNINGS: &[(&str, &[&str])] = &[
    (
        "guy-colon/arm-top.txt",
        &["16:1: warning: `directional_light::` read as `directional_light:`"],
    ),
    (
        "guy-colon/bottle-nolabel.txt",
        &[
            "2366:1: warning: unknown command `triangle:ial:`; line skipped",
            "2408:1: warning: unknown command `vnormal_triangle:` (did you mean `normal_triangle:`?); line skipped",
        ],
    ),
    (
        "guy2017/bottle-nolabel.txt",
        &[
            "2405:1: warning: unknown command `vnormal_triangle` (did you mean `normal_triangle`?); line skipped",
        ],
    ),
    (
        "guy2017/bottle-nolabel_2018.txt",
        &[
            "2406:1: warning: unknown command `vnormal_triangle` (did you mean `normal_triangle`?); line skipped",
        ],
    ),
    (
        "guy2017/student/bridger-herman__plane_test.scn",
        &[
            "6:1: warning: unknown command `plane`; line skipped",
            "10:1: warning: unknown command `plane`; line skipped",
            "14:1: warning: unknown command `plane`; line skipped",
        ],
    ),
    (
        "guy2017/student/debowin__spheres3.scn",
        &["6:1: warning: unknown command `supersampling`; line skipped"],
    ),
    (
        "guy2017/student/debowin__spheres3x.scn",
        &["6:1: warning: unknown command `supersampling`; line skipped"],
    ),
    (
        "guy2017/student/lastingluck__planetest.scn",
        &["4:1: warning: unknown command `plane`; line skipped"],
    ),
    (
        "guy2017/student/lastingluck__rect.scn",
        &["4:1: warning: unknown command `rectangle`; line skipped"],
    ),
    (
        "guy2017/student/malformed/remexre__class1.scn",
        &[
            "15:28: warning: `point_light` takes 6 arguments; ignoring the rest of the line from `1`",
        ],
    ),
    (
        "guy2017/student/malformed/umn-huhnx025__row.scn",
        &[
            "8:1: warning: unknown command `focal_plane`; line skipped",
            "10:1: warning: unknown command `aperture`; line skipped",
            "14:1: warning: unknown command `dof_samples`; line skipped",
            "20:39: warning: `material` takes 14 arguments; ignoring the rest of the line from `0`",
            "23:41: warning: `material` takes 14 arguments; ignoring the rest of the line from `0`",
            "27:39: warning: `material` takes 14 arguments; ignoring the rest of the line from `0`",
            "32:39: warning: `material` takes 14 arguments; ignoring the rest of the line from `0`",
            "36:39: warning: `material` takes 14 arguments; ignoring the rest of the line from `0`",
            "43:1: warning: vertex before any `max_vertices` (kept)",
            "48:45: warning: `material` takes 14 arguments; ignoring the rest of the line from `0`",
        ],
    ),
    (
        "guy2017/student/omegajak__plane.scn",
        &[
            "6:1: warning: unknown command `quad`; line skipped",
            "11:1: warning: unknown command `end_position`; line skipped",
            "15:1: warning: unknown command `rectangular_prism`; line skipped",
            "19:1: warning: unknown command `rectangular_prism`; line skipped",
            "23:1: warning: unknown command `plane`; line skipped",
        ],
    ),
    (
        "guy2017/student/omegajak__triangle.scn",
        &[
            "6:1: warning: unknown command `plane`; line skipped",
            "29:1: warning: more than the 3 vertex lines `max_vertices` promised (kept)",
            "37:1: warning: normal before any `max_normals` (kept)",
        ],
    ),
    (
        "guy2017/student/umn-huhnx025__area_light.scn",
        &["8:1: warning: vertex before any `max_vertices` (kept)"],
    ),
];

#[test]
fn every_scene_file_reads_with_exactly_the_expected_warnings() {
    let Some(dir) = scenes_dir() else { return };
    let files = scene_files(&dir);
    assert!(files.len() >= 110, "only {} scene files", files.len());
    let (mut read_ok, mut warned) = (0, 0);
    for file in &files {
        let prefix = format!("{}:", dir.join(file).display());
        let result = read_scene(dir.join(file), Options::default());
        if let Some((_, want)) = ERRORS.iter().find(|(f, _)| f == file) {
            let err = result.map(|p| p.scene).unwrap_err().to_string();
            assert_eq!(err.strip_prefix(&prefix), Some(*want), "{err}");
            continue;
        }
        let parsed = result.unwrap_or_else(|e| panic!("{e}"));
        parsed.scene.validate().unwrap();
        let got: Vec<String> = parsed
            .warnings
            .iter()
            .map(|w| w.to_string().strip_prefix(&prefix).unwrap().to_string())
            .collect();
        let want: &[&str] = WARNINGS
            .iter()
            .find(|(f, _)| f == file)
            .map_or(&[], |(_, w)| w);
        assert_eq!(got, want, "{file}");
        // The syntax follows the folder.
        let colon = file.starts_with("guy-colon/");
        assert_eq!(parsed.syntax == Syntax::Colon, colon, "{file}");
        read_ok += 1;
        warned += usize::from(!got.is_empty());
    }
    assert_eq!(read_ok + ERRORS.len(), files.len());
    assert_eq!(warned, WARNINGS.len());
}

#[test]
fn strict_mode_refuses_exactly_the_warned_files() {
    let Some(dir) = scenes_dir() else { return };
    for (file, warnings) in WARNINGS {
        let err = read_scene(dir.join(file), Options { strict: true })
            .map(|p| p.scene)
            .unwrap_err()
            .to_string();
        let line = warnings[0].split(':').next().unwrap();
        assert!(err.contains(&format!(":{line}:")), "{file}: {err}");
    }
    for file in [
        "guy2017/spheres1.scn",
        "guy-colon/dragon.txt",
        "guy2017/gear.txt",
    ] {
        read_scene(dir.join(file), Options { strict: true }).unwrap();
    }
}

/// (file, spheres, flat triangles, normal triangles, vertices, normals), from SOURCES.md.
const COUNTS: &[(&str, usize, usize, usize, usize, usize)] = &[
    ("guy2017/ambient_sphere.scn", 1, 0, 0, 0, 0),
    ("guy2017/spheres1.scn", 4, 0, 0, 0, 0),
    ("guy2017/spheres2.scn", 16, 0, 0, 0, 0),
    ("guy2017/spot_sphere.scn", 1, 0, 0, 0, 0),
    ("guy2017/bear.scn", 31, 0, 0, 0, 0),
    ("guy2017/bear_2018.scn", 29, 0, 0, 0, 0),
    ("guy2017/triangle.scn", 0, 1, 0, 3, 0),
    ("guy2017/outdoor.scn", 2, 2, 0, 4, 0),
    ("guy2017/test_reasonable.scn", 4, 2, 0, 961, 0),
    ("guy2017/test.scn", 4, 1800, 0, 961, 0),
    ("guy2017/dragon.scn", 0, 10002, 0, 4914, 0),
    ("guy2017/ShadowTest.txt", 0, 0, 54, 358, 926),
    ("guy2017/arm-reach.txt", 0, 0, 9248, 4732, 4732),
    ("guy2017/arm-top.txt", 0, 0, 9248, 4732, 4732),
    ("guy2017/bottle.txt", 0, 0, 628, 358, 926),
    ("guy2017/bottle-nolabel.txt", 0, 14, 704, 398, 1930),
    ("guy2017/gear.txt", 1, 0, 6676, 3396, 5398),
    ("guy2017/plant-h.txt", 2, 5245, 0, 15733, 0),
    ("guy-colon/file1.txt", 1, 0, 0, 0, 0),
    ("guy-colon/bear.txt", 31, 0, 0, 0, 0),
    ("guy-colon/test_reasonable.txt", 4, 2, 0, 4, 0),
    ("guy-colon/dragon.txt", 0, 10002, 0, 4914, 0),
    ("guy-colon/arm-top.txt", 0, 0, 9248, 4732, 4732),
    ("guy-colon/bottle-nolabel.txt", 0, 14, 704, 398, 1930),
    ("guy-colon/gear.txt", 1, 0, 6676, 3396, 5398),
    ("guy-colon/plant-h.txt", 2, 5245, 0, 15733, 0),
    ("guy-colon/student/mill7079__tie.txt", 44, 12, 0, 14, 0),
];

#[test]
fn counts_match_the_corpus_inventory() {
    let Some(dir) = scenes_dir() else { return };
    for &(file, spheres, flat, smooth, vertices, normals) in COUNTS {
        let s = read(&dir, file).scene;
        let smooth_got = s.triangles.iter().filter(|t| t.normals.is_some()).count();
        let got = (
            s.spheres.len(),
            s.triangles.len() - smooth_got,
            smooth_got,
            s.vertices.len(),
            s.normals.len(),
        );
        assert_eq!(got, (spheres, flat, smooth, vertices, normals), "{file}");
    }
}

/// Facts read off the files by hand.
#[test]
fn hand_checked_scenes() {
    let Some(dir) = scenes_dir() else { return };

    // spheres1.scn: camera, Windows output path, four materials, one point light.
    let s = read(&dir, "guy2017/spheres1.scn").scene;
    assert_eq!(
        s.camera,
        CameraSpec {
            eye: DVec3::new(-6.0, 2.0, -4.0),
            view_dir: DVec3::new(0.77, 0.0, 0.64),
            up: DVec3::Y,
            half_angle_deg: 35.0,
        }
    );
    assert_eq!(s.output, r"C:\raytracer\spheres1.bmp");
    assert_eq!(s.output_path(), PathBuf::from("spheres1.bmp"));
    assert_eq!(s.film, FilmSize::default());
    assert_eq!(s.materials.len(), 5);
    assert_eq!(s.materials[3].transmissive, DVec3::splat(0.9));
    assert_eq!(s.materials[3].ior, 1.1);
    assert_eq!(s.spheres[1].center, DVec3::new(-3.0, 1.0, 0.0));
    assert_eq!(s.spheres[1].material, 2);
    assert_eq!(
        s.lights,
        [Light::Point {
            color: DVec3::splat(10.0),
            position: DVec3::new(0.0, 5.0, 0.0)
        }]
    );
    assert_eq!(s.ambient, DVec3::splat(0.25));
    assert_eq!(s.background, DVec3::splat(0.05));
    assert_eq!(s.max_depth, 5);

    // spot_sphere.scn: defaults everywhere but the spot light and background.
    let s = read(&dir, "guy2017/spot_sphere.scn").scene;
    assert_eq!(s.camera, CameraSpec::default());
    assert_eq!(s.output, "raytraced.bmp");
    assert_eq!(s.materials.len(), 1);
    assert_eq!(
        s.lights,
        [Light::Spot {
            color: DVec3::new(0.0, 0.5, 0.0),
            position: DVec3::new(1.0, 0.0, 1.0),
            direction: DVec3::new(0.0, 1.0, 2.0),
            inner_deg: 45.0,
            outer_deg: 90.0,
        }]
    );

    // test.scn: 1024x768, three lights of three kinds, max_depth 10.
    let s = read(&dir, "guy2017/test.scn").scene;
    assert_eq!(
        s.film,
        FilmSize {
            width: 1024,
            height: 768
        }
    );
    assert_eq!(s.camera.eye, DVec3::new(0.0, 0.0, -20.0));
    assert_eq!(s.camera.half_angle_deg, 30.0);
    assert_eq!(s.output, "foo.bmp");
    assert_eq!(s.lights.len(), 3);
    assert_eq!(s.max_depth, 10);
    assert_eq!(s.ambient, DVec3::ONE);

    // file1.txt (colon HW3): image_resolution and the backward camera_fwd.
    let s = read(&dir, "guy-colon/file1.txt").scene;
    assert_eq!(
        s.film,
        FilmSize {
            width: 500,
            height: 300
        }
    );
    assert_eq!(s.camera.view_dir, DVec3::Z);
    assert_eq!(s.camera.half_angle_deg, 35.0);
    assert_eq!(s.output, "file1-center-sphere.png");

    // dragon.scn: Windows-style exponents read exactly; the 2017 file renders at 640x480.
    let s = read(&dir, "guy2017/dragon.scn").scene;
    assert_eq!(s.vertices[VERTEX_WITH_EXPONENT].z, 1.67002e-5);
    assert_eq!(s.film, FilmSize::default());
    assert_eq!(s.camera.view_dir, DVec3::NEG_Z);
}

/// The index of `vertex  0.0334227  0.060707  1.67002e-005` in dragon.scn (its 97th vertex line).
const VERTEX_WITH_EXPONENT: usize = VERTEX_LINE - 1;
const VERTEX_LINE: usize = 97;

/// The fields in which two scenes differ (the output name aside).
fn differences(a: &Scene, b: &Scene) -> Vec<&'static str> {
    let fields = [
        ("camera", a.camera == b.camera),
        ("film", a.film == b.film),
        ("materials", a.materials == b.materials),
        ("spheres", a.spheres == b.spheres),
        ("vertices", a.vertices == b.vertices),
        ("normals", a.normals == b.normals),
        ("triangles", a.triangles == b.triangles),
        ("lights", a.lights == b.lights),
        ("background", a.background == b.background),
        ("ambient", a.ambient == b.ambient),
        ("max_depth", a.max_depth == b.max_depth),
    ];
    fields
        .into_iter()
        .filter(|&(_, same)| !same)
        .map(|(name, _)| name)
        .collect()
}

/// Each 2021 colon file against the 2017 file it was converted from: the same scene (the output
/// name aside, `.bmp` having become `.png`), with `camera_fwd` negated into the same view, except
/// for the differences the course itself made.
#[test]
fn colon_files_mean_what_their_2017_originals_mean() {
    let Some(dir) = scenes_dir() else { return };
    let pairs: [(&str, &str, &[&str]); 16] = [
        (
            "guy2017/ambient_sphere.scn",
            "guy-colon/ambient_sphere.txt",
            &[],
        ),
        ("guy2017/spheres1.scn", "guy-colon/spheres1.txt", &[]),
        ("guy2017/spheres2.scn", "guy-colon/spheres2.txt", &[]),
        ("guy2017/spot_sphere.scn", "guy-colon/spot_sphere.txt", &[]),
        ("guy2017/triangle.scn", "guy-colon/triangle.txt", &[]),
        ("guy2017/outdoor.scn", "guy-colon/outdoor.txt", &[]),
        ("guy2017/test.scn", "guy-colon/test.txt", &[]),
        ("guy2017/ShadowTest.txt", "guy-colon/ShadowTest.txt", &[]),
        ("guy2017/arm-reach_2018.txt", "guy-colon/arm-reach.txt", &[]),
        ("guy2017/arm-top_2018.txt", "guy-colon/arm-top.txt", &[]),
        ("guy2017/bottle_2018.txt", "guy-colon/bottle.txt", &[]),
        ("guy2017/plant-h.txt", "guy-colon/plant-h.txt", &[]),
        // 2021 renders the dragon at 512x384 (2017: 640x480).
        ("guy2017/dragon.scn", "guy-colon/dragon.txt", &["film"]),
        // 2021 narrows the gear's half-angle from 20 to 12 degrees.
        ("guy2017/gear.txt", "guy-colon/gear.txt", &["camera"]),
        // 2021 revises the bear: camera, 1024x768, and the spheres.
        (
            "guy2017/bear.scn",
            "guy-colon/bear.txt",
            &["camera", "film", "spheres"],
        ),
        // The mangled `triangle:ial:` line loses the green cube's material in the colon copy.
        (
            "guy2017/bottle-nolabel_2018.txt",
            "guy-colon/bottle-nolabel.txt",
            &["materials", "triangles"],
        ),
    ];
    for (old, new, want) in pairs {
        let (a, b) = (read(&dir, old).scene, read(&dir, new).scene);
        assert_eq!(differences(&a, &b), want, "{old} vs {new}");
    }
    let gear = read(&dir, "guy-colon/gear.txt").scene.camera;
    assert_eq!(gear.half_angle_deg, 12.0);
    assert_eq!(gear.view_dir, DVec3::new(-0.26, -0.78, -0.45));
}
