//! A user's glTF scene (src/scene/gltf.rs): the paper's room written as a .glb and read
//! back gives its own triangles, screen, floor, light and camera, and every method draws it as
//! it draws the built-in room; each convention that marks a screen or a mirror finds it, an
//! explicit mark wins over a guess; and each shape a screen or a mirror cannot have is refused
//! by name, saying why.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use serde_json::json;
use video_reflection::headless::render_to_rgba;
use video_reflection::scene::gltf::{import_gltf, FoundBy, ImportError, ImportOptions};
use video_reflection::scene::PAPER_VIEWS;
use video_reflection::{Method, Scene};
use video_reflection_lab::glb::{from_scene, write_glb, GlbMaterial, GlbMesh, GlbScene};
use video_reflection_lab::metrics::mean_abs_difference;
use video_reflection_lab::reference::{ReferenceScene, VideoFrame};
use video_reflection_lab::showroom::showroom;
use video_reflection_lab::test_pattern;

fn import(scene: &GlbScene) -> Result<video_reflection::scene::gltf::ImportedScene, ImportError> {
    let bytes = write_glb(scene);
    agrees_with_the_gltf_crate(&bytes, &HashMap::new());
    import_gltf(&bytes, &HashMap::new(), &ImportOptions::default())
}

/// Our reader (src/scene/gltf/file.rs) against the `gltf` crate's, which the component
/// does not link for its size: for every triangle primitive of the file, in the same order,
/// the same world positions (to rounding) and normals, the same texture coordinates, indices
/// and material. Files the
/// crate refuses are skipped here (their refusal is tested apart).
fn agrees_with_the_gltf_crate(bytes: &[u8], files: &HashMap<String, Vec<u8>>) {
    let Ok(gltf) = gltf::Gltf::from_slice(bytes) else {
        return;
    };
    let buffers: Vec<&[u8]> = gltf
        .buffers()
        .map(|b| match b.source() {
            gltf::buffer::Source::Bin => gltf.blob.as_deref().unwrap_or(&[]),
            gltf::buffer::Source::Uri(uri) => files.get(uri).map_or(&[][..], Vec::as_slice),
        })
        .collect();
    let mut theirs = Vec::new();
    let mut stack: Vec<(gltf::Node, glam::Mat4)> = gltf
        .default_scene()
        .or_else(|| gltf.scenes().next())
        .iter()
        .flat_map(|s| s.nodes())
        .map(|n| (n, glam::Mat4::IDENTITY))
        .collect();
    stack.reverse();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * glam::Mat4::from_cols_array_2d(&node.transform().matrix());
        let children: Vec<gltf::Node> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
        let Some(mesh) = node.mesh() else { continue };
        for primitive in mesh
            .primitives()
            .filter(|p| p.mode() == gltf::mesh::Mode::Triangles)
        {
            let reader = primitive.reader(|b| buffers.get(b.index()).copied());
            let positions: Vec<Vec3> = reader
                .read_positions()
                .unwrap()
                .map(|p| world.transform_point3(Vec3::from(p)))
                .collect();
            let normal_from_local = glam::Mat3::from_mat4(world).inverse().transpose();
            let normals: Option<Vec<Vec3>> = reader.read_normals().map(|n| {
                n.map(|n| (normal_from_local * Vec3::from(n)).normalize())
                    .collect()
            });
            let uvs: Option<Vec<Vec2>> = reader
                .read_tex_coords(0)
                .map(|t| t.into_f32().map(Vec2::from).collect());
            let indices: Option<Vec<u32>> = reader.read_indices().map(|i| i.into_u32().collect());
            theirs.push((
                positions,
                normals,
                uvs,
                indices,
                primitive.material().index(),
            ));
        }
    }
    let ours = video_reflection::scene::gltf::read_triangles(bytes, files).unwrap();
    assert_eq!(ours.len(), theirs.len(), "primitives");
    for (mine, (positions, normals, uvs, indices, material)) in ours.iter().zip(&theirs) {
        // The same to rounding: the two compose a node's translation, rotation and scale in
        // another order of operations (a few units in the last place).
        assert_eq!(
            mine.positions.len(),
            positions.len(),
            "{}: positions",
            mine.name
        );
        for (a, b) in mine.positions.iter().zip(positions) {
            assert!(
                a.distance(*b) <= 1e-6 * (1.0 + b.length()),
                "{}: position {a} against {b}",
                mine.name
            );
        }
        if let Some(normals) = normals {
            for (a, b) in mine.normals.iter().zip(normals) {
                assert!(
                    a.distance(*b) < 1e-6,
                    "{}: normal {a} against {b}",
                    mine.name
                );
            }
        }
        if let Some(uvs) = uvs {
            assert_eq!(&mine.uvs, uvs, "{}: texture coordinates", mine.name);
        }
        let all: Vec<u32> = (0..positions.len() as u32).collect();
        assert_eq!(
            &mine.indices,
            indices.as_ref().unwrap_or(&all),
            "{}: indices",
            mine.name
        );
        assert_eq!(mine.material, *material, "{}: material", mine.name);
    }
}

fn near(a: Vec3, b: Vec3, what: &str) {
    assert!(a.distance(b) < 1e-4, "{what}: {a} against {b}");
}

/// A quad with corners `corners` (counter-clockwise seen from the side it faces) and the
/// video's texture coordinates top-left, top-right, bottom-right, bottom-left... as given.
fn quad(name: &str, corners: [Vec3; 4], uvs: Vec<Vec2>, material: Option<usize>) -> GlbMesh {
    let normal = (corners[1] - corners[0])
        .cross(corners[2] - corners[0])
        .normalize();
    GlbMesh {
        name: name.to_string(),
        positions: corners.to_vec(),
        normals: vec![normal; 4],
        uvs,
        indices: vec![0, 1, 2, 0, 2, 3],
        material,
        extras: None,
    }
}

/// A wall-mounted screen facing +z, corners counter-clockwise from the front: bottom-left,
/// bottom-right, top-right, top-left.
fn wall_quad(name: &str, z: f32) -> GlbMesh {
    quad(
        name,
        [
            Vec3::new(-1.0, 1.0, z),
            Vec3::new(1.0, 1.0, z),
            Vec3::new(1.0, 2.0, z),
            Vec3::new(-1.0, 2.0, z),
        ],
        Vec::new(),
        None,
    )
}

fn floor_quad(name: &str, material: Option<usize>) -> GlbMesh {
    quad(
        name,
        [
            Vec3::new(-3.0, 0.0, 3.0),
            Vec3::new(3.0, 0.0, 3.0),
            Vec3::new(3.0, 0.0, -3.0),
            Vec3::new(-3.0, 0.0, -3.0),
        ],
        Vec::new(),
        material,
    )
}

fn metal(roughness: f32) -> GlbMaterial {
    GlbMaterial {
        name: "polished".to_string(),
        base_color: [0.9, 0.9, 0.9, 1.0],
        metallic: 1.0,
        roughness,
        base_color_image: None,
    }
}

#[test]
fn the_paper_room_written_as_glb_reads_back_as_itself() {
    paper_room_reads_back(&write_glb(&from_scene(&Scene::default())));
}

/// The sample scene `make scenes` wrote and we ship is the paper's room as this code writes it.
#[test]
fn the_committed_paper_room_is_the_paper_room() {
    paper_room_reads_back(&committed_paper_room());
}

fn committed_paper_room() -> Vec<u8> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/www/scenes/paper-room.glb");
    let bytes =
        std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e} (make scenes writes it)"));
    agrees_with_the_gltf_crate(&bytes, &HashMap::new());
    bytes
}

/// The one path a user's scene takes, drawn: the committed paper-room.glb, made a scene, is
/// drawn by every method as the built-in room is, from the file's camera and from the paper's
/// view (a). Metric: mean absolute sRGB difference over the whole frame (every pixel is the
/// scene's). The two are the same triangles in the same order, lit alike, and differ only by
/// what the file rounds (the look-at point, which the file holds as a direction, and the
/// floor's corners, refitted from the mirror's outline), each within 1e-5 m: measured 0.0000
/// on lavapipe, at most 0.02 on SwiftShader (`texture@0.5`; the others 0.0005 at most). The
/// bound, 0.25, is a few hundred edge pixels turning the other way on another rasteriser; the
/// floor's colour 10% off is 2.4, one object missing tens.
#[test]
fn the_imported_paper_room_draws_as_the_built_in_one_by_every_method() {
    let imported = import_gltf(
        &committed_paper_room(),
        &HashMap::new(),
        &ImportOptions::default(),
    )
    .unwrap();
    let (from_file, notes) = imported.to_scene().unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    let size = (320, 180);
    let everywhere = vec![true; (size.0 * size.1) as usize];
    let view_a = common::pose(PAPER_VIEWS[0].1, PAPER_VIEWS[0].2);
    for (view, camera) in [("the file's view", None), ("view (a)", Some(view_a))] {
        let mut built_in = Scene::default();
        let mut file = from_file.clone();
        if let Some(camera) = camera {
            built_in.camera = camera;
            file.camera = camera;
        }
        let mut ours = common::pattern_renderer(built_in);
        let mut theirs = common::pattern_renderer(file);
        assert_eq!(ours.vertex_count(), theirs.vertex_count());
        for method in Method::all() {
            ours.set_method(method);
            theirs.set_method(method);
            let a = render_to_rgba(&mut ours, size).unwrap();
            let b = render_to_rgba(&mut theirs, size).unwrap();
            let difference = mean_abs_difference(&a, &b, &everywhere);
            println!("{view}, {}: {difference:.4}", method.name());
            if difference > 0.25 {
                let path = common::save_failure(
                    &format!("import-{}", method.name()),
                    size,
                    &[("built-in", &a), ("from-the-file", &b)],
                );
                panic!(
                    "{} from {view}: the file's room differs from the built-in one by {difference:.3} (images: {})",
                    method.name(),
                    path.display()
                );
            }
        }
    }
}

/// The ground truth on a file's triangles (lab/src/reference/triangles.rs, through a BVH) is
/// the truth of the room the file describes, traced as shapes: the committed paper-room.glb
/// against the built-in room, from views (a) and (b), a perfect mirror floor. The two differ
/// only at the pillars, which the file holds as facets (normals interpolated across them, a
/// silhouette a fraction of a pixel inside the true cylinder's). Metric: mean absolute sRGB
/// difference over the whole frame: measured 0.006 in both views, bound 0.5 (both images are
/// the CPU's, no rasteriser's). The triangles not traced give 49.7, back faces taken for
/// front ones 37.7.
#[test]
fn the_truth_traced_on_a_files_triangles_is_the_truth_of_the_room_it_describes() {
    let (from_file, _) = common::sample_scene("paper-room.glb");
    let size = (320, 180);
    let everywhere = vec![true; (size.0 * size.1) as usize];
    let pattern = test_pattern::frame_rgba(37, common::PATTERN.0, common::PATTERN.1);
    let video = VideoFrame {
        width: common::PATTERN.0,
        height: common::PATTERN.1,
        rgba: &pattern,
    };
    for (view, eye, look_at) in PAPER_VIEWS {
        let mut built_in = Scene {
            camera: common::pose(eye, look_at),
            ..Scene::default()
        };
        built_in.floor.reflectivity = 1.0;
        let mut file = from_file.clone();
        file.camera = built_in.camera;
        file.floor.reflectivity = 1.0;
        let shapes = ReferenceScene::new(&built_in).unwrap().render(size, &video);
        let triangles = ReferenceScene::new(&file).unwrap().render(size, &video);
        let difference = mean_abs_difference(&shapes, &triangles, &everywhere);
        println!("view ({view}): the truth on the file's triangles differs from the shapes' by {difference:.4}");
        if difference > 0.5 {
            let path = common::save_failure(
                &format!("truth-on-triangles-{view}"),
                size,
                &[("shapes", &shapes), ("triangles", &triangles)],
            );
            panic!(
                "view ({view}): {difference:.3} > 0.5 (images: {})",
                path.display()
            );
        }
    }
}

/// The showroom (lab/src/showroom.rs), as committed and as `make scenes` writes it: two
/// screens and two mirrors found by their marks, the main screen and the floor drawn (one of
/// each for now, and the summary says which), the stands, the ball and the wall mirror drawn
/// as solids.
#[test]
fn the_showroom_has_its_screens_mirrors_and_stands() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/www/scenes/showroom.glb");
    let committed =
        std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e} (make scenes writes it)"));
    agrees_with_the_gltf_crate(&committed, &HashMap::new());
    let written = import(&showroom()).unwrap();
    let imported = import_gltf(&committed, &HashMap::new(), &ImportOptions::default()).unwrap();
    assert_eq!(imported.meshes.len(), written.meshes.len(), "meshes");
    for (a, b) in imported.meshes.iter().zip(&written.meshes) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.indices, b.indices, "{}", a.name);
        for (p, q) in a.positions.iter().zip(&b.positions) {
            near(*p, *q, &a.name);
        }
    }
    let names = |parts: Vec<&str>| parts.join(", ");
    assert_eq!(
        names(imported.screens.iter().map(|s| s.name.as_str()).collect()),
        "Screen main, Screen side"
    );
    assert_eq!(
        names(imported.mirrors.iter().map(|m| m.name.as_str()).collect()),
        "floor, wall mirror"
    );
    assert!(imported
        .screens
        .iter()
        .all(|s| s.found_by == FoundBy::Extras));
    let (scene, notes) = imported.to_scene().unwrap();
    let notes = notes.join("; ");
    // Both screens and both mirrors are drawn.
    assert!(
        !notes.contains("screen `Screen side`") && !notes.contains("mirror `wall mirror`"),
        "{notes}"
    );
    assert_eq!(scene.other_mirrors.len(), 1);
    let wall = &scene.other_mirrors[0];
    near(wall.normal, Vec3::NEG_X, "the wall mirror");
    assert!(wall.roughness == 0.0 && wall.color.x > 0.85, "{wall:?}");
    assert_eq!(scene.screen.corners, imported.screens[0].corners);
    assert_eq!(scene.other_screens.len(), 1);
    assert_eq!(scene.other_screens[0].corners, imported.screens[1].corners);
    near(scene.floor.normal, Vec3::Y, "the floor mirror");
    assert!((scene.floor.reflectivity - 0.6).abs() < 1e-6);
    let solids: Vec<&str> = scene
        .imported
        .as_ref()
        .unwrap()
        .objects
        .iter()
        .map(|o| o.name.as_str())
        .collect();
    for expected in [
        "stand 1",
        "stand 2",
        "stand 3",
        "ball",
        "bench",
        "back wall",
    ] {
        assert!(
            solids.contains(&expected),
            "{expected} is not drawn: {solids:?}"
        );
    }
    for mirror in ["floor", "wall mirror"] {
        assert!(
            !solids.contains(&mirror),
            "{mirror} is a mirror, not a solid too"
        );
    }
}

fn paper_room_reads_back(bytes: &[u8]) {
    let scene = Scene::default();
    let imported = import_gltf(bytes, &HashMap::new(), &ImportOptions::default()).unwrap();
    assert!(imported.notes.is_empty(), "{:?}", imported.notes);

    assert_eq!(imported.screens.len(), 1);
    let screen = &imported.screens[0];
    assert_eq!(screen.found_by, FoundBy::Extras);
    for (got, want) in screen.corners.iter().zip(scene.screen.corners) {
        near(*got, want, "screen corner");
    }

    assert_eq!(imported.mirrors.len(), 1);
    let mirror = &imported.mirrors[0];
    assert_eq!(mirror.found_by, FoundBy::Extras);
    near(mirror.plane.normal(), Vec3::Y, "the floor faces up");
    assert!(mirror.plane.signed_distance(Vec3::ZERO).abs() < 1e-5);
    let floor = scene.floor_rect().unwrap();
    assert_eq!(mirror.outline.len(), 4, "{:?}", mirror.outline);
    for corner in floor.corners() {
        assert!(
            mirror.outline.iter().any(|c| c.distance(corner) < 1e-4),
            "floor corner {corner} in the outline {:?}",
            mirror.outline
        );
    }
    assert_eq!(mirror.roughness, 0.0);

    // Every solid vertex, and the floor's own quad (a mirror is drawn too); the screen apart.
    let meshes = scene.meshes();
    assert_eq!(
        imported.vertex_count(),
        meshes.solids.vertices.len() + 4,
        "vertices"
    );
    let triangles: usize = imported.meshes.iter().map(|m| m.indices.len() / 3).sum();
    assert_eq!(triangles, meshes.solids.indices.len() / 3 + 2);

    near(
        imported.light_direction.unwrap(),
        scene.light.direction.normalize(),
        "light",
    );
    let camera = imported.camera.unwrap();
    near(camera.eye, scene.camera.eye, "eye");
    near(
        camera.forward,
        (scene.camera.look_at - scene.camera.eye).normalize(),
        "forward",
    );
    assert!((camera.fov_y_deg - scene.camera.fov_y_deg).abs() < 1e-3);
    assert!(camera.up.dot(Vec3::Y) > 0.9, "up {}", camera.up);
}

#[test]
fn an_explicit_mark_wins_over_a_guess() {
    // A mesh named "Screen" and one marked by extras: the extras decide.
    let mut marked = wall_quad("panel", -2.0);
    marked.extras = Some(json!({ "video": true }));
    let scene = GlbScene {
        meshes: vec![
            wall_quad("Screen", -3.0),
            marked,
            floor_quad("floor", Some(0)),
        ],
        materials: vec![metal(0.2)],
        ..GlbScene::default()
    };
    let imported = import(&scene).unwrap();
    let names: Vec<&str> = imported.screens.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["panel"]);
    assert!(
        imported.meshes.iter().any(|m| m.name == "Screen"),
        "the other is drawn as a mesh"
    );
    // The metallic floor is a mirror by its material, with its roughness.
    assert_eq!(imported.mirrors.len(), 1);
    assert_eq!(imported.mirrors[0].found_by, FoundBy::Material);
    assert!((imported.mirrors[0].roughness - 0.2).abs() < 1e-6);

    // Names given through the API beat both; a name no part has is noted.
    let options = ImportOptions {
        screens: vec!["Screen".to_string(), "nothing".to_string()],
        mirrors: Vec::new(),
    };
    let imported = import_gltf(&write_glb(&scene), &HashMap::new(), &options).unwrap();
    let names: Vec<&str> = imported.screens.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["Screen"]);
    assert_eq!(imported.screens[0].found_by, FoundBy::Named);
    assert!(
        imported.notes.iter().any(|n| n.contains("`nothing`")),
        "{:?}",
        imported.notes
    );

    // Without marks, the name decides; without one, nothing is a screen.
    let guessed = GlbScene {
        meshes: vec![wall_quad("TV video", -3.0), wall_quad("poster", -2.0)],
        ..GlbScene::default()
    };
    let imported = import(&guessed).unwrap();
    assert_eq!(imported.screens.len(), 1);
    assert_eq!(imported.screens[0].found_by, FoundBy::NameContains);
    let none = GlbScene {
        meshes: vec![wall_quad("poster", -2.0)],
        ..GlbScene::default()
    };
    assert!(import(&none).unwrap().screens.is_empty());
}

#[test]
fn a_screens_corners_follow_its_texture_coordinates_else_world_up() {
    let z = -2.0;
    let (bl, br, tr, tl) = (
        Vec3::new(-1.0, 1.0, z),
        Vec3::new(1.0, 1.0, z),
        Vec3::new(1.0, 2.0, z),
        Vec3::new(-1.0, 2.0, z),
    );
    // Without texture coordinates: +y up, seen from the front (+z).
    let mut plain = wall_quad("screen", z);
    plain.extras = Some(json!({ "video": true }));
    let imported = import(&GlbScene {
        meshes: vec![plain.clone()],
        ..GlbScene::default()
    })
    .unwrap();
    assert_eq!(imported.screens[0].corners, [tl, tr, br, bl]);
    // The video turned a quarter clockwise on the quad: its top-left is at the quad's
    // top-right corner, and so on round.
    let mut turned = plain;
    turned.uvs = vec![
        Vec2::new(1.0, 1.0), // bottom-left of the quad shows the video's bottom-right
        Vec2::new(1.0, 0.0), // bottom-right: the video's top-right
        Vec2::new(0.0, 0.0), // top-right: the video's top-left
        Vec2::new(0.0, 1.0), // top-left: the video's bottom-left
    ];
    let imported = import(&GlbScene {
        meshes: vec![turned],
        ..GlbScene::default()
    })
    .unwrap();
    assert_eq!(imported.screens[0].corners, [tr, br, bl, tl]);
}

#[test]
fn shapes_a_screen_or_a_mirror_cannot_have_are_refused_by_name() {
    let refused = |mesh: GlbMesh| {
        import(&GlbScene {
            meshes: vec![mesh],
            ..GlbScene::default()
        })
        .unwrap_err()
        .to_string()
    };
    // A screen whose corner is lifted off its plane by 5 cm.
    let mut bent = wall_quad("screen", -2.0);
    bent.positions[2].z += 0.05;
    let error = refused(bent);
    assert!(
        error.contains("screen `screen`") && error.contains("not planar"),
        "{error}"
    );
    // A trapezoid.
    let mut trapezoid = wall_quad("screen", -2.0);
    trapezoid.positions[2].x = 0.5;
    let error = refused(trapezoid);
    assert!(error.contains("not a parallelogram"), "{error}");
    // An L-shaped mirror: its triangles do not cover its hull.
    let l_shape = GlbMesh {
        name: "mirror".to_string(),
        positions: vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -2.0),
            Vec3::new(0.0, 0.0, -2.0),
        ],
        normals: vec![Vec3::Y; 6],
        uvs: Vec::new(),
        indices: vec![0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5],
        material: None,
        extras: Some(json!({ "mirror": { "roughness": 0.1 } })),
    };
    let error = refused(l_shape);
    assert!(
        error.contains("mirror `mirror`") && error.contains("not a convex polygon"),
        "{error}"
    );
}

#[test]
fn a_metallic_sphere_is_not_a_mirror() {
    // An octahedron of polished metal: smooth and metallic, but not planar.
    let p = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    let ball = GlbMesh {
        name: "ball".to_string(),
        positions: p.to_vec(),
        normals: p.to_vec(),
        uvs: Vec::new(),
        indices: vec![
            0, 2, 4, 4, 2, 1, 1, 2, 5, 5, 2, 0, 4, 3, 0, 1, 3, 4, 5, 3, 1, 0, 3, 5,
        ],
        material: Some(0),
        extras: None,
    };
    let imported = import(&GlbScene {
        meshes: vec![ball],
        materials: vec![metal(0.0)],
        ..GlbScene::default()
    })
    .unwrap();
    assert!(imported.mirrors.is_empty());
    assert_eq!(imported.meshes.len(), 1, "drawn as a mesh");
}

/// A .gltf with its buffer apart, a texture carrying the draft video extension, and a
/// required extension: the parts of the format the .glb writer does not write.
fn gltf_with(extra: serde_json::Value) -> (Vec<u8>, HashMap<String, Vec<u8>>) {
    let positions: [[f32; 3]; 4] = [[-1., 1., -2.], [1., 1., -2.], [1., 2., -2.], [-1., 2., -2.]];
    let indices: [u32; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin: Vec<u8> = bytemuck::cast_slice(&positions).to_vec();
    bin.extend_from_slice(bytemuck::cast_slice(&indices));
    let mut document = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "name": "panel", "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1, "material": 0 }] }],
        "materials": [{ "name": "display", "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }],
        "textures": [{ "source": 0, "extensions": { "KHR_texture_video": { "source": 0 } } }],
        "images": [{ "uri": "poster.png" }],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1., 1., -2.], "max": [1., 2., -2.] },
            { "bufferView": 1, "componentType": 5125, "count": 6, "type": "SCALAR" },
        ],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 48 },
            { "buffer": 0, "byteOffset": 48, "byteLength": 24 },
        ],
        "buffers": [{ "uri": "panel.bin", "byteLength": 72 }],
        "extensionsUsed": ["KHR_texture_video"],
    });
    for (key, value) in extra.as_object().unwrap() {
        document[key] = value.clone();
    }
    // The screen's poster, which the screen does not draw: bytes, never decoded.
    let files = HashMap::from([
        ("panel.bin".to_string(), bin),
        ("poster.png".to_string(), b"a poster".to_vec()),
    ]);
    (serde_json::to_vec(&document).unwrap(), files)
}

#[test]
fn a_gltf_with_its_files_a_video_texture_and_extensions_it_cannot_read() {
    let (text, files) = gltf_with(json!({}));
    agrees_with_the_gltf_crate(&text, &files);
    let imported = import_gltf(&text, &files, &ImportOptions::default()).unwrap();
    assert_eq!(imported.screens.len(), 1);
    assert_eq!(imported.screens[0].found_by, FoundBy::VideoTexture);
    assert_eq!(imported.materials[0].base_color_image, Some(0));

    let error = import_gltf(&text, &HashMap::new(), &ImportOptions::default())
        .unwrap_err()
        .to_string();
    assert!(error.contains("panel.bin"), "{error}");

    // URIs as exporters write them: percent-encoded, or in a folder, given by file name.
    for (uri, name) in [
        ("my%20panel.bin", "my panel.bin"),
        ("buffers/panel.bin", "panel.bin"),
    ] {
        let (text, mut files) = gltf_with(json!({ "buffers": [{ "uri": uri, "byteLength": 72 }] }));
        let bin = files.remove("panel.bin").unwrap();
        files.insert(name.to_string(), bin);
        let imported = import_gltf(&text, &files, &ImportOptions::default());
        assert!(
            imported.is_ok(),
            "{uri} given as {name:?}: {:?}",
            imported.err()
        );
    }

    let (text, files) = gltf_with(json!({
        "extensionsUsed": ["KHR_texture_video", "KHR_draco_mesh_compression"],
        "extensionsRequired": ["KHR_draco_mesh_compression"],
    }));
    let error = import_gltf(&text, &files, &ImportOptions::default())
        .unwrap_err()
        .to_string();
    assert!(error.contains("KHR_draco_mesh_compression"), "{error}");

    let error = import_gltf(
        b"{\"asset\": 3}",
        &HashMap::new(),
        &ImportOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(error.starts_with("not a glTF 2.0 file"), "{error}");
}

/// The parts of glTF the .glb writer does not use, read as the `gltf` crate reads them: a
/// parent with translation, rotation and scale over a child with a matrix, an interleaved
/// buffer view (positions and normals in one stride), 16-bit indices, texture coordinates as
/// normalised bytes, and a primitive without indices.
#[test]
fn our_reader_reads_transforms_strides_and_packed_data_as_the_gltf_crate_does() {
    // Interleaved: position (12 bytes) and normal (12 bytes), stride 24; four vertices.
    let quad: [[f32; 6]; 4] = [
        [0., 0., 0., 0., 0., 1.],
        [1., 0., 0., 0., 0., 1.],
        [1., 1., 0., 0., 0., 1.],
        [0., 1., 0., 0., 0., 1.],
    ];
    let mut bin: Vec<u8> = bytemuck::cast_slice(&quad).to_vec(); // 96 bytes
    bin.extend_from_slice(bytemuck::cast_slice(&[0u16, 1, 2, 0, 2, 3])); // 12 bytes at 96
    bin.extend_from_slice(&[0, 0, 255, 0, 255, 255, 0, 255]); // uv bytes at 108
    let document = json!({
        "asset": { "version": "2.0" },
        "scenes": [{ "nodes": [0] }],
        "nodes": [
            { "name": "parent", "translation": [1.0, 2.0, -3.0], "rotation": [0.0, 0.3826834, 0.0, 0.9238795], "scale": [2.0, 2.0, 2.0], "children": [1] },
            { "name": "child", "mesh": 0, "matrix": [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.0, 0.25, 1.0] },
        ],
        "meshes": [{ "primitives": [
            { "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 3 }, "indices": 2 },
            { "attributes": { "POSITION": 4 } },
        ] }],
        "accessors": [
            { "bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0., 0., 0.], "max": [1., 1., 0.] },
            { "bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 4, "type": "VEC3" },
            { "bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR" },
            { "bufferView": 2, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC2" },
            { "bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0., 0., 0.], "max": [1., 1., 0.] },
        ],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 96, "byteStride": 24 },
            { "buffer": 0, "byteOffset": 96, "byteLength": 12 },
            { "buffer": 0, "byteOffset": 108, "byteLength": 8 },
        ],
        "buffers": [{ "uri": "packed.bin", "byteLength": 116 }],
    });
    let text = serde_json::to_vec(&document).unwrap();
    let files = HashMap::from([("packed.bin".to_string(), bin)]);
    agrees_with_the_gltf_crate(&text, &files);
    let meshes = video_reflection::scene::gltf::read_triangles(&text, &files).unwrap();
    assert_eq!(meshes.len(), 2);
    // Not vacuous: the transforms moved the quad, the bytes became (1, 1) at the far corner.
    assert!(meshes[0].positions[0].distance(Vec3::ZERO) > 1.0);
    assert_eq!(meshes[0].uvs[2], Vec2::new(1.0, 1.0));
    assert_eq!(meshes[1].indices, [0, 1, 2]);
}

/// Each bad input a user may give is refused with an error that names the problem, and none
/// panics: not glTF, a .glb cut short, glTF 1.0, extensions that change the triangles
/// (meshopt, KTX2), a position that is not a number, coordinates too large to draw, more
/// vertices than a scene may have (claimed by one accessor, or reached by one mesh instanced
/// by two nodes: refused from the accessors' counts, before those triangles are read), more
/// indices than that many vertices may have, no screen, a .gltf without its image, a texture
/// naming no image, an image outside the buffers. (A .gltf without its buffer, Draco and data:
/// URIs: the test above. A file without a mirror is drawn: its own test.)
#[test]
fn every_bad_input_is_refused_by_name_and_nothing_panics() {
    let refusal = |bytes: &[u8], files: &HashMap<String, Vec<u8>>| {
        let outcome = std::panic::catch_unwind(|| {
            import_gltf(bytes, files, &ImportOptions::default())
                .and_then(|imported| imported.to_scene().map(|_| ()))
        });
        match outcome {
            Ok(Ok(())) => panic!("accepted"),
            Ok(Err(error)) => error.to_string(),
            Err(_) => panic!("panicked"),
        }
    };
    let none = HashMap::new();
    let paper_room = committed_paper_room();
    let (one_oh, files_10) = gltf_with(json!({ "asset": { "version": "1.0" } }));
    let (meshopt, files_m) = gltf_with(json!({
        "extensionsUsed": ["EXT_meshopt_compression"],
        "extensionsRequired": ["EXT_meshopt_compression"],
    }));
    let (basisu, files_b) = gltf_with(json!({
        "extensionsUsed": ["KHR_texture_basisu"],
        "extensionsRequired": ["KHR_texture_basisu"],
    }));
    let accessor = |count: u64| {
        json!([
            { "bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3", "min": [-1., 1., -2.], "max": [1., 2., -2.] },
            { "bufferView": 1, "componentType": 5125, "count": 6, "type": "SCALAR" },
        ])
    };
    let (claimed, files_c) = gltf_with(json!({ "accessors": accessor(4_000_001) }));
    // 2,500,000 real vertices (zeros), read for the first node; the second would double them.
    let (instanced, mut files_i) = gltf_with(json!({
        "accessors": accessor(2_500_000),
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 30_000_000 },
            { "buffer": 0, "byteOffset": 30_000_000, "byteLength": 24 },
        ],
        "buffers": [{ "uri": "panel.bin", "byteLength": 30_000_024 }],
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [{ "name": "panel", "mesh": 0 }, { "name": "again", "mesh": 0 }],
    }));
    let mut bin = vec![0_u8; 30_000_000];
    bin.extend(bytemuck::cast_slice(&[0_u32, 1, 2, 0, 2, 3]));
    files_i.insert("panel.bin".to_string(), bin);
    // A quad's 4 vertices with 48,000,003 indices claimed: refused from the count.
    let (corners, files_x) = gltf_with(json!({
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1., 1., -2.], "max": [1., 2., -2.] },
            { "bufferView": 1, "componentType": 5125, "count": 48_000_003_u64, "type": "SCALAR" },
        ],
    }));
    let floor = floor_quad("floor", Some(0));
    let mirror_only = GlbScene {
        meshes: vec![floor.clone()],
        materials: vec![metal(0.0)],
        ..GlbScene::default()
    };
    let (no_image_file, files_p) = with_a_textured_wall(json!({ "uri": "wall.png" }), 1);
    let (no_image, files_n) = with_a_textured_wall(json!({ "uri": "wall.png" }), 5);
    let (image_outside, files_o) =
        with_a_textured_wall(json!({ "bufferView": 7, "mimeType": "image/png" }), 1);
    let mut not_a_number = mirror_only.clone();
    not_a_number.meshes.push(wall_quad("screen", -2.0));
    not_a_number.meshes[1].positions[2].x = f32::NAN;
    let mut bad_uv = not_a_number.clone();
    bad_uv.meshes[1].positions[2].x = 1.0;
    bad_uv.meshes.push(GlbMesh {
        uvs: vec![Vec2::new(f32::NAN, 0.0); 4],
        ..wall_quad("wall", -3.0)
    });
    let mut far_away = mirror_only.clone();
    far_away.meshes.push(wall_quad("screen", -2.0));
    // The screen a million kilometres off: each number finite, too large to draw in f32.
    for p in &mut far_away.meshes[1].positions {
        p.z -= 1e9;
    }
    // (what, the file, its other files, what the error must say)
    type Case<'a> = (&'a str, Vec<u8>, &'a HashMap<String, Vec<u8>>, &'a str);
    let cases: Vec<Case> = vec![
        (
            "not glTF",
            b"a video, not a scene".to_vec(),
            &none,
            "not a glTF 2.0 file",
        ),
        (
            "a .glb cut short",
            paper_room[..200].to_vec(),
            &none,
            "not a glTF 2.0 file",
        ),
        (
            "glTF 1.0",
            one_oh,
            &files_10,
            "asset.version is \"1.0\", not 2.x",
        ),
        (
            "meshopt",
            meshopt,
            &files_m,
            "requires the glTF extension EXT_meshopt_compression",
        ),
        (
            "KTX2",
            basisu,
            &files_b,
            "requires the glTF extension KHR_texture_basisu",
        ),
        (
            "claimed vertices",
            claimed,
            &files_c,
            "at least 4000001 vertices, more than the 4000000",
        ),
        (
            "instanced vertices",
            instanced,
            &files_i,
            "at least 5000000 vertices, more than the 4000000",
        ),
        (
            "claimed indices",
            corners,
            &files_x,
            "at least 48000003 triangle corners (indices), more than the 48000000",
        ),
        (
            "a missing image",
            no_image_file,
            &files_p,
            "image 1 (wall.png) is not among the files given",
        ),
        (
            "a texture of no image",
            no_image,
            &files_n,
            "image 5: a material's base colour texture names it, and the file has no such image",
        ),
        (
            "an image outside the buffers",
            image_outside,
            &files_o,
            "image 1: buffer view 7 names no buffer of the file",
        ),
        (
            "no screen",
            write_glb(&mirror_only),
            &none,
            "no screen found",
        ),
        (
            "NaN",
            write_glb(&not_a_number),
            &none,
            "mesh `screen`: a position is not a finite number",
        ),
        (
            "NaN texture coordinate",
            write_glb(&bad_uv),
            &none,
            "mesh `wall`: a texture coordinate is not a finite number",
        ),
        (
            "far away",
            write_glb(&far_away),
            &none,
            "mesh `screen`: a position (-1.000e0, 1.000e0, -1.000e9) lies beyond the 1e7 units",
        ),
    ];
    for (what, bytes, files, expected) in cases {
        let error = refusal(&bytes, files);
        println!("{what}: {error}");
        assert!(
            error.contains(expected),
            "{what}: {error:?} does not say {expected:?}"
        );
    }
}

/// `gltf_with`'s screen and, a metre behind it, a wall whose base colour texture shows image
/// `source` of `[the screen's poster, image]`: a drawn solid's image, which the import needs
/// (the files hold the poster and the buffer, not `wall.png`).
fn with_a_textured_wall(
    image: serde_json::Value,
    source: u64,
) -> (Vec<u8>, HashMap<String, Vec<u8>>) {
    gltf_with(json!({
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [{ "name": "panel", "mesh": 0 }, { "name": "wall", "mesh": 1, "translation": [0.0, 0.0, -1.0] }],
        "meshes": [
            { "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1, "material": 0 }] },
            { "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1, "material": 1 }] },
        ],
        "materials": [
            { "name": "display", "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } },
            { "name": "plaster", "pbrMetallicRoughness": { "baseColorTexture": { "index": 1 } } },
        ],
        "textures": [
            { "source": 0, "extensions": { "KHR_texture_video": { "source": 0 } } },
            { "source": source },
        ],
        "images": [{ "uri": "poster.png" }, image],
    }))
}

/// The showroom's walls carry two PNG images of the file. They are listed without the meshes
/// being read (`read_images`, what a page decodes before it imports), with the bytes the
/// `gltf` crate finds for them; decoded by the lab's decoder, they are the scene's base colour
/// images, each wall's vertices naming its own with the file's texture coordinates. An image
/// the platform cannot decode is named in the notes and its walls show their colour factor.
#[test]
fn base_colour_images_are_read_decoded_and_named_by_the_walls() {
    use video_reflection::scene::gltf::read_images;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/www/scenes/showroom.glb");
    let bytes = std::fs::read(path).unwrap();
    let none = HashMap::new();
    let listed = read_images(&bytes, &none).unwrap();
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = gltf.blob.as_deref().unwrap();
    let judged: Vec<&[u8]> = gltf
        .images()
        .map(|image| match image.source() {
            gltf::image::Source::View { view, .. } => {
                &blob[view.offset()..view.offset() + view.length()]
            }
            gltf::image::Source::Uri { .. } => panic!("the showroom embeds its images"),
        })
        .collect();
    assert_eq!(listed.len(), 2);
    for (image, expected) in listed.iter().zip(&judged) {
        assert_eq!(image.mime_type.as_deref(), Some("image/png"));
        assert!(
            image.bytes == *expected,
            "image {}: the gltf crate's bytes",
            image.index
        );
    }

    let (scene, notes) = video_reflection_lab::scene_file::scene_from_gltf(&bytes, &none).unwrap();
    assert!(notes.iter().all(|n| !n.contains("image")), "{notes:?}");
    let solids = scene.imported.clone().unwrap();
    let sides: Vec<(u32, u32)> = solids.images.iter().map(|i| (i.width, i.height)).collect();
    let layer = |name: &str| {
        let object = solids.objects.iter().find(|o| o.name == name).unwrap();
        let layer = object.vertices[0].image;
        assert!(
            object.vertices.iter().all(|v| v.image == layer),
            "{name}: one image"
        );
        (layer, object)
    };
    let (back, _) = layer("back wall");
    let (left, left_wall) = layer("left wall");
    assert_eq!(
        layer("right wall").0,
        left,
        "the side walls share their image"
    );
    assert_eq!(layer("stand 1").0, 0, "a stand has no image");
    assert_eq!(sides[back as usize - 1], (32, 32), "the back wall's tiles");
    assert_eq!(sides[left as usize - 1], (64, 64), "the side walls' panels");
    // The left wall, 8 m by 3.5 m, one copy of its image a metre.
    let most = left_wall
        .vertices
        .iter()
        .fold(Vec2::ZERO, |m, v| m.max(Vec2::from(v.uv)));
    assert!(most.abs_diff_eq(Vec2::new(8.0, 3.5), 1e-5), "{most}");

    // The images of what is not drawn are not needed: the screen's poster may be missing.
    let (file, mut files) = gltf_with(json!({}));
    files.remove("poster.png");
    let imported = import_gltf(&file, &files, &ImportOptions::default()).unwrap();
    assert!(
        imported.images.is_empty(),
        "the screen's poster is not drawn"
    );
    let (file, files) = with_a_textured_wall(json!({ "uri": "wall.png" }), 1);
    let listed = read_images(&file, &files).unwrap();
    assert_eq!(
        listed.len(),
        1,
        "the page is given what is found, the poster"
    );

    // What of a texture is not applied is said: its transform, a second set of coordinates.
    for (texture, said) in [
        (
            json!({ "index": 0, "extensions": { "KHR_texture_transform": { "scale": [2.0, 2.0] } } }),
            "material `display`: its KHR_texture_transform is not applied",
        ),
        (
            json!({ "index": 0, "texCoord": 1 }),
            "material `display`: it reads a second set of texture coordinates; the first is used",
        ),
    ] {
        let (file, files) = gltf_with(
            json!({ "materials": [{ "name": "display", "pbrMetallicRoughness": { "baseColorTexture": texture } }] }),
        );
        let imported = import_gltf(&file, &files, &ImportOptions::default()).unwrap();
        assert!(
            imported.notes.iter().any(|n| n == said),
            "{:?}",
            imported.notes
        );
    }
    let (file, files) = gltf_with(json!({
        "samplers": [{ "wrapS": 33071 }],
        "textures": [{ "source": 0, "sampler": 0 }],
    }));
    let imported = import_gltf(&file, &files, &ImportOptions::default()).unwrap();
    let said = "material `display`: its sampler's clamped or mirrored wrapping, or nearest filtering, is not applied: it repeats, filtered linearly";
    assert!(
        imported.notes.iter().any(|n| n == said),
        "{:?}",
        imported.notes
    );

    let mut imported = import_gltf(&bytes, &none, &ImportOptions::default()).unwrap();
    imported.decode_images(|_| Err("refused by the test".to_string()));
    let (scene, notes) = imported.to_scene().unwrap();
    let named: Vec<&String> = notes
        .iter()
        .filter(|n| n.contains("refused by the test"))
        .collect();
    assert_eq!(named.len(), 2, "{notes:?}");
    assert!(named[0].starts_with("image `image 0` is not drawn (refused by the test): its materials show their base colour factor"));
    let solids = scene.imported.unwrap();
    assert!(solids.images.is_empty());
    assert!(solids
        .objects
        .iter()
        .all(|o| o.vertices.iter().all(|v| v.image == 0)));
}

/// The layers every base colour image becomes: one square side for all (the largest image's,
/// rounded up to a power of two, at most `MAX_LAYER_SIDE`, halved until all fit in
/// `MAX_LAYER_BYTES`), layer 0 white, every mip level; an image shrunk is averaged (no
/// aliasing), an image grown is blended; sampled repeating.
#[test]
fn base_colour_layers_share_one_side_with_white_first_and_every_level() {
    use video_reflection::scene::{
        srgb_to_linear, BaseColourLayers, Rgba8Image, MAX_LAYER_BYTES, MAX_LAYER_SIDE,
    };
    let red = Rgba8Image::new(3, 5, [200, 0, 0, 255].repeat(15)).unwrap();
    let wide = Rgba8Image::new(300, 100, vec![90; 300 * 100 * 4]).unwrap();
    let layers = BaseColourLayers::new(&[red, wide]);
    assert_eq!((layers.side, layers.layer_count), (512, 3));
    assert_eq!(layers.levels.len(), 10, "512 down to 1");
    for (level, texels) in layers.levels.iter().enumerate() {
        let side = 512 >> level;
        assert_eq!(texels.len(), 4 * side * side * 3, "level {level}");
        let layer = |i: usize| &texels[i * 4 * side * side..(i + 1) * 4 * side * side];
        assert!(
            layer(0).iter().all(|&b| b == 255),
            "level {level}: layer 0 white"
        );
        assert!(
            layer(1).chunks_exact(4).all(|t| t == [200, 0, 0, 255]),
            "level {level}: a uniform image stays itself"
        );
    }
    for uv in [
        Vec2::new(0.3, 0.6),
        Vec2::new(-0.3, 7.25),
        Vec2::new(1.0, 0.0),
    ] {
        let sampled = layers.sample(1, uv);
        assert!(
            (sampled.x - srgb_to_linear(200)).abs() < 1e-6 && sampled.y == 0.0,
            "{uv}: {sampled}"
        );
    }
    assert!(
        Rgba8Image::new(2, 2, vec![0; 15]).is_none() && Rgba8Image::new(0, 1, vec![]).is_none(),
        "pixels that do not fill the size are refused"
    );

    // Black and white columns, shrunk from 2048 to the largest side: each texel the mean of
    // two columns in linear light (sRGB 188), where sampling one column would alias to 0 or 255.
    let columns: Vec<u8> = (0..2048 * 2048)
        .flat_map(|i| if i % 2 == 0 { [0, 0, 0, 255] } else { [255; 4] })
        .collect();
    let shrunk = BaseColourLayers::new(&[Rgba8Image::new(2048, 2048, columns).unwrap()]);
    assert_eq!(shrunk.side, MAX_LAYER_SIDE);
    let first = &shrunk.levels[0][4 * (MAX_LAYER_SIDE * MAX_LAYER_SIDE) as usize..];
    assert!(
        first.chunks_exact(4).all(|t| t[..3] == [188, 188, 188]),
        "averaged, not aliased"
    );

    // Sixteen 1024 x 1024 images and the white layer are 68 MiB, over the 64: the side halves.
    let grey = Rgba8Image::new(1024, 1024, vec![128; 1024 * 1024 * 4]).unwrap();
    let many = BaseColourLayers::new(&vec![grey; 16]);
    assert_eq!(many.side, MAX_LAYER_SIDE / 2);
    assert!(many.levels[0].len() <= MAX_LAYER_BYTES);
}

/// A file without a mirror (a screen and a wall behind it, on no floor) is drawn without a
/// reflection, as the issue asks, not refused: the notes say how to mark one, only `none`
/// draws it (every other method declines, saying why), and the floor the renderer needs is a
/// placeholder neither drawn nor traced: `none` draws the truth of the file's own triangles.
/// Measured 0.006 of 255 over the frame; with the placeholder drawn (a metre below the wall,
/// seen under it) it is 5.4.
#[test]
fn a_file_without_a_mirror_is_drawn_without_a_reflection() {
    let grey = GlbMaterial {
        name: "plain".to_string(),
        base_color: [0.5, 0.5, 0.5, 1.0],
        roughness: 1.0,
        ..GlbMaterial::default()
    };
    let mut back = quad(
        "back wall",
        [
            Vec3::new(-3.0, 0.0, -2.5),
            Vec3::new(3.0, 0.0, -2.5),
            Vec3::new(3.0, 3.0, -2.5),
            Vec3::new(-3.0, 3.0, -2.5),
        ],
        Vec::new(),
        Some(0),
    );
    back.name = "back wall".to_string();
    let file = GlbScene {
        meshes: vec![wall_quad("screen", -2.0), back],
        materials: vec![grey],
        ..GlbScene::default()
    };
    let imported = import(&file).unwrap();
    assert!(imported.mirrors.is_empty());
    let (mut scene, notes) = imported.to_scene().unwrap();
    assert!(scene.mirror_absent);
    assert!(
        notes
            .iter()
            .any(|n| n.starts_with("no mirror found: the scene is drawn without a reflection")),
        "{notes:?}"
    );
    let solids = scene.imported.as_ref().unwrap();
    assert_eq!(solids.objects.len(), 1, "the wall is the one solid");
    for method in Method::all() {
        let declines = method.declines(&scene);
        assert_eq!(
            declines.is_none(),
            method == Method::NONE,
            "{method}: {declines:?}"
        );
    }
    scene.camera.eye = Vec3::new(0.5, 1.6, 4.0);
    scene.camera.look_at = Vec3::new(0.0, 0.8, -2.0);
    let size = (320, 200);
    let pattern = test_pattern::frame_rgba(37, common::PATTERN.0, common::PATTERN.1);
    let video = VideoFrame {
        width: common::PATTERN.0,
        height: common::PATTERN.1,
        rgba: &pattern,
    };
    let truth = ReferenceScene::new(&scene).unwrap().render(size, &video);
    let mut renderer = common::pattern_renderer(scene.clone());
    renderer.set_method(Method::NONE);
    let drawn = render_to_rgba(&mut renderer, size).unwrap();
    let everywhere = vec![true; (size.0 * size.1) as usize];
    let difference = mean_abs_difference(&truth, &drawn, &everywhere);
    println!("no mirror: none against the truth, {difference:.3} of 255 over the frame");
    assert!(
        difference <= 1.0,
        "none draws the file as it is: {difference:.3}"
    );
}

/// A file of more screens than a scene may have (255: the geometric method's 8-bit stencil
/// marks) is refused by name, saying how many it found; one of 255 is drawn with them all,
/// over its one mirror. With the wall mirror too, those 255 screens make 510 reflections, and
/// the file is refused saying so.
#[test]
fn a_file_of_more_than_255_screens_is_refused_by_name() {
    // The showroom's two screens and `count - 2` copies of its main one; the wall mirror
    // unmarked (its material is metal, but the floor's extras mark the mirrors).
    let with_screens_and = |count: usize, wall_mirror: bool| {
        let mut scene = showroom();
        if !wall_mirror {
            for mesh in scene.meshes.iter_mut().filter(|m| m.name == "wall mirror") {
                mesh.extras = None;
            }
        }
        let main = scene
            .meshes
            .iter()
            .find(|m| m.name == "Screen main")
            .expect("the showroom's screen")
            .clone();
        // Copies a centimetre apart, towards the room: each a screen of its own.
        for i in 1..count - 1 {
            let mut copy = main.clone();
            copy.name = format!("Screen {i}");
            for p in &mut copy.positions {
                p.z += 0.01 * i as f32 / count as f32;
            }
            scene.meshes.push(copy);
        }
        import(&scene).unwrap()
    };
    let with_screens = |count: usize| with_screens_and(count, false);
    let imported = with_screens(256);
    let error = imported.to_scene().unwrap_err().to_string();
    assert!(
        error.contains("256 screens found") && error.contains("255"),
        "{error}"
    );
    let (scene, _) = with_screens(255).to_scene().unwrap();
    assert_eq!(scene.screens().count(), 255);
    assert!(!scene.has_other_mirrors());
    let error = with_screens_and(255, true)
        .to_scene()
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("255 screens times 2 mirrors make 510 reflections"),
        "{error}"
    );
}
