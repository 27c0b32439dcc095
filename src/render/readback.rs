//! Reading a rendered RGBA8 texture back to the CPU, natively and in a browser: the map
//! callback is awaited by asking the platform to let the GPU progress until it has fired.

use std::sync::{Arc, Mutex};

use super::{Platform, RenderError};

/// The texture's pixels, 4 bytes each, rows tightly packed, top row first.
pub async fn read_texture_rgba(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    platform: &impl Platform,
) -> Result<Vec<u8>, RenderError> {
    read_level_rgba(device, queue, texture, 0, platform).await
}

/// One mip level's pixels, as [`read_texture_rgba`] reads the first.
pub(crate) async fn read_level_rgba(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    level: u32,
    platform: &impl Platform,
) -> Result<Vec<u8>, RenderError> {
    let size = texture.size().mip_level_size(level, texture.dimension());
    let (width, height) = (size.width, size.height);
    let row = 4 * width;
    let padded_row =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded_row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("readback"),
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            mip_level: level,
            ..texture.as_image_copy()
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(height),
            },
        },
        size,
    );
    queue.submit([encoder.finish()]);

    let data = read_buffer(device, &buffer, platform).await?;
    let mut pixels = Vec::with_capacity((row * height) as usize);
    for padded in data.chunks_exact(padded_row as usize) {
        pixels.extend_from_slice(&padded[..row as usize]);
    }
    Ok(pixels)
}

/// Maps a MAP_READ buffer once the GPU has finished writing it, and copies its bytes out.
pub async fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    platform: &impl Platform,
) -> Result<Vec<u8>, RenderError> {
    let slice = buffer.slice(..);
    let mapped = Arc::new(Mutex::new(None));
    let slot = Arc::clone(&mapped);
    slice.map_async(wgpu::MapMode::Read, move |result| {
        *slot.lock().expect("not poisoned") = Some(result);
    });
    let result = loop {
        platform.wait_for_gpu(device).await;
        if let Some(result) = mapped.lock().expect("not poisoned").take() {
            break result;
        }
    };
    result.map_err(|e| RenderError::Readback(e.to_string()))?;
    let bytes = slice
        .get_mapped_range()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}
