//! `toolkit fov` and `toolkit project` through the binary: the lecture's focal-length table,
//! points through the course camera, CSV/JSON output, drawings, and clear errors.

use crate::util::{Dir, open, stderr_of, toolkit};

fn stdout(args: &[&str]) -> String {
    let dir = Dir::new();
    let out = toolkit(&dir).args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", stderr_of(&out));
    String::from_utf8(out.stdout).unwrap()
}

/// Running `args` exits 2 with `want` in the error message.
fn assert_fails(dir: &Dir, args: &[&str], want: &str) {
    let out = toolkit(dir).args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = stderr_of(&out);
    assert!(err.contains(want), "{args:?}: {err}");
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout(args)).unwrap()
}

/// The lecture's table for 35 mm film: 18 mm → 67°, 28 mm → 46°, 50 mm → 27°, 100 mm → 14°.
#[test]
fn fov_reproduces_the_lecture_table() {
    for (focal, want) in [
        ("18mm", 67.0),
        ("28mm", 46.0),
        ("50mm", 27.0),
        ("100mm", 14.0),
    ] {
        let v = json(&["fov", "--focal", focal, "--json"]);
        let got = v["fov_deg"]["vertical"].as_f64().unwrap();
        assert_eq!(got.round(), want, "{focal}: {got}");
    }
    let text = stdout(&["fov", "--focal", "50mm"]);
    assert!(text.contains("vertical    26.9915°"), "{text}");
    // 36 mm across 2·atan(18/50) = 39.5978°, diagonal 2·atan(21.6333/50) = 46.7930°.
    assert!(
        text.contains("horizontal  39.5978°") && text.contains("diagonal    46.7930°"),
        "{text}"
    );
}

#[test]
fn fov_angle_gives_the_focal_length_and_equivalents() {
    // 27° vertical on 24 mm: f = 12 / tan(13.5°) = 49.9836 mm.
    let v = json(&["fov", "--angle", "27deg", "--axis", "vertical", "--json"]);
    let f = v["focal_mm"].as_f64().unwrap();
    assert!((f - 12.0 / 13.5f64.to_radians().tan()).abs() < 1e-9, "{f}");
    // In radians and on m43 with a full-frame equivalent.
    let v = json(&[
        "fov",
        "--angle",
        "0.5rad",
        "--sensor",
        "m43",
        "--equivalent",
        "--json",
    ]);
    let f = v["focal_mm"].as_f64().unwrap();
    assert!((f - 6.5 / 0.25f64.tan()).abs() < 1e-9, "{f}");
    let e = v["equivalent"]["focal_mm"].as_f64().unwrap();
    assert!((e / f - 43.266615305567875 / 17.3f64.hypot(13.0)).abs() < 1e-12);
    // --crop-factor 2: an 18 x 12 mm sensor.
    let v = json(&["fov", "--focal", "25mm", "--crop-factor", "2", "--json"]);
    assert_eq!(v["sensor_mm"], serde_json::json!([18.0, 12.0]));
    // 1.8 m at 10 m with 50 mm: 9 mm on the sensor, 1500 of 4000 rows.
    let v = json(&[
        "fov",
        "--focal",
        "5cm",
        "--distance",
        "10m",
        "--size",
        "1.8m",
        "--pixels",
        "6000x4000",
        "--json",
    ]);
    assert!((v["magnification"]["on_sensor_mm"].as_f64().unwrap() - 9.0).abs() < 1e-12);
    assert!((v["magnification"]["pixels"].as_f64().unwrap() - 1500.0).abs() < 1e-9);
}

#[test]
fn fov_errors_are_clear() {
    let dir = Dir::new();
    for (args, want) in [
        (
            &["fov", "--focal", "0mm"][..],
            "focal length 0 mm: expected a finite length greater than 0",
        ),
        (&["fov", "--focal", "-5mm"][..], "focal length -5 mm"),
        (
            &["fov", "--angle", "180deg"][..],
            "expected a full angle strictly between 0° and 180°",
        ),
        (&["fov", "--angle", "0"][..], "field of view 0°"),
        (
            &["fov", "--focal", "5ft"][..],
            "expected a finite number with a unit mm (default), cm, in or m",
        ),
        (
            &["fov", "--focal", "50", "--sensor", "huge"][..],
            "unknown sensor 'huge'",
        ),
        (&["fov"][..], "--focal"),
    ] {
        assert_fails(&dir, args, want);
    }
}

/// The course camera: (1, 0, 2) lands right of centre at column 440 of 640 with ha = 45°.
#[test]
fn project_points_through_the_course_camera_as_csv() {
    let text = stdout(&[
        "project",
        "--handedness",
        "course",
        "--half-angle",
        "45",
        "--size",
        "640x480",
        "--point",
        "1,0,2",
        "--point",
        "0,0,-1",
        "--point",
        "0,0,0",
    ]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,y,z,u,v,column,row,depth,in_front,inside");
    assert_eq!(lines[1], "1,0,2,0.5,0,440,240,2,true,true");
    // Behind the eye and on the eye plane: no image position, never inf or NaN.
    assert_eq!(lines[2], "0,0,-1,,,,,-1,false,false");
    assert_eq!(lines[3], "0,0,0,,,,,0,false,false");
    assert!(!text.contains("inf") && !text.contains("NaN"));
    // Extreme values print in exponent form, and a point almost on the eye plane of a 179.999°
    // camera stays finite.
    let text = stdout(&[
        "project",
        "--fov",
        "179.999",
        "--size",
        "100x100",
        "--point",
        "1,1,-1e-300",
    ]);
    assert_eq!(
        text.lines().nth(1).unwrap(),
        "1,1,-1e-300,9.999999999999999e299,9.999999999999999e299,4.363323130117419e296,-4.363323130117419e296,1e-300,true,false"
    );
}

#[test]
fn project_reads_points_from_stdin_and_files_and_writes_json() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args([
            "project",
            "--kind",
            "orthographic",
            "--view-size",
            "2",
            "--size",
            "100x100",
            "--json",
        ])
        .write_stdin("x,y,z\n0.5,0.5,-3\n# comment\n-1 -1 -10\n")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[0]["column"], 75.0);
    assert_eq!(v[0]["row"], 25.0);
    assert_eq!(v[0]["depth"], 3.0);
    // The corner of the view volume: pixel (0, 100), outside (rows run 0..100).
    assert_eq!(v[1]["column"], 0.0);
    assert_eq!(v[1]["row"], 100.0);
    assert_eq!(v[1]["inside"], false);
    std::fs::write(dir.path("p.csv"), "1,2,3\n4,x,6\n").unwrap();
    let out = toolkit(&dir)
        .args(["project", "--input", "p.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("p.csv:2:3: expected a finite number, found 'x'"),
        "{}",
        stderr_of(&out)
    );
}

/// Oblique: the image moves by depth · scale at the angle; orthographic does not move.
#[test]
fn oblique_shifts_by_depth_times_scale() {
    let args = |kind: &str, z: &str| {
        json(&[
            "project",
            "--kind",
            kind,
            "--depth-scale",
            "0.5",
            "--angle",
            "30",
            "--view-size",
            "2",
            "--size",
            "100x100",
            "--point",
            &format!("0,0,{z}"),
            "--json",
        ])
    };
    for z in ["-1", "-4"] {
        let (o, q) = (args("orthographic", z), args("oblique", z));
        let depth = -z.parse::<f64>().unwrap();
        let du = q[0]["u"].as_f64().unwrap() - o[0]["u"].as_f64().unwrap();
        let dv = q[0]["v"].as_f64().unwrap() - o[0]["v"].as_f64().unwrap();
        assert!((du - 0.5 * depth * 30f64.to_radians().cos()).abs() < 1e-12);
        assert!((dv - 0.5 * depth * 30f64.to_radians().sin()).abs() < 1e-12);
    }
}

#[test]
fn project_errors_are_clear() {
    let dir = Dir::new();
    for (args, want) in [
        (
            &["project", "--dir", "0,1,0", "--point", "1,2,3"][..],
            "is parallel to the view direction",
        ),
        (
            &["project", "--dir", "0,0,0", "--point", "1,2,3"][..],
            "view direction has zero length",
        ),
        (
            &["project", "--up", "0,0,0", "--point", "1,2,3"][..],
            "up has zero length",
        ),
        (
            &["project", "--fov", "180", "--point", "1,2,3"][..],
            "expected a full angle strictly between 0° and 180°",
        ),
        (
            &["project", "--focal", "-1mm", "--point", "1,2,3"][..],
            "expected a finite length greater than 0",
        ),
        (
            &["project", "--point", "1,2"][..],
            "expected three finite numbers x,y,z",
        ),
        (
            &[
                "project",
                "--kind",
                "isometric",
                "--dir",
                "0,0,1",
                "--point",
                "1,2,3",
            ][..],
            "fixes the view direction",
        ),
        (
            &["project", "--draw", "x.png", "--object", "teapot"][..],
            "unknown object 'teapot'",
        ),
    ] {
        assert_fails(&dir, args, want);
    }
    assert!(!dir.path("x.png").exists());
}

#[test]
fn draw_writes_an_antialiased_wireframe_and_a_sheet() {
    let dir = Dir::new();
    std::fs::write(
        dir.path("tri.obj"),
        "v -1 -1 -5\nv 1 -1 -5\nv 0 1 -5\nf 1 2 3\n",
    )
    .unwrap();
    toolkit(&dir)
        .args([
            "project", "--draw", "tri.png", "--object", "tri.obj", "--size", "64x64",
        ])
        .assert()
        .success();
    let img = open(dir.path("tri.png")).to_rgb8();
    assert_eq!(img.dimensions(), (64, 64));
    let greys: std::collections::BTreeSet<u8> = img.pixels().map(|p| p.0[0]).collect();
    // Antialiased: more than black and white.
    assert!(greys.len() > 4, "{greys:?}");
    // The base edge y = −1 at depth 5, fov 60°: v = −1/5, row 32 + 0.2/tan 30° · 32 = 43.09.
    let column_32: Vec<u8> = (0..64).map(|y| img.get_pixel(32, y).0[0]).collect();
    // Pixels 42 and 43 are covered 1.25 − |centre − 43.085| = 0.665 and 0.835 by the 1.5-pixel
    // pen: sRGB-encoded 1 − coverage gives 157 and 113.
    assert_eq!((column_32[42], column_32[43]), (157, 113), "{column_32:?}");
    assert!(
        column_32[32..42]
            .iter()
            .chain(&column_32[44..])
            .all(|&g| g == 255)
    );
    toolkit(&dir)
        .args([
            "project",
            "--draw",
            "sheet.png",
            "--sheet",
            "--object",
            "house",
            "--size",
            "90x60",
        ])
        .assert()
        .success();
    assert_eq!(
        open(dir.path("sheet.png")).to_rgb8().dimensions(),
        (270, 180)
    );
}
