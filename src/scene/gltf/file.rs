//! The parts of a glTF 2.0 file the importer reads, over serde_json's `Value`: the container
//! (.glb or .gltf JSON), buffers, accessors (with byte strides and normalised integers),
//! nodes, meshes, materials, cameras and `KHR_lights_punctual` lights.
//!
//! Why not the `gltf` crate: its typed deserialisers (one per glTF type, monomorphised for
//! serde_json) added 142 KB gzipped to the WebGPU-only build (197,103 to 338,832 bytes), over
//! the 280,000 the component may weigh; a reader over the `Value` the component already parses
//! scene JSON with costs a fraction of that. The `gltf` crate stays the judge:
//! tests/scene_import.rs reads every test file with both and requires the same triangles.

use std::collections::HashMap;

use glam::{Mat4, Quat, Vec3, Vec4};
use serde_json::Value;

use super::ImportError;

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// A parsed file and its buffers' bytes.
pub(super) struct GltfFile<'a> {
    doc: Value,
    buffers: Vec<&'a [u8]>,
    files: &'a HashMap<String, Vec<u8>>,
}

/// An image's encoded bytes, where the file keeps them.
pub(super) enum ImageBytes<'a> {
    /// In a buffer view, or in a given file.
    Found(&'a [u8]),
    /// Embedded as a data: URI (base64 text), which is not read.
    DataUri,
    /// Named by a URI that is not among the files given.
    Missing(String),
    /// Neither a buffer view nor a URI, or a view outside its buffer.
    Broken(String),
}

/// One entry of the file's `images`.
pub(super) struct Image<'a> {
    pub name: Option<&'a str>,
    pub uri: Option<&'a str>,
    pub mime_type: Option<&'a str>,
    pub bytes: ImageBytes<'a>,
}

/// What a node holds, as the file says it.
pub(super) struct Node<'a> {
    pub name: Option<&'a str>,
    /// Its transform relative to its parent.
    pub local: Mat4,
    pub children: Vec<usize>,
    pub mesh: Option<usize>,
    pub camera: Option<usize>,
    /// A `KHR_lights_punctual` light.
    pub light: Option<usize>,
    pub extras: Option<&'a Value>,
}

/// A primitive: its accessors, material and mode.
pub(super) struct Primitive {
    pub position: Option<usize>,
    pub normal: Option<usize>,
    pub uv: Option<usize>,
    pub indices: Option<usize>,
    pub material: Option<usize>,
    /// glTF's topology: 4 is triangles.
    pub mode: u64,
}

pub(super) struct Mesh<'a> {
    pub name: Option<&'a str>,
    pub extras: Option<&'a Value>,
    pub primitives: Vec<Primitive>,
}

/// A material's metallic-roughness factors, as the file gives them (glTF's defaults else).
pub(super) struct Material<'a> {
    pub name: Option<&'a str>,
    pub base_color: Vec4,
    pub metallic: f32,
    pub roughness: f32,
    /// The base colour texture's image, and whether that texture carries a video extension.
    pub base_color_image: Option<usize>,
    pub video_texture: bool,
    /// What of its base colour texture is not applied, in words: a `KHR_texture_transform`,
    /// a second set of texture coordinates.
    pub texture_unread: Option<&'static str>,
}

/// The file a URI names among those given: by the URI as written, else as decoded
/// (`My%20Scene.bin` is the file "My Scene.bin"), else by its last part (a file dropped or
/// chosen has a name but no folder: `buffers/room.bin` is "room.bin").
fn given_file<'f>(files: &'f HashMap<String, Vec<u8>>, uri: &str) -> Option<&'f [u8]> {
    let decoded: String = percent_encoding::percent_decode_str(uri)
        .decode_utf8_lossy()
        .into_owned();
    let last = decoded.rsplit('/').next().unwrap_or_default();
    let found = files
        .get(uri)
        .or_else(|| files.get(decoded.as_str()))
        .or_else(|| files.get(last));
    found.map(Vec::as_slice)
}

fn parse_error(what: impl Into<String>) -> ImportError {
    ImportError::Parse(what.into())
}

fn index(value: &Value) -> Option<usize> {
    value.as_u64().map(|i| i as usize)
}

fn number(value: &Value, default: f32) -> f32 {
    value.as_f64().map_or(default, |x| x as f32)
}

/// `count` numbers of the array `value`, or `None` when it is not one.
fn numbers<const N: usize>(value: &Value) -> Option<[f32; N]> {
    let array = value.as_array()?;
    if array.len() != N {
        return None;
    }
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(array) {
        *o = v.as_f64()? as f32;
    }
    Some(out)
}

impl<'a> GltfFile<'a> {
    /// A .glb (`bytes` starting with its magic) or .gltf JSON; external buffers from `files`
    /// by the URI the file gives them.
    pub fn parse(
        bytes: &'a [u8],
        files: &'a HashMap<String, Vec<u8>>,
    ) -> Result<Self, ImportError> {
        let (json, bin) = if bytes.starts_with(GLB_MAGIC) {
            split_glb(bytes)?
        } else {
            (bytes, None)
        };
        let doc: Value = serde_json::from_slice(json).map_err(|e| parse_error(e.to_string()))?;
        let version = doc["asset"]["version"].as_str().ok_or_else(|| {
            parse_error("asset.version is missing (every glTF file has one, \"2.0\")")
        })?;
        if !version.starts_with("2.") {
            return Err(parse_error(format!(
                "asset.version is \"{version}\", not 2.x"
            )));
        }
        let mut buffers = Vec::new();
        for (i, buffer) in doc["buffers"].as_array().into_iter().flatten().enumerate() {
            let data = match buffer["uri"].as_str() {
                None => bin.ok_or_else(|| ImportError::MissingBuffer {
                    index: i,
                    uri: "the .glb's binary chunk".to_string(),
                })?,
                Some(uri) if uri.starts_with("data:") => {
                    return Err(ImportError::DataUri { index: i })
                }
                Some(uri) => given_file(files, uri).ok_or_else(|| ImportError::MissingBuffer {
                    index: i,
                    uri: uri.to_string(),
                })?,
            };
            let length = buffer["byteLength"].as_u64().unwrap_or(0) as usize;
            if data.len() < length {
                return Err(parse_error(format!(
                    "buffers[{i}] holds {} bytes, fewer than its byteLength {length}",
                    data.len()
                )));
            }
            buffers.push(data);
        }
        Ok(Self {
            doc,
            buffers,
            files,
        })
    }

    /// The file's images, in its order.
    pub fn images(&self) -> Vec<Image<'_>> {
        let images = self.doc["images"].as_array().into_iter().flatten();
        images
            .map(|image| {
                let bytes = match (index(&image["bufferView"]), image["uri"].as_str()) {
                    (Some(view), _) => self
                        .buffer_view(view)
                        .map_or_else(ImageBytes::Broken, ImageBytes::Found),
                    (None, Some(uri)) if uri.starts_with("data:") => ImageBytes::DataUri,
                    (None, Some(uri)) => given_file(self.files, uri)
                        .map_or_else(|| ImageBytes::Missing(uri.to_string()), ImageBytes::Found),
                    (None, None) => ImageBytes::Broken("neither a buffer view nor a URI".into()),
                };
                Image {
                    name: image["name"].as_str(),
                    uri: image["uri"].as_str().filter(|u| !u.starts_with("data:")),
                    mime_type: image["mimeType"].as_str(),
                    bytes,
                }
            })
            .collect()
    }

    /// A buffer view's bytes, checked against its buffer.
    fn buffer_view(&self, view_index: usize) -> Result<&'a [u8], String> {
        let view = &self.doc["bufferViews"][view_index];
        let buffer = index(&view["buffer"])
            .and_then(|b| self.buffers.get(b))
            .ok_or_else(|| format!("buffer view {view_index} names no buffer of the file"))?;
        let offset = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        let length = view["byteLength"].as_u64().unwrap_or(0) as usize;
        buffer
            .get(offset..offset.saturating_add(length))
            .ok_or_else(|| {
                format!(
                    "buffer view {view_index} ({length} bytes from {offset}) runs past its buffer's {} bytes",
                    buffer.len()
                )
            })
    }

    pub fn extensions_required(&self) -> impl Iterator<Item = &str> {
        self.doc["extensionsRequired"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Value::as_str)
    }

    /// The root nodes of the default scene (else the first).
    pub fn scene_roots(&self) -> Vec<usize> {
        let scene = index(&self.doc["scene"]).unwrap_or(0);
        self.doc["scenes"][scene]["nodes"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(index)
            .collect()
    }

    pub fn node(&self, i: usize) -> Result<Node<'_>, ImportError> {
        let node = &self.doc["nodes"][i];
        if !node.is_object() {
            return Err(parse_error(format!("node {i} does not exist")));
        }
        let local = match numbers::<16>(&node["matrix"]) {
            Some(m) => Mat4::from_cols_array(&m),
            None => {
                let t = numbers::<3>(&node["translation"]).map_or(Vec3::ZERO, Vec3::from_array);
                let r = numbers::<4>(&node["rotation"])
                    .map_or(Quat::IDENTITY, |q| Quat::from_array(q).normalize());
                let s = numbers::<3>(&node["scale"]).map_or(Vec3::ONE, Vec3::from_array);
                Mat4::from_scale_rotation_translation(s, r, t)
            }
        };
        Ok(Node {
            name: node["name"].as_str(),
            local,
            children: node["children"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(index)
                .collect(),
            mesh: index(&node["mesh"]),
            camera: index(&node["camera"]),
            light: index(&node["extensions"]["KHR_lights_punctual"]["light"]),
            extras: node.get("extras"),
        })
    }

    pub fn mesh(&self, i: usize) -> Result<Mesh<'_>, ImportError> {
        let mesh = &self.doc["meshes"][i];
        if !mesh.is_object() {
            return Err(parse_error(format!("mesh {i} does not exist")));
        }
        let primitives = mesh["primitives"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|p| Primitive {
                position: index(&p["attributes"]["POSITION"]),
                normal: index(&p["attributes"]["NORMAL"]),
                uv: index(&p["attributes"]["TEXCOORD_0"]),
                indices: index(&p["indices"]),
                material: index(&p["material"]),
                mode: p["mode"].as_u64().unwrap_or(4),
            })
            .collect();
        Ok(Mesh {
            name: mesh["name"].as_str(),
            extras: mesh.get("extras"),
            primitives,
        })
    }

    pub fn materials(&self) -> Vec<Material<'_>> {
        self.doc["materials"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|m| {
                let pbr = &m["pbrMetallicRoughness"];
                let texture =
                    index(&pbr["baseColorTexture"]["index"]).map(|t| &self.doc["textures"][t]);
                let extensions = texture.map(|t| &t["extensions"]);
                Material {
                    name: m["name"].as_str(),
                    base_color: numbers::<4>(&pbr["baseColorFactor"])
                        .map_or(Vec4::ONE, Vec4::from_array),
                    metallic: number(&pbr["metallicFactor"], 1.0),
                    roughness: number(&pbr["roughnessFactor"], 1.0),
                    base_color_image: texture.and_then(|t| index(&t["source"])),
                    video_texture: extensions.is_some_and(|e| {
                        e.get("KHR_texture_video").is_some() || e.get("EXT_texture_video").is_some()
                    }),
                    texture_unread: if pbr["baseColorTexture"]["extensions"]
                        .get("KHR_texture_transform")
                        .is_some()
                    {
                        Some("its KHR_texture_transform is not applied")
                    } else if pbr["baseColorTexture"]["texCoord"]
                        .as_u64()
                        .is_some_and(|t| t != 0)
                    {
                        Some("it reads a second set of texture coordinates; the first is used")
                    } else if texture.is_some_and(|t| self.sampler_is_not_ours(&t["sampler"])) {
                        Some("its sampler's clamped or mirrored wrapping, or nearest filtering, is not applied: it repeats, filtered linearly")
                    } else {
                        None
                    },
                }
            })
            .collect()
    }

    /// Whether the texture sampler `sampler` (an index, or none: glTF's default) wraps other
    /// than by repeating or magnifies to the nearest texel, which the renderer does not.
    fn sampler_is_not_ours(&self, sampler: &Value) -> bool {
        const REPEAT: u64 = 10497;
        const NEAREST: u64 = 9728;
        let Some(s) = index(sampler).map(|s| &self.doc["samplers"][s]) else {
            return false;
        };
        let wraps_otherwise = |w: &Value| w.as_u64().is_some_and(|w| w != REPEAT);
        wraps_otherwise(&s["wrapS"])
            || wraps_otherwise(&s["wrapT"])
            || s["magFilter"].as_u64() == Some(NEAREST)
    }

    /// A perspective camera's `(yfov, znear, zfar)`; `None` for an orthographic one.
    pub fn perspective(&self, camera: usize) -> Option<(f32, f32, Option<f32>)> {
        let camera = &self.doc["cameras"][camera];
        if camera["type"].as_str() != Some("perspective") {
            return None;
        }
        let p = &camera["perspective"];
        Some((
            number(&p["yfov"], 0.8),
            number(&p["znear"], 0.05),
            p["zfar"].as_f64().map(|z| z as f32),
        ))
    }

    pub fn light_is_directional(&self, light: usize) -> bool {
        self.doc["extensions"]["KHR_lights_punctual"]["lights"][light]["type"].as_str()
            == Some("directional")
    }

    /// The accessor's elements as `N` floats each: float components as they are, integer ones
    /// normalised to [0, 1] or [-1, 1] where the accessor says so, as glTF defines.
    pub fn read_floats<const N: usize>(&self, accessor: usize) -> Result<Vec<[f32; N]>, String> {
        let view = self.accessor_view(accessor, N)?;
        let normalized = view.normalized;
        let read = |bytes: &[u8]| -> f32 {
            match view.component_type {
                5126 => f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
                5121 if normalized => f32::from(bytes[0]) / 255.0,
                5123 if normalized => f32::from(u16::from_le_bytes([bytes[0], bytes[1]])) / 65535.0,
                5120 if normalized => (f32::from(bytes[0] as i8) / 127.0).max(-1.0),
                5122 if normalized => {
                    (f32::from(i16::from_le_bytes([bytes[0], bytes[1]])) / 32767.0).max(-1.0)
                }
                5121 => f32::from(bytes[0]),
                5123 => f32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
                5120 => f32::from(bytes[0] as i8),
                5122 => f32::from(i16::from_le_bytes([bytes[0], bytes[1]])),
                _ => f32::NAN,
            }
        };
        if !matches!(view.component_type, 5120 | 5121 | 5122 | 5123 | 5126) {
            return Err(format!(
                "accessor {accessor}: component type {} is not one of vertex data",
                view.component_type
            ));
        }
        Ok(view
            .elements()
            .map(|element| {
                let mut out = [0.0; N];
                for (k, o) in out.iter_mut().enumerate() {
                    *o = read(&element[k * view.component_size..]);
                }
                out
            })
            .collect())
    }

    /// How many elements an accessor says it has, before any is read (0 when it says none).
    pub fn accessor_count(&self, accessor: usize) -> usize {
        self.doc["accessors"][accessor]["count"]
            .as_u64()
            .map_or(0, |n| usize::try_from(n).unwrap_or(usize::MAX))
    }

    /// An index accessor's values (unsigned bytes, shorts or ints).
    pub fn read_indices(&self, accessor: usize) -> Result<Vec<u32>, String> {
        let view = self.accessor_view(accessor, 1)?;
        let read: fn(&[u8]) -> u32 = match view.component_type {
            5121 => |b| u32::from(b[0]),
            5123 => |b| u32::from(u16::from_le_bytes([b[0], b[1]])),
            5125 => |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            other => {
                return Err(format!(
                    "accessor {accessor}: indices of component type {other}, not unsigned bytes, shorts or ints"
                ))
            }
        };
        Ok(view.elements().map(read).collect())
    }

    /// Where an accessor's elements lie, checked against its buffer view and buffer.
    fn accessor_view(
        &self,
        accessor: usize,
        components: usize,
    ) -> Result<AccessorView<'_>, String> {
        let a = &self.doc["accessors"][accessor];
        if !a.is_object() {
            return Err(format!("accessor {accessor} does not exist"));
        }
        if a.get("sparse").is_some() {
            return Err(format!("accessor {accessor} is sparse, which is not read"));
        }
        let expected = ["SCALAR", "VEC2", "VEC3", "VEC4"][components.clamp(1, 4) - 1];
        if a["type"].as_str() != Some(expected) {
            return Err(format!(
                "accessor {accessor} is {}, not {expected}",
                a["type"].as_str().unwrap_or("of no type")
            ));
        }
        let component_type = a["componentType"].as_u64().unwrap_or(0);
        let component_size = match component_type {
            5120 | 5121 => 1,
            5122 | 5123 => 2,
            5125 | 5126 => 4,
            other => {
                return Err(format!(
                    "accessor {accessor}: component type {other} is not glTF's"
                ))
            }
        };
        let count = a["count"].as_u64().unwrap_or(0) as usize;
        let element = component_size * components;
        let Some(view_index) = index(&a["bufferView"]) else {
            return Err(format!(
                "accessor {accessor} has no buffer view (all zeros), which is not read"
            ));
        };
        let view_bytes = self.buffer_view(view_index)?;
        let stride = self.doc["bufferViews"][view_index]["byteStride"]
            .as_u64()
            .map_or(element, |s| s as usize)
            .max(element);
        let offset = a["byteOffset"].as_u64().unwrap_or(0) as usize;
        let needed = if count == 0 {
            0
        } else {
            offset + stride * (count - 1) + element
        };
        if needed > view_bytes.len() {
            return Err(format!(
                "accessor {accessor}: its {count} elements need {needed} bytes of buffer view {view_index}, which has {}",
                view_bytes.len()
            ));
        }
        Ok(AccessorView {
            // An accessor of no elements may start anywhere: it reads nothing.
            bytes: view_bytes.get(offset..).unwrap_or_default(),
            count,
            stride,
            element,
            component_type,
            component_size,
            normalized: a["normalized"].as_bool().unwrap_or(false),
        })
    }
}

struct AccessorView<'a> {
    bytes: &'a [u8],
    count: usize,
    stride: usize,
    element: usize,
    component_type: u64,
    component_size: usize,
    normalized: bool,
}

impl AccessorView<'_> {
    fn elements(&self) -> impl Iterator<Item = &[u8]> + '_ {
        (0..self.count).map(|i| &self.bytes[i * self.stride..i * self.stride + self.element])
    }
}

/// The JSON chunk and the binary chunk (if any) of a .glb.
fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), ImportError> {
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let version = word(4).ok_or_else(|| parse_error("a .glb shorter than its header"))?;
    if version != 2 {
        return Err(parse_error(format!("a .glb of version {version}, not 2")));
    }
    let length = (word(8).unwrap_or(0) as usize).min(bytes.len());
    let mut chunks = Vec::new();
    let mut at = 12;
    while at + 8 <= length {
        let (size, kind) = (word(at).unwrap_or(0) as usize, word(at + 4).unwrap_or(0));
        let body = bytes.get(at + 8..at + 8 + size).ok_or_else(|| {
            parse_error(format!(
                "a .glb chunk of {size} bytes runs past the file's end"
            ))
        })?;
        chunks.push((kind, body));
        at += 8 + size;
    }
    let json = chunks
        .iter()
        .find(|(kind, _)| *kind == CHUNK_JSON)
        .map(|(_, body)| *body)
        .ok_or_else(|| parse_error("a .glb without its JSON chunk"))?;
    let bin = chunks
        .iter()
        .find(|(kind, _)| *kind == CHUNK_BIN)
        .map(|(_, body)| *body);
    Ok((json, bin))
}
