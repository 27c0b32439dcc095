//! The scene model: what is drawn, whatever made it. Screens and a mirror as planar
//! polygons, the floor's material, a light, a camera, and the solids: the built-in room's
//! (`room.rs`, its own generator) or a user's triangles (`gltf.rs`, a glTF 2.0 file read).
//! `meshes.rs` makes the triangles every method draws. The serde description (`from_json`,
//! `render --dump-scene`) stays as the lab's compact format: it is the built-in room's
//! parameters, among them `vertex_budget`, the paper's complexity axis, which a .glb's fixed
//! triangles cannot vary. Modelled no more than the methods need.

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::geometry::{reflection_corners, Camera, PlaneError, Rect3};
use crate::glossy::GlossyMaterial;

pub mod gltf;
mod images;
mod meshes;
mod room;

pub use images::{
    linear_to_srgb, srgb_to_linear, BaseColourLayers, Rgba8Image, MAX_IMAGES, MAX_LAYER_BYTES,
    MAX_LAYER_SIDE,
};
pub use meshes::{Mesh, MeshVertex, SceneMeshes, SceneObject};
pub use room::{Bench, Pillar, Room};

/// The vertex count of the paper's model.
pub const PAPER_VERTEX_COUNT: u32 = 10_494;
/// Linear RGB behind everything: what the open top of the room shows.
pub const BACKGROUND: Vec3 = Vec3::new(0.02, 0.022, 0.03);
/// The largest magnitude of any number in a scene.
pub const MAX_COORDINATE: f32 = 1e7;
/// The most screens a scene may have: the geometric method tells their reflections apart by
/// an 8-bit stencil mark each.
pub const MAX_SCREENS: usize = 255;
/// The most mirrors a scene may have (the floor and 15 more). Every screen's reflection in
/// every mirror takes a stencil mark of its own too: screens times mirrors may not pass
/// [`MAX_SCREENS`].
pub const MAX_MIRRORS: usize = 16;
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
    #[error("scene field `{screen}.corners[2]` (bottom right) is {off} from where the other three corners put a parallelogram's fourth ({expected:?})")]
    ScreenNotParallelogram {
        /// `screen` or `other_screens[i]`.
        screen: String,
        off: f32,
        expected: [f32; 3],
    },
    /// More screens' reflections in more mirrors than the stencil's marks tell apart.
    #[error("{screens} screens times {mirrors} mirrors make {} reflections, more than the {MAX_SCREENS} the stencil's 8-bit marks tell apart", screens * mirrors)]
    TooManyReflections { screens: usize, mirrors: usize },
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
    /// More screens showing the same video (a video wall, an exhibition's stands), each drawn
    /// and reflected as `screen` is by every method that does not decline them. `screen` stays
    /// the first: the one a glTF file's camera frames and the page's corner readouts follow.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_screens: Vec<Screen>,
    /// More planar mirrors (a wall mirror, a mirrored panel), any orientation, each a
    /// perfect mirror of its own colour and reflectivity (only `floor` may be rough). Each
    /// shows one bounce: a mirror seen in another shows its own surface, as `none` draws it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_mirrors: Vec<Floor>,
    #[serde(default)]
    pub pillars: Vec<Pillar>,
    #[serde(default)]
    pub benches: Vec<Bench>,
    pub light: Light,
    pub camera: Camera,
    /// About how many vertices the scene's meshes have: the pillars' tessellation grows to
    /// meet it, nothing else changes.
    pub vertex_budget: u32,
    /// A user's triangles (a glTF file's, [`gltf`]), drawn in place of `room`,
    /// `pillars` and `benches`, which then draw nothing (nor does `vertex_budget` count
    /// anything). Never part of the JSON description: a scene read from JSON is the room.
    #[serde(skip)]
    pub imported: Option<std::sync::Arc<ImportedSolids>>,
    /// A glTF file with no mirror: the scene is drawn without a reflection, `floor` is only a
    /// placeholder (never drawn, nor traced), and every method but `none` declines the scene.
    /// Never part of the JSON description, whose scenes always have their floor.
    #[serde(skip)]
    pub mirror_absent: bool,
}

/// A user's triangles in world space, one object per glTF primitive, lit by its base colour.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedSolids {
    pub objects: Vec<ImportedObject>,
    /// The base colour images the objects' vertices name (`MeshVertex::image` `i + 1` is
    /// image `i`).
    pub images: Vec<Rgba8Image>,
}

impl ImportedSolids {
    /// The layers the renderer uploads and the ground truth samples.
    pub fn base_colour_layers(&self) -> BaseColourLayers {
        BaseColourLayers::new(&self.images)
    }
}

impl Scene {
    /// Every screen: `screen`, then `other_screens`.
    pub fn screens(&self) -> impl Iterator<Item = &Screen> {
        std::iter::once(&self.screen).chain(&self.other_screens)
    }

    /// Whether it has more than one screen.
    pub fn has_other_screens(&self) -> bool {
        !self.other_screens.is_empty()
    }

    /// Every mirror: `floor`, then `other_mirrors`.
    pub fn mirrors(&self) -> impl Iterator<Item = &Floor> {
        std::iter::once(&self.floor).chain(&self.other_mirrors)
    }

    /// Whether it has more than one mirror.
    pub fn has_other_mirrors(&self) -> bool {
        !self.other_mirrors.is_empty()
    }

    /// The layers of its base colour images: a user's, else the white layer alone (the
    /// built-in room has none).
    pub fn base_colour_layers(&self) -> BaseColourLayers {
        self.imported.as_ref().map_or_else(
            || BaseColourLayers::new(&[]),
            |imported| imported.base_colour_layers(),
        )
    }
}

/// One object of a user's scene: at least one triangle, counter-clockwise front faces.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedObject {
    pub name: String,
    pub vertices: Vec<MeshVertex>,
    /// Into `vertices`.
    pub indices: Vec<u32>,
}

/// A reflecting rectangle of `size` centred on `point`, facing `normal`, along its plane's
/// axes ([`crate::geometry::Plane::axes`]): the floor, or any other mirror.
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

    /// Its rectangle; `name` is its field in the scene (`floor`, `other_mirrors[1]`).
    fn rect(&self, name: &str) -> Result<Rect3, SceneError> {
        Rect3::new(self.point, self.normal, self.size).map_err(|source| SceneError::Degenerate {
            field: name.into(),
            source,
        })
    }

    /// The same mirror moved by `offset`.
    pub fn translated(&self, offset: Vec3) -> Self {
        Self {
            point: self.point + offset,
            ..self.clone()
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

impl Screen {
    /// Checks its shape (its numbers are checked with the scene's): a parallelogram of
    /// positive area; `name` is its field in the scene (`screen`, `other_screens[1]`).
    fn validate(&self, name: &str) -> Result<(), SceneError> {
        let [tl, tr, br, bl] = self.corners;
        let area = (tr - tl).cross(bl - tl).length();
        if area <= 1e-8 {
            return Err(SceneError::OutOfRange {
                field: format!("{name}.corners"),
                value: area.into(),
                range: "a rectangle of positive area",
            });
        }
        // A thousandth of the screen's size (a millimetre on a metre-wide screen): room for
        // corners written with a few decimals, far below what would show as another shape.
        let expected = tr + bl - tl;
        let off = br.distance(expected);
        let size = (tr - tl).length().max((bl - tl).length());
        if off > 1e-3 * size {
            return Err(SceneError::ScreenNotParallelogram {
                screen: name.to_owned(),
                off,
                expected: expected.to_array(),
            });
        }
        Ok(())
    }

    /// The same screen moved by `offset`.
    pub fn translated(&self, offset: Vec3) -> Self {
        Self {
            corners: self.corners.map(|c| c + offset),
        }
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
        self.floor.rect("floor")
    }

    /// Every mirror's rectangle, the floor's first.
    pub fn mirror_rects(&self) -> Result<Vec<Rect3>, SceneError> {
        self.named_mirrors()
            .map(|(name, mirror)| mirror.rect(&name))
            .collect()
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
        for (name, m) in self.named_mirrors() {
            vectors.push((format!("{name}.point"), m.point.to_array().into()));
            vectors.push((format!("{name}.normal"), m.normal.to_array().into()));
            vectors.push((format!("{name}.size"), m.size.to_array().into()));
            vectors.push((format!("{name}.reflectivity"), vec![m.reflectivity]));
            vectors.push((format!("{name}.roughness"), vec![m.roughness]));
            let f0 = m.fresnel_f0.into_iter().collect();
            vectors.push((format!("{name}.fresnel_f0"), f0));
            vectors.push((format!("{name}.color"), m.color.to_array().into()));
        }
        for (name, screen) in self.named_screens() {
            for (i, c) in screen.corners.iter().enumerate() {
                vectors.push((format!("{name}.corners[{i}]"), c.to_array().into()));
            }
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
        for (i, m) in self.other_mirrors.iter().enumerate() {
            let name = format!("other_mirrors[{i}]");
            unit(&format!("{name}.reflectivity"), m.reflectivity)?;
            // The glossy methods blur the floor alone.
            let perfect = "0 (only the floor may be rough: the other mirrors are perfect)";
            in_range(
                &format!("{name}.roughness"),
                m.roughness,
                m.roughness == 0.0,
                perfect,
            )?;
            if let Some(f0) = m.fresnel_f0 {
                in_range(
                    &format!("{name}.fresnel_f0"),
                    f0,
                    false,
                    "absent (only the floor has a Fresnel term)",
                )?;
            }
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
        self.mirror_rects()?;
        let others = self.other_screens.len();
        in_range(
            "other_screens",
            others as f32,
            others < MAX_SCREENS,
            "at most 254 entries (255 screens in all)",
        )?;
        let other_mirrors = self.other_mirrors.len();
        in_range(
            "other_mirrors",
            other_mirrors as f32,
            other_mirrors < MAX_MIRRORS,
            "at most 15 entries (16 mirrors in all)",
        )?;
        // A scene without a mirror (a glTF file that marks none) has only the placeholder.
        in_range(
            "other_mirrors",
            other_mirrors as f32,
            !self.mirror_absent || other_mirrors == 0,
            "none in a scene without a mirror",
        )?;
        let (screens, mirrors) = (others + 1, other_mirrors + 1);
        if screens * mirrors > MAX_SCREENS {
            return Err(SceneError::TooManyReflections { screens, mirrors });
        }
        for (name, screen) in self.named_screens() {
            screen.validate(&name)?;
        }
        Ok(())
    }

    /// Every screen with the name its fields are reported under.
    fn named_screens(&self) -> impl Iterator<Item = (String, &Screen)> {
        let others = self.other_screens.iter().enumerate();
        std::iter::once(("screen".to_owned(), &self.screen))
            .chain(others.map(|(i, s)| (format!("other_screens[{i}]"), s)))
    }

    /// Every mirror with the name its fields are reported under.
    fn named_mirrors(&self) -> impl Iterator<Item = (String, &Floor)> {
        let others = self.other_mirrors.iter().enumerate();
        std::iter::once(("floor".to_owned(), &self.floor))
            .chain(others.map(|(i, m)| (format!("other_mirrors[{i}]"), m)))
    }

    /// The same room without its pillars and benches: the screen, the floor and the walls,
    /// the bare scene in which accuracy is judged without objects in the way.
    pub fn bare(mut self) -> Self {
        self.pillars.clear();
        self.benches.clear();
        self
    }

    /// Whether [`Scene::meshes`] gives the same for both: only the camera, the light and the
    /// mirrors' colours, reflectivities and materials differ, which the renderer keeps in
    /// uniforms (and uploads the mirrors' colours when they change).
    pub fn has_meshes_of(&self, other: &Scene) -> bool {
        let same_import = match (&self.imported, &other.imported) {
            (Some(a), Some(b)) => std::sync::Arc::ptr_eq(a, b) || a == b,
            (a, b) => a.is_none() && b.is_none(),
        };
        same_import
            && self.mirror_absent == other.mirror_absent
            && self.room == other.room
            && self.benches == other.benches
            && self.pillars == other.pillars
            && self.vertex_budget == other.vertex_budget
            && self.screen == other.screen
            && self.other_screens == other.other_screens
            && self.mirrors().count() == other.mirrors().count()
            && self
                .mirrors()
                .zip(other.mirrors())
                .all(|(a, b)| (a.point, a.normal, a.size) == (b.point, b.normal, b.size))
    }
}

impl Scene {
    /// The four reflection points R_i of the screen's corners (unclipped, in the corners'
    /// order) projected into a `size` pixel image (x right, y down, origin top-left); `None`
    /// when there is no reflection (no mirror, the eye on or below the floor, a corner below it) or a
    /// point lies behind the eye.
    pub fn reflection_corners_px(&self, size: Vec2) -> Option<[Vec2; 4]> {
        if self.mirror_absent {
            return None;
        }
        let floor = self.floor_rect().ok()?;
        let corners = reflection_corners(floor.plane(), self.camera.eye, &self.screen.corners)?;
        let px = corners.map(|r| self.camera.project_to_pixels(r, size));
        Some([px[0]?, px[1]?, px[2]?, px[3]?])
    }
}
