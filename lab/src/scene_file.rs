//! A glTF scene read natively, as the page reads one in a browser: imported, its base colour
//! images decoded (here by the `image` crate, there by the browser), made the scene drawn.

use std::collections::HashMap;

use video_reflection::scene::gltf::{import_gltf, ImportError, ImportOptions, ImportedImage};
use video_reflection::scene::Rgba8Image;
use video_reflection::Scene;

/// A .glb, or a .gltf with its files by URI, as the scene drawn, and the notes on what it
/// leaves out.
pub fn scene_from_gltf(
    bytes: &[u8],
    files: &HashMap<String, Vec<u8>>,
) -> Result<(Scene, Vec<String>), ImportError> {
    let mut imported = import_gltf(bytes, files, &ImportOptions::default())?;
    imported.decode_images(decode_image);
    imported.to_scene()
}

/// A PNG or JPEG image's pixels, sRGB RGBA8.
pub fn decode_image(image: &ImportedImage) -> Result<Rgba8Image, String> {
    let decoded = image::load_from_memory(&image.bytes).map_err(|e| e.to_string())?;
    let rgba = decoded.to_rgba8();
    let (width, height) = rgba.dimensions();
    Rgba8Image::new(width, height, rgba.into_raw())
        .ok_or_else(|| format!("an image of {width}x{height} pixels"))
}
