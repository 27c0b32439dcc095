//! The one PNG writer of the lab, the tests and the `render` binary.

use std::path::Path;

/// Writes `rgba` (sRGB RGBA8, rows tightly packed, top row first) of `size` pixels to `path`,
/// tagged as sRGB and compressed well (contact sheets are committed).
pub fn write_rgba(path: &Path, size: (u32, u32), rgba: &[u8]) -> std::io::Result<()> {
    std::fs::write(path, encode_rgba(size, rgba)?)
}

/// The PNG file [`write_rgba`] writes, as bytes (an image a .glb embeds).
pub fn encode_rgba((width, height): (u32, u32), rgba: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    encoder.set_compression(png::Compression::Best);
    encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(rgba))
        .map_err(std::io::Error::other)?;
    Ok(bytes)
}
