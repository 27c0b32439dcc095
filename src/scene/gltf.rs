//! A user's scene from glTF 2.0 bytes: its triangles in world space, their materials, the
//! video screens and the mirrors it marks, its light and its camera. Bytes in: no file
//! system and no image decoding (a page decodes images in the browser, the lab natively).
//!
//! glTF has no ratified way to say "screen" or "mirror" (../shared/SCENES.md), so parts are
//! found by conventions, the first that finds any deciding, so that an explicit mark always
//! wins over a guess:
//!
//! - screens: the names given ([`ImportOptions::screens`], a node's, mesh's or material's
//!   name); node or mesh extras `{"video": true}`; a material whose base colour texture
//!   carries the draft `KHR_texture_video` or `EXT_texture_video` extension; a node, mesh or
//!   material whose name contains "screen" or "video";
//! - mirrors: the names given ([`ImportOptions::mirrors`]); node or mesh extras
//!   `{"mirror": {"roughness": r}}` (roughness optional, else the material's); a planar part
//!   whose material has metallic >= 0.9 and roughness <= 0.5.
//!
//! A screen must be a planar parallelogram (the video maps onto one), a mirror a planar
//! convex polygon, both within [`SHAPE_TOLERANCE`] of their size; a part marked as one and
//! not of that shape is refused by name, saying why. A part that is a screen is not a mirror.

use std::collections::HashMap;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

mod file;

use file::{GltfFile, ImageBytes};

use crate::geometry::{Camera, Plane, Rect3};
use crate::scene::{
    Floor, ImportedObject, ImportedSolids, Light, MeshVertex, Rgba8Image, Scene, Screen,
    MAX_COORDINATE, MAX_IMAGES, MAX_SCREENS, MAX_VERTEX_BUDGET,
};

/// The most bytes a file's base colour images may take encoded, all together: eight
/// 4096 x 4096 photographs as JPEG, more than any scene for a web page needs.
pub const MAX_IMAGE_FILE_BYTES: usize = 256 << 20;

/// How far a screen or a mirror may stray from its plane, and a screen's fourth corner from
/// a parallelogram's, as a fraction of its size (the diagonal of its bounds): a millimetre on
/// a metre-wide screen, as corners exported with a few decimals are, far below what would
/// show as another shape.
pub const SHAPE_TOLERANCE: f32 = 1e-3;

/// Triangle corners a scene may have per vertex of [`MAX_VERTEX_BUDGET`]: four triangles a
/// vertex, twice what a closed mesh has, so that a small mesh instanced by many nodes cannot
/// fill the memory with its indices either.
const INDICES_PER_VERTEX: usize = 12;

/// glTF's primitive mode for a triangle list.
const TRIANGLES: u64 = 4;

/// The extensions a file may require and still be drawn: none of those it can name changes
/// the triangles (lights are read; the rest only adds to materials we do not draw).
const READABLE_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_unlit",
    "KHR_texture_transform",
    "KHR_texture_video",
    "EXT_texture_video",
];

/// Names given through the API: the parts that are screens and mirrors, whatever the file says.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    /// Node, mesh or material names of the screens.
    pub screens: Vec<String>,
    /// Node, mesh or material names of the mirrors.
    pub mirrors: Vec<String>,
}

/// Which convention found a screen or a mirror (the module's documentation lists them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FoundBy {
    /// A name given in [`ImportOptions`].
    Named,
    /// `extras` on the node or the mesh.
    Extras,
    /// The draft video texture extension on the material's base colour texture.
    VideoTexture,
    /// "screen" or "video" in a name.
    NameContains,
    /// A metallic, smooth material.
    Material,
}

/// One primitive's triangles in world space.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedMesh {
    /// The node's name, else the mesh's, else "mesh N".
    pub name: String,
    pub positions: Vec<Vec3>,
    /// Unit normals, the file's (transformed) or each triangle's own where it has none.
    pub normals: Vec<Vec3>,
    /// The first texture coordinates, (0, 0) where the file has none.
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
    /// Into [`ImportedScene::materials`]; `None` is glTF's default material.
    pub material: Option<usize>,
}

/// What is drawn of a glTF material: no full PBR.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedMaterial {
    pub name: String,
    /// Linear RGBA.
    pub base_color: Vec4,
    /// The glTF image of the base colour texture, for the platform to decode.
    pub base_color_image: Option<usize>,
    pub metallic: f32,
    pub roughness: f32,
}

/// A base colour image of the file, encoded, for the platform to decode
/// ([`ImportedScene::decode_images`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedImage {
    /// Its index among the file's images, which [`ImportedMaterial::base_color_image`] gives.
    pub index: usize,
    /// Its name, else its URI, else "image N".
    pub name: String,
    /// As the file states it ("image/png", "image/jpeg"), if it does.
    pub mime_type: Option<String>,
    /// PNG or JPEG bytes; empty only where the file embeds it as a data: URI, which is not
    /// read (an empty image is refused).
    pub bytes: Vec<u8>,
    /// Its pixels, once the platform decoded them.
    pub decoded: Option<Rgba8Image>,
}

/// A video screen: corners top-left, top-right, bottom-right, bottom-left, as the video is
/// seen unmirrored (from its texture coordinates, else with world +y up, seen from the side
/// its triangles face).
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedScreen {
    pub name: String,
    pub corners: [Vec3; 4],
    pub found_by: FoundBy,
}

/// A planar mirror bounded by its own outline.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedMirror {
    pub name: String,
    /// Facing the side its triangles face.
    pub plane: Plane,
    /// The convex outline, counter-clockwise seen from the side it faces.
    pub outline: Vec<Vec3>,
    /// GGX roughness in [0, 1]: the extras' value, else the material's.
    pub roughness: f32,
    /// The share of the mirrored light it shows, in [0, 1]: the extras' value, else the
    /// material's metallic factor.
    pub reflectivity: f32,
    pub found_by: FoundBy,
    /// Its own triangles: an index into [`ImportedScene::meshes`].
    pub mesh: usize,
}

/// The scene's camera: the first perspective camera of the scene's nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedCamera {
    pub name: String,
    pub eye: Vec3,
    /// A unit vector: the node's -z, where a glTF camera looks.
    pub forward: Vec3,
    /// The node's +y.
    pub up: Vec3,
    pub fov_y_deg: f32,
    pub near: f32,
    /// `None`: glTF's infinite projection.
    pub far: Option<f32>,
}

/// Everything drawn of a glTF file.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedScene {
    /// Every triangle primitive but the screens'.
    pub meshes: Vec<ImportedMesh>,
    pub materials: Vec<ImportedMaterial>,
    /// The images the materials use as base colour, in the file's order.
    pub images: Vec<ImportedImage>,
    pub screens: Vec<ImportedScreen>,
    pub mirrors: Vec<ImportedMirror>,
    /// Towards the first `KHR_lights_punctual` directional light (its node's +z), if any.
    pub light_direction: Option<Vec3>,
    pub camera: Option<ImportedCamera>,
    /// What was read but not drawn, and why, in words for the user.
    pub notes: Vec<String>,
}

impl ImportedScene {
    pub fn vertex_count(&self) -> usize {
        self.meshes.iter().map(|m| m.positions.len()).sum()
    }

    /// Decodes every base colour image not decoded yet with `decode` (the platform's
    /// decoder); one that fails is noted, and its materials draw their colour factor alone.
    pub fn decode_images(
        &mut self,
        mut decode: impl FnMut(&ImportedImage) -> Result<Rgba8Image, String>,
    ) {
        for image in self
            .images
            .iter_mut()
            .filter(|i| i.decoded.is_none() && !i.bytes.is_empty())
        {
            match decode(image) {
                Ok(pixels) => image.decoded = Some(pixels),
                Err(why) => self.notes.push(format!(
                    "image `{}` is not drawn ({why}): its materials show their base colour factor",
                    image.name
                )),
            }
        }
    }

    /// The scene the renderer draws, and notes on what it leaves out: every screen (the first
    /// as [`Scene::screen`], which the default camera frames), every mirror (the first as the
    /// floor, with its material's colour, its roughness and reflectivity; the others perfect
    /// mirrors, [`Scene::other_mirrors`]), the file's light and camera (else the default
    /// light, and a view of the screen from its front), every other mesh as the scene's solids
    /// in its base colour. Without a mirror the scene is drawn without a reflection
    /// ([`Scene::mirror_absent`]), and a note says how to mark one.
    pub fn to_scene(&self) -> Result<(Scene, Vec<String>), ImportError> {
        let mut notes = self.notes.clone();
        let screen = self.screens.first().ok_or(ImportError::NoScreen)?;
        if self.screens.len() > MAX_SCREENS {
            return Err(ImportError::TooManyScreens {
                found: self.screens.len(),
                limit: MAX_SCREENS,
            });
        }
        let mirror = self.mirrors.first();
        if mirror.is_none() {
            notes.push(NO_MIRROR.to_string());
        }
        for other in self.mirrors.iter().skip(1).filter(|m| m.roughness > 0.0) {
            notes.push(format!(
                "mirror `{}`: drawn as a perfect mirror (only the first mirror, the floor, may be rough)",
                other.name
            ));
        }
        let floor = match mirror {
            Some(mirror) => mirror_rect(mirror)?,
            None => self.placeholder_floor()?,
        };
        let material_of = |mesh: &ImportedMesh| mesh.material.and_then(|i| self.materials.get(i));
        let colour_of =
            |mesh: &ImportedMesh| material_of(mesh).map_or(Vec3::ONE, |m| m.base_color.truncate());
        // The decoded images the drawn meshes use, each once, numbered from layer 1.
        let mut images: Vec<Rgba8Image> = Vec::new();
        // (glTF image, layer): a handful, searched in turn.
        let mut layer_of_image: Vec<(usize, u32)> = Vec::new();
        let mut layer_of = |mesh: &ImportedMesh, notes: &mut Vec<String>| -> u32 {
            let Some(wanted) = material_of(mesh).and_then(|m| m.base_color_image) else {
                return 0;
            };
            if let Some(&(_, layer)) = layer_of_image.iter().find(|(i, _)| *i == wanted) {
                return layer;
            }
            let image = self.images.iter().find(|i| i.index == wanted);
            let layer = match image.and_then(|i| i.decoded.as_ref()) {
                Some(pixels) if images.len() < MAX_IMAGES => {
                    images.push(pixels.clone());
                    images.len() as u32
                }
                Some(_) => {
                    notes.push(format!(
                        "image `{}`: more than {MAX_IMAGES} base colour images; its materials show their base colour factor",
                        image.map_or("?", |i| i.name.as_str())
                    ));
                    0
                }
                None if image.is_some_and(|i| i.bytes.is_empty()) => {
                    notes.push(format!(
                        "image `{}` is embedded as a data: URI, which is not read: its materials show their base colour factor (export a .glb)",
                        image.map_or("?", |i| i.name.as_str())
                    ));
                    0
                }
                // Not decoded: `decode_images` noted why, or was not called.
                None => 0,
            };
            layer_of_image.push((wanted, layer));
            layer
        };
        let mirror_colour = |mirror: &ImportedMirror| {
            self.meshes
                .get(mirror.mesh)
                .map_or(Vec3::splat(0.8), colour_of)
        };
        let floor_colour = mirror.map_or(Vec3::splat(0.8), mirror_colour);
        let other_mirrors = self.mirrors.iter().skip(1).map(|m| {
            let rect = mirror_rect(m)?;
            Ok(Floor {
                point: rect.plane().point(),
                normal: rect.plane().normal(),
                size: rect.half_size() * 2.0,
                reflectivity: m.reflectivity,
                color: mirror_colour(m),
                roughness: 0.0,
                fresnel_f0: None,
            })
        });
        let other_mirrors = other_mirrors.collect::<Result<Vec<Floor>, ImportError>>()?;
        // The mirrors are what the renderer draws as mirrors: not solids as well.
        let is_mirror = |mesh: usize| self.mirrors.iter().any(|m| m.mesh == mesh);
        let objects: Vec<ImportedObject> = self
            .meshes
            .iter()
            .enumerate()
            .filter(|&(i, m)| !is_mirror(i) && !m.indices.is_empty())
            .map(|(_, mesh)| {
                let colour = colour_of(mesh).to_array();
                let image = layer_of(mesh, &mut notes);
                ImportedObject {
                    name: mesh.name.clone(),
                    vertices: mesh
                        .positions
                        .iter()
                        .zip(&mesh.normals)
                        .zip(&mesh.uvs)
                        .map(|((p, n), uv)| MeshVertex {
                            position: p.to_array(),
                            normal: n.to_array(),
                            color: colour,
                            uv: uv.to_array(),
                            image,
                        })
                        .collect(),
                    indices: mesh.indices.clone(),
                }
            })
            .collect();
        let vertices: usize = objects.iter().map(|o| o.vertices.len()).sum();
        let defaults = Scene::default();
        let centre = screen.corners.iter().sum::<Vec3>() / 4.0;
        let camera = match &self.camera {
            Some(c) => {
                let up_without_roll =
                    (Vec3::Y - Vec3::Y.dot(c.forward) * c.forward).normalize_or(Vec3::Y);
                if c.up.dot(up_without_roll) < 0.9999 {
                    notes.push(format!(
                        "camera `{}`: its roll is not used (the view keeps world +y up)",
                        c.name
                    ));
                }
                // Where it looks: the screen's depth along its line of sight, else 10 m out.
                let depth = (centre - c.eye).dot(c.forward);
                Camera {
                    eye: c.eye,
                    look_at: c.eye + c.forward * if depth > c.near { depth } else { 10.0 },
                    fov_y_deg: c.fov_y_deg,
                    near: c.near,
                    far: c.far.unwrap_or(defaults.camera.far),
                    roll_deg: 0.0,
                }
            }
            None => framing(&screen.corners, &defaults.camera),
        };
        let scene = Scene {
            floor: Floor {
                point: floor.plane().point(),
                normal: floor.plane().normal(),
                size: floor.half_size() * 2.0,
                reflectivity: mirror.map_or(0.0, |m| m.reflectivity),
                color: floor_colour,
                roughness: mirror.map_or(0.0, |m| m.roughness),
                fresnel_f0: None,
            },
            screen: Screen {
                corners: screen.corners,
            },
            other_screens: self.screens[1..]
                .iter()
                .map(|s| Screen { corners: s.corners })
                .collect(),
            other_mirrors,
            pillars: Vec::new(),
            benches: Vec::new(),
            light: Light {
                direction: self.light_direction.unwrap_or(defaults.light.direction),
                ambient: defaults.light.ambient,
            },
            camera,
            vertex_budget: (vertices as u32).clamp(1, MAX_VERTEX_BUDGET),
            imported: Some(std::sync::Arc::new(ImportedSolids { objects, images })),
            mirror_absent: mirror.is_none(),
            ..defaults
        };
        scene
            .validate()
            .map_err(|e| ImportError::Scene(e.to_string()))?;
        Ok((scene, notes))
    }
}

/// What the summary says of a file without a mirror.
const NO_MIRROR: &str = "no mirror found: the scene is drawn without a reflection; name one (ImportOptions::mirrors), mark it with extras {\"mirror\": {}}, or give it a metallic material (metallic >= 0.9, roughness <= 0.5)";

impl ImportedScene {
    /// The floor of a scene without a mirror, which nothing draws: a level rectangle a metre
    /// below everything, as wide as the scene, so that the renderer's frame is as for any.
    fn placeholder_floor(&self) -> Result<Rect3, ImportError> {
        let points = self
            .meshes
            .iter()
            .flat_map(|m| m.positions.iter())
            .chain(self.screens.iter().flat_map(|s| &s.corners));
        let (low, high) = points.fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(l, h), &p| (l.min(p), h.max(p)),
        );
        let centre = Vec3::new((low.x + high.x) / 2.0, low.y - 1.0, (low.z + high.z) / 2.0);
        let size = Vec2::new(high.x - low.x, high.z - low.z).max(Vec2::ONE);
        Rect3::new(centre, Vec3::Y, size).map_err(|e| ImportError::Scene(e.to_string()))
    }
}

/// The floor rectangle a mirror's outline is: four corners, along its plane's axes (world x
/// projected onto it, as [`Rect3`] has them), the only mirrors the renderer draws for now.
fn mirror_rect(mirror: &ImportedMirror) -> Result<Rect3, ImportError> {
    let refuse = |why: String| ImportError::BadMirror {
        name: mirror.name.clone(),
        why,
    };
    let centre = mirror.outline.iter().sum::<Vec3>() / mirror.outline.len().max(1) as f32;
    let normal = mirror.plane.normal();
    let plane = Plane::new(centre, normal).map_err(|e| refuse(e.to_string()))?;
    let (u, v) = plane.axes();
    let half = mirror.outline.iter().fold(Vec2::ZERO, |h, &p| {
        h.max(Vec2::new(
            (p - centre).dot(u).abs(),
            (p - centre).dot(v).abs(),
        ))
    });
    let rect = Rect3::new(centre, normal, half * 2.0).map_err(|e| refuse(e.to_string()))?;
    let tolerance = SHAPE_TOLERANCE * half.length() * 2.0;
    let fits = mirror.outline.len() == 4
        && rect
            .corners()
            .iter()
            .all(|c| mirror.outline.iter().any(|p| p.distance(*c) <= tolerance));
    if !fits {
        return Err(refuse(format!(
            "its outline ({} corners) is not a rectangle along world x (projected onto its plane, world z for a wall facing x): the only mirrors drawn for now",
            mirror.outline.len()
        )));
    }
    Ok(rect)
}

/// A view of the screen from its front, as the default camera's lens sees it: far enough for
/// the screen to fill half the height, at the height of its centre, looking a little down
/// towards its foot, where its reflection is.
fn framing(corners: &[Vec3; 4], lens: &Camera) -> Camera {
    let [tl, tr, _, bl] = *corners;
    let centre = corners.iter().sum::<Vec3>() / 4.0;
    let front = (bl - tl).cross(tr - tl).normalize_or(Vec3::Z);
    let height = tl.distance(bl).max(tl.distance(tr) * 9.0 / 16.0);
    let distance = height / (lens.fov_y_deg.to_radians() * 0.5).tan();
    let down = (tl - bl).normalize_or(Vec3::Y) * (0.25 * height);
    Camera {
        eye: centre + front * distance,
        look_at: centre - down,
        ..*lens
    }
}

/// Why a file was refused. Each names the part at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ImportError {
    /// Neither a .glb nor .gltf JSON of glTF 2.0's shape.
    #[error("not a glTF 2.0 file: {0}")]
    Parse(String),
    /// A required extension that changes what would be drawn (compressed meshes or textures).
    #[error("the file requires the glTF extension {0}, which this loader does not read; export without it")]
    RequiredExtension(String),
    /// A buffer the .gltf names is not among the files given.
    #[error(
        "buffer {index} ({uri}) is not among the files given: give the .gltf with its .bin files"
    )]
    MissingBuffer { index: usize, uri: String },
    /// An image the .gltf names is not among the files given.
    #[error(
        "image {index} ({uri}) is not among the files given: give the .gltf with its image files"
    )]
    MissingImage { index: usize, uri: String },
    /// An image whose bytes the file does not hold where it says.
    #[error("image {index}: {why}")]
    BadImage { index: usize, why: String },
    /// More encoded image bytes than a scene may have.
    #[error(
        "the file's base colour images take {bytes} bytes, more than the {limit} a scene may have"
    )]
    ImagesTooLarge { bytes: usize, limit: usize },
    /// A buffer embedded as a data: URI (base64 text), which is not read.
    #[error("buffer {index} is embedded as a data: URI, which this loader does not read: export a .glb (glTF binary) instead")]
    DataUri { index: usize },
    /// A buffer shorter than its accessors say, or an accessor the reader cannot read.
    #[error("mesh `{mesh}`: {what}")]
    BadMesh { mesh: String, what: String },
    /// A part marked as a screen that is not a planar parallelogram.
    #[error("screen `{name}`: {why}")]
    BadScreen { name: String, why: String },
    /// A part marked as a mirror (by name or extras) that is not a planar convex polygon, or
    /// not a rectangle along its plane's axes.
    #[error("mirror `{name}`: {why}")]
    BadMirror { name: String, why: String },
    /// More vertices than a scene may have.
    #[error("the scene has at least {vertices} vertices, more than the {limit} a scene may have")]
    TooLarge { vertices: usize, limit: usize },
    /// More triangle corners than a scene of the largest vertex count may have.
    #[error("the scene has at least {indices} triangle corners (indices), more than the {limit} a scene may have")]
    TooManyIndices { indices: usize, limit: usize },
    /// More screens than a scene may have ([`crate::scene::MAX_SCREENS`]).
    #[error("{found} screens found, more than the {limit} a scene may have (the geometric method tells their reflections apart by an 8-bit stencil mark each)")]
    TooManyScreens { found: usize, limit: usize },
    /// Nothing is marked or named as a screen.
    #[error("no screen found: name one (ImportOptions::screens), mark it with extras {{\"video\": true}}, or call it \"screen\"")]
    NoScreen,
    /// What was found makes no scene the renderer can draw (the scene's own check, which
    /// names the field).
    #[error("the scene made of the file is refused: {0}")]
    Scene(String),
}

/// A convention: what it is called, and whether it marks a part.
type Convention<'a> = (FoundBy, &'a dyn Fn(&Part) -> bool);

/// One primitive of one node, in world space, with what marks it.
struct Part {
    mesh: ImportedMesh,
    /// The node's, the mesh's and the material's names, those it has.
    names: Vec<String>,
    extras_video: bool,
    /// Extras `{"mirror": {...}}`.
    extras_mirror: Option<MirrorExtras>,
    video_texture: bool,
}

/// Reads a glTF 2.0 file: a .glb, or a .gltf whose external buffers are in `files` by the URI
/// the file gives them.
pub fn import_gltf(
    bytes: &[u8],
    files: &HashMap<String, Vec<u8>>,
    options: &ImportOptions,
) -> Result<ImportedScene, ImportError> {
    let file = readable_file(bytes, files)?;
    let FileParts {
        parts,
        materials,
        light_direction,
        camera,
        notes,
    } = read_file(&file)?;
    let mut scene = classify(parts, materials, light_direction, camera, notes, options)?;
    // The images of what is drawn: the solids (not the screens, whose video covers their
    // material, nor the mirrors, drawn in their base colour factor). A missing one is
    // refused; the images of what is not drawn are not needed, present or not.
    let mirrors: Vec<usize> = scene.mirrors.iter().map(|m| m.mesh).collect();
    let drawn: Vec<usize> = (scene.meshes.iter().enumerate())
        .filter(|(i, _)| !mirrors.contains(i))
        .filter_map(|(_, mesh)| mesh.material)
        .filter_map(|m| scene.materials.get(m)?.base_color_image)
        .collect();
    scene.images = base_colour_images(&file, &drawn, Missing::Refused)?;
    Ok(scene)
}

/// What [`base_colour_images`] does with an image it cannot find.
enum Missing {
    Refused,
    Skipped,
}

/// Every triangle primitive of the file's scene in world space, in the file's order (depth
/// first), before screens and mirrors are told apart.
pub fn read_triangles(
    bytes: &[u8],
    files: &HashMap<String, Vec<u8>>,
) -> Result<Vec<ImportedMesh>, ImportError> {
    Ok(read_file(&readable_file(bytes, files)?)?
        .parts
        .into_iter()
        .map(|p| p.mesh)
        .collect())
}

/// What a file holds, read: its parts, materials, light and camera, and notes.
struct FileParts {
    parts: Vec<Part>,
    materials: Vec<ImportedMaterial>,
    light_direction: Option<Vec3>,
    camera: Option<ImportedCamera>,
    notes: Vec<String>,
}

/// The base colour images of a file's materials, encoded, without reading its meshes: what a
/// page decodes before it imports the file ([`ImportedScene::decode_images`]). One that is
/// missing is left out here: the import refuses it by name if it is drawn.
pub fn read_images(
    bytes: &[u8],
    files: &HashMap<String, Vec<u8>>,
) -> Result<Vec<ImportedImage>, ImportError> {
    let file = readable_file(bytes, files)?;
    let named: Vec<usize> = file
        .materials()
        .iter()
        .filter_map(|m| m.base_color_image)
        .collect();
    base_colour_images(&file, &named, Missing::Skipped)
}

/// The file parsed, unless it requires an extension that is not read.
fn readable_file<'a>(
    bytes: &'a [u8],
    files: &'a HashMap<String, Vec<u8>>,
) -> Result<GltfFile<'a>, ImportError> {
    let file = GltfFile::parse(bytes, files)?;
    if let Some(required) = file
        .extensions_required()
        .find(|e| !READABLE_EXTENSIONS.contains(e))
    {
        return Err(ImportError::RequiredExtension(required.to_string()));
    }
    Ok(file)
}

fn imported_materials(file_materials: &[file::Material<'_>]) -> Vec<ImportedMaterial> {
    file_materials
        .iter()
        .enumerate()
        .map(|(i, m)| ImportedMaterial {
            name: m
                .name
                .map_or_else(|| format!("material {i}"), str::to_string),
            base_color: m.base_color,
            base_color_image: m.base_color_image,
            metallic: m.metallic,
            roughness: m.roughness,
        })
        .collect()
}

fn read_file(file: &GltfFile<'_>) -> Result<FileParts, ImportError> {
    let file_materials = file.materials();
    let materials = imported_materials(&file_materials);
    let mut notes: Vec<String> = file_materials
        .iter()
        .zip(&materials)
        .filter_map(|(m, imported)| {
            let why = m.texture_unread?;
            Some(format!("material `{}`: {why}", imported.name))
        })
        .collect();
    let mut parts = Vec::new();
    let (mut vertices, mut indices, limit) = (0_usize, 0_usize, MAX_VERTEX_BUDGET as usize);
    let mut light_direction = None;
    let mut camera = None;
    // Depth first, in the file's order (a stack, so each level is pushed reversed); a node met
    // again (a cycle, which glTF forbids) is refused rather than followed for ever.
    let mut stack: Vec<(usize, Mat4)> = file
        .scene_roots()
        .into_iter()
        .rev()
        .map(|n| (n, Mat4::IDENTITY))
        .collect();
    let mut visited = std::collections::HashSet::new();
    while let Some((node_index, parent)) = stack.pop() {
        if !visited.insert(node_index) {
            return Err(ImportError::Parse(format!(
                "node {node_index} is reached twice: glTF nodes form a tree"
            )));
        }
        let node = file.node(node_index)?;
        let world = parent * node.local;
        stack.extend(node.children.iter().rev().map(|&child| (child, world)));
        let node_name = node
            .name
            .map_or_else(|| format!("node {node_index}"), str::to_string);
        if let Some(light) = node.light {
            if file.light_is_directional(light) && light_direction.is_none() {
                light_direction = world.transform_vector3(Vec3::Z).try_normalize();
            } else {
                notes.push(format!(
                    "light `{node_name}`: only the first directional light is used"
                ));
            }
        }
        if let Some(cam) = node.camera {
            match file.perspective(cam) {
                Some((yfov, znear, zfar)) if camera.is_none() => {
                    camera = Some(ImportedCamera {
                        name: node_name.clone(),
                        eye: world.transform_point3(Vec3::ZERO),
                        forward: world.transform_vector3(-Vec3::Z).normalize_or(-Vec3::Z),
                        up: world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y),
                        fov_y_deg: yfov.to_degrees(),
                        near: znear,
                        far: zfar,
                    });
                }
                _ => notes.push(format!(
                    "camera `{node_name}`: only the first perspective camera is used"
                )),
            }
        }
        let Some(mesh_index) = node.mesh else {
            continue;
        };
        let mesh = file.mesh(mesh_index)?;
        let extras_video = has_video_extras(node.extras) || has_video_extras(mesh.extras);
        let extras_mirror = mirror_extras(node.extras).or(mirror_extras(mesh.extras));
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if primitive.mode != TRIANGLES {
                notes.push(format!(
                    "mesh `{node_name}` primitive {p}: mode {} is not drawn, only triangles",
                    primitive.mode
                ));
                continue;
            }
            let material = primitive.material.and_then(|i| file_materials.get(i));
            let mut names = vec![node_name.clone()];
            names.extend(mesh.name.map(str::to_string));
            names.extend(material.and_then(|m| m.name).map(str::to_string));
            let name = if mesh.primitives.len() > 1 {
                format!("{node_name} (primitive {p})")
            } else {
                node_name.clone()
            };
            // Counted before the primitive is read, so that a file claiming more vertices
            // than a scene may have (or one mesh instanced by many nodes) is refused before
            // its triangles fill the memory.
            let own = primitive.position.map_or(0, |a| file.accessor_count(a));
            vertices = vertices.saturating_add(own);
            indices =
                indices.saturating_add(primitive.indices.map_or(own, |a| file.accessor_count(a)));
            if vertices > limit {
                return Err(ImportError::TooLarge { vertices, limit });
            }
            if indices > INDICES_PER_VERTEX * limit {
                return Err(ImportError::TooManyIndices {
                    indices,
                    limit: INDICES_PER_VERTEX * limit,
                });
            }
            parts.push(Part {
                mesh: read_primitive(file, primitive, world, name)?,
                names,
                extras_video,
                extras_mirror,
                video_texture: material.is_some_and(|m| m.video_texture),
            });
        }
    }

    Ok(FileParts {
        parts,
        materials,
        light_direction,
        camera,
        notes,
    })
}

/// The images of `wanted` (indices into the file's images: base colour images; a file's
/// other images, normal maps and the like, are not drawn), their bytes out of the file or
/// the files given, in the file's order. One not found is refused by name, or left out.
fn base_colour_images(
    file: &GltfFile<'_>,
    wanted: &[usize],
    missing: Missing,
) -> Result<Vec<ImportedImage>, ImportError> {
    let mut images: Vec<ImportedImage> = Vec::new();
    let mut total = 0_usize;
    for (index, image) in file.images().into_iter().enumerate() {
        if !wanted.contains(&index) {
            continue;
        }
        let found = match image.bytes {
            ImageBytes::Found([]) => Err(ImportError::BadImage {
                index,
                why: "its bytes are empty".into(),
            }),
            ImageBytes::Found(bytes) => Ok(bytes.to_vec()),
            ImageBytes::DataUri => Ok(Vec::new()),
            ImageBytes::Missing(uri) => Err(ImportError::MissingImage { index, uri }),
            ImageBytes::Broken(why) => Err(ImportError::BadImage { index, why }),
        };
        let bytes = match (found, &missing) {
            (Ok(bytes), _) => bytes,
            (Err(error), Missing::Refused) => return Err(error),
            (Err(_), Missing::Skipped) => continue,
        };
        total += bytes.len();
        if total > MAX_IMAGE_FILE_BYTES {
            return Err(ImportError::ImagesTooLarge {
                bytes: total,
                limit: MAX_IMAGE_FILE_BYTES,
            });
        }
        images.push(ImportedImage {
            index,
            name: image
                .name
                .or(image.uri)
                .map_or_else(|| format!("image {index}"), str::to_string),
            mime_type: image.mime_type.map(str::to_string),
            bytes,
            decoded: None,
        });
    }
    let absent = wanted
        .iter()
        .find(|&&i| !images.iter().any(|image| image.index == i));
    if let (Some(&index), Missing::Refused) = (absent, missing) {
        return Err(ImportError::BadImage {
            index,
            why: "a material's base colour texture names it, and the file has no such image".into(),
        });
    }
    Ok(images)
}

/// The screens and mirrors among `parts`, by the first convention that finds any of each.
fn classify(
    parts: Vec<Part>,
    materials: Vec<ImportedMaterial>,
    light_direction: Option<Vec3>,
    camera: Option<ImportedCamera>,
    mut notes: Vec<String>,
    options: &ImportOptions,
) -> Result<ImportedScene, ImportError> {
    for name in options.screens.iter().chain(&options.mirrors) {
        if !parts.iter().any(|p| p.names.contains(name)) {
            notes.push(format!("no node, mesh or material is named `{name}`"));
        }
    }

    let screen_marks: [Convention; 4] = [
        (FoundBy::Named, &|p| named(p, &options.screens)),
        (FoundBy::Extras, &|p| p.extras_video),
        (FoundBy::VideoTexture, &|p| p.video_texture),
        (FoundBy::NameContains, &|p| {
            p.names.iter().any(|n| {
                let n = n.to_lowercase();
                n.contains("screen") || n.contains("video")
            })
        }),
    ];
    let (screen_parts, rest) = first_convention(parts, &screen_marks);
    let mut screens = Vec::new();
    for (part, found_by) in screen_parts {
        let corners = screen_corners(&part.mesh).map_err(|why| ImportError::BadScreen {
            name: part.mesh.name.clone(),
            why,
        })?;
        screens.push(ImportedScreen {
            name: part.mesh.name,
            corners,
            found_by,
        });
    }

    let material_of = |p: &Part| p.mesh.material.and_then(|i| materials.get(i));
    let smooth_metal = |p: &Part| {
        material_of(p).is_some_and(|m| m.metallic >= 0.9 && m.roughness <= 0.5)
            && planar_outline(&p.mesh).is_ok()
    };
    let mirror_marks: [Convention; 3] = [
        (FoundBy::Named, &|p| named(p, &options.mirrors)),
        (FoundBy::Extras, &|p| p.extras_mirror.is_some()),
        (FoundBy::Material, &smooth_metal),
    ];
    let (mirror_parts, rest) = first_convention(rest, &mirror_marks);
    let mut mirrors = Vec::new();
    let mut meshes: Vec<ImportedMesh> = rest.into_iter().map(|p| p.mesh).collect();
    for (part, found_by) in mirror_parts {
        let (plane, outline) =
            planar_outline(&part.mesh).map_err(|why| ImportError::BadMirror {
                name: part.mesh.name.clone(),
                why,
            })?;
        let extras = part.extras_mirror.unwrap_or_default();
        let material = material_of(&part);
        let roughness = extras
            .roughness
            .or(material.map(|m| m.roughness))
            .unwrap_or(0.0)
            .clamp(0.0, 1.0);
        // A metal reflects as much as it is metallic; glTF's default material is not.
        let reflectivity = extras
            .reflectivity
            .or(material.map(|m| m.metallic))
            .unwrap_or(0.0)
            .clamp(0.0, 1.0);
        mirrors.push(ImportedMirror {
            name: part.mesh.name.clone(),
            plane,
            outline,
            roughness,
            reflectivity,
            found_by,
            mesh: meshes.len(),
        });
        // A mirror is drawn too: its own material where nothing is reflected.
        meshes.push(part.mesh);
    }
    Ok(ImportedScene {
        meshes,
        materials,
        images: Vec::new(),
        screens,
        mirrors,
        light_direction,
        camera,
        notes,
    })
}

fn named(part: &Part, names: &[String]) -> bool {
    part.names.iter().any(|n| names.contains(n))
}

/// `{"video": true}`.
fn has_video_extras(extras: Option<&serde_json::Value>) -> bool {
    extras.is_some_and(|v| v.get("video") == Some(&serde_json::Value::Bool(true)))
}

/// What `{"mirror": {"roughness": r, "reflectivity": k}}` (or `"mirror": true`) says; each
/// number optional.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct MirrorExtras {
    roughness: Option<f32>,
    reflectivity: Option<f32>,
}

fn mirror_extras(extras: Option<&serde_json::Value>) -> Option<MirrorExtras> {
    let value = extras?;
    let number = |fields: &serde_json::Map<String, serde_json::Value>, key: &str| {
        fields
            .get(key)
            .and_then(serde_json::Value::as_f64)
            .map(|x| x as f32)
    };
    match value.get("mirror")? {
        serde_json::Value::Bool(true) => Some(MirrorExtras::default()),
        serde_json::Value::Object(fields) => Some(MirrorExtras {
            roughness: number(fields, "roughness"),
            reflectivity: number(fields, "reflectivity"),
        }),
        _ => None,
    }
}

/// The parts the first convention that finds any marks, each with it, and the others.
fn first_convention(
    parts: Vec<Part>,
    conventions: &[Convention],
) -> (Vec<(Part, FoundBy)>, Vec<Part>) {
    for &(found_by, marks) in conventions {
        if parts.iter().any(marks) {
            let (marked, rest): (Vec<Part>, Vec<Part>) = parts.into_iter().partition(marks);
            return (marked.into_iter().map(|p| (p, found_by)).collect(), rest);
        }
    }
    (Vec::new(), parts)
}

/// A triangle primitive's vertices in world space (`world` applied; normals by its inverse
/// transpose), its indices (0, 1, 2, ... where it has none).
fn read_primitive(
    file: &GltfFile,
    primitive: &file::Primitive,
    world: Mat4,
    name: String,
) -> Result<ImportedMesh, ImportError> {
    let bad = |what: &str| ImportError::BadMesh {
        mesh: name.clone(),
        what: what.to_string(),
    };
    let position = primitive
        .position
        .ok_or_else(|| bad("it has no positions"))?;
    let positions: Vec<Vec3> = file
        .read_floats::<3>(position)
        .map_err(|e| bad(&e))?
        .into_iter()
        .map(|p| world.transform_point3(Vec3::from_array(p)))
        .collect();
    if positions.iter().any(|p| !p.is_finite()) {
        return Err(bad("a position is not a finite number"));
    }
    if let Some(far) = positions
        .iter()
        .find(|p| p.abs().max_element() > MAX_COORDINATE)
    {
        return Err(bad(&format!(
            "a position ({:.3e}, {:.3e}, {:.3e}) lies beyond the {MAX_COORDINATE:e} units from the origin a scene may reach (single precision could not tell its points apart)",
            far.x, far.y, far.z
        )));
    }
    let indices: Vec<u32> = match primitive.indices {
        Some(accessor) => file.read_indices(accessor).map_err(|e| bad(&e))?,
        None => (0..positions.len() as u32).collect(),
    };
    if indices.len() % 3 != 0 {
        return Err(bad("its index count is not a multiple of 3"));
    }
    if let Some(&i) = indices.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(bad(&format!(
            "index {i} is past its {} vertices",
            positions.len()
        )));
    }
    let normal_from_local = Mat3::from_mat4(world).inverse().transpose();
    let normals: Vec<Vec3> = match primitive.normal {
        Some(accessor) => file
            .read_floats::<3>(accessor)
            .map_err(|e| bad(&e))?
            .into_iter()
            .map(|n| (normal_from_local * Vec3::from_array(n)).normalize_or(Vec3::Y))
            .collect(),
        None => {
            // No normals: each vertex takes the last triangle's that uses it (flat enough for
            // the Lambert term a scene without normals gets).
            let mut normals = vec![Vec3::Y; positions.len()];
            for t in indices.chunks_exact(3) {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| positions[i as usize]);
                let n = (b - a).cross(c - a).normalize_or(Vec3::Y);
                for &i in t {
                    normals[i as usize] = n;
                }
            }
            normals
        }
    };
    let uvs: Vec<Vec2> = match primitive.uv {
        Some(accessor) => file
            .read_floats::<2>(accessor)
            .map_err(|e| bad(&e))?
            .into_iter()
            .map(Vec2::from_array)
            .collect(),
        None => vec![Vec2::ZERO; positions.len()],
    };
    if uvs.iter().any(|uv| !uv.is_finite()) {
        return Err(bad("a texture coordinate is not a finite number"));
    }
    if normals.len() != positions.len() || uvs.len() != positions.len() {
        return Err(bad(
            "its normals or texture coordinates are not one per vertex",
        ));
    }
    Ok(ImportedMesh {
        name,
        positions,
        normals,
        uvs,
        indices,
        material: primitive.material,
    })
}

/// The plane a mesh lies in, facing the side its triangles face (counter-clockwise in glTF),
/// and its outline: the convex hull of its vertices, counter-clockwise seen from that side.
/// Refused, with the reason, where a vertex strays from the plane, the triangles do not cover
/// their hull (a concave or holed mesh), or it has no area.
fn planar_outline(mesh: &ImportedMesh) -> Result<(Plane, Vec<Vec3>), String> {
    let triangles: Vec<[Vec3; 3]> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]))
        .collect();
    // Twice each triangle's area along its normal, summed: the plane's facing, weighted by area.
    let area_vector: Vec3 = triangles
        .iter()
        .map(|[a, b, c]| (*b - *a).cross(*c - *a))
        .sum();
    let (low, high) = mesh.positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let size = (high - low).length();
    let tolerance = SHAPE_TOLERANCE * size;
    let centre = (low + high) * 0.5;
    let plane =
        Plane::new(centre, area_vector).map_err(|_| "its triangles have no area".to_string())?;
    if let Some(worst) = mesh
        .positions
        .iter()
        .map(|&p| plane.signed_distance(p).abs())
        .max_by(f32::total_cmp)
        .filter(|&d| d > tolerance)
    {
        return Err(format!(
            "it is not planar: a vertex lies {worst:.4} from its plane, more than {tolerance:.4} ({SHAPE_TOLERANCE} of its size)"
        ));
    }
    let (u, v) = plane.axes();
    let local = |p: Vec3| Vec2::new((p - centre).dot(u), (p - centre).dot(v));
    let hull = convex_hull(
        &mesh.positions.iter().map(|&p| local(p)).collect::<Vec<_>>(),
        tolerance,
    );
    if hull.len() < 3 {
        return Err("it has no area".to_string());
    }
    // The triangles cover the outline but for a strip of the tolerance's width along it.
    let hull_area = polygon_area(&hull);
    let covered = 0.5 * area_vector.length();
    let perimeter: f32 = hull
        .iter()
        .zip(hull.iter().cycle().skip(1))
        .map(|(a, b)| a.distance(*b))
        .sum();
    if (hull_area - covered).abs() > perimeter * tolerance {
        return Err(format!(
            "it is not a convex polygon: its triangles cover {covered:.4} of the {hull_area:.4} inside its outline"
        ));
    }
    // Each corner is the file's own vertex there, not one rebuilt from the plane's axes
    // (which would move it by rounding).
    let outline = hull
        .iter()
        .map(|q| {
            *mesh
                .positions
                .iter()
                .min_by(|a, b| local(**a).distance(*q).total_cmp(&local(**b).distance(*q)))
                .expect("a hull has vertices")
        })
        .collect();
    Ok((plane, outline))
}

/// A screen's corners, top-left, top-right, bottom-right, bottom-left: a planar outline of
/// four corners forming a parallelogram.
fn screen_corners(mesh: &ImportedMesh) -> Result<[Vec3; 4], String> {
    let (plane, outline) = planar_outline(mesh)?;
    let [a, b, c, d]: [Vec3; 4] = outline.clone().try_into().map_err(|_| {
        format!(
            "its outline has {} corners: a screen is a quadrilateral",
            outline.len()
        )
    })?;
    let size = (c - a).length().max((d - b).length());
    let off = (a + c - b - d).length();
    if off > SHAPE_TOLERANCE * size {
        return Err(format!(
            "it is not a parallelogram (its diagonals' midpoints are {off:.4} apart, more than {:.4}): the video maps onto a parallelogram",
            SHAPE_TOLERANCE * size
        ));
    }
    // Where the video's top-left is: the texture coordinates of the vertex at each corner,
    // glTF's (0, 0) the image's top-left; without them, world +y is up and the screen is seen
    // from the side its triangles face.
    let uv_at = |corner: Vec3| {
        mesh.positions
            .iter()
            .zip(&mesh.uvs)
            .min_by(|x, y| x.0.distance(corner).total_cmp(&y.0.distance(corner)))
            .map_or(Vec2::ZERO, |(_, &uv)| uv)
    };
    let corners = [a, b, c, d];
    let uvs = corners.map(uv_at);
    let spread = uvs.iter().fold(0.0f32, |m, uv| m.max(uv.distance(uvs[0])));
    let (up, right) = if spread > 1e-6 {
        // The direction in which v falls and u grows, fitted to the four corners.
        let gradient = |f: fn(Vec2) -> f32| {
            let mean = corners.iter().sum::<Vec3>() / 4.0;
            let value_mean = uvs.iter().map(|&uv| f(uv)).sum::<f32>() / 4.0;
            corners
                .iter()
                .zip(&uvs)
                .map(|(&p, &uv)| (p - mean) * (f(uv) - value_mean))
                .sum::<Vec3>()
        };
        (gradient(|uv| -uv.y), gradient(|uv| uv.x))
    } else {
        let n = plane.normal();
        let up = Vec3::Y - Vec3::Y.dot(n) * n;
        let up = if up.length() > 1e-3 {
            up
        } else {
            Vec3::Z - Vec3::Z.dot(n) * n
        };
        // Seen from the front (looking along -n), right is up x n.
        (up, up.cross(n))
    };
    let score = |p: Vec3, sx: f32, sy: f32| sx * p.dot(right) + sy * p.dot(up);
    let pick = |sx: f32, sy: f32| {
        *corners
            .iter()
            .max_by(|p, q| score(**p, sx, sy).total_cmp(&score(**q, sx, sy)))
            .expect("four corners")
    };
    let picked = [
        pick(-1.0, 1.0),
        pick(1.0, 1.0),
        pick(1.0, -1.0),
        pick(-1.0, -1.0),
    ];
    for (i, p) in picked.iter().enumerate() {
        if picked[..i].contains(p) {
            return Err(
                "its texture coordinates do not tell its corners apart (a screen's are those of a rectangle)"
                    .to_string(),
            );
        }
    }
    Ok(picked)
}

/// The convex hull of `points`, counter-clockwise, without corners within `tolerance` of the
/// line through their neighbours (Andrew's monotone chain).
fn convex_hull(points: &[Vec2], tolerance: f32) -> Vec<Vec2> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup_by(|a, b| a.distance(*b) <= tolerance);
    if sorted.len() < 3 {
        return sorted;
    }
    // Turns left by more than the tolerance: o, a, b with b at least `tolerance` off line oa.
    let left = |o: Vec2, a: Vec2, b: Vec2| {
        let edge = a - o;
        edge.perp_dot(b - o) > tolerance * edge.length()
    };
    let mut hull: Vec<Vec2> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(sorted.iter())
        } else {
            Box::new(sorted.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 && !left(hull[hull.len() - 2], hull[hull.len() - 1], p) {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The area of a counter-clockwise polygon.
fn polygon_area(polygon: &[Vec2]) -> f32 {
    0.5 * polygon
        .iter()
        .zip(polygon.iter().cycle().skip(1))
        .map(|(a, b)| a.perp_dot(*b))
        .sum::<f32>()
}
