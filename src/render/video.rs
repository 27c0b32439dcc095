//! The video texture: one texture holding the current video frame, sampled by the screen and
//! by its reflection in the same rendered frame. It is written once per new video frame.
//!
//! Its bind group is group 1 of every scene pipeline: the textures any draw may read, the
//! video frame (bindings 0 and 1) and the scene's base colour images (2 and 3, one texture
//! array, see [`crate::scene::BaseColourLayers`]); they share a group because WebGPU
//! promises four groups and the glossy methods use the other two. A pass that reads the
//! frame alone (a prefilter) binds [`VideoTexture::source_bind_group`].

use crate::scene::BaseColourLayers;

/// sRGB-encoded: the sampler decodes to linear, the sRGB target encodes back, so an unlit
/// screen shows the video's own sRGB values.
pub const VIDEO_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Why a video frame was not uploaded. The previous frame stays on the screen.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VideoError {
    /// The pixel data does not match the stated size.
    #[error("a {width}x{height} RGBA frame needs {expected} bytes, got {actual}")]
    WrongLength {
        width: u32,
        height: u32,
        expected: usize,
        actual: usize,
    },
    /// Zero, or larger than the device's largest texture.
    #[error("a {width}x{height} video frame is outside 1..={max} pixels a side")]
    BadSize { width: u32, height: u32, max: u32 },
    /// The element has no frame to copy yet (`readyState` < HAVE_CURRENT_DATA).
    #[error("the video has no frame yet (readyState {0})")]
    NotReady(u16),
    /// The element reports a media error.
    #[error("the video failed to load or decode (MediaError code {code}: {message})")]
    Media { code: u16, message: String },
    /// A cross-origin video without CORS approval cannot be read into a texture.
    #[error("the video at {0} is from another origin (or redirects to one) and was not loaded with CORS (set crossorigin=\"anonymous\" and serve it with Access-Control-Allow-Origin)")]
    CrossOrigin(String),
}

pub struct VideoTexture {
    layout: wgpu::BindGroupLayout,
    source_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    texture: wgpu::Texture,
    base_colours: wgpu::Texture,
    base_colour_sampler: wgpu::Sampler,
    bind_group: wgpu::BindGroup,
    source_bind_group: wgpu::BindGroup,
    uploads: u64,
}

/// See `OwnedTarget`'s `Drop`: the frame's memory is freed with the renderer, not later.
impl Drop for VideoTexture {
    fn drop(&mut self) {
        self.texture.destroy();
        self.base_colours.destroy();
    }
}

/// sRGB-encoded, as glTF's base colour images are: the sampler filters in linear light.
const BASE_COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

impl VideoTexture {
    pub(crate) fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let texture_entry = |binding, view_dimension| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension,
                multisampled: false,
            },
            count: None,
        };
        let sampler_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("textures: video and base colours"),
            entries: &[
                texture_entry(0, wgpu::TextureViewDimension::D2),
                sampler_entry(1),
                texture_entry(2, wgpu::TextureViewDimension::D2Array),
                sampler_entry(3),
            ],
        });
        let source_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("video"),
            entries: &[
                texture_entry(0, wgpu::TextureViewDimension::D2),
                sampler_entry(1),
            ],
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("video"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        // glTF's default sampler: repeating, filtered between texels and between levels.
        let base_colour_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("base colours"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let texture = Self::create_texture(device, 1, 1);
        let none = BaseColourLayers::new(&[]);
        let base_colours = Self::create_base_colours(device, queue, &none);
        let (bind_group, source_bind_group) = Self::create_bind_groups(
            device,
            [&layout, &source_layout],
            [&sampler, &base_colour_sampler],
            &texture,
            &base_colours,
        );
        let mut video = Self {
            layout,
            source_layout,
            sampler,
            texture,
            base_colours,
            base_colour_sampler,
            bind_group,
            source_bind_group,
            uploads: 0,
        };
        // A dark grey placeholder until the first frame arrives.
        video.write(queue, 1, 1, &[40, 40, 44, 255]);
        video.uploads = 0;
        video
    }

    /// The texture array of `layers`, every level written, in [`allocated_layers`] layers.
    fn create_base_colours(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layers: &BaseColourLayers,
    ) -> wgpu::Texture {
        let side = layers.side;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("base colours"),
            size: wgpu::Extent3d {
                width: side,
                height: side,
                depth_or_array_layers: allocated_layers(layers.layer_count),
            },
            mip_level_count: layers.levels.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: BASE_COLOUR_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (level, texels) in layers.levels.iter().enumerate() {
            let level_side = (side >> level).max(1);
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: level as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                texels,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * level_side),
                    rows_per_image: Some(level_side),
                },
                wgpu::Extent3d {
                    width: level_side,
                    height: level_side,
                    depth_or_array_layers: layers.layer_count,
                },
            );
        }
        texture
    }

    /// Replaces the scene's base colour images.
    pub(crate) fn set_base_colours(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layers: &BaseColourLayers,
    ) {
        let old = std::mem::replace(
            &mut self.base_colours,
            Self::create_base_colours(device, queue, layers),
        );
        self.rebuild_bind_groups(device);
        old.destroy();
    }

    fn rebuild_bind_groups(&mut self, device: &wgpu::Device) {
        (self.bind_group, self.source_bind_group) = Self::create_bind_groups(
            device,
            [&self.layout, &self.source_layout],
            [&self.sampler, &self.base_colour_sampler],
            &self.texture,
            &self.base_colours,
        );
    }

    fn create_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some("video frame"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: VIDEO_FORMAT,
            // RENDER_ATTACHMENT: WebGPU's copyExternalImageToTexture requires it.
            usage: wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_DST
                | wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
    }

    /// The scene pipelines' group 1, and the video frame's own group.
    fn create_bind_groups(
        device: &wgpu::Device,
        [layout, source_layout]: [&wgpu::BindGroupLayout; 2],
        [sampler, base_colour_sampler]: [&wgpu::Sampler; 2],
        texture: &wgpu::Texture,
        base_colours: &wgpu::Texture,
    ) -> (wgpu::BindGroup, wgpu::BindGroup) {
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let base_colours = base_colours.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let textures = super::pipeline::group_in_binding_order(
            device,
            "textures: video and base colours",
            layout,
            [
                wgpu::BindingResource::TextureView(&view),
                wgpu::BindingResource::Sampler(sampler),
                wgpu::BindingResource::TextureView(&base_colours),
                wgpu::BindingResource::Sampler(base_colour_sampler),
            ],
        );
        let source =
            super::pipeline::texture_sampler_group(device, "video", source_layout, &view, sampler);
        (textures, source)
    }

    /// Group 1 of the scene pipelines: the frame and the base colour images.
    pub(crate) fn bind_group_layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    pub(crate) fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }

    /// The frame alone, a texture and a sampler: what a pass that reads it as its source
    /// binds, and the layout of any such pair.
    pub(crate) fn source_layout(&self) -> &wgpu::BindGroupLayout {
        &self.source_layout
    }

    pub(crate) fn source_bind_group(&self) -> &wgpu::BindGroup {
        &self.source_bind_group
    }

    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    /// Frames uploaded so far.
    pub fn uploads(&self) -> u64 {
        self.uploads
    }

    /// Makes the texture `width` x `height`, checked against the device's limit.
    fn resize(&mut self, device: &wgpu::Device, width: u32, height: u32) -> Result<(), VideoError> {
        let max = device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(VideoError::BadSize { width, height, max });
        }
        if self.texture.width() != width || self.texture.height() != height {
            let old = std::mem::replace(
                &mut self.texture,
                Self::create_texture(device, width, height),
            );
            self.rebuild_bind_groups(device);
            // Freed now rather than when JavaScript collects it (WebGPU).
            old.destroy();
        }
        Ok(())
    }

    fn write(&mut self, queue: &wgpu::Queue, width: u32, height: u32, rgba: &[u8]) {
        queue.write_texture(
            self.texture.as_image_copy(),
            rgba,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * width),
                rows_per_image: Some(height),
            },
            self.texture.size(),
        );
        self.uploads += 1;
    }

    /// Uploads one frame of tightly packed sRGB RGBA8 pixels, top row first.
    pub fn upload_rgba(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        width: u32,
        height: u32,
        rgba: &[u8],
    ) -> Result<(), VideoError> {
        let expected = 4 * width as usize * height as usize;
        if rgba.len() != expected {
            return Err(VideoError::WrongLength {
                width,
                height,
                expected,
                actual: rgba.len(),
            });
        }
        self.resize(device, width, height)?;
        self.write(queue, width, height, rgba);
        Ok(())
    }

    /// Copies a browser's image (a video element's current frame), `width` x `height`. The
    /// platform checks first every condition under which the browser would throw (and wgpu
    /// would panic on the exception): see `web::UploadVideoElement`.
    #[cfg(target_arch = "wasm32")]
    pub fn upload_external(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        source: wgpu::ExternalImageSource,
        (width, height): (u32, u32),
    ) -> Result<(), VideoError> {
        self.resize(device, width, height)?;
        queue.copy_external_image_to_texture(
            &wgpu::CopyExternalImageSourceInfo {
                source,
                origin: wgpu::Origin2d::ZERO,
                flip_y: false,
            },
            wgpu::CopyExternalImageDestInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
                color_space: wgpu::PredefinedColorSpace::Srgb,
                premultiplied_alpha: false,
            },
            self.texture.size(),
        );
        self.uploads += 1;
        Ok(())
    }
}

/// The layers a texture array of `wanted` layers is made with on every backend. The GL
/// backend (WebGL2) decides a texture's kind from its shape: one layer makes a plain 2D
/// texture and a square of a multiple of six layers a cube map (or a cube array), which an
/// array view cannot read. So at least two, and one more where six would divide them (at
/// most 256 + 1 is never needed: 256 is not a multiple of six).
pub(crate) fn allocated_layers(wanted: u32) -> u32 {
    let layers = wanted.max(2);
    if layers % 6 == 0 {
        layers + 1
    } else {
        layers
    }
}

#[cfg(test)]
mod tests {
    use super::allocated_layers;

    #[test]
    fn no_layer_count_is_one_the_gl_backend_makes_another_kind_of() {
        for wanted in 1..=256 {
            let layers = allocated_layers(wanted);
            assert!(
                layers >= wanted && layers >= 2 && layers % 6 != 0,
                "{wanted}: {layers}"
            );
            assert!(layers <= 256, "{wanted}: {layers}, past WebGL2's 256");
        }
    }
}
