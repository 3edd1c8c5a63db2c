//! The camera's tests: each projection and ray checked against hand-computed values.

use glam::{DVec2, DVec3};
use proptest::prelude::*;

use super::*;

fn spec(projection: Projection, handedness: Handedness) -> CameraSpec {
    CameraSpec {
        eye: DVec3::new(1.0, 2.0, -3.0),
        view: View::At(DVec3::new(0.5, 1.0, 4.0)),
        up: DVec3::new(0.1, 1.0, 0.0),
        handedness,
        projection,
        width: 64,
        height: 48,
    }
}

/// One camera of every projection kind, in both handednesses.
fn every_kind() -> Vec<Camera> {
    let extent = Extent {
        axis: Axis::Vertical,
        size: 3.0,
    };
    let kinds = [
        Projection::perspective(FieldOfView::HalfVerticalDeg(30.0)),
        Projection::perspective(FieldOfView::Lens {
            focal_mm: 35.0,
            sensor_mm: DVec2::new(36.0, 24.0),
        }),
        Projection::Perspective {
            fov: FieldOfView::FullDeg {
                axis: Axis::Diagonal,
                deg: 80.0,
            },
            shift: DVec2::new(0.1, -0.3),
            plane_normal: Some(DVec3::new(-0.2, 0.3, 1.0)),
        },
        Projection::Orthographic { extent },
        Projection::Oblique {
            extent,
            angle_deg: 30.0,
            depth_scale: 0.5,
        },
    ];
    let mut out = Vec::new();
    for projection in kinds {
        for handedness in [Handedness::Right, Handedness::Course] {
            out.push(Camera::new(&spec(projection, handedness)).unwrap());
        }
    }
    out
}

#[test]
fn course_default_camera_puts_plus_x_on_the_right() {
    let cam = Camera::course(DVec3::ZERO, DVec3::Z, DVec3::Y, 45.0, 640, 480).unwrap();
    // triangle.scn's vertex (1, 0, 2) is drawn right of centre; spheres1's x = −3 on the left.
    let right = cam.project(DVec3::new(1.0, 0.0, 2.0)).pixel.unwrap();
    let left = cam.project(DVec3::new(-3.0, 0.0, 5.0)).pixel.unwrap();
    assert!(right.x > 320.0 && left.x < 320.0, "{right} {left}");
    // +y is up: row numbers grow downwards.
    assert!(cam.project(DVec3::new(0.0, 1.0, 2.0)).pixel.unwrap().y < 240.0);
    // The image centre looks straight along +z.
    assert_eq!(cam.ray(320.0, 240.0).dir, DVec3::Z);
    // (1, 0, 2) at tan(ha) = 1, H/2 = 240: x = 320 + 240·(1/2) = 440, row 240.
    let p = cam.project(DVec3::new(1.0, 0.0, 2.0));
    assert!((p.pixel.unwrap() - DVec2::new(440.0, 240.0)).length() < 1e-12);
}

#[test]
fn course_rays_follow_the_scene_format_formula() {
    let (eye, d, up, ha, w, h) = (
        DVec3::new(0.5, -1.0, 2.0),
        DVec3::new(0.77, 0.0, 0.64),
        DVec3::new(0.0, 1.0, 0.2),
        35.0_f64,
        320_u32,
        200_u32,
    );
    let cam = Camera::course(eye, d, up, ha, w, h).unwrap();
    let f = d.normalize();
    let right = up.cross(f).normalize();
    let up2 = f.cross(right);
    let t = ha.to_radians().tan();
    let (wf, hf) = (f64::from(w), f64::from(h));
    for (i, j) in [(0, 0), (319, 0), (0, 199), (160, 100), (17, 123)] {
        let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
        let sx = (x - wf / 2.0) / (hf / 2.0) * t;
        let sy = (hf / 2.0 - y) / (hf / 2.0) * t;
        let want = (f + right * sx + up2 * sy).normalize();
        let ray = cam.ray(x, y);
        assert_eq!(ray.origin, eye);
        assert!((ray.dir - want).length() < 1e-15, "pixel {i},{j}");
        assert!((ray.dir.length() - 1.0).abs() < 1e-15);
    }
}

#[test]
fn lecture_camera_looking_down_minus_z_has_plus_x_on_the_right() {
    let cam = Camera::new(&CameraSpec {
        eye: DVec3::ZERO,
        view: View::Dir(-DVec3::Z),
        up: DVec3::Y,
        handedness: Handedness::Right,
        projection: Projection::perspective(FieldOfView::HalfVerticalDeg(45.0)),
        width: 100,
        height: 100,
    })
    .unwrap();
    assert!(cam.project(DVec3::new(1.0, 0.0, -2.0)).pixel.unwrap().x > 50.0);
    // Looking along +z instead mirrors the image relative to the course camera.
    let cam = Camera::new(&CameraSpec {
        view: View::Dir(DVec3::Z),
        ..spec(
            Projection::perspective(FieldOfView::HalfVerticalDeg(45.0)),
            Handedness::Right,
        )
    })
    .unwrap();
    let c = cam
        .project(cam.eye() + DVec3::new(1.0, 0.0, 2.0))
        .pixel
        .unwrap();
    assert!(c.x < 32.0);
}

#[test]
fn lecture_orthographic_rays() {
    // s = e + u·u + v·v, direction −w, u = l + (r − l)(i + 0.5)/nx.
    let cam = Camera::new(&CameraSpec {
        eye: DVec3::new(0.0, 0.0, 5.0),
        view: View::Dir(-DVec3::Z),
        up: DVec3::Y,
        handedness: Handedness::Right,
        projection: Projection::Orthographic {
            extent: Extent {
                axis: Axis::Horizontal,
                size: 4.0,
            },
        },
        width: 4,
        height: 2,
    })
    .unwrap();
    let r = cam.ray(0.5, 0.5);
    assert_eq!(r.origin, DVec3::new(-1.5, 0.5, 5.0));
    assert_eq!(r.dir, -DVec3::Z);
    assert_eq!(
        cam.window(),
        Window {
            left: -2.0,
            right: 2.0,
            bottom: -1.0,
            top: 1.0
        }
    );
}

#[test]
fn points_on_pixel_rays_project_to_that_pixel_for_every_kind() {
    for cam in every_kind() {
        for (i, j) in [(0, 0), (63, 47), (10, 30), (40, 5)] {
            let px = DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5);
            let ray = cam.ray(px.x, px.y);
            for t in [0.25, 1.0, 7.0, 300.0] {
                let p = cam.project(ray.at(t));
                assert!(p.in_front && p.inside, "{cam:?} {i},{j} t={t}");
                let got = p.pixel.unwrap();
                assert!((got - px).length() < 1e-9, "{cam:?} {i},{j} t={t}: {got}");
                assert_eq!((got.x.floor(), got.y.floor()), (f64::from(i), f64::from(j)));
            }
        }
    }
}

#[test]
fn unproject_inverts_project_for_every_kind() {
    let points = [
        DVec3::new(0.3, 1.2, 3.0),
        DVec3::new(-4.0, 7.0, 20.0),
        DVec3::new(2.0, -1.0, 100.0),
    ];
    for cam in every_kind() {
        for p in points {
            let q = cam.project(p);
            let back = cam.unproject(q.pixel.unwrap(), q.depth);
            assert!(
                (back - p).length() <= 1e-12 * p.length().max(1.0),
                "{cam:?}: {p} → {back}"
            );
        }
    }
}

#[test]
fn behind_and_on_the_eye_plane_have_no_image() {
    let cam = Camera::course(DVec3::ZERO, DVec3::Z, DVec3::Y, 30.0, 10, 10).unwrap();
    for p in [
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::ZERO,
    ] {
        let q = cam.project(p);
        assert!(
            !q.in_front && !q.inside && q.plane.is_none() && q.pixel.is_none(),
            "{p}"
        );
        assert!(q.depth.is_finite() && q.depth <= 0.0);
    }
    // Just in front of the eye plane, the image is finite or absent, never inf.
    let q = cam.project(DVec3::new(1.0, 0.0, 1e-320));
    assert!(q.in_front && q.pixel.is_none_or(|p| p.is_finite()));
    assert!(!q.inside);
}

#[test]
fn parallel_projections_keep_sizes_independent_of_depth() {
    let base = Camera::new(&spec(
        Projection::Orthographic {
            extent: Extent {
                axis: Axis::Vertical,
                size: 3.0,
            },
        },
        Handedness::Course,
    ))
    .unwrap();
    let oblique = Camera::new(&spec(
        Projection::Oblique {
            extent: Extent {
                axis: Axis::Vertical,
                size: 3.0,
            },
            angle_deg: 30.0,
            depth_scale: 0.5,
        },
        Handedness::Course,
    ))
    .unwrap();
    let f = base.frame();
    for cam in [base, oblique] {
        let mut widths = Vec::new();
        for depth in [1.0, 10.0, 1000.0] {
            let a = cam.eye() - f.w * depth;
            let b = a + f.u * 0.5;
            widths.push((cam.project(b).plane.unwrap() - cam.project(a).plane.unwrap()).length());
        }
        for w in widths {
            assert!((w - 0.5).abs() < 1e-12, "{w}");
        }
    }
    // Oblique: a point at depth z moves by z·scale at the angle, relative to orthographic.
    for depth in [0.0, 2.0, 37.5] {
        let p = base.eye() + f.u * 0.2 + f.v * -0.1 - f.w * depth;
        let shift = oblique.project(p).plane.unwrap() - base.project(p).plane.unwrap();
        let want = DVec2::new(30f64.to_radians().cos(), 30f64.to_radians().sin()) * 0.5 * depth;
        assert!(
            (shift - want).length() < 1e-12,
            "{depth}: {shift} vs {want}"
        );
    }
}

/// The lecture's view-camera example: a camera tilted up makes vertical lines converge; the same
/// view with the image plane kept vertical (plane normal horizontal) keeps them parallel.
#[test]
fn shifted_perspective_keeps_vertical_lines_parallel() {
    let tilted_dir = DVec3::new(0.0, 0.4, 1.0);
    let make = |plane_normal| {
        Camera::new(&CameraSpec {
            eye: DVec3::ZERO,
            view: View::Dir(tilted_dir),
            up: DVec3::Y,
            handedness: Handedness::Course,
            projection: Projection::Perspective {
                fov: FieldOfView::HalfVerticalDeg(30.0),
                shift: DVec2::ZERO,
                plane_normal,
            },
            width: 400,
            height: 300,
        })
        .unwrap()
    };
    let tilted = make(None);
    let shifted = make(Some(DVec3::Z));
    // Building edges at x = ±3, 10 units away, from the ground (y = −2) up to y = 8.
    let slope = |cam: &Camera, x: f64| {
        let a = cam.project(DVec3::new(x, -2.0, 10.0)).pixel.unwrap();
        let b = cam.project(DVec3::new(x, 8.0, 10.0)).pixel.unwrap();
        (b.x - a.x) / (b.y - a.y)
    };
    for x in [-3.0, 3.0] {
        assert!(slope(&shifted, x).abs() < 1e-12, "{}", slope(&shifted, x));
        assert!(slope(&tilted, x).abs() > 0.05, "{}", slope(&tilted, x));
    }
    // The view direction is still the centre ray.
    let c = shifted.ray(200.0, 150.0).dir;
    assert!((c - tilted_dir.normalize()).length() < 1e-15);
    // A lens shift of the same amount is the same camera.
    let t = shifted.window().centre().y / shifted.window().height();
    let lens = Camera::new(&CameraSpec {
        eye: DVec3::ZERO,
        view: View::Dir(DVec3::Z),
        up: DVec3::Y,
        handedness: Handedness::Course,
        projection: Projection::Perspective {
            fov: FieldOfView::HalfVerticalDeg(30.0),
            shift: DVec2::new(0.0, t),
            plane_normal: None,
        },
        width: 400,
        height: 300,
    })
    .unwrap();
    let p = DVec3::new(1.0, 5.0, 9.0);
    let d = lens.project(p).pixel.unwrap() - shifted.project(p).pixel.unwrap();
    assert!(d.length() < 1e-12, "{d}");
}

#[test]
fn bad_specs_are_clear_errors() {
    let persp = |fov| Projection::perspective(fov);
    let base = spec(persp(FieldOfView::HalfVerticalDeg(30.0)), Handedness::Right);
    let err = |s: CameraSpec| Camera::new(&s).unwrap_err();
    assert!(matches!(
        err(CameraSpec {
            view: View::Dir(DVec3::Y * 2.0),
            up: DVec3::Y,
            ..base
        }),
        CameraError::UpParallel { .. }
    ));
    assert!(matches!(
        err(CameraSpec {
            view: View::Dir(DVec3::ZERO),
            ..base
        }),
        CameraError::ZeroVector { .. }
    ));
    assert!(matches!(
        err(CameraSpec {
            view: View::At(base.eye),
            ..base
        }),
        CameraError::ZeroVector { .. }
    ));
    assert!(matches!(
        err(CameraSpec {
            up: DVec3::ZERO,
            ..base
        }),
        CameraError::ZeroVector { .. }
    ));
    assert!(matches!(
        err(CameraSpec { width: 0, ..base }),
        CameraError::ZeroImage { .. }
    ));
    for deg in [0.0, -5.0, 180.0, 181.0, f64::NAN] {
        let fov = FieldOfView::FullDeg {
            axis: Axis::Vertical,
            deg,
        };
        assert!(
            matches!(
                err(CameraSpec {
                    projection: persp(fov),
                    ..base
                }),
                CameraError::FovOutOfRange { .. }
            ),
            "{deg}"
        );
    }
    for mm in [0.0, -50.0, f64::INFINITY] {
        let fov = FieldOfView::Lens {
            focal_mm: mm,
            sensor_mm: DVec2::new(36.0, 24.0),
        };
        assert!(matches!(
            err(CameraSpec {
                projection: persp(fov),
                ..base
            }),
            CameraError::NonPositiveFocal { .. }
        ));
    }
    let message = err(CameraSpec {
        view: View::Dir(DVec3::Y),
        up: DVec3::Y,
        ..base
    })
    .to_string();
    assert_eq!(
        message,
        "up 0,1,0 is parallel to the view direction 0,1,0: expected an up hint that is not parallel to it"
    );
}

#[test]
fn extreme_fields_of_view_stay_finite_and_accurate() {
    for deg in [1e-6, 179.999] {
        let cam = Camera::new(&CameraSpec {
            projection: Projection::perspective(FieldOfView::FullDeg {
                axis: Axis::Vertical,
                deg,
            }),
            ..spec(
                Projection::perspective(FieldOfView::HalfVerticalDeg(1.0)),
                Handedness::Course,
            )
        })
        .unwrap();
        let measured = cam.fov_deg(Axis::Vertical).unwrap();
        assert!(((measured - deg) / deg).abs() < 1e-12, "{deg}: {measured}");
        // The ray through the middle of the top edge makes half the angle with the view axis.
        let top = cam.ray(32.0, 0.0).dir;
        let angle = top.dot(cam.view_dir()).clamp(-1.0, 1.0).acos().to_degrees();
        let half_from_cross = top
            .cross(cam.view_dir())
            .length()
            .atan2(top.dot(cam.view_dir()));
        assert!(angle.is_finite());
        assert!(
            ((half_from_cross.to_degrees() - deg / 2.0) / (deg / 2.0)).abs() < 1e-9,
            "{deg}: {}",
            half_from_cross.to_degrees()
        );
        // Points on rays through every corner and the centre project back to their pixels.
        for px in [
            DVec2::new(0.0, 0.0),
            DVec2::new(64.0, 48.0),
            DVec2::new(32.0, 24.0),
            DVec2::new(1.5, 40.25),
        ] {
            let p = cam.ray(px.x, px.y).at(10.0);
            let q = cam.project(p);
            let got = q.pixel.unwrap();
            assert!(
                got.is_finite() && (got - px).length() < 1e-6,
                "{deg}: {px} → {got}"
            );
            let back = cam.unproject(got, q.depth);
            assert!(
                (back - p).length() < 1e-12 * p.length().max(1.0),
                "{deg}: {p} vs {back}"
            );
        }
    }
}

#[test]
fn camera_from_world_matches_the_frame() {
    for cam in every_kind() {
        let m = cam.camera_from_world();
        let p = DVec3::new(3.0, -2.0, 7.5);
        let c = m.transform_point3(p);
        let f = cam.frame();
        let q = p - cam.eye();
        assert!((c - DVec3::new(q.dot(f.u), q.dot(f.v), q.dot(f.w))).length() < 1e-13);
    }
}

#[test]
fn pixel_from_world_matches_project() {
    for cam in every_kind() {
        let m = cam.pixel_from_world();
        for p in [
            DVec3::new(0.3, 1.2, 3.0),
            DVec3::new(-4.0, 7.0, 20.0),
            DVec3::new(2.0, -1.0, 100.0),
        ] {
            let q = cam.project(p);
            let got = m.project_point3(p);
            let px = q.pixel.unwrap();
            assert!(
                (got.truncate() - px).length() < 1e-9 * px.length().max(1.0),
                "{cam:?}: {got} vs {px}"
            );
            let z = match cam.projection_distance() {
                Some(d) => d / q.depth,
                None => q.depth,
            };
            assert!((got.z - z).abs() < 1e-12 * z.abs().max(1.0), "{got} vs {z}");
        }
    }
}

fn vec3(range: f64) -> impl Strategy<Value = DVec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn projection() -> impl Strategy<Value = Projection> {
    let axis = prop_oneof![
        Just(Axis::Vertical),
        Just(Axis::Horizontal),
        Just(Axis::Diagonal)
    ];
    (
        0..5u8,
        axis,
        1.0..170.0f64,
        0.1..50.0f64,
        -180.0..180.0f64,
        0.0..2.0f64,
        vec3(0.5),
    )
        .prop_map(|(kind, axis, deg, size, angle, scale, tilt)| match kind {
            0 => Projection::perspective(FieldOfView::FullDeg { axis, deg }),
            1 => Projection::perspective(FieldOfView::Lens {
                focal_mm: size,
                sensor_mm: DVec2::new(36.0, 24.0),
            }),
            2 => Projection::Perspective {
                fov: FieldOfView::HalfVerticalDeg(deg / 2.0),
                shift: tilt.truncate(),
                plane_normal: Some(DVec3::new(tilt.x, tilt.y, 1.0)),
            },
            3 => Projection::Orthographic {
                extent: Extent { axis, size },
            },
            _ => Projection::Oblique {
                extent: Extent { axis, size },
                angle_deg: angle,
                depth_scale: scale,
            },
        })
}

proptest! {
    /// A point unprojected from a pixel projects back to it and lies on the eye ray the camera
    /// generates for that pixel, for random cameras of every kind.
    #[test]
    fn projected_points_lie_on_their_eye_rays(
        eye in vec3(100.0),
        dir in vec3(1.0),
        up in vec3(1.0),
        right_handed in any::<bool>(),
        projection in projection(),
        width in 1u32..2000,
        height in 1u32..2000,
        fx in 0.0..1.0f64,
        fy in 0.0..1.0f64,
        depth in 0.01..1000.0f64,
    ) {
        let spec = CameraSpec {
            eye,
            view: View::Dir(dir),
            up,
            handedness: if right_handed { Handedness::Right } else { Handedness::Course },
            projection,
            width,
            height,
        };
        // The view direction reaches the tilted plane: the normal is within 90° of it.
        let Some(cam) = Camera::new(&spec).ok() else { return Ok(()) };
        let px = DVec2::new(fx * f64::from(width), fy * f64::from(height));
        let p = cam.unproject(px, depth);
        let q = cam.project(p);
        prop_assert!(q.in_front);
        let got = q.pixel.unwrap();
        let scale = f64::from(width.max(height));
        prop_assert!((got - px).length() < 1e-9 * scale, "{} vs {}", got, px);
        prop_assert!((q.depth - depth).abs() < 1e-9 * depth.max(1.0));
        // p is on ray(px): its distance from the ray's line is rounding-sized.
        let ray = cam.ray(px.x, px.y);
        let t = (p - ray.origin).dot(ray.dir);
        prop_assert!(t > 0.0);
        let off = (ray.at(t) - p).length();
        prop_assert!(off < 1e-9 * (p - eye).length().max(1.0), "off by {}", off);
        prop_assert!((ray.dir.length() - 1.0).abs() < 1e-14);
    }
}
