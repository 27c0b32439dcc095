//! The scene: a small serde description with a built-in default resembling the paper's
//! set-up (a room, a 16:9 screen on the back wall, pillars and a bench on a glossy floor), and
//! the triangle meshes it generates. Modelled no more than the methods need.

use std::f32::consts::TAU;

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::geometry::{reflection_corners, Aabb, Camera, PlaneError, Rect3};
use crate::glossy::GlossyMaterial;

/// The vertex count of the paper's model.
pub const PAPER_VERTEX_COUNT: u32 = 10_494;
/// Linear RGB behind everything: what the open top of the room shows.
pub const BACKGROUND: Vec3 = Vec3::new(0.02, 0.022, 0.03);
/// The largest magnitude of any number in a scene.
pub const MAX_COORDINATE: f32 = 1e7;
/// The largest `vertex_budget` accepted.
pub const MAX_VERTEX_BUDGET: u32 = 4_000_000;

/// Why a scene description was refused. Each variant names the field at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The text is not JSON of the scene's shape (unknown or missing field, wrong type);
    /// `path` names where, e.g. `floor.normal`.
    #[error("scene JSON at `{path}`: {message}")]
    Json { path: String, message: String },
    /// A number is NaN or infinite.
    #[error("scene field `{field}` is not a finite number")]
    NotFinite { field: String },
    /// A value is outside the range it must lie in.
    #[error("scene field `{field}` is {value}, outside {range}")]
    OutOfRange {
        field: String,
        value: f64,
        range: &'static str,
    },
    /// The camera looks at its own eye.
    #[error("scene field `camera.look_at` is the same point as `camera.eye`")]
    LookAtIsEye,
    /// The camera looks straight up or down, where its up vector (world +y) is undefined.
    #[error("scene field `camera.look_at` is straight above or below `camera.eye`: the camera's up is world +y, so the view cannot be vertical")]
    VerticalView,
    /// The screen's bottom-right corner is not where the other three put it: every method
    /// maps the video onto a parallelogram (the fourth corner is top right + bottom left -
    /// top left), so any other quadrilateral would be drawn as another shape by each.
    #[error("scene field `screen.corners[2]` (bottom right) is {off} from where the other three corners put a parallelogram's fourth ({expected:?})")]
    ScreenNotParallelogram { off: f32, expected: [f32; 3] },
    /// A plane or rectangle has no direction or no area.
    #[error("scene field `{field}`: {source}")]
    Degenerate {
        field: String,
        #[source]
        source: PlaneError,
    },
}

/// The paper's two views, `(key, eye, look_at)`: (a) only the reflection of the video visible
/// on the floor, (b) the video on the wall and its reflection. The page's view presets and the
/// benchmark's cameras are these.
pub const PAPER_VIEWS: [(&str, [f32; 3], [f32; 3]); 2] = [
    ("a", [0.0, 0.8, 2.0], [0.0, 0.0, 0.6]),
    ("b", [0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub room: Room,
    pub floor: Floor,
    pub screen: Screen,
    #[serde(default)]
    pub pillars: Vec<Pillar>,
    #[serde(default)]
    pub benches: Vec<Bench>,
    pub light: Light,
    pub camera: Camera,
    /// About how many vertices the scene's meshes have: the pillars' tessellation grows to
    /// meet it, nothing else changes.
    pub vertex_budget: u32,
    /// A user's triangles (a glTF file's, [`crate::scene_import`]), drawn in place of `room`,
    /// `pillars` and `benches`, which then draw nothing (nor does `vertex_budget` count
    /// anything). Never part of the JSON description: a scene read from JSON is the room.
    #[serde(skip)]
    pub imported: Option<std::sync::Arc<ImportedSolids>>,
}

/// A user's triangles in world space, one object per glTF primitive, lit by its base colour.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedSolids {
    pub objects: Vec<ImportedObject>,
}

/// One object of a user's scene: at least one triangle, counter-clockwise front faces.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedObject {
    pub name: String,
    pub vertices: Vec<MeshVertex>,
    /// Into `vertices`.
    pub indices: Vec<u32>,
}

/// The walls: a back wall at z = -depth/2 and two side walls, standing on y = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Room {
    pub width: f32,
    pub depth: f32,
    pub height: f32,
    /// Linear RGB.
    pub wall_color: Vec3,
}

impl Room {
    /// The back, left and right walls, each counter-clockwise seen from inside the room.
    pub fn walls(&self) -> [[Vec3; 4]; 3] {
        let (hw, hd, h) = (self.width / 2.0, self.depth / 2.0, self.height);
        let v = Vec3::new;
        [
            [
                v(-hw, 0., -hd),
                v(hw, 0., -hd),
                v(hw, h, -hd),
                v(-hw, h, -hd),
            ],
            [
                v(-hw, 0., hd),
                v(-hw, 0., -hd),
                v(-hw, h, -hd),
                v(-hw, h, hd),
            ],
            [v(hw, 0., -hd), v(hw, 0., hd), v(hw, h, hd), v(hw, h, -hd)],
        ]
    }
}

/// The reflecting floor: a rectangle of `size` centred on `point`, facing `normal`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Floor {
    pub point: Vec3,
    pub normal: Vec3,
    pub size: Vec2,
    /// The fraction of the mirrored light the floor shows, in [0, 1].
    pub reflectivity: f32,
    /// Linear RGB of the tiles, lit.
    pub color: Vec3,
    /// GGX roughness of the polish, in [0, 1] (`alpha = roughness^2`, see [`crate::glossy`]):
    /// the reflection blurs more the farther the reflected thing stands from the floor. 0, the
    /// default, is a perfect mirror.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub roughness: f32,
    /// Schlick's reflectance at normal incidence, in [0, 1] (0.04 for polished stone): the
    /// reflection then strengthens towards grazing angles and `reflectivity` is not used.
    /// Absent (the default), the reflectivity holds at every angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fresnel_f0: Option<f32>,
}

fn is_zero(value: &f32) -> bool {
    *value == 0.0
}

impl Floor {
    /// The floor's microfacet material.
    pub fn material(&self) -> GlossyMaterial {
        GlossyMaterial {
            roughness: self.roughness,
            fresnel_f0: self.fresnel_f0,
        }
    }

    /// Whether the floor is today's mirror blended with a constant reflectivity: every method
    /// then draws exactly what it drew before the floor had a material.
    pub fn is_mirror(&self) -> bool {
        self.material() == GlossyMaterial::MIRROR
    }
}

/// The video's display rectangle: world corners top-left, top-right, bottom-right,
/// bottom-left (clockwise seen from the front). Unlit: it shows the video as is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Screen {
    pub corners: [Vec3; 4],
}

/// A vertical cylinder standing on y = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pillar {
    pub base: Vec3,
    pub radius: f32,
    pub height: f32,
    pub color: Vec3,
}

/// An axis-aligned box: `center` of its bottom face, and its `size`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bench {
    pub center: Vec3,
    pub size: Vec3,
    pub color: Vec3,
}

impl Bench {
    /// The box's faces but the bottom one (it stands on the floor), each counter-clockwise
    /// seen from outside.
    pub fn faces(&self) -> [[Vec3; 4]; 5] {
        let h = self.size * 0.5;
        let c = self.center + Vec3::Y * h.y;
        let corner = |x: f32, y: f32, z: f32| c + Vec3::new(x * h.x, y * h.y, z * h.z);
        [
            [
                corner(-1., -1., 1.),
                corner(1., -1., 1.),
                corner(1., 1., 1.),
                corner(-1., 1., 1.),
            ],
            [
                corner(1., -1., -1.),
                corner(-1., -1., -1.),
                corner(-1., 1., -1.),
                corner(1., 1., -1.),
            ],
            [
                corner(1., -1., 1.),
                corner(1., -1., -1.),
                corner(1., 1., -1.),
                corner(1., 1., 1.),
            ],
            [
                corner(-1., -1., -1.),
                corner(-1., -1., 1.),
                corner(-1., 1., 1.),
                corner(-1., 1., -1.),
            ],
            [
                corner(-1., 1., 1.),
                corner(1., 1., 1.),
                corner(1., 1., -1.),
                corner(-1., 1., -1.),
            ],
        ]
    }
}

/// One directional light and an ambient term: colour = albedo (ambient + (1 - ambient) n.l).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Towards the light.
    pub direction: Vec3,
    pub ambient: f32,
}

impl Default for Scene {
    fn default() -> Self {
        let (width, depth, height) = (12.0, 14.0, 6.0);
        let wall_z = -depth / 2.0 + 0.01;
        let (half_w, bottom, top) = (3.2, 1.2, 1.2 + 3.6);
        let pillar = |x: f32, z: f32| Pillar {
            base: Vec3::new(x, 0.0, z),
            radius: 0.35,
            height,
            color: Vec3::new(0.62, 0.58, 0.52),
        };
        Self {
            room: Room {
                width,
                depth,
                height,
                wall_color: Vec3::new(0.30, 0.32, 0.38),
            },
            floor: Floor {
                point: Vec3::ZERO,
                normal: Vec3::Y,
                size: Vec2::new(width, depth),
                reflectivity: 0.45,
                color: Vec3::new(0.42, 0.40, 0.38),
                roughness: 0.0,
                fresnel_f0: None,
            },
            screen: Screen {
                corners: [
                    Vec3::new(-half_w, top, wall_z),
                    Vec3::new(half_w, top, wall_z),
                    Vec3::new(half_w, bottom, wall_z),
                    Vec3::new(-half_w, bottom, wall_z),
                ],
            },
            pillars: vec![
                pillar(-4.5, -5.0),
                pillar(4.5, -5.0),
                pillar(-4.5, 1.0),
                pillar(4.5, 1.0),
            ],
            benches: vec![Bench {
                center: Vec3::new(1.8, 0.0, -1.5),
                size: Vec3::new(2.4, 0.5, 0.6),
                color: Vec3::new(0.45, 0.25, 0.12),
            }],
            light: Light {
                direction: Vec3::new(0.3, 1.0, 0.6),
                ambient: 0.35,
            },
            camera: Camera {
                eye: Vec3::new(0.0, 2.0, 6.0),
                look_at: Vec3::new(0.0, 1.4, -4.0),
                fov_y_deg: 55.0,
                near: 0.05,
                far: 200.0,
                roll_deg: 0.0,
            },
            vertex_budget: PAPER_VERTEX_COUNT,
            imported: None,
        }
    }
}

/// A vertex of the lit meshes; mirrors `MeshVertex` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 3],
}

/// An indexed triangle list, counter-clockwise front faces.
#[derive(Debug, Default, Clone)]
pub struct Mesh {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    fn push_vertex(&mut self, position: Vec3, normal: Vec3, color: Vec3) -> u32 {
        let index = self.vertices.len() as u32;
        self.vertices.push(MeshVertex {
            position: position.to_array(),
            normal: normal.to_array(),
            color: color.to_array(),
        });
        index
    }

    /// What `push` adds, as one object.
    fn push_object(&mut self, push: impl FnOnce(&mut Self)) -> SceneObject {
        let (first_vertex, first_index) = (self.vertices.len(), self.indices.len() as u32);
        push(self);
        let own = &self.vertices[first_vertex..];
        SceneObject {
            indices: first_index..self.indices.len() as u32,
            vertex_count: own.len() as u32,
            bounds: Aabb::enclosing(own.iter().map(|v| Vec3::from(v.position)))
                .expect("every object has vertices"),
        }
    }

    /// A quad from corners counter-clockwise seen from the front.
    fn push_quad(&mut self, corners: [Vec3; 4], color: Vec3) {
        // A face too small for single precision has no normal: it is then lit by the ambient
        // term alone, never NaN.
        let normal = (corners[1] - corners[0])
            .cross(corners[3] - corners[0])
            .normalize_or_zero();
        let first = corners.map(|c| self.push_vertex(c, normal, color))[0];
        self.indices
            .extend([0, 1, 2, 0, 2, 3].map(|offset| first + offset));
    }

    /// A user's object, as it is.
    fn push_imported(&mut self, object: &ImportedObject) {
        let first = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&object.vertices);
        self.indices
            .extend(object.indices.iter().map(|&i| first + i));
    }

    fn push_box(&mut self, bench: &Bench) {
        for face in bench.faces() {
            self.push_quad(face, bench.color);
        }
    }

    /// A cylinder's side (`segments` around, `rings` up) and its top cap.
    fn push_cylinder(&mut self, pillar: &Pillar, segments: u32, rings: u32) {
        let first = self.vertices.len() as u32;
        for ring in 0..=rings {
            let y = pillar.height * ring as f32 / rings as f32;
            for segment in 0..=segments {
                let angle = TAU * segment as f32 / segments as f32;
                let normal = Vec3::new(angle.cos(), 0.0, -angle.sin());
                let position = pillar.base + normal * pillar.radius + Vec3::Y * y;
                self.push_vertex(position, normal, pillar.color);
            }
        }
        let row = segments + 1;
        for ring in 0..rings {
            for segment in 0..segments {
                let a = first + ring * row + segment;
                let b = a + row;
                self.indices.extend([a, a + 1, b + 1, a, b + 1, b]);
            }
        }
        let top = pillar.base + Vec3::Y * pillar.height;
        let center = self.push_vertex(top, Vec3::Y, pillar.color);
        let rim_first = self.vertices.len() as u32;
        for segment in 0..=segments {
            let angle = TAU * segment as f32 / segments as f32;
            let offset = Vec3::new(angle.cos(), 0.0, -angle.sin()) * pillar.radius;
            self.push_vertex(top + offset, Vec3::Y, pillar.color);
        }
        for segment in 0..segments {
            self.indices
                .extend([center, rim_first + segment, rim_first + segment + 1]);
        }
    }
}

/// One object of the solids' mesh: a wall, a bench or a pillar.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Its triangles: a range of the solids' index list.
    pub indices: std::ops::Range<u32>,
    /// How many vertices of the solids' mesh are its own.
    pub vertex_count: u32,
    pub bounds: Aabb,
}

/// The meshes a scene generates, each drawn by its own pipeline.
#[derive(Debug, Clone)]
pub struct SceneMeshes {
    /// Walls, pillars and benches: lit, opaque.
    pub solids: Mesh,
    /// The solids one by one, in the order the scene lists them: the walls (as
    /// [`Room::walls`]), then [`Scene::benches`], then [`Scene::pillars`].
    pub objects: Vec<SceneObject>,
    /// The floor rectangle's corners, counter-clockwise seen from above.
    pub floor: [Vec3; 4],
    /// The screen's corners, as in [`Screen::corners`].
    pub screen: [Vec3; 4],
}

impl SceneMeshes {
    /// The same meshes with `origin` moved to (0, 0, 0). Far from the world's origin, single
    /// precision on the GPU cannot tell nearby points apart (differences of large numbers):
    /// positions relative to a point near the scene keep their precision.
    pub fn relative_to(mut self, origin: Vec3) -> Self {
        if origin != Vec3::ZERO {
            for v in &mut self.solids.vertices {
                v.position = (Vec3::from(v.position) - origin).to_array();
            }
            for object in &mut self.objects {
                object.bounds = object.bounds.translated(-origin);
            }
            self.floor = self.floor.map(|c| c - origin);
            self.screen = self.screen.map(|c| c - origin);
        }
        self
    }

    /// Every vertex drawn once per view: the scene's complexity.
    pub fn vertex_count(&self) -> usize {
        self.solids.vertices.len() + self.floor.len() + self.screen.len()
    }
}

impl Scene {
    /// Parses and validates a scene description.
    pub fn from_json(text: &str) -> Result<Self, SceneError> {
        let mut deserializer = serde_json::Deserializer::from_str(text);
        let scene: Scene =
            serde_path_to_error::deserialize(&mut deserializer).map_err(|e| SceneError::Json {
                path: e.path().to_string(),
                message: e.into_inner().to_string(),
            })?;
        scene.validate()?;
        Ok(scene)
    }

    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// The floor's rectangle.
    pub fn floor_rect(&self) -> Result<Rect3, SceneError> {
        Rect3::new(self.floor.point, self.floor.normal, self.floor.size).map_err(|source| {
            SceneError::Degenerate {
                field: "floor".into(),
                source,
            }
        })
    }

    /// Checks every number: finite, and in its range. Serde has already checked the shape.
    pub fn validate(&self) -> Result<(), SceneError> {
        let mut vectors: Vec<(String, Vec<f32>)> = vec![
            ("room.width".into(), vec![self.room.width]),
            ("room.depth".into(), vec![self.room.depth]),
            ("room.height".into(), vec![self.room.height]),
            (
                "room.wall_color".into(),
                self.room.wall_color.to_array().into(),
            ),
            ("floor.point".into(), self.floor.point.to_array().into()),
            ("floor.normal".into(), self.floor.normal.to_array().into()),
            ("floor.size".into(), self.floor.size.to_array().into()),
            ("floor.reflectivity".into(), vec![self.floor.reflectivity]),
            ("floor.roughness".into(), vec![self.floor.roughness]),
            (
                "floor.fresnel_f0".into(),
                self.floor.fresnel_f0.into_iter().collect(),
            ),
            ("floor.color".into(), self.floor.color.to_array().into()),
            (
                "light.direction".into(),
                self.light.direction.to_array().into(),
            ),
            ("light.ambient".into(), vec![self.light.ambient]),
            ("camera.eye".into(), self.camera.eye.to_array().into()),
            (
                "camera.look_at".into(),
                self.camera.look_at.to_array().into(),
            ),
            ("camera.fov_y_deg".into(), vec![self.camera.fov_y_deg]),
            ("camera.near".into(), vec![self.camera.near]),
            ("camera.far".into(), vec![self.camera.far]),
            ("camera.roll_deg".into(), vec![self.camera.roll_deg]),
        ];
        for (i, c) in self.screen.corners.iter().enumerate() {
            vectors.push((format!("screen.corners[{i}]"), c.to_array().into()));
        }
        for (i, p) in self.pillars.iter().enumerate() {
            vectors.push((format!("pillars[{i}].base"), p.base.to_array().into()));
            vectors.push((format!("pillars[{i}].radius"), vec![p.radius]));
            vectors.push((format!("pillars[{i}].height"), vec![p.height]));
            vectors.push((format!("pillars[{i}].color"), p.color.to_array().into()));
        }
        for (i, b) in self.benches.iter().enumerate() {
            vectors.push((format!("benches[{i}].center"), b.center.to_array().into()));
            vectors.push((format!("benches[{i}].size"), b.size.to_array().into()));
            vectors.push((format!("benches[{i}].color"), b.color.to_array().into()));
        }
        if let Some((field, _)) = vectors
            .iter()
            .find(|(_, values)| values.iter().any(|v| !v.is_finite()))
        {
            return Err(SceneError::NotFinite {
                field: field.clone(),
            });
        }
        // Beyond this, single precision cannot tell a bench's faces apart.
        if let Some((field, value)) = vectors.iter().find_map(|(field, values)| {
            values
                .iter()
                .find(|v| v.abs() > MAX_COORDINATE)
                .map(|v| (field, *v))
        }) {
            return Err(SceneError::OutOfRange {
                field: field.clone(),
                value: value.into(),
                range: "[-1e7, 1e7]",
            });
        }
        let in_range = |field: &str, value: f32, ok: bool, range: &'static str| {
            if ok {
                Ok(())
            } else {
                Err(SceneError::OutOfRange {
                    field: field.into(),
                    value: value.into(),
                    range,
                })
            }
        };
        let unit = |field: &str, value: f32| {
            in_range(field, value, (0.0..=1.0).contains(&value), "[0, 1]")
        };
        unit("floor.reflectivity", self.floor.reflectivity)?;
        unit("floor.roughness", self.floor.roughness)?;
        if let Some(f0) = self.floor.fresnel_f0 {
            unit("floor.fresnel_f0", f0)?;
        }
        let a = self.light.ambient;
        in_range("light.ambient", a, (0.0..=1.0).contains(&a), "[0, 1]")?;
        let fov = self.camera.fov_y_deg;
        in_range(
            "camera.fov_y_deg",
            fov,
            fov > 1.0 && fov < 179.0,
            "(1, 179)",
        )?;
        let near = self.camera.near;
        in_range("camera.near", near, near > 0.0, "(0, far)")?;
        let far = self.camera.far;
        in_range("camera.far", far, far > near, "(near, infinity)")?;
        let roll = self.camera.roll_deg;
        in_range("camera.roll_deg", roll, roll.abs() <= 180.0, "[-180, 180]")?;
        for (field, value) in [
            ("room.width", self.room.width),
            ("room.depth", self.room.depth),
            ("room.height", self.room.height),
        ] {
            in_range(field, value, value > 0.0, "(0, infinity)")?;
        }
        for (i, p) in self.pillars.iter().enumerate() {
            in_range(
                &format!("pillars[{i}].radius"),
                p.radius,
                p.radius > 0.0,
                "(0, infinity)",
            )?;
            in_range(
                &format!("pillars[{i}].height"),
                p.height,
                p.height > 0.0,
                "(0, infinity)",
            )?;
        }
        for (i, b) in self.benches.iter().enumerate() {
            let smallest = b.size.min_element();
            in_range(
                &format!("benches[{i}].size"),
                smallest,
                smallest > 0.0,
                "(0, infinity) in each axis",
            )?;
        }
        let view = self.camera.look_at - self.camera.eye;
        if view.length() <= 1e-6 {
            return Err(SceneError::LookAtIsEye);
        }
        if view.normalize().y.abs() > 0.9999 {
            return Err(SceneError::VerticalView);
        }
        let budget = self.vertex_budget;
        in_range(
            "vertex_budget",
            budget as f32,
            (1..=MAX_VERTEX_BUDGET).contains(&budget),
            "[1, 4000000]",
        )?;
        self.floor_rect()?;
        let [tl, tr, br, bl] = self.screen.corners;
        let area = (tr - tl).cross(bl - tl).length();
        in_range(
            "screen.corners",
            area,
            area > 1e-8,
            "a rectangle of positive area",
        )?;
        // A thousandth of the screen's size (a millimetre on a metre-wide screen): room for
        // corners written with a few decimals, far below what would show as another shape.
        let expected = tr + bl - tl;
        let off = br.distance(expected);
        let size = (tr - tl).length().max((bl - tl).length());
        if off > 1e-3 * size {
            return Err(SceneError::ScreenNotParallelogram {
                off,
                expected: expected.to_array(),
            });
        }
        Ok(())
    }

    /// The same room without its pillars and benches: the screen, the floor and the walls,
    /// the bare scene in which accuracy is judged without objects in the way.
    pub fn bare(mut self) -> Self {
        self.pillars.clear();
        self.benches.clear();
        self
    }

    /// Whether [`Scene::meshes`] gives the same for both: only the camera, the light and the
    /// floor's colour, reflectivity and material differ, which the renderer keeps in uniforms.
    pub fn has_meshes_of(&self, other: &Scene) -> bool {
        let same_import = match (&self.imported, &other.imported) {
            (Some(a), Some(b)) => std::sync::Arc::ptr_eq(a, b) || a == b,
            (a, b) => a.is_none() && b.is_none(),
        };
        same_import
            && self.room == other.room
            && self.benches == other.benches
            && self.pillars == other.pillars
            && self.vertex_budget == other.vertex_budget
            && self.screen == other.screen
            && (self.floor.point, self.floor.normal, self.floor.size)
                == (other.floor.point, other.floor.normal, other.floor.size)
    }

    /// Generates the meshes: a user's objects as they are, else the room's. The pillars share
    /// what `vertex_budget` leaves after the fixed parts, split into segments around and rings
    /// up.
    pub fn meshes(&self) -> SceneMeshes {
        let mut solids = Mesh::default();
        let mut objects = Vec::new();
        let floor = self
            .floor_rect()
            .map(|r| r.corners())
            .unwrap_or([Vec3::ZERO; 4]);
        if let Some(imported) = &self.imported {
            for object in imported.objects.iter().filter(|o| !o.indices.is_empty()) {
                objects.push(solids.push_object(|m| m.push_imported(object)));
            }
            return SceneMeshes {
                solids,
                objects,
                floor,
                screen: self.screen.corners,
            };
        }
        for wall in self.room.walls() {
            objects.push(solids.push_object(|m| m.push_quad(wall, self.room.wall_color)));
        }
        for bench in &self.benches {
            objects.push(solids.push_object(|m| m.push_box(bench)));
        }
        let fixed = solids.vertices.len() as u32 + 8;
        if !self.pillars.is_empty() {
            let per_pillar = self.vertex_budget.saturating_sub(fixed) / self.pillars.len() as u32;
            let (segments, rings) = cylinder_tessellation(per_pillar);
            for pillar in &self.pillars {
                objects.push(solids.push_object(|m| m.push_cylinder(pillar, segments, rings)));
            }
        }
        SceneMeshes {
            solids,
            objects,
            floor,
            screen: self.screen.corners,
        }
    }
}

/// Segments around and rings up for a cylinder of about `vertices` vertices:
/// (segments + 1)(rings + 1) on the side plus segments + 2 on the cap.
fn cylinder_tessellation(vertices: u32) -> (u32, u32) {
    let segments = ((vertices as f32).sqrt() as u32).clamp(8, 4096);
    let side = vertices.saturating_sub(segments + 2);
    let rings = (side / (segments + 1)).saturating_sub(1).max(1);
    (segments, rings)
}

impl Scene {
    /// The four reflection points R_i of the screen's corners (unclipped, in the corners'
    /// order) projected into a `size` pixel image (x right, y down, origin top-left); `None`
    /// when there is no reflection (the eye on or below the floor, a corner below it) or a
    /// point lies behind the eye.
    pub fn reflection_corners_px(&self, size: Vec2) -> Option<[Vec2; 4]> {
        let floor = self.floor_rect().ok()?;
        let corners = reflection_corners(floor.plane(), self.camera.eye, &self.screen.corners)?;
        let px = corners.map(|r| self.camera.project_to_pixels(r, size));
        Some([px[0]?, px[1]?, px[2]?, px[3]?])
    }
}
