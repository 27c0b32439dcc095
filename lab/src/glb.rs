//! Writes glTF 2.0 binary files (.glb): the sample scenes (`scenes` binary) and the scenes the
//! import tests read. Triangles in world space, one node per mesh, base-colour materials, the
//! screen and mirror marks as extras, a directional light and a camera. The document is
//! glTF's JSON as the specification spells it; the Khronos validator checks what this writes
//! (`make test`, tests/scenes/validate.mjs).

use glam::{Vec2, Vec3};
use serde_json::{json, Value};

/// One mesh, drawn by a node of the same name.
#[derive(Debug, Clone, Default)]
pub struct GlbMesh {
    pub name: String,
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    /// Texture coordinates, glTF's (0, 0) the image's top-left; none where empty.
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
    pub material: Option<usize>,
    /// The node's `extras`, e.g. `{"video": true}` or `{"mirror": {"roughness": 0.2}}`.
    pub extras: Option<Value>,
}

/// A metallic-roughness material: a base colour, and an image that multiplies it.
#[derive(Debug, Clone, Default)]
pub struct GlbMaterial {
    pub name: String,
    /// Linear RGBA.
    pub base_color: [f32; 4],
    /// Into [`GlbScene::images`], through a texture of glTF's default (repeating) sampler.
    pub base_color_image: Option<usize>,
    pub metallic: f32,
    pub roughness: f32,
}

/// A perspective camera at `eye` looking at `look_at`, world +y up.
#[derive(Debug, Clone)]
pub struct GlbCamera {
    pub eye: Vec3,
    pub look_at: Vec3,
    pub fov_y_deg: f32,
    pub near: f32,
    pub far: f32,
}

/// What a file holds.
#[derive(Debug, Clone, Default)]
pub struct GlbScene {
    pub meshes: Vec<GlbMesh>,
    pub materials: Vec<GlbMaterial>,
    /// PNG files, embedded in the binary chunk.
    pub images: Vec<Vec<u8>>,
    /// Towards a directional light (`KHR_lights_punctual`), if any.
    pub light_direction: Option<Vec3>,
    pub camera: Option<GlbCamera>,
    /// The asset's copyright line.
    pub copyright: Option<String>,
}

/// Appends `bytes` to `bin`, 4-byte aligned as accessors need; returns the offset.
fn push_aligned(bin: &mut Vec<u8>, bytes: &[u8]) -> usize {
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let offset = bin.len();
    bin.extend_from_slice(bytes);
    offset
}

/// The rotation (x, y, z, w) that turns a node's -z towards `forward` with its +y as near
/// world +y as can be.
fn look_rotation(forward: Vec3) -> [f32; 4] {
    let back = -forward.normalize();
    let right = Vec3::Y.cross(back).try_normalize().unwrap_or(Vec3::X);
    let up = back.cross(right);
    glam::Quat::from_mat3(&glam::Mat3::from_cols(right, up, back))
        .normalize()
        .to_array()
}

/// The .glb bytes of `scene`.
pub fn write_glb(scene: &GlbScene) -> Vec<u8> {
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut add = |bin: &mut Vec<u8>, bytes: &[u8], target: u32, accessor: Value| {
        let offset = push_aligned(bin, bytes);
        views.push(json!({ "buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target }));
        let mut accessor = accessor;
        accessor["bufferView"] = json!(views.len() - 1);
        accessors.push(accessor);
        accessors.len() - 1
    };
    const ARRAY_BUFFER: u32 = 34962;
    const ELEMENT_ARRAY_BUFFER: u32 = 34963;
    let mut meshes = Vec::new();
    let mut nodes = Vec::new();
    for mesh in &scene.meshes {
        let (low, high) = mesh.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let count = mesh.positions.len();
        let position = add(
            &mut bin,
            bytemuck::cast_slice(&mesh.positions),
            ARRAY_BUFFER,
            json!({ "componentType": 5126, "count": count, "type": "VEC3", "min": low.to_array(), "max": high.to_array() }),
        );
        let mut attributes = json!({ "POSITION": position });
        if !mesh.normals.is_empty() {
            attributes["NORMAL"] = json!(add(
                &mut bin,
                bytemuck::cast_slice(&mesh.normals),
                ARRAY_BUFFER,
                json!({ "componentType": 5126, "count": count, "type": "VEC3" }),
            ));
        }
        if !mesh.uvs.is_empty() {
            attributes["TEXCOORD_0"] = json!(add(
                &mut bin,
                bytemuck::cast_slice(&mesh.uvs),
                ARRAY_BUFFER,
                json!({ "componentType": 5126, "count": count, "type": "VEC2" }),
            ));
        }
        let indices = add(
            &mut bin,
            bytemuck::cast_slice(&mesh.indices),
            ELEMENT_ARRAY_BUFFER,
            json!({ "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR" }),
        );
        let mut primitive = json!({ "attributes": attributes, "indices": indices, "mode": 4 });
        if let Some(material) = mesh.material {
            primitive["material"] = json!(material);
        }
        meshes.push(json!({ "name": mesh.name, "primitives": [primitive] }));
        let mut node = json!({ "name": mesh.name, "mesh": meshes.len() - 1 });
        if let Some(extras) = &mesh.extras {
            node["extras"] = extras.clone();
        }
        nodes.push(node);
    }
    let mut extensions_used = Vec::new();
    let mut extensions = json!({});
    if let Some(direction) = scene.light_direction {
        extensions_used.push("KHR_lights_punctual");
        extensions["KHR_lights_punctual"] =
            json!({ "lights": [{ "name": "sun", "type": "directional" }] });
        nodes.push(json!({
            "name": "sun",
            "rotation": look_rotation(-direction),
            "extensions": { "KHR_lights_punctual": { "light": 0 } },
        }));
    }
    let mut cameras = Vec::new();
    if let Some(camera) = &scene.camera {
        cameras.push(json!({
            "name": "camera",
            "type": "perspective",
            "perspective": { "yfov": camera.fov_y_deg.to_radians(), "znear": camera.near, "zfar": camera.far, "aspectRatio": 16.0 / 9.0 },
        }));
        nodes.push(json!({
            "name": "camera",
            "camera": 0,
            "translation": camera.eye.to_array(),
            "rotation": look_rotation(camera.look_at - camera.eye),
        }));
    }
    let materials: Vec<Value> = scene
        .materials
        .iter()
        .map(|m| {
            let mut pbr = json!({ "baseColorFactor": m.base_color, "metallicFactor": m.metallic, "roughnessFactor": m.roughness });
            if let Some(image) = m.base_color_image {
                pbr["baseColorTexture"] = json!({ "index": image });
            }
            json!({ "name": m.name, "pbrMetallicRoughness": pbr })
        })
        .collect();
    // Texture i shows image i.
    let images: Vec<Value> = scene
        .images
        .iter()
        .map(|png| {
            let offset = push_aligned(&mut bin, png);
            views.push(json!({ "buffer": 0, "byteOffset": offset, "byteLength": png.len() }));
            json!({ "bufferView": views.len() - 1, "mimeType": "image/png" })
        })
        .collect();
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let mut asset =
        json!({ "version": "2.0", "generator": "video-reflection lab (lab/src/glb.rs)" });
    if let Some(copyright) = &scene.copyright {
        asset["copyright"] = json!(copyright);
    }
    let mut document = json!({
        "asset": asset,
        "scene": 0,
        "scenes": [{ "nodes": (0..nodes.len()).collect::<Vec<_>>() }],
        "nodes": nodes,
        "meshes": meshes,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{ "byteLength": bin.len() }],
    });
    if !materials.is_empty() {
        document["materials"] = json!(materials);
    }
    if !images.is_empty() {
        const LINEAR: u32 = 9729;
        const LINEAR_MIPMAP_LINEAR: u32 = 9987;
        const REPEAT: u32 = 10497;
        document["textures"] = json!((0..images.len())
            .map(|i| json!({ "source": i, "sampler": 0 }))
            .collect::<Vec<_>>());
        document["samplers"] = json!([{ "magFilter": LINEAR, "minFilter": LINEAR_MIPMAP_LINEAR, "wrapS": REPEAT, "wrapT": REPEAT }]);
        document["images"] = json!(images);
    }
    if !cameras.is_empty() {
        document["cameras"] = json!(cameras);
    }
    if !extensions_used.is_empty() {
        document["extensionsUsed"] = json!(extensions_used);
        document["extensions"] = extensions;
    }
    let mut json_bytes = serde_json::to_vec(&document).expect("a JSON value serialises");
    // Chunks are 4-byte aligned: the JSON with spaces, the binary with zeros.
    while json_bytes.len() % 4 != 0 {
        json_bytes.push(b' ');
    }
    let length = 12 + 8 + json_bytes.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(length);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(length as u32).to_le_bytes());
    for (kind, chunk) in [(b"JSON", &json_bytes), (b"BIN\0", &bin)] {
        out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
        out.extend_from_slice(kind);
        out.extend_from_slice(chunk);
    }
    out
}

/// A scene description as a glTF scene: each solid (wall, bench, pillar) its own mesh and
/// material, the screen a quad marked `{"video": true}` with the video's texture coordinates,
/// the floor a quad marked `{"mirror": {"roughness": r}}`, the light and the camera. Importing
/// it gives back the scene's triangles, screen, floor, light and camera (tests/scene_import.rs).
pub fn from_scene(scene: &video_reflection::Scene) -> GlbScene {
    let meshes_of_scene = scene.meshes();
    let solids = &meshes_of_scene.solids;
    let kinds = std::iter::repeat_n("wall", 3)
        .chain(std::iter::repeat_n("bench", scene.benches.len()))
        .chain(std::iter::repeat_n("pillar", scene.pillars.len()));
    let mut out = GlbScene {
        copyright: Some("CC0 1.0: generated by the video-reflection lab".to_string()),
        light_direction: Some(scene.light.direction.normalize()),
        camera: Some(GlbCamera {
            eye: scene.camera.eye,
            look_at: scene.camera.look_at,
            fov_y_deg: scene.camera.fov_y_deg,
            near: scene.camera.near,
            far: scene.camera.far,
        }),
        ..GlbScene::default()
    };
    let mut first_vertex = 0u32;
    for (i, (object, kind)) in meshes_of_scene.objects.iter().zip(kinds).enumerate() {
        let vertices =
            &solids.vertices[first_vertex as usize..(first_vertex + object.vertex_count) as usize];
        let color = vertices.first().map_or([1.0; 3], |v| v.color);
        out.materials.push(GlbMaterial {
            name: format!("{kind} {i}"),
            base_color: [color[0], color[1], color[2], 1.0],
            metallic: 0.0,
            roughness: 1.0,
            base_color_image: None,
        });
        out.meshes.push(GlbMesh {
            name: format!("{kind} {i}"),
            positions: vertices.iter().map(|v| Vec3::from(v.position)).collect(),
            normals: vertices.iter().map(|v| Vec3::from(v.normal)).collect(),
            uvs: Vec::new(),
            indices: solids.indices[object.indices.start as usize..object.indices.end as usize]
                .iter()
                .map(|&index| index - first_vertex)
                .collect(),
            material: Some(out.materials.len() - 1),
            extras: None,
        });
        first_vertex += object.vertex_count;
    }
    out.materials.push(GlbMaterial {
        name: "screen".to_string(),
        base_color: [1.0; 4],
        metallic: 0.0,
        roughness: 1.0,
        base_color_image: None,
    });
    let screen_material = out.materials.len() - 1;
    for (i, &[tl, tr, br, bl]) in meshes_of_scene.screens.iter().enumerate() {
        let facing = (bl - tl).cross(tr - tl).normalize();
        out.meshes.push(GlbMesh {
            // The first keeps the name it always had.
            name: if i == 0 {
                "screen".to_string()
            } else {
                format!("screen {i}")
            },
            positions: vec![tl, tr, br, bl],
            normals: vec![facing; 4],
            uvs: vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0),
            ],
            // Counter-clockwise seen from the front.
            indices: vec![0, 3, 2, 0, 2, 1],
            material: Some(screen_material),
            extras: Some(json!({ "video": true })),
        });
    }
    for (i, (mirror, corners)) in scene.mirrors().zip(&meshes_of_scene.mirrors).enumerate() {
        // The floor keeps the names it always had.
        let name = if i == 0 {
            "floor".to_string()
        } else {
            format!("mirror {i}")
        };
        out.materials.push(GlbMaterial {
            name: name.clone(),
            base_color: mirror.color.extend(1.0).to_array(),
            metallic: 0.0,
            roughness: 1.0,
            base_color_image: None,
        });
        out.meshes.push(GlbMesh {
            name,
            positions: corners.to_vec(),
            normals: vec![mirror.normal.normalize(); 4],
            uvs: Vec::new(),
            // The corners run counter-clockwise seen from the front.
            indices: vec![0, 1, 2, 0, 2, 3],
            material: Some(out.materials.len() - 1),
            extras: Some(json!({ "mirror": { "roughness": mirror.roughness, "reflectivity": mirror.reflectivity } })),
        });
    }
    out
}
