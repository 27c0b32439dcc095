//! The reflection geometry on its own: no GPU.
#![cfg(not(target_arch = "wasm32"))]

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use video_reflection::geometry::{
    quad_projective_weights, reflection_corners, reflection_polygon, Plane, Rect3,
};
use video_reflection::scene::{Scene, PAPER_VERTEX_COUNT};

fn vec3(range: std::ops::Range<f32>) -> impl Strategy<Value = Vec3> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit_vector() -> impl Strategy<Value = Vec3> {
    vec3(-1.0..1.0).prop_filter_map("non-zero", |v| v.try_normalize())
}

/// A plane, an eye and a point both strictly on the normal's side of it.
fn pose() -> impl Strategy<Value = (Plane, Vec3, Vec3)> {
    (
        vec3(-10.0..10.0),
        unit_vector(),
        vec3(-10.0..10.0),
        0.05f32..10.0,
        vec3(-10.0..10.0),
        0.05f32..10.0,
    )
        .prop_map(|(point, normal, eye, eye_height, p, p_height)| {
            let plane = Plane::new(point, normal).unwrap();
            let lift = |x: Vec3, h: f32| {
                x - plane.signed_distance(x) * plane.normal() + h * plane.normal()
            };
            (plane, lift(eye, eye_height), lift(p, p_height))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5000))]

    #[test]
    fn corners_lie_on_the_plane_with_equal_angles((plane, eye, point) in pose()) {
        let corners = reflection_corners(&plane, eye, &[point; 4]).expect("both above the plane");
        let r = corners[0];
        let scale = 1.0 + eye.length() + point.length() + plane.point().length();
        prop_assert!(plane.signed_distance(r).abs() < 2e-5 * scale, "R is off the plane by {}", plane.signed_distance(r));
        let n = plane.normal();
        let (to_eye, to_point) = ((eye - r).normalize(), (point - r).normalize());
        // Equal angles of incidence and reflection, both on the viewer's side.
        prop_assert!((to_eye.dot(n) - to_point.dot(n)).abs() < 2e-3, "cosines {} vs {}", to_eye.dot(n), to_point.dot(n));
        // The eye, the point and the normal at R lie in one plane (the plane of incidence).
        prop_assert!(to_eye.cross(to_point).dot(n).abs() < 2e-3);
    }

    #[test]
    fn mirror_matrix_is_a_reflection(point in vec3(-50.0..50.0), normal in unit_vector(), x in vec3(-50.0..50.0)) {
        let plane = Plane::new(point, normal).unwrap();
        let m = plane.mirror_from_world();
        prop_assert!((m.determinant() + 1.0).abs() < 1e-4, "det {}", m.determinant());
        let twice = m * m;
        prop_assert!(twice.abs_diff_eq(glam::Mat4::IDENTITY, 1e-3), "M*M = {twice}");
        let mirrored = m.transform_point3(x);
        prop_assert!(mirrored.abs_diff_eq(plane.mirror_point(x), 1e-3));
        prop_assert!((plane.signed_distance(mirrored) + plane.signed_distance(x)).abs() < 1e-3);
    }

    /// At any interior point of the reflection polygon, the interpolated projective
    /// coordinates give exactly the (u, v) found by casting the eye's ray through that floor
    /// point onto the mirrored screen.
    #[test]
    fn projective_coordinates_are_exact(
        eye in (vec3(-5.0..5.0), 0.2f32..6.0).prop_map(|(v, h)| Vec3::new(v.x, h, v.z + 4.0)),
        weights in prop::collection::vec(0.0f32..1.0, 9),
    ) {
        let scene = Scene::default();
        let floor = Rect3::new(Vec3::ZERO, Vec3::Y, Vec2::splat(1000.0)).unwrap();
        let corners = scene.screen.corners;
        let polygon = reflection_polygon(&floor, eye, &corners).expect("visible reflection");
        let total: f32 = weights.iter().take(polygon.vertices.len()).sum();
        prop_assume!(total > 1e-3);
        let (mut position, mut attribute) = (Vec3::ZERO, Vec3::ZERO);
        for (v, w) in polygon.vertices.iter().zip(&weights) {
            position += v.position * (w / total);
            attribute += v.projective_uv * (w / total);
        }
        let uv = attribute.truncate() / attribute.z;
        let expected = uv_by_ray(floor.plane(), eye, position, &corners);
        prop_assert!(uv.abs_diff_eq(expected, 1e-3), "projective {uv} vs ray {expected}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The weights `geometric-paper` computes from its four corners alone are those of the
    /// exact map: fed the exact corners they equal the closed form's t_i up to one factor.
    #[test]
    fn quad_weights_reproduce_the_exact_projective_map(
        eye in (vec3(-5.0..5.0), 0.2f32..6.0).prop_map(|(v, h)| Vec3::new(v.x, h, v.z + 4.0)),
    ) {
        let scene = Scene::default();
        let floor = Rect3::new(Vec3::ZERO, Vec3::Y, Vec2::splat(1000.0)).unwrap();
        let exact = reflection_polygon(&floor, eye, &scene.screen.corners).expect("visible reflection");
        prop_assert_eq!(exact.vertices.len(), 4);
        let quad = [0, 1, 2, 3].map(|i| exact.vertices[i].position);
        let weights = quad_projective_weights(&quad).expect("a convex quad");
        let ratios = [0, 1, 2, 3].map(|i| weights[i] / exact.vertices[i].projective_uv.z);
        for ratio in ratios {
            prop_assert!((ratio / ratios[0] - 1.0).abs() < 1e-3, "weights / t: {ratios:?}");
        }
    }
}

#[test]
fn a_quad_that_is_not_convex_has_no_projective_weights() {
    let square = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::Z];
    assert_eq!(quad_projective_weights(&square), Some([2.0; 4]));
    let dart = [Vec3::ZERO, Vec3::X, Vec3::new(0.2, 0.0, 0.2), Vec3::Z];
    assert_eq!(quad_projective_weights(&dart), None);
    let bow_tie = [Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::new(1.0, 0.0, 1.0)];
    assert_eq!(quad_projective_weights(&bow_tie), None);
}

/// The (u, v) where the ray from the eye through `floor_point` meets the mirrored screen.
fn uv_by_ray(plane: &Plane, eye: Vec3, floor_point: Vec3, corners: &[Vec3; 4]) -> Vec2 {
    let [tl, tr, _, bl] = corners.map(|c| plane.mirror_point(c));
    let normal = (tr - tl).cross(bl - tl);
    let direction = floor_point - eye;
    let t = (tl - eye).dot(normal) / direction.dot(normal);
    let hit = eye + t * direction;
    let (across, down) = (tr - tl, bl - tl);
    Vec2::new(
        (hit - tl).dot(across) / across.length_squared(),
        (hit - tl).dot(down) / down.length_squared(),
    )
}

#[test]
fn plain_uv_interpolation_is_not_exact() {
    // The teeth of the test above: the paper's plain (u, v) per corner misses by far more.
    let scene = Scene::default();
    let floor = Rect3::new(Vec3::ZERO, Vec3::Y, Vec2::splat(1000.0)).unwrap();
    let eye = Vec3::new(-3.0, 0.6, 3.0);
    let polygon = reflection_polygon(&floor, eye, &scene.screen.corners).unwrap();
    let [a, b, c] = polygon.triangles().next().unwrap();
    let position = (a.position + b.position + c.position) / 3.0;
    let affine = (a.uv() + b.uv() + c.uv()) / 3.0;
    let exact = uv_by_ray(floor.plane(), eye, position, &scene.screen.corners);
    assert!(
        affine.distance(exact) > 0.02,
        "affine {affine} vs exact {exact}"
    );
}

#[test]
fn nothing_is_reflected_from_on_or_below_the_floor() {
    let scene = Scene::default();
    let floor = scene.floor_rect().unwrap();
    for height in [0.0, -1e-6, -0.5, -10.0] {
        let eye = Vec3::new(0.0, height, 4.0);
        assert_eq!(
            reflection_polygon(&floor, eye, &scene.screen.corners),
            None,
            "eye at {height}"
        );
        assert_eq!(
            reflection_corners(floor.plane(), eye, &scene.screen.corners),
            None
        );
    }
}

#[test]
fn polygon_is_clipped_to_the_floor_and_to_the_screen_above_it() {
    let scene = Scene::default();
    // A floor ending 1 m in front of the back wall: the reflection is cut at its edge.
    let floor = Rect3::new(Vec3::new(0.0, 0.0, 1.0), Vec3::Y, Vec2::new(12.0, 14.0)).unwrap();
    let eye = Vec3::new(0.0, 2.0, 6.0);
    let polygon = reflection_polygon(&floor, eye, &scene.screen.corners).unwrap();
    for v in &polygon.vertices {
        let local = floor.local(v.position);
        assert!(
            local.x.abs() <= 6.0 + 1e-4 && local.y.abs() <= 7.0 + 1e-4,
            "{v:?} off the floor"
        );
        assert!(v.position.z >= -6.0 - 1e-4);
    }
    // A screen half below the floor: only its upper half (v <= 0.5) is reflected.
    let mut corners = scene.screen.corners;
    let half = (corners[0].y - corners[3].y) / 2.0;
    corners
        .iter_mut()
        .for_each(|c| c.y -= corners_bottom(&scene) + half);
    let floor = scene.floor_rect().unwrap();
    let polygon = reflection_polygon(&floor, eye, &corners).unwrap();
    for v in &polygon.vertices {
        assert!(
            v.uv().y <= 0.5 + 1e-4,
            "{:?} shows the part below the floor",
            v.uv()
        );
    }
}

fn corners_bottom(scene: &Scene) -> f32 {
    scene.screen.corners[3].y
}

#[test]
fn scene_vertex_count_follows_the_budget() {
    for budget in [PAPER_VERTEX_COUNT, 100_000, 1_000_000] {
        let scene = Scene {
            vertex_budget: budget,
            ..Scene::default()
        };
        let count = scene.meshes().vertex_count() as f64;
        assert!(
            (count / f64::from(budget) - 1.0).abs() < 0.01,
            "{count} vertices for a budget of {budget}"
        );
    }
}

#[test]
fn scene_json_round_trips_and_bad_fields_are_named() {
    let scene = Scene::default();
    assert_eq!(Scene::from_json(&scene.to_json_pretty()).unwrap(), scene);
    let mut value: serde_json::Value = serde_json::from_str(&scene.to_json_pretty()).unwrap();
    value["floor"]["reflectivity"] = 2.0.into();
    let error = Scene::from_json(&value.to_string())
        .unwrap_err()
        .to_string();
    assert!(error.contains("floor.reflectivity"), "{error}");
    value["floor"]["reflectivity"] = 0.5.into();
    value["floor"]["normal"] = serde_json::json!([0.0, 0.0, 0.0]);
    let error = Scene::from_json(&value.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("floor") && error.contains("normal"),
        "{error}"
    );
    let error = Scene::from_json(r#"{"room": 3}"#).unwrap_err().to_string();
    assert!(error.contains("room"), "{error}");
    // A budget of no vertices is refused by the scene itself, as the component's JS refuses
    // it, not only there; the largest one is taken.
    value["floor"]["normal"] = serde_json::json!([0.0, 1.0, 0.0]);
    value["vertex_budget"] = 0.into();
    let error = Scene::from_json(&value.to_string())
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("vertex_budget") && error.contains("[1, 4000000]"),
        "{error}"
    );
    value["vertex_budget"] = video_reflection::scene::MAX_VERTEX_BUDGET.into();
    Scene::from_json(&value.to_string()).unwrap();
}

/// Every method maps the video onto a parallelogram: a screen whose fourth corner is elsewhere
/// is refused by name (it was accepted, and each method drew another shape); within a
/// thousandth of its size, as corners written with a few decimals are, it is taken.
#[test]
fn a_screen_that_is_no_parallelogram_is_refused() {
    let mut scene = Scene::default();
    scene.screen.corners[2].y -= 0.3;
    let error = scene.validate().unwrap_err().to_string();
    assert!(
        error.contains("screen.corners[2]") && error.contains("parallelogram"),
        "{error}"
    );
    let mut rounded = Scene::default();
    rounded.screen.corners[2] += Vec3::new(2e-3, -1e-3, 1e-3);
    rounded.validate().unwrap();
    // Another screen is held to the same, under its own name.
    let mut two = Scene::default();
    let mut other = two.screen.translated(Vec3::new(0.0, 0.0, 2.0));
    other.corners[2].x += 0.5;
    two.other_screens = vec![two.screen.clone(), other];
    let error = two.validate().unwrap_err().to_string();
    assert!(error.contains("other_screens[1].corners[2]"), "{error}");
    two.other_screens[1].corners[2].x -= 0.5;
    two.validate().unwrap();
    two.other_screens[0].corners[1].x = f32::NAN;
    let error = two.validate().unwrap_err().to_string();
    assert!(error.contains("other_screens[0].corners[1]"), "{error}");
}

/// A scene of more screens than the geometric method's 8-bit stencil marks can tell apart
/// is refused by name; one fewer is taken, and its JSON round-trips.
#[test]
fn at_most_255_screens() {
    let mut scene = Scene::default();
    scene.other_screens = (1..video_reflection::scene::MAX_SCREENS)
        .map(|i| {
            scene
                .screen
                .translated(Vec3::new(0.0, 0.0, 0.01 * i as f32))
        })
        .collect();
    scene.validate().unwrap();
    let back = Scene::from_json(&scene.to_json_pretty()).unwrap();
    assert_eq!(back.other_screens, scene.other_screens);
    scene.other_screens.push(scene.screen.clone());
    let error = scene.validate().unwrap_err().to_string();
    assert!(
        error.contains("other_screens") && error.contains("255"),
        "{error}"
    );
    // One screen writes no `other_screens` field: the JSON of every scene before them.
    assert!(!Scene::default().to_json_pretty().contains("other_screens"));
}

/// The order the geometric method draws several screens' polygons in, nearest first as seen
/// from a point: a screen wholly before another's plane comes first whatever their centroids
/// say; side by side, the nearer centroid; crossing screens, which have no order, the nearer
/// centroid too.
#[test]
fn screens_are_ordered_nearest_first_by_their_planes() {
    use video_reflection::geometry::front_to_back;
    let eye = Vec3::new(0.0, 1.0, 5.0);
    // A rectangle facing +z at depth z, `half` wide, centred on x.
    let facing = |x: f32, z: f32, half: f32| {
        [
            Vec3::new(x - half, 2.0, z),
            Vec3::new(x + half, 2.0, z),
            Vec3::new(x + half, 0.0, z),
            Vec3::new(x - half, 0.0, z),
        ]
    };
    let near_small = facing(0.0, 0.0, 0.5);
    let far_wide = facing(0.0, -3.0, 8.0);
    assert_eq!(front_to_back(eye, &[far_wide, near_small]), vec![1, 0]);
    assert_eq!(front_to_back(eye, &[near_small, far_wide]), vec![0, 1]);
    // Seen from the side, a screen wholly beyond the small one's plane whose centroid is
    // nearer the eye than the small one's: the planes decide, not the centroids.
    let side_eye = Vec3::new(4.0, 1.0, 5.0);
    let beyond_but_near = facing(4.0, -0.1, 1.0);
    let centroid = |p: &[Vec3; 4]| (p.iter().sum::<Vec3>() / 4.0).distance(side_eye);
    assert!(centroid(&beyond_but_near) < centroid(&near_small));
    assert_eq!(
        front_to_back(side_eye, &[beyond_but_near, near_small]),
        vec![1, 0]
    );
    // Side by side in one plane: nothing hides anything, the nearer centroid first.
    assert_eq!(
        front_to_back(eye, &[facing(3.0, 0.0, 0.5), facing(0.5, 0.0, 0.5)]),
        vec![1, 0]
    );
    // Two screens crossing in an X: no order exists; the nearer centroid first.
    let crossing = |tilt: f32, z: f32| {
        [
            Vec3::new(-1.0, 2.0, z - tilt),
            Vec3::new(1.0, 2.0, z + tilt),
            Vec3::new(1.0, 0.0, z + tilt),
            Vec3::new(-1.0, 0.0, z - tilt),
        ]
    };
    assert_eq!(
        front_to_back(eye, &[crossing(1.0, -0.1), crossing(-1.0, 0.0)]),
        vec![1, 0]
    );
    assert_eq!(front_to_back(eye, &[]), Vec::<usize>::new());
    assert_eq!(front_to_back(eye, &[near_small]), vec![0]);
}

/// The floor's material is optional in the JSON: a scene written before it existed reads as a
/// mirror and is written back unchanged; a glossy one round-trips; out-of-range values are
/// refused by their field's name.
#[test]
fn the_floor_material_is_optional_round_trips_and_is_checked_by_name() {
    let mirror = Scene::default();
    let text = mirror.to_json_pretty();
    assert!(
        !text.contains("roughness") && !text.contains("fresnel_f0"),
        "{text}"
    );
    assert!(mirror.floor.is_mirror());
    let mut glossy = mirror.clone();
    glossy.floor.roughness = 0.3;
    glossy.floor.fresnel_f0 = Some(0.04);
    assert!(!glossy.floor.is_mirror());
    assert!(
        glossy.has_meshes_of(&mirror),
        "the material lives in uniforms"
    );
    assert_eq!(Scene::from_json(&glossy.to_json_pretty()).unwrap(), glossy);
    for (field, value) in [("roughness", 1.5), ("roughness", -0.1), ("fresnel_f0", 2.0)] {
        let mut value_json: serde_json::Value = serde_json::from_str(&text).unwrap();
        value_json["floor"][field] = value.into();
        let error = Scene::from_json(&value_json.to_string())
            .unwrap_err()
            .to_string();
        assert!(error.contains(&format!("floor.{field}")), "{error}");
    }
}

/// A floor of random orientation and size, and a random screen rectangle.
fn floor_and_screen() -> impl Strategy<Value = (Rect3, [Vec3; 4])> {
    (
        vec3(-5.0..5.0),
        unit_vector(),
        (0.5f32..30.0, 0.5f32..30.0),
        vec3(-8.0..8.0),
        unit_vector(),
        unit_vector(),
        (0.01f32..8.0, 0.01f32..5.0),
    )
        .prop_filter_map(
            "a rectangle",
            |(point, normal, (w, d), centre, a, b, (sw, sh))| {
                let floor = Rect3::new(point, normal, Vec2::new(w, d)).ok()?;
                let across = a.normalize();
                let down = (b - b.dot(across) * across).try_normalize()?;
                let (x, y) = (across * sw / 2.0, down * sh / 2.0);
                Some((
                    floor,
                    [
                        centre - x - y,
                        centre + x - y,
                        centre + x + y,
                        centre - x + y,
                    ],
                ))
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    /// Whatever the pose: every vertex sent to the GPU is finite, lies on the floor plane and
    /// inside its bounds, shows a (u, v) inside the screen; nothing at all when the eye is on
    /// or behind the mirror.
    #[test]
    fn the_polygon_is_always_finite_on_the_floor_and_absent_from_behind(
        (floor, corners) in floor_and_screen(),
        eye in vec3(-20.0..20.0),
    ) {
        let polygon = reflection_polygon(&floor, eye, &corners);
        let plane = floor.plane();
        if plane.signed_distance(eye) <= 0.0 {
            prop_assert!(polygon.is_none(), "a reflection seen from behind the mirror");
        }
        for v in polygon.iter().flat_map(|p| &p.vertices) {
            prop_assert!(v.position.is_finite() && v.projective_uv.is_finite(), "{v:?}");
            prop_assert!(v.projective_uv.z > 0.0 && v.projective_uv.z <= 1.0 + 1e-5, "t = {}", v.projective_uv.z);
            let scale = 1.0 + eye.length() + v.position.length();
            prop_assert!(plane.signed_distance(v.position).abs() < 1e-4 * scale);
            let local = floor.local(v.position).abs();
            let half = floor.half_size();
            prop_assert!(local.x <= half.x * (1.0 + 1e-4) + 1e-4 && local.y <= half.y * (1.0 + 1e-4) + 1e-4);
            let uv = v.uv();
            prop_assert!(uv.cmpge(Vec2::splat(-1e-3)).all() && uv.cmple(Vec2::splat(1.0 + 1e-3)).all(), "uv {uv}");
        }
    }

    /// A small camera move gives a small change of the polygon, also when a move makes it
    /// start or stop being clipped (no popping): measured as the Hausdorff distance between
    /// the polygons on the floor.
    #[test]
    fn a_small_camera_move_moves_the_reflection_a_little(
        eye in (vec3(-5.0..5.0), 0.3f32..5.0).prop_map(|(v, h)| Vec3::new(v.x, h, v.z + 2.0)),
        nudge in unit_vector(),
    ) {
        let scene = Scene::default();
        // A floor that ends under the reflection, so that clipping starts and stops.
        let floor = Rect3::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Y, Vec2::new(5.0, 6.0)).unwrap();
        let step = 1e-3;
        let a = reflection_polygon(&floor, eye, &scene.screen.corners);
        let b = reflection_polygon(&floor, eye + nudge * step, &scene.screen.corners);
        match (a, b) {
            (Some(a), Some(b)) => {
                let distance = hausdorff(&floor, &a.vertices, &b.vertices);
                prop_assert!(distance < 0.05, "a move of {step} moved the reflection by {distance}");
            }
            (None, None) => {}
            (a, b) => {
                // Appearing or vanishing: only from a sliver.
                let polygon = a.or(b).unwrap();
                let area = polygon_area(&floor, &polygon.vertices);
                prop_assert!(area < 1e-2, "a polygon of area {area} popped in or out");
            }
        }
    }
}

fn local_points(
    floor: &Rect3,
    vertices: &[video_reflection::geometry::ReflectionVertex],
) -> Vec<Vec2> {
    vertices.iter().map(|v| floor.local(v.position)).collect()
}

fn polygon_area(floor: &Rect3, vertices: &[video_reflection::geometry::ReflectionVertex]) -> f32 {
    let p = local_points(floor, vertices);
    (0..p.len())
        .map(|i| p[i].perp_dot(p[(i + 1) % p.len()]))
        .sum::<f32>()
        .abs()
        / 2.0
}

/// The largest distance from a vertex of either polygon to the other polygon's boundary or
/// inside (zero for points inside).
fn hausdorff(
    floor: &Rect3,
    a: &[video_reflection::geometry::ReflectionVertex],
    b: &[video_reflection::geometry::ReflectionVertex],
) -> f32 {
    let (a, b) = (local_points(floor, a), local_points(floor, b));
    let to_polygon = |p: Vec2, poly: &[Vec2]| {
        let orientation: f32 = (0..poly.len())
            .map(|i| poly[i].perp_dot(poly[(i + 1) % poly.len()]))
            .sum::<f32>()
            .signum();
        let inside = (0..poly.len()).all(|i| {
            orientation * (poly[(i + 1) % poly.len()] - poly[i]).perp_dot(p - poly[i]) >= 0.0
        });
        if inside {
            return 0.0;
        }
        (0..poly.len())
            .map(|i| {
                let (s, e) = (poly[i], poly[(i + 1) % poly.len()]);
                let t = ((p - s).dot(e - s) / (e - s).length_squared().max(1e-12)).clamp(0.0, 1.0);
                p.distance(s + t * (e - s))
            })
            .fold(f32::INFINITY, f32::min)
    };
    let one_way =
        |from: &[Vec2], to: &[Vec2]| from.iter().map(|&p| to_polygon(p, to)).fold(0.0, f32::max);
    one_way(&a, &b).max(one_way(&b, &a))
}
